//! The path tracer on the GPU: a compute pipeline made from the
//! validated integrator, dispatched once per sample per pixel, with the
//! samples accumulated on the GPU and read back at the end. Work is
//! submitted a few samples at a time, so that no submission runs long
//! enough to stall a window that shares the device.

use crate::wgsl_constants::{
    ENVIRONMENT_MAP, ENVIRONMENT_UNIFORM, GROUND_CHECKER, GROUND_NONE, GROUND_PLAIN, VIEW_ALBEDO,
    VIEW_BEAUTY, VIEW_NORMAL,
};
use std::time::Instant;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use std::ops::Not;

use crate::environment::EnvironmentMap;
use crate::material::Material;
use crate::scene::{Bvh, Mesh};
use crate::vector::{cross, normalize, sub};

/// The device the renderer runs on, found without a window.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter: wgpu::AdapterInfo,
}

impl Gpu {
    /// The first adapter the environment offers (`WGPU_BACKEND`,
    /// `WGPU_ADAPTER_NAME`; lavapipe through `VK_ICD_FILENAMES` on a
    /// machine without a GPU).
    pub fn new() -> Result<Gpu, String> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|error| {
            format!(
                "no GPU adapter: {error} (on a machine without a GPU, install Mesa 25's lavapipe with scripts/install-lavapipe.sh, which prints its folder FOLDER, and run with VK_ICD_FILENAMES=FOLDER/lvp_icd.json and LD_LIBRARY_PATH=FOLDER/usr/lib/x86_64-linux-gnu)"
            )
        })?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("mdl-preview"),
            required_features: wgpu::Features::empty(),
            // The integrator binds seven buffers, more than the downlevel
            // defaults allow; lavapipe and desktop GPUs offer them.
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|error| format!("the GPU device cannot be opened: {error}"))?;
        Ok(Gpu {
            device,
            queue,
            adapter: adapter.get_info(),
        })
    }
}

/// What lights the scene.
#[derive(Clone, Debug)]
pub enum Environment {
    /// The same radiance from every direction (the white furnace).
    Uniform([f32; 3]),
    /// An equirectangular map, importance-sampled, scaled by `intensity`
    /// and turned by `rotation` radians about +y.
    Map {
        map: EnvironmentMap,
        intensity: f32,
        rotation: f32,
    },
}

impl Environment {
    /// The studio sky generated in code.
    pub fn studio() -> Environment {
        Environment::Map {
            map: EnvironmentMap::studio(512, 256),
            intensity: 1.0,
            rotation: 0.0,
        }
    }
}

/// What the material is shown on.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// The analytic unit sphere.
    Sphere,
    /// The shader ball (`scene::Mesh::shader_ball`), traced through its
    /// hierarchy.
    ShaderBall,
    /// A mesh standing where the ball stands (a glTF file's, `gltf_mesh`).
    Mesh(std::sync::Arc<Mesh>),
}

/// What the image shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum View {
    /// The path-traced image.
    #[default]
    Beauty,
    /// The albedo of the first surface (the sum of its lobes' weighted
    /// tints).
    Albedo,
    /// The first surface's shading normal, mapped from [-1, 1] to [0, 1].
    Normal,
}

#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub shape: Shape,
    /// The camera; `None` for the shape's default (`Camera::of`).
    pub camera: Option<Camera>,
    pub view: View,
    pub width: u32,
    pub height: u32,
    pub samples_per_pixel: u32,
    pub max_depth: u32,
    pub environment: Environment,
    /// The diffuse ground plane under the object.
    pub ground: Ground,
    /// Each sample's radiance is scaled down to this luminance when it is
    /// brighter (a firefly clamp; biased, so `None` by default).
    pub firefly_clamp: Option<f32>,
    /// Sample the environment towards each surface (with MIS); without,
    /// only the BSDF's own sampling finds the light (for tests).
    pub next_event_estimation: bool,
    pub seed: u32,
}

/// The ground plane under the object: none, a plain grey (albedo 0.5),
/// or a checker of light (0.8) and dark (0.2) tiles as in the SDK's
/// thumbnails, so that reflection and refraction read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ground {
    None,
    Plain,
    #[default]
    Checker,
}

