//! MDL functions whose control flow depends on the shading state, compiled
//! to WGSL functions (`preview/src/compile/generate.rs`): snapshots of the
//! generated WGSL per feature of section 12 (statements) and of sections
//! 6-8 (arrays, structs, enums), each validated by naga as part of the
//! material's shader; and a differential test, on the GPU (lavapipe
//! without one), of the generated code against the compiler's own
//! evaluation of the same function with constant arguments.

use std::collections::BTreeMap;
use std::path::Path;

use expect_test::{Expect, expect};
use mdl_analysis::AnalysisHost;
use mdl_preview::compile::{CompileMessage, Compiled, compile};
use mdl_preview::material::{Bsdf, Input, Value};
use mdl_preview::render::Gpu;

/// Compiles the material `m` of a module holding `text`; with `root`, the
/// module sits beside that search root's modules (`::base`).
fn compile_text(text: &str, root: Option<&Path>) -> Result<Compiled, Vec<CompileMessage>> {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    let files = BTreeMap::from([("/m.mdl".to_string(), file)]);
    let mut roots = Vec::new();
    if let Some(root) = root {
        let mut corpus = BTreeMap::new();
        let text = std::fs::read_to_string(root.join("base.mdl")).expect("the corpus' base.mdl");
        corpus.insert("/base.mdl".to_string(), host.add_file(text));
        roots.push((root.display().to_string(), corpus));
    }
    roots.insert(0, ("/fixture".to_string(), files));
    host.set_search_roots(roots);
    compile(&host, file, Some("m"))
}

fn compiled(text: &str) -> Compiled {
    match compile_text(text, None) {
        Ok(compiled) => compiled,
        Err(errors) => panic!("the fixture does not compile: {errors:#?}"),
    }
}

/// A module with `functions` and a material whose tint is `tint`, a
/// colour expression of them.
fn module(functions: &str, tint: &str) -> String {
    format!(
        "mdl 1.4;\nimport ::df::*;\nimport ::state::*;\nimport ::math::*;\n{functions}\n\
         export material m() = material(surface: material_surface(\
             scattering: df::diffuse_reflection_bsdf(tint: {tint})));\n"
    )
}

/// The generated declarations of a material: what the snapshots show.
fn declarations(functions: &str, tint: &str) -> String {
    let compiled = compiled(&module(functions, tint));
    assert!(
        compiled.warnings.is_empty(),
        "warnings: {:#?}",
        compiled.warnings
    );
    compiled.material.declarations.join("\n")
}

fn check(functions: &str, tint: &str, expected: Expect) {
    expected.assert_eq(&declarations(functions, tint));
}

const U: &str = "state::texture_coordinate(0).x";

