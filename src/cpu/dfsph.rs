//! DFSPH (Bender & Koschier 2017, in the kappa form of SPlisHSPlasH 2.16), the CPU twins of its
//! passes, by brute force over all pairs (the kernel and its gradient vanish beyond the support
//! radius h):
//! - `dfsph_factor`, shaders/dfsph_factor.wgsl (eqs. 9 and 11): density, factor alpha, velocity
//!   divergence D and the Akinci boundary gradient sum;
//! - `dfsph_source`, shaders/dfsph_source.wgsl: the constant-density solver's source and warm
//!   start;
//! - `dfsph_pressure_accel`, shaders/dfsph_pressure_accel.wgsl: the pressure acceleration from
//!   kappa;
//! - `dfsph_jacobi`, shaders/dfsph_jacobi.wgsl: one Jacobi update of kappa, with the residuals;
//! - `dfsph_apply`, shaders/dfsph_apply.wgsl: v += dt a with the final kappa.
//!
//! Units: positions m, velocities m/s, V = m / rho0 m^3, grad W 1/m^4, so the boundary gradient
//! gb_i = gamma sum_b V_b grad W_ib is in 1/m, alpha in m^2, kappa (p / rho^2 in units of rho0)
//! in m^2/s^2 and the pressure acceleration in m/s^2. The divergence-free solver's source is in
//! 1/s, the constant-density solver's a fraction of rho0.

use super::kernel::Kernel;
use super::neighbours::brute_force;
use super::volume_contraction::Supports;
use crate::sim::pressure::dfsph::Solver;
use glam::DVec3;

/// Fluid particles (positions, velocities) with mass `mass` and rest density `rho0`, and
/// boundary particles with volumes `bvol`: gamma V_b, the Akinci volume times
/// pressure.boundary_volume_scale, as the GPU's density and pressure passes weigh them; `bv`
/// their velocities (m/s, a moving body's), empty where the boundary is at rest. `h`: each
/// fluid particle's support radius with volume contraction (the geometric rule: its rest
/// density is rho0 (kernel.h / h_i)^dim), empty where every particle has the kernel's; `rate`
/// its rest density's rate r_i = (d rho0_i / dt) / rho0_i (1/s), empty for none.
pub struct Particles<'a> {
    pub x: &'a [DVec3],
    pub v: &'a [DVec3],
    pub bx: &'a [DVec3],
    pub bvol: &'a [f64],
    pub bv: &'a [DVec3],
    pub mass: f64,
    pub rho0: f64,
    pub h: &'a [f64],
    pub rate: &'a [f64],
    pub dim: u32,
}

impl Particles<'_> {
    /// The fluid rest volume m / rho0 (m^3), params.volume: the reference volume.
    pub fn volume(&self) -> f64 {
        self.mass / self.rho0
    }

    /// The particles' support radii about `kernel` (the sampled h).
    fn supports(&self, kernel: &Kernel) -> Supports<'_> {
        Supports {
            h: self.h,
            kernel: *kernel,
            dim: self.dim,
        }
    }

    /// The kernel of fluid particle i (shared/particles.wgsl fluid_kernel).
    fn own(&self, kernel: &Kernel, i: usize) -> Kernel {
        self.supports(kernel).own(i)
    }

    /// The kernel of fluid particle i and a boundary particle (wall_kernel): the mean of h_i
    /// and the boundary's h.
    fn wall(&self, kernel: &Kernel, i: usize) -> Kernel {
        self.supports(kernel).wall(i)
    }

    /// The kernel of the pair (i, j) of fluid particles (pair_kernel).
    fn pair(&self, kernel: &Kernel, i: usize, j: usize) -> Kernel {
        self.supports(kernel).pair(i, j)
    }

    /// rho0_i / rho0 (rest_ratio).
    pub fn rest_ratio(&self, kernel: &Kernel, i: usize) -> f64 {
        self.supports(kernel).rest_ratio(i)
    }

    /// V_i sum_j (f_i - f_j) . grad W_ij + f_i . gb_i of a per-particle vector field f, V_i =
    /// m / rho0_i (shared/dfsph_divergence.wgsl with f = v; the operator of dfsph_jacobi with
    /// f = a).
    fn divergence(&self, kernel: &Kernel, f: &[DVec3], i: usize, gb: DVec3) -> f64 {
        let mut sum = 0.0;
        for j in 0..self.x.len() {
            if j != i {
                sum += (f[i] - f[j]).dot(self.pair(kernel, i, j).grad(self.x[i] - self.x[j]));
            }
        }
        self.volume() / self.rest_ratio(kernel, i) * sum + f[i].dot(gb)
    }

    /// gamma sum_b V_b v_b . grad W_ib of fluid particle i: the moving walls' part of D_i
    /// (1/s; 0 at rest), the w of the GPU's boundary gradient sum.
    fn boundary_flux(&self, kernel: &Kernel, i: usize) -> f64 {
        let wall = self.wall(kernel, i);
        self.bv
            .iter()
            .zip(self.bx.iter().zip(self.bvol))
            .map(|(v, (b, vol))| vol * v.dot(wall.grad(self.x[i] - *b)))
            .sum()
    }
}

