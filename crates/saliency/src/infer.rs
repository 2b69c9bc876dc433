//! Using a trained model on a mesh (paper section 4.3, then section 5's blending and mapping).
//!
//! Pipeline of [`vertex_saliency`]:
//! 1. render the model's views of the mesh (`depth`), in parallel;
//! 2. find the views each vertex is visible in, or its least-occluded ones (`visibility`);
//! 3. collect the distinct patch centres: a patch depends only on its view and centre pixel
//!    (see `patches`), so vertices that fall in the same pixel of a view share one patch, and
//!    each view's visible pixels are computed once;
//! 4. run the network on all patches, in fixed-size chunks spread over the cores;
//! 5. per vertex, the mean of h(x) over its views ("raw"), and a confidence from the spread of
//!    the per-view values and the number of views (beyond the paper; its section 8 asks for one);
//! 6. blend with the one-ring (`blend`: the options' blending, else the model's, else the paper's two
//!    passes) and map to [0, 1] keeping the order (`rank`).
//!
//! Confidence: `(1 - 2 * sd) * min(1, (visible + 0.25 * fallback) / confident_views)`, where `sd`
//! is the standard deviation of the per-view values (at most 0.5 for values in [0, 1]), `visible`
//! the views that see the vertex and `fallback` the views used although it is hidden there. So a
//! vertex on which the views agree and that at least `confident_views` views see gets 1; one the
//! views disagree on, or that only one view or no view sees, gets less.

use crate::SaliencyError;
use crate::blend::{BlendOptions, blend_one_ring};
use crate::depth::{DepthView, render_views};
use crate::model::Model;
use crate::network::{Network, Workspace, forward};
use crate::patches::{Grid, Sampler, UpAxis};
use crate::rank::{Mapping, map_to_unit};
use crate::views::{Frame, Viewpoint, viewpoints};
use crate::visibility::{VertexViews, vertex_views};

use mesh::Mesh;
use progress::Progress;
use raster::NO_FACE;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Inference settings (the view and patch settings come from the model).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InferOptions {
    /// `None` (the default): the model's own blending, or [`BlendOptions::default`] when its
    /// file names none.
    pub blend: Option<BlendOptions>,
    pub mapping: Mapping,
    /// Views a vertex must be seen in for full confidence (default 3).
    pub confident_views: u32,
    /// Which axis of the mesh is up; `None` lets the model's pose mode choose
    /// ([`crate::pose`]).
    pub up: Option<crate::pose::Up>,
}

impl Default for InferOptions {
    fn default() -> InferOptions {
        InferOptions {
            blend: None,
            mapping: Mapping::default(),
            confident_views: 3,
            up: None,
        }
    }
}

/// Per-vertex results, in the mesh's vertex order.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexSaliency {
    /// Blended and mapped to [0, 1] (1 = most salient on this mesh).
    pub values: Vec<f32>,
    /// In [0, 1]; see the module documentation.
    pub confidence: Vec<f32>,
    /// The mean network output over the vertex's views, before blending and mapping.
    pub raw: Vec<f32>,
    /// Views that see each vertex.
    pub visible_views: Vec<u16>,
}

/// Patch rows per network call (fixed, so results do not depend on the thread count).
const CHUNK: usize = 1024;

/// A patch to evaluate: view, centre pixel and reference depth (mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Centre {
    pub view: u16,
    pub x: u16,
    pub y: u16,
    pub z_ref: f32,
}

