//! The live link between the language server and its preview window
//! (`mdl-preview window --live`): the server writes one JSON message a
//! line to the window's standard input, the window answers one a line on
//! its standard output (`docs/preview.md`, "The live link"). The server
//! sends the text of every open document as the editor has it, unsaved
//! edits included; the window compiles the material again from those
//! texts, swaps the shader only when the code changed (a new default
//! value only rewrites the parameter buffer), and keeps its last good
//! image while the text does not compile.

use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use serde::{Deserialize, Serialize};

use crate::material::{Material, ParameterValue};
use crate::mdl_source::{self, LoadError};

/// The version of the messages; a message of another version is refused.
pub const PROTOCOL: u32 = 1;

/// What the server tells the window.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ToPreview {
    /// The text of a module as the editor has it.
    Document { path: PathBuf, text: String },
    /// The editor closed the module: its text is the file's again.
    DocumentClosed { path: PathBuf },
    /// Show this material of this module, and come to the front unless
    /// `raise` is false (the window follows the editor's cursor).
    Show {
        module: PathBuf,
        material: String,
        #[serde(default = "yes", skip_serializing_if = "is_true")]
        raise: bool,
    },
    /// The documents open when the window started have been sent: compile.
    Start,
    /// Save the render to `path` (PNG or EXR, with the window's tone
    /// mapping) once it has `samples` samples per pixel.
    Screenshot { path: PathBuf, samples: u32 },
    /// Set a parameter of the shown material as the panel does when its
    /// control is moved (written back when write-back is on).
    SetParameter {
        parameter: String,
        value: PanelValue,
    },
    /// Turn the panel's write-back on or off.
    WriteBack { enabled: bool },
}

fn yes() -> bool {
    true
}

fn is_true(value: &bool) -> bool {
    *value
}

/// A value of the panel: a number, `[r, g, b]`, `true` or `false`,
/// `{"int": N}` or `{"enum": NAME}`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum PanelValue {
    Float(f64),
    Color([f64; 3]),
    Bool(bool),
    Int {
        int: i64,
    },
    Enum {
        #[serde(rename = "enum")]
        name: String,
    },
}

impl PanelValue {
    pub fn of(value: &ParameterValue) -> PanelValue {
        match value {
            ParameterValue::Float(v) => PanelValue::Float(f64::from(*v)),
            ParameterValue::Color(c) => PanelValue::Color(c.map(f64::from)),
            ParameterValue::Bool(b) => PanelValue::Bool(*b),
            ParameterValue::Int { int } => PanelValue::Int {
                int: i64::from(*int),
            },
            ParameterValue::Enum { selected, .. } => PanelValue::Enum {
                name: selected.clone(),
            },
        }
    }

    /// `current` with this value, or why it does not fit `current`'s kind.
    pub fn applied_to(&self, current: &ParameterValue) -> Result<ParameterValue, String> {
        Ok(match (self, current) {
            (PanelValue::Float(v), ParameterValue::Float(_)) => ParameterValue::Float(*v as f32),
            (PanelValue::Int { int }, ParameterValue::Float(_)) => {
                ParameterValue::Float(*int as f32)
            }
            (PanelValue::Color(c), ParameterValue::Color(_)) => {
                ParameterValue::Color(c.map(|v| v as f32))
            }
            (PanelValue::Float(v), ParameterValue::Color(_)) => {
                ParameterValue::Color([*v as f32; 3])
            }
            (PanelValue::Bool(b), ParameterValue::Bool(_)) => ParameterValue::Bool(*b),
            (PanelValue::Int { int }, ParameterValue::Int { .. }) => ParameterValue::Int {
                int: i32::try_from(*int).map_err(|_| format!("{int} does not fit an int"))?,
            },
            (PanelValue::Enum { name }, ParameterValue::Enum { choices, .. }) => {
                if !choices.iter().any(|choice| choice.name == *name) {
                    let names: Vec<&str> = choices.iter().map(|c| c.name.as_str()).collect();
                    return Err(format!(
                        "the enum has no value `{name}`; it has {}",
                        names.join(", ")
                    ));
                }
                ParameterValue::Enum {
                    selected: name.clone(),
                    choices: choices.clone(),
                }
            }
            (value, current) => {
                return Err(format!(
                    "{} does not fit a parameter of kind {}",
                    serde_json::to_string(value).unwrap_or_default(),
                    current.kind_name()
                ));
            }
        })
    }
}

