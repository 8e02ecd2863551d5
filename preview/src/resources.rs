//! The measured data a material reads (MBSDF measurements, 21.1.4 and
//! Appendix B; IES light profiles, 21.2) and its textures (20.3), read and
//! packed into the one
//! storage buffer `measured_data` of the integrator.
//!
//! Layout: a header of eight 32-bit words per resource, in the order of
//! [`Material::resources`] (the generated code addresses resource `k` at
//! `8 k`), stored as the bits of `f32`s; then the tables. A measurement's
//! header is `struct MeasuredTable` of `shaders/measured.wgsl` (its
//! multiplier is the material's, set by the generated code); a profile's
//! is its table's offset and resolution; a texture's its texels' offset,
//! width, height and 1 (0 for an invalid texture), the texels RGBA floats
//! row by row from the image's top, or for a uv-tileset the tile table's
//! offset, the tile counts along u and v, 2 and the first tile's index
//! (`pack_tileset`). Offsets count floats from the start of
//! the buffer.
//!
//! `builtin:NAME` names data made in code, so that built-in materials need
//! no files: `builtin:tabulated-ggx` (the reference GGX model of roughness
//! 0.3 and a copper tint, sampled on the MBSDF grid) and
//! `builtin:downlight` (an IES profile falling off as cos⁴ to 90°).
//! [`INVALID`] names an invalid resource: a measurement without parts (a
//! black BSDF), a profile that emits nothing.

use std::sync::Arc;

use crate::material::{Material, Resource};
use crate::measured::LightProfile;
use crate::measured::mbsdf::{Channels, Mbsdf, MbsdfPart};
use crate::reference::measured::MeasuredBsdf;
use crate::wgsl_constants::{RESOURCE_HEADER_WORDS, TEXTURE_SINGLE, TEXTURE_TILESET};

/// The path of an invalid measurement or light profile: the MDL host
/// takes a file it cannot read as one (`invalidate_unreadable`), as it
/// does an unreadable texture (20.3).
pub const INVALID: &str = "builtin:invalid";

/// Words per resource header.
pub const HEADER_WORDS: usize = RESOURCE_HEADER_WORDS as usize;

/// The resolution a light profile is resampled to (θ from 0 to π, φ over
/// the circle).
pub const PROFILE_THETA_STEPS: usize = 181;
pub const PROFILE_PHI_STEPS: usize = 360;

/// The contents of `measured_data` for `material`: at least one float, as
/// a GPU buffer cannot be empty.
pub fn measured_data(material: &Material) -> Result<Vec<f32>, String> {
    let resources = material.resources();
    let mut data = vec![0.0f32; (resources.len() * HEADER_WORDS).max(1)];
    for (index, resource) in resources.iter().enumerate() {
        let header = index * HEADER_WORDS;
        let base = data.len() as u32;
        match resource {
            // Without parts (a header of zeros) a measurement is black.
            Resource::Measurement { path, .. } if path == INVALID => {}
            Resource::Measurement { path, mode } => {
                let measurement = load_measurement(path)?;
                let model = MeasuredBsdf::new(&measurement, 1.0, *mode)
                    .map_err(|error| format!("{path}: {error}"))?;
                let (table, tables) = model.gpu_table(base);
                let words: [u32; HEADER_WORDS] = bytemuck::cast(table);
                for (slot, word) in words.iter().enumerate() {
                    data[header + slot] = f32::from_bits(*word);
                }
                data.extend_from_slice(&tables);
            }
            Resource::Profile { path } => {
                let (table, words) = if path == INVALID {
                    // The smallest table light_profile_eval reads, dark.
                    (vec![0.0; 2], [base, 2, 1])
                } else {
                    let profile = load_profile(path)?;
                    let table = profile.gpu_table(PROFILE_THETA_STEPS, PROFILE_PHI_STEPS);
                    (
                        table,
                        [base, PROFILE_THETA_STEPS as u32, PROFILE_PHI_STEPS as u32],
                    )
                };
                for (slot, word) in words.iter().enumerate() {
                    data[header + slot] = f32::from_bits(*word);
                }
                data.extend_from_slice(&table);
            }
            // A texture that cannot be read is invalid: its header says so
            // and its lookups return 0 (20.3); the compiler warned of it.
            Resource::Texture(texture) if !texture.tiles.is_empty() => {
                pack_tileset(&mut data, header, texture);
            }
            Resource::Texture(texture) => {
                if let Ok(texels) = crate::texture::load(texture) {
                    let words = [base, texels.width, texels.height, TEXTURE_SINGLE];
                    for (slot, word) in words.iter().enumerate() {
                        data[header + slot] = f32::from_bits(*word);
                    }
                    data.extend(texels.rgba.iter().flatten());
                }
            }
        }
        if data.len() > u32::MAX as usize / 2 {
            return Err("the material's measured data is too large".to_string());
        }
    }
    Ok(data)
}

