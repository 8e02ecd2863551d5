//! Runs the WGSL distribution functions of `shaders/df.wgsl` on arrays of
//! directions in a compute pass, so that tests can hold them to the CPU
//! reference models (`reference`): the values, the densities and the
//! directions their sampling draws.

use wgpu::util::DeviceExt;

use crate::render::Gpu;

/// One evaluation: the value (the BSDF times |cos θi|) and the density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluated {
    pub value: [f32; 3],
    pub pdf: f32,
}

/// One sample: the direction, the weight (value / density) and the
/// density; `valid` false where the sampler gave none, `delta` true for a
/// sample of a delta lobe (its `pdf` the discrete probability).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled {
    pub wi: [f32; 3],
    pub weight: [f32; 3],
    pub pdf: f32,
    pub valid: bool,
    pub delta: bool,
}

/// `eval` and `pdf` are WGSL expressions of `wo` and `wi` (local
/// directions, z the normal), e.g. `ggx_eval(vec3<f32>(1.0), 0.3, 0.3, wo,
/// wi)`.
pub fn evaluate(
    gpu: &Gpu,
    eval: &str,
    pdf: &str,
    pairs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Evaluated>, String> {
    evaluate_with_prefix(gpu, "", None, eval, pdf, pairs)
}

/// As [`evaluate`], with `prefix` (generated code, helpers) before the
/// kernel and, with `data`, the storage buffer `measured_data`.
pub fn evaluate_with_prefix(
    gpu: &Gpu,
    prefix: &str,
    data: Option<&[f32]>,
    eval: &str,
    pdf: &str,
    pairs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Evaluated>, String> {
    let kernel = format!(
        "@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec4<f32>>;
@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if i >= arrayLength(&outputs) {{ return; }}
    let wo = inputs[2u * i].xyz;
    let wi = inputs[2u * i + 1u].xyz;
    outputs[i] = vec4<f32>({eval}, {pdf});
}}"
    );
    let inputs: Vec<[f32; 4]> = pairs
        .iter()
        .flat_map(|(wo, wi)| [[wo[0], wo[1], wo[2], 0.0], [wi[0], wi[1], wi[2], 0.0]])
        .collect();
    let out = run(gpu, prefix, data, &kernel, &inputs, pairs.len(), 1)?;
    Ok(out
        .iter()
        .map(|v| Evaluated {
            value: [v[0], v[1], v[2]],
            pdf: v[3],
        })
        .collect())
}

/// `sample` is a WGSL expression of `wo` and `u` (three uniform numbers)
/// giving a `LobeSample`, e.g. `ggx_sample(vec3<f32>(1.0), 0.3, 0.3, wo,
/// u)`.
pub fn sample(
    gpu: &Gpu,
    sample: &str,
    inputs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Sampled>, String> {
    sample_with(gpu, "", None, sample, inputs)
}

fn sample_with(
    gpu: &Gpu,
    prefix: &str,
    data: Option<&[f32]>,
    sample: &str,
    inputs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Sampled>, String> {
    let kernel = format!(
        "@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec4<f32>>;
@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if 2u * i >= arrayLength(&outputs) {{ return; }}
    let wo = inputs[2u * i].xyz;
    let u = inputs[2u * i + 1u].xyz;
    let s: LobeSample = {sample};
    var valid = 0.0;
    if s.valid {{ valid = 1.0; }}
    if s.delta {{ valid += 2.0; }}
    outputs[2u * i] = vec4<f32>(s.wi, s.pdf);
    outputs[2u * i + 1u] = vec4<f32>(s.weight, valid);
}}"
    );
    let flat: Vec<[f32; 4]> = inputs
        .iter()
        .flat_map(|(wo, u)| [[wo[0], wo[1], wo[2], 0.0], [u[0], u[1], u[2], 0.0]])
        .collect();
    let out = run(gpu, prefix, data, &kernel, &flat, inputs.len(), 2)?;
    Ok(out
        .chunks(2)
        .map(|pair| Sampled {
            wi: [pair[0][0], pair[0][1], pair[0][2]],
            pdf: pair[0][3],
            weight: [pair[1][0], pair[1][1], pair[1][2]],
            valid: pair[1][3] % 2.0 > 0.5,
            delta: pair[1][3] > 1.5,
        })
        .collect())
}

