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
use crate::panel::{NumberRange, PanelItem, keep_panel_edits, panel_layout};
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
    /// The live link (`--live`).
    pub live: Option<LiveLink>,
    /// An error to show from the start (the editor's text did not compile
    /// when the window opened).
    pub error: Option<String>,
    /// The window's size in points, cut to the screen when it is placed.
    pub window_size: [f32; 2],
    /// Where on the screen it opens; `None` leaves it to the window manager.
    pub placement: Option<crate::placement::Placement>,
    pub always_on_top: bool,
}

/// The window's side of the live link.
pub struct LiveLink {
    /// New materials as the editor's text changes, or the error that
    /// keeps the last one shown, and the server's other requests.
    pub updates: std::sync::mpsc::Receiver<crate::live::Update>,
    /// The module file and the name of the material shown first.
    pub module: PathBuf,
    pub material: String,
    /// Whether the panel's write-back starts on.
    pub write_back: bool,
    /// The file that keeps each material's camera and environment.
    pub views: Option<PathBuf>,
}

/// Opens the window and runs until it is closed.
pub fn run(options: WindowOptions) -> Result<(), String> {
    let mut viewport = egui::ViewportBuilder::default()
        .with_title("mdl-preview")
        .with_inner_size(options.window_size);
    if options.always_on_top {
        viewport = viewport.with_always_on_top();
    }
    let native = eframe::NativeOptions {
        viewport,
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

/// An update not yet reported as shown (`live::FromPreview::Frame`).
#[derive(Clone, Copy)]
struct AwaitedFrame {
    /// When it reached the window.
    since: Instant,
    cause: crate::live::FrameCause,
    /// An edit's first frame was reported; its whole sample is awaited.
    first_frame_reported: bool,
}

impl AwaitedFrame {
    fn new(cause: crate::live::FrameCause) -> AwaitedFrame {
        AwaitedFrame {
            since: Instant::now(),
            cause,
            first_frame_reported: false,
        }
    }
}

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
    /// The live material's module and name, for write-back and the views.
    live_module: PathBuf,
    live_material: String,
    /// Each material's camera and environment, and the key of the one
    /// shown (live only).
    memory: crate::view_memory::ViewMemory,
    shown_key: Option<String>,
    /// When the view last changed and is not yet remembered.
    view_changed_at: Option<Instant>,
    /// Where to place the window once the screen's size is known, and for
    /// how many more frames to wait for it.
    placement: Option<(crate::placement::Placement, [f32; 2], u32)>,
    always_on_top: bool,
    /// Whether values moved in the panel are written into the source.
    write_back: bool,
    pending_write_back: crate::live::PendingWriteBack,
    /// The parameters as the source gives them (the last compiled
    /// defaults): an update keeps the panel's value of a parameter whose
    /// default did not change.
    defaults: Vec<Parameter>,
    /// An update not yet on screen (live only): reported once a frame
    /// shows it.
    awaiting_frame: Option<AwaitedFrame>,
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
        let defaults = options.material.parameters.clone();
        let live_window = options.live.is_some();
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
            defaults,
            write_back: options.live.as_ref().is_some_and(|live| live.write_back),
            live_material: options
                .live
                .as_ref()
                .map(|live| live.material.clone())
                .unwrap_or_default(),
            live_module: options
                .live
                .as_ref()
                .map(|live| live.module.clone())
                .unwrap_or_default(),
            memory: crate::view_memory::ViewMemory::load(
                options.live.as_ref().and_then(|live| live.views.clone()),
            ),
            shown_key: options
                .live
                .as_ref()
                .map(|live| crate::view_memory::ViewMemory::key(&live.module, &live.material)),
            view_changed_at: None,
            placement: options
                .placement
                .map(|placement| (placement, options.window_size, 30)),
            always_on_top: options.always_on_top,
            live: options.live.map(|live| live.updates),
            pending_write_back: Default::default(),
            // The first material's first whole frame is reported too.
            awaiting_frame: live_window.then(|| AwaitedFrame::new(crate::live::FrameCause::Edit)),
            error: options.error,
            pending_screenshot: None,
        };
        if let Some(view) = app.shown_key.as_deref().and_then(|key| app.memory.get(key)) {
            app.apply_view(view);
        }
        app.restart_view();
        Ok(app)
    }

    /// How the window shows the material now, apart from the material.
    fn remembered_view(&self) -> crate::view_memory::RememberedView {
        crate::view_memory::RememberedView {
            target: self.target,
            yaw: self.yaw,
            pitch: self.pitch,
            distance: self.distance,
            environment_rotation_degrees: self.rotation_degrees,
            environment_intensity: self.intensity,
            exposure: self.exposure,
        }
    }

    fn apply_view(&mut self, view: crate::view_memory::RememberedView) {
        self.target = view.target;
        self.yaw = view.yaw;
        self.pitch = view.pitch;
        self.distance = view.distance;
        if self.environment_map {
            self.rotation_degrees = view.environment_rotation_degrees;
            self.intensity = view.environment_intensity;
        }
        self.exposure = view.exposure;
    }

    /// Keeps the shown material's view in the file.
    fn remember_view(&mut self) {
        self.view_changed_at = None;
        let Some(key) = self.shown_key.clone() else {
            return;
        };
        self.memory.remember(&key, self.remembered_view());
        if let Err(error) = self.memory.save() {
            eprintln!("mdl-preview: {error}");
        }
    }

    /// Another material is shown: the last one's view is kept, and this
    /// one's, if it was shown before, comes back.
    fn switch_view(&mut self, module: &std::path::Path, material: &str) {
        let key = crate::view_memory::ViewMemory::key(module, material);
        if self.shown_key.as_deref() == Some(key.as_str()) {
            return;
        }
        self.remember_view();
        self.shown_key = Some(key.clone());
        if let Some(view) = self.memory.get(&key) {
            self.apply_view(view);
            self.restart_view();
        }
    }

    /// Moves the window to its place once the screen's size is known (it
    /// is not on the first frame with some window systems).
    fn place_window(&mut self, ctx: &egui::Context) {
        let Some((placement, size, frames_left)) = self.placement else {
            return;
        };
        let screen = ctx.input(|input| input.viewport().monitor_size);
        match screen {
            Some(screen) if screen.x > 0.0 && screen.y > 0.0 => {
                let screen = [screen.x, screen.y];
                let size = crate::placement::fitted_size(screen, size);
                let [x, y] = crate::placement::position(placement, screen, size);
                ctx.send_viewport_cmd(egui::ViewportCommand::InnerSize(egui::vec2(
                    size[0], size[1],
                )));
                ctx.send_viewport_cmd(egui::ViewportCommand::OuterPosition(egui::pos2(x, y)));
                self.placement = None;
            }
            _ if frames_left == 0 => self.placement = None,
            _ => self.placement = Some((placement, size, frames_left - 1)),
        }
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
                crate::live::Update::Material {
                    module,
                    name,
                    material,
                    shader,
                } => {
                    self.error = None;
                    self.switch_view(&module, &name);
                    self.live_module = module;
                    let mut material = *material;
                    let compiled_defaults = material.parameters.clone();
                    if name == self.live_material {
                        material.parameters = keep_panel_edits(
                            &self.defaults,
                            &self.material.parameters,
                            &material.parameters,
                        );
                    } else {
                        // Another material: nothing moved is its.
                        self.pending_write_back.clear();
                        self.live_material = name;
                    }
                    self.defaults = compiled_defaults;
                    if shader != crate::live::ShaderChange::Unchanged {
                        self.awaiting_frame =
                            Some(AwaitedFrame::new(crate::live::FrameCause::Edit));
                    }
                    match shader {
                        crate::live::ShaderChange::Unchanged => {}
                        crate::live::ShaderChange::Parameters => {
                            self.material.parameters = material.parameters;
                            self.restart_parameters();
                        }
                        crate::live::ShaderChange::Rebuilt => self.rebuild(material),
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
                crate::live::Update::SetParameter { parameter, value } => {
                    self.set_parameter(&parameter, &value);
                }
                crate::live::Update::WriteBack(enabled) => {
                    self.write_back = enabled;
                    self.pending_write_back.clear();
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

    /// Sets a parameter as the panel does when its control is moved, and
    /// writes it back at once when write-back is on (a set value is a
    /// finished gesture).
    fn set_parameter(&mut self, name: &str, value: &crate::live::PanelValue) {
        let Some(index) = self
            .material
            .parameters
            .iter()
            .position(|parameter| parameter.name == name)
        else {
            eprintln!(
                "mdl-preview: `{}` has no parameter `{name}` in the panel",
                self.live_material
            );
            return;
        };
        let parameter = &mut self.material.parameters[index];
        match value.applied_to(&parameter.value) {
            Ok(value) => parameter.value = value,
            Err(error) => {
                eprintln!("mdl-preview: the parameter `{name}` cannot be set: {error}");
                return;
            }
        }
        self.restart_parameters();
        self.awaiting_frame = Some(AwaitedFrame::new(crate::live::FrameCause::Parameter));
        if self.write_back {
            self.write_back_parameter(index);
        }
    }

    /// Reports the update a frame now shows: an edit in the first frame
    /// after it and in the first whole sample of it, a parameter in the
    /// frame after it was set.
    fn report_shown_update(&mut self) {
        let Some(awaited) = &mut self.awaiting_frame else {
            return;
        };
        let (since, cause) = (awaited.since, awaited.cause);
        let whole = self.renderer.samples() >= 1;
        if awaited.first_frame_reported && !whole {
            return;
        }
        if whole || cause == crate::live::FrameCause::Parameter {
            self.awaiting_frame = None;
        } else {
            awaited.first_frame_reported = true;
        }
        crate::live::write_report(
            &mut std::io::stdout(),
            &crate::live::FromPreview::Frame {
                material: self.live_material.clone(),
                cause,
                milliseconds: since.elapsed().as_secs_f64() * 1000.0,
                whole,
            },
        );
    }

    /// Asks the server to write a parameter's panel value into the source.
    fn write_back_parameter(&self, index: usize) {
        let Some(parameter) = self.material.parameters.get(index) else {
            return;
        };
        crate::live::write_report(
            &mut std::io::stdout(),
            &crate::live::FromPreview::WriteBack {
                material: self.live_material.clone(),
                parameter: parameter.name.clone(),
                value: crate::live::PanelValue::of(&parameter.value),
            },
        );
    }

    /// Writes back the values moved in the panel that have come to rest.
    fn write_back_rested(&mut self, ctx: &egui::Context) {
        if self.pending_write_back.is_empty() {
            return;
        }
        let held = ctx.input(|input| input.pointer.any_down());
        for index in self.pending_write_back.due(Instant::now(), held) {
            self.write_back_parameter(index);
        }
    }

    /// Sends the parameters' values to the renderer and evaluates their
    /// `enable_if` conditions again, so that dependents grey out or come
    /// back as a value changes.
    fn restart_parameters(&mut self) {
        self.material.refresh_enabled();
        self.renderer
            .set_parameters(&self.gpu, &self.material.parameter_buffer());
        self.started = Instant::now();
    }

    /// The parameter panel; the indices of the values that changed.
    fn parameters_ui(&mut self, ui: &mut egui::Ui) -> Vec<usize> {
        if self.live.is_some() {
            let toggled = ui
                .checkbox(&mut self.write_back, "write changes into the source")
                .on_hover_text(
                    "A value moved here becomes the parameter's default in the editor's text, \
                     as one edit you can undo there.",
                )
                .changed();
            if toggled {
                self.pending_write_back.clear();
            }
        }
        if self.panel.is_empty() {
            ui.label("The material has no parameters to show.");
            return Vec::new();
        }
        let mut changed = Vec::new();
        items_ui(
            ui,
            &self.panel,
            &mut self.material.parameters,
            "",
            &mut changed,
        );
        changed
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut view_changed = false;
        if ui
            .add(egui::Slider::new(&mut self.exposure, -6.0..=6.0).text("exposure"))
            .changed()
        {
            // Not the render's business, but the view's, to remember.
            self.view_changed_at = Some(Instant::now());
        }
        if ui
            .checkbox(&mut self.always_on_top, "stay on top")
            .changed()
        {
            ui.ctx()
                .send_viewport_cmd(egui::ViewportCommand::WindowLevel(if self.always_on_top {
                    egui::WindowLevel::AlwaysOnTop
                } else {
                    egui::WindowLevel::Normal
                }));
        }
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
    fn on_exit(&mut self) {
        if self.view_changed_at.is_some() {
            self.remember_view();
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.follow_live(&ctx);
        let mut parameters_changed = Vec::new();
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
        if !parameters_changed.is_empty() {
            self.restart_parameters();
            if self.live.is_some() {
                self.awaiting_frame = Some(AwaitedFrame::new(crate::live::FrameCause::Parameter));
            }
            if self.write_back {
                let now = Instant::now();
                for index in parameters_changed {
                    self.pending_write_back.moved(index, now);
                }
            }
        }
        self.write_back_rested(&ctx);
        if view_changed {
            self.restart_view();
            self.view_changed_at = Some(Instant::now());
        }
        let held = ctx.input(|input| input.pointer.any_down());
        if self
            .view_changed_at
            .is_some_and(|at| at.elapsed().as_secs_f32() > 1.0 && !held)
        {
            self.remember_view();
        }
        self.place_window(&ctx);
        // Bands of rows until a frame's budget is spent, each band's size
        // following how long the last one took.
        let frame_started = Instant::now();
        let interface_seconds = self.traced_until.elapsed().as_secs_f64();
        let budget = match self.awaiting_frame {
            // A moved value shows at the next frame: it traces one short
            // budget, not a long one, first.
            Some(AwaitedFrame {
                cause: crate::live::FrameCause::Parameter,
                ..
            }) => FRAME_BUDGET_SECONDS,
            _ => (interface_seconds * TRACE_SHARE)
                .clamp(FRAME_BUDGET_SECONDS, MAX_FRAME_BUDGET_SECONDS),
        };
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
        self.report_shown_update();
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
    changed: &mut Vec<usize>,
) {
    for item in items {
        match item {
            PanelItem::Parameter(index) => {
                if let Some(parameter) = parameters.get_mut(*index)
                    && parameter_ui(ui, *index, parameter)
                {
                    changed.push(*index);
                }
            }
            PanelItem::Group(group) => {
                let path = format!("{path}/{}", group.name);
                egui::CollapsingHeader::new(&group.name)
                    .id_salt(&path)
                    .default_open(true)
                    .show(ui, |ui| {
                        items_ui(ui, &group.items, parameters, &path, changed)
                    });
            }
        }
    }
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