/// The longest path by default, in bounces. Russian roulette ends most
/// paths long before (after three bounces, on what they carry), so a long
/// limit costs little; paths trapped in glass by total internal reflection
/// need it: at 32 the glass shader ball lost 1.3% of its energy in one band
/// of the white furnace (docs/benchmarks.md).
pub const DEFAULT_MAX_DEPTH: u32 = 128;

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            shape: Shape::ShaderBall,
            camera: None,
            view: View::Beauty,
            width: 256,
            height: 256,
            samples_per_pixel: 64,
            max_depth: DEFAULT_MAX_DEPTH,
            environment: Environment::studio(),
            ground: Ground::Checker,
            firefly_clamp: None,
            next_event_estimation: true,
            seed: 0,
        }
    }
}

/// How the paths ended: every one started is escaped, absorbed (by the
/// material or by Russian roulette) or stopped at the depth limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PathCounts {
    /// Rays traced (camera, bounce and shadow rays) by all the paths.
    pub rays: u64,
    pub started: u64,
    pub escaped: u64,
    pub absorbed: u64,
    pub depth_limit: u64,
    /// Samples whose radiance was NaN or infinite, left out of the image
    /// (their paths are counted above as they ended).
    pub non_finite: u64,
}

impl PathCounts {
    pub fn accounted(&self) -> u64 {
        self.escaped + self.absorbed + self.depth_limit
    }
}

