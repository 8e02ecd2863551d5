//! `mdl-preview`: `render` writes a headless render to PNG or EXR with a
//! progress bar on the terminal (no window, no display needed); `window`
//! opens the interactive preview; `list` names the built-in materials.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use mdl_preview::environment::EnvironmentMap;
use mdl_preview::material::Material;
use mdl_preview::mdl_source::MdlSource;
use mdl_preview::output::ToneMap;
use mdl_preview::render::{Environment, Gpu, Ground, RenderSettings, Shape, View};

#[derive(Parser)]
#[command(
    name = "mdl-preview",
    version,
    about = "A path tracer for MDL materials"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum AovArg {
    Beauty,
    Albedo,
    Normal,
}

#[derive(Clone, Copy, ValueEnum)]
enum ToneMapArg {
    Filmic,
    None,
}

/// What is shown, and how it is lit.
#[derive(Args)]
struct SceneArgs {
    /// A built-in material (see `mdl-preview list`).
    #[arg(
        long,
        conflicts_with_all = ["material", "mdl"],
        required_unless_present_any = ["material", "mdl"]
    )]
    builtin: Option<String>,
    /// A material in the JSON form of the material model.
    #[arg(long, conflicts_with = "mdl")]
    material: Option<PathBuf>,
    #[command(flatten)]
    mdl: MdlArgs,
    /// Show the material on the analytic sphere instead of the shader
    /// ball.
    #[arg(long, conflicts_with = "mesh")]
    sphere: bool,
    /// Show the material on the mesh of a glTF file (`.glb`, `.gltf`)
    /// instead of the shader ball.
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// A uniform white environment and no ground (the white furnace).
    #[arg(long, conflicts_with = "env")]
    furnace: bool,
    /// An equirectangular environment, `.hdr` or `.exr` (the studio sky
    /// generated in code by default).
    #[arg(long, value_name = "FILE")]
    env: Option<PathBuf>,
    /// The environment's brightness, a factor.
    #[arg(long, default_value_t = 1.0, conflicts_with = "furnace")]
    env_intensity: f32,
    /// The environment's rotation about the vertical, in degrees.
    #[arg(long, default_value_t = 0.0, conflicts_with = "furnace")]
    env_rotation: f32,
    /// Scale each sample down to this luminance when it is brighter (a
    /// firefly clamp; off by default, as it darkens highlights).
    #[arg(long, value_name = "LUMINANCE")]
    clamp: Option<f32>,
    /// The longest path, in bounces.
    #[arg(long, default_value_t = mdl_preview::render::DEFAULT_MAX_DEPTH)]
    max_depth: u32,
    /// The ground under the object: a checker as in the SDK's thumbnails,
    /// a plain grey, or none (`--furnace` has none).
    #[arg(long, value_enum, default_value = "checker")]
    ground: GroundArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum GroundArg {
    Checker,
    Plain,
    None,
}

/// A material of an MDL module, compiled.
#[derive(Args)]
struct MdlArgs {
    /// An MDL module, a file or a qualified name (`::nvidia::core_definitions`).
    #[arg(long, value_name = "FILE.mdl|::MODULE")]
    mdl: Option<String>,
    /// The material of the module (where it exports more than one).
    #[arg(long, requires = "mdl")]
    name: Option<String>,
    /// A search path, before `MDL_SYSTEM_PATH` and `MDL_USER_PATH`.
    #[arg(short = 'I', value_name = "DIR")]
    include: Vec<PathBuf>,
}

