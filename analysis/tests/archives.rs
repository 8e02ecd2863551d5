//! MDL archives (Appendix C), built in memory.

use std::collections::BTreeMap;
use std::io::{Cursor, Write};

use mdl_analysis::AnalysisHost;
use mdl_analysis::archive::{MARKER, open_archive, parse_manifest};
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

/// An archive of `(name, contents, compressed)` entries, in order.
fn archive(entries: &[(&str, &str, bool)]) -> Vec<u8> {
    let entries: Vec<(&str, &[u8], bool)> = entries
        .iter()
        .map(|(name, contents, compressed)| (*name, contents.as_bytes(), *compressed))
        .collect();
    archive_of_bytes(&entries)
}

fn archive_of_bytes(entries: &[(&str, &[u8], bool)]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for (name, contents, compressed) in entries {
        let method = if *compressed {
            CompressionMethod::Deflated
        } else {
            CompressionMethod::Stored
        };
        zip.start_file(
            *name,
            SimpleFileOptions::default()
                .compression_method(method)
                .large_file(contents.len() >= u32::MAX as usize),
        )
        .unwrap();
        zip.write_all(contents).unwrap();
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

#[test]
fn entry_names_that_could_leave_the_archive_folder_are_left_out_section_24_1_1() {
    let hostile = [
        "../../../../tmp/x.mdl",
        "pkg/../../x.mdl",
        "/etc/x.mdl",
        "pkg/./x.mdl",
        "pkg//x.mdl",
        "C:/x.mdl",
        "pkg/x.mdl:stream",
        "pkg\\..\\..\\x.mdl",
        "pkg/x\0.mdl",
        "../pkg/tex.png",
    ];
    let mut entries = vec![
        ("MANIFEST", MANIFEST, false),
        ("pkg.mdl", LEAD, true),
        ("pkg/impl.mdl", IMPL, true),
    ];
    entries.extend(hostile.iter().map(|name| (*name, "mdl 1.4;\n", true)));
    let contents = open_archive("pkg.mdr", &archive(&entries)).unwrap();
    let modules: Vec<&str> = contents
        .modules
        .iter()
        .map(|(name, _)| name.as_str())
        .collect();
    assert_eq!(modules, ["/pkg.mdl", "/pkg/impl.mdl"]);
    assert!(contents.resources.is_empty(), "{:?}", contents.resources);
    let refused: Vec<&str> = contents
        .problems
        .iter()
        .filter(|problem| problem.code == "archive-entry-name")
        .map(|problem| problem.message.as_str())
        .collect();
    assert_eq!(refused.len(), hostile.len(), "{:?}", contents.problems);
    assert!(refused[0].contains("`../../../../tmp/x.mdl`") && refused[0].contains("24.1.1"));
    // The NUL is shown escaped, not written into the message.
    assert!(
        refused[8].contains("x\\0.mdl") && !refused[8].contains('\0'),
        "{}",
        refused[8]
    );
    for name in hostile {
        assert!(
            mdl_analysis::archive::unsafe_entry_name(name).is_some(),
            "{name}"
        );
    }
    for name in ["pkg.mdl", "pkg/impl.mdl", "pkg/sub/tex.png", "MANIFEST"] {
        assert_eq!(
            mdl_analysis::archive::unsafe_entry_name(name),
            None,
            "{name}"
        );
    }
}

/// A reader that counts the bytes read through it.
struct Counting<R> {
    inner: R,
    read: std::rc::Rc<std::cell::Cell<u64>>,
}

impl<R: std::io::Read> std::io::Read for Counting<R> {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buffer)?;
        self.read.set(self.read.get() + n as u64);
        Ok(n)
    }
}

impl<R: std::io::Seek> std::io::Seek for Counting<R> {
    fn seek(&mut self, position: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(position)
    }
}

#[test]
fn a_module_that_inflates_past_the_bound_is_left_out_and_resources_are_never_read() {
    let huge = vec![b' '; (mdl_analysis::archive::MAX_MODULE_BYTES + 1) as usize];
    let texture = vec![7u8; 8 << 20];
    let bytes = archive_of_bytes(&[
        ("MANIFEST", MANIFEST.as_bytes(), false),
        ("pkg.mdl", LEAD.as_bytes(), true),
        ("pkg/impl.mdl", IMPL.as_bytes(), true),
        ("pkg/huge.mdl", &huge, true),
        ("pkg/tex.png", &texture, false),
    ]);
    // The deflated module is a few kilobytes that would inflate to 16 MiB.
    assert!(bytes.len() < texture.len() + (1 << 20), "{}", bytes.len());
    let read = std::rc::Rc::new(std::cell::Cell::new(0));
    let reader = Counting {
        inner: Cursor::new(&bytes),
        read: read.clone(),
    };
    let contents = mdl_analysis::archive::open_archive_from("pkg.mdr", reader).unwrap();
    let modules: Vec<&str> = contents
        .modules
        .iter()
        .map(|(name, _)| name.as_str())
        .collect();
    assert_eq!(modules, ["/pkg.mdl", "/pkg/impl.mdl"]);
    assert_eq!(contents.resources, ["/pkg/tex.png"]);
    let problems: Vec<(&str, &str)> = contents
        .problems
        .iter()
        .map(|problem| (problem.code, problem.message.as_str()))
        .collect();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].0, "archive-too-large");
    assert!(
        problems[0]
            .1
            .contains("`pkg/huge.mdl` inflates to more than 16 MiB")
    );
    // The 8 MiB texture was skipped, not read.
    assert!(read.get() < 1 << 20, "{} bytes read", read.get());
}

#[test]
fn the_modules_of_one_archive_are_bounded_together() {
    let big = format!(
        "mdl 1.4;\n{}",
        " ".repeat((mdl_analysis::archive::MAX_MODULE_BYTES - 16) as usize)
    );
    let names: Vec<String> = (0..5).map(|i| format!("pkg/m{i}.mdl")).collect();
    let mut entries = vec![("MANIFEST", MANIFEST, false), ("pkg.mdl", LEAD, true)];
    entries.extend(names.iter().map(|name| (name.as_str(), big.as_str(), true)));
    let contents = open_archive("pkg.mdr", &archive(&entries)).unwrap();
    let total: usize = contents.modules.iter().map(|(_, text)| text.len()).sum();
    assert!(
        total as u64 <= mdl_analysis::archive::MAX_MODULES_BYTES,
        "{total}"
    );
    // Three modules of almost 16 MiB and the lead fit in 64 MiB, the next two do not.
    assert_eq!(contents.modules.len(), 4, "{:?}", contents.problems);
    let too_large: Vec<&str> = contents
        .problems
        .iter()
        .filter(|problem| problem.code == "archive-too-large")
        .map(|problem| problem.message.as_str())
        .collect();
    assert_eq!(too_large.len(), 2, "{too_large:?}");
    assert!(
        too_large[0].contains("past 64 MiB together"),
        "{}",
        too_large[0]
    );
}

#[test]
fn a_manifest_that_inflates_past_the_bound_refuses_the_archive() {
    let manifest = "#".repeat((mdl_analysis::archive::MAX_MANIFEST_BYTES + 1) as usize);
    let problem = open_archive("pkg.mdr", &archive(&[("MANIFEST", &manifest, false)])).unwrap_err();
    assert_eq!(problem.code, "archive-too-large");
}