/// Replaces the path of each measurement and light profile of `material`
/// that cannot be read by [`INVALID`], and says why for each, once.
pub fn invalidate_unreadable(material: &mut Material) -> Vec<String> {
    let mut unreadable: std::collections::BTreeMap<String, String> = Default::default();
    for resource in material.resources() {
        let failure = match &resource {
            Resource::Measurement { path, .. } if path != INVALID => {
                load_measurement(path).err().map(|error| (path, error))
            }
            Resource::Profile { path } if path != INVALID => {
                load_profile(path).err().map(|error| (path, error))
            }
            _ => None,
        };
        if let Some((path, error)) = failure {
            unreadable.insert(path.clone(), error);
        }
    }
    material.visit_resource_paths(&mut |path| {
        if unreadable.contains_key(path.as_str()) {
            *path = INVALID.to_string();
        }
    });
    unreadable
        .into_iter()
        .map(|(path, error)| {
            let error = error
                .strip_prefix(&format!("{path}: "))
                .unwrap_or(&error)
                .to_string();
            format!(
                "warning: {path}: {error}\n  = note: it is taken as an invalid resource: a measured BSDF of it is black, a light profile emits nothing"
            )
        })
        .collect()
}

/// The most tiles a uv-tileset's index range may span: a table entry each.
const MAX_TILE_SLOTS: i64 = 1 << 16;

/// A uv-tileset (2.3): the header names its tile table, the count of
/// tiles along u and v from its first tile's (u, v) index; the table
/// holds each tile's texels' offset, width, height and validity, row by
/// row. A tile whose file cannot be read is a tile that does not exist
/// (its lookups are 0); a range of tiles too wide is an invalid texture.
fn pack_tileset(data: &mut Vec<f32>, header: usize, texture: &crate::material::TextureFile) {
    let low_u = texture.tiles.iter().map(|tile| tile.u).min().unwrap_or(0);
    let low_v = texture.tiles.iter().map(|tile| tile.v).min().unwrap_or(0);
    let high_u = texture.tiles.iter().map(|tile| tile.u).max().unwrap_or(0);
    let high_v = texture.tiles.iter().map(|tile| tile.v).max().unwrap_or(0);
    let count_u = i64::from(high_u) - i64::from(low_u) + 1;
    let count_v = i64::from(high_v) - i64::from(low_v) + 1;
    if count_u * count_v > MAX_TILE_SLOTS {
        return;
    }
    let table = data.len();
    data.resize(table + 4 * (count_u * count_v) as usize, 0.0);
    let words = [
        table as u32,
        count_u as u32,
        count_v as u32,
        TEXTURE_TILESET,
        low_u as u32,
        low_v as u32,
    ];
    for (slot, word) in words.iter().enumerate() {
        data[header + slot] = f32::from_bits(*word);
    }
    let side = crate::texture::tile_side(texture.tiles.len());
    for tile in &texture.tiles {
        let Ok(texels) = crate::texture::load_file(&tile.path, texture.gamma, side) else {
            continue;
        };
        let index = (i64::from(tile.v - low_v) * count_u + i64::from(tile.u - low_u)) as usize;
        let entry = [data.len() as u32, texels.width, texels.height, 1];
        for (slot, word) in entry.iter().enumerate() {
            data[table + 4 * index + slot] = f32::from_bits(*word);
        }
        data.extend(texels.rgba.iter().flatten());
    }
}

/// An MBSDF measurement from its file or by its built-in name.
pub fn load_measurement(path: &str) -> Result<Mbsdf, String> {
    if let Some(name) = path.strip_prefix("builtin:") {
        return match name {
            "tabulated-ggx" => Ok(tabulated_ggx()),
            _ => Err(format!(
                "no built-in measurement `{name}` (there is `tabulated-ggx`)"
            )),
        };
    }
    let bytes = read_data_file(path)?;
    Mbsdf::parse(&bytes).map_err(|error| format!("{path}: {error}"))
}

/// A light profile from its IES file or by its built-in name.
pub fn load_profile(path: &str) -> Result<Arc<LightProfile>, String> {
    let text = if let Some(name) = path.strip_prefix("builtin:") {
        match name {
            "downlight" => downlight_ies(),
            _ => {
                return Err(format!(
                    "no built-in light profile `{name}` (there is `downlight`)"
                ));
            }
        }
    } else {
        let bytes = read_data_file(path)?;
        // IES files are ASCII in practice; other bytes are kept as they are.
        String::from_utf8_lossy(&bytes).into_owned()
    };
    LightProfile::parse(&text)
        .map(Arc::new)
        .map_err(|error| format!("{path}: {error}"))
}

