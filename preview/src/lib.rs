//! Physically based preview rendering of MDL materials.
//!
//! [`reference`](mod@reference) holds CPU reference models of the elemental distribution
//! functions, modifiers and combiners of MDL 1.4 section 21, with statistical
//! tests. They are the ground truth the GPU (WGSL) versions are compared against.

pub mod reference;
