//! Depth patches, the network's input (paper section 4.1 and figure 3: a 75 x 75 window of the
//! 300 x 300 depth image around the projected vertex, subsampled by 5 to 15 x 15 = 225 values).
//!
//! Window, stride and background are settings ([`PatchOptions`]). Sample `k` of a row or column
//! lies `k * stride + stride / 2 - window / 2` pixels from the centre pixel (integer division:
//! -35, -30, ..., 35 by default), so the patch is centred on the pixel its vertex falls in.
//!
//! Depth normalisation (the paper does not say; this is the choice the prototype validated):
//! each value is `(depth - centre depth) / depth unit`, where the centre depth is the depth the
//! view shows at the centre pixel (for a visible vertex, its own depth within the visibility
//! tolerance; for a centre pixel on the background, the vertex's own depth) and the depth unit is
//! the bounding-sphere radius in fit mode (see [`crate::views::Frame::depth_unit_mm`] for
//! physical mode). Positive values are farther than the centre. Values are clamped to
//! `[-background, background]`, and pixels outside the mesh or the image get `background`
//! (default 2, as far as any surface of the bounding sphere can lie behind the centre: "far").
//! A patch therefore depends only on the view and its centre pixel, which lets inference compute
//! each view's pixels once.

use crate::SaliencyError;
use crate::depth::DepthView;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Patch geometry and depth normalisation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchOptions {
    /// Side of the window around the vertex, in pixels (default 75).
    pub window_px: u32,
    /// Subsampling step in pixels (default 5): the patch is `window_px / stride_px` samples on a
    /// side (15).
    pub stride_px: u32,
    /// The value of background pixels and the clamp on relative depths, in depth units
    /// (default 2).
    pub background: f32,
    /// A second, coarse patch around the same centre over a wider window, appended to the
    /// network's input (not in the paper; its section 8 asks for "more global information"):
    /// window and stride in pixels, 0 for none (the default). With `300` and `20` a 15 x 15
    /// context covers the whole image, so the network can tell where on the object a point is
    /// (the middle of a strap from its ends), which a 75-pixel patch cannot.
    #[serde(default)]
    pub context_window_px: u32,
    #[serde(default)]
    pub context_stride_px: u32,
    /// A third patch between the main one and the context, written between them (not in the
    /// paper): window and stride in pixels, 0 for none (the default). With `150` and `10` a
    /// 15 x 15 patch over half the image shows a part with what it joins (a teapot's spout
    /// leaving the body, a loop of handle closing on it), at twice the main patch's spacing.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mid_window_px: u32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mid_stride_px: u32,
    /// The main patch's relative depths are multiplied by this before the clamp (default 1;
    /// not in the paper): the fine relief of buttons and keys is a few thousandths of the depth
    /// unit, which a gain of 4 (the depth unit scaled to the 75-pixel window) makes visible.
    #[serde(default = "one")]
    pub depth_gain: f32,
    /// Three more inputs after the patches (not in the paper, which found it "difficult to
    /// represent the position of the pixel that we are computing the saliency for"; here it is
    /// given directly): the patch centre's offset from the image centre, across and down, in half
    /// image heights, and its depth in front of (negative) or behind the bounding-sphere centre
    /// in depth units. Views look at the bounding-sphere centre; with
    /// [`crate::views::ScreenUp::Up`] the side and corner views keep the mesh's up as screen up,
    /// so these say how high on the object and how far from its middle a point is (with the
    /// earlier `FrameY` only the views along the frame's y do; default false).
    #[serde(default)]
    pub position_inputs: bool,
    /// Two more inputs after those (not in the paper): how high the patch centre's surface
    /// point lies above the bounding-box centre along the mesh's up, in half extents of the mesh
    /// along up (-1 at its bottom, 1 at its top), and how far it lies from the vertical line
    /// through that centre, in depth units. Unlike the position inputs
    /// these do not depend on the view, so a point on a phone's top face (its screen) and one on
    /// its bottom face (its back), which give the same flat patch from above and from below,
    /// differ, as do the top of a statue's head and its base. Meaningful where up is known (the
    /// auto-up poses, or an `--up` given at inference); turns about up, which the training
    /// augmentation draws, leave them unchanged (default false).
    #[serde(default, skip_serializing_if = "is_false")]
    pub up_inputs: bool,
    /// Four more inputs after those (not in the paper): where the patch centre's surface point
    /// lies in the frame of the mesh's principal axes ([`crate::axes`]): its signed offset from
    /// the centroid along the widest axis and the size of that offset, in half extents along
    /// it, its distance from that axis in the largest such distance, and the size of its
    /// offset along the narrowest axis in half extents. Like the up inputs they do not depend on
    /// the view; unlike them they do not depend on the pose either, so a tool lying on its side
    /// (as scans lie) gets what it gets standing up (default false).
    #[serde(default, skip_serializing_if = "is_false")]
    pub axis_inputs: bool,
}

fn one() -> f32 {
    1.0
}

