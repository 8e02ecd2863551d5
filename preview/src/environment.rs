//! The environment that lights the scene: an equirectangular map (loaded
//! from an HDR or EXR file, or the studio sky generated in code) with the
//! distributions that importance-sample it (a marginal over rows and a
//! conditional within each row, both weighted by the texels' luminance and
//! the rows' solid angle), packed into one buffer for the GPU.

use std::f32::consts::PI;
use std::path::Path;

use crate::vector::{dot, normalize};

/// An equirectangular environment: row 0 is the zenith (+y), u runs
/// around from -z... towards +x (see `direction`).
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    pub width: u32,
    pub height: u32,
    /// Linear RGB, row by row.
    pub texels: Vec<[f32; 3]>,
}

/// The map and its sampling distributions as one array of `f32`: the
/// texels (three each), then the marginal CDF over rows (height + 1
/// entries), then each row's conditional CDF (width + 1 entries each).
pub struct PackedEnvironment {
    pub data: Vec<f32>,
    pub marginal_offset: u32,
    pub conditional_offset: u32,
}

/// The studio sky of the integrator's built-in environment: a dim floor,
/// a brighter zenith and a bright key region up and to the right.
pub fn studio_sky(direction: [f32; 3]) -> [f32; 3] {
    let up = (direction[1] * 0.5 + 0.5).clamp(0.0, 1.0);
    let floor = [0.08, 0.08, 0.09];
    let zenith = [0.75, 0.8, 0.9];
    let key = normalize([0.6, 0.7, 0.4]);
    let k = dot(direction, key).max(0.0).powf(64.0);
    let key_colour = [6.0, 5.6, 5.0];
    [0, 1, 2].map(|c| floor[c] + (zenith[c] - floor[c]) * up + key_colour[c] * k)
}

/// The direction of texture coordinates (u, v): v = 0 is the zenith.
pub fn direction(u: f32, v: f32) -> [f32; 3] {
    let theta = v * PI;
    let phi = u * 2.0 * PI;
    [
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    ]
}

