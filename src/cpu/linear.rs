//! CPU twin of the solver driver (src/sim/linear/mod.rs `solve`): a matrix-free solve whose
//! iterations are a closure, recorded in the chunks the same stopping rule asks for, each
//! iteration after convergence doing nothing, as on the GPU; with the mean-residual check
//! (shaders/linear_converge.wgsl) or as preconditioned conjugate gradients
//! (src/sim/linear/cg.rs), in f64.

use crate::sim::linear::cg::Measure;
use crate::sim::linear::{Convergence, Solved, SolverControl, Stopping};

/// The check after one iteration: residual = mean of the particles' residuals times dt^p;
/// counts the iteration; done at convergence (after min_iterations) or at max_iterations.
/// Keep in step with shaders/linear_converge.wgsl (f32, as there).
pub fn converge(control: &mut SolverControl, conv: &Convergence, residuals: &[f32], dt: f32) {
    if control.done != 0 {
        return;
    }
    let mut err = residuals.iter().sum::<f32>() / residuals.len() as f32;
    if conv.dt_power == 1 {
        err *= dt;
    }
    let it = control.iterations + 1;
    let converged = it >= conv.min_iterations && err <= conv.tolerance;
    control.iterations = it;
    control.residual = err;
    control.done = (converged || it >= conv.max_iterations) as u32;
}

/// The driver: `iterate` runs one iteration with its check on the control block; it is called
/// only while `done` is not set. Chunks as `stop` asks, at most `max` iterations.
pub fn drive(
    stop: &mut dyn Stopping,
    max: u32,
    mut control: SolverControl,
    mut iterate: impl FnMut(&mut SolverControl),
) -> Solved {
    let mut chunk = stop.first_chunk(max).clamp(1, max);
    let mut recorded = 0;
    loop {
        for _ in 0..chunk {
            if control.done == 0 {
                iterate(&mut control);
            }
        }
        recorded += chunk;
        match stop.next(&control, recorded, chunk, max) {
            Some(more) if recorded < max => chunk = more.clamp(1, max - recorded),
            _ => return Solved { control, recorded },
        }
    }
}

/// A solve whose iterations return each particle's residual, with the mean-residual check.
pub fn solve(
    stop: &mut dyn Stopping,
    conv: &Convergence,
    dt: f32,
    mut iterate: impl FnMut() -> Vec<f32>,
) -> Solved {
    let start = SolverControl::default();
    drive(stop, conv.max_iterations, start, |control| {
        let residuals = iterate();
        converge(control, conv, &residuals, dt);
    })
}

fn dot(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(u, v)| u[0] * v[0] + u[1] * v[1] + u[2] * v[2] + u[3] * v[3])
        .sum()
}

/// Preconditioned conjugate gradients (shaders/linear_cg.wgsl) for A x = b from `x` (the warm
/// start; the solution after), `apply` giving A p and `precondition` M^-1 r. Converged at
/// |r| <= tolerance |b| (or |x| but at least 1e-3 |b|, as `measure` says) after
/// min_iterations; a start within the tolerance takes no iteration; b = 0 gives x = 0 at once.
pub fn cg(
    stop: &mut dyn Stopping,
    conv: &Convergence,
    measure: Measure,
    apply: impl Fn(&[[f64; 4]]) -> Vec<[f64; 4]>,
    precondition: impl Fn(&[[f64; 4]]) -> Vec<[f64; 4]>,
    b: &[[f64; 4]],
    x: &mut [[f64; 4]],
) -> Solved {
    let ax = apply(x);
    let mut r: Vec<[f64; 4]> = b
        .iter()
        .zip(&ax)
        .map(|(b, a)| std::array::from_fn(|k| b[k] - a[k]))
        .collect();
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let b_norm2 = dot(b, b);
    // against the solution, never against less than 1e-3 |b| (linear_cg.wgsl)
    let norm = |x: &[[f64; 4]]| match measure {
        Measure::RightHandSide => b_norm2.max(1e-30),
        Measure::Solution => dot(x, x).max(1e-6 * b_norm2).max(1e-30),
    };
    if b_norm2 == 0.0 {
        // b = 0: x = 0, whatever the warm start
        x.iter_mut().for_each(|v| *v = [0.0; 4]);
        let done = SolverControl {
            done: 1,
            ..Default::default()
        };
        return Solved {
            control: done,
            recorded: 0,
        };
    }
    let residual = (dot(&r, &r) / norm(x)).sqrt();
    let start = SolverControl {
        done: (residual <= conv.tolerance as f64) as u32,
        residual: residual as f32,
        previous: residual as f32,
        ..Default::default()
    };
    drive(stop, conv.max_iterations, start, |control| {
        let ap = apply(&p);
        let pap = dot(&p, &ap);
        let alpha = if pap != 0.0 { rz / pap } else { 0.0 };
        for i in 0..x.len() {
            for k in 0..4 {
                x[i][k] += alpha * p[i][k];
                r[i][k] -= alpha * ap[i][k];
            }
        }
        z = precondition(&r);
        let rz_new = dot(&r, &z);
        let residual = (dot(&r, &r) / norm(x)).sqrt();
        let it = control.iterations + 1;
        let converged = it >= conv.min_iterations && residual <= conv.tolerance as f64;
        let ends = converged || it >= conv.max_iterations;
        if !ends {
            let beta = rz_new / rz;
            for (p, z) in p.iter_mut().zip(&z) {
                *p = std::array::from_fn(|k| z[k] + beta * p[k]);
            }
        }
        rz = rz_new;
        control.previous = control.residual;
        control.iterations = it;
        control.residual = residual as f32;
        control.done = ends as u32;
    })
}

