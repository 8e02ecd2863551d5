//! Measured data of MDL 1.4 section 21: BSDF measurements for
//! `df::measured_bsdf` (21.1.4) in the MBSDF format of Appendix B
//! ([`mbsdf`]), and light profiles for `df::measured_edf` (21.2) in the IES
//! LM-63 format ([`ies`]).
//!
//! Both parsers take untrusted input: every failure is a [`MeasuredError`]
//! naming where in the input it happened (a byte offset for the binary
//! MBSDF, a line for the text IES), never a panic, and no size read from a
//! header is allocated before the data it announces has been found to be
//! there. `docs/preview.md` ("Measured data") describes the formats, the
//! interpolation and the GPU tables.

use std::fmt;

pub mod ies;
pub mod mbsdf;

pub use ies::LightProfile;
pub use mbsdf::{Channels, Mbsdf, MbsdfPart};

/// Where in its input a [`MeasuredError`] happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// Byte offset from the start of a binary file.
    Byte(usize),
    /// Line number (from 1) of a text file.
    Line(usize),
}

/// A malformed or unsupported measurement file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeasuredError {
    pub at: Location,
    pub message: String,
}

impl MeasuredError {
    pub(crate) fn at_byte(offset: usize, message: impl Into<String>) -> Self {
        MeasuredError {
            at: Location::Byte(offset),
            message: message.into(),
        }
    }
    pub(crate) fn at_line(line: usize, message: impl Into<String>) -> Self {
        MeasuredError {
            at: Location::Line(line),
            message: message.into(),
        }
    }
}

impl fmt::Display for MeasuredError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Location::Byte(b) => write!(f, "at byte {b}: {}", self.message),
            Location::Line(l) => write!(f, "line {l}: {}", self.message),
        }
    }
}

impl std::error::Error for MeasuredError {}

/// The corpus directory of the MDL SDK's example resources, when the
/// checkout has `../shared` next to it (tests only).
#[cfg(test)]
pub(crate) fn corpus_file(name: &str) -> Option<std::path::PathBuf> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/corpus/mdl-sdk-2019/nvidia/sdk_examples/resources")
        .join(name);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("no ../shared/corpus: {name} is missing, this test did not run");
        None
    }
}
