//! The live link's session (`preview/src/live.rs`): the editor's texts
//! compile as they change, a new default value keeps the shader, a text
//! that does not compile keeps the last material, and a closed document
//! counts from its file again. No GPU: the window is not opened.

use std::path::{Path, PathBuf};

use mdl_preview::live::{
    self, FromPreview, PanelValue, PendingWriteBack, Session, ShaderChange, ToPreview, Update,
};
use mdl_preview::material::{EnumChoice, Parameter, ParameterValue};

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
        raise: true,
    });
    assert_eq!(
        line,
        r#"{"protocol":1,"kind":"show","module":"/m.mdl","material":"plastic"}"#
    );
    assert_eq!(
        live::decode::<ToPreview>(&line).unwrap(),
        ToPreview::Show {
            module: PathBuf::from("/m.mdl"),
            material: "plastic".to_string(),
            raise: true,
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

#[test]
fn a_show_that_follows_the_cursor_does_not_raise_the_window() {
    let line =
        r#"{"protocol":1,"kind":"show","module":"/m.mdl","material":"plastic","raise":false}"#;
    assert_eq!(
        live::decode::<ToPreview>(line).unwrap(),
        ToPreview::Show {
            module: PathBuf::from("/m.mdl"),
            material: "plastic".to_string(),
            raise: false,
        }
    );
}

#[test]
fn panel_values_travel_in_the_shapes_of_the_material_model() {
    let set = r#"{"protocol":1,"kind":"set_parameter","parameter":"base","value":[0.1,0.8,0.2]}"#;
    assert_eq!(
        live::decode::<ToPreview>(set).unwrap(),
        ToPreview::SetParameter {
            parameter: "base".to_string(),
            value: PanelValue::Color([0.1, 0.8, 0.2]),
        }
    );
    let shapes = [
        (r#"0.5"#, PanelValue::Float(0.5)),
        (r#"true"#, PanelValue::Bool(true)),
        (r#"{"int":3}"#, PanelValue::Int { int: 3 }),
        (
            r#"{"enum":"clear"}"#,
            PanelValue::Enum {
                name: "clear".into(),
            },
        ),
    ];
    for (json, value) in shapes {
        assert_eq!(
            serde_json::from_str::<PanelValue>(json).unwrap(),
            value,
            "{json}"
        );
        assert_eq!(serde_json::to_string(&value).unwrap(), json);
    }
    let report = live::encode(&FromPreview::WriteBack {
        material: "plastic".to_string(),
        parameter: "base".to_string(),
        value: PanelValue::Color([0.25, 0.5, 1.0]),
    });
    assert_eq!(
        report,
        r#"{"protocol":1,"kind":"write_back","material":"plastic","parameter":"base","value":[0.25,0.5,1.0]}"#
    );
    assert_eq!(
        live::decode::<ToPreview>(r#"{"protocol":1,"kind":"write_back","enabled":true}"#).unwrap(),
        ToPreview::WriteBack { enabled: true }
    );
}

#[test]
fn a_panel_value_fits_its_parameter_or_says_why_not() {
    let choices = vec![
        EnumChoice {
            name: "clear".into(),
            value: 0,
            display_name: None,
        },
        EnumChoice {
            name: "frosted".into(),
            value: 1,
            display_name: None,
        },
    ];
    let mode = ParameterValue::Enum {
        selected: "clear".into(),
        choices: choices.clone(),
    };
    assert_eq!(
        PanelValue::Enum {
            name: "frosted".into()
        }
        .applied_to(&mode)
        .unwrap(),
        ParameterValue::Enum {
            selected: "frosted".into(),
            choices
        }
    );
    let missing = PanelValue::Enum {
        name: "milky".into(),
    }
    .applied_to(&mode)
    .unwrap_err();
    assert!(
        missing.contains("no value `milky`") && missing.contains("clear, frosted"),
        "{missing}"
    );
    // A grey for a colour, a whole number for a float.
    assert_eq!(
        PanelValue::Float(0.5)
            .applied_to(&ParameterValue::Color([0.0; 3]))
            .unwrap(),
        ParameterValue::Color([0.5; 3])
    );
    assert_eq!(
        PanelValue::Int { int: 2 }
            .applied_to(&ParameterValue::Float(0.0))
            .unwrap(),
        ParameterValue::Float(2.0)
    );
    let wrong = PanelValue::Bool(true)
        .applied_to(&ParameterValue::Float(0.0))
        .unwrap_err();
    assert!(wrong.contains("kind float"), "{wrong}");
    let big = PanelValue::Int { int: 1 << 40 }
        .applied_to(&ParameterValue::Int { int: 0 })
        .unwrap_err();
    assert!(big.contains("does not fit an int"), "{big}");
}

#[test]
fn a_moved_value_is_written_back_once_it_rests_with_no_button_held() {
    let start = std::time::Instant::now();
    let rest = live::WRITE_BACK_REST;
    let mut pending = PendingWriteBack::default();
    pending.moved(2, start);
    pending.moved(0, start + rest / 2);
    // Still moving, or held: nothing yet.
    assert!(pending.due(start + rest, false).is_empty());
    assert!(pending.due(start + rest * 2, true).is_empty());
    // Both once the last move has rested, and only once.
    assert_eq!(pending.due(start + rest * 2, false), vec![0, 2]);
    assert!(pending.due(start + rest * 3, false).is_empty());
    assert!(pending.is_empty());
}

#[test]
fn a_new_compile_keeps_what_the_panel_moved_unless_the_source_changed_that_default() {
    let parameter = |name: &str, value: f32| Parameter::new(name, ParameterValue::Float(value));
    let old_defaults = [parameter("a", 0.1), parameter("b", 0.2)];
    let panel = [parameter("a", 0.7), parameter("b", 0.8)];
    // `b`'s default changed in the source, `c` is new.
    let new = [
        parameter("a", 0.1),
        parameter("b", 0.3),
        parameter("c", 0.4),
    ];
    let kept = mdl_preview::panel::keep_panel_edits(&old_defaults, &panel, &new);
    let values: Vec<&ParameterValue> = kept.iter().map(|p| &p.value).collect();
    assert_eq!(
        values,
        [
            &ParameterValue::Float(0.7),
            &ParameterValue::Float(0.3),
            &ParameterValue::Float(0.4)
        ]
    );
}
