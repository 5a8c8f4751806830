//! CPU twin of the solver driver (src/sim/linear/mod.rs `solve`) with the mean-residual check
//! (shaders/linear_converge.wgsl): a matrix-free solve whose iterations are a closure,
//! recorded in the chunks the same stopping rule asks for, each iteration after convergence
//! doing nothing, as on the GPU.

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

/// A solve: `iterate` runs one iteration and returns each particle's residual; it is called
/// only while the check has not set `done`. Chunks as `stop` asks, at most `max` iterations.
pub fn solve(
    stop: &mut dyn Stopping,
    conv: &Convergence,
    dt: f32,
    mut iterate: impl FnMut() -> Vec<f32>,
) -> Solved {
    let max = conv.max_iterations;
    let mut control = SolverControl::default();
    let mut chunk = stop.first_chunk(max).clamp(1, max);
    let mut recorded = 0;
    loop {
        for _ in 0..chunk {
            if control.done == 0 {
                let residuals = iterate();
                converge(&mut control, conv, &residuals, dt);
            }
        }
        recorded += chunk;
        match stop.next(&control, recorded, chunk, max) {
            Some(more) if recorded < max => chunk = more.clamp(1, max - recorded),
            _ => return Solved { control, recorded },
        }
    }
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
}