/// What dfsph_factor computes for one fluid particle.
#[derive(Clone, Copy, Debug)]
pub struct Factor {
    pub rho: f64,
    pub alpha: f64,
    /// D_i (positive: compression).
    pub divergence: f64,
    /// sum_b V_b grad W_ib.
    pub boundary_grad: DVec3,
    /// sum_b V_b v_b . grad W_ib (Particles::boundary_flux).
    pub boundary_flux: f64,
}

/// The factor quantities of every fluid particle.
pub fn dfsph_factor(p: &Particles, kernel: &Kernel) -> Vec<Factor> {
    (0..p.x.len())
        .map(|i| {
            let xi = p.x[i];
            let own = p.own(kernel, i);
            let ratio = p.rest_ratio(kernel, i);
            // particle i's rest volume m / rho0_i
            let volume = p.volume() / ratio;
            let mut w = own.w(0.0);
            let mut grad_sum = DVec3::ZERO;
            let mut grad_sq = 0.0;
            for j in 0..p.x.len() {
                if j == i {
                    continue;
                }
                let x = xi - p.x[j];
                let pair = p.pair(kernel, i, j);
                w += pair.w(x.length());
                let g = pair.grad(x);
                grad_sum += volume * g;
                grad_sq += (volume * g).length_squared();
            }
            let mut wb = 0.0;
            let mut boundary_grad = DVec3::ZERO;
            let wall = p.wall(kernel, i);
            for (b, vb) in p.bx.iter().zip(p.bvol) {
                let x = xi - *b;
                wb += vb * wall.w(x.length());
                boundary_grad += vb * wall.grad(x);
            }
            grad_sum += boundary_grad;
            let s = grad_sq + grad_sum.length_squared();
            let boundary_flux = p.boundary_flux(kernel, i);
            let rho = p.mass * w + p.rho0 * ratio * wb;
            // the divergence that keeps rho_i / rho0_i while rho0_i changes at rate r_i
            let rest = p.rate.get(i).map_or(0.0, |r| rho / (p.rho0 * ratio) * r);
            Factor {
                rho,
                alpha: if s > 1e-5 { 1.0 / (s * ratio) } else { 0.0 },
                divergence: p.divergence(kernel, p.v, i, boundary_grad) - boundary_flux - rest,
                boundary_grad,
                boundary_flux,
            }
        })
        .collect()
}

/// What the solver passes read of SimParams (dt) and of their solver's SolverParams.
#[derive(Clone, Copy, Debug)]
pub struct SolverStep {
    /// SolverParams.mode: the divergence-free solver (0) or the constant-density one (1).
    pub solver: Solver,
    /// This step (s).
    pub dt: f64,
    /// Divergence-free solver: a particle with fewer fluid + boundary neighbours (j != i,
    /// |x_ij|^2 < h^2) has its residual left out (not read by the constant-density solver).
    pub neighbour_threshold: u32,
    /// The warm start w min(kappa_prev c, cap) / c of the constant-density solver: w
    /// (SolverParams.warm_start) and cap (SolverParams.warm_start_cap, m^2).
    pub warm_start: f64,
    pub warm_start_cap: f64,
}

impl SolverStep {
    /// c: dt (divergence-free solver) or dt^2 (constant-density solver), the power of dt that
    /// turns (A kappa) into the unit of the source (shared/dfsph.wgsl solver_scale).
    pub fn scale(&self) -> f64 {
        match self.solver {
            Solver::Divergence => self.dt,
            Solver::Density => self.dt * self.dt,
        }
    }
}

