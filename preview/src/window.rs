//! The preview window (eframe/egui on wgpu): the progressive render in the
//! viewport (drag to orbit, scroll to zoom, right-drag to pan), a panel of
//! the material's parameters (laid out by `panel`: collapsible groups of
//! sliders, colour pickers, checkboxes and enum choices, with the
//! annotations' labels, hover texts and enabled state) that rewrite the
//! parameter buffer without recompiling, and the view's controls:
//! tone mapping, exposure, AOV, environment rotation and intensity, with
//! the samples per pixel and per second so far. The renderer shares the
//! window's device; the render follows the viewport's size in pixels and
//! is shown by a pass on the GPU (`display`), never read back.

use std::path::PathBuf;
use std::time::Instant;

use eframe::egui;

use crate::display::Display;
use crate::material::{Material, Parameter, ParameterValue};
use crate::output::ToneMap;
use crate::panel::{NumberRange, PanelItem, panel_layout};
use crate::render::{Camera, Environment, Gpu, RenderSettings, Renderer, Shape, View};

/// What the window starts with.
pub struct WindowOptions {
    pub material: Material,
    pub settings: RenderSettings,
    /// Close after this many frames, saving the view to `screenshot` (for
    /// tests and scripts).
    pub frames: Option<u32>,
    pub screenshot: Option<PathBuf>,
    /// Keep the settings' size instead of following the viewport.
    pub fixed_size: bool,
    /// The live link's updates (`--live`): new materials as the editor's
    /// text changes, or the error that keeps the last one shown.
    pub live: Option<std::sync::mpsc::Receiver<crate::live::Update>>,
    /// An error to show from the start (the editor's text did not compile
    /// when the window opened).
    pub error: Option<String>,
}

/// Opens the window and runs until it is closed.
pub fn run(options: WindowOptions) -> Result<(), String> {
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("mdl-preview")
            .with_inner_size([980.0, 640.0]),
        renderer: eframe::Renderer::Wgpu,
        wgpu_options: wgpu_options(),
        ..Default::default()
    };
    let mut failure = None;
    let result = eframe::run_native(
        "mdl-preview",
        native,
        Box::new(|cc| {
            let state = cc
                .wgpu_render_state
                .as_ref()
                .ok_or("the window has no wgpu device")?;
            // An error the renderer did not capture is reported, not
            // allowed to end the window.
            state
                .device
                .on_uncaptured_error(std::sync::Arc::new(|error: wgpu::Error| {
                    eprintln!("mdl-preview: the GPU reported an error: {error}");
                }));
            let gpu = Gpu {
                device: state.device.clone(),
                queue: state.queue.clone(),
                adapter: state.adapter.get_info(),
            };
            match PreviewApp::new(gpu, state.clone(), options) {
                Ok(app) => Ok(Box::new(app) as Box<dyn eframe::App>),
                Err(error) => {
                    failure = Some(error.clone());
                    Err(error.into())
                }
            }
        }),
    );
    if let Some(error) = failure {
        return Err(error);
    }
    result.map_err(|error| format!("the window failed: {error}"))
}

/// The device the window creates, with the adapter's limits: the
/// integrator binds more storage buffers than the defaults allow.
fn wgpu_options() -> eframe::egui_wgpu::WgpuConfiguration {
    let mut setup = eframe::egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.device_descriptor = std::sync::Arc::new(|adapter| wgpu::DeviceDescriptor {
        label: Some("mdl-preview window"),
        required_features: wgpu::Features::empty(),
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    });
    eframe::egui_wgpu::WgpuConfiguration {
        wgpu_setup: eframe::egui_wgpu::WgpuSetup::CreateNew(setup),
        ..Default::default()
    }
}

