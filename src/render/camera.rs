//! The camera of a picture: a perspective view of the domain in 3D, an orthographic one along
//! -z in 2D, or whatever the scene's `[render.camera]` says.

use crate::scene::Camera;
use glam::{DVec3, Mat4, Vec3, Vec4};

/// A resolved camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub view_proj: Mat4,
    pub eye: Vec3,
    /// Unit viewing direction.
    pub forward: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    pub perspective: bool,
    /// The view's half width and height: at unit distance (perspective, tan of the half
    /// angles), or in m (orthographic).
    pub half: glam::Vec2,
    /// Near and far planes, distance along `forward` (m).
    pub near: f32,
    pub far: f32,
}

impl View {
    /// The camera for a picture of `aspect` (width / height) over the domain lo..hi.
    pub fn new(cam: &Camera, dim: u32, lo: DVec3, hi: DVec3, aspect: f64) -> View {
        let v = |c: &Option<Vec<f64>>| c.as_ref().map(|x| DVec3::new(x[0], x[1], x[2]));
        let centre = (lo + hi) * 0.5;
        let size = hi - lo;
        // the domain's bounding sphere; in 2D the z extent is zero
        let radius = (size * 0.5).length().max(1e-6);
        let target = v(&cam.target).unwrap_or(centre);
        let up_hint = v(&cam.up).unwrap_or(DVec3::Y).normalize();
        let fov = cam.fov_deg.unwrap_or(35.0).to_radians();
        // an automatic camera keeps the right part of the picture free for the colour bar
        let auto = cam.position.is_none() && cam.target.is_none();
        let bar_share = if auto { 0.18 } else { 0.0 };
        let fit_aspect = aspect * (1.0 - bar_share);
        let ortho_extent = cam.extent.or(if dim == 2 && cam.position.is_none() {
            // fit width and height, 5 % margin
            Some(size.y.max(size.x / fit_aspect) * 1.05)
        } else {
            None
        });
        let eye = v(&cam.position).unwrap_or_else(|| {
            if dim == 2 || ortho_extent.is_some() {
                target + DVec3::Z * (radius * 4.0)
            } else {
                let dist = radius / (0.5 * fov).sin() * 1.02 / fit_aspect.min(1.0);
                target + DVec3::new(0.35, 0.45, 1.0).normalize() * dist
            }
        });
        let forward = (target - eye).normalize();
        let mut right = forward.cross(up_hint);
        if right.length() < 1e-9 {
            right = forward.any_orthonormal_vector();
        }
        let right = right.normalize();
        let up = right.cross(forward);
        // shift the view sideways so the domain sits left of the colour bar
        let view_width = match ortho_extent {
            Some(e) => e * aspect,
            None => 2.0 * (target - eye).length() * (0.5 * fov).tan() * aspect,
        };
        let shift = right * (0.5 * bar_share * view_width);
        let (eye, target) = (eye + shift, target + shift);
        // near and far planes around the domain seen from the eye
        let dist = (centre - eye).dot(forward);
        let reach = radius * 1.5 + (target - centre).length();
        let far = (dist + reach).max(1e-3);
        let near = (dist - reach).max(far * 1e-4);
        let look = Mat4::look_at_rh(eye.as_vec3(), target.as_vec3(), up.as_vec3());
        let half = match ortho_extent {
            Some(e) => glam::DVec2::new(0.5 * e * aspect, 0.5 * e),
            None => {
                let t = (0.5 * fov).tan();
                glam::DVec2::new(t * aspect, t)
            }
        };
        let proj = match ortho_extent {
            Some(_) => {
                let (hw, hh) = (half.x, half.y);
                Mat4::orthographic_rh(
                    -hw as f32,
                    hw as f32,
                    -hh as f32,
                    hh as f32,
                    near as f32,
                    far as f32,
                )
            }
            None => Mat4::perspective_rh(fov as f32, aspect as f32, near as f32, far as f32),
        };
        View {
            view_proj: proj * look,
            eye: eye.as_vec3(),
            forward: forward.as_vec3(),
            right: right.as_vec3(),
            up: up.as_vec3(),
            perspective: ortho_extent.is_none(),
            half: half.as_vec2(),
            near: near as f32,
            far: far as f32,
        }
    }

    /// Pixel coordinates (x right, y down, pixel centres at +0.5) and depth of a world point.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> (f32, f32, f32) {
        let c = self.view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        let ndc = c.truncate() / c.w;
        (
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
            ndc.z,
        )
    }
}