/// A finished render: linear radiance per pixel, row by row from the top.
pub struct Rendered {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
    pub counts: PathCounts,
    pub seconds: f64,
    /// Of `seconds`, the integrator's generation, validation and compile.
    pub compile_seconds: f64,
    /// What the renderer changed to make the render possible (a map used
    /// at a lower resolution), for the user to be told.
    pub notes: Vec<String>,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameUniforms {
    width: u32,
    height: u32,
    sample_index: u32,
    max_depth: u32,
    env_mode: u32,
    ground: u32,
    seed: u32,
    scene: u32,
    env_color: [f32; 4],
    scene_params: [f32; 4],
    view: [u32; 4],
    environment_map: [u32; 4],
    environment_params: [f32; 4],
    band: [u32; 4],
    camera_position: [f32; 4],
    camera_forward: [f32; 4],
    camera_right: [f32; 4],
    camera_up: [f32; 4],
}

/// Samples per submission.
const SAMPLES_PER_SUBMISSION: u32 = 4;

/// Renders `material` with `settings.samples_per_pixel` samples, calling
/// `progress` with the samples done after each submission.
pub fn render(
    gpu: &Gpu,
    material: &Material,
    settings: &RenderSettings,
    mut progress: impl FnMut(u32),
) -> Result<Rendered, String> {
    let started = Instant::now();
    let mut renderer = Renderer::new(gpu, material, settings)?;
    while renderer.samples() < settings.samples_per_pixel {
        let batch = SAMPLES_PER_SUBMISSION.min(settings.samples_per_pixel - renderer.samples());
        renderer.step(gpu, batch);
        renderer.wait(gpu)?;
        progress(renderer.samples());
    }
    let mut rendered = renderer.image(gpu)?;
    rendered.seconds = started.elapsed().as_secs_f64();
    rendered.compile_seconds = renderer.compile_seconds();
    Ok(rendered)
}

/// A progressive render: the pipeline and buffers of one material and
/// scene, samples added a few at a time, restarted on every change. The
/// window keeps one; `render` makes one for a headless image.
pub struct Renderer {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    bind_group: wgpu::BindGroup,
    buffers: SceneBuffers,
    /// Per pixel the sum of its samples' radiance, and their number.
    accumulation: wgpu::Buffer,
    frame: FrameUniforms,
    notes: Vec<String>,
    /// How long generating, validating and compiling the integrator and
    /// making the scene's buffers took.
    compile_seconds: f64,
    samples: u32,
    /// The next band's first row, within the sample being traced.
    next_row: u32,
    width: u32,
    height: u32,
}

impl Renderer {
    /// Generates, validates and compiles the integrator for `material`
    /// and uploads the scene and the environment.
    pub fn new(
        gpu: &Gpu,
        material: &Material,
        settings: &RenderSettings,
    ) -> Result<Renderer, String> {
        if settings.width == 0 || settings.height == 0 || settings.samples_per_pixel == 0 {
            return Err("the image size and the samples per pixel must be above zero".to_string());
        }
        let compile_started = Instant::now();
        let integrator = crate::shader::integrator_module(material)?;
        let device = &gpu.device;
        let memory_scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("integrator"),
            source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(integrator)),
        });
        // An explicit layout: a material that reads no parameter still binds
        // the parameter buffer.
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("trace"),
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
                storage(1, true),
                storage(2, false),
                storage(3, false),
                storage(4, true),
                storage(5, true),
                storage(6, true),
                storage(7, true),
                storage(8, true),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("trace"),
            bind_group_layouts: &[Some(&layout)],
            ..Default::default()
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("trace"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("trace"),
            compilation_options: Default::default(),
            cache: None,
        });
        let pixel_count = settings.width as u64 * settings.height as u64;
        let mut parameters = material.parameter_buffer();
        if parameters.is_empty() {
            parameters.push([0.0; 4]);
        }
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("parameters"),
            contents: bytemuck::cast_slice(&parameters),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        fits_binding(
            gpu,
            &format!("an image of {}x{} pixels", settings.width, settings.height),
            pixel_count * 16,
        )?;
        let accumulation = accumulation_buffer(device, pixel_count * 16);
        let counters = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("path counters"),
            // Six counters of two words each (integrator.wgsl).
            contents: bytemuck::cast_slice(&[0u32; 12]),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
        });
        // The mesh, or one placeholder element of each for the sphere.
        let bvh = match &settings.shape {
            Shape::ShaderBall => Bvh::build(&Mesh::shader_ball()),
            Shape::Mesh(mesh) => Bvh::build(mesh),
            Shape::Sphere => Bvh {
                nodes: vec![Default::default()],
                triangles: vec![[0; 4]],
                vertices: vec![Default::default()],
            },
        };
        let storage_buffer = |label: &str, contents: &[u8]| {
            fits_binding(gpu, &format!("the {label}"), contents.len() as u64)?;
            Ok::<_, String>(
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::STORAGE,
                }),
            )
        };
        let vertices = storage_buffer("mesh's vertices", bytemuck::cast_slice(&bvh.vertices))?;
        let triangles = storage_buffer("mesh's triangles", bytemuck::cast_slice(&bvh.triangles))?;
        let nodes = storage_buffer("mesh's hierarchy", bytemuck::cast_slice(&bvh.nodes))?;
        // A map larger than the GPU binds (a 4K one on lavapipe) is shown
        // at a lower resolution rather than refused.
        let mut notes = Vec::new();
        let fitted = match &settings.environment {
            Environment::Map { map, .. } => map.fitted(largest_binding(gpu)),
            Environment::Uniform(_) => None,
        };
        let packed = match (&settings.environment, &fitted) {
            (Environment::Uniform(colour), _) => EnvironmentMap::uniform(*colour).pack(),
            (Environment::Map { map, .. }, Some(smaller)) => {
                notes.push(format!(
                    "the environment map of {}x{} is more than this GPU ({}) binds: it is used at {}x{}",
                    map.width, map.height, gpu.adapter.name, smaller.width, smaller.height
                ));
                smaller.pack()
            }
            (Environment::Map { map, .. }, None) => map.pack(),
        };
        let environment = storage_buffer("environment map", bytemuck::cast_slice(&packed.data))?;
        let measured = storage_buffer(
            "measured data",
            bytemuck::cast_slice(&crate::resources::measured_data(material)?),
        )?;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let buffers = SceneBuffers {
            uniforms,
            params,
            counters,
            vertices,
            triangles,
            nodes,
            environment,
            measured,
        };
        let bind_group = buffers.bind_group(device, &layout, &accumulation);
        let rejected = pollster::block_on(scope.pop());
        if let Some(error) = pollster::block_on(memory_scope.pop()) {
            return Err(format!("the GPU is out of memory for this render: {error}"));
        }
        if let Some(error) = rejected {
            return Err(format!("the GPU rejected the integrator: {error}"));
        }
        let compile_seconds = compile_started.elapsed().as_secs_f64();

        let mut frame = frame_uniforms(settings);
        if let Some(smaller) = &fitted {
            frame.environment_map[0] = smaller.width;
            frame.environment_map[1] = smaller.height;
        }
        frame.environment_map[2] = packed.marginal_offset;
        frame.environment_map[3] = packed.conditional_offset;
        // The object's area, for emission given as power (13.1).
        frame.environment_params[1] = match settings.shape {
            Shape::Sphere => 4.0 * std::f32::consts::PI,
            Shape::ShaderBall | Shape::Mesh(_) => bvh.area(),
        };
        frame.environment_params[2] = settings.firefly_clamp.unwrap_or(0.0).max(0.0);
        Ok(Renderer {
            pipeline,
            layout,
            bind_group,
            buffers,
            accumulation,
            frame,
            notes,
            compile_seconds,
            samples: 0,
            next_row: 0,
            width: settings.width,
            height: settings.height,
        })
    }

    /// A new image size: a new accumulation, and the render starts over
    /// (the integrator is not compiled again).
    pub fn resize(&mut self, gpu: &Gpu, width: u32, height: u32) -> Result<(), String> {
        if (width, height) == (self.width, self.height) {
            return Ok(());
        }
        if width == 0 || height == 0 {
            return Err("the image size must be above zero".to_string());
        }
        let bytes = width as u64 * height as u64 * 16;
        fits_binding(gpu, &format!("an image of {width}x{height} pixels"), bytes)?;
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let accumulation = accumulation_buffer(&gpu.device, bytes);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(format!("the GPU is out of memory for this render: {error}"));
        }
        self.bind_group = self
            .buffers
            .bind_group(&gpu.device, &self.layout, &accumulation);
        self.accumulation = accumulation;
        self.width = width;
        self.height = height;
        self.frame.width = width;
        self.frame.height = height;
        self.reset(gpu);
        Ok(())
    }

    /// The image's size.
    pub fn size(&self) -> [u32; 2] {
        [self.width, self.height]
    }

    /// Per pixel, row by row from the top, the sum of the samples'
    /// radiance and their number (`Display` shows it without reading it
    /// back).
    pub fn accumulation(&self) -> &wgpu::Buffer {
        &self.accumulation
    }

    /// What the renderer changed to make the render possible (a map used
    /// at a lower resolution).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// How long the integrator took to generate, validate and compile
    /// (a structural change of the material costs this).
    pub fn compile_seconds(&self) -> f64 {
        self.compile_seconds
    }

    /// Samples per pixel so far.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Submits `count` more samples per pixel (without waiting).
    pub fn step(&mut self, gpu: &Gpu, count: u32) {
        for _ in 0..count {
            while !self.step_band(gpu, self.height) {}
        }
    }

    /// Submits the next band of up to `rows` rows of the sample being
    /// traced (without waiting); returns whether that finished the sample.
    pub fn step_band(&mut self, gpu: &Gpu, rows: u32) -> bool {
        let rows = rows.clamp(1, self.height - self.next_row);
        self.frame.sample_index = self.samples;
        self.frame.band = [self.next_row, rows, 0, 0];
        // Each dispatch's uniforms go in their own submission, as a queue
        // write lands before the commands submitted after it.
        gpu.queue
            .write_buffer(&self.buffers.uniforms, 0, bytemuck::bytes_of(&self.frame));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), rows.div_ceil(8), 1);
        }
        gpu.queue.submit([encoder.finish()]);
        self.next_row += rows;
        if self.next_row >= self.height {
            self.next_row = 0;
            self.samples += 1;
            true
        } else {
            false
        }
    }

    /// Waits for the submitted samples.
    pub fn wait(&self, gpu: &Gpu) -> Result<(), String> {
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|error| format!("the GPU stopped: {error}"))
    }

    /// Starts over: no samples, no paths counted.
    pub fn reset(&mut self, gpu: &Gpu) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&self.accumulation, 0, None);
        encoder.clear_buffer(&self.buffers.counters, 0, None);
        gpu.queue.submit([encoder.finish()]);
        self.samples = 0;
        self.next_row = 0;
    }

    /// New values for the material's parameters (in the order of
    /// `Material::parameters`): written to the buffer, no shader rebuilt;
    /// the render starts over.
    pub fn set_parameters(&mut self, gpu: &Gpu, values: &[[f32; 4]]) {
        if !values.is_empty() {
            gpu.queue
                .write_buffer(&self.buffers.params, 0, bytemuck::cast_slice(values));
        }
        self.reset(gpu);
    }

    /// A new camera, environment rotation, intensity or view: the render
    /// starts over.
    pub fn set_view(
        &mut self,
        gpu: &Gpu,
        camera: &Camera,
        rotation: f32,
        intensity: f32,
        view: View,
    ) {
        self.frame.camera_position = [
            camera.position[0],
            camera.position[1],
            camera.position[2],
            0.0,
        ];
        self.frame.camera_forward = [
            camera.forward[0],
            camera.forward[1],
            camera.forward[2],
            camera.tan_half_fov,
        ];
        self.frame.camera_right = [camera.right[0], camera.right[1], camera.right[2], 0.0];
        self.frame.camera_up = [camera.up[0], camera.up[1], camera.up[2], 0.0];
        self.frame.environment_params[0] = rotation;
        if self.frame.env_mode == ENVIRONMENT_MAP {
            self.frame.env_color = [intensity, intensity, intensity, 0.0];
        }
        self.frame.view[0] = view_code(view);
        self.reset(gpu);
    }

    /// The mean of the samples so far, and the path counts.
    pub fn image(&self, gpu: &Gpu) -> Result<Rendered, String> {
        self.wait(gpu)?;
        let sums: Vec<[f32; 4]> = read_back(gpu, &self.accumulation)?;
        let words: Vec<u32> = read_back(gpu, &self.buffers.counters)?;
        let counts: Vec<u64> = words
            .chunks_exact(2)
            .map(|pair| pair[0] as u64 | (pair[1] as u64) << 32)
            .collect();
        let pixels = sums
            .iter()
            .map(|sum| {
                let n = sum[3].max(1.0);
                [sum[0] / n, sum[1] / n, sum[2] / n]
            })
            .collect();
        Ok(Rendered {
            width: self.width,
            height: self.height,
            pixels,
            compile_seconds: 0.0,
            counts: PathCounts {
                rays: counts[4],
                started: counts[0],
                escaped: counts[1],
                absorbed: counts[2],
                depth_limit: counts[3],
                non_finite: counts[5],
            },
            seconds: 0.0,
            notes: self.notes.clone(),
        })
    }
}

