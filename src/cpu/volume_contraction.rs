//! Volume contraction (the seed, section 3.3): the support radius that follows a particle's
//! rest density, the CPU twin of shaders/volume_contraction_geometric.wgsl and of the pair
//! kernel of shaders/shared/particles.wgsl.

use super::kernel::Kernel;

/// The seed's geometric support radius (m): the particle's volume m / rho0 taken as a cube
/// (a square in 2D) of edge 2 R', and h = 4 R'. With h the radius at the rest density
/// `rho_ref` the particles are sampled at, h_i = h (rho_ref / rho0)^(1/d). It does not depend
/// on the neighbours, so a lone particle keeps a finite radius.
pub fn geometric_support(h: f64, rho_ref: f64, rho0: f64, dim: u32) -> f64 {
    h * (rho_ref / rho0).powf(1.0 / dim as f64)
}

/// The rest density (kg/m^3) of a particle of support radius `hi` under the geometric rule,
/// its inverse: rho_ref (h / h_i)^d.
pub fn geometric_rest_density(h: f64, rho_ref: f64, hi: f64, dim: u32) -> f64 {
    rho_ref * (h / hi).powi(dim as i32)
}

/// The baselines whose radius follows the particle distribution
/// (src/sim/volume_contraction/distribution.rs), CPU twin of
/// shaders/volume_contraction_distribution.wgsl: the next radius of a particle, no more than
/// `cap` where one is set.
/// After Li et al.: from the SPH-estimated density rho (kg/m^3), h (rho_ref / rho)^(1/d), the
/// geometric rule with rho in place of rho0.
pub fn li_density_support(h: f64, rho_ref: f64, rho: f64, dim: u32, cap: Option<f64>) -> f64 {
    capped(geometric_support(h, rho_ref, rho, dim), cap)
}

/// After Winchenbach et al. 2017: the radius `hi` scaled towards a target neighbour count,
/// hi (target / count)^(1/d), `count` the particles within reach (the particle itself, its
/// fluid and boundary neighbours).
pub fn winchenbach_support(hi: f64, count: u32, target: f64, dim: u32, cap: Option<f64>) -> f64 {
    capped(hi * (target / count as f64).powf(1.0 / dim as f64), cap)
}

fn capped(h: f64, cap: Option<f64>) -> f64 {
    cap.map_or(h, |c| h.min(c))
}

/// The kernel of a pair of fluid particles with support radii `hi` and `hj`: that of the mean
/// radius (shared/particles.wgsl `pair_kernel`), so W_ij = W_ji. A fluid particle and a
/// boundary particle take it with the boundary's h (`wall_kernel`).
pub fn pair_kernel(hi: f64, hj: f64, dim: u32) -> Kernel {
    Kernel::new(0.5 * (hi + hj), dim)
}

/// Per-particle support radii as every pair pass takes them (shared/particles.wgsl), one
/// helper for the CPU twins: each particle's h_i (`h`; empty where every particle has
/// kernel.h), a fluid pair's kernel of the mean radius, a wall pair's of the mean of h_i and
/// the walls' h (kernel.h), and the geometric rest density ratio.
#[derive(Clone, Copy, Debug)]
pub struct Supports<'a> {
    pub h: &'a [f64],
    /// The kernel at the sampled h (the walls').
    pub kernel: Kernel,
    pub dim: u32,
}

