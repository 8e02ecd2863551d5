//! MDL archives (Appendix C), built in memory.

use std::collections::BTreeMap;
use std::io::{Cursor, Write};

use mdl_analysis::AnalysisHost;
use mdl_analysis::archive::{MARKER, open_archive, parse_manifest};
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

/// An archive of `(name, contents, compressed)` entries, in order.
fn archive(entries: &[(&str, &str, bool)]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for (name, contents, compressed) in entries {
        let method = if *compressed {
            CompressionMethod::Deflated
        } else {
            CompressionMethod::Stored
        };
        zip.start_file(
            *name,
            SimpleFileOptions::default().compression_method(method),
        )
        .unwrap();
        zip.write_all(contents.as_bytes()).unwrap();
    }
    let mut bytes = MARKER.to_vec();
    bytes.extend(zip.finish().unwrap().into_inner());
    bytes
}

const LEAD: &str = "mdl 1.4;\nexport using ::pkg::impl import red;\n";
const IMPL: &str = "mdl 1.4;\nexport material red() = material();\nexport const int K = 1;\nexport float helper() { return 1.0; }\n";
const MANIFEST: &str = "# an example MANIFEST\nmdl=\"1.4\"\nversion=\"1.0.0-alpha.1\"\nmodule=\"::pkg\"\nmodule=\"::pkg::impl\"\n\
    exports.material=\"::pkg::impl::red\"\nexports.const=\"::pkg::impl::K\"\nexports.function=\"::pkg::impl::helper\"\n\
    description=\"A package\"\n  \" over two lines\"\ncreated=\"2026-12-13, first release\"\n";

/// Opens the archive into a host with a user module beside it, and
/// returns the host, the archive and the user module.
fn install(
    bytes: &[u8],
    user: &str,
) -> (
    AnalysisHost,
    mdl_analysis::ArchiveListing,
    mdl_analysis::FileId,
) {
    let mut host = AnalysisHost::new();
    let listing = host
        .open_archive(0, "pkg.mdr", bytes)
        .expect("the archive opens");
    let mut files: BTreeMap<String, mdl_analysis::FileId> =
        listing.modules.iter().cloned().collect();
    let user = host.add_file(user.to_string());
    files.insert("/user.mdl".to_string(), user);
    host.set_search_roots(vec![("/root".to_string(), files)]);
    (host, listing, user)
}

fn codes(host: &AnalysisHost, listing: &mdl_analysis::ArchiveListing) -> Vec<&'static str> {
    host.archive_diagnostics(listing)
        .iter()
        .map(|d| d.code)
        .collect()
}

#[test]
fn a_valid_archive_is_clean_and_its_modules_import_section_24() {
    let bytes = archive(&[
        ("MANIFEST", MANIFEST, false),
        ("pkg.mdl", LEAD, true),
        ("pkg/impl.mdl", IMPL, true),
        ("pkg/tex.png", "png", false),
    ]);
    let (host, listing, user) = install(
        &bytes,
        "mdl 1.4;\nimport ::pkg::red;\nimport ::pkg::impl::K;\nexport material m() = pkg::red();\nexport int k() { return pkg::impl::K; }\n",
    );
    assert_eq!(
        codes(&host, &listing),
        Vec::<&str>::new(),
        "{:#?}",
        host.archive_diagnostics(&listing)
    );
    assert!(
        host.diagnostics(user).is_empty(),
        "{:#?}",
        host.diagnostics(user)
    );
}

#[test]
fn archives_need_the_marker_and_a_manifest_section_24_1_4() {
    let mut bytes = archive(&[("MANIFEST", MANIFEST, false)]);
    bytes[0] = b'X';
    assert_eq!(
        open_archive("pkg.mdr", &bytes).unwrap_err().code,
        "archive-invalid"
    );
    let bytes = archive(&[("pkg.mdl", LEAD, false)]);
    assert_eq!(
        open_archive("pkg.mdr", &bytes).unwrap_err().code,
        "manifest-missing"
    );
}

