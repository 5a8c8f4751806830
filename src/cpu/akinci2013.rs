//! Explicit surface tension and adhesion (Akinci, Akinci, Teschner, "Versatile Surface Tension
//! and Adhesion for SPH Fluids", ACM TOG 32(6), 2013, doi 10.1145/2508363.2508395), the CPU
//! twin of shaders/surface_tension_akinci2013.wgsl (src/sim/surface_tension/akinci2013.rs), by
//! brute force in f64, as SPlisHSPlasH 2.16 computes it (../shared/REFERENCE-SPLISHSPLASH.md,
//! section 6) with the paper's cohesion kernel:
//! - the surface normal n_i = h sum_j (m_j / rho_j) grad W_ij (fluid only);
//! - the acceleration a_i = sum_j K_ij [-gamma m_j C(r) x_ij / r - gamma (n_i - n_j)] minus
//!   beta sum_b rho0 V_b A(r) x_ib / r, K_ij = 2 rho0 / (rho_i + rho_j), pairs at
//!   r^2 <= 1e-9 without the direction terms;
//! - C(r) = 32 / (pi h^9) [(h - r)^3 r^3] for h/2 < r <= h, 32 / (pi h^9) [2 (h - r)^3 r^3 -
//!   h^6 / 64] for 0 < r <= h/2 (repulsive below 0.273 h), the same form in 2D;
//!   A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) for h/2 < r <= h.
//!
//! - per-particle support radii h_i (volume contraction, `h`): C at the pair's mean radius
//!   h_ij, A at the mean of h_i and the walls' h, rho0 in K_ij the pair's mean rest density
//!   (rho0_i = rest_density (h / h_i)^d), and gamma times (h_ij / h)^(d + 1) in the cohesion
//!   and the adhesion, (h_ij / h)^(d - 2) in the curvature term: the geometric rule's
//!   similarity (mass fixed) keeps the model at h_ij as at h.
//!
//! `coefficient` maps a physical surface tension gamma (N/m) to the model's by the cohesion's
//! surface energy, as cpu::jeske2023::coefficient does (the curvature term not counted).

use super::kernel::Kernel;
use super::quadrature::simpson;
use super::volume_contraction::Supports;
use crate::scene::nearest_image;
use glam::DVec3;
use std::f64::consts::PI;

/// C(r) (1/m^6).
pub fn cohesion_kernel(h: f64, r: f64) -> f64 {
    let c = 32.0 / (PI * h.powi(9));
    if r > h || r <= 0.0 {
        0.0
    } else if 2.0 * r > h {
        c * (h - r).powi(3) * r.powi(3)
    } else {
        c * (2.0 * (h - r).powi(3) * r.powi(3) - h.powi(6) / 64.0)
    }
}

/// A(r) (1/m^3.25).
pub fn adhesion_kernel(h: f64, r: f64) -> f64 {
    if r > h || 2.0 * r <= h {
        0.0
    } else {
        0.007 / h.powf(3.25) * (-4.0 * r * r / h + 6.0 * r - 2.0 * h).max(0.0).powf(0.25)
    }
}

/// The model's gamma for a physical surface tension `gamma` (N/m): the pair force
/// gamma_m m^2 C(r) has the potential phi(r) = -gamma_m m^2 int_r^h C, and two half-spaces of
/// density rho0 cut apart take gamma = (pi / 8) gamma_m rho0^2 int_0^h C(s) s^4 ds per unit
/// area in 3D, (1 / 3) gamma_m rho0^2 int_0^h C(s) s^3 ds in 2D.
pub fn coefficient(gamma: f64, h: f64, rest_density: f64, dim: u32) -> f64 {
    let power = if dim == 3 { 4 } else { 3 };
    let f = |s: f64| cohesion_kernel(h, s) * s.powi(power);
    let moment = simpson(0.0, 0.5 * h, &f) + simpson(0.5 * h, h, &f);
    let factor = if dim == 3 { PI / 8.0 } else { 1.0 / 3.0 };
    gamma / (factor * rest_density * rest_density * moment)
}

/// The state: particles (position, density), their one mass, the model's gamma, the walls.
pub struct Akinci2013<'a> {
    pub x: &'a [DVec3],
    pub rho: &'a [f64],
    pub mass: f64,
    pub kernel: Kernel,
    /// The model's gamma (N m^4/kg^2 in 3D).
    pub gamma: f64,
    /// The walls' particles: position, volume V_b, their body's beta; empty without adhesion.
    pub walls: &'a [(DVec3, f64, f64)],
    /// rho0 at kernel.h (kg/m^3).
    pub rest_density: f64,
    /// Each particle's support radius h_i with volume contraction; empty where every particle
    /// has the kernel's.
    pub h: &'a [f64],
    pub dim: u32,
    /// The domain's length along each periodic axis (m), 0 along the others.
    pub period: DVec3,
}