/// The most bytes a measurement or light profile file may hold.
const MAX_DATA_FILE_BYTES: u64 = 1 << 30;

/// The bytes of a measured data file: a regular file (not a FIFO or a
/// device such as `/dev/zero`, which would block or never end) of at most
/// [`MAX_DATA_FILE_BYTES`].
fn read_data_file(path: &str) -> Result<Vec<u8>, String> {
    let metadata = std::fs::metadata(path).map_err(|error| format!("{path}: {error}"))?;
    if !metadata.is_file() {
        return Err(format!("{path}: not a regular file"));
    }
    if metadata.len() > MAX_DATA_FILE_BYTES {
        return Err(format!(
            "{path}: {} bytes, more than the {MAX_DATA_FILE_BYTES} a measured data file may hold",
            metadata.len()
        ));
    }
    std::fs::read(path).map_err(|error| format!("{path}: {error}"))
}

/// The reference GGX model (roughness 0.3, a copper tint) sampled on a
/// 32 × 32 × 32 MBSDF grid: a measurement whose truth is known.
pub fn tabulated_ggx() -> Mbsdf {
    use crate::reference::{Bsdf, Rgb, Vec3};
    let model = crate::reference::microfacet::Microfacet::ggx_smith(
        0.3,
        0.3,
        Rgb::new(0.95, 0.64, 0.54),
        crate::reference::ScatterMode::ScatterReflect,
        1.5,
    );
    let (n_theta, n_phi) = (32usize, 32usize);
    let angle = |i: usize, n: usize, range: f32| i as f32 / (n - 1) as f32 * range;
    let mut values = Vec::with_capacity(n_theta * n_theta * n_phi * 3);
    for i_in in 0..n_theta {
        let theta_in = angle(i_in, n_theta, std::f32::consts::FRAC_PI_2);
        for i_out in 0..n_theta {
            let theta_out = angle(i_out, n_theta, std::f32::consts::FRAC_PI_2);
            for i_phi in 0..n_phi {
                let phi = angle(i_phi, n_phi, std::f32::consts::PI);
                let wi = Vec3::from_spherical(theta_in.cos(), 0.0);
                let wo = Vec3::from_spherical(theta_out.cos(), phi);
                // The file holds f, the model f·|cos θi|.
                let value = model.eval(wo, wi) * (1.0 / wi.z.max(1e-3));
                values.extend_from_slice(&[value.r, value.g, value.b]);
            }
        }
    }
    Mbsdf {
        meta: vec![("description".to_string(), "tabulated GGX".to_string())],
        reflection: Some(MbsdfPart {
            channels: Channels::Rgb,
            n_theta,
            n_phi,
            values,
            clamped_negative: 0,
        }),
        transmission: None,
    }
}

/// An IES LM-63-2002 profile of a downlight: `1000 cos⁴ γ` candela from the
/// nadir to 90°, rotationally symmetric.
fn downlight_ies() -> String {
    let angles: Vec<f64> = (0..=18).map(|i| f64::from(i) * 5.0).collect();
    let candela: Vec<String> = angles
        .iter()
        .map(|a| format!("{:.3}", 1000.0 * a.to_radians().cos().max(0.0).powi(4)))
        .collect();
    let angles: Vec<String> = angles.iter().map(|a| format!("{a}")).collect();
    format!(
        "IESNA:LM-63-2002\n[TEST] built-in\n[MANUFAC] mdl-preview\n[LUMINAIRE] downlight, cos^4\nTILT=NONE\n1 -1 1 {} 1 1 2 0 0 0\n1 1 0\n{}\n0\n{}\n",
        angles.len(),
        angles.join(" "),
        candela.join(" ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_data_parses_and_packs() {
        let profile = load_profile("builtin:downlight").unwrap();
        assert!((profile.intensity(0.0, 0.0) - 1000.0).abs() < 1e-3);
        assert!((profile.intensity(std::f32::consts::FRAC_PI_3, 1.0) - 62.5).abs() < 1.0);
        assert_eq!(profile.intensity(2.0, 0.0), 0.0);
        let measurement = tabulated_ggx();
        assert!(
            MeasuredBsdf::new(
                &measurement,
                1.0,
                crate::reference::ScatterMode::ScatterReflect
            )
            .is_ok()
        );
        assert!(
            load_measurement("builtin:nothing")
                .unwrap_err()
                .contains("tabulated-ggx")
        );
        assert!(
            load_profile("/no/such/file.ies")
                .unwrap_err()
                .contains("/no/such/file.ies")
        );
        // Issue: hardening, point 6: a device is not read until memory
        // runs out.
        assert!(
            load_measurement("/dev/zero")
                .unwrap_err()
                .contains("not a regular file")
        );
        assert!(
            load_profile("/dev/zero")
                .unwrap_err()
                .contains("not a regular file")
        );
    }
}
