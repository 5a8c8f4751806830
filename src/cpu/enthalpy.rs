//! Heat conduction in specific enthalpy, the CPU twin of shaders/enthalpy_conduction.wgsl and
//! shaders/enthalpy_wall.wgsl (Cleary & Monaghan 1999 with the harmonic mean of the
//! conductivities), by brute force:
//! dh_i/dt = 1/rho_i sum_j V_j K_ij (T_i - T_j) (x_ij . grad W_ij) / (r^2 + 0.01 h^2),
//! K_ij = 4 l_i l_j / (l_i + l_j), over fluid neighbours (V_j = m / rho_j) and wall particles
//! (V_b the Akinci volume; a held wall's pair factor 2 l_i, a conducting wall's K with its own
//! lambda). Held fluid particles do not change; conducting wall particles change by the same
//! sum over fluid and walls, with their material's density.
//! The implicit solver's Jacobi iterations, the twin of shaders/enthalpy_implicit.wgsl.

use super::kernel::Kernel;
use glam::DVec3;

/// A fluid particle's thermal state: temperature (K), conductivity (W/(m K)), held.
#[derive(Clone, Copy, Debug)]
pub struct Thermal {
    pub t: f64,
    pub lambda: f64,
    pub held: bool,
}

/// A wall particle's thermal state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wall {
    Insulated,
    /// Held at this temperature (K).
    Held(f64),
    /// Conducting: temperature (K), conductivity (W/(m K)) and density (kg/m^3) of its material.
    Conducting {
        t: f64,
        lambda: f64,
        density: f64,
    },
}

impl Wall {
    fn temperature(&self) -> Option<f64> {
        match *self {
            Wall::Insulated => None,
            Wall::Held(t) | Wall::Conducting { t, .. } => Some(t),
        }
    }

    /// The pair conductivity with a particle of conductivity `l`.
    fn pair(&self, l: f64) -> f64 {
        match *self {
            Wall::Conducting { lambda, .. } => harmonic(l, lambda),
            _ => 2.0 * l,
        }
    }

    /// This wall with temperature `t`, if it conducts.
    fn at(&self, t: f64) -> Wall {
        match *self {
            Wall::Conducting {
                lambda, density, ..
            } => Wall::Conducting { t, lambda, density },
            w => w,
        }
    }
}

/// Fluid particles and the boundary, for the conduction sum.
pub struct HeatParticles<'a> {
    pub x: &'a [DVec3],
    pub rho: &'a [f64],
    pub thermal: &'a [Thermal],
    pub mass: f64,
    pub bx: &'a [DVec3],
    pub bvol: &'a [f64],
    pub walls: &'a [Wall],
}

/// 4 a b / (a + b): the harmonic mean doubled.
fn harmonic(a: f64, b: f64) -> f64 {
    4.0 * a * b / (a + b)
}

/// (x . grad W) / (r^2 + 0.01 h^2) for a pair at x = x_i - x_j (<= 0).
fn pair_factor(kernel: &Kernel, x: DVec3) -> f64 {
    let r2 = x.length_squared();
    if r2 >= kernel.h * kernel.h {
        return 0.0;
    }
    x.dot(kernel.grad(x)) / (r2 + 0.01 * kernel.h * kernel.h)
}

/// A particle's pair coefficients a >= 0: (fluid j, a) and (wall b, a).
#[derive(Default)]
struct Pairs {
    fluid: Vec<(usize, f64)>,
    walls: Vec<(usize, f64)>,
}

impl HeatParticles<'_> {
    /// The pairs of fluid particle i.
    fn fluid_pairs(&self, kernel: &Kernel, i: usize) -> Pairs {
        let li = self.thermal[i].lambda;
        let fluid = (0..self.x.len())
            .filter(|&j| j != i)
            .map(|j| {
                let k = harmonic(li, self.thermal[j].lambda);
                let a = -self.mass / self.rho[j] * k * pair_factor(kernel, self.x[i] - self.x[j]);
                (j, a)
            })
            .collect();
        let walls = (0..self.bx.len())
            .filter(|&b| self.walls[b].temperature().is_some())
            .map(|b| {
                let a = -self.bvol[b]
                    * self.walls[b].pair(li)
                    * pair_factor(kernel, self.x[i] - self.bx[b]);
                (b, a)
            })
            .collect();
        Pairs { fluid, walls }
    }

    /// The pairs of wall particle b (a conducting one, conductivity lb).
    fn wall_pairs(&self, kernel: &Kernel, b: usize, lb: f64) -> Pairs {
        let fluid = (0..self.x.len())
            .map(|j| {
                let k = harmonic(lb, self.thermal[j].lambda);
                let a = -self.mass / self.rho[j] * k * pair_factor(kernel, self.bx[b] - self.x[j]);
                (j, a)
            })
            .collect();
        let walls = (0..self.bx.len())
            .filter(|&c| c != b && self.walls[c].temperature().is_some())
            .map(|c| {
                let a = -self.bvol[c]
                    * self.walls[c].pair(lb)
                    * pair_factor(kernel, self.bx[b] - self.bx[c]);
                (c, a)
            })
            .collect();
        Pairs { fluid, walls }
    }

    fn wall_t(&self, b: usize) -> f64 {
        self.walls[b]
            .temperature()
            .expect("a wall with a temperature")
    }
}