// Settings added after the first model files leave them out when off, so those files (and the
// profiles trained without them) keep their bytes.
fn is_zero(x: &u32) -> bool {
    *x == 0
}

fn is_false(x: &bool) -> bool {
    !*x
}

impl Default for PatchOptions {
    fn default() -> PatchOptions {
        PatchOptions {
            window_px: 75,
            stride_px: 5,
            background: 2.0,
            context_window_px: 0,
            context_stride_px: 0,
            mid_window_px: 0,
            mid_stride_px: 0,
            depth_gain: 1.0,
            position_inputs: false,
            up_inputs: false,
            axis_inputs: false,
        }
    }
}

impl PatchOptions {
    /// Samples on a side.
    pub fn side(&self) -> usize {
        (self.window_px / self.stride_px.max(1)) as usize
    }

    /// Values in a patch (the network's input size), the context's included.
    pub fn inputs(&self) -> usize {
        self.side() * self.side()
            + self.mid().map_or(0, |c| c.side() * c.side())
            + self.context().map_or(0, |c| c.side() * c.side())
            + POSITION_INPUTS * usize::from(self.position_inputs)
            + UP_INPUTS * usize::from(self.up_inputs)
            + AXIS_INPUTS * usize::from(self.axis_inputs)
    }

    /// The context level as plain patch options, if there is one.
    pub fn context(&self) -> Option<PatchOptions> {
        self.level(self.context_window_px, self.context_stride_px)
    }

    /// The mid level as plain patch options, if there is one.
    pub fn mid(&self) -> Option<PatchOptions> {
        self.level(self.mid_window_px, self.mid_stride_px)
    }

    fn level(&self, window_px: u32, stride_px: u32) -> Option<PatchOptions> {
        (window_px > 0).then_some(PatchOptions {
            window_px,
            stride_px,
            background: self.background,
            ..PatchOptions::default()
        })
    }

    /// Pixel offsets of the samples along a row or column.
    pub fn offsets(&self) -> Vec<i32> {
        let (w, s) = (self.window_px as i32, self.stride_px as i32);
        (0..self.side() as i32)
            .map(|k| k * s + s / 2 - w / 2)
            .collect()
    }

    pub fn validate(&self) -> Result<(), SaliencyError> {
        let bad = |m: String| Err(SaliencyError::Options(m));
        if self.stride_px == 0 || self.window_px == 0 {
            return bad(format!(
                "patch window {} px, stride {} px: both must be at least 1",
                self.window_px, self.stride_px
            ));
        }
        if self.stride_px > self.window_px || self.window_px > 4096 {
            return bad(format!(
                "patch window {} px with stride {} px: the stride must not exceed the window, and the window must be at most 4096 px",
                self.window_px, self.stride_px
            ));
        }
        if !(self.background > 0.0 && self.background.is_finite()) {
            return bad(format!(
                "patch background {}: give a positive number",
                self.background
            ));
        }
        if !(self.depth_gain > 0.0 && self.depth_gain.is_finite()) {
            return bad(format!(
                "patch depth gain {}: give a positive number",
                self.depth_gain
            ));
        }
        for (name, level) in [("mid", self.mid()), ("context", self.context())] {
            if let Some(c) = level
                && (c.stride_px == 0 || c.stride_px > c.window_px || c.window_px > 4096)
            {
                return bad(format!(
                    "{name} window {} px with stride {} px: the stride must be between 1 and the window, the window at most 4096 px",
                    c.window_px, c.stride_px
                ));
            }
        }
        Ok(())
    }
}

/// One sampling level of [`Sampler`].
///
/// Patches are cut from a [`LevelGrid`]: the view's depth image rearranged into `stride x stride`
/// subsampled copies (one per pixel residue), each padded by a patch width of background on
/// every side. A patch row is then `side` contiguous values of one copy, with no bounds checks;
/// the values are bit-identical to sampling the image directly ([`Sampler::extract_direct`]).
#[derive(Clone, Debug)]
pub struct Level {
    offsets: Vec<i32>,
    stride: i32,
    background: f32,
    inv_unit: f32,
}

/// One view's depth image, rearranged for fast patch extraction at one level (see [`Level`]).
#[derive(Clone, Debug)]
pub struct LevelGrid {
    /// Samples per subsampled copy, across and down (including the padding).
    gw: usize,
    gh: usize,
    /// Padding in samples on each side.
    pad: i32,
    stride: i32,
    /// `stride * stride` copies, residue (ry, rx) at index ry * stride + rx, each gh x gw.
    values: Vec<f32>,
}

impl Level {
    /// A sampler for patches in `depth_unit_mm` units.
    pub fn new(options: &PatchOptions, depth_unit_mm: f32) -> Level {
        Level {
            offsets: options.offsets(),
            stride: options.stride_px.max(1) as i32,
            background: options.background,
            inv_unit: 1.0 / depth_unit_mm,
        }
    }