fn view_code(view: View) -> u32 {
    match view {
        View::Beauty => VIEW_BEAUTY,
        View::Albedo => VIEW_ALBEDO,
        View::Normal => VIEW_NORMAL,
    }
}

fn frame_uniforms(settings: &RenderSettings) -> FrameUniforms {
    let (env_mode, env_color, size, rotation) = match &settings.environment {
        Environment::Uniform([r, g, b]) => (ENVIRONMENT_UNIFORM, [*r, *g, *b, 0.0], [1, 1], 0.0),
        Environment::Map {
            map,
            intensity,
            rotation,
        } => (
            ENVIRONMENT_MAP,
            [*intensity, *intensity, *intensity, 0.0],
            [map.width, map.height],
            *rotation,
        ),
    };
    let camera = settings
        .camera
        .unwrap_or_else(|| Camera::of(&settings.shape));
    let (position, forward, right, up) = (camera.position, camera.forward, camera.right, camera.up);
    let tan_half_fov = camera.tan_half_fov;
    let ground_height = ground_height(&settings.shape);
    FrameUniforms {
        width: settings.width,
        height: settings.height,
        sample_index: 0,
        max_depth: settings.max_depth,
        env_mode,
        ground: match settings.ground {
            Ground::None => GROUND_NONE,
            Ground::Plain => GROUND_PLAIN,
            Ground::Checker => GROUND_CHECKER,
        },
        seed: settings.seed,
        scene: (settings.shape != Shape::Sphere) as u32,
        env_color,
        scene_params: [ground_height, 0.0, 0.0, 0.0],
        view: [
            view_code(settings.view),
            settings.next_event_estimation.not() as u32,
            0,
            0,
        ],
        environment_map: [size[0], size[1], 0, 0],
        environment_params: [rotation, 0.0, 0.0, 0.0],
        band: [0, settings.height, 0, 0],
        camera_position: [position[0], position[1], position[2], 0.0],
        camera_forward: [forward[0], forward[1], forward[2], tan_half_fov],
        camera_right: [right[0], right[1], right[2], 0.0],
        camera_up: [up[0], up[1], up[2], 0.0],
    }
}

