//! Resources (MDL 1.4 sections 2.2-2.5, 6.12-6.14, 18 and Appendix B):
//! file paths resolved like module files, extensions, uv-tilesets, file
//! formats, and where resource types may be used.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::input::ResourceFile;

const PNG: &[u8] = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR";

fn png() -> ResourceFile {
    ResourceFile {
        size: PNG.len() as u64,
        head: PNG.to_vec(),
    }
}

fn file(bytes: &[u8]) -> ResourceFile {
    ResourceFile {
        size: bytes.len() as u64,
        head: bytes.to_vec(),
    }
}

/// Checks `/pkg/m.mdl` with the resource files given (canonical paths).
fn check(text: &str, resources: &[(&str, ResourceFile)]) -> Vec<(&'static str, String)> {
    let mut host = AnalysisHost::new();
    let id = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/pkg/m.mdl".to_string(), id)]),
    )]);
    host.set_resource_files(vec![
        resources
            .iter()
            .map(|(path, file)| (path.to_string(), file.clone()))
            .collect(),
    ]);
    host.diagnostics(id)
        .iter()
        .filter(|d| !d.code.starts_with("unused-"))
        .map(|d| (d.code, text[d.range.clone()].to_string()))
        .collect()
}

fn material(parameters: &str) -> String {
    format!(
        "mdl 1.4;\nimport ::tex::*;\nimport ::anno::*;\nexport material m({parameters}) = material();\n"
    )
}

#[test]
fn texture_paths_resolve_like_module_files_section_2_2() {
    let resources = [("/pkg/wood.png", png()), ("/shared/stone.png", png())];
    for path in [
        "wood.png",
        "./wood.png",
        "/pkg/wood.png",
        "shared/stone.png",
        "/shared/stone.png",
    ] {
        assert_eq!(
            check(
                &material(&format!("uniform texture_2d t = texture_2d(\"{path}\")")),
                &resources
            ),
            vec![],
            "{path}"
        );
    }
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"missing.png\")"),
            &resources
        ),
        vec![("resource-not-found", "\"missing.png\"".to_string())]
    );
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"../../x.png\")"),
            &resources
        ),
        vec![("invalid-resource-path", "\"../../x.png\"".to_string())]
    );
    // An empty path is an invalid reference, a common idiom, no error.
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"\")"),
            &resources
        ),
        vec![]
    );
    // A string literal as the default of a resource parameter constructs it.
    assert_eq!(
        check(
            &material("uniform texture_2d t = \"nothing.png\""),
            &resources
        ),
        vec![("resource-not-found", "\"nothing.png\"".to_string())]
    );
}

#[test]
fn paths_characters_and_extensions_sections_2_2_to_2_5() {
    let resources = [("/pkg/wood.png", png())];
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"c:wood.png\")"),
            &resources
        ),
        vec![("invalid-resource-path", "\"c:wood.png\"".to_string())]
    );
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"wood.gif\")"),
            &resources
        ),
        vec![("resource-extension", "\"wood.gif\"".to_string())]
    );
    assert_eq!(
        check(
            &material("uniform light_profile l = light_profile(\"wood.png\")"),
            &resources
        ),
        vec![("resource-extension", "\"wood.png\"".to_string())]
    );
    assert_eq!(
        check(
            &material("uniform bsdf_measurement b = bsdf_measurement(\"wood.ies\")"),
            &resources
        ),
        vec![("resource-extension", "\"wood.ies\"".to_string())]
    );
}

#[test]
fn uv_tilesets_match_their_files_section_2_3() {
    let tiles = [
        ("/pkg/t1001.png", png()),
        ("/pkg/t1002.png", png()),
        ("/pkg/a_u0_v0.png", png()),
        ("/pkg/a_u00_v0.png", png()),
        ("/pkg/b_u1_v1.png", png()),
    ];
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"t<UDIM>.png\")"),
            &tiles
        ),
        vec![]
    );
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"b<UVTILE1>.png\")"),
            &tiles
        ),
        vec![]
    );
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"a<UVTILE0>.png\")"),
            &tiles
        ),
        vec![("duplicate-tile", "\"a<UVTILE0>.png\"".to_string())]
    );
    assert_eq!(
        check(
            &material("uniform texture_2d t = texture_2d(\"c<UDIM>.png\")"),
            &tiles
        ),
        vec![("resource-not-found", "\"c<UDIM>.png\"".to_string())]
    );
}

fn mbsdf(kind: u32, theta: u32, phi: u32) -> Vec<u8> {
    let mut bytes = b"NVIDIA ARC MBSDF V1\nname=\"test\"\nMBSDF_DATA_REFLECTION=\n".to_vec();
    for n in [kind, theta, phi] {
        bytes.extend(n.to_le_bytes());
    }
    let samples = (phi * theta * theta) as usize * if kind == 0 { 1 } else { 3 };
    bytes.extend(std::iter::repeat_n(0u8, samples * 4));
    bytes
}

