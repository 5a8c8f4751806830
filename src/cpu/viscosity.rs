//! Explicit viscosity (Monaghan 2005), the CPU twin of shaders/viscosity_monaghan2005.wgsl, by
//! brute force: a_i = 2(d+2) m sum_j nu_ij (v_ij . x_ij) / (rho_j (|x_ij|^2 + 0.01 h^2)) grad W_ij
//! with nu_ij = (nu_i + nu_j) / 2 (one nu for all: nu_ij = nu).

use super::kernel::Kernel;
use glam::DVec3;

/// The viscous acceleration (m/s^2) of every particle from positions, velocities, densities and
/// per-particle kinematic viscosities nu (m^2/s), particle mass `mass`, in dimension `dim`.
pub fn monaghan2005(
    x: &[DVec3],
    v: &[DVec3],
    rho: &[f64],
    nu: &[f64],
    mass: f64,
    kernel: &Kernel,
    dim: u32,
) -> Vec<DVec3> {
    let h2 = kernel.h * kernel.h;
    let c = 2.0 * (dim + 2) as f64 * mass;
    (0..x.len())
        .map(|i| {
            let mut lap = DVec3::ZERO;
            for j in 0..x.len() {
                let d = x[i] - x[j];
                let r2 = d.length_squared();
                if j == i || r2 >= h2 {
                    continue;
                }
                let nu_ij = 0.5 * (nu[i] + nu[j]);
                lap += nu_ij * (v[i] - v[j]).dot(d) / (rho[j] * (r2 + 0.01 * h2)) * kernel.grad(d);
            }
            c * lap
        })
        .collect()
}