/// How long one frame traces at the least before it is shown: a frame at
/// 60 Hz where the GPU is fast.
const FRAME_BUDGET_SECONDS: f64 = 0.014;
/// At the most, so that the interface answers within a tenth of a second.
const MAX_FRAME_BUDGET_SECONDS: f64 = 0.1;
/// How much longer a frame traces than it spends on the interface: where
/// drawing the interface is slow (lavapipe draws it on the same CPU cores
/// that trace), the render still gets most of the time.
const TRACE_SHARE: f64 = 3.0;
/// How many bands a frame's budget is cut into: short enough that the
/// interface stays responsive on a slow device (lavapipe takes seconds for
/// a sample of the shader ball), long enough that a fast one is not kept
/// waiting on many small submissions. The band's rows follow it.
const BANDS_PER_FRAME: f64 = 3.0;

struct PreviewApp {
    gpu: Gpu,
    renderer: Renderer,
    material: Material,
    /// The panel's layout: the parameters' metadata does not change while
    /// the window is open, only their values.
    panel: Vec<PanelItem>,
    /// The GPU's view of the render and its texture in egui.
    display: Display,
    texture: egui::TextureId,
    render_state: eframe::egui_wgpu::RenderState,
    fixed_size: bool,
    /// Rows per dispatch, adapted to the frame's budget.
    band_rows: u32,
    /// A size the renderer could not take, not asked for again.
    refused_size: Option<[u32; 2]>,
    /// When the last frame's tracing ended: the time since is the
    /// interface's.
    traced_until: Instant,
    target: [f32; 3],
    yaw: f32,
    pitch: f32,
    distance: f32,
    exposure: f32,
    tone_map: ToneMap,
    view: View,
    rotation_degrees: f32,
    intensity: f32,
    /// Whether the environment is a map, which turns and brightens; the
    /// furnace's uniform white does neither.
    environment_map: bool,
    /// When the current render started, for samples per second.
    started: Instant,
    frames: u32,
    close_after: Option<u32>,
    opened: Instant,
    screenshot: Option<PathBuf>,
    /// What the renderer was made with, to make it again for a new shader.
    settings: RenderSettings,
    live: Option<std::sync::mpsc::Receiver<crate::live::Update>>,
    /// Why the shown material is not the editor's text: the first error.
    error: Option<String>,
    /// A screenshot the live link asked for: where, and after how many
    /// samples per pixel.
    pending_screenshot: Option<(PathBuf, u32)>,
}

impl PreviewApp {
    fn new(
        gpu: Gpu,
        render_state: eframe::egui_wgpu::RenderState,
        options: WindowOptions,
    ) -> Result<PreviewApp, String> {
        let settings = options.settings;
        let renderer = Renderer::new(&gpu, &options.material, &settings)?;
        let kept_settings = settings.clone();
        for note in renderer.notes() {
            eprintln!("mdl-preview: note: {note}");
        }
        let display = Display::new(&gpu, &renderer)?;
        let texture = render_state.renderer.write().register_native_texture(
            &gpu.device,
            display.view(),
            wgpu::FilterMode::Linear,
        );
        let (rotation, intensity) = match &settings.environment {
            Environment::Map {
                rotation,
                intensity,
                ..
            } => (*rotation, *intensity),
            Environment::Uniform(_) => (0.0, 1.0),
        };
        let target = match settings.shape {
            Shape::Sphere => [0.0, 0.0, 0.0],
            _ => [0.0, -0.18, 0.0],
        };
        let mut app = PreviewApp {
            gpu,
            renderer,
            panel: panel_layout(&options.material.parameters),
            material: options.material,
            display,
            texture,
            render_state,
            fixed_size: options.fixed_size,
            band_rows: 16,
            refused_size: None,
            traced_until: Instant::now(),
            target,
            yaw: 0.0,
            pitch: 0.15,
            distance: if settings.shape == Shape::Sphere {
                3.4
            } else {
                4.3
            },
            exposure: 0.0,
            tone_map: ToneMap::Filmic,
            view: settings.view,
            rotation_degrees: rotation.to_degrees(),
            environment_map: matches!(settings.environment, Environment::Map { .. }),
            intensity,
            started: Instant::now(),
            frames: 0,
            close_after: options.frames,
            opened: Instant::now(),
            screenshot: options.screenshot,
            settings: kept_settings,
            live: options.live,
            error: options.error,
            pending_screenshot: None,
        };
        app.restart_view();
        Ok(app)
    }