/// kappa_i where |kappa_i| > 1e-5 (m^2/s^2), else 0: the kappa that the boundary term of the
/// pressure acceleration (shared/dfsph_pressure_accel.wgsl) and the boundary force
/// (akinci2012_force.wgsl) take.
pub fn boundary_kappa(kappa: f64) -> f64 {
    if kappa.abs() > 1e-5 {
        kappa
    } else {
        0.0
    }
}

/// The start of the constant-density solver (what dfsph_source writes).
#[derive(Clone, Debug)]
pub struct SolverStart {
    /// source_i = 1 - rho*_i / rho0 (alpha_source.y).
    pub source: Vec<f64>,
    /// The warm-start kappa_i (m^2/s^2), into both kappa and pos_kappa.w.
    pub kappa: Vec<f64>,
}

/// CPU twin of shaders/dfsph_source.wgsl (with shared/dfsph_divergence.wgsl; Bender & Koschier
/// 2017, Alg. 3 lines 1-3):
/// rho*_i / rho0_i = rho_i / rho0_i + dt D_i,
/// D_i = V_i sum_j (v_i - v_j) . grad W_ij + gamma sum_b V_b (v_i - v_b) . grad W_ib,
/// source_i = 1 - rho*_i / rho0_i (V_i = m / rho0_i, rho0_i = rho0 without `p.h`),
/// kappa_i = w min(kappa_prev,i c, cap) / c where rho*_i > rho0_i, else 0 (c = dt^2 for the
/// constant-density solver that runs it, `step.scale()`: the last kappa is not rescaled by
/// c_prev / c, docs/design.md "Step control").
/// Reads p.x, p.v (m/s: v*, after the non-pressure forces and the divergence-free solve),
/// p.mass, p.rho0; `boundary_grad` is gb_i from dfsph_factor (1/m), `rho` the density
/// (kg/m^3), `kappa_prev` the solver's kappa of the last step (m^2/s^2).
pub fn dfsph_source(
    p: &Particles,
    step: &SolverStep,
    boundary_grad: &[DVec3],
    rho: &[f64],
    kappa_prev: &[f64],
    kernel: &Kernel,
) -> SolverStart {
    let (source, kappa) = (0..p.x.len())
        .map(|i| {
            let d = p.divergence(kernel, p.v, i, boundary_grad[i]) - p.boundary_flux(kernel, i);
            let predicted = rho[i] / (p.rho0 * p.rest_ratio(kernel, i)) + step.dt * d;
            let k = if predicted > 1.0 {
                step.warm_start * (kappa_prev[i] * step.scale()).min(step.warm_start_cap)
                    / step.scale()
            } else {
                0.0
            };
            (1.0 - predicted, k)
        })
        .unzip();
    SolverStart { source, kappa }
}

/// CPU twin of shaders/dfsph_pressure_accel.wgsl (shared/dfsph_pressure_accel.wgsl; Bender &
/// Koschier 2017, eq. 10 in kappa form, the boundary mirrored with the particle's own kappa,
/// Akinci et al. 2012):
/// a_i = -V sum_j (kappa_i + kappa_j) grad W_ij - [|kappa_i| > 1e-5] (rho0_i / rho0) kappa_i gb_i,
/// V = m / rho0 (the reference's; rho0_i from `p.h` with volume contraction).
/// Reads p.x, p.mass, p.rho0, p.h (not the velocities or the boundary particles: the boundary enters
/// through `boundary_grad`, gb_i from dfsph_factor, 1/m); `kappa` in m^2/s^2. Returns a_i
/// (m/s^2).
pub fn dfsph_pressure_accel(
    p: &Particles,
    kappa: &[f64],
    boundary_grad: &[DVec3],
    kernel: &Kernel,
) -> Vec<DVec3> {
    (0..p.x.len())
        .map(|i| {
            let mut a = DVec3::ZERO;
            for j in 0..p.x.len() {
                if j != i {
                    a -= (kappa[i] + kappa[j]) * p.pair(kernel, i, j).grad(p.x[i] - p.x[j]);
                }
            }
            p.volume() * a - p.rest_ratio(kernel, i) * boundary_kappa(kappa[i]) * boundary_grad[i]
        })
        .collect()
}

