//! The window's view of a progressive render, made on the GPU: each frame
//! one compute pass turns the renderer's accumulation into an 8-bit sRGB
//! texture (exposure, tone mapping; `shaders/display.wgsl`) that egui
//! draws, so that no frame reads the image back to the CPU.

use bytemuck::{Pod, Zeroable};

use crate::output::ToneMap;
use crate::render::{Gpu, Renderer, read_back};

const SHADER: &str = include_str!("shaders/display.wgsl");

/// The texture's format: written by the pass, sampled by egui.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Settings {
    width: u32,
    height: u32,
    tone_map: u32,
    scale: f32,
}

pub struct Display {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    settings: wgpu::Buffer,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
    size: [u32; 2],
}

impl Display {
    /// The pass and a texture of the renderer's size.
    pub fn new(gpu: &Gpu, renderer: &Renderer) -> Result<Display, String> {
        let device = &gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("display"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("display"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: FORMAT,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("display"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("display"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("show"),
            compilation_options: Default::default(),
            cache: None,
        });
        let settings = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display settings"),
            size: std::mem::size_of::<Settings>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (texture, view, bind_group) = targets(gpu, &layout, &settings, renderer)?;
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(format!("the GPU rejected the display pass: {error}"));
        }
        Ok(Display {
            pipeline,
            layout,
            settings,
            texture,
            view,
            bind_group,
            size: renderer.size(),
        })
    }

    /// Follows the renderer after `Renderer::resize`: a new texture where
    /// the size changed; whether it did (the old view is then gone).
    pub fn fit(&mut self, gpu: &Gpu, renderer: &Renderer) -> Result<bool, String> {
        if self.size == renderer.size() {
            // The accumulation may still be new: bind it again.
            self.bind_group = bind_group(gpu, &self.layout, &self.settings, renderer, &self.view);
            return Ok(false);
        }
        let (texture, view, bind_group) = targets(gpu, &self.layout, &self.settings, renderer)?;
        self.texture = texture;
        self.view = view;
        self.bind_group = bind_group;
        self.size = renderer.size();
        Ok(true)
    }

    /// Submits the pass that shows the samples so far.
    pub fn show(&self, gpu: &Gpu, exposure: f32, tone_map: ToneMap) {
        let settings = Settings {
            width: self.size[0],
            height: self.size[1],
            tone_map: match tone_map {
                ToneMap::Filmic => 0,
                ToneMap::None => 1,
            },
            scale: 2f32.powf(exposure),
        };
        gpu.queue
            .write_buffer(&self.settings, 0, bytemuck::bytes_of(&settings));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.dispatch_workgroups(self.size[0].div_ceil(8), self.size[1].div_ceil(8), 1);
        }
        gpu.queue.submit([encoder.finish()]);
    }

    /// The texture egui draws.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// The texture's pixels as RGBA, row by row from the top (for tests).
    pub fn read(&self, gpu: &Gpu) -> Result<Vec<[u8; 4]>, String> {
        let [width, height] = self.size;
        // Rows of a texture copy are padded to 256 bytes.
        let row = (width * 4).div_ceil(256) * 256;
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display read back"),
            size: row as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: None,
                },
            },
            self.texture.size(),
        );
        gpu.queue.submit([encoder.finish()]);
        let bytes: Vec<u8> = read_back(gpu, &buffer)?;
        Ok(bytes
            .chunks_exact(row as usize)
            .flat_map(|line| {
                line[..width as usize * 4]
                    .chunks_exact(4)
                    .map(|p| [p[0], p[1], p[2], p[3]])
            })
            .collect())
    }
}

/// The largest side of a texture on `gpu`.
pub fn largest_side(gpu: &Gpu) -> u32 {
    gpu.device.limits().max_texture_dimension_2d
}

fn targets(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    settings: &wgpu::Buffer,
    renderer: &Renderer,
) -> Result<(wgpu::Texture, wgpu::TextureView, wgpu::BindGroup), String> {
    let [width, height] = renderer.size();
    let largest = largest_side(gpu);
    if width > largest || height > largest {
        return Err(format!(
            "a view of {width}x{height} pixels is larger than this GPU's textures ({largest} a side)"
        ));
    }
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("display"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let bind_group = bind_group(gpu, layout, settings, renderer, &view);
    Ok((texture, view, bind_group))
}

fn bind_group(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    settings: &wgpu::Buffer,
    renderer: &Renderer,
    view: &wgpu::TextureView,
) -> wgpu::BindGroup {
    gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("display"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: settings.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: renderer.accumulation().as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::TextureView(view),
            },
        ],
    })
}
