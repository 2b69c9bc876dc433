//! The project's one rasterizer (paper section 4.1: depth images of the mesh from several views).
//!
//! A [`Camera`] maps world points (mm) to screen space: x and y in pixels (row 0 at the top, pixel
//! centres at half-integers) and a depth that grows away from the viewer. [`rasterize`] fills a
//! [`ZBuffer`] with the nearest depth and the face seen at each pixel; shading, depth patches and
//! visibility tests are built on top of that by the crates that need them, never by a second
//! rasterizer.
//!
//! Rules: a pixel is covered when its centre lies inside the triangle or on a top or left edge
//! (the usual top-left fill rule), so meshes that share edges never leave gaps or double-cover
//! pixels. Both windings are drawn (meshes may be open or inside out). Large images are split into
//! horizontal bands rasterized in parallel; the result does not depend on the thread count.

mod camera;
mod zbuffer;

pub use camera::Camera;
pub use zbuffer::{NO_FACE, ZBuffer, barycentric, rasterize, rasterize_into, rasterize_serial};
