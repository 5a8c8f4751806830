//! Implicit viscosity (Weiler et al. 2018), the CPU twin of shaders/viscosity_weiler2018.wgsl
//! (src/sim/viscosity/weiler2018.rs), by brute force in f64:
//! (A u)_i = u_i - dt/rho_i (L u)_i with
//! (L u)_i = 2(d+2) [sum_j mu_ij (m/rho_j) (u_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//!          + sum_b mu_i (rho0 V_b / rho_i) (u_i . x_ib) / (|x_ib|^2 + 0.01 h^2) grad W_ib],
//! mu_ij = (mu_i + mu_j) / 2, the walls' sum only with no-slip walls (with `morris`, Morris
//! 1997's 2 sum (m/rho_j) (x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2) u_ij instead); in the
//! walls' term a wall particle moves at u_b = 2 v_b - v~_b with v~_b the fluid's mean velocity
//! around it (`wall_means`, mirrored no-slip walls) or at u_b = v_b (walls at rest), v_b its
//! own velocity (`wall_velocities`, a moving body's; 0 at rest), lagged: a part of b; the
//! solve A dv = v - A v
//! by the driver's conjugate gradients (super::linear::cg) with the 3x3 block-Jacobi
//! preconditioner.

use super::kernel::Kernel;
use super::linear;
use super::volume_contraction::Supports;
use crate::scene::nearest_image;
use crate::sim::linear::cg::Measure;
use crate::sim::linear::{Convergence, Solved, Stopping};
use glam::{DMat3, DVec3};

/// The operator's state: the particles, their densities and dynamic viscosities, the walls'
/// particles (position, volume V_b; none for slip walls), the step.
pub struct Weiler2018<'a> {
    pub x: &'a [DVec3],
    pub rho: &'a [f64],
    /// mu_i (Pa s).
    pub mu: &'a [f64],
    pub walls: &'a [(DVec3, f64)],
    /// Per wall particle: the fluid's mean velocity around it, for no-slip walls (Adami 2012:
    /// the particle moves at minus it); empty for walls at rest.
    pub wall_means: &'a [DVec3],
    /// Per wall particle: its own velocity (m/s), a moving body's; empty where the walls do
    /// not move.
    pub wall_velocities: &'a [DVec3],
    pub mass: f64,
    pub rest_density: f64,
    pub kernel: Kernel,
    /// Each particle's support radius h_i with volume contraction (its rest density is
    /// rest_density (kernel.h / h_i)^dim, a pair takes the kernel of the mean radius, a wall
    /// pair the mean of h_i and kernel.h: shared/particles.wgsl); empty where every particle
    /// has the kernel's.
    pub h: &'a [f64],
    pub dim: u32,
    pub dt: f64,
    /// Morris 1997's Laplacian instead of Weiler 2018's.
    pub morris: bool,
    /// The domain's length along each periodic axis (m), 0 along the others: pairs are taken
    /// to their nearest image (Setup::period).
    pub period: DVec3,
}

/// One pair of L u: the neighbour (None for a wall particle), x_i - x_j, the pair's kernel and
/// its weight w in the term w (u . x) grad W(x) of L u / (2(d+2)).
type Pair = (Option<usize>, DVec3, Kernel, f64);

