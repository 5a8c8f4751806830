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
    /// `[heat]`, a material `melt` whose surface tension falls from 12 N/m at 300 K to 6 at
    /// 400 K, and two blocks of it side by side filling [0, top]^d, the left at 320 K and the
    /// right at 380 K (gamma 10.8 and 7.2 N/m).
    pub fn gamma_blocks(self, top: f64) -> Case {
        self.table("heat", "")
            .table(
                "materials.melt",
                "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1.0\n\
                 surface_tension = [[300.0, 12.0], [400.0, 6.0]]",
            )
            .fluid_box(&[0.0; 3], &[top / 2.0, top, top])
            .line("material = \"melt\"\ntemperature = 320.0")
            .fluid_box(&[top / 2.0, 0.0, 0.0], &[top, top, top])
            .line("material = \"melt\"\ntemperature = 380.0")
    }

    /// Volume contraction with support radii up to 2^(1/d) h (a rest density down to half,
    /// long after a test of one step) and the lists' room for them, for `random_radii`.
    pub fn mixed_radii(self) -> Case {
        self.table(
            "volume_contraction",
            "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0], [1e6, 1.0], [2e6, 0.5]]",
        )
        .table("neighbours", "capacity = 160")
    }

    pub fn table(self, name: &str, lines: &str) -> Case {
        self.line(&format!("[{name}]")).line(lines)
    }

    /// `[[name]]`, one more entry of that array of tables, and its lines.
    pub fn entry(self, name: &str, lines: &str) -> Case {
        self.line(&format!("[[{name}]]")).line(lines)
    }

    /// `key = [..]`: a point or direction.
    pub fn vector(self, key: &str, p: &[f64]) -> Case {
        let line = format!("{key} = {}", self.point(p));
        self.line(&line)
    }

    /// `text` as it is, on lines of its own.
    pub fn line(mut self, text: &str) -> Case {
        self.text.push_str(text);
        if !self.text.ends_with('\n') {
            self.text.push('\n');
        }
        self
    }

    /// The text with `from`, which must be in it, replaced by `to`.
    pub fn replace(self, from: &str, to: &str) -> Case {
        assert!(
            self.text.contains(from),
            "`{from}` is not in the scene:\n{}",
            self.text
        );
        Case {
            text: self.text.replace(from, to),
            ..self
        }
    }

    /// The scene without [heat] and its temperatures.
    pub fn without_heat(self) -> Case {
        let text = self
            .text
            .replace("[heat]\n", "")
            .lines()
            .filter(|l| !l.starts_with("temperature =") && !l.starts_with("hold_temperature"))
            .map(|l| format!("{l}\n"))
            .collect();
        Case { text, ..self }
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

    /// A TOML point of the scene's dimension.
    pub fn point(&self, p: &[f64]) -> String {
        format!("{:?}", &p[..self.dim])
    }
}

/// Two touching blocks at 293.15 K and 353.15 K in a tank with room above them (a free
/// surface: lower density there), its walls as `wall` sets them (INSULATED, HELD_WALL or
/// CONDUCTING_WALL); no flow. A good conductor (alpha = 5e-4 m^2/s) so that heat moves within a
/// few hundred steps; `material` names the blocks' material (`conductor` is defined here).
pub fn two_blocks(dim: u32, wall: &str, material: &str) -> Case {
    Case::new(dim, 0.01, 1.0)
        .domain(&[-0.1, -0.1, -0.1], &[0.3, 0.25, 0.2])
        .table("flow", "enabled = false")
        .table("heat", "")
        .table("time", "dt_max = 1.0\ndt_initial = 0.02")
        .table(
            "materials.conductor",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 500.0",
        )
        .table(
            "materials.wall",
            "density = 3000.0\nheat_capacity = 500.0\nconductivity = 200.0",
        )
        .fluid_box(&[0.0, 0.0, 0.0], &[0.1, 0.12, 0.08])
        .line(&format!("material = \"{material}\"\ntemperature = 293.15"))
        .fluid_box(&[0.1, 0.0, 0.0], &[0.2, 0.12, 0.08])
        .line(&format!("material = \"{material}\"\ntemperature = 353.15"))
        .boundary_box(&[0.0, 0.0, 0.0], &[0.2, 0.2, 0.08])
        .line(wall)
}

/// Walls of two_blocks: insulated, held at 400 K, or two layers of their own material at 400 K.
pub const INSULATED: &str = "";
pub const HELD_WALL: &str = "temperature = 400.0\n";
pub const CONDUCTING_WALL: &str = "temperature = 400.0\nmaterial = \"wall\"\nlayers = 2\n";
