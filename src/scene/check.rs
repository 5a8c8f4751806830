//! The checks that many scene keys share: a positive number, a vector of the scene's dimension,
//! a body inside the domain; each error names the file and the key.

use super::sampling;
use crate::error::SceneError;
use glam::DVec3;
use std::path::Path;

/// The errors of one scene file (`fail`), and the checks that many of its keys share.
pub struct Check<'a> {
    pub file: &'a Path,
}

impl Check<'_> {
    pub fn fail<T>(
        &self,
        key: impl Into<String>,
        reason: impl Into<String>,
    ) -> Result<T, SceneError> {
        Err(self.error(key, reason))
    }

    /// The error of `key` in this file.
    pub fn error(&self, key: impl Into<String>, reason: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            file: self.file.to_path_buf(),
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// The option `value` names among `options` (name, value), or an error listing them.
    pub fn one_of<T: Copy>(
        &self,
        key: &str,
        value: &str,
        options: &[(&str, T)],
    ) -> Result<T, SceneError> {
        if let Some((_, v)) = options.iter().find(|(name, _)| *name == value) {
            return Ok(*v);
        }
        let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        let (last, rest) = names.split_last().expect("at least one option");
        let list = if rest.is_empty() {
            last.clone()
        } else {
            format!("{} or {last}", rest.join(", "))
        };
        self.fail(key, format!("must be {list} (got \"{value}\")"))
    }

    pub fn positive(&self, key: &str, v: f64) -> Result<(), SceneError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            self.fail(key, format!("must be a positive number (got {v})"))
        }
    }

    pub fn vector(&self, key: &str, v: &[f64], dim: u32) -> Result<DVec3, SceneError> {
        if v.len() != dim as usize {
            return self.fail(
                key,
                format!("needs {dim} components in a {dim}D scene (got {})", v.len()),
            );
        }
        if v.iter().any(|x| !x.is_finite()) {
            return self.fail(key, "components must be finite numbers");
        }
        Ok(sampling::vec(v))
    }

    /// A point or direction of the pictures' 3D view: three components in every scene (a 2D
    /// scene lies in the z = 0 plane).
    pub fn vector3(&self, key: &str, v: &[f64]) -> Result<DVec3, SceneError> {
        if v.len() != 3 {
            return self.fail(
                key,
                format!(
                    "needs 3 components, also in a 2D scene, which lies in the z = 0 plane (got {})",
                    v.len()
                ),
            );
        }
        self.vector(key, v, 3)
    }

    pub fn inside(
        &self,
        key: &str,
        lo: DVec3,
        hi: DVec3,
        dmin: DVec3,
        dmax: DVec3,
        dim: u32,
    ) -> Result<(), SceneError> {
        let n = dim as usize;
        let out = (0..n).any(|a| lo[a] < dmin[a] - 1e-9 || hi[a] > dmax[a] + 1e-9);
        if out {
            let f = |v: DVec3| format!("{:?}", &v.to_array()[..n]);
            return self.fail(
                key,
                format!(
                    "body spans {} .. {}, outside the domain {} .. {}",
                    f(lo),
                    f(hi),
                    f(dmin),
                    f(dmax)
                ),
            );
        }
        Ok(())
    }
}