impl Supports<'_> {
    /// h_i (m).
    pub fn of(&self, i: usize) -> f64 {
        match self.h.is_empty() {
            true => self.kernel.h,
            false => self.h[i],
        }
    }

    /// The kernel of particle i alone (fluid_kernel).
    pub fn own(&self, i: usize) -> Kernel {
        match self.h.is_empty() {
            true => self.kernel,
            false => Kernel::new(self.h[i], self.dim),
        }
    }

    /// The kernel of the fluid pair (i, j) (pair_kernel).
    pub fn pair(&self, i: usize, j: usize) -> Kernel {
        match self.h.is_empty() {
            true => self.kernel,
            false => pair_kernel(self.h[i], self.h[j], self.dim),
        }
    }

    /// The kernel of fluid particle i and a wall particle (wall_kernel).
    pub fn wall(&self, i: usize) -> Kernel {
        match self.h.is_empty() {
            true => self.kernel,
            false => pair_kernel(self.h[i], self.kernel.h, self.dim),
        }
    }

    /// rho0_i / rho0_ref under the geometric rule, (h / h_i)^d (rest_ratio).
    pub fn rest_ratio(&self, i: usize) -> f64 {
        match self.h.is_empty() {
            true => 1.0,
            false => geometric_rest_density(self.kernel.h, 1.0, self.h[i], self.dim),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// The geometric rule keeps the particle's volume (h / 2)^d = (2R)^d rho_ref / rho0, and
    /// the number of neighbours a uniformly expanded lattice has within h_i.
    #[test]
    fn geometric_radius_follows_the_volume() {
        for dim in [2u32, 3] {
            let (h, rho_ref) = (0.04, 1000.0);
            for rho0 in [500.0, 1000.0, 2000.0] {
                let hi = geometric_support(h, rho_ref, rho0, dim);
                let volume = (hi / 2.0).powi(dim as i32);
                let want = (h / 2.0).powi(dim as i32) * rho_ref / rho0;
                assert!(
                    (volume - want).abs() < 1e-12 * want,
                    "dim {dim} rho0 {rho0}"
                );
                let back = geometric_rest_density(h, rho_ref, hi, dim);
                assert!((back - rho0).abs() < 1e-9 * rho0);
            }
        }
    }

    /// A lone particle's SPH density is m W(0, h_i): the density rule grows its radius by the
    /// same factor every step (2D: 2 sqrt(7 pi / 40) = 1.48, 3D: 4 (pi / 64)^(1/3) = 1.46),
    /// and the count rule by target^(1/d); a cap holds both.
    #[test]
    fn distribution_radii_of_a_lone_particle_grow_without_a_cap() {
        for (dim, growth) in [
            (2u32, 2.0 * (7.0 * std::f64::consts::PI / 40.0).sqrt()),
            (3, 4.0 * (std::f64::consts::PI / 64.0).cbrt()),
        ] {
            let (radius, rho_ref) = (0.01f64, 1000.0);
            let h = 4.0 * radius;
            let mass = rho_ref * (2.0 * radius).powi(dim as i32);
            let mut hi = h;
            for _ in 0..3 {
                let rho = mass * Kernel::new(hi, dim).w(0.0);
                let next = li_density_support(h, rho_ref, rho, dim, None);
                assert!(
                    (next / hi - growth).abs() < 1e-9,
                    "dim {dim}: {}",
                    next / hi
                );
                hi = next;
            }
            assert_eq!(li_density_support(h, rho_ref, 1.0, dim, Some(0.05)), 0.05);
            let target = 11.0;
            let next = winchenbach_support(h, 1, target, dim, None);
            assert!((next / h - target.powf(1.0 / dim as f64)).abs() < 1e-12);
            assert_eq!(winchenbach_support(h, 1, target, dim, Some(0.05)), 0.05);
            // at the target count the radius stays
            assert_eq!(winchenbach_support(h, 11, target, dim, None), h);
        }
    }

    /// W_ij = W_ji and grad_i W_ij = -grad_j W_ji for two radii; the mean radius's kernel
    /// reaches to (h_i + h_j) / 2 and no further.
    #[test]
    fn pair_kernel_is_symmetric() {
        let (hi, hj) = (0.04, 0.06);
        let x = DVec3::new(0.012, -0.02, 0.007);
        let (a, b) = (pair_kernel(hi, hj, 3), pair_kernel(hj, hi, 3));
        assert_eq!(a.w(x.length()), b.w(x.length()));
        assert_eq!(a.grad(x), -b.grad(-x));
        assert!(a.w(0.0499) > 0.0 && a.w(0.0501) == 0.0);
    }
}
