//! Scenes for tests, written as TOML text a table at a time.

use std::path::PathBuf;

/// A scene's TOML text. Each method appends to it, and what `line` appends goes into the table
/// opened last: `fluid_box(..).line("temperature = 400.0")` sets that body's temperature.
/// Points are written with as many components as the scene has dimensions, so that one 3D
/// point serves a 2D scene too.
#[derive(Clone)]
pub struct Case {
    dim: usize,
    text: String,
}

impl Case {
    /// The top keys: dimension, particle_radius (m) and end_time (s).
    pub fn new(dim: u32, radius: f64, end_time: f64) -> Case {
        Case {
            dim: dim as usize,
            text: format!(
                "dimension = {dim}\nparticle_radius = {radius:?}\nend_time = {end_time:?}\n"
            ),
        }
    }

    pub fn domain(self, min: &[f64], max: &[f64]) -> Case {
        let lines = format!("min = {}\nmax = {}", self.point(min), self.point(max));
        self.table("domain", &lines)
    }

    /// A fluid body filling the box from `min` to `max`.
    pub fn fluid_box(self, min: &[f64], max: &[f64]) -> Case {
        self.body_box("fluid", min, max)
    }

    /// A boundary body on the faces of the box from `min` to `max`.
    pub fn boundary_box(self, min: &[f64], max: &[f64]) -> Case {
        self.body_box("boundary", min, max)
    }

    /// A boundary body on a plane through `point`, `size` its extent along its dim - 1 axes.
    pub fn boundary_plane(self, point: &[f64], normal: &[f64], size: &[f64]) -> Case {
        let shape = format!(
            "shape = {{ type = \"plane\", point = {}, normal = {}, size = {:?} }}",
            self.point(point),
            self.point(normal),
            &size[..self.dim - 1]
        );
        self.entry("boundary", &shape)
    }

    /// `[name]` and its lines (`table("heat", "")`: the table alone).
    pub fn table(self, name: &str, lines: &str) -> Case {
        self.line(&format!("[{name}]")).line(lines)
    }

    /// `[[name]]`, one more entry of that array of tables, and its lines.
    pub fn entry(self, name: &str, lines: &str) -> Case {
        self.line(&format!("[[{name}]]")).line(lines)
    }

    /// `text` as it is, on lines of its own.
    pub fn line(mut self, text: &str) -> Case {
        self.text.push_str(text);
        if !self.text.ends_with('\n') {
            self.text.push('\n');
        }
        self
    }

    /// Writes the scene as `name`.toml into a fresh temporary folder; its path.
    pub fn file(&self, name: &str) -> PathBuf {
        super::scene_file(name, &self.text)
    }

    fn body_box(self, kind: &str, min: &[f64], max: &[f64]) -> Case {
        let shape = format!(
            "shape = {{ type = \"box\", min = {}, max = {} }}",
            self.point(min),
            self.point(max)
        );
        self.entry(kind, &shape)
    }

    fn point(&self, p: &[f64]) -> String {
        format!("{:?}", &p[..self.dim])
    }
}