impl MdlArgs {
    fn source(&self) -> Option<MdlSource> {
        Some(MdlSource {
            include: self.include.clone(),
            module: self.mdl.clone()?,
            name: self.name.clone(),
        })
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum FormatArg {
    Human,
    Json,
}

#[derive(Subcommand)]
enum Command {
    /// Compile a material of an MDL module and print the compiled
    /// material (the JSON model with its functions' WGSL).
    Compile {
        #[command(flatten)]
        mdl: MdlArgs,
        #[arg(long, value_enum, default_value = "human")]
        format: FormatArg,
    },
    /// Render a material to a file, without a window.
    Render {
        #[command(flatten)]
        scene: SceneArgs,
        /// Samples per pixel.
        #[arg(long, default_value_t = 64)]
        spp: u32,
        /// The image size, WIDTHxHEIGHT.
        #[arg(long, default_value = "512x512", value_parser = parse_size)]
        size: (u32, u32),
        #[arg(long, value_enum, default_value = "filmic")]
        tonemap: ToneMapArg,
        /// Exposure in stops.
        #[arg(long, default_value_t = 0.0)]
        exposure: f32,
        /// What to show: the rendered image, or the albedo or shading
        /// normal of the first surface.
        #[arg(long, value_enum, default_value = "beauty")]
        aov: AovArg,
        /// The output file: `.png` (tone mapped, sRGB) or `.exr` (linear).
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
    },
    /// Open the interactive preview: orbit, zoom and pan in the viewport,
    /// the material's parameters and the view's controls beside it.
    Window {
        #[command(flatten)]
        scene: SceneArgs,
        /// Close after this many frames (for scripts and tests).
        #[arg(long)]
        frames: Option<u32>,
        /// With --frames, save the last view to this PNG or EXR.
        #[arg(long, requires = "frames")]
        screenshot: Option<PathBuf>,
        /// Render at this size, scaled to the viewport (for measurements);
        /// by default the render follows the viewport's size in pixels.
        #[arg(long, value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// Follow the language server's live link on standard input and
        /// output (`docs/preview.md`, "The live link"): the editor's texts,
        /// unsaved edits included, compiled as they change. Needs
        /// `--mdl FILE.mdl --name MATERIAL`.
        #[arg(long)]
        live: bool,
        /// With --live, start with the panel's write-back on: a value moved
        /// in the panel is written into the source through the server.
        #[arg(long, requires = "live")]
        write_back: bool,
        /// The window's size in points, WIDTHxHEIGHT (cut to the screen).
        #[arg(long, value_parser = parse_size, default_value = "980x640")]
        window_size: (u32, u32),
        /// Where the window opens: at the screen's `right` or `left` edge,
        /// or in its `centre`, beside the editor; by default where the
        /// window manager puts it.
        #[arg(long, value_parser = clap::value_parser!(mdl_preview::placement::Placement))]
        placement: Option<mdl_preview::placement::Placement>,
        /// Keep the window above other windows (a panel toggle too).
        #[arg(long)]
        always_on_top: bool,
        /// With --live, the file that keeps the camera and environment of
        /// each material shown (by default `mdl-preview/views.json` in the
        /// user's state directory).
        #[arg(long, value_name = "FILE", requires = "live")]
        views: Option<PathBuf>,
    },
    /// Render every exported material of an MDL module to
    /// `DIR/<module>.<material>.png` (the SDK's thumbnail names), in one
    /// process, on the shader ball over the checkered ground.
    Thumbnails {
        #[command(flatten)]
        mdl: MdlArgs,
        /// The folder the thumbnails are written to (made if missing).
        #[arg(short = 'o', long = "output", value_name = "DIR")]
        output: PathBuf,
        /// The thumbnails' width and height, in pixels.
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=4096))]
        size: u32,
        /// Samples per pixel.
        #[arg(long, default_value_t = 64)]
        spp: u32,
    },
    /// List the built-in materials.
    List,
}

/// The live link's session (`window --live`): the texts the server sends
/// first, the material compiled from them (or, when they do not compile,
/// the grey diffuse with the error beside it), and the updates that follow.
fn live_session(
    mdl: &MdlArgs,
    write_back: bool,
    views: Option<PathBuf>,
) -> Result<(Material, mdl_preview::window::LiveLink, Option<String>), Failure> {
    use mdl_preview::live;
    let module = mdl
        .mdl
        .clone()
        .filter(|module| !mdl_loader::is_module_name(module))
        .ok_or("--live needs --mdl FILE.mdl")?;
    let name = mdl.name.clone().ok_or("--live needs --name MATERIAL")?;
    let mut session = live::Session::open(mdl.include.clone(), PathBuf::from(&module), name)?;
    let mut input = std::io::BufReader::new(std::io::stdin());
    live::read_until_start(&mut session, &mut input)?;
    let first = session.compile();
    if let Some(report) = live::report(&first, session.material_name()) {
        live::write_report(&mut std::io::stdout(), &report);
    }
    let (material, error) = match first {
        live::Update::Material { material, .. } => (*material, None),
        live::Update::Error(message) => {
            eprint!("{message}");
            let grey = mdl_preview::builtins::builtin("diffuse")
                .ok_or("the built-in material `diffuse` is missing")?;
            (grey, Some(message))
        }
        _ => return Err("the live link ended before the first material".into()),
    };
    let (sender, updates) = std::sync::mpsc::channel();
    let link = mdl_preview::window::LiveLink {
        updates,
        module: std::fs::canonicalize(&module).unwrap_or_else(|_| PathBuf::from(&module)),
        material: session.material_name().to_string(),
        write_back,
        views,
    };
    live::follow(session, input, std::io::stdout(), sender);
    Ok((material, link, error))
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.parse::<u32>()
            .ok()
            .filter(|v| (1..=16384).contains(v))
            .ok_or_else(|| format!("`{v}` is not a size from 1 to 16384"))
    };
    Ok((parse(w)?, parse(h)?))
}

