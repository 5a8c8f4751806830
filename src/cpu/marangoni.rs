//! Marangoni stress, the CPU twin of shaders/surface_tension_marangoni.wgsl
//! (src/sim/surface_tension/marangoni.rs), by brute force in f64: with the colour gradient
//! g_i = sum_j (m / rho_j) grad W_ij + sum_b V_b grad W_ib and
//! grad gamma_i = sum_j (m / rho_j) (gamma_j - gamma_i) grad W_ij,
//! a_i = |g_i| (I - n_i n_i) grad gamma_i / rho_i, n_i = g_i / |g_i|; with per-particle
//! support radii a pair takes the kernel of the mean radius, a wall pair the mean of h_i and
//! the walls' h (shared/particles.wgsl).

use super::kernel::Kernel;
use super::volume_contraction::Supports;
use crate::scene::nearest_image;
use glam::DVec3;

/// The state: particles (position, density, gamma(T_i) in N/m), their one mass, the walls'
/// particles (position, volume V_b).
pub struct Marangoni<'a> {
    pub x: &'a [DVec3],
    pub rho: &'a [f64],
    pub gamma: &'a [f64],
    pub mass: f64,
    pub kernel: Kernel,
    pub walls: &'a [(DVec3, f64)],
    /// Each particle's support radius h_i with volume contraction; empty where every particle
    /// has the kernel's.
    pub h: &'a [f64],
    pub dim: u32,
    pub period: DVec3,
}

impl Marangoni<'_> {
    /// The acceleration of each particle (m/s^2).
    pub fn acceleration(&self) -> Vec<DVec3> {
        let supports = Supports {
            h: self.h,
            kernel: self.kernel,
            dim: self.dim,
        };
        (0..self.x.len())
            .map(|i| {
                let (mut colour, mut slope) = (DVec3::ZERO, DVec3::ZERO);
                for j in 0..self.x.len() {
                    let k = supports.pair(i, j);
                    let d = nearest_image(self.x[i] - self.x[j], self.period);
                    if j != i && d.length_squared() < k.h * k.h {
                        let g = self.mass / self.rho[j] * k.grad(d);
                        colour += g;
                        slope += (self.gamma[j] - self.gamma[i]) * g;
                    }
                }
                let k = supports.wall(i);
                for &(xb, volume) in self.walls {
                    let d = nearest_image(self.x[i] - xb, self.period);
                    if d.length_squared() < k.h * k.h {
                        colour += volume * k.grad(d);
                    }
                }
                let size = colour.length();
                if size <= 0.0 {
                    return DVec3::ZERO;
                }
                let n = colour / size;
                size * (slope - slope.dot(n) * n) / self.rho[i]
            })
            .collect()
    }
}
