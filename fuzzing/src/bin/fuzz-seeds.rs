//! Writes the fuzz targets' seed inputs, `OUT/<target>/<name>`: the
//! corpus' modules and resource files where `--corpus` names it (the
//! shared `corpus/` folder), this project's examples, and inputs made
//! here (archives, glTF meshes, JSON materials, language server sessions
//! and their framing) from them.
//!
//! `scripts/fuzz.sh` runs it before each campaign.

use std::path::{Path, PathBuf};

use clap::Parser;
use serde_json::{Value, json};

#[derive(Parser)]
struct Options {
    /// The folder to write the seeds into.
    out: PathBuf,
    /// The shared corpus (its `mdl-sdk-*` search roots).
    #[arg(long)]
    corpus: Option<PathBuf>,
}

/// Resource files larger than this are left out of the seeds: libFuzzer
/// would cut them to its input length anyway.
const LARGEST_RESOURCE: u64 = 256 << 10;

fn main() -> std::process::ExitCode {
    let options = Options::parse();
    match write_seeds(&options) {
        Ok(count) => {
            println!("{count} seeds in {}", options.out.display());
            std::process::ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error}");
            std::process::ExitCode::FAILURE
        }
    }
}

struct Seeds {
    out: PathBuf,
    count: usize,
}

impl Seeds {
    fn add(&mut self, target: &str, name: &str, bytes: &[u8]) -> std::io::Result<()> {
        let folder = self.out.join(target);
        std::fs::create_dir_all(&folder)?;
        std::fs::write(folder.join(name), bytes)?;
        self.count += 1;
        Ok(())
    }
}

fn write_seeds(options: &Options) -> Result<usize, String> {
    let mut seeds = Seeds {
        out: options.out.clone(),
        count: 0,
    };
    let mut modules = vec![(
        "coated_plastic.mdl".to_string(),
        include_str!("../../../examples/coated_plastic.mdl").to_string(),
    )];
    let mut resources = Vec::new();
    if let Some(corpus) = &options.corpus {
        let listed = |error: std::io::Error| format!("{}: {error}", corpus.display());
        for path in mdl_loader::files::mdl_files_under(corpus).map_err(listed)? {
            let text = std::fs::read_to_string(&path)
                .map_err(|error| format!("{}: {error}", path.display()))?;
            modules.push((seed_name(corpus, &path), text));
        }
        for path in mdl_loader::files::resource_files_under(corpus).map_err(listed)? {
            let size = std::fs::metadata(&path).map_or(u64::MAX, |meta| meta.len());
            if size <= LARGEST_RESOURCE {
                resources.push((seed_name(corpus, &path), path));
            }
        }
    }
    let io = |error: std::io::Error| error.to_string();
    for (name, text) in &modules {
        seeds.add("analysis", name, text.as_bytes()).map_err(io)?;
        seeds.add("compiler", name, text.as_bytes()).map_err(io)?;
    }
    for (index, text) in COMPILER_MODULES.iter().enumerate() {
        seeds
            .add(
                "compiler",
                &format!("material-{index}.mdl"),
                text.as_bytes(),
            )
            .map_err(io)?;
        seeds
            .add(
                "analysis",
                &format!("material-{index}.mdl"),
                text.as_bytes(),
            )
            .map_err(io)?;
    }
    for (name, path) in &resources {
        let bytes = std::fs::read(path).map_err(io)?;
        let target = match path.extension().and_then(|extension| extension.to_str()) {
            Some("mbsdf") => "mbsdf",
            Some("ies") => "ies",
            _ => "image",
        };
        seeds.add(target, name, &bytes).map_err(io)?;
        let head = &bytes[..bytes.len().min(4096)];
        seeds.add("resource_heads", name, head).map_err(io)?;
    }
    for (index, (name, text)) in modules.iter().take(6).enumerate() {
        let session = lsp_session(text);
        seeds
            .add(
                "lsp_messages",
                &format!("{index}-{name}.jsonl"),
                session.as_bytes(),
            )
            .map_err(io)?;
        seeds
            .add(
                "lsp_framing",
                &format!("{index}-{name}.lsp"),
                &framed(&session),
            )
            .map_err(io)?;
        let archive = archive(&[("fuzzed/a.mdl", text), ("fuzzed/sub/b.mdl", "mdl 1.4;\n")]);
        seeds
            .add("archive", &format!("{index}-{name}.mdr"), &archive)
            .map_err(io)?;
    }
    seeds
        .add("lsp_framing", "malformed.lsp", MALFORMED_STREAM.as_bytes())
        .map_err(io)?;
    for name in mdl_preview::builtins::NAMES {
        let material = mdl_preview::builtins::builtin(name).expect("a listed built-in");
        let text = serde_json::to_string_pretty(&material).map_err(|error| error.to_string())?;
        seeds
            .add("material_json", &format!("{name}.json"), text.as_bytes())
            .map_err(io)?;
    }
    for (name, bytes) in gltf_meshes() {
        seeds.add("gltf", name, &bytes).map_err(io)?;
    }
    Ok(seeds.count)
}

