//! The readers of the files a search root or a scene holds: MDL archives,
//! the heads of resource files the checks read, MBSDF and IES files, images
//! and glTF meshes. Each takes any bytes: an error, never a panic, and
//! what it reads is then usable.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::input::ResourceFile;
use mdl_preview::material::Gamma;
use mdl_preview::measured::{LightProfile, Mbsdf};

use crate::input::{assert_range, scratch_folder, text};

/// The target `archive`: an `.mdr` opened as the server and `check` open
/// one (section 24), its modules listed in a search root and checked
/// with the manifest.
pub fn archive(data: &[u8]) {
    let mut host = AnalysisHost::new();
    let Ok(listing) = host.open_archive(1, "fuzzed.mdr", data) else {
        return;
    };
    for (canonical, _) in &listing.modules {
        assert!(
            mdl_analysis::archive::unsafe_entry_name(canonical.trim_start_matches('/')).is_none(),
            "the archive lists the unsafe module path {canonical:?}"
        );
    }
    let files: BTreeMap<String, _> = listing.modules.iter().cloned().collect();
    host.set_search_roots(vec![("fuzzed.mdr".to_string(), files)]);
    let manifest = host.file_text(listing.manifest).to_string();
    for diagnostic in host.archive_diagnostics(&listing) {
        assert_range(&manifest, &diagnostic.range, diagnostic.code);
    }
    for (_, file) in &listing.modules {
        let _ = host.diagnostics(*file);
    }
}

/// The target `resource_heads`: the bytes as the head of a resource file
/// of each kind a module references (textures, a measurement, a light
/// profile), once as the whole file and once as the start of a larger one.
pub fn resource_heads(data: &[u8]) {
    const MODULE: &str = "mdl 1.4;\n\
        export uniform texture_2d t1 = texture_2d(\"r.png\");\n\
        export uniform texture_2d t2 = texture_2d(\"r.jpg\");\n\
        export uniform texture_2d t3 = texture_2d(\"r.exr\");\n\
        export uniform texture_ptex t4 = texture_ptex(\"r.ptx\");\n\
        export uniform bsdf_measurement m = bsdf_measurement(\"r.mbsdf\");\n\
        export uniform light_profile l = light_profile(\"r.ies\");\n";
    let head = data[..data.len().min(mdl_analysis::input::RESOURCE_HEAD_BYTES)].to_vec();
    for size in [data.len() as u64, data.len() as u64 + (1 << 20)] {
        let mut host = AnalysisHost::new();
        let module = host.add_file(MODULE.to_string());
        host.set_search_roots(vec![(
            "root".to_string(),
            BTreeMap::from([("/m.mdl".to_string(), module)]),
        )]);
        let resources = ["png", "jpg", "exr", "ptx", "mbsdf", "ies"]
            .map(|extension| {
                let file = ResourceFile {
                    size,
                    head: head.clone(),
                };
                (format!("/r.{extension}"), file)
            })
            .into_iter()
            .collect();
        host.set_resource_files(vec![resources]);
        for diagnostic in host.diagnostics(module) {
            assert_range(MODULE, &diagnostic.range, diagnostic.code);
        }
    }
}

/// The target `mbsdf`: a measured BSDF (Appendix B) as the preview reads
/// it, then its table, values and albedos.
pub fn mbsdf(data: &[u8]) {
    let Ok(measurement) = Mbsdf::parse(data) else {
        return;
    };
    for part in [&measurement.reflection, &measurement.transmission]
        .into_iter()
        .flatten()
    {
        let _ = part.value(0.3, 1.2, 2.0);
        let _ = part.value(-1.0, 9.0, -7.0);
        for k in [0, part.n_theta / 2, part.n_theta.saturating_sub(1)] {
            let _ = part.albedo_at(k);
        }
        let _ = part.gpu_table();
    }
}

/// The target `ies`: a light profile (IES LM-63) as the preview reads it,
/// then its intensities and table.
pub fn ies(data: &[u8]) {
    let Ok(profile) = LightProfile::parse(&text(data)) else {
        return;
    };
    for (theta, phi) in [(0.0, 0.0), (1.0, 2.0), (3.1, 6.2), (-1.0, 9.0)] {
        let _ = profile.intensity(theta, phi);
    }
    let _ = profile.maximum();
    let _ = profile.power();
    let table = profile.gpu_table(16, 8);
    let _ = mdl_preview::measured::ies::light_profile_table_eval(&table, 16, 8, [0.0, 0.6, 0.8]);
}

/// The target `image`: a texture's file (PNG, JPEG, EXR, HDR) decoded in
/// each gamma mode.
pub fn image(data: &[u8]) {
    for gamma in [Gamma::Default, Gamma::Linear, Gamma::Srgb] {
        if let Ok(texels) = mdl_preview::texture::read(data, gamma) {
            assert_eq!(
                texels.rgba.len(),
                texels.width as usize * texels.height as usize,
                "a decoded texture's texels do not fill its size"
            );
        }
    }
}

/// The target `gltf`: a mesh for the shader ball's place, the bytes as a
/// `.gltf` or `.glb` file beside a buffer file it may name (`buffer.bin`).
pub fn gltf(data: &[u8]) {
    let folder = scratch_folder("gltf");
    let buffer = folder.join("buffer.bin");
    if !buffer.exists() {
        let bytes: Vec<u8> = (0..1024u32)
            .flat_map(|k| (k as f32 / 1024.0).to_le_bytes())
            .collect();
        std::fs::write(&buffer, bytes).expect("the buffer file can be written");
    }
    let path = folder.join("mesh.gltf");
    std::fs::write(&path, data).expect("the mesh file can be written");
    if let Ok(mesh) = mdl_preview::gltf_mesh::load(&path) {
        let vertices = mesh.vertices.len();
        for triangle in &mesh.triangles {
            assert!(
                triangle.iter().all(|index| (*index as usize) < vertices),
                "the triangle {triangle:?} names a vertex past the {vertices} of its mesh"
            );
        }
    }
}
