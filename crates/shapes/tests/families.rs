//! Laws every generated shape obeys, across every family and several seeds.

use rayon::prelude::*;
use shapes::{Family, Modality, Shape};

const SEEDS: [u64; 3] = [0, 1, 2];

type Member = (Family, u64, Result<Shape, shapes::ShapeError>);

/// Every family's members for [`SEEDS`], generated once (in parallel) for all the tests here.
fn corpus() -> &'static [Member] {
    static CORPUS: std::sync::OnceLock<Vec<Member>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(|| {
        let jobs: Vec<(Family, u64)> = Family::ALL
            .iter()
            .flat_map(|&f| SEEDS.iter().map(move |&s| (f, s)))
            .collect();
        jobs.par_iter()
            .map(|&(f, s)| (f, s, shapes::generate(f, s)))
            .collect()
    })
}

/// The members of one family in the corpus.
fn members(family: Family) -> impl Iterator<Item = (u64, &'static Shape)> {
    corpus()
        .iter()
        .filter(move |(f, _, _)| *f == family)
        .map(|(_, s, r)| (*s, r.as_ref().expect("generated")))
}

fn obj_bytes(shape: &Shape) -> Vec<u8> {
    let mut out = Vec::new();
    meshio::obj::write_obj(&mut out, &shape.mesh).unwrap();
    out
}