    fn camera(&self) -> Camera {
        Camera::orbit(self.target, self.yaw, self.pitch, self.distance)
    }

    fn restart_view(&mut self) {
        let camera = self.camera();
        self.renderer.set_view(
            &self.gpu,
            &camera,
            self.rotation_degrees.to_radians(),
            self.intensity,
            self.view,
        );
        self.started = Instant::now();
    }

    /// A new render size: the render starts over at it, shown in a new
    /// texture.
    fn resize(&mut self, size: [u32; 2]) {
        let fitted = self
            .renderer
            .resize(&self.gpu, size[0], size[1])
            .and_then(|()| self.display.fit(&self.gpu, &self.renderer));
        let resized = match fitted {
            Ok(resized) => resized,
            Err(error) => {
                // Said once; the render stays at its size.
                eprintln!("mdl-preview: {error}");
                self.refused_size = Some(size);
                return;
            }
        };
        if resized {
            self.show_display_texture();
        }
        self.band_rows = self.band_rows.min(size[1]);
        self.started = Instant::now();
    }

    /// Saves the screenshot the live link asked for once the render has
    /// its samples, and reports it on standard output.
    fn take_screenshot_when_ready(&mut self) {
        let Some((_, samples)) = &self.pending_screenshot else {
            return;
        };
        if self.renderer.samples() < *samples {
            return;
        }
        let (path, _) = self.pending_screenshot.take().expect("pending");
        let (centre, error) = match self.renderer.image(&self.gpu) {
            Ok(rendered) => {
                let written = crate::output::write(&rendered, &path, self.exposure, self.tone_map);
                (centre_mean(&rendered), written.err())
            }
            Err(error) => ([0.0; 3], Some(error)),
        };
        crate::live::write_report(
            &mut std::io::stdout(),
            &crate::live::FromPreview::Screenshot {
                path,
                samples: self.renderer.samples(),
                centre,
                error,
            },
        );
    }

    /// egui draws the display's texture, made anew when its size changed.
    fn show_display_texture(&mut self) {
        self.render_state
            .renderer
            .write()
            .update_egui_texture_from_wgpu_texture(
                &self.gpu.device,
                self.display.view(),
                wgpu::FilterMode::Linear,
                self.texture,
            );
    }

