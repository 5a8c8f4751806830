//! When a solve reads its control block back and when it stops. Both rules keep what the last
//! solve needed, so that the next one (the next step's) records about that many iterations
//! before its first read; that memory goes into checkpoints (`serde`), so that a resumed run
//! records the same chunks as an uninterrupted one.

use super::SolverControl;

/// A stopping rule of the solve driver (super::solve).
pub trait Stopping {
    /// Iterations to record before the first read, of at most `max`.
    fn first_chunk(&self, max: u32) -> u32;
    /// After `recorded` iterations, the last `chunk` of them since the previous read, with
    /// `control` read back: None to stop, else how many more to record.
    fn next(&mut self, control: &SolverControl, recorded: u32, chunk: u32, max: u32)
        -> Option<u32>;
}

/// The GPU's check decides (`done` in the control block, set at convergence or at the
/// iteration limit; iterations after it return at once). The first chunk is the last solve's
/// iteration count, then half of what is recorded so far at a time.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GpuDecides {
    /// Iterations the last solve took.
    pub last: u32,
}

impl Stopping for GpuDecides {
    fn first_chunk(&self, max: u32) -> u32 {
        self.last.clamp(1, max)
    }

    fn next(
        &mut self,
        control: &SolverControl,
        recorded: u32,
        _chunk: u32,
        max: u32,
    ) -> Option<u32> {
        if control.done != 0 || recorded >= max {
            self.last = control.iterations.max(1);
            return None;
        }
        Some(recorded / 2)
    }
}

/// The host decides from the residuals (the largest change of the chunk's last iteration, and
/// of the one before it): stop once the last is within `tolerance`, or at the iteration limit.
/// Jacobi contracts about geometrically, so the ratio of the two estimates the iterations
/// still to go; chunks are at most `check_every` long.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contraction {
    pub tolerance: f64,
    pub check_every: u32,
    /// Iterations to record first in the next solve: what this one needed, as estimated.
    pub first: u32,
}

impl Contraction {
    pub fn new(tolerance: f64, check_every: u32) -> Contraction {
        Contraction {
            tolerance,
            check_every,
            first: check_every,
        }
    }
}

impl Stopping for Contraction {
    fn first_chunk(&self, _max: u32) -> u32 {
        self.first
    }

    fn next(
        &mut self,
        control: &SolverControl,
        recorded: u32,
        chunk: u32,
        max: u32,
    ) -> Option<u32> {
        let (before, last) = (control.previous as f64, control.residual as f64);
        // the change falls by q per iteration
        let q = if chunk >= 2 && before > 0.0 && last < before {
            Some(last / before)
        } else {
            None
        };
        let tol = self.tolerance;
        if last <= tol || recorded >= max {
            // the iteration at which the change passed the tolerance, for the next solve; if
            // the second-to-last was already within it, fewer would have done
            let needed = match q {
                Some(q) if last > 0.0 => recorded as f64 + (tol / last).ln() / q.ln(),
                _ if before <= tol => (chunk / 2) as f64,
                _ => recorded as f64,
            };
            self.first = (needed.ceil() as u32).clamp(2, self.check_every.max(2));
            return None;
        }
        // the iterations still to go, as estimated, at most check_every
        Some(
            match q {
                Some(q) => ((tol / last).ln() / q.ln()).ceil().max(1.0) as u32,
                None => self.check_every,
            }
            .min(self.check_every),
        )
    }
}