#[test]
fn every_family_is_closed_manifold_labelled_and_survives_obj() {
    let failures: Vec<String> = corpus()
        .par_iter()
        .filter_map(|(family, seed, result)| {
            let (family, seed) = (*family, *seed);
            let who = format!("{} seed {seed}", family.name());
            let shape = match result {
                Ok(s) => s,
                Err(e) => return Some(format!("{who}: {e}")),
            };
            let m = &shape.mesh;
            if let Err(e) = shapes::mesher::verify(m) {
                return Some(format!("{who}: {e}"));
            }
            let n = m.positions.len();
            if !(800..=25_000).contains(&m.faces.len()) {
                return Some(format!("{who}: {} faces", m.faces.len()));
            }
            let parts = m.parts.as_ref().expect("labels");
            if parts.vertex_part.len() != n
                || parts
                    .vertex_part
                    .iter()
                    .any(|&p| p as usize >= parts.names.len())
                || parts.names.len() != shape.parts.len()
            {
                return Some(format!("{who}: labels do not cover every vertex"));
            }
            // Every listed part has vertices.
            let mut count = vec![0usize; parts.names.len()];
            for &p in &parts.vertex_part {
                count[p as usize] += 1;
            }
            if let Some(i) = count.iter().position(|&c| c == 0) {
                return Some(format!("{who}: part {} has no vertex", parts.names[i]));
            }
            for &modality in family.modalities() {
                let l = shape.latent(modality).expect("latent for each modality");
                if l.len() != n || l.iter().any(|v| !(0.0..=1.0).contains(v)) {
                    return Some(format!("{who}: bad latent for {}", modality.name()));
                }
            }
            // The written OBJ reads back in the same numbering, with the same labels.
            let bytes = obj_bytes(shape);
            let back = meshio::read_canonical(&bytes, Some("obj")).unwrap();
            if back.merged_duplicates != 0 || back.dropped_unreferenced != 0 {
                return Some(format!("{who}: not in canonical numbering"));
            }
            if back.mesh.positions != m.positions || back.mesh.faces != m.faces {
                return Some(format!("{who}: OBJ round trip changed the mesh"));
            }
            let bp = back.mesh.parts.as_ref().expect("groups");
            if bp.names != parts.names || bp.vertex_part != parts.vertex_part {
                return Some(format!("{who}: OBJ round trip changed the labels"));
            }
            None
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn same_seed_same_bytes_and_seeds_differ() {
    for family in [Family::Mug, Family::Controller, Family::Dog] {
        let a = obj_bytes(&shapes::generate(family, 11).unwrap());
        let b = obj_bytes(&shapes::generate(family, 11).unwrap());
        let c = obj_bytes(&shapes::generate(family, 12).unwrap());
        assert_eq!(a, b, "{}", family.name());
        assert_ne!(a, c, "{}", family.name());
    }
}

/// Mean latent value of the vertices of part `name` that `keep` accepts (by upright position).
fn mean(shape: &Shape, m: Modality, name: &str, keep: impl Fn(glam::Vec3) -> bool) -> f32 {
    let l = shape.latent(m).unwrap();
    let parts = shape.mesh.parts.as_ref().unwrap();
    let id = parts
        .names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("{} has no part {name}", shape.family.name()))
        as u32;
    let (sum, n) = (0..l.len())
        .filter(|&v| parts.vertex_part[v] == id && keep(shape.mesh.positions[v]))
        .fold((0.0, 0), |(s, n), v| (s + l[v], n + 1));
    assert!(n > 0, "{} {name}: no vertex kept", shape.family.name());
    sum / n as f32
}

fn all(_: glam::Vec3) -> bool {
    true
}

/// Height range of a part's vertices.
fn z_range(shape: &Shape, name: &str) -> (f32, f32) {
    let parts = shape.mesh.parts.as_ref().unwrap();
    let id = parts.names.iter().position(|n| n == name).unwrap() as u32;
    (0..shape.mesh.positions.len())
        .filter(|&v| parts.vertex_part[v] == id)
        .map(|v| shape.mesh.positions[v].z)
        .fold((f32::MAX, f32::MIN), |(lo, hi), z| (lo.min(z), hi.max(z)))
}

#[test]
fn grasp_orderings_follow_the_paper() {
    let g = Modality::Grasp;
    for ((seed, mug), ((_, watch), ((_, knife), ((_, pan), (_, teapot))))) in members(Family::Mug)
        .zip(
            members(Family::Watch)
                .zip(members(Family::Knife).zip(members(Family::Pan).zip(members(Family::Teapot)))),
        )
    {
        let (lo, hi) = z_range(mug, "handle");
        let third = (hi - lo) / 3.0;
        let top = mean(mug, g, "handle", |p| p.z > hi - third);
        let middle = mean(mug, g, "handle", |p| p.z > lo + third && p.z < hi - third);
        let bottom_of_handle = mean(mug, g, "handle", |p| p.z < lo + third);
        let body = mean(mug, g, "body", all);
        let body_bottom = mean(mug, g, "bottom", all);
        assert!(
            top > middle && middle > bottom_of_handle,
            "mug {seed}: handle {top} {middle} {bottom_of_handle}"
        );
        assert!(
            bottom_of_handle > body && body > body_bottom,
            "mug {seed}: {body} {body_bottom}"
        );
        assert!(body > mean(mug, g, "rim", all) && body > mean(mug, g, "interior", all));

        // The strap near the case above its far ends.
        let far = |p: glam::Vec3| p.length() > 45.0;
        let near = |p: glam::Vec3| p.length() < 28.0;
        assert!(
            mean(watch, g, "strap", near) > mean(watch, g, "strap", far) + 0.05,
            "watch {seed}"
        );
        assert!(mean(watch, g, "case", all) > mean(watch, g, "strap", far));

        assert!(mean(knife, g, "grip", all) > mean(knife, g, "blade", all) + 0.5);
        assert!(mean(pan, g, "handle", all) > mean(pan, g, "body", all));
        assert!(mean(pan, g, "body", all) > mean(pan, g, "interior", all));
        assert!(mean(teapot, g, "handle", all) > mean(teapot, g, "knob", all));
        assert!(mean(teapot, g, "body", all) > mean(teapot, g, "spout", all));
    }
}

#[test]
fn press_orderings_follow_the_paper() {
    let pr = Modality::Press;
    for ((seed, c), ((_, phone), ((_, laptop), (_, watch)))) in members(Family::Controller)
        .zip(members(Family::Phone).zip(members(Family::Laptop).zip(members(Family::Watch))))
    {
        let a = mean(c, pr, "button_a", all);
        let y = mean(c, pr, "button_y", all);
        let housing = mean(c, pr, "housing", all);
        assert!(
            a > y && y > housing + 0.4,
            "controller {seed}: {a} {y} {housing}"
        );
        assert!(mean(phone, pr, "touchscreen", all) > mean(phone, pr, "housing", all) + 0.4);
        assert!(mean(laptop, pr, "keys", all) > mean(laptop, pr, "lid", all) + 0.4);
        assert!(mean(laptop, pr, "touchpad", all) > mean(laptop, pr, "display", all) + 0.4);
        assert!(mean(watch, pr, "crown", all) > mean(watch, pr, "strap", all) + 0.5);
    }
}

#[test]
fn touch_orderings_follow_the_paper() {
    let t = Modality::Touch;
    for ((seed, h), (_, d)) in members(Family::Human).zip(members(Family::Dog)) {
        let (lo, hi) = z_range(h, "head");
        let crown = mean(h, t, "head", |p| p.z > hi - 0.15 * (hi - lo));
        let hands = mean(h, t, "hands", all);
        let belly = mean(h, t, "belly", all);
        let base = mean(h, t, "pedestal", all);
        assert!(
            crown > hands && hands > belly && belly > base,
            "human {seed}: {crown} {hands} {belly} {base}"
        );
        let (lo, hi) = z_range(d, "head");
        let crown = mean(d, t, "head", |p| p.z > hi - 0.15 * (hi - lo));
        let mouth = mean(d, t, "muzzle", all);
        let tail = mean(d, t, "tail", all);
        let belly = mean(d, t, "belly", all);
        assert!(
            crown > mouth && mouth > belly && tail > belly,
            "dog {seed}: {crown} {mouth} {tail} {belly}"
        );
        assert!(belly > mean(d, t, "base", all));
    }
}