    pub fn inputs(&self) -> usize {
        self.offsets.len() * self.offsets.len()
    }

    /// Rearranges a view's depth image for [`Level::extract`].
    pub fn grid(&self, view: &DepthView) -> LevelGrid {
        let z = &view.zbuffer;
        let (w, h) = (z.width as i32, z.height as i32);
        let s = self.stride;
        // Enough padding that every sample of a patch centred in the image is in the grid.
        let reach = self.offsets.iter().map(|o| o.abs()).max().unwrap_or(0);
        let pad = reach / s + 2;
        let gw = (w / s + 1 + 2 * pad) as usize;
        let gh = (h / s + 1 + 2 * pad) as usize;
        let mut values = vec![f32::INFINITY; (s * s) as usize * gw * gh];
        for ry in 0..s {
            for rx in 0..s {
                let copy = &mut values[((ry * s + rx) as usize) * gw * gh..][..gw * gh];
                for gy in 0..gh as i32 {
                    let py = ry + (gy - pad) * s;
                    if py < 0 || py >= h {
                        continue;
                    }
                    let line = &z.depth[(py * w) as usize..((py + 1) * w) as usize];
                    let row = &mut copy[gy as usize * gw..(gy as usize + 1) * gw];
                    for (gx, v) in row.iter_mut().enumerate() {
                        let px = rx + (gx as i32 - pad) * s;
                        if px >= 0 && px < w {
                            *v = line[px as usize];
                        }
                    }
                }
            }
        }
        LevelGrid {
            gw,
            gh,
            pad,
            stride: s,
            values,
        }
    }

    /// Writes the patch centred at pixel (x, y) of the grid's view with reference depth `z_ref`
    /// (mm) into `out` (row-major, `inputs()` values).
    #[inline]
    pub fn extract(&self, grid: &LevelGrid, x: u32, y: u32, z_ref: f32, out: &mut [f32]) {
        let s = grid.stride;
        let side = self.offsets.len();
        let (bg, inv) = (self.background, self.inv_unit);
        let (fx, fy) = (x as i32 + self.offsets[0], y as i32 + self.offsets[0]);
        let (rx, ry) = (fx.rem_euclid(s), fy.rem_euclid(s));
        let gx = ((fx - rx) / s + grid.pad) as usize;
        let gy = ((fy - ry) / s + grid.pad) as usize;
        let copy =
            &grid.values[((ry * s + rx) as usize) * grid.gw * grid.gh..][..grid.gw * grid.gh];
        for (r, row) in out[..side * side].chunks_exact_mut(side).enumerate() {
            let src = &copy[(gy + r) * grid.gw + gx..][..side];
            for (o, &d) in row.iter_mut().zip(src) {
                // Background holds +infinity, which the clamp turns into `bg`.
                *o = ((d - z_ref) * inv).clamp(-bg, bg);
            }
        }
    }

    /// The same patch sampled straight from the depth image (the reference for
    /// [`Sampler::extract`]).
    pub fn extract_direct(&self, view: &DepthView, x: u32, y: u32, z_ref: f32, out: &mut [f32]) {
        let z = &view.zbuffer;
        let (w, h) = (z.width as i32, z.height as i32);
        let side = self.offsets.len();
        let (bg, inv) = (self.background, self.inv_unit);
        for (r, &dy) in self.offsets.iter().enumerate() {
            let row = &mut out[r * side..(r + 1) * side];
            let py = y as i32 + dy;
            if py < 0 || py >= h {
                row.fill(bg);
                continue;
            }
            let line = &z.depth[(py * w) as usize..((py + 1) * w) as usize];
            for (o, &dx) in row.iter_mut().zip(&self.offsets) {
                let px = x as i32 + dx;
                *o = if px < 0 || px >= w {
                    bg
                } else {
                    ((line[px as usize] - z_ref) * inv).clamp(-bg, bg)
                };
            }
        }
    }
}

/// Values [`PatchOptions::position_inputs`] adds.
pub const POSITION_INPUTS: usize = 3;

/// Values [`PatchOptions::up_inputs`] adds.
pub const UP_INPUTS: usize = 2;

/// Values [`PatchOptions::axis_inputs`] adds.
pub const AXIS_INPUTS: usize = 4;

/// Extracts patches with fixed settings: the main level and, when set, the mid and context
/// levels (see [`PatchOptions::mid_window_px`] and [`PatchOptions::context_window_px`]), then
/// the position and up inputs, written one after the other.
#[derive(Clone, Debug)]
pub struct Sampler {
    main: Level,
    /// The mid and the context level, those that are set, in this order.
    coarse: Vec<Level>,
    /// `1 / depth unit` when the position inputs are on.
    position: Option<f32>,
    /// The mesh's up axis, `1 / its half extent` and `1 / depth unit` when the up inputs are
    /// on.
    up: Option<(Vec3, f32, f32)>,
    /// The principal axes and `1 / ` the widest half extent, the radial extent and the
    /// narrowest half extent when the axis inputs are on.
    axes: Option<(crate::axes::ShapeAxes, [f32; 3])>,
}

