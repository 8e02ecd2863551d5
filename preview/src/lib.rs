//! `mdl-preview`: a physically based path tracer for MDL materials on wgpu.
//! A material is built directly in the model of `material` (in Rust, from
//! `builtins`, or from JSON); `codegen` turns its distribution functions
//! (MDL 1.4 section 21) into WGSL, `shader` validates the integrator with
//! naga, `render` traces it on the GPU (lavapipe on machines without one),
//! and `output` writes PNG or EXR; `window` shows it with a panel of the
//! parameters that `panel` lays out. `reference` holds CPU reference models
//! of the distribution functions, modifiers and combiners of section 21,
//! with statistical tests: the ground truth the WGSL versions are held to.
//! `docs/preview.md` describes the models and what is still to come.

pub mod builtins;
pub mod codegen;
pub mod compile;
pub mod display;
pub mod environment;
pub mod gltf_mesh;
pub mod live;
pub mod material;
pub mod mdl_source;
pub mod measured;
pub mod output;
pub mod panel;
pub mod placement;
pub mod probe;
pub mod reference;
pub mod render;
pub mod resources;
pub mod scene;
pub mod shader;
pub mod texture;
mod vector;
pub mod view_memory;
pub mod wgsl_constants;
pub mod window;