#[test]
fn the_file_name_spells_the_package_path_section_24_1_2() {
    let bytes = archive(&[("MANIFEST", MANIFEST, false)]);
    assert_eq!(
        open_archive("pkg.zip", &bytes).unwrap_err().code,
        "archive-name"
    );
    assert_eq!(
        open_archive("my-pkg.mdr", &bytes).unwrap_err().code,
        "archive-name"
    );
    let bytes = archive(&[
        ("MANIFEST", MANIFEST, false),
        ("other/x.mdl", "mdl 1.4;\n", false),
    ]);
    let contents = open_archive("parent.pkg.mdr", &bytes).unwrap();
    assert_eq!(
        contents.problems.iter().map(|p| p.code).collect::<Vec<_>>(),
        vec!["archive-layout"]
    );
}

#[test]
fn the_manifest_comes_first_and_uncompressed_and_textures_too_section_24_1_4() {
    let bytes = archive(&[
        ("pkg.mdl", LEAD, false),
        ("MANIFEST", MANIFEST, true),
        ("pkg/t.exr", "exr", true),
    ]);
    let contents = open_archive("pkg.mdr", &bytes).unwrap();
    let mut found: Vec<&str> = contents.problems.iter().map(|p| p.code).collect();
    found.sort();
    assert_eq!(
        found,
        vec![
            "archive-compression",
            "archive-compression",
            "archive-layout"
        ]
    );
}

#[test]
fn manifest_fields_are_checked_section_24_2() {
    let manifest = "mdl=\"1.4\"\nversion=\"1.0.0+build.5\"\ndescription=\"a\"\ndescription=\"b\"\ncreated=\"13.12.2026\"\ndependency=\"other 1.2\"\n";
    let bytes = archive(&[
        ("MANIFEST", manifest, false),
        (
            "pkg.mdl",
            "mdl 1.4;\nexport float f() { return 1.0; }\n",
            false,
        ),
    ]);
    let (host, listing, _) = install(&bytes, "mdl 1.4;\n");
    let mut found = codes(&host, &listing);
    found.sort();
    assert_eq!(
        found,
        vec![
            "manifest-duplicate-field",
            "manifest-export-list",
            "manifest-invalid-value",
            "manifest-invalid-value",
            "manifest-invalid-value",
            "manifest-module-list",
        ]
    );
    let missing = archive(&[("MANIFEST", "# nothing\n", false)]);
    let (host, listing, _) = install(&missing, "mdl 1.4;\n");
    assert_eq!(
        codes(&host, &listing),
        vec!["manifest-missing-field", "manifest-missing-field"]
    );
}

#[test]
fn lists_must_be_correct_and_an_archive_holds_no_newer_modules_section_24_2_2() {
    let manifest = "mdl=\"1.3\"\nversion=\"2.0.0\"\nmodule=\"::pkg\"\nmodule=\"::pkg::ghost\"\nexports.function=\"::pkg::f\"\nexports.function=\"::pkg::g\"\n";
    let bytes = archive(&[
        ("MANIFEST", manifest, false),
        (
            "pkg.mdl",
            "mdl 1.4;\nexport float f() { return 1.0; }\n",
            false,
        ),
    ]);
    let (host, listing, _) = install(&bytes, "mdl 1.4;\n");
    let found = host.archive_diagnostics(&listing);
    let text = host.file_text(listing.manifest);
    let located: Vec<(&str, &str)> = found
        .iter()
        .map(|d| (d.code, &text[d.range.clone()]))
        .collect();
    assert!(
        located.contains(&("archive-version", "\"1.3\"")),
        "{located:?}"
    );
    assert!(
        located.contains(&("manifest-module-list", "\"::pkg::ghost\"")),
        "{located:?}"
    );
    assert!(
        located.contains(&("manifest-export-list", "\"::pkg::g\"")),
        "{located:?}"
    );
}

