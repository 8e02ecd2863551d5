//! The live link's session (`preview/src/live.rs`): the editor's texts
//! compile as they change, a new default value keeps the shader, a text
//! that does not compile keeps the last material, and a closed document
//! counts from its file again. No GPU: the window is not opened.

use std::path::{Path, PathBuf};

use mdl_preview::live::{self, FromPreview, Session, ShaderChange, ToPreview, Update};

const PLASTIC: &str = "mdl 1.4;\nimport ::df::*;\n\nexport material plastic(color base = color(0.8, 0.2, 0.1))\n= material(\n    surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: base))\n);\n";

fn workspace(name: &str) -> PathBuf {
    let root = std::env::temp_dir().join(format!("mdl-preview-live-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("scene")).unwrap();
    std::fs::write(root.join("scene/main.mdl"), PLASTIC).unwrap();
    std::fs::canonicalize(root).unwrap()
}

fn session(root: &Path) -> Session {
    Session::open(
        vec![root.to_path_buf()],
        root.join("scene/main.mdl"),
        "plastic".to_string(),
    )
    .unwrap()
}

fn document(root: &Path, text: &str) -> ToPreview {
    ToPreview::Document {
        path: root.join("scene/main.mdl"),
        text: text.to_string(),
    }
}

fn shader(update: &Update) -> ShaderChange {
    match update {
        Update::Material { shader, .. } => *shader,
        other => panic!("no material: {other:?}"),
    }
}

#[test]
fn unsaved_texts_compile_and_a_new_default_keeps_the_shader() {
    let root = workspace("defaults");
    let mut session = session(&root);
    assert_eq!(shader(&session.compile()), ShaderChange::Rebuilt);
    // The same text again changes nothing.
    assert!(session.apply(document(&root, PLASTIC)).unwrap());
    assert_eq!(shader(&session.compile()), ShaderChange::Unchanged);
    // A new default value: the same shader, a new parameter buffer.
    let greener = PLASTIC.replace("color(0.8, 0.2, 0.1)", "color(0.1, 0.8, 0.2)");
    session.apply(document(&root, &greener)).unwrap();
    let update = session.compile();
    assert_eq!(shader(&update), ShaderChange::Parameters);
    let Update::Material { material, .. } = update else {
        unreachable!()
    };
    assert_eq!(
        material.parameters[0].value,
        mdl_preview::material::ParameterValue::Color([0.1, 0.8, 0.2])
    );
    // A new distribution function: a new shader.
    let glossy = greener.replace(
        "df::diffuse_reflection_bsdf(tint: base)",
        "df::simple_glossy_bsdf(tint: base, roughness_u: 0.3)",
    );
    session.apply(document(&root, &glossy)).unwrap();
    assert_eq!(shader(&session.compile()), ShaderChange::Rebuilt);
}

#[test]
fn a_text_that_does_not_compile_keeps_the_last_material_and_says_where() {
    let root = workspace("errors");
    let mut session = session(&root);
    session.compile();
    let shown = session.shown().cloned();
    let broken = PLASTIC.replace("tint: base", "tint: bsae");
    session.apply(document(&root, &broken)).unwrap();
    let Update::Error(message) = session.compile() else {
        panic!("a misspelt name compiled");
    };
    assert!(message.contains("bsae"), "{message}");
    assert!(
        message.contains("main.mdl:6:"),
        "the error names its line: {message}"
    );
    assert_eq!(session.shown().cloned(), shown);
    // Fixed, it compiles; the code is the one shown before.
    session.apply(document(&root, PLASTIC)).unwrap();
    assert_eq!(shader(&session.compile()), ShaderChange::Unchanged);
}

#[test]
fn a_closed_document_counts_from_its_file_again() {
    let root = workspace("closed");
    let mut session = session(&root);
    let greener = PLASTIC.replace("color(0.8, 0.2, 0.1)", "color(0.1, 0.8, 0.2)");
    session.apply(document(&root, &greener)).unwrap();
    session.compile();
    session
        .apply(ToPreview::DocumentClosed {
            path: root.join("scene/main.mdl"),
        })
        .unwrap();
    let Update::Material { material, .. } = session.compile() else {
        panic!("the file does not compile");
    };
    assert_eq!(
        material.parameters[0].value,
        mdl_preview::material::ParameterValue::Color([0.8, 0.2, 0.1])
    );
}

#[test]
fn messages_carry_their_protocol_version() {
    let line = live::encode(&ToPreview::Show {
        module: PathBuf::from("/m.mdl"),
        material: "plastic".to_string(),
    });
    assert_eq!(
        line,
        r#"{"protocol":1,"kind":"show","module":"/m.mdl","material":"plastic"}"#
    );
    assert_eq!(
        live::decode::<ToPreview>(&line).unwrap(),
        ToPreview::Show {
            module: PathBuf::from("/m.mdl"),
            material: "plastic".to_string()
        }
    );
    let error = live::decode::<ToPreview>(r#"{"protocol":2,"kind":"start"}"#).unwrap_err();
    assert!(error.contains("protocol 2"), "{error}");
    assert!(live::decode::<ToPreview>(r#"{"kind":"start"}"#).is_err());
    let report = live::encode(&FromPreview::Compiled {
        material: "plastic".to_string(),
        shader: ShaderChange::Parameters,
    });
    assert_eq!(
        report,
        r#"{"protocol":1,"kind":"compiled","material":"plastic","shader":"parameters"}"#
    );
}