/// The mesh's up for [`PatchOptions::up_inputs`]: its direction (mesh coordinates) and the
/// mesh's half extent along it (mm; the views look at the bounding-box centre, so heights
/// measured from it run from minus to plus this); beside it, for
/// [`PatchOptions::axis_inputs`], the principal axes of its surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpAxis {
    pub direction: Vec3,
    pub half_extent_mm: f32,
    /// The mesh's principal axes (for [`PatchOptions::axis_inputs`]).
    pub shape: crate::axes::ShapeAxes,
}

impl UpAxis {
    /// The up axis `direction` of `mesh`, with the half extent read off its bounding box (the
    /// box the views are centred on; exact for the axis directions [`crate::pose`] gives).
    pub fn of(mesh: &mesh::Mesh, direction: Vec3) -> UpAxis {
        let d = direction.normalize_or(Vec3::Z);
        let b = mesh::bounding_box(&mesh.positions);
        UpAxis {
            direction: d,
            half_extent_mm: (0.5 * (b.max - b.min).dot(d.abs())).max(0.0),
            shape: crate::axes::shape_axes(mesh),
        }
    }
}

/// One view's depth image, rearranged for fast patch extraction, per level.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Half the image width and height, pixels.
    half: (f32, f32),
    main: LevelGrid,
    coarse: Vec<LevelGrid>,
    /// For the up inputs: millimetres per pixel, and the up's components along the camera's
    /// right, screen up and towards-the-viewer axes.
    up: [f32; 4],
    /// For the axis inputs: the view's camera (which takes a pixel and depth back to the mesh).
    camera: raster::Camera,
}

impl Sampler {
    /// A sampler for patches in `depth_unit_mm` units of a mesh whose up is `up` (only the up
    /// inputs read it).
    pub fn new(options: &PatchOptions, depth_unit_mm: f32, up: UpAxis) -> Sampler {
        Sampler {
            main: Level::new(options, depth_unit_mm / options.depth_gain),
            coarse: [options.mid(), options.context()]
                .into_iter()
                .flatten()
                .map(|c| Level::new(&c, depth_unit_mm))
                .collect(),
            position: options.position_inputs.then_some(1.0 / depth_unit_mm),
            up: options.up_inputs.then_some((
                up.direction,
                1.0 / up.half_extent_mm.max(1e-3 * depth_unit_mm),
                1.0 / depth_unit_mm,
            )),
            axes: options.axis_inputs.then(|| {
                let a = up.shape;
                let floor = 1e-3 * depth_unit_mm;
                (
                    a,
                    [
                        1.0 / a.half_extents_mm[0].max(floor),
                        1.0 / a.radial_mm.max(floor),
                        1.0 / a.half_extents_mm[2].max(floor),
                    ],
                )
            }),
        }
    }

    pub fn inputs(&self) -> usize {
        self.main.inputs()
            + self.coarse.iter().map(Level::inputs).sum::<usize>()
            + POSITION_INPUTS * usize::from(self.position.is_some())
            + UP_INPUTS * usize::from(self.up.is_some())
            + AXIS_INPUTS * usize::from(self.axes.is_some())
    }

    /// The reference depth of a patch centred at pixel (x, y): the depth shown there, or
    /// `vertex_depth` when the pixel is background.
    #[inline]
    pub fn center_depth(view: &DepthView, x: u32, y: u32, vertex_depth: f32) -> f32 {
        let z = &view.zbuffer;
        let d = z.depth[z.index(x, y)];
        if d.is_finite() { d } else { vertex_depth }
    }

    /// Rearranges a view's depth image for [`Sampler::extract`].
    pub fn grid(&self, view: &DepthView) -> Grid {
        Grid {
            half: half_size(view),
            main: self.main.grid(view),
            coarse: self.coarse.iter().map(|c| c.grid(view)).collect(),
            up: up_coefficients(view, self.up.map_or(Vec3::Z, |u| u.0)),
            camera: view.camera,
        }
    }

    /// Writes the patch centred at pixel (x, y) with reference depth `z_ref` (mm) into `out`.
    #[inline]
    pub fn extract(&self, grid: &Grid, x: u32, y: u32, z_ref: f32, out: &mut [f32]) {
        let mut n = self.main.inputs();
        self.main.extract(&grid.main, x, y, z_ref, &mut out[..n]);
        for (c, g) in self.coarse.iter().zip(&grid.coarse) {
            c.extract(g, x, y, z_ref, &mut out[n..n + c.inputs()]);
            n += c.inputs();
        }
        if let Some(inv) = self.position {
            position(
                grid.half,
                x,
                y,
                z_ref,
                inv,
                &mut out[n..n + POSITION_INPUTS],
            );
            n += POSITION_INPUTS;
        }
        if let Some((_, inv_h, inv)) = self.up {
            let o = &mut out[n..n + UP_INPUTS];
            up_position(grid.half, grid.up, x, y, z_ref, (inv_h, inv), o);
            n += UP_INPUTS;
        }
        if let Some((axes, inv)) = &self.axes {
            let o = &mut out[n..n + AXIS_INPUTS];
            axis_position(&grid.camera, axes, inv, x, y, z_ref, o);
        }
    }