#[test]
fn archive_contents_are_not_duplicated_in_the_search_root_section_24_1_3() {
    let bytes = archive(&[
        (
            "MANIFEST",
            "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\n",
            false,
        ),
        ("pkg.mdl", "mdl 1.4;\n", false),
    ]);
    let mut host = AnalysisHost::new();
    let listing = host.open_archive(0, "pkg.mdr", &bytes).unwrap();
    let loose = host.add_file("mdl 1.4;\n".to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/pkg.mdl".to_string(), loose)]),
    )]);
    assert!(codes(&host, &listing).contains(&"archive-duplicate-content"));
}

#[test]
fn manifest_syntax_section_24_2_1() {
    let (fields, errors) = parse_manifest(
        "key = \"a \\\"quoted\\\" word\"\n  \"continued\"\nexports.material=\"x\"\n# comment\n\nbad line\n=\"no key\"\n",
    );
    assert_eq!(fields.len(), 2);
    assert_eq!(fields[0].value, "a \"quoted\" wordcontinued");
    assert_eq!(fields[1].key, "exports.material");
    assert_eq!(errors.len(), 2);
    assert!(errors.iter().all(|e| e.code == "manifest-syntax"));
}

#[test]
fn unsatisfied_dependencies_are_warnings_section_24_2_2() {
    let main = archive(&[(
        "MANIFEST",
        "mdl=\"1.4\"\nversion=\"1.0.0\"\ndependency=\"base_lib 1.2.0\"\ndependency=\"absent 1.0.0\"\n",
        false,
    )]);
    let old = archive(&[("MANIFEST", "mdl=\"1.4\"\nversion=\"1.1.9\"\n", false)]);
    let new = archive(&[("MANIFEST", "mdl=\"1.4\"\nversion=\"1.4.0\"\n", false)]);
    let mut host = AnalysisHost::new();
    let listing = host.open_archive(0, "pkg.mdr", &main).unwrap();
    let too_old = host.open_archive(0, "base_lib.mdr", &old).unwrap();
    let good = host.open_archive(0, "base_lib.mdr", &new).unwrap();
    host.set_search_roots(vec![("/root".to_string(), BTreeMap::new())]);
    let text = host.file_text(listing.manifest).to_string();
    let warned = |installed: &[mdl_analysis::ArchiveListing]| -> Vec<String> {
        host.archive_dependency_diagnostics(&listing, installed)
            .iter()
            .map(|d| {
                assert_eq!(d.severity, mdl_analysis::Severity::Warning);
                text[d.range.clone()].to_string()
            })
            .collect()
    };
    assert_eq!(
        warned(&[too_old]),
        vec!["\"base_lib 1.2.0\"", "\"absent 1.0.0\""]
    );
    assert_eq!(warned(&[good]), vec!["\"absent 1.0.0\""]);
}

#[test]
fn imports_from_another_archive_need_a_dependency_section_24_2_2() {
    let main = archive(&[
        (
            "MANIFEST",
            "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\n",
            false,
        ),
        ("pkg.mdl", "mdl 1.4;\nimport ::base_lib::*;\n", false),
    ]);
    let library = archive(&[
        (
            "MANIFEST",
            "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::base_lib\"\n",
            false,
        ),
        (
            "base_lib.mdl",
            "mdl 1.4;\nexport float f() { return 1.0; }\n",
            false,
        ),
    ]);
    let mut host = AnalysisHost::new();
    let listing = host.open_archive(0, "pkg.mdr", &main).unwrap();
    let base = host.open_archive(0, "base_lib.mdr", &library).unwrap();
    let files: BTreeMap<String, mdl_analysis::FileId> = listing
        .modules
        .iter()
        .chain(&base.modules)
        .cloned()
        .collect();
    host.set_search_roots(vec![("/root".to_string(), files)]);
    let warnings = host.archive_dependency_diagnostics(&listing, &[listing.clone(), base.clone()]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0].code, "archive-dependency");
    assert!(
        warnings[0].message.contains("base_lib"),
        "{}",
        warnings[0].message
    );
    // The library itself imports nothing from others.
    assert!(
        host.archive_dependency_diagnostics(&base, &[listing, base.clone()])
            .is_empty()
    );
}