/// Why a command failed: a message, or the compiler's located messages,
/// rendered already.
enum Failure {
    Message(String),
    Reported(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Message(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::Message(message.to_string())
    }
}

impl From<mdl_preview::mdl_source::LoadError> for Failure {
    fn from(error: mdl_preview::mdl_source::LoadError) -> Self {
        match error {
            mdl_preview::mdl_source::LoadError::Workspace(message) => Failure::Message(message),
            mdl_preview::mdl_source::LoadError::Compile(rendered) => Failure::Reported(rendered),
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Message(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        // The material's MDL does not compile: its own errors.
        Err(Failure::Reported(rendered)) => {
            eprint!("{rendered}");
            ExitCode::from(1)
        }
    }
}

impl SceneArgs {
    fn material(&self) -> Result<Material, Failure> {
        if let Some(source) = self.mdl.source() {
            let loaded = mdl_preview::mdl_source::load(&source)?;
            eprint!("{}", loaded.warnings);
            return Ok(loaded.compiled.material);
        }
        match (&self.builtin, &self.material) {
            (Some(name), _) => mdl_preview::builtins::builtin(name).ok_or_else(|| {
                Failure::Message(format!(
                    "no built-in material `{name}`; there are {}",
                    mdl_preview::builtins::NAMES.join(", ")
                ))
            }),
            (None, Some(path)) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
                let mut material = Material::from_json(&text)
                    .map_err(|error| format!("{}: {error}", path.display()))?;
                // Measured data is found beside the material's file.
                if let Some(directory) = path.parent() {
                    material.resolve_resource_paths(directory);
                }
                Ok(material)
            }
            (None, None) => Err("name a --builtin, a --material or an --mdl module".into()),
        }
    }

    fn settings(&self) -> Result<RenderSettings, String> {
        Ok(RenderSettings {
            shape: match (&self.mesh, self.sphere) {
                (Some(path), _) => {
                    Shape::Mesh(std::sync::Arc::new(mdl_preview::gltf_mesh::load(path)?))
                }
                (None, true) => Shape::Sphere,
                (None, false) => Shape::ShaderBall,
            },
            environment: if self.furnace {
                Environment::Uniform([1.0; 3])
            } else {
                Environment::Map {
                    map: match &self.env {
                        Some(path) => EnvironmentMap::load(path)?,
                        None => EnvironmentMap::studio(512, 256),
                    },
                    intensity: self.env_intensity,
                    rotation: self.env_rotation.to_radians(),
                }
            },
            ground: match (self.furnace, self.ground) {
                (true, _) | (false, GroundArg::None) => Ground::None,
                (false, GroundArg::Plain) => Ground::Plain,
                (false, GroundArg::Checker) => Ground::Checker,
            },
            firefly_clamp: self.clamp,
            max_depth: self.max_depth,
            ..Default::default()
        })
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Compile { mdl, format } => {
            let source = mdl.source().ok_or("name the module with --mdl")?;
            let loaded = mdl_preview::mdl_source::load(&source)?;
            eprint!("{}", loaded.warnings);
            let json = serde_json::to_string_pretty(&loaded.compiled.material)
                .map_err(|error| error.to_string())?;
            if let FormatArg::Human = format {
                println!("material {}", loaded.compiled.name);
            }
            println!("{json}");
            Ok(())
        }
        Command::Thumbnails {
            mdl,
            output,
            size,
            spp,
        } => thumbnails(&mdl, &output, size, spp),
        Command::List => {
            for name in mdl_preview::builtins::NAMES {
                println!("{name}");
            }
            Ok(())
        }
        Command::Window {
            scene,
            frames,
            screenshot,
            size,
            live,
            write_back,
            window_size,
            placement,
            always_on_top,
            views,
        } => {
            if let Some(path) = &screenshot {
                mdl_preview::output::destination(path)?;
            }
            let (material, live, error) = if live {
                let views = views.or_else(mdl_preview::view_memory::ViewMemory::default_file);
                let (material, link, error) = live_session(&scene.mdl, write_back, views)?;
                (material, Some(link), error)
            } else {
                (scene.material()?, None, None)
            };
            let mut settings = scene.settings()?;
            // Until the viewport's size is known.
            (settings.width, settings.height) = size.unwrap_or((640, 560));
            mdl_preview::window::run(mdl_preview::window::WindowOptions {
                material,
                settings,
                frames,
                screenshot,
                fixed_size: size.is_some(),
                live,
                error,
                window_size: [window_size.0 as f32, window_size.1 as f32],
                placement,
                always_on_top,
            })?;
            Ok(())
        }
        Command::Render {
            scene,
            spp,
            size,
            tonemap,
            exposure,
            aov,
            output,
        } => {
            mdl_preview::output::destination(&output)?;
            let material = scene.material()?;
            let settings = RenderSettings {
                width: size.0,
                height: size.1,
                samples_per_pixel: spp,
                view: match aov {
                    AovArg::Beauty => View::Beauty,
                    AovArg::Albedo => View::Albedo,
                    AovArg::Normal => View::Normal,
                },
                ..scene.settings()?
            };
            let gpu = Gpu::new()?;
            let bar = indicatif::ProgressBar::new(spp as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} samples per pixel, {elapsed}",
                )
                .map_err(|error| error.to_string())?,
            );
            let rendered = mdl_preview::render::render(&gpu, &material, &settings, |done| {
                bar.set_position(done as u64)
            })?;
            bar.finish_and_clear();
            let tone_map = match tonemap {
                ToneMapArg::Filmic => ToneMap::Filmic,
                ToneMapArg::None => ToneMap::None,
            };
            mdl_preview::output::write(&rendered, &output, exposure, tone_map)?;
            for note in &rendered.notes {
                eprintln!("note: {note}");
            }
            if rendered.counts.non_finite > 0 {
                eprintln!(
                    "warning: {} of {} samples were not finite (NaN or infinite) and were left out; a material function may divide by zero or take a root of a negative number",
                    rendered.counts.non_finite, rendered.counts.started
                );
            }
            let samples = rendered.counts.started as f64;
            eprintln!(
                "{}: {}x{} at {spp} spp on {} in {:.2} s ({:.2} Msamples/s, {:.2} Mrays/s; integrator compiled in {:.0} ms)",
                output.display(),
                rendered.width,
                rendered.height,
                gpu.adapter.name,
                rendered.seconds,
                samples / rendered.seconds / 1e6,
                rendered.counts.rays as f64 / rendered.seconds / 1e6,
                rendered.compile_seconds * 1e3
            );
            Ok(())
        }
    }
}