/// Computes every vertex's saliency with `model`.
pub fn vertex_saliency(
    mesh: &Mesh,
    model: &Model,
    options: &InferOptions,
    progress: &dyn Progress,
) -> Result<VertexSaliency, SaliencyError> {
    model.check()?;
    let net = model.network();
    let frame = Frame::new(mesh, &model.views)?;
    let (up, turn) = crate::views::up_rotation(mesh, &model.views, options.up);
    let vp = viewpoints(&model.views, turn);
    let views = render_views(mesh, &frame, &vp);
    let all: Vec<u32> = (0..mesh.positions.len() as u32).collect();
    let vv = vertex_views(mesh, &views, &all, &model.views);
    let (centres, sample_patch) = unique_centres(&views, &vv);
    let sampler = Sampler::new(
        &model.patch,
        frame.depth_unit_mm,
        UpAxis::of(mesh, up.vector()),
    );
    let grids = grids(&sampler, &views);
    let outputs = evaluate(&net, &grids, &centres, &sampler, progress);
    let n = mesh.positions.len();
    let mut raw = vec![f32::NAN; n];
    let mut confidence = vec![0.0f32; n];
    let mut visible_views = vec![0u16; n];
    let confident = options.confident_views.max(1) as f64;
    raw.par_iter_mut()
        .zip(confidence.par_iter_mut())
        .zip(visible_views.par_iter_mut())
        .enumerate()
        .for_each(|(v, ((r, c), seen))| {
            let (s, e) = (vv.offsets[v] as usize, vv.offsets[v + 1] as usize);
            if s == e {
                return;
            }
            let ys = sample_patch[s..e]
                .iter()
                .map(|&p| outputs[p as usize] as f64);
            let k = (e - s) as f64;
            let mean = ys.clone().sum::<f64>() / k;
            let var = ys.map(|y| (y - mean) * (y - mean)).sum::<f64>() / k;
            let visible = vv.samples[s..e].iter().filter(|x| !x.occluded).count();
            let fallback = (e - s) - visible;
            let coverage = ((visible as f64 + 0.25 * fallback as f64) / confident).min(1.0);
            *r = mean as f32;
            *c = ((1.0 - 2.0 * var.sqrt()).clamp(0.0, 1.0) * coverage) as f32;
            *seen = visible as u16;
        });
    // A vertex no view reached (only possible for points outside every image) takes the mean.
    if raw.iter().any(|r| r.is_nan()) {
        let known: Vec<f64> = raw
            .iter()
            .filter(|r| !r.is_nan())
            .map(|&r| r as f64)
            .collect();
        let fill = if known.is_empty() {
            0.5
        } else {
            known.iter().sum::<f64>() / known.len() as f64
        } as f32;
        for r in &mut raw {
            if r.is_nan() {
                *r = fill;
            }
        }
    }
    let blend = options.blend.or(model.blend).unwrap_or_default();
    let blended = blend_one_ring(mesh, &raw, &blend);
    let values = map_to_unit(&blended, options.mapping);
    Ok(VertexSaliency {
        values,
        confidence,
        raw,
        visible_views,
    })
}

/// One view's distinct centres, and (sample, local centre) for each of its samples.
type ViewCentres = (Vec<Centre>, Vec<(u32, u32)>);

/// The distinct patch centres of all samples, and for each sample the index of its centre.
/// Covered pixels are shared; a sample whose centre pixel is background gets its own centre at
/// its vertex's depth.
pub fn unique_centres(views: &[DepthView], vv: &VertexViews) -> (Vec<Centre>, Vec<u32>) {
    let mut by_view: Vec<Vec<(u32, u32)>> = vec![Vec::new(); views.len()];
    for v in 0..vv.len() {
        for si in vv.offsets[v]..vv.offsets[v + 1] {
            by_view[vv.samples[si as usize].view as usize].push((si, v as u32));
        }
    }
    let per_view: Vec<ViewCentres> = by_view
        .par_iter()
        .enumerate()
        .map(|(k, list)| {
            let view = &views[k];
            let z = &view.zbuffer;
            let mut map: Vec<u32> = vec![u32::MAX; z.depth.len()];
            let mut centres = Vec::new();
            let mut assigned = Vec::with_capacity(list.len());
            for &(si, v) in list {
                let s = vv.samples[si as usize];
                let pix = z.index(s.x as u32, s.y as u32);
                let id = if z.face[pix] != NO_FACE {
                    if map[pix] == u32::MAX {
                        map[pix] = centres.len() as u32;
                        centres.push(Centre {
                            view: k as u16,
                            x: s.x,
                            y: s.y,
                            z_ref: z.depth[pix],
                        });
                    }
                    map[pix]
                } else {
                    centres.push(Centre {
                        view: k as u16,
                        x: s.x,
                        y: s.y,
                        z_ref: view.screen[v as usize].z,
                    });
                    (centres.len() - 1) as u32
                };
                assigned.push((si, id));
            }
            (centres, assigned)
        })
        .collect();
    let mut all = Vec::with_capacity(per_view.iter().map(|p| p.0.len()).sum());
    let mut sample_patch = vec![0u32; vv.samples.len()];
    for (centres, assigned) in per_view {
        let base = all.len() as u32;
        for (si, id) in assigned {
            sample_patch[si as usize] = base + id;
        }
        all.extend(centres);
    }
    (all, sample_patch)
}

/// Every view's patch grid, in parallel.
pub fn grids(sampler: &Sampler, views: &[DepthView]) -> Vec<Grid> {
    views.par_iter().map(|v| sampler.grid(v)).collect()
}