/// `cg` over one 3-vector per entry (the velocity solves' unknowns).
pub fn cg_vectors(
    stop: &mut dyn Stopping,
    conv: &Convergence,
    measure: Measure,
    apply: impl Fn(&[glam::DVec3]) -> Vec<glam::DVec3>,
    precondition: impl Fn(&[glam::DVec3]) -> Vec<glam::DVec3>,
    b: &[glam::DVec3],
    x: &mut [glam::DVec3],
) -> Solved {
    let four =
        |u: &[glam::DVec3]| -> Vec<[f64; 4]> { u.iter().map(|u| [u.x, u.y, u.z, 0.0]).collect() };
    let three = |u: &[[f64; 4]]| -> Vec<glam::DVec3> {
        u.iter()
            .map(|u| glam::DVec3::new(u[0], u[1], u[2]))
            .collect()
    };
    let mut x4 = four(x);
    let solved = cg(
        stop,
        conv,
        measure,
        |p| four(&apply(&three(p))),
        |r| four(&precondition(&three(r))),
        &four(b),
        &mut x4,
    );
    x.copy_from_slice(&three(&x4));
    solved
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::linear::GpuDecides;

    /// A residual that halves per iteration: the solve stops at the first iteration within the
    /// tolerance, whatever the chunks, and a rule that remembers asks for that many next time.
    #[test]
    fn stops_at_the_first_converged_iteration() {
        let conv = Convergence {
            min_iterations: 2,
            max_iterations: 100,
            tolerance: 1e-3,
            dt_power: 0,
        };
        for first in [1, 3, 50] {
            let mut stop = GpuDecides { last: first };
            let mut r = 1.0f32;
            let solved = solve(&mut stop, &conv, 0.01, || {
                r *= 0.5;
                vec![r; 4]
            });
            // 2^-10 < 1e-3 < 2^-9
            assert_eq!(solved.control.iterations, 10, "first chunk {first}");
            assert!(solved.recorded >= 10 && solved.control.done == 1);
            assert_eq!(stop.last, 10);
        }
        // the iteration limit ends an unconverged solve, with its last residual
        let mut stop = GpuDecides { last: 1 };
        let limited = Convergence {
            max_iterations: 5,
            ..conv
        };
        let solved = solve(&mut stop, &limited, 0.01, || vec![1.0; 4]);
        assert_eq!(
            (solved.control.iterations, solved.control.residual),
            (5, 1.0)
        );
        // the divergence-free solver's residual is scaled by dt
        let mut control = SolverControl::default();
        let scaled = Convergence {
            dt_power: 1,
            ..conv
        };
        converge(&mut control, &scaled, &[2.0, 4.0], 0.5);
        assert_eq!(control.residual, 1.5);
    }

    /// CG on a diagonal system with k distinct entries converges in k iterations (exact
    /// arithmetic; here within the tolerance), and with the exact (Jacobi) preconditioner in
    /// one.
    #[test]
    fn cg_takes_as_many_iterations_as_distinct_eigenvalues() {
        let diagonal: Vec<f64> = (0..40).map(|i| 1.0 + (i % 5) as f64).collect();
        let apply = |x: &[[f64; 4]]| -> Vec<[f64; 4]> {
            x.iter()
                .zip(&diagonal)
                .map(|(v, d)| v.map(|c| c * d))
                .collect()
        };
        let b: Vec<[f64; 4]> = (0..40).map(|i| [1.0, i as f64, -2.0, 0.0]).collect();
        let conv = Convergence {
            min_iterations: 0,
            max_iterations: 100,
            tolerance: 1e-6,
            dt_power: 0,
        };
        let mut x = vec![[0.0; 4]; 40];
        let plain = cg(
            &mut GpuDecides { last: 1 },
            &conv,
            Measure::RightHandSide,
            apply,
            |r| r.to_vec(),
            &b,
            &mut x,
        );
        assert_eq!(plain.control.iterations, 5);
        for ((x, b), d) in x.iter().zip(&b).zip(&diagonal) {
            for k in 0..4 {
                assert!((x[k] * d - b[k]).abs() < 1e-9 * (1.0 + b[k].abs()));
            }
        }
        let mut x = vec![[0.0; 4]; 40];
        let jacobi = |r: &[[f64; 4]]| -> Vec<[f64; 4]> {
            r.iter()
                .zip(&diagonal)
                .map(|(v, d)| v.map(|c| c / d))
                .collect()
        };
        let exact = cg(
            &mut GpuDecides { last: 1 },
            &conv,
            Measure::RightHandSide,
            apply,
            jacobi,
            &b,
            &mut x,
        );
        assert_eq!(exact.control.iterations, 1);
        // the solution as the start: no iteration
        let again = cg(
            &mut GpuDecides { last: 1 },
            &conv,
            Measure::RightHandSide,
            apply,
            jacobi,
            &b,
            &mut x,
        );
        assert_eq!((again.control.iterations, again.control.done), (0, 1));
    }
}
