use glam::Vec3;

/// An orthographic camera: looks at `target` from direction `eye_dir`, with an image `width` x
/// `height` pixels covering `2 * half_height` mm vertically (square pixels).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub target: Vec3,
    /// Unit vector from the target towards the viewer.
    pub eye_dir: Vec3,
    /// Screen right and up, unit and orthogonal to `eye_dir`.
    pub right: Vec3,
    pub up: Vec3,
    /// Half the image height in mm.
    pub half_height: f32,
    pub width: u32,
    pub height: u32,
}

impl Camera {
    /// A camera looking from `eye_dir` (any length) with `up_hint` as the approximate screen up. When
    /// the two are parallel, world Y (or Z) is used instead.
    pub fn new(
        target: Vec3,
        eye_dir: Vec3,
        up_hint: Vec3,
        half_height: f32,
        width: u32,
        height: u32,
    ) -> Camera {
        let d = eye_dir.normalize();
        let mut hint = up_hint.normalize_or_zero();
        if hint == Vec3::ZERO || hint.cross(d).length() < 1e-4 {
            hint = if d.y.abs() < 0.99 { Vec3::Y } else { Vec3::Z };
        }
        let right = hint.cross(d).normalize();
        let up = d.cross(right);
        Camera {
            target,
            eye_dir: d,
            right,
            up,
            half_height,
            width,
            height,
        }
    }

    /// A camera that frames a sphere (`center`, `radius` mm) with `margin` (a fraction of the
    /// image, for example 0.05) left on each side of the shorter image dimension.
    pub fn fit_sphere(
        center: Vec3,
        radius: f32,
        eye_dir: Vec3,
        up_hint: Vec3,
        width: u32,
        height: u32,
        margin: f32,
    ) -> Camera {
        let aspect = width as f32 / height as f32;
        let half = radius / (1.0 - 2.0 * margin).max(0.05) / aspect.min(1.0);
        Camera::new(center, eye_dir, up_hint, half.max(1e-6), width, height)
    }

    /// Millimetres covered by one pixel.
    pub fn mm_per_pixel(&self) -> f32 {
        2.0 * self.half_height / self.height as f32
    }

    /// World point to screen: (x px, y px from the top, depth mm, larger = farther).
    #[inline]
    pub fn project(&self, p: Vec3) -> Vec3 {
        let d = p - self.target;
        let s = self.height as f32 / (2.0 * self.half_height);
        Vec3::new(
            self.width as f32 * 0.5 + d.dot(self.right) * s,
            self.height as f32 * 0.5 - d.dot(self.up) * s,
            -d.dot(self.eye_dir),
        )
    }

    /// Screen (x px, y px, depth mm) back to the world.
    #[inline]
    pub fn unproject(&self, q: Vec3) -> Vec3 {
        let s = 2.0 * self.half_height / self.height as f32;
        self.target
            + self.right * ((q.x - self.width as f32 * 0.5) * s)
            + self.up * ((self.height as f32 * 0.5 - q.y) * s)
            - self.eye_dir * q.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn project_unproject_round_trip() {
        let c = Camera::new(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::Z,
            10.0,
            300,
            200,
        );
        let p = Vec3::new(4.0, -2.0, 7.5);
        assert!((c.unproject(c.project(p)) - p).length() < 1e-4);
    }

    #[test]
    fn looking_down_z_puts_x_right_and_y_up() {
        let c = Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 1.0, 100, 100);
        let q = c.project(Vec3::new(0.5, 0.5, 1.0));
        assert_eq!(q, Vec3::new(75.0, 25.0, -1.0));
    }
}