/// A seed's file name: its path below the corpus, one component.
fn seed_name(corpus: &Path, path: &Path) -> String {
    let relative = path.strip_prefix(corpus).unwrap_or(path);
    relative.to_string_lossy().replace(['/', '\\'], "_")
}

/// Modules the compiler compiles whole: one of each kind of
/// distribution function, layer, mix and control flow.
const COMPILER_MODULES: &[&str] = &[
    "mdl 1.4;\nimport ::df::*;\nimport ::math::*;\n\
     export material diffuse(color tint = color(0.8, 0.2, 0.1), float roughness = 0.3)\n\
     = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint, roughness: roughness)));\n",
    "mdl 1.4;\nimport ::df::*;\n\
     export material layered(float weight = 0.5, float ior = 1.5)\n\
     = material(surface: material_surface(scattering: df::fresnel_layer(ior: ior, weight: weight,\n\
       layer: df::simple_glossy_bsdf(roughness_u: 0.1),\n\
       base: df::weighted_layer(weight: 0.5, layer: df::diffuse_reflection_bsdf(), base: df::diffuse_transmission_bsdf()))));\n",
    "mdl 1.4;\nimport ::df::*;\nimport ::state::*;\nimport ::math::*;\n\
     float stripes(float3 p, int n) {\n  float sum = 0.0;\n  for (int i = 0; i < n; ++i) {\n    sum += math::sin(p.x * float(i + 1));\n    if (sum > 2.0) break;\n  }\n  switch (n) { case 1: sum *= 2.0; case 2: sum += 1.0; break; default: sum = -sum; }\n  return sum;\n}\n\
     export material patterned(int n = 3, bool thin = false)\n\
     = let { float s = stripes(state::position(), n); color c = color(math::saturate(s)); }\n\
     in material(thin_walled: thin, surface: material_surface(\n\
       scattering: df::normalized_mix(components: df::bsdf_component[](\n\
         df::bsdf_component(weight: 0.5, component: df::diffuse_reflection_bsdf(tint: c)),\n\
         df::bsdf_component(weight: 0.5, component: df::specular_bsdf(mode: df::scatter_reflect_transmit))))),\n\
       volume: material_volume(absorption_coefficient: color(0.1)),\n\
       ior: color(1.33),\n\
       geometry: material_geometry(cutout_opacity: thin ? 0.5 : 1.0));\n",
    "mdl 1.4;\nimport ::df::*;\nimport ::tex::*;\n\
     export material textured(uniform texture_2d image = texture_2d(\"missing.png\", ::tex::gamma_srgb))\n\
     = material(surface: material_surface(\n\
       scattering: df::microfacet_ggx_smith_bsdf(roughness_u: 0.2, tint: tex::lookup_color(image, float2(0.5))),\n\
       emission: material_emission(emission: df::diffuse_edf(), intensity: color(0.1))));\n",
];

