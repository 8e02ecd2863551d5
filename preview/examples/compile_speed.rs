//! Times MDL text -> validated WGSL for every exported material of the
//! search roots given, with the analysis warm (each material compiled once
//! before it is timed): the median of five compiles per material, the
//! slowest listed. `cargo run --release -p mdl-preview --example
//! compile_speed -- ROOT...` (docs/benchmarks.md).

use std::path::PathBuf;
use std::time::Instant;

use mdl_loader::LoadOptions;
use mdl_preview::compile::{compile, exported_materials};

const RUNS: usize = 5;

/// Times MDL text to validated WGSL for every exported material.
#[derive(clap::Parser)]
struct Arguments {
    /// The search roots whose modules are compiled.
    #[arg(required = true, value_name = "ROOT")]
    roots: Vec<PathBuf>,
}

fn main() {
    let arguments = <Arguments as clap::Parser>::parse();
    let mut timings = Vec::new();
    for root in arguments.roots {
        let workspace = match mdl_loader::load(&LoadOptions {
            include: vec![root.clone()],
            paths: vec![root.clone()],
        }) {
            Ok(workspace) => workspace,
            Err(error) => {
                eprintln!("{}: {error}", root.display());
                std::process::exit(1);
            }
        };
        for path in &workspace.reported {
            let file = workspace.files[path].id;
            let module = workspace
                .host
                .program()
                .module_name(file)
                .unwrap_or_default();
            for name in exported_materials(&workspace.host, file) {
                if compile(&workspace.host, file, Some(&name)).is_err() {
                    eprintln!("{module}::{name} does not compile");
                    continue;
                }
                let mut samples: Vec<f64> = (0..RUNS)
                    .map(|_| {
                        let start = Instant::now();
                        let compiled = compile(&workspace.host, file, Some(&name));
                        assert!(compiled.is_ok());
                        start.elapsed().as_secs_f64() * 1e3
                    })
                    .collect();
                samples.sort_by(f64::total_cmp);
                let label = format!("{} {module}::{name}", root.display());
                timings.push((samples[RUNS / 2], label));
            }
        }
    }
    timings.sort_by(|a, b| b.0.total_cmp(&a.0));
    let total: f64 = timings.iter().map(|(ms, _)| ms).sum();
    println!(
        "{} materials, median of {RUNS} warm compiles each; sum of medians {total:.1} ms",
        timings.len()
    );
    println!("slowest:");
    for (ms, label) in timings.iter().take(5) {
        println!("  {ms:8.2} ms  {label}");
    }
}
