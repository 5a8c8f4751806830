//! Heat conduction in specific enthalpy, the CPU twin of shaders/enthalpy_conduction.wgsl and
//! shaders/enthalpy_wall.wgsl (Cleary & Monaghan 1999 with the harmonic mean of the
//! conductivities), by brute force:
//! dh_i/dt = 1/rho_i sum_j V_j K_ij (T_i - T_j) (x_ij . grad W_ij) / (r^2 + 0.01 h^2),
//! K_ij = 4 l_i l_j / (l_i + l_j), over fluid neighbours (V_j = m / rho_j) and wall particles
//! (V_b the Akinci volume; a held wall's pair factor 2 l_i, a conducting wall's K with its own
//! lambda). Held fluid particles do not change; conducting wall particles change by the same
//! sum over fluid and walls, with their material's density.
//! The implicit solver's Jacobi iterations, the twin of shaders/enthalpy_implicit.wgsl.
//! Temperature, conductivity and liquid fraction from h by the material's enthalpy table, with
//! the thermal statistics: `enthalpy_temperature`, the twin of shaders/enthalpy_temperature.wgsl.

use super::kernel::Kernel;
use crate::scene::EnthalpyTable;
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

/// The thermal statistics of the fluid as enthalpy_temperature.wgsl reduces them (`totals`):
/// the smallest and largest T (K) and the sums of T (K), h (J/kg) and the liquid fraction. Of
/// no particle: t_min 3e38, t_max -3e38 (the shader's empty slots), the sums 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalTotals {
    pub t_min: f64,
    pub t_max: f64,
    pub t_sum: f64,
    pub h_sum: f64,
    pub f_sum: f64,
}

/// CPU twin of shaders/enthalpy_temperature.wgsl (its `temperature` and `reduce` entry points):
/// (T, lambda, liquid fraction) = EnthalpyTable::state(h_i) of the table of particle i's
/// material (tag >> 1; bit 0, held, does not change the state), and the totals over all
/// particles. `tables` are the materials' enthalpy tables in the order of the GPU's table
/// buffer, `h` the specific enthalpies (J/kg), `tags` the thermal tags (src/sim/state.rs
/// thermal_tag). Returns [T (K), lambda (W/(m K)), liquid fraction] per particle (the GPU's
/// thermal.xyz; its .w is the tag) and the totals.
pub fn enthalpy_temperature(
    tables: &[EnthalpyTable],
    h: &[f64],
    tags: &[u32],
) -> (Vec<[f64; 3]>, ThermalTotals) {
    let mut totals = ThermalTotals {
        t_min: 3.0e38,
        t_max: -3.0e38,
        t_sum: 0.0,
        h_sum: 0.0,
        f_sum: 0.0,
    };
    let states = h
        .iter()
        .zip(tags)
        .map(|(&h, &tag)| {
            let s = tables[(tag >> 1) as usize].state(h);
            totals.t_min = totals.t_min.min(s[0]);
            totals.t_max = totals.t_max.max(s[0]);
            totals.t_sum += s[0];
            totals.h_sum += h;
            totals.f_sum += s[2];
            s
        })
        .collect();
    (states, totals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::schema::{Material, Property};
    use crate::scene::water;
    use crate::sim::thermal::enthalpy::thermal_tag;

    /// A material of constant cp (J/(kg K)) and lambda (W/(m K)) melting over 1000..1100 K
    /// with latent heat L (J/kg).
    fn melting(cp: f64, lambda: f64, latent: f64) -> Material {
        Material {
            density: Property::Constant(1000.0),
            heat_capacity: Some(Property::Constant(cp)),
            conductivity: Some(Property::Constant(lambda)),
            latent_heat: latent,
            solidus: Some(1000.0),
            liquidus: Some(1100.0),
            ..Default::default()
        }
    }

    /// h exactly at a table row gives that row's T, lambda and liquid fraction: exactly at
    /// every row but the last (interval fraction 0), to 1e-9 K at the last (fraction 1).
    #[test]
    fn rows_give_their_own_state() {
        let table = EnthalpyTable::new(&melting(500.0, 20.0, 1e5), 300.0, 1500.0);
        let h: Vec<f64> = table.rows.iter().map(|r| r[1]).collect();
        let tags = vec![thermal_tag(0, false); h.len()];
        let (states, _) = enthalpy_temperature(std::slice::from_ref(&table), &h, &tags);
        let last = table.rows.len() - 1;
        for (k, (s, row)) in states.iter().zip(&table.rows).enumerate() {
            if k < last {
                assert_eq!(*s, [row[0], row[2], row[3]], "row {k}");
            } else {
                assert!((s[0] - row[0]).abs() < 1e-9 && s[1] == row[2] && s[2] == row[3]);
            }
        }
    }

    /// Three particles of two materials (the held bit set on one): each takes its own table,
    /// T = 293.15 K + h / cp below the melting range, halfway through it half liquid (1e-6); the
    /// totals are the hand sums.
    #[test]
    fn materials_by_tag_and_totals() {
        let tables = [
            EnthalpyTable::new(&water(), 273.0, 373.0),
            EnthalpyTable::new(&melting(500.0, 20.0, 1e5), 300.0, 1500.0),
        ];
        let sensible = 500.0 * (1050.0 - 293.15);
        let h = [4182.0 * 10.0, 500.0 * 100.0, sensible + 5e4];
        let tags = [
            thermal_tag(0, false),
            thermal_tag(1, true),
            thermal_tag(1, false),
        ];
        let (s, totals) = enthalpy_temperature(&tables, &h, &tags);
        let want = [[303.15, 0.6, 1.0], [393.15, 20.0, 0.0], [1050.0, 20.0, 0.5]];
        for (got, want) in s.iter().zip(want) {
            for c in 0..3 {
                assert!((got[c] - want[c]).abs() < 1e-6, "{got:?} {want:?}");
            }
        }
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(totals.t_min, 303.15) && close(totals.t_max, 1050.0));
        assert!(close(totals.t_sum, 303.15 + 393.15 + 1050.0), "{totals:?}");
        assert!(close(totals.h_sum, h.iter().sum()) && close(totals.f_sum, 1.5));
        let (none, empty) = enthalpy_temperature(&tables, &[], &[]);
        assert!(none.is_empty() && empty.t_min == 3.0e38 && empty.t_max == -3.0e38);
    }
}