impl Weiler2018<'_> {
    /// The particles' support radii.
    fn supports(&self) -> Supports<'_> {
        Supports {
            h: self.h,
            kernel: self.kernel,
            dim: self.dim,
        }
    }

    /// The wall pair (i, b) within reach: x_i - x_b, the kernel and the weight.
    fn wall_pair(&self, i: usize, xb: DVec3, vb: f64) -> Option<(DVec3, Kernel, f64)> {
        let supports = self.supports();
        let k = supports.wall(i);
        let d = nearest_image(self.x[i] - xb, self.period);
        let r2 = d.length_squared();
        let h2 = k.h * k.h;
        (r2 < h2).then(|| {
            let rho0 = self.rest_density * supports.rest_ratio(i);
            let w = self.mu[i] * rho0 * vb / (self.rho[i] * (r2 + 0.01 * h2));
            (d, k, w)
        })
    }

    /// The pairs of particle i.
    fn pairs(&self, i: usize) -> Vec<Pair> {
        let mut out = Vec::new();
        for j in 0..self.x.len() {
            let k = self.supports().pair(i, j);
            let h2 = k.h * k.h;
            let d = nearest_image(self.x[i] - self.x[j], self.period);
            let r2 = d.length_squared();
            if j != i && r2 < h2 {
                let mu = 0.5 * (self.mu[i] + self.mu[j]);
                let w = mu * self.mass / (self.rho[j] * (r2 + 0.01 * h2));
                out.push((Some(j), d, k, w));
            }
        }
        for &(xb, vb) in self.walls {
            if let Some((d, k, w)) = self.wall_pair(i, xb, vb) {
                out.push((None, d, k, w));
            }
        }
        out
    }

    fn factor(&self, i: usize) -> f64 {
        let c = if self.morris {
            2.0
        } else {
            2.0 * (self.dim + 2) as f64
        };
        c * self.dt / self.rho[i]
    }

    /// A pair's term of L u without its weight, and its part on u_i as a matrix.
    fn term(&self, u: DVec3, d: DVec3, k: &Kernel) -> DVec3 {
        let g = k.grad(d);
        if self.morris {
            d.dot(g) * u
        } else {
            u.dot(d) * g
        }
    }

    fn block(&self, d: DVec3, k: &Kernel) -> DMat3 {
        let g = k.grad(d);
        if self.morris {
            d.dot(g) * DMat3::IDENTITY
        } else {
            DMat3::from_cols(g * d.x, g * d.y, g * d.z)
        }
    }

    /// A u.
    pub fn apply(&self, u: &[DVec3]) -> Vec<DVec3> {
        (0..self.x.len())
            .map(|i| {
                let mut sum = DVec3::ZERO;
                for (j, d, k, w) in self.pairs(i) {
                    let uij = u[i] - j.map_or(DVec3::ZERO, |j| u[j]);
                    sum += w * self.term(uij, d, &k);
                }
                u[i] - self.factor(i) * sum
            })
            .collect()
    }

    /// The inverse diagonal blocks of A (the preconditioner).
    pub fn blocks(&self) -> Vec<DMat3> {
        self.diagonal_blocks().iter().map(|m| m.inverse()).collect()
    }

    /// The diagonal blocks of A.
    pub fn diagonal_blocks(&self) -> Vec<DMat3> {
        (0..self.x.len())
            .map(|i| {
                let mut sum = DMat3::ZERO;
                for (_, d, k, w) in self.pairs(i) {
                    sum += w * self.block(d, &k);
                }
                DMat3::IDENTITY - self.factor(i) * sum
            })
            .collect()
    }

    /// The right-hand side b = v - A v, minus the walls' known part
    /// dt/rho_i c sum_b w_ib term(u_b).
    pub fn rhs(&self, v: &[DVec3]) -> Vec<DVec3> {
        let av = self.apply(v);
        let at = |list: &[DVec3], b: usize| list.get(b).copied().unwrap_or(DVec3::ZERO);
        let ghost = |b: usize| match self.wall_means.is_empty() {
            true => at(self.wall_velocities, b),
            false => 2.0 * at(self.wall_velocities, b) - self.wall_means[b],
        };
        let known = !self.wall_means.is_empty() || !self.wall_velocities.is_empty();
        (0..self.x.len())
            .map(|i| {
                let mut wall = DVec3::ZERO;
                if known {
                    for (b, &(xb, vb)) in self.walls.iter().enumerate() {
                        if let Some((d, k, w)) = self.wall_pair(i, xb, vb) {
                            wall += w * self.term(ghost(b), d, &k);
                        }
                    }
                }
                v[i] - av[i] - self.factor(i) * wall
            })
            .collect()
    }

    /// The velocity change dv of velocities v: A dv = b from the warm start `dv`
    /// (the solution after), to the convergence of the GPU's solve.
    pub fn solve(
        &self,
        v: &[DVec3],
        dv: &mut [DVec3],
        stop: &mut dyn Stopping,
        conv: &Convergence,
    ) -> Solved {
        let b = self.rhs(v);
        let blocks = self.blocks();
        linear::cg_vectors(
            stop,
            conv,
            Measure::Solution,
            |p| self.apply(p),
            |r| blocks.iter().zip(r).map(|(m, r)| *m * *r).collect(),
            &b,
            dv,
        )
    }
}

