//! Heat conduction in specific enthalpy, the CPU twin of shaders/enthalpy_conduction.wgsl
//! (Cleary & Monaghan 1999 with the harmonic mean of the conductivities), by brute force:
//! dh_i/dt = 1/rho_i sum_j V_j 4 l_i l_j / (l_i + l_j) (T_i - T_j) (x_ij . grad W_ij) / (r^2 + 0.01 h^2)
//! over fluid neighbours (V_j = m / rho_j) and the particles of fixed-temperature walls
//! (V_b the Akinci volume, pair factor 2 l_i). Held particles do not change.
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

/// Fluid particles and the boundary, for the conduction sum.
pub struct HeatParticles<'a> {
    pub x: &'a [DVec3],
    pub rho: &'a [f64],
    pub thermal: &'a [Thermal],
    pub mass: f64,
    pub bx: &'a [DVec3],
    pub bvol: &'a [f64],
    /// Wall temperature per boundary particle (K); None: insulated.
    pub btemp: &'a [Option<f64>],
}

/// (x . grad W) / (r^2 + 0.01 h^2) for a pair at x = x_i - x_j (<= 0).
fn pair_factor(kernel: &Kernel, x: DVec3) -> f64 {
    let r2 = x.length_squared();
    if r2 >= kernel.h * kernel.h {
        return 0.0;
    }
    x.dot(kernel.grad(x)) / (r2 + 0.01 * kernel.h * kernel.h)
}

/// dh/dt (W/kg) of every fluid particle.
pub fn conduction(p: &HeatParticles, kernel: &Kernel) -> Vec<f64> {
    let pair = |x: DVec3| pair_factor(kernel, x);
    (0..p.x.len())
        .map(|i| {
            let si = p.thermal[i];
            if si.held {
                return 0.0;
            }
            let mut sum = 0.0;
            for j in 0..p.x.len() {
                if j == i {
                    continue;
                }
                let sj = p.thermal[j];
                let k = 4.0 * si.lambda * sj.lambda / (si.lambda + sj.lambda);
                sum += p.mass / p.rho[j] * k * (si.t - sj.t) * pair(p.x[i] - p.x[j]);
            }
            for (b, &tb) in p.btemp.iter().enumerate() {
                if let Some(tb) = tb {
                    sum += p.bvol[b] * 2.0 * si.lambda * (si.t - tb) * pair(p.x[i] - p.bx[b]);
                }
            }
            sum / p.rho[i]
        })
        .collect()
}

/// The implicit solver's temperatures after `iterations` Jacobi sweeps from T^n (the particles'
/// `t`) for a step `dt`: c_i (T_i - T_i^n) = dt/rho_i (sum_j a_ij (T_j - T_i) + sum_b a_ib (T_b - T_i)),
/// a_ij = -V_j 4 l_i l_j / (l_i + l_j) (x_ij . grad W_ij) / (r^2 + 0.01 h^2), with `c` = dh/dT.
pub fn implicit_temperatures(
    p: &HeatParticles,
    kernel: &Kernel,
    c: &[f64],
    dt: f64,
    iterations: u32,
) -> Vec<f64> {
    let n = p.x.len();
    let a = |i: usize, j: usize| {
        let (li, lj) = (p.thermal[i].lambda, p.thermal[j].lambda);
        -p.mass / p.rho[j] * 4.0 * li * lj / (li + lj) * pair_factor(kernel, p.x[i] - p.x[j])
    };
    // the constant part of the numerator and the diagonal
    let fixed: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let si = p.thermal[i];
            let s = dt / p.rho[i];
            let mut a_sum: f64 = (0..n).filter(|&j| j != i).map(|j| a(i, j)).sum();
            let mut wall = 0.0;
            for (b, tb) in p.btemp.iter().enumerate() {
                if let Some(tb) = tb {
                    let ab = -p.bvol[b] * 2.0 * si.lambda * pair_factor(kernel, p.x[i] - p.bx[b]);
                    a_sum += ab;
                    wall += ab * tb;
                }
            }
            (c[i] * si.t + s * wall, c[i] + s * a_sum)
        })
        .collect();
    let mut t: Vec<f64> = p.thermal.iter().map(|s| s.t).collect();
    for _ in 0..iterations {
        t = (0..n)
            .map(|i| {
                if p.thermal[i].held {
                    return t[i];
                }
                let sum: f64 = (0..n).filter(|&j| j != i).map(|j| a(i, j) * t[j]).sum();
                (fixed[i].0 + dt / p.rho[i] * sum) / fixed[i].1
            })
            .collect();
    }
    t
}