/// `mdl-preview thumbnails`: each exported material compiled and rendered
/// in turn; one that does not compile or render is reported and the rest
/// go on; the exit status is 1 when any failed.
fn thumbnails(mdl: &MdlArgs, output: &std::path::Path, size: u32, spp: u32) -> Result<(), Failure> {
    let source = mdl.source().ok_or("name the module with --mdl")?;
    let (workspace, file) = mdl_preview::mdl_source::open(&source)?;
    let module = workspace
        .host
        .program()
        .module_name(file)
        .unwrap_or_default();
    // The SDK names a thumbnail by the module's last name.
    let module_name = module.rsplit("::").next().unwrap_or("module").to_string();
    let materials = mdl_preview::compile::exported_materials(&workspace.host, file);
    if materials.is_empty() {
        return Err(format!("{module} exports no material").into());
    }
    std::fs::create_dir_all(output)
        .map_err(|error| format!("cannot make {}: {error}", output.display()))?;
    let gpu = Gpu::new()?;
    let settings = RenderSettings {
        width: size,
        height: size,
        samples_per_pixel: spp,
        environment: Environment::Map {
            map: EnvironmentMap::studio(512, 256),
            intensity: 1.0,
            rotation: 0.0,
        },
        ..Default::default()
    };
    let mut failed = 0;
    for name in &materials {
        let path = output.join(format!("{module_name}.{name}.png"));
        let result = mdl_preview::mdl_source::compile_in(&workspace, file, Some(name))
            .map_err(Failure::from)
            .and_then(|loaded| {
                eprint!("{}", loaded.warnings);
                let rendered = mdl_preview::render::render(
                    &gpu,
                    &loaded.compiled.material,
                    &settings,
                    |_| {},
                )?;
                mdl_preview::output::write(&rendered, &path, 0.0, ToneMap::Filmic)?;
                Ok(rendered.seconds)
            });
        match result {
            Ok(seconds) => eprintln!("{}: {seconds:.2} s", path.display()),
            Err(Failure::Message(message)) => {
                failed += 1;
                eprintln!("error: {module}::{name}: {message}");
            }
            Err(Failure::Reported(rendered)) => {
                failed += 1;
                eprint!("{rendered}");
            }
        }
    }
    if failed > 0 {
        return Err(Failure::Reported(format!(
            "{failed} of {} materials were not rendered\n",
            materials.len()
        )));
    }
    Ok(())
}