/// Per wall particle at `walls`: sum_j v_j W_bj / sum_j W_bj over the fluid particles (x, v)
/// within reach (zero where none is), at their nearest images along periodic axes (`period`);
/// W_bj of the mean of `kernel`'s radius and h_j (`h`, empty: the kernel's).
pub fn wall_means(
    walls: &[DVec3],
    (x, v, h): (&[DVec3], &[DVec3], &[f64]),
    kernel: &Kernel,
    dim: u32,
    period: DVec3,
) -> Vec<DVec3> {
    let supports = Supports {
        h,
        kernel: *kernel,
        dim,
    };
    walls
        .iter()
        .map(|xb| {
            let (mut sum, mut weight) = (DVec3::ZERO, 0.0);
            for (j, (xj, vj)) in x.iter().zip(v).enumerate() {
                let k = supports.wall(j);
                let w = k.w(nearest_image(*xb - *xj, period).length());
                sum += w * *vj;
                weight += w;
            }
            if weight > 0.0 {
                sum / weight
            } else {
                DVec3::ZERO
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a jittered lattice with random velocities and a wall row: A is symmetric
    /// (u . A w = w . A u to round-off) and dissipates (v . (A v - v) > 0, so the viscous
    /// change v - A v takes energy out), in 2D and 3D.
    #[test]
    fn the_operator_is_symmetric_and_dissipates() {
        let mut seed = 0x9E3779B97F4A7C15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for dim in [2u32, 3] {
            let n = [8, 8, if dim == 3 { 6 } else { 1 }];
            let s = 0.01;
            let x: Vec<DVec3> = super::super::lattice(n, s, DVec3::ZERO)
                .into_iter()
                .map(|p| p + 0.1 * s * DVec3::new(next(), next(), 0.0))
                .collect();
            let mut random = || -> Vec<DVec3> {
                (0..x.len())
                    .map(|_| DVec3::new(next(), next(), if dim == 3 { next() } else { 0.0 }))
                    .collect()
            };
            let (u, w) = (random(), random());
            let walls: Vec<(DVec3, f64)> = (0..8)
                .map(|i| (DVec3::new(i as f64 * s, -s, 0.0), s.powi(dim as i32)))
                .collect();
            let rho = vec![1000.0; x.len()];
            let mu = vec![10.0; x.len()];
            let op = Weiler2018 {
                x: &x,
                rho: &rho,
                mu: &mu,
                walls: &walls,
                wall_means: &[],
                wall_velocities: &[],
                mass: 1000.0 * s.powi(dim as i32),
                rest_density: 1000.0,
                kernel: Kernel::new(2.0 * s, dim),
                h: &[],
                dim,
                dt: 1e-3,
                morris: false,
                period: DVec3::ZERO,
            };
            let dot =
                |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(a, b)| a.dot(*b)).sum::<f64>();
            let (uaw, wau) = (dot(&u, &op.apply(&w)), dot(&w, &op.apply(&u)));
            assert!(
                (uaw - wau).abs() < 1e-12 * uaw.abs().max(1.0),
                "{dim}D: {uaw} vs {wau}"
            );
            let au = op.apply(&u);
            let change: Vec<DVec3> = u.iter().zip(&au).map(|(u, a)| *a - *u).collect();
            let work = dot(&u, &change);
            assert!(
                work > 1e-3 * dot(&u, &u) * 1e-3,
                "{dim}D: u . (A u - u) = {work}"
            );
        }
    }
}

#[cfg(test)]
mod lattice {
    use super::*;

    /// (L u) at the middle of a square lattice (spacing s, h = 2s as in a scene) for the
    /// shear u = (y^2, 0, 0), whose Laplacian is (2, 0, 0): Weiler 2018's projection form sees
    /// a shear only through the diagonal pairs and returns 65 % (2D) and 70 % (3D) of it;
    /// Morris 1997's form 98 % and 99 % (both short by the 0.01 h^2 in the denominator).
    #[test]
    fn a_square_lattice_sees_a_shear_through_its_diagonals() {
        for (dim, weiler, morris) in [(2u32, 0.648, 0.980), (3, 0.698, 0.992)] {
            let s = 1.0;
            let n = [7, 7, if dim == 3 { 7 } else { 1 }];
            let origin = -3.0 * s * DVec3::new(1.0, 1.0, if dim == 3 { 1.0 } else { 0.0 });
            let x = super::super::lattice(n, s, origin);
            let kernel = Kernel::new(2.0 * s, dim);
            let mass = 1.0 / kernel.lattice_sum(dim, s);
            let u: Vec<DVec3> = x.iter().map(|p| DVec3::new(p.y * p.y, 0.0, 0.0)).collect();
            let middle = x.iter().position(|p| p.length() < 1e-9).unwrap();
            let ones = vec![1.0; x.len()];
            for (morris, expect) in [(false, weiler), (true, morris)] {
                let op = Weiler2018 {
                    x: &x,
                    rho: &ones,
                    mu: &ones,
                    walls: &[],
                    wall_means: &[],
                    wall_velocities: &[],
                    mass,
                    rest_density: 1.0,
                    kernel,
                    h: &[],
                    dim,
                    dt: 1.0,
                    morris,
                    period: DVec3::ZERO,
                };
                let lap = u[middle] - op.apply(&u)[middle];
                let share = lap.x / 2.0;
                assert!(
                    (share - expect).abs() < 0.005 && lap.y.abs() < 1e-12,
                    "{dim}D, Morris {morris}: {share} of the Laplacian"
                );
            }
        }
    }
}
