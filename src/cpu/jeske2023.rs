//! Implicit surface tension (Jeske, Westhofen, Loeschner, Fernandez-Fernandez, Bender,
//! "Implicit Surface Tension for SPH Fluid Simulation", ACM TOG 43(1), 2023, doi
//! 10.1145/3631936), the CPU twin of shaders/surface_tension_jeske2023.wgsl
//! (src/sim/surface_tension/jeske2023.rs), by brute force in f64, as SPlisHSPlasH 2.16
//! computes it (../shared/REFERENCE-SPLISHSPLASH.md, section 5):
//! - the density rate rho'_i = sum_j m (v_i - v_j) . grad W_ij;
//! - the capped kernel W~(r) = 10/7 min(W(r), W(2R)) and its gradient G~ = 10/7 grad W beyond
//!   one particle diameter 2R, 0 inside it;
//! - the pair weight, W~ linearised over the step (1/kg), as the paper (`linearised`):
//!   w_ij = 2/rho_ij [W~ + dt G~ . (v_i - v_j) - dt W~ (rho'_i + rho'_j) / rho_ij],
//!   or frozen at the step's start, w_ij = 2/rho_ij W~ (and the walls' likewise),
//!   rho_ij = rho_i + rho_j, taken as 0 where it is negative (the reference does not clamp;
//!   the clamp keeps the system positive definite);
//! - the cohesion a_i = -sigma sum_j w_ij (x_ij + dt (v_i - v_j)^(n+1)) by backward Euler:
//!   A v^(n+1) = v - dt sigma sum_j w_ij x_ij, (A u)_i = u_i + dt^2 sigma sum_j w_ij (u_i - u_j),
//!   solved here for dv = v^(n+1) - v: A dv = b with b_i = -dt sigma sum_j w_ij (x_ij + dt v_ij);
//!   the preconditioner is A's diagonal 1 + dt^2 sigma sum_j w_ij.
//! - adhesion to the walls' Akinci particles (the reference has it for volume maps only; here
//!   one term per wall particle b with psi_b = rho0 V_b as its mass, sigma_b its body's
//!   coefficient): w_ib = (m + psi_b)/m / rho_ib [W^ + dt G^ . (v_i - v_b) - dt W^ rho'_i /
//!   rho_ib], rho_ib = rho_i + rho0, W^ = min(W(r), W(2R)) and G^ = grad W beyond 2R (without
//!   the 10/7), clamped at 0; A gains dt^2 sum_b sigma_b w_ib u_i and b gains
//!   -dt sum_b sigma_b w_ib (x_ib + dt (v_i - v_b)).
//!
//! - per-particle support radii h_i (volume contraction, `h`): a pair takes the kernel of the
//!   mean radius h_ij (a wall pair the mean of h_i and the walls' h), its cap at the diameter
//!   2 R_ij = 2 R h_ij / h, and sigma (h / h_ij)^(3 - d), the coefficient that gives the same
//!   surface tension at h_ij (`coefficient` is invariant under the geometric rule's scaling in
//!   3D and goes as 1 / h in 2D); the walls' psi_b takes particle i's rest density (their
//!   factor is approximate: V_b keeps the wall's spacing);
//! - gamma(T): each particle's s_i = gamma(T_i) / gamma_ref scales its pairs by the mean
//!   (s_i + s_j) / 2 (symmetric, so A stays symmetric); the walls' adhesion does not follow T;
//! - with the implicit viscosity (super::weiler2018) one system, `solve_with`.
//!
//! `coefficient` maps a physical surface tension gamma (N/m) to sigma.

use super::kernel::Kernel;
use super::linear;
use super::quadrature::simpson;
use super::volume_contraction::Supports;
use super::weiler2018::Weiler2018;
use crate::scene::nearest_image;
use crate::sim::linear::cg::Measure;
use crate::sim::linear::{Convergence, Solved, Stopping};
use glam::{DMat3, DVec3};

/// The 10/7 of the capped kernel (in 2D and 3D alike).
const CAP_SCALE: f64 = 10.0 / 7.0;

