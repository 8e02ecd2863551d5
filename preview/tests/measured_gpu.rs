//! `shaders/measured.wgsl` against the CPU reference (`reference::measured`,
//! `measured::ies`), run on the GPU by `probe` (lavapipe through
//! `VK_ICD_FILENAMES` on machines without one): values and densities of
//! `measured_bsdf` on random direction pairs from both hemispheres, the
//! GPU's samples (the same directions as the reference's from the same
//! numbers, and a chi-square test against the reference density), and the
//! light profile lookup (MDL 1.4 sections 21.1.4 and 21.2).

use mdl_preview::measured::{LightProfile, Mbsdf, ies::light_profile_table_eval};
use mdl_preview::probe::{evaluate_measured, sample_measured};
use mdl_preview::reference::measured::{MeasuredBsdf, MeasuredTable};
use mdl_preview::reference::stats::chi2_directions;
use mdl_preview::reference::{Bsdf, Pcg32, ScatterMode, Vec3, sample_uniform_sphere};
use mdl_preview::render::Gpu;
use std::path::Path;

fn gpu() -> Gpu {
    Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)")
}

/// An MBSDF file with a reflection and a transmission block of smooth
/// synthetic data (a constant and a lobe around the mirror direction).
fn synthetic() -> Mbsdf {
    let mut b = b"NVIDIA ARC MBSDF V1\n".to_vec();
    for (ident, n, m, scale) in [
        ("MBSDF_DATA_REFLECTION", 9u32, 11u32, 1.0f32),
        ("MBSDF_DATA_TRANSMISSION", 6, 7, 0.3),
    ] {
        b.extend_from_slice(format!("{ident}=\n").as_bytes());
        for u in [1u32, n, m] {
            b.extend_from_slice(&u.to_le_bytes());
        }
        for i in 0..n {
            for o in 0..n {
                for p in 0..m {
                    let ti = i as f32 / (n - 1) as f32 * std::f32::consts::FRAC_PI_2;
                    let to = o as f32 / (n - 1) as f32 * std::f32::consts::FRAC_PI_2;
                    let ph = p as f32 / (m - 1) as f32 * std::f32::consts::PI;
                    let c = ti.cos() * to.cos() - ti.sin() * to.sin() * ph.cos();
                    let lobe = 0.5 * ((c - 1.0) * 6.0).exp();
                    for v in [0.1 + lobe, 0.05 + lobe, 0.02 + 0.5 * lobe] {
                        b.extend_from_slice(&(scale * v).to_le_bytes());
                    }
                }
            }
        }
    }
    Mbsdf::parse(&b).unwrap()
}

fn carpaint() -> Option<Mbsdf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/corpus/mdl-sdk-2019/nvidia/sdk_examples/resources/carpaint_blue.mbsdf");
    match std::fs::read(&p) {
        Ok(bytes) => Some(Mbsdf::parse(&bytes).unwrap()),
        Err(_) => {
            eprintln!("no ../shared/corpus: carpaint_blue.mbsdf is missing, that part did not run");
            None
        }
    }
}

fn table_fn(t: &MeasuredTable) -> String {
    format!(
        "fn probe_table() -> MeasuredTable {{ return MeasuredTable({}u, {:?}, {}u, {}u, {}u, {}u, {}u, {}u); }}",
        t.mode,
        t.multiplier,
        t.reflection,
        t.reflection_n_theta,
        t.reflection_n_phi,
        t.transmission,
        t.transmission_n_theta,
        t.transmission_n_phi
    )
}

fn arr(v: Vec3) -> [f32; 3] {
    [v.x, v.y, v.z]
}

fn close_within(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-5
}

fn close(a: f32, b: f32) -> bool {
    close_within(a, b, 2e-3)
}