impl EnvironmentMap {
    /// The studio sky as a map.
    pub fn studio(width: u32, height: u32) -> EnvironmentMap {
        let texels = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| {
                studio_sky(direction(
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                ))
            })
            .collect();
        EnvironmentMap {
            width,
            height,
            texels,
        }
    }

    /// One colour everywhere (the white furnace).
    pub fn uniform(colour: [f32; 3]) -> EnvironmentMap {
        EnvironmentMap {
            width: 1,
            height: 1,
            texels: vec![colour],
        }
    }

    /// An equirectangular `.hdr` or `.exr` file.
    pub fn load(path: &Path) -> Result<EnvironmentMap, String> {
        let image = image::open(path)
            .map_err(|error| format!("cannot read the environment {}: {error}", path.display()))?
            .into_rgb32f();
        let (width, height) = image.dimensions();
        if width == 0 || height == 0 {
            return Err(format!("{}: the environment is empty", path.display()));
        }
        let texels = image
            .pixels()
            .map(|p| p.0.map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 }))
            .collect();
        Ok(EnvironmentMap {
            width,
            height,
            texels,
        })
    }

    /// The size of `pack`'s data in bytes.
    pub fn packed_bytes(&self) -> u64 {
        let (w, h) = (self.width as u64, self.height as u64);
        (w * h * 3 + (h + 1) + h * (w + 1)) * 4
    }

    /// The map at half its resolution each way (at least one texel): each
    /// texel the mean of those it covers (two or three a side), so that
    /// the light it gives is kept.
    pub fn halved(&self) -> EnvironmentMap {
        let (w, h) = (self.width as usize, self.height as usize);
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let span = |i: usize, n: usize, of: usize| (i * of / n)..((i + 1) * of / n);
        let mut texels = Vec::with_capacity(nw * nh);
        for y in 0..nh {
            for x in 0..nw {
                let mut sum = [0.0f32; 3];
                let mut count = 0.0;
                for sy in span(y, nh, h) {
                    for sx in span(x, nw, w) {
                        let texel = self.texels[sy * w + sx];
                        for c in 0..3 {
                            sum[c] += texel[c];
                        }
                        count += 1.0;
                    }
                }
                texels.push(sum.map(|v| v / count));
            }
        }
        EnvironmentMap {
            width: nw as u32,
            height: nh as u32,
            texels,
        }
    }

    /// The map halved until its packed form takes at most `bytes` (a GPU
    /// binds no more); `None` where it fits as it is.
    pub fn fitted(&self, bytes: u64) -> Option<EnvironmentMap> {
        if self.packed_bytes() <= bytes {
            return None;
        }
        let mut map = self.halved();
        while map.packed_bytes() > bytes && (map.width > 1 || map.height > 1) {
            map = map.halved();
        }
        Some(map)
    }

    /// The map with its distributions for the GPU.
    pub fn pack(&self) -> PackedEnvironment {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut data: Vec<f32> = self.texels.iter().flatten().copied().collect();
        let mut conditional = Vec::with_capacity(h * (w + 1));
        let mut row_weights = Vec::with_capacity(h);
        for y in 0..h {
            let sin_theta = (PI * (y as f32 + 0.5) / h as f32).sin();
            let mut cdf = vec![0.0f32; w + 1];
            for x in 0..w {
                let [r, g, b] = self.texels[y * w + x];
                // A floor keeps every direction sampleable, so that the
                // estimator stays unbiased where the map is black.
                let weight = (0.2126 * r + 0.7152 * g + 0.0722 * b).max(1e-6) * sin_theta;
                cdf[x + 1] = cdf[x] + weight;
            }
            row_weights.push(cdf[w]);
            let total = cdf[w].max(1e-30);
            conditional.extend(cdf.iter().map(|c| c / total));
        }
        let mut marginal = vec![0.0f32; h + 1];
        for y in 0..h {
            marginal[y + 1] = marginal[y] + row_weights[y];
        }
        let total = marginal[h].max(1e-30);
        let marginal_offset = data.len() as u32;
        data.extend(marginal.iter().map(|m| m / total));
        let conditional_offset = data.len() as u32;
        data.extend(conditional);
        PackedEnvironment {
            data,
            marginal_offset,
            conditional_offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Halving keeps the mean (odd sizes too), and fitting halves until
    /// the packed map is small enough, its size what `pack` makes.
    #[test]
    fn a_map_too_large_for_the_gpu_is_halved_keeping_its_light() {
        let mean = |m: &EnvironmentMap| {
            m.texels.iter().map(|t| t[1] as f64).sum::<f64>() / m.texels.len() as f64
        };
        let even = EnvironmentMap::studio(64, 32);
        let half = even.halved();
        assert_eq!((half.width, half.height), (32, 16));
        assert!((mean(&half) - mean(&even)).abs() < 1e-5 * mean(&even));
        // At an odd size some texels cover three columns or rows.
        let map = EnvironmentMap::studio(67, 33);
        let half = map.halved();
        assert_eq!((half.width, half.height), (33, 16));
        assert!(
            half.texels
                .iter()
                .flatten()
                .all(|v| v.is_finite() && *v >= 0.0)
        );
        assert_eq!(map.packed_bytes(), map.pack().data.len() as u64 * 4);
        assert!(map.fitted(map.packed_bytes()).is_none());
        let fitted = map.fitted(map.packed_bytes() / 10).unwrap();
        assert!(fitted.packed_bytes() <= map.packed_bytes() / 10);
        assert_eq!((fitted.width, fitted.height), (16, 8));
        let tiny = map.fitted(1).unwrap();
        assert_eq!((tiny.width, tiny.height), (1, 1));
    }

    #[test]
    fn the_distributions_are_cdfs_and_follow_the_bright_texels() {
        let mut map = EnvironmentMap::uniform([1.0; 3]);
        map.width = 4;
        map.height = 2;
        map.texels = vec![[1.0; 3]; 8];
        map.texels[1] = [9.0; 3];
        let packed = map.pack();
        let marginal =
            &packed.data[packed.marginal_offset as usize..packed.conditional_offset as usize];
        assert_eq!(marginal.len(), 3);
        assert_eq!(marginal[0], 0.0);
        assert!((marginal[2] - 1.0).abs() < 1e-6);
        let row0 = &packed.data[packed.conditional_offset as usize..][..5];
        assert!(row0.windows(2).all(|w| w[0] <= w[1]));
        // The bright texel takes 9 of the row's 12 parts.
        assert!(((row0[2] - row0[1]) - 0.75).abs() < 1e-6, "{row0:?}");
        // The top row holds more than half the weight, with its bright texel.
        assert!(marginal[1] > 0.5);
    }

    #[test]
    fn directions_cover_the_sphere() {
        assert!((direction(0.3, 0.0)[1] - 1.0).abs() < 1e-6);
        assert!((direction(0.3, 1.0)[1] + 1.0).abs() < 1e-6);
        let d = direction(0.25, 0.5);
        assert!((dot(d, d) - 1.0).abs() < 1e-6);
    }
}
