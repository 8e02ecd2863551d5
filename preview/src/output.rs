//! From linear radiance to a file: exposure, tone mapping (a filmic curve,
//! or none) and sRGB encoding for PNG; linear values for EXR.

use std::path::Path;

use crate::render::Rendered;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToneMap {
    /// The ACES fit of Narkowicz (2015).
    Filmic,
    /// Clamped to [0, 1].
    None,
}

/// The sRGB transfer function (IEC 61966-2-1).
fn srgb(linear: f32) -> f32 {
    let v = linear.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

fn filmic(x: f32) -> f32 {
    let x = x.max(0.0);
    (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)
}

/// One pixel as 8-bit sRGB.
pub fn display(rgb: [f32; 3], exposure: f32, tone_map: ToneMap) -> [u8; 3] {
    let scale = 2f32.powf(exposure);
    rgb.map(|channel| {
        let exposed = channel * scale;
        let mapped = match tone_map {
            ToneMap::Filmic => filmic(exposed),
            ToneMap::None => exposed,
        };
        (srgb(mapped) * 255.0 + 0.5) as u8
    })
}

/// The kinds of image a render is written as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Tone mapped and sRGB encoded, 8 bits a channel.
    Png,
    /// Linear radiance, 32-bit floats.
    Exr,
}

/// The format `path` names by its extension, where its directory exists:
/// checked before a render, so that a long one is not thrown away at the
/// end.
pub fn destination(path: &Path) -> Result<Format, String> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match extension.as_deref() {
        Some("png") => Format::Png,
        Some("exr") => Format::Exr,
        _ => return Err(format!("{}: write .png or .exr", path.display())),
    };
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(format!(
            "cannot write {}: there is no directory {}",
            path.display(),
            dir.display()
        )),
        _ => Ok(format),
    }
}

/// Writes the render: `.png` tone mapped and sRGB encoded, `.exr` linear
/// (where exposure and tone mapping do not apply).
pub fn write(
    rendered: &Rendered,
    path: &Path,
    exposure: f32,
    tone_map: ToneMap,
) -> Result<(), String> {
    // Encoded in memory and written in one call, so that a failed write
    // (a full disk) is reported: a buffered writer's last flush is not.
    let mut encoded = std::io::Cursor::new(Vec::new());
    let result = match destination(path)? {
        Format::Png => {
            let bytes: Vec<u8> = rendered
                .pixels
                .iter()
                .flat_map(|pixel| display(*pixel, exposure, tone_map))
                .collect();
            image::RgbImage::from_raw(rendered.width, rendered.height, bytes)
                .ok_or("the image has the wrong size")?
                .write_to(&mut encoded, image::ImageFormat::Png)
        }
        Format::Exr => {
            let values: Vec<f32> = rendered.pixels.iter().flatten().copied().collect();
            image::Rgb32FImage::from_raw(rendered.width, rendered.height, values)
                .ok_or("the image has the wrong size")?
                .write_to(&mut encoded, image::ImageFormat::OpenExr)
        }
    };
    result.map_err(|error| format!("cannot encode {}: {error}", path.display()))?;
    std::fs::write(path, encoded.into_inner())
        .map_err(|error| format!("cannot write {}: {error}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encodes_black_white_and_middle_grey() {
        assert_eq!(display([0.0; 3], 0.0, ToneMap::None), [0, 0, 0]);
        assert_eq!(display([1.0; 3], 0.0, ToneMap::None), [255, 255, 255]);
        // 18% grey is about 118 in sRGB.
        assert_eq!(display([0.18; 3], 0.0, ToneMap::None), [118, 118, 118]);
        // One stop of exposure doubles the linear value.
        assert_eq!(display([0.09; 3], 1.0, ToneMap::None), [118, 118, 118]);
        // The filmic curve compresses highlights below white.
        assert!(display([4.0; 3], 0.0, ToneMap::Filmic)[0] < 255);
    }

    #[test]
    fn a_destination_is_checked_before_rendering() {
        assert_eq!(destination(Path::new("ball.PNG")), Ok(Format::Png));
        assert_eq!(destination(Path::new("ball.exr")), Ok(Format::Exr));
        let error = destination(Path::new("ball.bmp")).unwrap_err();
        assert!(error.contains("write .png or .exr"), "{error}");
        let error = destination(Path::new("/no/such/directory/ball.png")).unwrap_err();
        assert!(error.contains("no directory /no/such/directory"), "{error}");
    }
}