/// Values, densities and samples of the WGSL against `b`, values and
/// densities within `rel`.
fn agrees(gpu: &Gpu, name: &str, b: &MeasuredBsdf, rel: f32) {
    let (desc, data) = b.gpu_table(0);
    let prefix = table_fn(&desc);
    let mut rng = Pcg32::new(17, 3);
    let pairs: Vec<(Vec3, Vec3)> = (0..4000)
        .map(|_| {
            (
                sample_uniform_sphere(rng.next_f32(), rng.next_f32()),
                sample_uniform_sphere(rng.next_f32(), rng.next_f32()),
            )
        })
        .filter(|(o, i)| o.z.abs() > 0.02 && i.z.abs() > 0.02)
        .collect();
    let flat: Vec<_> = pairs.iter().map(|(o, i)| (arr(*o), arr(*i))).collect();
    let got = evaluate_measured(
        gpu,
        &data,
        &prefix,
        "measured_bsdf_eval(probe_table(), wo, wi)",
        "measured_bsdf_pdf(probe_table(), wo, wi)",
        &flat,
    )
    .unwrap();
    let mut bad = 0;
    for ((wo, wi), g) in pairs.iter().zip(&got) {
        let f = b.eval(*wo, *wi);
        let p = b.pdf(*wo, *wi);
        let c = |a, b| close_within(a, b, rel);
        let ok = c(g.value[0], f.r) && c(g.value[1], f.g) && c(g.value[2], f.b);
        // A direction on a cell boundary may fall into the neighbouring
        // cell after a different rounding of acos/atan2: rare.
        if !ok || !c(g.pdf, p) {
            bad += 1;
            if bad < 5 {
                eprintln!("{name}: {wo:?} {wi:?}: GPU {g:?}, CPU {f:?} {p}");
            }
        }
    }
    assert!(
        bad * 500 <= pairs.len(),
        "{name}: {bad} of {} pairs disagree",
        pairs.len()
    );

    for wo in [
        Vec3::from_spherical(0.85, 0.4),
        Vec3::from_spherical(0.3, 2.0).flip_z(),
    ] {
        let n = 100_000;
        let mut rng = Pcg32::new(23, 5);
        let us: Vec<[f32; 3]> = (0..n).map(|_| rng.next3()).collect();
        let inputs: Vec<_> = us.iter().map(|u| (arr(wo), *u)).collect();
        let s = sample_measured(
            gpu,
            &data,
            &prefix,
            "measured_bsdf_sample(probe_table(), wo, u)",
            &inputs,
        )
        .unwrap();
        let mut same = 0;
        let mut dirs = Vec::new();
        for (u, g) in us.iter().zip(&s) {
            if !g.valid {
                continue;
            }
            let w = Vec3::new(g.wi[0], g.wi[1], g.wi[2]);
            dirs.push(w);
            if let Some(c) = b.sample(wo, *u)
                && (c.wi - w).length() < 1e-3
                && close_within(c.pdf, g.pdf, rel)
            {
                same += 1;
            }
        }
        assert!(
            same * 100 >= dirs.len() * 99,
            "{name}: {same} of {} GPU samples as the CPU's",
            dirs.len()
        );
        let r = chi2_directions(&|wi| b.pdf(wo, wi), &dirs, n);
        assert!(r.p_value >= 1e-4, "{name} wo = {wo:?}: {r:?}");
    }
}

#[test]
fn sec_21_1_4_measured_bsdf_wgsl_matches_the_reference() {
    let gpu = gpu();
    let m = synthetic();
    for (mode, mult) in [
        (ScatterMode::ScatterReflect, 1.0),
        (ScatterMode::ScatterTransmit, 1.0),
        (ScatterMode::ScatterReflectTransmit, 1.0),
        (ScatterMode::ScatterReflectTransmit, 30.0),
    ] {
        let b = MeasuredBsdf::new(&m, mult, mode).unwrap();
        agrees(&gpu, &format!("synthetic {mode:?} × {mult}"), &b, 2e-3);
    }
    if let Some(m) = carpaint() {
        let b = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflect).unwrap();
        // The car paint changes by a factor of several between grid angles
        // 2° apart, which turns lavapipe's acos and atan2 (within 1e-4 rad
        // of Rust's, not correctly rounded) into value differences of up to
        // a few tenths of a percent.
        agrees(&gpu, "carpaint_blue", &b, 1e-2);
    }
}

#[test]
fn sec_21_2_light_profile_wgsl_matches_the_reference() {
    let gpu = gpu();
    let text = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 4 3 1 2 0 0 0\n1 1 10\n0 30 90 180\n0 45 90\n9 5 1 0 4 4 2 1 0 3 6 2\n";
    let p = LightProfile::parse(text).unwrap();
    let (nt, np) = (37usize, 24usize);
    let mut data = vec![0.0f32; 5];
    data.extend(p.gpu_table(nt, np));
    let mut rng = Pcg32::new(4, 4);
    let dirs: Vec<[f32; 3]> = (0..2000)
        .map(|_| arr(sample_uniform_sphere(rng.next_f32(), rng.next_f32())))
        .chain([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
        .collect();
    let pairs: Vec<_> = dirs.iter().map(|d| (*d, *d)).collect();
    // Through the measured_bsdf prefix so that measured_data is used.
    let got = evaluate_measured(
        &gpu,
        &data,
        "",
        &format!("vec3<f32>(light_profile_eval(5u, {nt}u, {np}u, wi), 0.0, 0.0)"),
        "0.0",
        &pairs,
    )
    .unwrap();
    for (d, g) in dirs.iter().zip(&got) {
        let want = light_profile_table_eval(&data[5..], nt, np, *d);
        assert!(
            close(g.value[0], want),
            "{d:?}: GPU {} CPU {want}",
            g.value[0]
        );
    }
}