/// The generated code of `material` (`codegen`, constant inputs only: the
/// probe binds no parameter buffer) on direction pairs: the value is what
/// the integrator sums, `Σ lobe_weights · lobe_eval` over the front's
/// lobes, and the density is the integrator's mixture, each lobe's
/// `lobe_pdf` weighted by the luminance of its weight.
pub fn evaluate_material(
    gpu: &Gpu,
    material: &crate::material::Material,
    pairs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Evaluated>, String> {
    let generated = crate::codegen::material_wgsl(material)?;
    let eval = "material_value(wo, wi)";
    let pdf = "material_density(wo, wi)";
    let helpers = "fn probe_luminance(c: vec3<f32>) -> f32 { return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722)); }
fn material_value(wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    material_evaluate();
    var value = vec3<f32>(0.0);
    var weights = lobe_weights(wo);
    for (var lobe = 0u; lobe < FRONT_COUNT; lobe++) {
        value += weights[lobe] * lobe_eval(lobe, wo, wi);
    }
    return value;
}
fn material_density(wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    material_evaluate();
    var total = 0.0;
    var pdf = 0.0;
    var weights = lobe_weights(wo);
    for (var lobe = 0u; lobe < FRONT_COUNT; lobe++) {
        let w = probe_luminance(weights[lobe]);
        total += w;
        if !lobe_is_delta(lobe) {
            pdf += w * lobe_pdf(lobe, wo, wi);
        }
    }
    if total <= 0.0 {
        return 0.0;
    }
    return pdf / total;
}";
    let prefix = format!("{generated}\n{helpers}");
    evaluate_with_prefix(gpu, &prefix, None, eval, pdf, pairs)
}

/// The value of `material`'s function `function` (one of its
/// `functions`, as the compiler emits them for varying inputs) at shading
/// states whose position and texture coordinate are each of `points`
/// (the normal +z, the tangents x and y); a float is the first component.
/// Constant inputs only, as for [`evaluate_material`]; the material's
/// textures are bound.
pub fn evaluate_function(
    gpu: &Gpu,
    material: &crate::material::Material,
    function: &str,
    points: &[[f32; 3]],
) -> Result<Vec<[f32; 3]>, String> {
    let declared = material
        .function(function)
        .ok_or_else(|| format!("the material has no function `{function}`"))?;
    let generated = crate::codegen::material_wgsl(material)?;
    let value = match declared.returns {
        crate::material::FunctionType::Float => "vec3<f32>(value, 0.0, 0.0)",
        _ => "value",
    };
    let kernel = format!(
        "@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec4<f32>>;
@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if i >= arrayLength(&outputs) {{ return; }}
    let p = inputs[i].xyz;
    let state = ShadingState(p, vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(0.0, 0.0, 1.0), p, vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0));
    let value = material_fn_{function}(state);
    outputs[i] = vec4<f32>({value}, 0.0);
}}"
    );
    let inputs: Vec<[f32; 4]> = points.iter().map(|p| [p[0], p[1], p[2], 0.0]).collect();
    // Textures and measured data are in the buffer the integrator has.
    let data = if material.resources().is_empty() {
        None
    } else {
        Some(crate::resources::measured_data(material)?)
    };
    let out = run(
        gpu,
        &generated,
        data.as_deref(),
        &kernel,
        &inputs,
        points.len(),
        1,
    )?;
    Ok(out.iter().map(|v| [v[0], v[1], v[2]]).collect())
}

/// Samples of lobe `lobe` of `material`'s generated code
/// (`lobe_sample(lobe, wo, u, material_ior())` after `material_evaluate()`), its modifiers' factors
/// included; constant inputs only.
pub fn sample_material(
    gpu: &Gpu,
    material: &crate::material::Material,
    lobe: u32,
    inputs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Sampled>, String> {
    let generated = crate::codegen::material_wgsl(material)?;
    let prefix = format!(
        "{generated}
fn material_sample(lobe: u32, wo: vec3<f32>, u: vec3<f32>) -> LobeSample {{
    material_evaluate();
    return lobe_sample(lobe, wo, u, material_ior());
}}"
    );
    sample_with(
        gpu,
        &prefix,
        None,
        &format!("material_sample({lobe}u, wo, u)"),
        inputs,
    )
}

/// As [`evaluate`], with `shaders/measured.wgsl` and `data` bound as its
/// `measured_data` buffer; `prefix` is WGSL put before the kernel (e.g. a
/// function returning the `MeasuredTable` that `eval` and `pdf` pass).
pub fn evaluate_measured(
    gpu: &Gpu,
    data: &[f32],
    prefix: &str,
    eval: &str,
    pdf: &str,
    pairs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Evaluated>, String> {
    evaluate_with_prefix(gpu, prefix, Some(data), eval, pdf, pairs)
}

/// As [`sample`], with `shaders/measured.wgsl` and `data` as for
/// [`evaluate_measured`].
pub fn sample_measured(
    gpu: &Gpu,
    data: &[f32],
    prefix: &str,
    sample: &str,
    inputs: &[([f32; 3], [f32; 3])],
) -> Result<Vec<Sampled>, String> {
    sample_with(gpu, prefix, Some(data), sample, inputs)
}

/// Runs `kernel`, with df.wgsl and then `prefix` (e.g. a material's
/// generated code) before it, over `count` items writing `per_item` vec4s
/// each. With `data`, measured.wgsl comes after df.wgsl and `data` is its
/// `measured_data` (binding 2).
fn run(
    gpu: &Gpu,
    prefix: &str,
    data: Option<&[f32]>,
    kernel: &str,
    inputs: &[[f32; 4]],
    count: usize,
    per_item: usize,
) -> Result<Vec<[f32; 4]>, String> {
    let measured = if data.is_some() {
        concat!(
            "@group(0) @binding(2) var<storage, read> measured_data: array<f32>;\n",
            include_str!("shaders/measured.wgsl")
        )
    } else {
        ""
    };
    let source = format!(
        "{}\n{}\n{measured}\n{prefix}\n{kernel}",
        crate::wgsl_constants::prelude(),
        include_str!("shaders/df.wgsl")
    );
    crate::shader::validate(&source)?;
    let device = &gpu.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("probe"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("probe"),
        layout: None,
        module: &module,
        entry_point: Some("probe"),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("probe inputs"),
        contents: bytemuck::cast_slice(inputs),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (count * per_item * 16) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("probe outputs"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    // A storage buffer may not be empty: one float stands in for no data.
    let table = data.map(|d| {
        let contents: &[f32] = if d.is_empty() { &[0.0] } else { d };
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("probe measured data"),
            contents: bytemuck::cast_slice(contents),
            usage: wgpu::BufferUsages::STORAGE,
        })
    });
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: input.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: output.as_entire_binding(),
        },
    ];
    if let Some(table) = &table {
        entries.push(wgpu::BindGroupEntry {
            binding: 2,
            resource: table.as_entire_binding(),
        });
    }
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("probe"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups((count as u32).div_ceil(64), 1, 1);
    }
    gpu.queue.submit([encoder.finish()]);
    crate::render::read_back(gpu, &output)
}