/// What the window tells the server.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FromPreview {
    /// The material compiled and is shown; `shader` says what changed.
    Compiled {
        material: String,
        shader: ShaderChange,
    },
    /// The material does not compile; the window keeps its last image.
    Error { material: String, message: String },
    /// A screenshot was saved (or `error` says why not), with the mean
    /// linear colour of the image's central fifth: the object.
    Screenshot {
        path: PathBuf,
        samples: u32,
        centre: [f32; 3],
        #[serde(default, skip_serializing_if = "Option::is_none")]
        error: Option<String>,
    },
    /// The window showed an update, `milliseconds` after it reached the
    /// window: an edited text's material (`edit`) in the first frame after
    /// it and again in the first frame where every pixel has a sample of
    /// it (`whole`), or a parameter set (`parameter`) in the next frame.
    Frame {
        material: String,
        cause: FrameCause,
        milliseconds: f64,
        /// Whether every pixel of the frame has a sample of the update.
        whole: bool,
    },
    /// Write this value into the source as the parameter's default: the
    /// user moved it in the panel with write-back on.
    WriteBack {
        material: String,
        parameter: String,
        value: PanelValue,
    },
}

/// What a [`FromPreview::Frame`] showed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameCause {
    /// A new compile of the editor's texts.
    Edit,
    /// A parameter set in the panel or by `set_parameter`.
    Parameter,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShaderChange {
    /// A new shader: the material's code changed.
    Rebuilt,
    /// Only parameter values (defaults) changed: a new parameter buffer.
    Parameters,
    /// Nothing the window shows changed.
    Unchanged,
}

#[derive(Deserialize, Serialize)]
struct Envelope<T> {
    protocol: u32,
    #[serde(flatten)]
    message: T,
}

/// One message as a line, without its newline.
pub fn encode<T: Serialize>(message: &T) -> String {
    serde_json::to_string(&Envelope {
        protocol: PROTOCOL,
        message,
    })
    .expect("messages serialize")
}

/// A line as a message, or why it is none.
pub fn decode<T: for<'de> Deserialize<'de>>(line: &str) -> Result<T, String> {
    let value: serde_json::Value =
        serde_json::from_str(line).map_err(|error| format!("not JSON: {error}"))?;
    match value.get("protocol").and_then(|v| v.as_u64()) {
        Some(version) if version == u64::from(PROTOCOL) => {}
        Some(version) => {
            return Err(format!(
                "protocol {version}, but this mdl-preview speaks protocol {PROTOCOL}"
            ));
        }
        None => return Err("no protocol version".to_string()),
    }
    serde_json::from_value::<Envelope<T>>(value)
        .map(|envelope| envelope.message)
        .map_err(|error| format!("not a message: {error}"))
}

/// What the window shows next.
#[derive(Clone, Debug, PartialEq)]
pub enum Update {
    /// A new material to show, and how it differs from the last.
    Material {
        /// The module file and the material's name in it.
        module: PathBuf,
        name: String,
        material: Box<Material>,
        shader: ShaderChange,
    },
    /// The text does not compile: the message, rendered with its lines.
    Error(String),
    /// Come to the front.
    Raise,
    /// Save the render once it has this many samples per pixel.
    Screenshot { path: PathBuf, samples: u32 },
    /// Set a parameter as the panel would.
    SetParameter {
        parameter: String,
        value: PanelValue,
    },
    /// Turn write-back on or off.
    WriteBack(bool),
    /// The server is gone: close.
    Close,
}

/// The module and material shown, the workspace they compile in, and the
/// last material that compiled.
pub struct Session {
    include: Vec<PathBuf>,
    module: PathBuf,
    material: String,
    workspace: mdl_loader::Workspace,
    /// The editor's texts, by canonical path, kept across workspace loads.
    documents: HashMap<PathBuf, String>,
    shown: Option<Material>,
}

impl Session {
    /// Loads the workspace of `module` from its search paths.
    pub fn open(
        include: Vec<PathBuf>,
        module: PathBuf,
        material: String,
    ) -> Result<Session, String> {
        let workspace = load_workspace(&include, &module)?;
        Ok(Session {
            include,
            module,
            material,
            workspace,
            documents: HashMap::new(),
            shown: None,
        })
    }