const IES: &str = "IESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 50 0\n";

#[test]
fn file_formats_are_checked_sections_2_3_to_2_5_and_appendix_b() {
    let resources = [
        ("/pkg/fake.png", file(b"GIF89a")),
        ("/pkg/good.mbsdf", file(&mbsdf(0, 2, 3))),
        ("/pkg/rgb.mbsdf", file(&mbsdf(1, 2, 2))),
        ("/pkg/bad.mbsdf", file(b"NVIDIA ARC MBSDF V2\n")),
        ("/pkg/typed.mbsdf", file(&mbsdf(7, 2, 3))),
        ("/pkg/good.ies", file(IES.as_bytes())),
        (
            "/pkg/bad.ies",
            file(IES.replace("1 1 2 0 0 0", "1 9 2 0 0 0").as_bytes()),
        ),
        (
            "/pkg/short.ies",
            file(IES.replace("100 50 0\n", "100\n").as_bytes()),
        ),
    ];
    let cases = [
        (
            "uniform texture_2d t = texture_2d(\"fake.png\")",
            Some("\"fake.png\""),
        ),
        (
            "uniform bsdf_measurement b = bsdf_measurement(\"good.mbsdf\")",
            None,
        ),
        (
            "uniform bsdf_measurement b = bsdf_measurement(\"rgb.mbsdf\")",
            None,
        ),
        (
            "uniform bsdf_measurement b = bsdf_measurement(\"bad.mbsdf\")",
            Some("\"bad.mbsdf\""),
        ),
        (
            "uniform bsdf_measurement b = bsdf_measurement(\"typed.mbsdf\")",
            Some("\"typed.mbsdf\""),
        ),
        (
            "uniform light_profile l = light_profile(\"good.ies\")",
            None,
        ),
        (
            "uniform light_profile l = light_profile(\"bad.ies\")",
            Some("\"bad.ies\""),
        ),
        (
            "uniform light_profile l = light_profile(\"short.ies\")",
            Some("\"short.ies\""),
        ),
    ];
    for (parameter, error) in cases {
        let expected: Vec<(&str, String)> = error
            .map(|at| ("resource-format", at.to_string()))
            .into_iter()
            .collect();
        assert_eq!(
            check(&material(parameter), &resources),
            expected,
            "{parameter}"
        );
    }
}

#[test]
fn thumbnails_are_png_or_jpeg_files_section_18() {
    let resources = [("/pkg/m.png", png())];
    let with = |path: &str| {
        format!(
            "mdl 1.4;\nimport ::anno::*;\nexport material m() [[ anno::thumbnail(\"{path}\") ]] = material();\n"
        )
    };
    assert_eq!(check(&with("m.png"), &resources), vec![]);
    assert_eq!(
        check(&with("missing.png"), &resources),
        vec![("invalid-thumbnail", "\"missing.png\"".to_string())]
    );
    assert_eq!(
        check(&with("m.exr"), &resources),
        vec![("invalid-thumbnail", "\"m.exr\"".to_string())]
    );
}

#[test]
fn resource_types_are_for_uniform_parameters_and_let_variables_sections_6_12_to_6_14() {
    assert_eq!(
        check(&material("texture_2d t = texture_2d()"), &[]),
        vec![("resource-not-uniform", "texture_2d".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::tex::*;\nint f(uniform texture_2d t) { texture_2d u = t; return tex::width(u); }\n",
            &[]
        ),
        vec![("resource-type-use", "texture_2d".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nstruct s { light_profile l; };\n", &[]),
        vec![("resource-type-use", "light_profile".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(uniform texture_2d[2] t) { return 1.0; }\n",
            &[]
        ),
        vec![("resource-type-use", "texture_2d".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::tex::*;\nexport material m(uniform texture_2d t = texture_2d()) = let { texture_2d u = t; } in material();\n",
            &[]
        ),
        vec![]
    );
}

#[test]
fn an_ies_tilt_count_of_any_size_ends_the_check_section_2_4() {
    // `TILT=INCLUDE`: geometry, the number of tilt angles, the angles and
    // their factors. A count of 1e30 or inf once looped for ever.
    for count in ["1e30", "inf", "-3", "2.5", "18446744073709551615", "3"] {
        let text = IES.replace(
            "TILT=NONE\n",
            &format!("TILT=INCLUDE\n1\n{count}\n0 45 90\n1 1 1\n"),
        );
        let resources = [("/pkg/tilted.ies", file(text.as_bytes()))];
        let found = check(
            &material("uniform light_profile l = light_profile(\"tilted.ies\")"),
            &resources,
        );
        if count == "3" {
            assert_eq!(found, vec![], "{count}");
        } else {
            assert_eq!(
                found,
                vec![("resource-format", "\"tilted.ies\"".to_string())],
                "{count}"
            );
        }
    }
}