#[test]
fn an_if_on_the_state_and_early_returns() {
    // Section 12.4 (if), 12.10 (return).
    check(
        "float f(float x) { if (x < 0.25) return 1.0; else if (x > 0.75) { return 2.0; } float y = x * 2.0; return y; }",
        &format!("color(f({U}))"),
        expect![[r#"
            fn mdl_m_f_0(state: ShadingState, p0_x: f32) -> f32 {
                if (p0_x < 0.25) {
                    return 1.0;
                } else {
                    if (p0_x > 0.75) {
                        return 2.0;
                    }
                }
                var l0: f32 = (p0_x * 2.0);
                return l0;
            }"#]],
    );
}

#[test]
fn loops_with_break_and_continue() {
    // Sections 12.6 (while), 12.7 (do), 12.8 (for), 12.11 (break,
    // continue): `continue` in a `for` runs the update, in a `do` the test.
    check(
        "float f(float x) {\n\
             float s = 0.0;\n\
             for (int i = 0; i < 10; i++) { if (s > x * 4.0) break; if (i % 2 == 1) continue; s += x; }\n\
             int n = 0;\n\
             while (s > 1.0) { s -= 1.0; n++; }\n\
             do { s *= 0.5; n--; } while (n > 0);\n\
             return s;\n\
         }",
        &format!("color(f({U}))"),
        expect![[r#"
            fn mdl_m_f_0(state: ShadingState, p0_x: f32) -> f32 {
                var l0: f32 = 0.0;
                var l1: i32 = 0i;
                loop {
                    if (!(l1 < 10i)) {
                        break;
                    }
                    if (l0 > (p0_x * 4.0)) {
                        break;
                    }
                    if ((l1 % 2i) == 1i) {
                        continue;
                    }
                    l0 = (l0 + p0_x);
                    continuing {
                        l1 = (l1 + 1i);
                    }
                }
                var l2: i32 = 0i;
                loop {
                    if (!(l0 > 1.0)) {
                        break;
                    }
                    l0 = (l0 - 1.0);
                    l2 = (l2 + 1i);
                }
                loop {
                    l0 = (l0 * 0.5);
                    l2 = (l2 - 1i);
                    continuing {
                        break if (!(l2 > 0i));
                    }
                }
                return l0;
            }"#]],
    );
}

#[test]
fn a_switch_with_grouped_labels_fall_through_and_no_default() {
    // Section 12.9: cases fall through to the next until a `break`; WGSL's
    // do not, so each clause carries the bodies it falls into.
    check(
        "float f(int k) {\n\
             float r = 0.0;\n\
             switch (k) { case 0: case 1: r = 1.0; break; case 2: r = 2.0; case 3: r += 3.0; break; }\n\
             return r;\n\
         }",
        &format!("color(f(int({U} * 4.0)))"),
        expect![[r#"
            fn mdl_m_f_0(state: ShadingState, p0_k: i32) -> f32 {
                var l0: f32 = 0.0;
                switch p0_k {
                    case 0i, 1i: {
                        l0 = 1.0;
                        break;
                    }
                    case 2i: {
                        l0 = 2.0;
                        l0 = (l0 + 3.0);
                        break;
                    }
                    case 3i: {
                        l0 = (l0 + 3.0);
                        break;
                    }
                    case default: {
                    }
                }
                return l0;
            }"#]],
    );
}

#[test]
fn structs_as_locals_parameters_and_results_with_member_assignment() {
    // Section 8 (structs): field defaults, member assignment, a struct
    // passed and returned.
    check(
        "struct pair { float3 b; float a = 0.5; };\n\
         pair make(float x) { pair p; if (x > 0.5) p.a = x; p.b.y = x; return p; }\n\
         float sum(pair p) { if (p.a > 0.7) return p.a + p.b.y; return p.a; }",
        &format!("color(sum(make({U})))"),
        expect![[r#"
            struct mdl_m_pair_0 {
                f_b: vec3<f32>,
                f_a: f32,
            }
            fn mdl_m_make_0(state: ShadingState, p0_x: f32) -> mdl_m_pair_0 {
                var l0: mdl_m_pair_0 = mdl_m_pair_0(vec3<f32>(0.0, 0.0, 0.0), 0.5);
                if (p0_x > 0.5) {
                    l0.f_a = p0_x;
                }
                l0.f_b.y = p0_x;
                return l0;
            }
            fn mdl_m_sum_1(state: ShadingState, p0_p: mdl_m_pair_0) -> f32 {
                if (p0_p.f_a > 0.7) {
                    return (p0_p.f_a + p0_p.f_b.y);
                }
                return p0_p.f_a;
            }"#]],
    );
}

#[test]
fn arrays_indexed_at_run_time_local_and_constant() {
    // Sections 6.11 (arrays), 6.5 (module constants): a constant array
    // indexed by the state becomes a private variable of the module (which
    // drivers index in place, where a `const` would be copied for each
    // index); a local one a variable.
    check(
        "const float[4] table = float[](0.1, 0.2, 0.4, 0.8);\n\
         float f(int i, float x) { float[3] local; for (int k = 0; k < 3; ++k) local[k] = table[k + 1] * x; return local[i % 3] + table[i & 3]; }",
        &format!("color(f(int({U} * 8.0), {U}))"),
        expect![[r#"
            var<private> mdl_constant_0: array<f32, 4> = array<f32, 4>(0.1, 0.2, 0.4, 0.8);
            fn mdl_m_f_0(state: ShadingState, p0_i: i32, p1_x: f32) -> f32 {
                var l0: array<f32, 3> = array<f32, 3>(0.0, 0.0, 0.0);
                var l1: i32 = 0i;
                loop {
                    if (!(l1 < 3i)) {
                        break;
                    }
                    l0[l1] = (mdl_constant_0[(l1 + 1i)] * p1_x);
                    continuing {
                        l1 = (l1 + 1i);
                    }
                }
                return (l0[(p0_i % 3i)] + mdl_constant_0[(p0_i & 3i)]);
            }"#]],
    );
}

#[test]
fn operands_read_twice_are_computed_once() {
    // Section 20.2: `average` reads each component of its operand and
    // `fmod` each operand twice (x - y * trunc(x / y)); an operand that is
    // a call is bound to a `let` and computed once (`base.mdl`'s bump
    // textures average texel lookups).
    check(
        "float f(float3 v, float x) { if (x > 0.5) return math::average(math::normalize(v + x)) + math::fmod(math::sin(x), math::cos(x)); return 0.0; }",
        &format!("color(f(float3({U}), {U}))"),
        expect![[r#"
            fn mdl_m_f_0(state: ShadingState, p0_v: vec3<f32>, p1_x: f32) -> f32 {
                if (p1_x > 0.5) {
                    let v0 = normalize((p0_v + p1_x));
                    let v1 = sin(p1_x);
                    let v2 = cos(p1_x);
                    return ((((v0.x + v0.y) + v0.z) / 3.0) + (v1 - (v2 * trunc((v1 / v2)))));
                }
                return 0.0;
            }"#]],
    );
}

#[test]
fn size_deferred_arrays_get_one_function_per_size_and_overloads_their_own_names() {
    // Section 7 (size-deferred arrays `T[<n>]`), 12.3 (overloads).
    let text = "float total(float[<n>] values, float x) { float s = 0.0; for (int i = 0; i < n; ++i) { if (values[i] > x) s += values[i]; } return s; }\n\
                float g(float x) { if (x > 0.5) return 1.0; return 0.0; }\n\
                float g(int x) { if (x > 2) return 1.0; return 0.0; }";
    let tint = format!(
        "color(total(float[](0.1, {U}), {U}) + total(float[](0.2, 0.4, {U}), {U}) + total(float[](0.3, 0.7), {U}) + g({U}) + g(int({U} * 4.0)))"
    );
    let generated = declarations(text, &tint);
    let names: Vec<&str> = generated
        .lines()
        .filter_map(|line| line.strip_prefix("fn "))
        .map(|rest| rest.split('(').next().unwrap_or(""))
        .collect();
    // Two sizes passed, one constant array baked in.
    assert_eq!(
        names,
        [
            "mdl_m_total_0",
            "mdl_m_total_1",
            "mdl_m_total_2",
            "mdl_m_g_3",
            "mdl_m_g_4"
        ]
    );
    assert!(
        generated.contains("p0_values: array<f32, 2>"),
        "{generated}"
    );
    assert!(
        generated.contains("p0_values: array<f32, 3>"),
        "{generated}"
    );
    assert!(
        generated.contains("var<private> mdl_constant_0: array<f32, 2> = array<f32, 2>(0.3, 0.7);"),
        "{generated}"
    );
    assert!(generated.contains("p0_x: i32"), "{generated}");
}

#[test]
fn parameters_assigned_in_the_body_are_copied_and_known_enums_are_baked_in() {
    // Sections 12.3 (parameters are values the body may change), 9
    // (enums), 6.8 (bit operations).
    check(
        "enum mode { low = 1, high = 4 };\n\
         int f(int bits, mode m) { while (bits > 16) bits = bits >> 1; if (m == high) return bits ^ 5; return bits | int(m); }",
        &format!("color(float(f(int({U} * 64.0), high)) / 16.0)"),
        expect![[r#"
            fn mdl_m_f_0(state: ShadingState, p0_bits: i32) -> i32 {
                var l0: i32 = p0_bits;
                loop {
                    if (!(l0 > 16i)) {
                        break;
                    }
                    l0 = (l0 >> u32(1i));
                }
                return (l0 ^ 5i);
            }"#]],
    );
}

/// Fixture functions of every kind of statement, as `(name, MDL)`: each
/// takes a float.
const FUNCTIONS: &str = "\
struct acc { float sum; int count = 0; };\n\
const int[8] primes = int[](2, 3, 5, 7, 11, 13, 17, 19);\n\
float looped(float x) { float s = 0.0; for (int i = 0; i < 12; i++) { if (s > x * 9.0) break; if (i % 3 == 2) continue; s += x * float(i) + 0.125; } return s; }\n\
float switched(float x) { int k = int(x * 5.0); float r = 0.25; switch (k) { case 0: r = x; break; case 1: case 2: r = x * x; case 3: r += 1.0; break; default: r = math::sin(x * 7.0); } return r; }\n\
acc accumulate(float x) { acc a; a.sum = 0.0; int i = 0; while (a.sum < x * 10.0) { a.sum += float(primes[i & 7]) * x; a.count++; i += 3; } return a; }\n\
float structured(float x) { acc a = accumulate(x); return a.sum / float(a.count); }\n\
float matrices(float x) { float3x3 t = float3x3(x, 1.0, 2.0, 3.0, x * x, 5.0, 6.0, 7.0, x); float s = 0.0; for (int i = 0; i < 3; ++i) { if (t[i].y > x) s += t[i].y; } return s + t[2].x * t[1][1]; }\n\
float indexed(float x) { float[5] t; for (int i = 0; i < 5; ++i) t[i] = math::pow(x, float(i)); int j = int(x * 13.0) % 5; do { j -= 2; } while (j > 1); return t[j < 0 ? 0 : j] + t[(j + 3) % 5]; }\n";

const CALLS: [&str; 5] = [
    "looped",
    "switched",
    "structured",
    "indexed",
    "looped_noise",
];

/// The constant value of the material's tint.
fn constant_tint(compiled: &Compiled) -> [f32; 3] {
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    match tint {
        Input::Constant(Value::Color(rgb)) => *rgb,
        Input::Constant(Value::Float(v)) => [*v; 3],
        other => panic!("the tint is not folded: {other:?}"),
    }
}

fn function_of_tint(compiled: &Compiled) -> String {
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    match tint {
        Input::Function { function } => function.clone(),
        other => panic!("the tint is not a function of the state: {other:?}"),
    }
}

fn agree(gpu: [f32; 3], cpu: [f32; 3]) -> bool {
    gpu.iter()
        .zip(cpu)
        .all(|(g, c)| (g - c).abs() <= 1e-5 * g.abs().max(c.abs()).max(1e-2))
}

/// `call(X)` compiled with `X` from the state and run on the GPU at the
/// points' `x`, against `call(x)` folded by the compiler for each point;
/// whether the call generated WGSL functions.
fn differential(
    gpu: &Gpu,
    functions: &str,
    call: &str,
    root: Option<&Path>,
    points: &[f32],
) -> bool {
    let dynamic = compile_text(
        &module(functions, &format!("color({})", call.replace("X", U))),
        root,
    )
    .unwrap_or_else(|errors| panic!("{call}: {errors:#?}"));
    assert!(
        dynamic.warnings.is_empty(),
        "{call}: {:#?}",
        dynamic.warnings
    );
    let function = function_of_tint(&dynamic);
    let states: Vec<[f32; 3]> = points.iter().map(|x| [*x, 0.37, 0.61]).collect();
    let on_gpu = mdl_preview::probe::evaluate_function(gpu, &dynamic.material, &function, &states)
        .unwrap_or_else(|error| panic!("{call}: {error}"));
    for (x, gpu_value) in points.iter().zip(on_gpu) {
        let constant = format!("{x:?}");
        let call_at_x = call.replace("X", &format!("float3({constant}, 0.37, 0.61).x"));
        let folded = compile_text(&module(functions, &format!("color({call_at_x})")), root)
            .unwrap_or_else(|errors| panic!("{call_at_x}: {errors:#?}"));
        let cpu_value = constant_tint(&folded);
        assert!(
            agree(gpu_value, cpu_value),
            "{call} at x = {x}: GPU {gpu_value:?}, compiler {cpu_value:?}"
        );
    }
    !dynamic.material.declarations.is_empty()
}

#[test]
fn generated_functions_agree_with_the_compilers_evaluation() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let points = [0.03, 0.17, 0.29, 0.41, 0.5, 0.63, 0.77, 0.88, 0.99];
    let functions = format!(
        "{FUNCTIONS}float looped_noise(float x) {{ return looped(x) * switched(x) + indexed(x); }}\n"
    );
    for call in CALLS {
        let generated = differential(&gpu, &functions, &format!("{call}(X)"), None, &points);
        assert!(generated, "{call} generates no function");
    }
}

/// `math::blackbody` (20.2) of a temperature known only in the shader,
/// from 600 K to 19,800 K, against the compiler's folding of it.
#[test]
fn blackbody_in_the_shader_agrees_with_the_compilers_evaluation() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let points = [0.03, 0.06, 0.1, 0.16, 0.25, 0.33, 0.5, 0.75, 0.99];
    let declared = differential(&gpu, "", "math::blackbody(X * 20000.0)", None, &points);
    assert!(declared, "the shader declares no blackbody function");
}

/// With the corpus: `base.mdl`'s noise functions (loops over octaves,
/// constant permutation tables, structs) on the GPU against the compiler.
#[test]
fn base_mdl_noise_agrees_with_the_compilers_evaluation() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus/mdl-sdk-2019");
    if !root.join("base.mdl").exists() {
        eprintln!("skipped: no corpus at {}", root.display());
        return;
    }
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let points = [0.11, 0.32, 0.58, 0.93];
    let calls = [
        "base::perlin_noise_texture(uvw: base::texture_coordinate_info(position: float3(X * 7.0, 1.3, 2.1)), noise_levels: 3).mono",
        "base::worley_noise_texture(uvw: base::texture_coordinate_info(position: float3(X * 5.0, 0.7, 0.2))).mono",
        "base::flow_noise_texture(uvw: base::texture_coordinate_info(position: float3(X * 3.0, 0.4, 1.9))).mono",
    ];
    let mut generated = 0;
    for call in calls {
        generated += usize::from(differential(
            &gpu,
            "import ::base::*;",
            call,
            Some(&root),
            &points,
        ));
    }
    // Perlin's and Worley's noise loop over what the state decides.
    assert!(
        generated >= 2,
        "{generated} of the calls generate functions"
    );
}