/// Runs the network on every centre's patch, in chunks of [`CHUNK`] over the cores.
pub fn evaluate(
    net: &Network<f32>,
    grids: &[Grid],
    centres: &[Centre],
    sampler: &Sampler,
    progress: &dyn Progress,
) -> Vec<f32> {
    let inputs = sampler.inputs();
    let mut out = vec![0.0f32; centres.len()];
    progress.start("saliency", centres.len().div_ceil(CHUNK) as u64);
    out.par_chunks_mut(CHUNK)
        .zip(centres.par_chunks(CHUNK))
        .for_each_init(
            || (Workspace::<f32>::new(), Vec::<f32>::new()),
            |(ws, buf), (o, cs)| {
                buf.resize(cs.len() * inputs, 0.0);
                for (c, row) in cs.iter().zip(buf.chunks_exact_mut(inputs)) {
                    sampler.extract(
                        &grids[c.view as usize],
                        c.x as u32,
                        c.y as u32,
                        c.z_ref,
                        row,
                    );
                }
                forward(net, buf, cs.len(), ws);
                o.copy_from_slice(ws.outputs());
                progress.advance(1);
            },
        );
    progress.finish();
    out
}

/// One view's images for inspection (paper figure 10).
#[derive(Clone, Debug)]
pub struct ViewImage {
    pub view: Viewpoint,
    pub width: u32,
    pub height: u32,
    /// Depth in mm per pixel (larger = farther), infinite on the background.
    pub depth_mm: Vec<f32>,
    /// The network's output for the patch centred at each covered pixel, NaN on the background.
    pub saliency: Vec<f32>,
}