/// The ground plane's height under each shape.
pub fn ground_height(shape: &Shape) -> f32 {
    match shape {
        Shape::Sphere => -1.0,
        Shape::ShaderBall | Shape::Mesh(_) => -1.35,
    }
}

/// The camera: on +z, a little above, looking at the object.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub position: [f32; 3],
    pub forward: [f32; 3],
    pub right: [f32; 3],
    pub up: [f32; 3],
    pub tan_half_fov: f32,
}

impl Camera {
    pub fn of(shape: &Shape) -> Camera {
        let (position, target) = match shape {
            Shape::Sphere => ([0.0f32, 0.35, 3.4], [0.0f32, 0.0, 0.0]),
            Shape::ShaderBall | Shape::Mesh(_) => ([0.0, 0.45, 4.3], [0.0, -0.18, 0.0]),
        };
        let forward = normalize(sub(target, position));
        let right = normalize(cross(forward, [0.0, 1.0, 0.0]));
        let up = cross(right, forward);
        Camera {
            position,
            forward,
            right,
            up,
            tan_half_fov: 20.0f32.to_radians().tan(),
        }
    }

    /// A camera at `distance` from `target`, turned `yaw` radians about
    /// the vertical and raised `pitch` radians, looking at the target.
    pub fn orbit(target: [f32; 3], yaw: f32, pitch: f32, distance: f32) -> Camera {
        let (sy, cy) = yaw.sin_cos();
        let (sp, cp) = pitch.clamp(-1.5, 1.5).sin_cos();
        let position = [
            target[0] + distance * cp * sy,
            target[1] + distance * sp,
            target[2] + distance * cp * cy,
        ];
        let forward = normalize(sub(target, position));
        let right = normalize(cross(forward, [0.0, 1.0, 0.0]));
        let up = cross(right, forward);
        Camera {
            position,
            forward,
            right,
            up,
            tan_half_fov: 20.0f32.to_radians().tan(),
        }
    }