impl Akinci2013<'_> {
    /// The particles' support radii.
    fn supports(&self) -> Supports<'_> {
        Supports {
            h: self.h,
            kernel: self.kernel,
            dim: self.dim,
        }
    }

    /// Particle i's rest density (kg/m^3).
    fn rest_density_of(&self, i: usize) -> f64 {
        self.rest_density * self.supports().rest_ratio(i)
    }

    /// The model's factors at a pair of kernel k: (h_ij / h)^(d + 1) for the cohesion and
    /// the adhesion, (h_ij / h)^(d - 2) for the curvature term.
    fn similarity(&self, k: &Kernel) -> (f64, f64) {
        let s = k.h / self.kernel.h;
        let d = self.dim as i32;
        (s.powi(d + 1), s.powi(d - 2))
    }

    /// The neighbours j != i within the pair's h, with x_i - x_j (nearest image) and the
    /// pair's kernel.
    fn pairs(&self, i: usize) -> impl Iterator<Item = (usize, DVec3, Kernel)> + '_ {
        (0..self.x.len()).filter_map(move |j| {
            let k = self.supports().pair(i, j);
            let d = nearest_image(self.x[i] - self.x[j], self.period);
            (j != i && d.length_squared() < k.h * k.h).then_some((j, d, k))
        })
    }

    /// n_i = h_i sum_j (m / rho_j) grad W_ij.
    pub fn normals(&self) -> Vec<DVec3> {
        (0..self.x.len())
            .map(|i| {
                self.pairs(i)
                    .map(|(j, d, k)| self.mass / self.rho[j] * k.grad(d))
                    .sum::<DVec3>()
                    * self.supports().of(i)
            })
            .collect()
    }

    /// The acceleration of each particle (m/s^2).
    pub fn acceleration(&self, normals: &[DVec3]) -> Vec<DVec3> {
        (0..self.x.len())
            .map(|i| {
                let mut a = DVec3::ZERO;
                let rho0 = self.rest_density_of(i);
                for (j, d, kernel) in self.pairs(i) {
                    let (cohesion, curvature) = self.similarity(&kernel);
                    let rho0_ij = 0.5 * (rho0 + self.rest_density_of(j));
                    let k = 2.0 * rho0_ij / (self.rho[i] + self.rho[j]);
                    let r2 = d.length_squared();
                    let mut f = -self.gamma * curvature * (normals[i] - normals[j]);
                    if r2 > 1e-9 {
                        let r = r2.sqrt();
                        f -= self.gamma * cohesion * self.mass * cohesion_kernel(kernel.h, r) * d
                            / r;
                    }
                    a += k * f;
                }
                let wall = self.supports().wall(i);
                let (adhesion, _) = self.similarity(&wall);
                let h = wall.h;
                for &(xb, volume, beta) in self.walls {
                    let d = nearest_image(self.x[i] - xb, self.period);
                    let r2 = d.length_squared();
                    if r2 < h * h && r2 > 1e-9 {
                        let r = r2.sqrt();
                        a -= beta * adhesion * rho0 * volume * adhesion_kernel(h, r) * d / r;
                    }
                }
                a
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's cohesion kernel: repulsive below 0.273 h, continuous at h/2, 0 beyond h;
    /// the adhesion kernel vanishes inside h/2 and at h.
    #[test]
    fn the_kernels_have_the_papers_shape() {
        let h = 0.1;
        assert!(cohesion_kernel(h, 0.27 * h) < 0.0 && cohesion_kernel(h, 0.28 * h) > 0.0);
        let (below, above) = (
            cohesion_kernel(h, 0.05 - 1e-9),
            cohesion_kernel(h, 0.05 + 1e-9),
        );
        assert!((below - above).abs() < 1e-6 * above, "{below} {above}");
        assert_eq!(cohesion_kernel(h, 0.11), 0.0);
        assert_eq!(adhesion_kernel(h, 0.04), 0.0);
        assert!(adhesion_kernel(h, 0.1).abs() < 1e-12 && adhesion_kernel(h, 0.07) > 0.0);
    }
}
