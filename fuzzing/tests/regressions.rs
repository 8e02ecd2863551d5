//! Every input that once broke a fuzz target, kept minimised under
//! `fuzzing/regressions/<target>/`, holds the target's property now; and
//! each target holds it on seeds made here (the ones `fuzz-seeds` makes
//! without the corpus), so a target that panics on ordinary input fails
//! here on stable, before any campaign.

use std::path::PathBuf;

fn regressions() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("regressions")
}

#[test]
fn every_kept_input_holds_its_targets_property() {
    let mut replayed = 0;
    for entry in std::fs::read_dir(regressions()).expect("the regressions folder") {
        let folder = entry.expect("an entry").path();
        if !folder.is_dir() {
            continue;
        }
        let target = folder.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            mdl_fuzzing::TARGETS.iter().any(|(name, _)| *name == target),
            "{} is named after no fuzz target",
            folder.display()
        );
        for input in std::fs::read_dir(&folder).expect("a target's folder") {
            let input = input.expect("an entry").path();
            let bytes = std::fs::read(&input).expect("a kept input");
            eprintln!("{target}: {}", input.display());
            mdl_fuzzing::run(&target, &bytes);
            replayed += 1;
        }
    }
    assert!(
        replayed > 0,
        "no kept input under {}",
        regressions().display()
    );
}

#[test]
fn every_target_holds_its_property_on_the_seeds() {
    let out = std::env::temp_dir().join(format!("mdl-fuzz-seeds-{}", std::process::id()));
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_fuzz-seeds"))
        .arg(&out)
        .status()
        .expect("fuzz-seeds runs");
    assert!(status.success());
    let mut seeded = Vec::new();
    for (target, run) in mdl_fuzzing::TARGETS {
        let Ok(entries) = std::fs::read_dir(out.join(target)) else {
            continue;
        };
        for entry in entries {
            let bytes = std::fs::read(entry.expect("a seed").path()).expect("a seed");
            run(&bytes);
        }
        seeded.push(*target);
    }
    std::fs::remove_dir_all(&out).ok();
    for target in [
        "analysis",
        "compiler",
        "lsp_messages",
        "lsp_framing",
        "archive",
        "gltf",
        "material_json",
    ] {
        assert!(
            seeded.contains(&target),
            "fuzz-seeds makes no seed for {target}"
        );
    }
}
