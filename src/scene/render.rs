//! The checks of a scene's `[render]` table.

use super::check::Check;
use super::sampling;
use super::schema::{RenderField, Scene};
use crate::error::SceneError;
use std::path::Path;

/// Checks the `[render]` table of `scene`.
pub fn check_render(file: &Path, scene: &Scene) -> Result<(), SceneError> {
    let c = Check { file };
    let r = &scene.render;
    if r.field.needs_heat() && scene.heat.is_none() {
        return c.fail(
            "render.field",
            format!("`{}` exists only in a scene with [heat]", r.field.label().0),
        );
    }
    if r.field == RenderField::RestDensity
        && super::methods::chosen(scene, "volume_contraction") != Ok("geometric")
    {
        return c.fail(
            "render.field",
            "`rest_density` exists only with [volume_contraction] method = \"geometric\"",
        );
    }
    for (k, v) in ["width", "height"].iter().zip(r.size) {
        if !(16..=8192).contains(&v) {
            return c.fail(
                "render.size",
                format!("{k} must be 16 to 8192 pixels (got {v})"),
            );
        }
    }
    if !(1..=4).contains(&r.supersample) {
        return c.fail(
            "render.supersample",
            format!("must be 1 to 4 (got {})", r.supersample),
        );
    }
    if let Some([lo, hi]) = r.range {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return c.fail(
                "render.range",
                format!("needs finite min < max (got [{lo}, {hi}])"),
            );
        }
    }
    if !(0.0..=25.0).contains(&r.range_clip_percent) {
        return c.fail(
            "render.range_clip_percent",
            format!("must be 0 to 25 % (got {})", r.range_clip_percent),
        );
    }
    if r.background.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return c.fail("render.background", "components must be in 0..1");
    }
    let cam = &r.camera;
    for (key, v) in [
        ("render.camera.position", &cam.position),
        ("render.camera.target", &cam.target),
        ("render.camera.up", &cam.up),
    ] {
        if let Some(v) = v {
            c.vector3(key, v)?;
        }
    }
    if let (Some(p), Some(t)) = (&cam.position, &cam.target) {
        if sampling::vec(p) == sampling::vec(t) {
            return c.fail(
                "render.camera.target",
                "must differ from the camera position",
            );
        }
    }
    if let Some(up) = &cam.up {
        if sampling::vec(up).length() == 0.0 {
            return c.fail("render.camera.up", "must not be zero");
        }
    }
    if let Some(f) = cam.fov_deg {
        if !(1.0..=150.0).contains(&f) {
            return c.fail(
                "render.camera.fov_deg",
                format!("must be 1 to 150 (got {f})"),
            );
        }
    }
    if let Some(e) = cam.extent {
        c.positive("render.camera.extent", e)?;
    }
    if let Some(clip) = &r.clip {
        c.vector3("render.clip.point", &clip.point)?;
        if c.vector3("render.clip.normal", &clip.normal)?.length() == 0.0 {
            return c.fail("render.clip.normal", "must not be zero");
        }
    }
    Ok(())
}