/// The cohesion's state: particles (position, velocity, density), their one mass, the
/// coefficient, the step.
pub struct Jeske2023<'a> {
    pub x: &'a [DVec3],
    pub v: &'a [DVec3],
    pub rho: &'a [f64],
    pub mass: f64,
    pub kernel: Kernel,
    /// The particle radius R (m) at kernel.h: the cap is at 2R.
    pub radius: f64,
    /// Each particle's support radius h_i with volume contraction (its rest density
    /// rest_density (kernel.h / h_i)^dim); empty where every particle has the kernel's.
    pub h: &'a [f64],
    pub dim: u32,
    /// sigma (N/m in 3D, N/m^2 in 2D: per metre of depth) at the reference gamma.
    pub sigma: f64,
    /// Per particle: gamma(T_i) / gamma_ref, the pair's sigma_ij = sigma (s_i + s_j) / 2;
    /// empty for one gamma.
    pub scale: &'a [f64],
    /// The pair weights linearised over the step (the paper's), else frozen at its start.
    pub linearised: bool,
    /// The walls' particles as the adhesion sees them; empty without adhesion.
    pub walls: &'a [Wall],
    /// rho0 (kg/m^3) at kernel.h, the walls' density in psi_b = rho0 V_b.
    pub rest_density: f64,
    pub dt: f64,
    /// The domain's length along each periodic axis (m), 0 along the others.
    pub period: DVec3,
}

/// A wall particle as the adhesion sees it.
#[derive(Clone, Copy, Debug)]
pub struct Wall {
    pub x: DVec3,
    /// V_b (m^d).
    pub volume: f64,
    /// sigma_b, its body's adhesion coefficient (as sigma).
    pub sigma: f64,
    pub v: DVec3,
}

/// The pair weights of a state: per particle, (neighbour, x_i - x_neighbour, weight) with
/// w_ij for fluid neighbours and sigma_b w_ib for wall particles.
pub struct Weights {
    pub fluid: Vec<Vec<(usize, DVec3, f64)>>,
    pub walls: Vec<Vec<(usize, DVec3, f64)>>,
}

/// W~(r) (1/m^d).
pub fn capped_w(kernel: &Kernel, radius: f64, r: f64) -> f64 {
    CAP_SCALE * kernel.w(r).min(kernel.w(2.0 * radius))
}

/// G~(x), x = x_i - x_j (1/m^(d+1)).
pub fn capped_grad(kernel: &Kernel, radius: f64, x: DVec3) -> DVec3 {
    if x.length() > 2.0 * radius {
        CAP_SCALE * kernel.grad(x)
    } else {
        DVec3::ZERO
    }
}

/// sigma for a physical surface tension gamma (N/m), from the cohesion's surface energy in
/// the continuum: the pair force -sigma V W~(r) x_ij (V = m / rho0) has the potential
/// phi(r) = -sigma V int_r^h W~(s) s ds, and two half-spaces of number density 1/V cut apart
/// take gamma = -(1 / (4 V^2)) int |x_n| phi d^d x per unit area of each new surface:
/// gamma = pi sigma / (8 V) int_0^h W~(s) s^5 ds in 3D, sigma / (3 V) int_0^h W~(s) s^4 ds in
/// 2D. Checked against Young-Laplace (tests/jeske2023.rs).
pub fn coefficient(gamma: f64, kernel: &Kernel, radius: f64, volume: f64, dim: u32) -> f64 {
    // the two pieces of the kernel (its kink at 2R = h/2)
    let power = if dim == 3 { 5 } else { 4 };
    let f = |s: f64| capped_w(kernel, radius, s) * s.powi(power);
    let moment = simpson(0.0, 2.0 * radius, &f) + simpson(2.0 * radius, kernel.h, &f);
    let per_sigma = if dim == 3 {
        std::f64::consts::PI / (8.0 * volume) * moment
    } else {
        moment / (3.0 * volume)
    };
    gamma / per_sigma
}