/// One Jacobi iteration's result (what dfsph_jacobi writes).
#[derive(Clone, Debug)]
pub struct JacobiUpdate {
    /// kappa_i after the update (m^2/s^2; pos_kappa.w).
    pub kappa: Vec<f64>,
    /// max(-e_i, 0) where counted, else 0 (1/s for the divergence-free solver, a fraction of
    /// rho0 for the constant-density one).
    pub residual: Vec<f64>,
}

/// CPU twin of shaders/dfsph_jacobi.wgsl (SPlisHSPlasH 2.16 form of Bender & Koschier 2017,
/// eq. 12):
/// (A kappa)_i = V_i sum_j (a_i - a_j) . grad W_ij + a_i . gb_i,  V_i = m / rho0_i,
/// e_i = source_i - c (A kappa)_i,  c = dt (divergence-free, mode 0) or dt^2 (density, mode 1),
/// kappa_i <- max(kappa_i - 1/2 e_i alpha_i / c, 0),
/// residual_i = max(-e_i, 0), counted always in the constant-density solver and in the
/// divergence-free one where particle i has at least `neighbour_threshold` fluid + boundary
/// neighbours (|x_ij|^2 < h^2 in f32, as the GPU's lists: cpu::neighbours; with `p.h` within
/// h_ij of a fluid particle and (h_i + h) / 2 of a boundary particle, in f64), else 0.
/// Reads p.x, p.bx (for the neighbour count only), p.mass, p.rho0; `accel` is a_i from
/// dfsph_pressure_accel with the same `kappa` (m/s^2), `boundary_grad` gb_i (1/m),
/// `alpha_source` (alpha_i in m^2, source_i) as the GPU's alpha_source.
pub fn dfsph_jacobi(
    p: &Particles,
    step: &SolverStep,
    accel: &[DVec3],
    boundary_grad: &[DVec3],
    alpha_source: &[(f64, f64)],
    kappa: &[f64],
    kernel: &Kernel,
) -> JacobiUpdate {
    let counted: Vec<bool> = match step.solver {
        Solver::Density => vec![true; p.x.len()],
        Solver::Divergence if p.h.is_empty() => {
            let f32s = |x: &[DVec3]| x.iter().map(|x| x.as_vec3().to_array()).collect::<Vec<_>>();
            let (x, bx, h) = (f32s(p.x), f32s(p.bx), kernel.h as f32);
            let fluid = brute_force(&x, &x, h, true, [0.0; 3]);
            let boundary = brute_force(&x, &bx, h, false, [0.0; 3]);
            fluid
                .iter()
                .zip(&boundary)
                .map(|(f, b)| f.len() + b.len() >= step.neighbour_threshold as usize)
                .collect()
        }
        // per-particle radii: the lists' reach, h_ij towards a fluid particle and the wall
        // kernel's radius towards a boundary particle
        Solver::Divergence => (0..p.x.len())
            .map(|i| {
                let within = |d: DVec3, reach: f64| d.length_squared() < reach * reach;
                let fluid = (0..p.x.len())
                    .filter(|&j| j != i && within(p.x[i] - p.x[j], p.pair(kernel, i, j).h))
                    .count();
                let wall = p.wall(kernel, i).h;
                let boundary = p.bx.iter().filter(|b| within(p.x[i] - **b, wall)).count();
                fluid + boundary >= step.neighbour_threshold as usize
            })
            .collect(),
    };
    let c = step.scale();
    let (kappa, residual) = (0..p.x.len())
        .map(|i| {
            let (alpha, source) = alpha_source[i];
            let e = source - c * p.divergence(kernel, accel, i, boundary_grad[i]);
            let k = (kappa[i] - 0.5 * e * alpha / c).max(0.0);
            (k, if counted[i] { (-e).max(0.0) } else { 0.0 })
        })
        .unzip();
    JacobiUpdate { kappa, residual }
}