    /// The material last shown, if one compiled.
    pub fn shown(&self) -> Option<&Material> {
        self.shown.as_ref()
    }

    pub fn material_name(&self) -> &str {
        &self.material
    }

    /// Applies a message; whether the material must be compiled again.
    pub fn apply(&mut self, message: ToPreview) -> Result<bool, String> {
        match message {
            ToPreview::Document { path, text } => {
                let path = canonical(&path);
                self.workspace.set_text(&path, text.clone())?;
                self.documents.insert(path, text);
                Ok(true)
            }
            ToPreview::DocumentClosed { path } => {
                let path = canonical(&path);
                if self.documents.remove(&path).is_some() {
                    self.workspace.reload(&path)?;
                }
                Ok(true)
            }
            ToPreview::Show {
                module, material, ..
            } => {
                let module = canonical(&module);
                if module != self.module {
                    // Another module may lie on other search roots.
                    let mut workspace = load_workspace(&self.include, &module)?;
                    for (path, text) in &self.documents {
                        // Documents outside this workspace's roots do not
                        // matter to it.
                        let _ = workspace.set_text(path, text.clone());
                    }
                    self.workspace = workspace;
                    self.module = module;
                }
                let changed = material != self.material;
                self.material = material;
                Ok(changed)
            }
            ToPreview::Start => Ok(true),
            // The window's business, not the texts'.
            ToPreview::Screenshot { .. }
            | ToPreview::SetParameter { .. }
            | ToPreview::WriteBack { .. } => Ok(false),
        }
    }

    /// Compiles the material from the current texts.
    pub fn compile(&mut self) -> Update {
        let module = self.module.to_string_lossy().into_owned();
        let compiled = self
            .workspace
            .module(&module)
            .map_err(LoadError::Workspace)
            .and_then(|file| mdl_source::compile_in(&self.workspace, file, Some(&self.material)));
        let loaded = match compiled {
            Ok(loaded) => loaded,
            Err(LoadError::Workspace(message)) | Err(LoadError::Compile(message)) => {
                return Update::Error(message);
            }
        };
        let material = loaded.compiled.material;
        let shader = match &self.shown {
            Some(shown) if *shown == material => ShaderChange::Unchanged,
            Some(shown) if same_code(shown, &material) => ShaderChange::Parameters,
            _ => ShaderChange::Rebuilt,
        };
        self.shown = Some(material.clone());
        Update::Material {
            module: self.module.clone(),
            name: self.material.clone(),
            material: Box::new(material),
            shader,
        }
    }
}

/// Whether two materials differ in their parameters' values at most: the
/// shader of one renders the other with the other's parameter buffer.
pub fn same_code(a: &Material, b: &Material) -> bool {
    if a.parameters.len() != b.parameters.len() {
        return false;
    }
    let mut b_with_a_values = b.clone();
    for (parameter, from) in b_with_a_values.parameters.iter_mut().zip(&a.parameters) {
        parameter.value = from.value.clone();
    }
    b_with_a_values == *a
}

fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

fn load_workspace(include: &[PathBuf], module: &Path) -> Result<mdl_loader::Workspace, String> {
    mdl_loader::load(&mdl_loader::LoadOptions {
        include: include.to_vec(),
        paths: vec![module.to_path_buf()],
    })
}

/// Reads the server's messages from `input` until `start` (the documents
/// open when the window was asked for), applying them to the session.
pub fn read_until_start(session: &mut Session, input: &mut impl BufRead) -> Result<(), String> {
    let mut line = String::new();
    loop {
        line.clear();
        let read = input
            .read_line(&mut line)
            .map_err(|error| format!("cannot read the live link: {error}"))?;
        if read == 0 {
            return Err("the live link ended before `start`".to_string());
        }
        match decode::<ToPreview>(line.trim_end()) {
            Ok(ToPreview::Start) => return Ok(()),
            Ok(message) => {
                if let Err(error) = session.apply(message) {
                    eprintln!("mdl-preview: {error}");
                }
            }
            Err(error) => eprintln!("mdl-preview: a message of the live link is refused: {error}"),
        }
    }
}