    /// Takes what the live link sent since the last frame.
    fn follow_live(&mut self, ctx: &egui::Context) {
        let Some(updates) = &self.live else {
            return;
        };
        let pending: Vec<_> = updates.try_iter().collect();
        for update in pending {
            match update {
                crate::live::Update::Material { material, shader } => {
                    self.error = None;
                    match shader {
                        crate::live::ShaderChange::Unchanged => {}
                        crate::live::ShaderChange::Parameters => {
                            self.material.parameters = material.parameters;
                            self.restart_parameters();
                        }
                        crate::live::ShaderChange::Rebuilt => self.rebuild(*material),
                    }
                }
                crate::live::Update::Error(message) => self.error = Some(message),
                crate::live::Update::Raise => {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Focus);
                }
                crate::live::Update::Close => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
                crate::live::Update::Screenshot { path, samples } => {
                    self.pending_screenshot = Some((path, samples));
                }
            }
        }
    }

    /// A new shader for a material whose code changed; the view, its size
    /// and the camera stay. A material the renderer refuses keeps the old
    /// one on screen, with the reason.
    fn rebuild(&mut self, material: Material) {
        let [width, height] = self.renderer.size();
        let settings = RenderSettings {
            width,
            height,
            ..self.settings.clone()
        };
        let renderer = match Renderer::new(&self.gpu, &material, &settings) {
            Ok(renderer) => renderer,
            Err(error) => {
                self.error = Some(error);
                return;
            }
        };
        self.renderer = renderer;
        match self.display.fit(&self.gpu, &self.renderer) {
            Ok(true) => self.show_display_texture(),
            Ok(false) => {}
            Err(error) => self.error = Some(error),
        }
        self.panel = panel_layout(&material.parameters);
        self.material = material;
        self.restart_parameters();
        self.restart_view();
    }

    fn restart_parameters(&mut self) {
        self.renderer
            .set_parameters(&self.gpu, &self.material.parameter_buffer());
        self.started = Instant::now();
    }

    /// The parameter panel; whether a value changed.
    fn parameters_ui(&mut self, ui: &mut egui::Ui) -> bool {
        if self.panel.is_empty() {
            ui.label("The material has no parameters to show.");
            return false;
        }
        items_ui(ui, &self.panel, &mut self.material.parameters, "")
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut view_changed = false;
        ui.add(egui::Slider::new(&mut self.exposure, -6.0..=6.0).text("exposure"));
        egui::ComboBox::from_label("tone mapping")
            .selected_text(match self.tone_map {
                ToneMap::Filmic => "filmic",
                ToneMap::None => "none",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut self.tone_map, ToneMap::Filmic, "filmic");
                ui.selectable_value(&mut self.tone_map, ToneMap::None, "none");
            });
        let before = self.view;
        egui::ComboBox::from_label("view")
            .selected_text(match self.view {
                View::Beauty => "rendered",
                View::Albedo => "albedo",
                View::Normal => "shading normal",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut self.view, View::Beauty, "rendered");
                ui.selectable_value(&mut self.view, View::Albedo, "albedo");
                ui.selectable_value(&mut self.view, View::Normal, "shading normal");
            });
        view_changed |= before != self.view;
        if !self.environment_map {
            ui.label("uniform white environment (the furnace)");
            return view_changed;
        }
        view_changed |= ui
            .add(
                egui::Slider::new(&mut self.rotation_degrees, -180.0..=180.0)
                    .text("environment rotation"),
            )
            .changed();
        view_changed |= ui
            .add(egui::Slider::new(&mut self.intensity, 0.0..=8.0).text("environment intensity"))
            .changed();
        view_changed
    }
}