    /// The same patch sampled straight from the depth image (the reference for
    /// [`Sampler::extract`]).
    pub fn extract_direct(&self, view: &DepthView, x: u32, y: u32, z_ref: f32, out: &mut [f32]) {
        let mut n = self.main.inputs();
        self.main.extract_direct(view, x, y, z_ref, &mut out[..n]);
        for c in &self.coarse {
            c.extract_direct(view, x, y, z_ref, &mut out[n..n + c.inputs()]);
            n += c.inputs();
        }
        let half = half_size(view);
        if let Some(inv) = self.position {
            position(half, x, y, z_ref, inv, &mut out[n..n + POSITION_INPUTS]);
            n += POSITION_INPUTS;
        }
        if let Some((up, inv_h, inv)) = self.up {
            let c = up_coefficients(view, up);
            up_position(
                half,
                c,
                x,
                y,
                z_ref,
                (inv_h, inv),
                &mut out[n..n + UP_INPUTS],
            );
            n += UP_INPUTS;
        }
        if let Some((axes, inv)) = &self.axes {
            let o = &mut out[n..n + AXIS_INPUTS];
            axis_position(&view.camera, axes, inv, x, y, z_ref, o);
        }
    }
}

/// What [`up_position`] needs of a view: millimetres per pixel and `up`'s components along the
/// camera's right, screen-up and eye axes.
fn up_coefficients(view: &DepthView, up: Vec3) -> [f32; 4] {
    let c = &view.camera;
    [
        c.mm_per_pixel(),
        c.right.dot(up),
        c.up.dot(up),
        c.eye_dir.dot(up),
    ]
}

/// The up inputs of a patch centred at pixel (x, y) at depth `z_ref`: the surface point there
/// is `right * dx + screen_up * dy - eye * z_ref` from the bounding-box centre (the camera's
/// target), with `dx`, `dy` its pixel offsets in mm; its height is that along up, in half
/// extents (so -1 at the bottom and 1 at the top, however flat the object: a phone's screen and
/// back differ by 2, not by its thickness over its radius), and its distance from the vertical
/// axis what is left (the camera axes are orthonormal), in depth units. `inv` holds
/// `1 / half extent` and `1 / depth unit`.
#[inline]
fn up_position(
    half: (f32, f32),
    c: [f32; 4],
    x: u32,
    y: u32,
    z_ref: f32,
    inv: (f32, f32),
    out: &mut [f32],
) {
    let dx = (x as f32 + 0.5 - half.0) * c[0];
    let dy = (half.1 - (y as f32 + 0.5)) * c[0];
    let height = dx * c[1] + dy * c[2] - z_ref * c[3];
    let dist2 = dx * dx + dy * dy + z_ref * z_ref;
    out[0] = (height * inv.0).clamp(-2.0, 2.0);
    out[1] = (dist2 - height * height).max(0.0).sqrt() * inv.1;
}

/// The axis inputs of a patch centred at pixel (x, y) at depth `z_ref`: the surface point
/// there (the camera takes the pixel centre and depth back to the mesh) has offsets `t` from
/// the centroid along the principal axes, written as the signed and the absolute first offset
/// over the first half extent, the distance from the first axis over the radial extent, and
/// the absolute third offset over the third half extent (`inv` holds the three reciprocals).
/// Clamped to [-2, 2] (a point seen past the mesh's extent is background).
#[inline]
fn axis_position(
    camera: &raster::Camera,
    axes: &crate::axes::ShapeAxes,
    inv: &[f32; 3],
    x: u32,
    y: u32,
    z_ref: f32,
    out: &mut [f32],
) {
    let p = camera.unproject(Vec3::new(x as f32 + 0.5, y as f32 + 0.5, z_ref));
    let d = p - axes.centroid;
    let t = axes.directions.map(|e| d.dot(e));
    let radial = (t[1] * t[1] + t[2] * t[2]).sqrt();
    out[0] = (t[0] * inv[0]).clamp(-2.0, 2.0);
    out[1] = (t[0].abs() * inv[0]).min(2.0);
    out[2] = (radial * inv[1]).min(2.0);
    out[3] = (t[2].abs() * inv[2]).min(2.0);
}

/// Half a view's image width and height, pixels.
fn half_size(view: &DepthView) -> (f32, f32) {
    let z = &view.zbuffer;
    (z.width as f32 * 0.5, z.height as f32 * 0.5)
}

