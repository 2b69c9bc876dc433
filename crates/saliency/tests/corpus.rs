//! Inference on every real mesh in the shared corpus (research-only fixtures read from
//! `$TACTILE_SHARED_MESHES`, else `<repo>/../shared/meshes`; skipped with a note when absent):
//! open, inconsistently wound, multi-component and metre-scale meshes must all give finite values
//! in [0, 1] with a confidence in [0, 1].

use progress::Silent;
use saliency::network::{DEFAULT_SIZES, Network};
use saliency::{InferOptions, Model, vertex_saliency};

#[test]
fn every_shared_mesh_gets_finite_saliency_and_confidence() {
    let Some(dir) = testmeshes::shared::shared_meshes_dir() else {
        eprintln!("note: no shared meshes found (set TACTILE_SHARED_MESHES); corpus test skipped");
        return;
    };
    let net = Network::init(&DEFAULT_SIZES, 0.1, 9);
    let model = Model::new(
        "grasp",
        &net,
        &Default::default(),
        &Default::default(),
        None,
    );
    let files = testmeshes::shared::mesh_files(&dir);
    assert!(!files.is_empty());
    for f in files {
        let bytes = std::fs::read(&f).unwrap();
        let ext = f.extension().and_then(|e| e.to_str());
        let mesh = meshio::read_canonical(&bytes, ext).unwrap().mesh;
        let r = vertex_saliency(&mesh, &model, &InferOptions::default(), &Silent).unwrap();
        let n = mesh.positions.len();
        assert_eq!(r.values.len(), n);
        assert!(
            r.values
                .iter()
                .all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
            "{}",
            f.display()
        );
        assert!(
            r.confidence
                .iter()
                .all(|c| c.is_finite() && (0.0..=1.0).contains(c)),
            "{}",
            f.display()
        );
        let hidden = r.visible_views.iter().filter(|&&v| v == 0).count();
        eprintln!(
            "{}: {n} vertices, {:.1}% visible in no view, mean confidence {:.2}",
            f.file_name().unwrap().to_string_lossy(),
            100.0 * hidden as f64 / n as f64,
            r.confidence.iter().map(|&c| c as f64).sum::<f64>() / n as f64
        );
    }
}