impl eframe::App for PreviewApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.follow_live(&ctx);
        let mut parameters_changed = false;
        let mut view_changed = false;
        egui::Panel::right("controls")
            .min_size(260.0)
            .show(ui, |ui| {
                ui.heading("Material");
                if let Some(error) = &self.error {
                    // The first message, with the lines it points at.
                    let first: String = error
                        .split("\n\n")
                        .next()
                        .unwrap_or(error)
                        .lines()
                        .take(8)
                        .collect::<Vec<_>>()
                        .join("\n");
                    ui.colored_label(
                        egui::Color32::from_rgb(0xf0, 0x60, 0x50),
                        "The text does not compile; the last material that did is shown:",
                    );
                    ui.label(egui::RichText::new(first).monospace().size(11.0));
                    ui.separator();
                }
                parameters_changed = self.parameters_ui(ui);
                ui.separator();
                ui.heading("View");
                view_changed = self.controls_ui(ui);
                ui.separator();
                let seconds = self.started.elapsed().as_secs_f64().max(1e-6);
                let [width, height] = self.renderer.size();
                ui.label(format!(
                    "{} samples per pixel at {width}x{height}",
                    self.renderer.samples()
                ));
                ui.label(format!(
                    "{:.2} Msamples/s",
                    self.renderer.samples() as f64 * width as f64 * height as f64 / seconds / 1e6
                ));
                ui.label(format!("on {}", self.gpu.adapter.name));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let available = ui.available_size();
            if !self.fixed_size {
                // The render follows the viewport, pixel for pixel.
                let pixels = available * ui.ctx().pixels_per_point();
                let largest = crate::display::largest_side(&self.gpu);
                let wanted =
                    [pixels.x.round() as u32, pixels.y.round() as u32].map(|v| v.clamp(8, largest));
                if wanted != self.renderer.size() && self.refused_size != Some(wanted) {
                    self.resize(wanted);
                }
            }
            let [width, height] = self.renderer.size();
            let scale = (available.x / width as f32).min(available.y / height as f32);
            let size = egui::vec2(width as f32 * scale, height as f32 * scale);
            let response =
                ui.add(egui::Image::new((self.texture, size)).sense(egui::Sense::click_and_drag()));
            if response.dragged_by(egui::PointerButton::Primary) {
                let delta = response.drag_delta();
                self.yaw -= delta.x * 0.01;
                self.pitch = (self.pitch + delta.y * 0.01).clamp(-1.4, 1.4);
                view_changed = true;
            }
            if response.dragged_by(egui::PointerButton::Secondary) {
                let delta = response.drag_delta();
                let camera = self.camera();
                let step = self.distance * 0.002;
                for axis in 0..3 {
                    self.target[axis] +=
                        (-delta.x * camera.right[axis] + delta.y * camera.up[axis]) * step;
                }
                view_changed = true;
            }
            if response.hovered() {
                let scroll = ui.input(|input| input.smooth_scroll_delta.y);
                if scroll != 0.0 {
                    self.distance = (self.distance * (1.0 - scroll * 0.002)).clamp(1.2, 20.0);
                    view_changed = true;
                }
            }
        });
        if parameters_changed {
            self.restart_parameters();
        }
        if view_changed {
            self.restart_view();
        }
        // Bands of rows until a frame's budget is spent, each band's size
        // following how long the last one took.
        let frame_started = Instant::now();
        let interface_seconds = self.traced_until.elapsed().as_secs_f64();
        let budget =
            (interface_seconds * TRACE_SHARE).clamp(FRAME_BUDGET_SECONDS, MAX_FRAME_BUDGET_SECONDS);
        let band_budget = budget / BANDS_PER_FRAME;
        loop {
            let band_started = Instant::now();
            self.renderer.step_band(&self.gpu, self.band_rows);
            if let Err(error) = self.renderer.wait(&self.gpu) {
                eprintln!("mdl-preview: {error}");
                break;
            }
            let band_seconds = band_started.elapsed().as_secs_f64();
            let height = self.renderer.size()[1];
            if band_seconds < band_budget / 2.0 {
                self.band_rows = (self.band_rows * 2).min(height);
            } else if band_seconds > band_budget * 2.0 {
                self.band_rows = (self.band_rows / 2).max(1);
            }
            if frame_started.elapsed().as_secs_f64() > budget {
                break;
            }
        }
        self.traced_until = Instant::now();
        self.take_screenshot_when_ready();
        // egui's own pass, submitted after this, draws the texture.
        self.display.show(&self.gpu, self.exposure, self.tone_map);
        self.frames += 1;
        if self.close_after.is_some_and(|frames| self.frames >= frames) {
            if let Some(path) = &self.screenshot {
                let saved = self.renderer.image(&self.gpu).and_then(|rendered| {
                    crate::output::write(&rendered, path, self.exposure, self.tone_map)
                });
                if let Err(error) = saved {
                    eprintln!("mdl-preview: {error}");
                }
            }
            let seconds = self.opened.elapsed().as_secs_f64();
            let [width, height] = self.renderer.size();
            eprintln!(
                "mdl-preview: {} frames in {seconds:.2} s ({:.1} frames per second), {} samples per pixel at {width}x{height}, on {}",
                self.frames,
                self.frames as f64 / seconds,
                self.renderer.samples(),
                self.gpu.adapter.name
            );
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ctx.request_repaint();
    }
}

/// The rows of one level of the panel: a collapsing header per group
/// (open at first), a row per parameter; `path` names the groups above,
/// so that equal names at different levels keep their own state.
fn items_ui(
    ui: &mut egui::Ui,
    items: &[PanelItem],
    parameters: &mut [Parameter],
    path: &str,
) -> bool {
    let mut changed = false;
    for item in items {
        match item {
            PanelItem::Parameter(index) => {
                if let Some(parameter) = parameters.get_mut(*index) {
                    changed |= parameter_ui(ui, *index, parameter);
                }
            }
            PanelItem::Group(group) => {
                let path = format!("{path}/{}", group.name);
                changed |= egui::CollapsingHeader::new(&group.name)
                    .id_salt(&path)
                    .default_open(true)
                    .show(ui, |ui| items_ui(ui, &group.items, parameters, &path))
                    .body_returned
                    .unwrap_or(false);
            }
        }
    }
    changed
}