/// CPU twin of shaders/dfsph_apply.wgsl: v_i + dt a_i with the pressure acceleration of the
/// final kappa (dfsph_pressure_accel). The pass also copies kappa (pos_kappa.w) into the
/// solver's state unchanged, so that buffer equals `kappa` afterwards. Reads p.x, p.v (m/s),
/// p.mass, p.rho0; `dt` in s, `kappa` in m^2/s^2, `boundary_grad` gb_i (1/m). Returns the new
/// velocities (m/s).
pub fn dfsph_apply(
    p: &Particles,
    dt: f64,
    kappa: &[f64],
    boundary_grad: &[DVec3],
    kernel: &Kernel,
) -> Vec<DVec3> {
    dfsph_pressure_accel(p, kappa, boundary_grad, kernel)
        .iter()
        .zip(p.v)
        .map(|(a, v)| *v + dt * *a)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::lattice;

    /// R = 1 cm, h = 4R, rho0 = 1000: the particle mass that puts a lattice of spacing 2R at
    /// rest density.
    const R: f64 = 0.01;
    const RHO0: f64 = 1000.0;

    fn kernel() -> Kernel {
        Kernel::new(4.0 * R, 3)
    }

    fn mass() -> f64 {
        RHO0 * (2.0 * R).powi(3) / kernel().lattice_sum(3, 2.0 * R)
    }

    fn particles<'a>(
        x: &'a [DVec3],
        v: &'a [DVec3],
        bx: &'a [DVec3],
        bvol: &'a [f64],
    ) -> Particles<'a> {
        Particles {
            x,
            v,
            bx,
            bvol,
            bv: &[],
            mass: mass(),
            rho0: RHO0,
            h: &[],
            rate: &[],
            dim: 3,
        }
    }

    /// Uniform in [-1, 1) (xorshift64).
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn random_vec(state: &mut u64, scale: f64) -> DVec3 {
        scale * DVec3::new(uniform(state), uniform(state), uniform(state))
    }

    fn step(solver: Solver, dt: f64) -> SolverStep {
        SolverStep {
            solver,
            dt,
            neighbour_threshold: 20,
            warm_start: 0.8,
            warm_start_cap: 2.5e-4,
        }
    }

    /// The pair terms are antisymmetric: for two particles (any kappas) the accelerations are
    /// equal and opposite and push them apart; for a random cloud they sum to zero (momentum),
    /// both to 1e-12 of the accelerations' size.
    #[test]
    fn pressure_accelerations_conserve_momentum() {
        let x = [
            DVec3::new(0.001, 0.002, -0.003),
            DVec3::new(0.013, -0.003, 0.004),
        ];
        let v = [DVec3::ZERO; 2];
        let p = particles(&x, &v, &[], &[]);
        let a = dfsph_pressure_accel(&p, &[3.0, 0.5], &[DVec3::ZERO; 2], &kernel());
        assert!(a[0].length() > 0.0);
        assert!((a[0] + a[1]).length() <= 1e-12 * a[0].length(), "{a:?}");
        assert!(a[0].dot(x[0] - x[1]) > 0.0, "repulsive: {a:?}");

        let mut s = 0x5eed;
        let x: Vec<DVec3> = (0..40).map(|_| random_vec(&mut s, 3.0 * R)).collect();
        let v = vec![DVec3::ZERO; x.len()];
        let kappa: Vec<f64> = (0..x.len())
            .map(|_| 10.0 * (uniform(&mut s) + 1.0))
            .collect();
        let p = particles(&x, &v, &[], &[]);
        let a = dfsph_pressure_accel(&p, &kappa, &vec![DVec3::ZERO; x.len()], &kernel());
        let total: DVec3 = a.iter().sum();
        let size: f64 = a.iter().map(|a| a.length()).sum();
        assert!(total.length() <= 1e-12 * size, "sum {total}, size {size}");
    }

    /// A particle without fluid neighbours (the other one is beyond h) gets exactly the
    /// boundary term, and that only where |kappa| > 1e-5: zero for kappa 0 and 5e-6,
    /// -kappa gb for +-2e-5.
    #[test]
    fn lone_particle_gets_only_the_counted_boundary_term() {
        let x = [DVec3::ZERO, DVec3::new(4.0 * R, 0.0, 0.0)];
        let v = [DVec3::ZERO; 2];
        let p = particles(&x, &v, &[], &[]);
        let gb = [DVec3::new(1.0, -2.0, 3.0), DVec3::ZERO];
        for (k, want) in [(0.0, 0.0), (5e-6, 0.0), (2e-5, 2e-5), (-2e-5, -2e-5)] {
            let a = dfsph_pressure_accel(&p, &[k, 0.0], &gb, &kernel());
            assert_eq!(a[0], -want * gb[0], "kappa {k}");
            assert_eq!(a[1], DVec3::ZERO, "kappa {k}");
        }
    }

    /// A block of 6^3 particles compressed to 0.97 of the rest spacing, at rest, density
    /// solver: the first update from kappa = 0 is -1/2 source alpha / dt^2 (1e-12) where the
    /// block is compressed and 0 elsewhere, and raises kappa in the compressed interior; over
    /// 40 iterations kappa stays >= 0 and the mean residual falls below 1e-6 of its first value
    /// (to 5e-9 of it: 0.029 -> 1.4e-10).
    #[test]
    fn jacobi_on_a_compressed_lattice() {
        let kr = kernel();
        let x = lattice([6; 3], 0.97 * 2.0 * R, DVec3::ZERO);
        let n = x.len();
        let v = vec![DVec3::ZERO; n];
        let p = particles(&x, &v, &[], &[]);
        let factor = dfsph_factor(&p, &kr);
        let st = step(Solver::Density, 1e-3);
        let rho: Vec<f64> = factor.iter().map(|f| f.rho).collect();
        let gb: Vec<DVec3> = factor.iter().map(|f| f.boundary_grad).collect();
        let start = dfsph_source(&p, &st, &gb, &rho, &vec![0.0; n], &kr);
        assert!(
            start.kappa.iter().all(|&k| k == 0.0),
            "no last kappa, no warm start"
        );
        let alpha_source: Vec<(f64, f64)> = factor
            .iter()
            .zip(&start.source)
            .map(|(f, s)| (f.alpha, *s))
            .collect();
        let compressed = start.source.iter().filter(|&&s| s < 0.0).count();
        assert!(
            compressed >= 64,
            "the 4^3 interior is compressed: {compressed}"
        );

        let mut kappa = start.kappa.clone();
        let mut first_mean = None;
        let mut mean = 0.0;
        for it in 0..40 {
            let accel = dfsph_pressure_accel(&p, &kappa, &gb, &kr);
            let up = dfsph_jacobi(&p, &st, &accel, &gb, &alpha_source, &kappa, &kr);
            assert!(up.kappa.iter().all(|&k| k >= 0.0), "iteration {it}");
            if it == 0 {
                for (i, &(alpha, s)) in alpha_source.iter().enumerate() {
                    let want = (-0.5 * s * alpha / st.scale()).max(0.0);
                    assert!(
                        (up.kappa[i] - want).abs() <= 1e-12 * want,
                        "{i}: {}",
                        up.kappa[i]
                    );
                    assert_eq!(up.residual[i], (-s).max(0.0));
                    if s < 0.0 {
                        assert!(up.kappa[i] > 0.0);
                    }
                }
            }
            mean = up.residual.iter().sum::<f64>() / n as f64;
            first_mean.get_or_insert(mean);
            kappa = up.kappa;
        }
        let first = first_mean.unwrap();
        assert!(
            first > 0.0 && mean < 1e-6 * first,
            "mean residual {first} -> {mean}"
        );
    }

    /// Two particles 1.5 cm apart closing at 2 m/s: the divergence-free solver's first update
    /// from kappa = 0 is 1/2 D alpha / dt (1e-12), the density solver's with the same source
    /// 1/dt of it; the divergence-free residual (D) counts only with enough fluid + boundary
    /// neighbours (threshold 3: two wall particles within h of particle 0 make three, particle
    /// 1 has one), the density solver's always.
    #[test]
    fn jacobi_modes_scale_and_count() {
        let kr = kernel();
        let x = [DVec3::ZERO, DVec3::new(1.5 * R, 0.0, 0.0)];
        let v = [DVec3::X, -DVec3::X];
        // 3.2 R from particle 0, 4.3 R from particle 1
        let near = [
            DVec3::new(-2.0 * R, 2.5 * R, 0.0),
            DVec3::new(-2.0 * R, -2.5 * R, 0.0),
        ];
        let far = near.map(|b| 3.0 * b);
        let bvol = [1e-6; 2];
        let dt = 2e-3;
        let zero = [DVec3::ZERO; 2];
        // (the update, D per particle) from kappa = 0 (so a = 0) with the source -D
        let update = |bx: &[DVec3], solver: Solver| {
            let p = particles(&x, &v, bx, &bvol);
            let f = dfsph_factor(&p, &kr);
            let alpha_source: Vec<(f64, f64)> =
                f.iter().map(|f| (f.alpha, -f.divergence)).collect();
            let st = SolverStep {
                neighbour_threshold: 3,
                ..step(solver, dt)
            };
            let up = dfsph_jacobi(&p, &st, &zero, &zero, &alpha_source, &[0.0; 2], &kr);
            (up, alpha_source)
        };
        let (div, a_s) = update(&far, Solver::Divergence);
        for (i, &(alpha, source)) in a_s.iter().enumerate() {
            let d = -source;
            assert!(d > 0.0 && alpha > 0.0, "closing: D {d}, alpha {alpha}");
            let want = 0.5 * d * alpha / dt;
            assert!(
                (div.kappa[i] - want).abs() <= 1e-12 * want,
                "{}",
                div.kappa[i]
            );
        }
        assert_eq!(div.residual, vec![0.0; 2], "one neighbour each");
        let (near_div, a_s) = update(&near, Solver::Divergence);
        assert_eq!(near_div.residual, vec![-a_s[0].1, 0.0]);
        let (dens, a_s) = update(&far, Solver::Density);
        for (i, &(_, source)) in a_s.iter().enumerate() {
            assert!((dens.kappa[i] * dt - div.kappa[i]).abs() <= 1e-12 * div.kappa[i]);
            assert_eq!(dens.residual[i], -source);
        }
    }

    /// A 3^3 block at 0.8 of the rest spacing moving uniformly (no fluid divergence) with a
    /// boundary gradient: source = 1 - rho / rho0 - dt v . gb (1e-12); the warm start is
    /// w min(kappa_prev dt^2, cap) / dt^2 where rho* > rho0 (the centre; the cap taken for the
    /// larger kappa_prev) and 0 elsewhere (the corners).
    #[test]
    fn source_and_warm_start() {
        let kr = kernel();
        let x = lattice([3; 3], 0.8 * 2.0 * R, DVec3::ZERO);
        let n = x.len();
        let u = DVec3::new(0.3, -0.2, 0.1);
        let v = vec![u; n];
        let p = particles(&x, &v, &[], &[]);
        let rho: Vec<f64> = dfsph_factor(&p, &kr).iter().map(|f| f.rho).collect();
        let gb = vec![DVec3::new(2.0, 5.0, -1.0); n];
        let st = step(Solver::Density, 1e-3);
        for (kappa_prev, capped) in [(20.0, 20.0 * 1e-3 * 1e-3), (1e3, 2.5e-4)] {
            let start = dfsph_source(&p, &st, &gb, &rho, &vec![kappa_prev; n], &kr);
            let (mut warm, mut cold) = (0, 0);
            for i in 0..n {
                let predicted = rho[i] / RHO0 + st.dt * u.dot(gb[i]);
                assert!((start.source[i] - (1.0 - predicted)).abs() < 1e-12, "{i}");
                if predicted > 1.0 {
                    let want = 0.8 * capped / (st.dt * st.dt);
                    assert!((start.kappa[i] - want).abs() <= 1e-12 * want, "{i}");
                    warm += 1;
                } else {
                    assert_eq!(start.kappa[i], 0.0);
                    cold += 1;
                }
            }
            assert!(warm >= 1 && cold >= 8, "{warm} warm, {cold} cold");
        }
    }

    /// apply changes v by dt a (to rounding, 1e-12 of |v| + dt |a|) with a of the given kappa and
    /// boundary gradient, and by nothing for dt = 0.
    #[test]
    fn apply_adds_dt_times_the_pressure_acceleration() {
        let kr = kernel();
        let mut s = 0xfeed;
        let x: Vec<DVec3> = (0..30).map(|_| random_vec(&mut s, 3.0 * R)).collect();
        let v: Vec<DVec3> = (0..30).map(|_| random_vec(&mut s, 0.5)).collect();
        let kappa: Vec<f64> = (0..30).map(|_| 5.0 * (uniform(&mut s) + 1.0)).collect();
        let gb: Vec<DVec3> = (0..30).map(|_| random_vec(&mut s, 10.0)).collect();
        let p = particles(&x, &v, &[], &[]);
        let a = dfsph_pressure_accel(&p, &kappa, &gb, &kr);
        let dt = 1e-3;
        let out = dfsph_apply(&p, dt, &kappa, &gb, &kr);
        for i in 0..x.len() {
            let err = (out[i] - v[i] - dt * a[i]).length();
            assert!(
                err <= 1e-12 * (v[i].length() + dt * a[i].length()),
                "{i}: {err}"
            );
            assert!(a[i].length() > 0.0);
        }
        assert_eq!(dfsph_apply(&p, 0.0, &kappa, &gb, &kr), v);
    }
}
