//! From per-vertex saliency to a multi-material print (paper section 7.2): [`pipeline`] runs
//! clusters → voxels → parts → materials, [`materials`] reads the material profiles, and
//! [`report`] describes the result (`report.json`) and names the files; the 3MF comes from
//! [`model_3mf`] and the `threemf` writer.
//!
//! The pipeline takes saliency as a plain `&[f32]` per vertex, so a saliency model, a file or a
//! test function can feed it.

pub mod materials;
pub mod pipeline;
pub mod report;

pub use materials::{
    Material, MaterialSet, MaterialsError, Shore, parse_materials, read_materials,
};
pub use pipeline::{
    PrintError, PrintJob, PrintOptions, PrintPart, material_of_cluster, plan_print,
};
pub use report::{Report, part_file_name};

/// The 3MF model of a planned print: one object named `name` whose parts are named after their
/// materials, placed on the flavour's bed.
pub fn model_3mf<'a>(
    job: &'a PrintJob,
    materials: &MaterialSet,
    name: &str,
    flavour: threemf::Flavour,
) -> threemf::Model<'a> {
    let meshes: Vec<&mesh::Mesh> = job.parts.iter().map(|p| &p.mesh).collect();
    threemf::Model {
        name: name.to_string(),
        materials: materials
            .materials
            .iter()
            .map(|m| threemf::Material {
                name: m.name.clone(),
                color: m.color,
            })
            .collect(),
        parts: job
            .parts
            .iter()
            .map(|p| threemf::Part {
                name: materials.materials[p.material].name.clone(),
                mesh: &p.mesh,
                material: p.material,
                extruder: p.extruder,
            })
            .collect(),
        translation: threemf::on_bed(&meshes, flavour),
    }
}