/// One parameter's row: its label and the widget of its kind, greyed out
/// when its `enable_if` condition is false, the description as hover
/// text. Numbers are clamped to the hard range when edited (a value a file
/// gives outside it is shown as it is, not changed behind the user's
/// back); the slider spans the soft range, and a typed value may leave it.
fn parameter_ui(ui: &mut egui::Ui, index: usize, parameter: &mut Parameter) -> bool {
    let range = NumberRange::of(parameter);
    let label = parameter.label().to_string();
    let description = parameter.description.clone();
    let hover = |response: egui::Response| match &description {
        Some(text) => response
            .on_hover_text(text.as_str())
            .on_disabled_hover_text(text.as_str()),
        None => response,
    };
    ui.add_enabled_ui(parameter.enabled, |ui| {
        ui.horizontal(|ui| {
            hover(ui.label(label));
            match &mut parameter.value {
                ParameterValue::Float(value) => {
                    let [low, high] = range.slider;
                    let response = hover(ui.add(
                        egui::Slider::new(value, low..=high).clamping(egui::SliderClamping::Never),
                    ));
                    if response.changed() {
                        *value = range.clamp(*value);
                    }
                    response.changed()
                }
                ParameterValue::Color(colour) => {
                    let response = hover(ui.color_edit_button_rgb(colour));
                    if response.changed() {
                        for channel in colour.iter_mut() {
                            *channel = range.clamp(*channel);
                        }
                    }
                    response.changed()
                }
                ParameterValue::Bool(checked) => {
                    hover(ui.add(egui::Checkbox::without_text(checked))).changed()
                }
                ParameterValue::Int { int } => {
                    let integer = range.integer();
                    let [low, high] = integer.slider;
                    // A slider only where a range says what is useful;
                    // an unbounded integer is dragged.
                    let response = hover(
                        if parameter.range.is_some() || parameter.soft_range.is_some() {
                            ui.add(
                                egui::Slider::new(int, low..=high)
                                    .clamping(egui::SliderClamping::Never),
                            )
                        } else {
                            ui.add(egui::DragValue::new(int))
                        },
                    );
                    if response.changed() {
                        *int = integer.clamp(*int);
                    }
                    response.changed()
                }
                ParameterValue::Enum { selected, choices } => {
                    let before = selected.clone();
                    let shown = |name: &str| {
                        choices
                            .iter()
                            .find(|choice| choice.name == name)
                            .and_then(|choice| choice.display_name.clone())
                            .unwrap_or_else(|| name.to_string())
                    };
                    let response = egui::ComboBox::from_id_salt(("enum parameter", index))
                        .selected_text(shown(selected))
                        .show_ui(ui, |ui| {
                            for choice in choices.iter() {
                                let text = choice.display_name.as_deref().unwrap_or(&choice.name);
                                ui.selectable_value(selected, choice.name.clone(), text);
                            }
                        })
                        .response;
                    hover(response);
                    *selected != before
                }
            }
        })
        .inner
    })
    .inner
}

/// The mean linear colour of the image's central fifth (in each
/// direction), where the object stands.
fn centre_mean(rendered: &crate::render::Rendered) -> [f32; 3] {
    let (width, height) = (rendered.width as usize, rendered.height as usize);
    let (columns, rows) = (width * 2 / 5..width * 3 / 5, height * 2 / 5..height * 3 / 5);
    let mut sum = [0.0f64; 3];
    let mut count = 0usize;
    for row in rows {
        for column in columns.clone() {
            let pixel = rendered.pixels[row * width + column];
            for channel in 0..3 {
                sum[channel] += f64::from(pixel[channel]);
            }
            count += 1;
        }
    }
    sum.map(|total| (total / count.max(1) as f64) as f32)
}

/// The settings a window starts with, at its viewport's resolution.
pub fn default_settings(shape: Shape, environment: Environment) -> RenderSettings {
    RenderSettings {
        shape,
        width: 640,
        height: 560,
        environment,
        ..Default::default()
    }
}
