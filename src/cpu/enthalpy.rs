//! Heat conduction in specific enthalpy, the CPU twin of shaders/enthalpy_conduction.wgsl
//! (Cleary & Monaghan 1999 with the harmonic mean of the conductivities), by brute force:
//! dh_i/dt = 1/rho_i sum_j V_j 4 l_i l_j / (l_i + l_j) (T_i - T_j) (x_ij . grad W_ij) / (r^2 + 0.01 h^2)
//! over fluid neighbours (V_j = m / rho_j) and the particles of fixed-temperature walls
//! (V_b the Akinci volume, pair factor 2 l_i). Held particles do not change.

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

/// dh/dt (W/kg) of every fluid particle.
pub fn conduction(p: &HeatParticles, kernel: &Kernel) -> Vec<f64> {
    let eta = 0.01 * kernel.h * kernel.h;
    let pair = |x: DVec3| {
        let r2 = x.length_squared();
        if r2 >= kernel.h * kernel.h {
            return 0.0;
        }
        x.dot(kernel.grad(x)) / (r2 + eta)
    };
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
