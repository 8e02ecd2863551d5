//! Images of `texture_2d` values (20.3): read through the `image` crate
//! (PNG, JPEG, EXR, HDR; 8-bit, 16-bit and float), decoded to linear RGBA
//! by their gamma mode, and scaled down to what the preview needs.

use image::{DynamicImage, imageops::FilterType};

use crate::material::{Gamma, TextureFile};

/// The longest side a texture keeps: larger images are scaled down (a
/// 1024² RGBA float image is 16 MiB of the measured data buffer).
pub const MAX_SIDE: u32 = 1024;

/// The largest texture file read: beyond any image the preview scales
/// down to [`MAX_SIDE`].
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// A decoded texture: linear RGBA rows from the top of the image.
#[derive(Clone, Debug, PartialEq)]
pub struct Texels {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<[f32; 4]>,
}

/// Reads and decodes a single image's file.
pub fn load(texture: &TextureFile) -> Result<Texels, String> {
    load_file(&texture.path, texture.gamma, MAX_SIDE)
}

/// The longest side each tile of a uv-tileset of `count` tiles keeps: all
/// together hold about the texels of one image of [`MAX_SIDE`].
pub fn tile_side(count: usize) -> u32 {
    let per_row = (count.max(1) as f64).sqrt().ceil() as u32;
    (MAX_SIDE / per_row).max(16)
}

/// Reads and decodes an image file, scaled down to `max_side`.
pub fn load_file(path: &str, gamma: Gamma, max_side: u32) -> Result<Texels, String> {
    let metadata = std::fs::metadata(path).map_err(|error| format!("{path}: {error}"))?;
    // A FIFO or a device would block or never end.
    if !metadata.is_file() {
        return Err(format!("{path}: not a regular file"));
    }
    if metadata.len() > MAX_FILE_BYTES {
        return Err(format!(
            "{path}: the file has {} bytes, more than the {} MiB a texture may have",
            metadata.len(),
            MAX_FILE_BYTES >> 20
        ));
    }
    let bytes = std::fs::read(path).map_err(|error| format!("{path}: {error}"))?;
    read_within(&bytes, gamma, max_side).map_err(|error| format!("{path}: {error}"))
}

/// Decodes an image file's bytes, its format told by its contents.
pub fn read(bytes: &[u8], gamma: Gamma) -> Result<Texels, String> {
    read_within(bytes, gamma, MAX_SIDE)
}

fn read_within(bytes: &[u8], gamma: Gamma, max_side: u32) -> Result<Texels, String> {
    let image = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|error| error.to_string())?
        .decode()
        .map_err(|error| error.to_string())?;
    Ok(decode_within(image, gamma, max_side))
}

/// The image as linear RGBA: sRGB-decoded where the gamma mode says so,
/// or by default for integer formats (20.3, `gamma_default`).
pub fn decode(image: DynamicImage, gamma: Gamma) -> Texels {
    decode_within(image, gamma, MAX_SIDE)
}

/// As [`decode`], scaled down to `max_side`.
pub fn decode_within(image: DynamicImage, gamma: Gamma, max_side: u32) -> Texels {
    let floating = matches!(
        image,
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_)
    );
    let srgb = match gamma {
        Gamma::Srgb => true,
        Gamma::Linear => false,
        Gamma::Default => !floating,
    };
    let image = if image.width().max(image.height()) > max_side {
        image.resize(max_side, max_side, FilterType::Triangle)
    } else {
        image
    };
    let rgba = image.into_rgba32f();
    let (width, height) = rgba.dimensions();
    let texels = rgba
        .pixels()
        .map(|pixel| {
            let [r, g, b, a] = pixel.0;
            if srgb {
                [srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b), a]
            } else {
                [r, g, b, a]
            }
        })
        .collect();
    Texels {
        width,
        height,
        rgba: texels,
    }
}

/// The inverse of the sRGB transfer function (IEC 61966-2-1).
pub fn srgb_to_linear(encoded: f32) -> f32 {
    if encoded <= 0.040_45 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_modes_decode_8_bit_and_float_images() {
        // Section 20.3: gamma_default is sRGB for 8-bit images, linear
        // for floating-point ones.
        let grey = DynamicImage::ImageRgb8(image::RgbImage::from_pixel(2, 1, image::Rgb([128; 3])));
        let srgb = decode(grey.clone(), Gamma::Default);
        assert!(
            (srgb.rgba[0][0] - 0.2158605).abs() < 1e-5,
            "{:?}",
            srgb.rgba[0]
        );
        assert_eq!(srgb.rgba[0][3], 1.0);
        let linear = decode(grey, Gamma::Linear);
        assert!((linear.rgba[0][0] - 128.0 / 255.0).abs() < 1e-6);
        let float =
            DynamicImage::ImageRgb32F(image::Rgb32FImage::from_pixel(1, 1, image::Rgb([0.5; 3])));
        assert_eq!(decode(float.clone(), Gamma::Default).rgba[0][0], 0.5);
        assert!((decode(float, Gamma::Srgb).rgba[0][0] - 0.2140411).abs() < 1e-5);
    }

    #[test]
    fn large_images_are_scaled_down_and_missing_files_are_errors() {
        let big = DynamicImage::ImageLuma8(image::GrayImage::new(4096, 512));
        let texels = decode(big, Gamma::Default);
        assert_eq!((texels.width, texels.height), (MAX_SIDE, MAX_SIDE / 8));
        let missing = TextureFile::image("/no/such/texture.png", Gamma::Default);
        assert!(load(&missing).unwrap_err().contains("/no/such/texture.png"));
    }
}