/// What the window reports on its output for an update, if anything.
pub fn report(update: &Update, material: &str) -> Option<FromPreview> {
    match update {
        Update::Material { shader, .. } => Some(FromPreview::Compiled {
            material: material.to_string(),
            shader: *shader,
        }),
        Update::Error(message) => Some(FromPreview::Error {
            material: material.to_string(),
            message: message.clone(),
        }),
        Update::Raise
        | Update::Close
        | Update::Screenshot { .. }
        | Update::SetParameter { .. }
        | Update::WriteBack(_) => None,
    }
}

/// How long a value moved in the panel rests before it is written back.
pub const WRITE_BACK_REST: std::time::Duration = std::time::Duration::from_millis(300);

/// The parameters moved in the panel and not yet written back. A value is
/// written once it has rested for [`WRITE_BACK_REST`] with no pointer
/// button held, so that dragging a slider or a colour is one edit in the
/// editor (one undo), not one a frame.
#[derive(Debug, Default)]
pub struct PendingWriteBack {
    moved: std::collections::BTreeMap<usize, std::time::Instant>,
}

impl PendingWriteBack {
    /// The parameter at `index` was moved at `at`.
    pub fn moved(&mut self, index: usize, at: std::time::Instant) {
        self.moved.insert(index, at);
    }

    /// The parameters to write back now, taken from the pending ones: all
    /// of them once the last move has rested and no button is `held`.
    pub fn due(&mut self, now: std::time::Instant, held: bool) -> Vec<usize> {
        let rested = self
            .moved
            .values()
            .all(|&at| now.saturating_duration_since(at) >= WRITE_BACK_REST);
        if held || !rested {
            return Vec::new();
        }
        std::mem::take(&mut self.moved).into_keys().collect()
    }

    pub fn is_empty(&self) -> bool {
        self.moved.is_empty()
    }

    pub fn clear(&mut self) {
        self.moved.clear();
    }
}

/// Writes a report as one line of `output`.
pub fn write_report(output: &mut impl Write, report: &FromPreview) {
    let _ = writeln!(output, "{}", encode(report));
    let _ = output.flush();
}

/// Follows the server's messages on threads of their own until the input
/// ends: each burst of messages (all those already written) is applied and
/// compiled once, and the outcome sent to the window and reported on
/// `output`. At the end of input (the server is gone) the window closes.
pub fn follow(
    mut session: Session,
    input: impl BufRead + Send + 'static,
    mut output: impl Write + Send + 'static,
    updates: mpsc::Sender<Update>,
) {
    let (lines, received) = mpsc::channel::<String>();
    std::thread::spawn(move || {
        for line in input.lines() {
            let Ok(line) = line else { break };
            if lines.send(line).is_err() {
                break;
            }
        }
    });
    std::thread::spawn(move || {
        while let Ok(first) = received.recv() {
            let mut burst = vec![first];
            burst.extend(received.try_iter());
            let mut recompile = false;
            for line in burst {
                let message = match decode::<ToPreview>(&line) {
                    Ok(message) => message,
                    Err(error) => {
                        eprintln!("mdl-preview: a message of the live link is refused: {error}");
                        continue;
                    }
                };
                let for_the_window = match &message {
                    ToPreview::Screenshot { path, samples } => Some(Update::Screenshot {
                        path: path.clone(),
                        samples: *samples,
                    }),
                    ToPreview::SetParameter { parameter, value } => Some(Update::SetParameter {
                        parameter: parameter.clone(),
                        value: value.clone(),
                    }),
                    ToPreview::WriteBack { enabled } => Some(Update::WriteBack(*enabled)),
                    _ => None,
                };
                if let Some(update) = for_the_window {
                    if updates.send(update).is_err() {
                        return;
                    }
                    continue;
                }
                let raise = matches!(message, ToPreview::Show { raise: true, .. });
                match session.apply(message) {
                    Ok(changed) => recompile |= changed,
                    Err(error) => eprintln!("mdl-preview: {error}"),
                }
                if raise && updates.send(Update::Raise).is_err() {
                    return;
                }
            }
            if !recompile {
                continue;
            }
            let update = session.compile();
            if let Some(report) = report(&update, session.material_name()) {
                write_report(&mut output, &report);
            }
            if updates.send(update).is_err() {
                return;
            }
        }
        let _ = updates.send(Update::Close);
    });
}