/// A scripted session of the language server over one document: every
/// request it answers at a few places, an incremental and a whole edit,
/// the configuration, the commands, and the close.
fn lsp_session(text: &str) -> String {
    let uri = "file:///workspace/fuzzed.mdl";
    let document = json!({"uri": uri});
    let lines: Vec<&str> = text.lines().collect();
    let places: Vec<Value> = [0usize, 3, 7, 12, 20]
        .iter()
        .map(|line| {
            let line = (*line).min(lines.len().saturating_sub(1));
            let character = lines.get(line).map_or(0, |text| text.len() / 2);
            json!({"line": line, "character": character})
        })
        .collect();
    let whole =
        json!({"start": {"line": 0, "character": 0}, "end": {"line": lines.len(), "character": 0}});
    let mut messages = vec![
        json!({"method": "workspace/didChangeConfiguration", "params": {"settings": {"mdl": {"searchPaths": ["/search"], "inlayHints": {"parameterNames": true}}}}}),
        json!({"method": "textDocument/didOpen", "params": {"textDocument": {"uri": uri, "languageId": "mdl", "version": 1, "text": text}}}),
    ];
    for place in &places {
        let at = json!({"textDocument": document, "position": place});
        for method in [
            "textDocument/hover",
            "textDocument/definition",
            "textDocument/declaration",
            "textDocument/typeDefinition",
            "textDocument/completion",
            "textDocument/signatureHelp",
            "textDocument/documentHighlight",
            "textDocument/prepareRename",
        ] {
            messages.push(json!({"method": method, "params": at}));
        }
        messages.push(json!({"method": "textDocument/references", "params": {"textDocument": document, "position": place, "context": {"includeDeclaration": true}}}));
        messages.push(json!({"method": "textDocument/rename", "params": {"textDocument": document, "position": place, "newName": "renamed"}}));
        messages.push(json!({"method": "textDocument/selectionRange", "params": {"textDocument": document, "positions": [place]}}));
        messages.push(json!({"method": "mdl/cursorMoved", "params": {"textDocument": document, "position": place}}));
    }
    let in_document = json!({"textDocument": document});
    for method in [
        "textDocument/semanticTokens/full",
        "textDocument/documentSymbol",
        "textDocument/foldingRange",
        "textDocument/codeLens",
        "textDocument/documentLink",
        "textDocument/documentColor",
        "textDocument/diagnostic",
        "mdl/syntaxTree",
    ] {
        messages.push(json!({"method": method, "params": in_document}));
    }
    let ranged = json!({"textDocument": document, "range": whole});
    messages.push(json!({"method": "textDocument/semanticTokens/range", "params": ranged}));
    messages.push(json!({"method": "textDocument/inlayHint", "params": ranged}));
    messages.push(json!({"method": "textDocument/codeAction", "params": {"textDocument": document, "range": whole, "context": {"diagnostics": []}}}));
    messages.push(json!({"method": "textDocument/formatting", "params": {"textDocument": document, "options": {"tabSize": 4, "insertSpaces": true}}}));
    messages.push(json!({"method": "textDocument/rangeFormatting", "params": {"textDocument": document, "range": whole, "options": {"tabSize": 4, "insertSpaces": true}}}));
    messages.push(json!({"method": "textDocument/colorPresentation", "params": {"textDocument": document, "range": whole, "color": {"red": 0.5, "green": 0.25, "blue": 1.0, "alpha": 1.0}}}));
    messages.push(json!({"method": "workspace/symbol", "params": {"query": "mat"}}));
    messages.push(json!({"method": "workspace/diagnostic", "params": {"previousResultIds": []}}));
    messages.push(json!({"method": "textDocument/semanticTokens/full/delta", "params": {"textDocument": document, "previousResultId": "1"}}));
    messages.push(json!({"method": "textDocument/didChange", "params": {"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"range": {"start": places[2], "end": places[3]}, "text": "float x = 1.0;\n"}]}}));
    messages.push(json!({"method": "textDocument/hover", "params": {"textDocument": document, "position": places[2]}}));
    messages.push(json!({"method": "textDocument/didChange", "params": {"textDocument": {"uri": uri, "version": 3}, "contentChanges": [{"text": text}]}}));
    messages.push(json!({"method": "workspace/executeCommand", "params": {"command": "mdl.previewSetParameter", "arguments": [{"name": "tint", "value": [0.1, 0.2, 0.3]}]}}));
    messages.push(json!({"method": "workspace/executeCommand", "params": {"command": "mdl.previewScreenshot", "arguments": [{"path": "/shot.png", "samples": 1}]}}));
    messages.push(json!({"method": "workspace/didChangeWatchedFiles", "params": {"changes": [{"uri": "file:///workspace/other.mdl", "type": 1}]}}));
    messages.push(json!({"method": "$/cancelRequest", "params": {"id": 3}}));
    messages.push(json!({"method": "textDocument/didSave", "params": {"textDocument": document}}));
    messages.push(json!({"method": "textDocument/didClose", "params": {"textDocument": document}}));
    let mut session: String = messages
        .iter()
        .map(|message| format!("{message}\n"))
        .collect();
    session.push('\n');
    session
}

/// A session as the base protocol frames it, each message with its
/// `Content-Length` and an id where it is a request.
fn framed(session: &str) -> Vec<u8> {
    let mut stream = Vec::new();
    for (id, line) in session.lines().filter(|line| !line.is_empty()).enumerate() {
        let mut message: Value = serde_json::from_str(line).expect("the session is JSON");
        message["jsonrpc"] = json!("2.0");
        if !message["method"]
            .as_str()
            .is_some_and(|method| method.starts_with("textDocument/did"))
        {
            message["id"] = json!(id);
        }
        let body = message.to_string();
        stream.extend(format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes());
    }
    stream
}

/// The malformed messages of the hardening issue in one stream.
const MALFORMED_STREAM: &str = "Content-Length: 5\r\n\r\nhello\
    Content-Length: 2\r\n\r\n[]\
    Content-Length: 27\r\n\r\n{\"jsonrpc\":\"1.0\",\"id\":1}\r\n\
    Content-Length: nope\r\n\r\n{}\
    X-Unknown: 1\r\nContent-Length: 40\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":{},\"method\":\"a\"}\
    \r\n\r\nContent-Length: 999999999999\r\n\r\n\
    Content-Length: 44\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":2,\"method\":\"$/unknown\"}";

/// An MDL archive (section 24.1): the marker, then a ZIP whose first
/// entry is the stored MANIFEST.
fn archive(modules: &[(&str, &str)]) -> Vec<u8> {
    use std::io::Write;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("MANIFEST", stored).expect("an entry starts");
    let mut manifest = String::from("mdl=\"1.4\"\nversion=\"1.0.0\"\n");
    for (name, _) in modules {
        manifest.push_str(&format!(
            "module=\"::{}\"\n",
            name.trim_end_matches(".mdl").replace('/', "::")
        ));
    }
    zip.write_all(manifest.as_bytes())
        .expect("the manifest is written");
    for (name, text) in modules {
        zip.start_file(*name, deflated).expect("an entry starts");
        zip.write_all(text.as_bytes())
            .expect("the module is written");
    }
    let zip = zip.finish().expect("the archive is written").into_inner();
    let mut bytes = mdl_analysis::archive::MARKER.to_vec();
    bytes.extend(zip);
    bytes
}

/// A triangle as `.gltf` files (its buffer beside it as `buffer.bin`, as
/// the target writes it, and inline as a data URI) and as a `.glb`.
fn gltf_meshes() -> Vec<(&'static str, Vec<u8>)> {
    let document = |uri: &str| {
        json!({
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0, "children": [1]}, {"mesh": 0, "translation": [1.0, 0.0, 0.0]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
            "buffers": [{"uri": uri, "byteLength": 84}],
            "bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 36},
                {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                {"buffer": 0, "byteOffset": 72, "byteLength": 6}
            ],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
                {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}
            ]
        })
    };
    let mut buffer: Vec<u8> = [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0,
    ]
    .iter()
    .flat_map(|value| value.to_le_bytes())
    .collect();
    buffer.extend([0u16, 1, 2].iter().flat_map(|index| index.to_le_bytes()));
    buffer.extend([0, 0]);
    let data_uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::encode(&buffer)
    );
    let beside = document("buffer.bin").to_string().into_bytes();
    let inline = document(&data_uri).to_string().into_bytes();
    let mut binary = document("");
    binary["buffers"] = json!([{"byteLength": 84}]);
    let mut json_chunk = binary.to_string().into_bytes();
    while json_chunk.len() % 4 != 0 {
        json_chunk.push(b' ');
    }
    let mut glb = Vec::new();
    let total = 12 + 8 + json_chunk.len() + 8 + buffer.len();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend((total as u32).to_le_bytes());
    glb.extend((json_chunk.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(json_chunk);
    glb.extend((buffer.len() as u32).to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(buffer);
    vec![
        ("beside.gltf", beside),
        ("inline.gltf", inline),
        ("binary.glb", glb),
    ]
}
