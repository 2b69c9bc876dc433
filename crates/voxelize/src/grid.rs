//! The sample grid: voxel centres on a regular lattice around a mesh, with padding.

use crate::VoxelError;
use glam::Vec3;
use mesh::Aabb;

/// The grid is shifted off the bounding box's centre by this fraction of a voxel. Models often
/// have faces at round coordinates (a 20 mm cube from a CAD program); a grid centred on them
/// would put whole layers of voxel centres exactly on those faces, where inside and outside tie.
/// The shift is below a tenth of a voxel, so the padding still holds.
pub const PHASE: Vec3 = Vec3::new(0.0731, 0.0417, 0.0589);

/// A regular lattice of sample points, one per voxel: sample `(i, j, k)` is the centre of a cube of
/// side `voxel_mm` at `origin + voxel_mm * (i, j, k)`. Samples are stored x fastest, then y, then z.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Grid {
    pub dims: [usize; 3],
    /// Position of sample (0, 0, 0), mm.
    pub origin: Vec3,
    /// Edge length of one voxel, mm.
    pub voxel_mm: f32,
}

impl Grid {
    /// The grid that covers `bounds` with `padding` empty samples on every side, centred on it.
    /// Fails when the voxel size is not positive or the count exceeds `max_voxels`.
    pub fn around(
        bounds: &Aabb,
        voxel_mm: f32,
        padding: usize,
        max_voxels: u64,
    ) -> Result<Grid, VoxelError> {
        if !(voxel_mm.is_finite() && voxel_mm > 0.0) {
            return Err(VoxelError::BadVoxelSize { voxel_mm });
        }
        let size = bounds.size();
        let count = voxel_count(size, voxel_mm, padding);
        if count > max_voxels {
            return Err(VoxelError::TooManyVoxels {
                voxels: count,
                cap: max_voxels,
                voxel_mm,
                size_mm: size.to_array(),
                fits_mm: size_that_fits(size, voxel_mm, padding, max_voxels),
            });
        }
        let dims = dims_for(size, voxel_mm, padding);
        let span = Vec3::new(
            (dims[0] - 1) as f32,
            (dims[1] - 1) as f32,
            (dims[2] - 1) as f32,
        ) * voxel_mm;
        Ok(Grid {
            dims,
            origin: bounds.center() - span * 0.5 + PHASE * voxel_mm,
            voxel_mm,
        })
    }

    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    #[inline]
    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    #[inline]
    pub fn coords(&self, index: usize) -> [usize; 3] {
        let (nx, ny) = (self.dims[0], self.dims[1]);
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// The coordinate of sample `i` along `axis`, mm (computed in f32 the same way everywhere).
    #[inline]
    pub fn coordinate(&self, axis: usize, i: usize) -> f32 {
        self.origin[axis] + self.voxel_mm * i as f32
    }

    /// The position of sample `(i, j, k)`, mm.
    #[inline]
    pub fn position(&self, [i, j, k]: [usize; 3]) -> Vec3 {
        Vec3::new(
            self.coordinate(0, i),
            self.coordinate(1, j),
            self.coordinate(2, k),
        )
    }

    /// The volume of one voxel, mm³.
    pub fn voxel_volume_mm3(&self) -> f64 {
        (self.voxel_mm as f64).powi(3)
    }
}

/// Samples along each axis. Saturating: a voxel size far below the mesh's size (1e-30 mm) gives
/// more samples than a `usize` holds, which must read as too many, not wrap round to a few.
fn dims_for(size: Vec3, voxel_mm: f32, padding: usize) -> [usize; 3] {
    size.to_array().map(|s| {
        ((s as f64 / voxel_mm as f64).ceil() as usize)
            .saturating_add(1)
            .saturating_add(padding.saturating_mul(2))
    })
}

fn voxel_count(size: Vec3, voxel_mm: f32, padding: usize) -> u64 {
    dims_for(size, voxel_mm, padding)
        .iter()
        .map(|&d| d as u64)
        .fold(1u64, |a, d| a.saturating_mul(d))
}

/// The smallest voxel size (rounded up to three significant digits) whose grid fits the cap:
/// found by bisection between a size that does not fit and one that does, so the answer does
/// not depend on how far off the size asked for was (it used to: 0.205 mm from 0.001 mm but
/// 0.207 mm from 1e-7 mm, whose count had saturated).
fn size_that_fits(size: Vec3, voxel_mm: f32, padding: usize, max_voxels: u64) -> f32 {
    let fits = |h: f64| voxel_count(size, h as f32, padding) <= max_voxels;
    // A grid of the fewest samples (every axis 1 + 2 x padding) that still does not fit: no
    // size helps.
    let fewest = (padding as u64 * 2 + 1).pow(3);
    if fewest > max_voxels {
        return f32::INFINITY;
    }
    let mut lo = voxel_mm as f64;
    let mut hi = lo.max(f32::MIN_POSITIVE as f64);
    while !fits(hi) {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let mut h = round_up_3(hi as f32);
    while voxel_count(size, h, padding) > max_voxels {
        h = round_up_3(h * 1.001);
    }
    h
}

fn round_up_3(x: f32) -> f32 {
    let e = 10f64.powi((x as f64).log10().floor() as i32 - 2);
    ((x as f64 / e).ceil() * e) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(s: f32) -> Aabb {
        Aabb {
            min: Vec3::ZERO,
            max: Vec3::splat(s),
        }
    }

    #[test]
    fn grid_is_centred_and_padded() {
        let g = Grid::around(&cube(10.0), 1.0, 2, u64::MAX).unwrap();
        assert_eq!(g.dims, [15, 15, 15]);
        assert!(g.position([2, 2, 2]).distance(PHASE) < 1e-5);
        assert!(g.position([12, 12, 12]).distance(Vec3::splat(10.0) + PHASE) < 1e-5);
        assert_eq!(g.coords(g.index([3, 4, 5])), [3, 4, 5]);
    }

    #[test]
    fn the_suggested_size_fits_the_cap_and_a_bit_less_does_not() {
        let b = cube(100.0);
        let Err(VoxelError::TooManyVoxels { fits_mm, .. }) = Grid::around(&b, 0.1, 2, 1_000_000)
        else {
            panic!("expected the cap to trip")
        };
        assert!(Grid::around(&b, fits_mm, 2, 1_000_000).is_ok());
        assert!(Grid::around(&b, fits_mm * 0.98, 2, 1_000_000).is_err());
    }

    #[test]
    fn a_count_past_u64_is_said_as_more_than_not_as_a_number() {
        // 1e7 mm at 0.5 mm per voxel is 2e7 voxels a side, 8e21 in all: past u64::MAX.
        let err = Grid::around(&cube(1e7), 0.5, 2, 64_000_000).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("needs more than 1.8e19 voxels"), "{msg}");
        assert!(!msg.contains(&u64::MAX.to_string()), "{msg}");
        let VoxelError::TooManyVoxels { fits_mm, .. } = err else {
            panic!("expected the cap to trip")
        };
        assert!(Grid::around(&cube(1e7), fits_mm, 2, 64_000_000).is_ok());
    }

    #[test]
    fn a_voxel_far_smaller_than_a_usize_can_count_is_too_many_voxels_not_an_empty_grid() {
        // At 1e-30 mm a side took 1e32 samples, past usize::MAX: the count wrapped round to a
        // 4 x 4 x 4 grid with no centre inside, and the message said "use a smaller voxel size".
        let err = Grid::around(&cube(90.0), 1e-30, 2, 64_000_000).unwrap_err();
        let VoxelError::TooManyVoxels {
            voxels, fits_mm, ..
        } = err
        else {
            panic!("expected the cap to trip, got {err:?}")
        };
        assert_eq!(voxels, u64::MAX);
        assert!(Grid::around(&cube(90.0), fits_mm, 2, 64_000_000).is_ok());
        // The same suggestion however far off the size asked for was.
        for asked in [0.001, 0.01, 0.1, 1e-7] {
            let Err(VoxelError::TooManyVoxels { fits_mm: f, .. }) =
                Grid::around(&cube(90.0), asked, 2, 64_000_000)
            else {
                panic!("expected the cap to trip at {asked}")
            };
            assert_eq!(f, fits_mm, "asked {asked}");
        }
        // And it is the smallest of three significant digits that fits.
        let below = fits_mm - 10f32.powi(fits_mm.log10().floor() as i32 - 2);
        assert!(
            Grid::around(&cube(90.0), below, 2, 64_000_000).is_err(),
            "{below}"
        );
    }

    #[test]
    fn zero_negative_and_nan_sizes_are_refused() {
        for h in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(matches!(
                Grid::around(&cube(1.0), h, 2, u64::MAX),
                Err(VoxelError::BadVoxelSize { .. })
            ));
        }
    }
}