/// The position inputs of a patch centred at pixel (x, y) at depth `z_ref` (mm from the
/// bounding-sphere centre, which every view looks at) in an image of half size `half`.
#[inline]
fn position(half: (f32, f32), x: u32, y: u32, z_ref: f32, inv_unit: f32, out: &mut [f32]) {
    out[0] = (x as f32 + 0.5 - half.0) / half.1;
    out[1] = (y as f32 + 0.5 - half.1) / half.1;
    out[2] = z_ref * inv_unit;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::depth::render_views;
    use crate::synthetic::cube;
    use crate::views::{Frame, ViewOptions, viewpoints};
    use glam::{Quat, Vec3};

    #[test]
    fn default_geometry_is_15_by_15_centred() {
        let o = PatchOptions::default();
        assert_eq!(o.side(), 15);
        assert_eq!(o.inputs(), 225);
        let off = o.offsets();
        assert_eq!(off[0], -35);
        assert_eq!(off[7], 0);
        assert_eq!(off[14], 35);
        let o = PatchOptions {
            window_px: 9,
            stride_px: 3,
            ..o
        };
        assert_eq!(o.offsets(), vec![-3, 0, 3]);
        let c = PatchOptions {
            context_window_px: 300,
            context_stride_px: 20,
            ..PatchOptions::default()
        };
        assert_eq!(c.inputs(), 225 + 225);
    }

    #[test]
    fn a_patch_on_a_cube_face_is_flat_and_background_beyond_its_edge() {
        let m = cube(20.0, 4);
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
        let p = PatchOptions::default();
        let s = Sampler::new(&p, frame.depth_unit_mm, UpAxis::of(&m, Vec3::Z));
        let v = &views[4];
        let mut out = vec![0.0; 225];
        let zr = Sampler::center_depth(v, 150, 150, 0.0);
        s.extract_direct(v, 150, 150, zr, &mut out);
        // The face spans 20 mm / (2 * 17.3 mm / 0.9 / 300 px) = 156 px: the whole 71-pixel
        // window lies on the flat face.
        assert!(out.iter().all(|&x| x.abs() < 1e-6), "{out:?}");
        // Centred on the face's left edge, the left half is background.
        let left = (150.0 - 10.0 / v.mm_per_pixel()).round() as u32 + 1;
        let zr = Sampler::center_depth(v, left, 150, 0.0);
        s.extract_direct(v, left, 150, zr, &mut out);
        for r in 0..15 {
            assert_eq!(out[r * 15], 2.0);
            assert!(out[r * 15 + 14].abs() < 1e-6);
        }
        // A corner view: depths grow away from the nearest corner, in radius units.
        let v = &views[6];
        let zr = Sampler::center_depth(v, 150, 150, 0.0);
        s.extract_direct(v, 150, 150, zr, &mut out);
        assert!(out[7 * 15 + 7].abs() < 0.05);
        assert!(out.iter().all(|&x| x >= -0.05));
        assert!(out[0] > 0.1);
    }

    #[test]
    fn grid_patches_equal_direct_sampling_everywhere() {
        let m = crate::synthetic::handle_box(2, true).mesh;
        for p in [
            PatchOptions::default(),
            PatchOptions {
                window_px: 9,
                stride_px: 3,
                background: 1.5,
                ..PatchOptions::default()
            },
            PatchOptions {
                window_px: 7,
                stride_px: 1,
                background: 2.0,
                ..PatchOptions::default()
            },
            PatchOptions {
                window_px: 80,
                stride_px: 8,
                background: 2.0,
                ..PatchOptions::default()
            },
            // With a whole-image context level after the main patch.
            PatchOptions {
                context_window_px: 64,
                context_stride_px: 4,
                ..PatchOptions::default()
            },
            // With a depth gain and the position inputs after both levels.
            PatchOptions {
                context_window_px: 64,
                context_stride_px: 4,
                depth_gain: 4.0,
                position_inputs: true,
                ..PatchOptions::default()
            },
            // Every level and both kinds of inputs after them.
            PatchOptions {
                mid_window_px: 30,
                mid_stride_px: 3,
                context_window_px: 64,
                context_stride_px: 4,
                depth_gain: 4.0,
                position_inputs: true,
                up_inputs: true,
                ..PatchOptions::default()
            },
        ] {
            let o = ViewOptions {
                image_px: 64,
                ..ViewOptions::default()
            };
            let frame = Frame::new(&m, &o).unwrap();
            let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
            let s = Sampler::new(&p, frame.depth_unit_mm, UpAxis::of(&m, Vec3::Z));
            let n = s.inputs();
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            for v in views.iter().take(3) {
                let g = s.grid(v);
                for y in 0..64 {
                    for x in 0..64 {
                        let zr = Sampler::center_depth(v, x, y, 0.0);
                        s.extract(&g, x, y, zr, &mut a);
                        s.extract_direct(v, x, y, zr, &mut b);
                        assert_eq!(a, b, "{p:?} at ({x}, {y})");
                    }
                }
            }
        }
    }

    #[test]
    fn position_inputs_say_where_the_point_lies_in_its_view() {
        let m = cube(20.0, 4);
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
        let p = PatchOptions {
            position_inputs: true,
            ..PatchOptions::default()
        };
        assert_eq!(p.inputs(), 225 + POSITION_INPUTS);
        let s = Sampler::new(&p, frame.depth_unit_mm, UpAxis::of(&m, Vec3::Z));
        let v = &views[4];
        let g = s.grid(v);
        let mut out = vec![0.0; s.inputs()];
        let at = |x: u32, y: u32, out: &mut Vec<f32>| {
            let zr = Sampler::center_depth(v, x, y, 0.0);
            s.extract(&g, x, y, zr, out);
            [out[225], out[226], out[227]]
        };
        // The centre of the facing cube side: the middle of the image, half a side (10 mm)
        // in front of the centre, in radius units (17.3 mm).
        let c = at(150, 150, &mut out);
        assert!(c[0].abs() < 0.01 && c[1].abs() < 0.01, "{c:?}");
        assert!((c[2] + 10.0 / frame.depth_unit_mm).abs() < 0.02, "{c:?}");
        // Right of and above the middle: positive across, negative down, the same depth.
        let r = at(200, 100, &mut out);
        // Pixel centres, in half image heights (150 px).
        assert!((r[0] - 50.5 / 150.0).abs() < 1e-5 && (r[1] + 49.5 / 150.0).abs() < 1e-5);
        assert!((r[2] - c[2]).abs() < 1e-4);
        // The patch values before them are the plain patch's.
        let plain = Sampler::new(
            &PatchOptions::default(),
            frame.depth_unit_mm,
            UpAxis::of(&m, Vec3::Z),
        );
        let mut q = vec![0.0; 225];
        plain.extract(
            &plain.grid(v),
            200,
            100,
            Sampler::center_depth(v, 200, 100, 0.0),
            &mut q,
        );
        assert_eq!(&out[..225], &q[..]);
    }

    /// Every `step`-th vertex that view `v` shows (the surface at its pixel is the vertex's own,
    /// within a fifth of the inputs' tolerance of two pixels): (vertex, pixel x, y, depth shown).
    fn visible_vertices(v: &DepthView, step: usize) -> Vec<(usize, u32, u32, f32)> {
        let zb = &v.zbuffer;
        let tol_mm = 2.0 * v.mm_per_pixel();
        v.screen
            .iter()
            .enumerate()
            .step_by(step)
            .filter_map(|(i, q)| {
                let (x, y) = (q.x.floor() as u32, q.y.floor() as u32);
                if x >= zb.width || y >= zb.height {
                    return None;
                }
                let shown = zb.depth[zb.index(x, y)];
                (shown.is_finite() && (shown - q.z).abs() < 0.2 * tol_mm)
                    .then_some((i, x, y, shown))
            })
            .collect()
    }

    #[test]
    fn up_inputs_give_each_surface_point_its_height_and_axis_distance_from_every_view() {
        // A mesh with a handle, seen from the standard views and from views turned about up
        // (what training draws): wherever a vertex is seen, the up inputs of the pixel it falls
        // in are its own height in half extents and its distance from the vertical axis in
        // depth units, up to the pixel's size.
        let m = crate::synthetic::handle_box(3, false).mesh;
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let up = UpAxis::of(&m, Vec3::Z);
        let b = mesh::bounding_box(&m.positions);
        assert!((up.half_extent_mm - 0.5 * (b.max.z - b.min.z)).abs() < 1e-4);
        let p = PatchOptions {
            mid_window_px: 150,
            mid_stride_px: 10,
            up_inputs: true,
            ..PatchOptions::default()
        };
        assert_eq!(p.inputs(), 225 + 225 + UP_INPUTS);
        let s = Sampler::new(&p, frame.depth_unit_mm, up);
        let n = s.inputs();
        let mut out = vec![0.0; n];
        let mut checked = 0;
        for turn in [0.0f32, 1.1, 4.0] {
            let vp = viewpoints(&o, Quat::from_rotation_z(turn));
            let views = render_views(&m, &frame, &vp);
            for v in &views {
                let g = s.grid(v);
                let tol_mm = 2.0 * v.mm_per_pixel();
                for (i, x, y, shown) in visible_vertices(v, 5) {
                    s.extract(&g, x, y, shown, &mut out);
                    let d = m.positions[i] - frame.center;
                    let height = d.z / up.half_extent_mm;
                    let axis = (d.x * d.x + d.y * d.y).sqrt() / frame.depth_unit_mm;
                    assert!(
                        (out[n - 2] - height).abs() < tol_mm / up.half_extent_mm,
                        "vertex {i}: height {} against {height}",
                        out[n - 2]
                    );
                    assert!(
                        (out[n - 1] - axis).abs() < tol_mm / frame.depth_unit_mm,
                        "vertex {i}: axis distance {} against {axis}",
                        out[n - 1]
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked}");
        // The patches before them are the main and mid levels'.
        let plain = Sampler::new(&PatchOptions::default(), frame.depth_unit_mm, up);
        let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
        let mut q = vec![0.0; 225];
        let zr = Sampler::center_depth(&views[0], 150, 150, 0.0);
        plain.extract_direct(&views[0], 150, 150, zr, &mut q);
        s.extract_direct(&views[0], 150, 150, zr, &mut out);
        assert_eq!(&out[..225], &q[..]);
    }

    #[test]
    fn axis_inputs_give_each_surface_point_its_place_on_the_principal_axes_in_any_pose() {
        // The handle mesh, stored as it is and turned over onto its side: wherever a vertex is
        // seen, from any view, the axis inputs of its pixel are its own offsets in the frame of
        // the mesh's principal axes, and the turned copy gives the same vertex the same values.
        let base = crate::synthetic::handle_box(3, false).mesh;
        let o = ViewOptions::default();
        let p = PatchOptions {
            up_inputs: true,
            axis_inputs: true,
            ..PatchOptions::default()
        };
        assert_eq!(p.inputs(), 225 + UP_INPUTS + AXIS_INPUTS);
        let mut per_pose: Vec<Vec<Option<[f32; 4]>>> = Vec::new();
        for turn in [
            Quat::IDENTITY,
            Quat::from_rotation_x(1.3) * Quat::from_rotation_z(0.4),
        ] {
            let mut m = base.clone();
            for q in &mut m.positions {
                *q = turn * *q;
            }
            let frame = Frame::new(&m, &o).unwrap();
            let up = UpAxis::of(&m, Vec3::Z);
            let a = up.shape;
            let s = Sampler::new(&p, frame.depth_unit_mm, up);
            let n = s.inputs();
            let mut out = vec![0.0; n];
            let mut seen: Vec<Option<[f32; 4]>> = vec![None; m.positions.len()];
            let vp = viewpoints(&o, Quat::from_rotation_z(0.7));
            let views = render_views(&m, &frame, &vp);
            for v in &views {
                let g = s.grid(v);
                let tol_mm = 2.0 * v.mm_per_pixel();
                for (i, x, y, shown) in visible_vertices(v, 3) {
                    s.extract(&g, x, y, shown, &mut out);
                    let d = m.positions[i] - a.centroid;
                    let t = a.directions.map(|e| d.dot(e));
                    let want = [
                        t[0] / a.half_extents_mm[0],
                        t[0].abs() / a.half_extents_mm[0],
                        (t[1] * t[1] + t[2] * t[2]).sqrt() / a.radial_mm,
                        t[2].abs() / a.half_extents_mm[2],
                    ];
                    let scale = [0, 0, 1, 2].map(|k| match k {
                        0 => a.half_extents_mm[0],
                        1 => a.radial_mm,
                        _ => a.half_extents_mm[2],
                    });
                    for k in 0..4 {
                        let got = out[n - AXIS_INPUTS + k];
                        assert!(
                            (got - want[k]).abs() < tol_mm / scale[k],
                            "vertex {i}, input {k}: {got} against {}",
                            want[k]
                        );
                    }
                    seen[i] = Some(want);
                }
            }
            assert!(seen.iter().flatten().count() > 100);
            per_pose.push(seen);
        }
        let mut same = 0;
        for (a, b) in per_pose[0].iter().zip(&per_pose[1]) {
            if let (Some(a), Some(b)) = (a, b) {
                for k in 0..4 {
                    assert!((a[k] - b[k]).abs() < 1e-3, "{a:?} against {b:?}");
                }
                same += 1;
            }
        }
        assert!(same > 50, "{same}");
    }

    #[test]
    fn a_depth_gain_scales_the_main_patch_before_the_clamp() {
        let m = crate::synthetic::handle_box(2, true).mesh;
        let o = ViewOptions::default();
        let frame = Frame::new(&m, &o).unwrap();
        let views = render_views(&m, &frame, &viewpoints(&o, Quat::IDENTITY));
        let v = &views[6];
        let one = Sampler::new(
            &PatchOptions::default(),
            frame.depth_unit_mm,
            UpAxis::of(&m, Vec3::Z),
        );
        let four = Sampler::new(
            &PatchOptions {
                depth_gain: 4.0,
                ..PatchOptions::default()
            },
            frame.depth_unit_mm,
            UpAxis::of(&m, Vec3::Z),
        );
        let zr = Sampler::center_depth(v, 150, 150, 0.0);
        let (mut a, mut b) = (vec![0.0; 225], vec![0.0; 225]);
        one.extract_direct(v, 150, 150, zr, &mut a);
        four.extract_direct(v, 150, 150, zr, &mut b);
        let mut scaled = 0;
        for (x, y) in a.iter().zip(&b) {
            let want = (4.0 * x).clamp(-2.0, 2.0);
            assert!((y - want).abs() < 1e-5, "{x} -> {y}, want {want}");
            scaled += usize::from(x.abs() > 1e-3 && x.abs() < 0.5);
        }
        assert!(scaled > 10, "the view shows some relief");
    }
}