impl Jeske2023<'_> {
    /// The particles' support radii.
    fn supports(&self) -> Supports<'_> {
        Supports {
            h: self.h,
            kernel: self.kernel,
            dim: self.dim,
        }
    }

    /// The particle radius of a pair of kernel k (m), and the coefficient's factor
    /// (h / h_ij)^(3 - d).
    fn cap_and_calibration(&self, k: &Kernel) -> (f64, f64) {
        let s = k.h / self.kernel.h;
        (self.radius * s, s.powi(self.dim as i32 - 3))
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

    /// rho'_i = sum_j m (v_i - v_j) . grad W_ij (kg/(m^d s)).
    pub fn density_rate(&self) -> Vec<f64> {
        (0..self.x.len())
            .map(|i| {
                self.pairs(i)
                    .map(|(j, d, k)| self.mass * (self.v[i] - self.v[j]).dot(k.grad(d)))
                    .sum()
            })
            .collect()
    }

    /// A weight's change over the step where the weights are linearised, else 0.
    fn linear(&self, change: f64) -> f64 {
        match self.linearised {
            true => change,
            false => 0.0,
        }
    }

    /// gamma(T)'s pair factor (s_i + s_j) / 2, 1 without one.
    fn pair_scale(&self, i: usize, j: usize) -> f64 {
        match self.scale.is_empty() {
            true => 1.0,
            false => 0.5 * (self.scale[i] + self.scale[j]),
        }
    }

    /// w_ij of each neighbour of each particle (with gamma(T)'s pair factor), (j, x_ij, w_ij).
    fn weights(&self, rate: &[f64]) -> Vec<Vec<(usize, DVec3, f64)>> {
        (0..self.x.len())
            .map(|i| {
                self.pairs(i)
                    .map(|(j, d, k)| {
                        let (radius, calibration) = self.cap_and_calibration(&k);
                        let rho_ij = self.rho[i] + self.rho[j];
                        let w = capped_w(&k, radius, d.length());
                        let g = capped_grad(&k, radius, d);
                        let change = self.dt * g.dot(self.v[i] - self.v[j])
                            - self.dt * w * (rate[i] + rate[j]) / rho_ij;
                        let omega = 2.0 / rho_ij * (w + self.linear(change));
                        let scale = self.pair_scale(i, j) * calibration;
                        (j, d, scale * omega.max(0.0))
                    })
                    .collect()
            })
            .collect()
    }

    /// sigma_b w_ib of each wall neighbour of each particle, (b, x_ib, sigma_b w_ib).
    fn wall_weights(&self, rate: &[f64]) -> Vec<Vec<(usize, DVec3, f64)>> {
        (0..self.x.len())
            .map(|i| {
                let k = self.supports().wall(i);
                let (radius, calibration) = self.cap_and_calibration(&k);
                let cap = k.w(2.0 * radius);
                let rho0 = self.rest_density * self.supports().rest_ratio(i);
                self.walls
                    .iter()
                    .enumerate()
                    .filter_map(move |(b, wall)| {
                        let d = nearest_image(self.x[i] - wall.x, self.period);
                        if d.length_squared() >= k.h * k.h || wall.sigma == 0.0 {
                            return None;
                        }
                        let w = k.w(d.length()).min(cap);
                        let g = if d.length() > 2.0 * radius {
                            k.grad(d)
                        } else {
                            DVec3::ZERO
                        };
                        let psi = rho0 * wall.volume;
                        let rho_ib = self.rho[i] + rho0;
                        let change =
                            self.dt * g.dot(self.v[i] - wall.v) - self.dt * w * rate[i] / rho_ib;
                        let omega =
                            (self.mass + psi) / self.mass / rho_ib * (w + self.linear(change));
                        Some((b, d, wall.sigma * calibration * omega.max(0.0)))
                    })
                    .collect()
            })
            .collect()
    }

    /// Both kinds of pair weights, from one density rate.
    pub fn all_weights(&self) -> Weights {
        let rate = self.density_rate();
        Weights {
            fluid: self.weights(&rate),
            walls: self.wall_weights(&rate),
        }
    }

    /// (A u)_i = u_i + dt^2 sigma sum_j w_ij (u_i - u_j) + dt^2 sum_b sigma_b w_ib u_i.
    pub fn apply(&self, weights: &Weights, u: &[DVec3]) -> Vec<DVec3> {
        let dt2 = self.dt * self.dt;
        (0..u.len())
            .map(|i| {
                let fluid: DVec3 = weights.fluid[i]
                    .iter()
                    .map(|&(j, _, w)| w * (u[i] - u[j]))
                    .sum();
                let walls: f64 = weights.walls[i].iter().map(|&(_, _, w)| w).sum();
                u[i] + dt2 * (self.sigma * fluid + walls * u[i])
            })
            .collect()
    }

    /// b_i = -dt sigma sum_j w_ij (x_ij + dt (v_i - v_j))
    ///       - dt sum_b sigma_b w_ib (x_ib + dt (v_i - v_b)).
    pub fn rhs(&self, weights: &Weights) -> Vec<DVec3> {
        (0..self.x.len())
            .map(|i| {
                let fluid: DVec3 = weights.fluid[i]
                    .iter()
                    .map(|&(j, d, w)| w * (d + self.dt * (self.v[i] - self.v[j])))
                    .sum();
                let walls: DVec3 = weights.walls[i]
                    .iter()
                    .map(|&(b, d, w)| w * (d + self.dt * (self.v[i] - self.walls[b].v)))
                    .sum();
                -self.dt * (self.sigma * fluid + walls)
            })
            .collect()
    }

    /// A's diagonal, 1 + dt^2 (sigma sum_j w_ij + sum_b sigma_b w_ib).
    pub fn diagonal(&self, weights: &Weights) -> Vec<f64> {
        let dt2 = self.dt * self.dt;
        (0..self.x.len())
            .map(|i| {
                let fluid: f64 = weights.fluid[i].iter().map(|&(_, _, w)| w).sum();
                let walls: f64 = weights.walls[i].iter().map(|&(_, _, w)| w).sum();
                1.0 + dt2 * (self.sigma * fluid + walls)
            })
            .collect()
    }

    /// The velocity change dv: A dv = b from the warm start `dv` (the solution after), to the
    /// convergence of the GPU's solve (|r| <= tolerance |dv|), diagonal preconditioner.
    pub fn solve(&self, dv: &mut [DVec3], stop: &mut dyn Stopping, conv: &Convergence) -> Solved {
        let weights = self.all_weights();
        let b = self.rhs(&weights);
        let diagonal = self.diagonal(&weights);
        linear::cg_vectors(
            stop,
            conv,
            Measure::Solution,
            |u| self.apply(&weights, u),
            |r| r.iter().zip(&diagonal).map(|(r, d)| *r / *d).collect(),
            &b,
            dv,
        )
    }

    /// The velocity change dv of the cohesion and the implicit viscosity `viscosity` as one
    /// system (the paper's strong coupling), (A_visc + A - I) dv = b_visc + b, from the warm
    /// start `dv` (the solution after), preconditioned by the inverse diagonal blocks of the
    /// sum, to the convergence of the GPU's joint solve.
    pub fn solve_with(
        &self,
        viscosity: &Weiler2018,
        dv: &mut [DVec3],
        stop: &mut dyn Stopping,
        conv: &Convergence,
    ) -> Solved {
        let weights = self.all_weights();
        let b: Vec<DVec3> = viscosity
            .rhs(self.v)
            .iter()
            .zip(self.rhs(&weights))
            .map(|(a, b)| *a + b)
            .collect();
        let blocks: Vec<DMat3> = viscosity
            .diagonal_blocks()
            .iter()
            .zip(self.diagonal(&weights))
            .map(|(m, d)| (*m + (d - 1.0) * DMat3::IDENTITY).inverse())
            .collect();
        linear::cg_vectors(
            stop,
            conv,
            Measure::Solution,
            |u| {
                let own = viscosity.apply(u);
                let cohesion = self.apply(&weights, u);
                own.iter()
                    .zip(cohesion)
                    .zip(u)
                    .map(|((a, c), u)| *a + c - *u)
                    .collect()
            },
            |r| blocks.iter().zip(r).map(|(m, r)| *m * *r).collect(),
            &b,
            dv,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The capped kernel is flat inside one diameter and 10/7 W beyond; the operator is
    /// symmetric (w_ij = w_ji) and leaves a uniform velocity change alone.
    #[test]
    fn the_weights_are_symmetric_and_the_cap_flat() {
        let kernel = Kernel::new(0.04, 3);
        let r = 0.01;
        assert_eq!(capped_w(&kernel, r, 0.0), capped_w(&kernel, r, 0.019));
        assert!((capped_w(&kernel, r, 0.03) - CAP_SCALE * kernel.w(0.03)).abs() < 1e-12);
        assert_eq!(
            capped_grad(&kernel, r, DVec3::new(0.015, 0.0, 0.0)),
            DVec3::ZERO
        );
        let x: Vec<DVec3> = crate::cpu::lattice([4, 4, 4], 0.02, DVec3::ZERO)
            .iter()
            .enumerate()
            .map(|(k, p)| *p + DVec3::splat((k * 7 % 5) as f64 * 1e-3))
            .collect();
        let v: Vec<DVec3> = (0..x.len())
            .map(|k| DVec3::new((k % 3) as f64, (k % 5) as f64, 1.0) * 0.01)
            .collect();
        let rho = vec![1000.0; x.len()];
        let st = Jeske2023 {
            x: &x,
            v: &v,
            rho: &rho,
            mass: 8e-3,
            kernel,
            radius: r,
            h: &[],
            dim: 3,
            sigma: 0.07,
            scale: &[],
            linearised: true,
            walls: &[],
            rest_density: 1000.0,
            dt: 1e-3,
            period: DVec3::ZERO,
        };
        let weights = st.all_weights().fluid;
        for (i, row) in weights.iter().enumerate() {
            for &(j, _, w) in row {
                let back = weights[j].iter().find(|e| e.0 == i).unwrap().2;
                assert!(
                    (w - back).abs() <= 1e-12 * w.abs().max(1e-30),
                    "{w} vs {back}"
                );
            }
        }
        let uniform = vec![DVec3::new(1.0, -2.0, 0.5); x.len()];
        for (a, u) in st.apply(&st.all_weights(), &uniform).iter().zip(&uniform) {
            assert!((*a - *u).length() < 1e-12);
        }
    }
}
