//! The properties the fuzz targets hold every input to, as plain functions
//! of bytes: never a panic (nor a hang, nor runaway memory, which
//! libFuzzer's limits catch), answers that stay inside the text they speak
//! of, and WGSL that validates wherever the compiler says it compiled.
//!
//! `fuzz/` (cargo-fuzz, on the nightly toolchain) calls [`run`] with each
//! target's name; `tests/regressions.rs` replays, on stable, every input
//! kept under `fuzzing/regressions/<target>/`, and `scripts/fuzz.sh`
//! seeds the targets from the corpus and runs them.

pub mod analysis;
mod input;
pub mod lsp;
pub mod preview;
pub mod readers;
mod workspace;

/// A target's property: it panics where the input breaks it.
pub type Property = fn(&[u8]);

/// Every target: its name (the cargo-fuzz target's and its regression
/// folder's) and the property it checks.
pub const TARGETS: &[(&str, Property)] = &[
    ("analysis", analysis::parse_analyse_and_query),
    ("lsp_messages", lsp::message_sequence),
    ("lsp_framing", lsp::framing),
    ("archive", readers::archive),
    ("resource_heads", readers::resource_heads),
    ("mbsdf", readers::mbsdf),
    ("ies", readers::ies),
    ("image", readers::image),
    ("gltf", readers::gltf),
    ("material_json", preview::material_json),
    ("compiler", preview::compiler),
];

/// Runs the target `name` on `data`.
///
/// # Panics
/// Where the input breaks the target's property, and for an unknown name.
pub fn run(name: &str, data: &[u8]) {
    let (_, target) = TARGETS
        .iter()
        .find(|(target, _)| *target == name)
        .unwrap_or_else(|| panic!("no fuzz target `{name}`"));
    target(data);
}