/// Renders the model's views of `mesh` and evaluates the network at every covered pixel.
pub fn view_images(
    mesh: &Mesh,
    model: &Model,
    up: Option<crate::pose::Up>,
    progress: &dyn Progress,
) -> Result<Vec<ViewImage>, SaliencyError> {
    model.check()?;
    let net = model.network();
    let frame = Frame::new(mesh, &model.views)?;
    let (up, turn) = crate::views::up_rotation(mesh, &model.views, up);
    let vp = viewpoints(&model.views, turn);
    let views = render_views(mesh, &frame, &vp);
    let mut centres = Vec::new();
    for (k, v) in views.iter().enumerate() {
        let z = &v.zbuffer;
        for y in 0..z.height {
            for x in 0..z.width {
                let i = z.index(x, y);
                if z.face[i] != NO_FACE {
                    centres.push(Centre {
                        view: k as u16,
                        x: x as u16,
                        y: y as u16,
                        z_ref: z.depth[i],
                    });
                }
            }
        }
    }
    let sampler = Sampler::new(
        &model.patch,
        frame.depth_unit_mm,
        UpAxis::of(mesh, up.vector()),
    );
    let outputs = evaluate(&net, &grids(&sampler, &views), &centres, &sampler, progress);
    let mut images: Vec<ViewImage> = views
        .iter()
        .zip(&vp)
        .map(|(v, p)| ViewImage {
            view: *p,
            width: v.zbuffer.width,
            height: v.zbuffer.height,
            depth_mm: v.zbuffer.depth.clone(),
            saliency: vec![f32::NAN; v.zbuffer.depth.len()],
        })
        .collect();
    for (c, &y) in centres.iter().zip(&outputs) {
        let img = &mut images[c.view as usize];
        let i = c.y as usize * img.width as usize + c.x as usize;
        img.saliency[i] = y;
    }
    Ok(images)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::DEFAULT_SIZES;
    use crate::patches::PatchOptions;
    use crate::synthetic::handle_box;
    use crate::views::ViewOptions;
    use progress::Silent;

    fn model(seed: u64) -> Model {
        let net = Network::init(&DEFAULT_SIZES, 0.3, seed);
        Model::new(
            "grasp",
            &net,
            &ViewOptions::default(),
            &PatchOptions::default(),
            None,
        )
    }

    /// Shared pixels give the same value as cutting and running every vertex's patches one by
    /// one, so the deduplication changes nothing.
    #[test]
    fn shared_patches_match_one_vertex_at_a_time() {
        let t = handle_box(4, true);
        let m = model(2);
        let opts = InferOptions {
            blend: Some(BlendOptions {
                iterations: 0,
                ..BlendOptions::default()
            }),
            ..InferOptions::default()
        };
        let r = vertex_saliency(&t.mesh, &m, &opts, &Silent).unwrap();
        let net = m.network();
        let frame = Frame::new(&t.mesh, &m.views).unwrap();
        let views = render_views(&t.mesh, &frame, &viewpoints(&m.views, glam::Quat::IDENTITY));
        let all: Vec<u32> = (0..t.mesh.positions.len() as u32).collect();
        let vv = vertex_views(&t.mesh, &views, &all, &m.views);
        let sampler = Sampler::new(
            &m.patch,
            frame.depth_unit_mm,
            UpAxis::of(&t.mesh, glam::Vec3::Z),
        );
        let mut ws = Workspace::new();
        let mut x = vec![0.0f32; 225];
        let mut checked = 0;
        for v in (0..t.mesh.positions.len()).step_by(7) {
            let samples = vv.of(v);
            let mut sum = 0.0f64;
            for s in samples {
                let view = &views[s.view as usize];
                let zr = Sampler::center_depth(view, s.x as u32, s.y as u32, view.screen[v].z);
                sampler.extract_direct(view, s.x as u32, s.y as u32, zr, &mut x);
                forward(&net, &x, 1, &mut ws);
                sum += ws.outputs()[0] as f64;
            }
            let mean = (sum / samples.len() as f64) as f32;
            assert!(
                (mean - r.raw[v]).abs() < 1e-5,
                "vertex {v}: {mean} vs {}",
                r.raw[v]
            );
            assert_eq!(r.visible_views[v] as usize, vv.visible_count(v));
            checked += 1;
        }
        assert!(checked > 100);
        // Mapped values span [0, 1]; confidence stays in [0, 1].
        let lo = r.values.iter().copied().fold(1.0, f32::min);
        let hi = r.values.iter().copied().fold(0.0, f32::max);
        assert_eq!((lo, hi), (0.0, 1.0));
        assert!(r.confidence.iter().all(|c| (0.0..=1.0).contains(c)));
    }

    #[test]
    fn confidence_drops_where_views_disagree_or_few_views_see() {
        let t = handle_box(5, false);
        let r = vertex_saliency(&t.mesh, &model(3), &InferOptions::default(), &Silent).unwrap();
        let seen_by_many: Vec<f32> = (0..r.values.len())
            .filter(|&v| r.visible_views[v] >= 3)
            .map(|v| r.confidence[v])
            .collect();
        let hidden: Vec<f32> = (0..r.values.len())
            .filter(|&v| r.visible_views[v] == 0)
            .map(|v| r.confidence[v])
            .collect();
        assert!(
            !hidden.is_empty(),
            "the handle sinks into the box: some vertices are hidden"
        );
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
        assert!(hidden.iter().all(|&c| c <= 0.25 + 1e-6));
        assert!(mean(&seen_by_many) > mean(&hidden));
    }

    /// Inference blends as the model file says unless the options say otherwise.
    #[test]
    fn the_models_blending_is_used_unless_the_options_name_one() {
        let t = handle_box(5, true);
        let mut m = model(3);
        let wide = BlendOptions {
            radius: Some(0.1),
            ..BlendOptions::default()
        };
        let with = |blend| InferOptions {
            blend,
            ..InferOptions::default()
        };
        let paper = vertex_saliency(&t.mesh, &m, &InferOptions::default(), &Silent).unwrap();
        let explicit = vertex_saliency(&t.mesh, &m, &with(Some(wide)), &Silent).unwrap();
        assert_eq!(
            paper,
            vertex_saliency(&t.mesh, &m, &with(Some(BlendOptions::default())), &Silent).unwrap()
        );
        assert_ne!(paper.values, explicit.values);
        m.blend = Some(wide);
        let own = vertex_saliency(&t.mesh, &m, &InferOptions::default(), &Silent).unwrap();
        assert_eq!(own, explicit);
        let off = BlendOptions {
            iterations: 0,
            ..BlendOptions::default()
        };
        let raw = vertex_saliency(&t.mesh, &m, &with(Some(off)), &Silent).unwrap();
        assert_eq!(raw.raw, own.raw);
        assert_ne!(raw.values, own.values);
        // The wider blend is smoother: a smaller mean jump across edges.
        let edges = mesh::topology::Edges::build(&t.mesh.faces);
        let jump = |v: &[f32]| {
            edges
                .edges
                .iter()
                .map(|e| (v[e[0] as usize] - v[e[1] as usize]).abs() as f64)
                .sum::<f64>()
        };
        assert!(jump(&own.values) < jump(&paper.values));
    }

    #[test]
    fn the_same_mesh_and_model_give_the_same_values_on_any_thread_count() {
        let t = handle_box(6, true);
        let m = model(4);
        let a = vertex_saliency(&t.mesh, &m, &InferOptions::default(), &Silent).unwrap();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = one
            .install(|| vertex_saliency(&t.mesh, &m, &InferOptions::default(), &Silent).unwrap());
        assert_eq!(a, b);
    }

    #[test]
    fn per_pixel_images_cover_the_mesh() {
        let t = handle_box(1, false);
        let imgs = view_images(&t.mesh, &model(1), None, &Silent).unwrap();
        assert_eq!(imgs.len(), 14);
        for img in &imgs {
            let covered = img.depth_mm.iter().filter(|d| d.is_finite()).count();
            let valued = img.saliency.iter().filter(|s| s.is_finite()).count();
            assert_eq!(covered, valued);
            assert!(covered > 1000);
        }
    }
}