    /// The ray through the centre of pixel (x, y) of a width x height
    /// image, as the integrator's AOVs take it.
    pub fn pixel_ray(&self, x: u32, y: u32, width: u32, height: u32) -> ([f32; 3], [f32; 3]) {
        let aspect = width as f32 / height as f32;
        let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
        let ndc_y = 1.0 - (y as f32 + 0.5) / height as f32 * 2.0;
        let direction = [0, 1, 2].map(|axis| {
            self.forward[axis]
                + ndc_x * self.tan_half_fov * aspect * self.right[axis]
                + ndc_y * self.tan_half_fov * self.up[axis]
        });
        (self.position, normalize(direction))
    }
}

/// The buffers of a render that a new image size keeps.
struct SceneBuffers {
    uniforms: wgpu::Buffer,
    params: wgpu::Buffer,
    counters: wgpu::Buffer,
    vertices: wgpu::Buffer,
    triangles: wgpu::Buffer,
    nodes: wgpu::Buffer,
    environment: wgpu::Buffer,
    measured: wgpu::Buffer,
}

impl SceneBuffers {
    /// The integrator's bindings (integrator.wgsl's `@binding`s).
    fn bind_group(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        accumulation: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let buffers = [
            &self.uniforms,
            &self.params,
            accumulation,
            &self.counters,
            &self.vertices,
            &self.triangles,
            &self.nodes,
            &self.environment,
            &self.measured,
        ];
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("trace"),
            layout,
            entries: &entries,
        })
    }
}

fn accumulation_buffer(device: &wgpu::Device, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("accumulation"),
        size: bytes,
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The largest storage buffer `gpu` binds, in bytes.
fn largest_binding(gpu: &Gpu) -> u64 {
    let limits = gpu.device.limits();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
}

/// Whether a buffer of `bytes` binds on this GPU: a larger one would be an
/// error of the GPU's own, reported only after the memory is asked for.
fn fits_binding(gpu: &Gpu, what: &str, bytes: u64) -> Result<(), String> {
    let largest = largest_binding(gpu);
    if bytes <= largest {
        Ok(())
    } else {
        Err(format!(
            "{what} needs {:.1} MiB, more than the {:.1} MiB this GPU ({}) binds",
            bytes as f64 / 1048576.0,
            largest as f64 / 1048576.0,
            gpu.adapter.name
        ))
    }
}

/// Copies a storage buffer to the CPU.
pub(crate) fn read_back<T: Pod>(gpu: &Gpu, buffer: &wgpu::Buffer) -> Result<Vec<T>, String> {
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read back"),
        size: buffer.size(),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, buffer.size());
    gpu.queue.submit([encoder.finish()]);
    let (sender, receiver) = std::sync::mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, .., move |result| {
        let _ = sender.send(result);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|error| format!("the GPU stopped: {error}"))?;
    receiver
        .recv()
        .map_err(|_| "the read-back was dropped".to_string())?
        .map_err(|error| format!("the read-back failed: {error}"))?;
    let view = staging
        .get_mapped_range(..)
        .map_err(|error| format!("the read-back failed: {error:?}"))?;
    let values = bytemuck::cast_slice(&view).to_vec();
    drop(view);
    staging.unmap();
    Ok(values)
}