/// dh/dt (W/kg) of every fluid particle.
pub fn conduction(p: &HeatParticles, kernel: &Kernel) -> Vec<f64> {
    (0..p.x.len())
        .map(|i| {
            let si = p.thermal[i];
            if si.held {
                return 0.0;
            }
            let Pairs { fluid, walls } = p.fluid_pairs(kernel, i);
            let sum: f64 = fluid
                .iter()
                .map(|&(j, a)| a * (p.thermal[j].t - si.t))
                .sum::<f64>()
                + walls
                    .iter()
                    .map(|&(b, a)| a * (p.wall_t(b) - si.t))
                    .sum::<f64>();
            sum / p.rho[i]
        })
        .collect()
}

/// dh/dt (W/kg) of every wall particle: 0 for held and insulated walls.
pub fn wall_conduction(p: &HeatParticles, kernel: &Kernel) -> Vec<f64> {
    (0..p.bx.len())
        .map(|b| {
            let Wall::Conducting { t, lambda, density } = p.walls[b] else {
                return 0.0;
            };
            let Pairs { fluid, walls } = p.wall_pairs(kernel, b, lambda);
            let sum: f64 = fluid
                .iter()
                .map(|&(j, a)| a * (p.thermal[j].t - t))
                .sum::<f64>()
                + walls
                    .iter()
                    .map(|&(c, a)| a * (p.wall_t(c) - t))
                    .sum::<f64>();
            sum / density
        })
        .collect()
}

/// The implicit solver's temperatures of the fluid and the walls after `iterations` Jacobi
/// sweeps from T^n (the particles' `t`) for a step `dt`:
/// c_i (T_i - T_i^n) = dt/rho_i (sum_j a_ij (T_j - T_i) + sum_b a_ib (T_b - T_i)),
/// a_ij = -V_j K_ij (x_ij . grad W_ij) / (r^2 + 0.01 h^2), with `c` = dh/dT per fluid particle
/// and `c_wall` per wall particle (used for conducting ones); conducting walls are unknowns
/// like the fluid, held walls fixed. Returns (fluid, wall) temperatures; a wall without a
/// temperature gets NaN.
pub fn implicit_temperatures(
    p: &HeatParticles,
    kernel: &Kernel,
    c: &[f64],
    c_wall: &[f64],
    dt: f64,
    iterations: u32,
) -> (Vec<f64>, Vec<f64>) {
    let fluid_pairs: Vec<_> = (0..p.x.len()).map(|i| p.fluid_pairs(kernel, i)).collect();
    let wall_pairs: Vec<_> = (0..p.bx.len())
        .map(|b| match p.walls[b] {
            Wall::Conducting { lambda, .. } => p.wall_pairs(kernel, b, lambda),
            _ => Pairs::default(),
        })
        .collect();
    let mut t: Vec<f64> = p.thermal.iter().map(|s| s.t).collect();
    let mut tb: Vec<f64> = p
        .walls
        .iter()
        .map(|w| w.temperature().unwrap_or(f64::NAN))
        .collect();
    // one Jacobi update of a particle from (T^n, c, dt / rho, its pairs, the last iterate)
    let sweep = |t0: f64, c: f64, s: f64, pairs: &Pairs, t: &[f64], tb: &[f64]| {
        let mut num = c * t0;
        let mut den = c;
        for &(j, a) in &pairs.fluid {
            num += s * a * t[j];
            den += s * a;
        }
        for &(b, a) in &pairs.walls {
            num += s * a * tb[b];
            den += s * a;
        }
        num / den
    };
    let t0 = t.clone();
    let tb0 = tb.clone();
    for _ in 0..iterations {
        let next: Vec<f64> = (0..p.x.len())
            .map(|i| {
                if p.thermal[i].held {
                    return t[i];
                }
                sweep(t0[i], c[i], dt / p.rho[i], &fluid_pairs[i], &t, &tb)
            })
            .collect();
        let next_b: Vec<f64> = (0..p.bx.len())
            .map(|b| match p.walls[b] {
                Wall::Conducting { density, .. } => {
                    sweep(tb0[b], c_wall[b], dt / density, &wall_pairs[b], &t, &tb)
                }
                _ => tb[b],
            })
            .collect();
        t = next;
        tb = next_b;
    }
    (t, tb)
}

/// The walls with the temperatures `tb` (conducting ones only change).
pub fn walls_at(walls: &[Wall], tb: &[f64]) -> Vec<Wall> {
    walls.iter().zip(tb).map(|(w, &t)| w.at(t)).collect()
}
