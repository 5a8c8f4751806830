//! Step control by the solvers (`[time] control`, docs/design.md "Step control"). A step
//! whose constant-density, divergence-free or implicit viscosity solve ends at its iteration
//! limit above its tolerance is redone from its start at a smaller dt. Between steps dt grows by at most a
//! factor, and only after steps whose solves took well under their iteration limit; that
//! also ramps it up from dt_initial at the start. It never shrinks but by a retry: shrinking
//! it to save iterations, as SPlisHSPlasH's cflMethod 2 does above 10, measured worse on the
//! hydrostatic columns (docs/design.md, "Step control").
//!
//! Redoing a step needs no copy of the particles: up to the end of `DensitySolve` the positions
//! are those of the step's start (so are the neighbour lists), and the sort left every sorted
//! field's start-of-step value in its scratch copy (sim::grid), so a retry copies those back
//! and runs the slots from `Factor` on again (sim::step).

use crate::scene::TimeStep;

/// How one solve of a step's attempt ended, for the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveEnd {
    pub iterations: u32,
    pub max_iterations: u32,
    /// Ended within its tolerance.
    pub converged: bool,
}

/// The controller's settings. It keeps no state: the longest next step follows from the
/// step just taken, and the next step's dt is what checkpoints carry.
#[derive(Clone, Debug, PartialEq)]
pub struct StepControl {
    enabled: bool,
    retry_factor: f64,
    max_retries: u32,
    growth: f64,
    grow_below: f64,
    dt_min: f64,
}

impl StepControl {
    /// The controller of a run (with flow only).
    pub fn new(t: &TimeStep, flow: bool) -> StepControl {
        StepControl {
            enabled: t.control && flow,
            retry_factor: t.retry_factor,
            max_retries: t.max_retries,
            growth: t.growth,
            grow_below: t.grow_below,
            dt_min: t.dt_min,
        }
    }

    /// The dt at which to redo an attempt of `dt` (s) whose solves ended as `ends`, after
    /// `retries` redone attempts: None when every solve converged, no retry is left, or dt is
    /// already dt_min.
    pub fn retry(&self, dt: f64, ends: &[SolveEnd], retries: u32) -> Option<f64> {
        if !self.enabled || retries >= self.max_retries || ends.iter().all(|e| e.converged) {
            return None;
        }
        let smaller = (dt * self.retry_factor).max(self.dt_min);
        (smaller < dt).then_some(smaller)
    }

    /// The longest next step (s) after a step of `dt` (s) that stands, its solves ended as
    /// `ends` after `retries` redone attempts: `growth` times as long if the step was not
    /// redone and every solve converged within `grow_below` of its iteration limit, else as
    /// long; no limit without control.
    pub fn next_limit(&self, dt: f64, ends: &[SolveEnd], retries: u32) -> f64 {
        if !self.enabled {
            return f64::INFINITY;
        }
        let light = ends.iter().all(|e| {
            e.converged && e.iterations as f64 <= self.grow_below * e.max_iterations as f64
        });
        if retries == 0 && light {
            dt * self.growth
        } else {
            dt
        }
    }
}

/// What the step control did over a run (resumed parts included): run.json and the end-of-run
/// line report it, checkpoints carry it.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepCounts {
    /// Attempts redone at a smaller dt.
    pub retries: u64,
    /// Steps redone at least once.
    pub retried_steps: u64,
    /// Steps that stand with a solve above its tolerance (no retry left, dt at dt_min, or no
    /// step control).
    pub unconverged_steps: u64,
}

impl StepCounts {
    pub fn add(&mut self, retries: u32, converged: bool) {
        self.retries += retries as u64;
        self.retried_steps += (retries > 0) as u64;
        self.unconverged_steps += (!converged) as u64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(iterations: u32, converged: bool) -> SolveEnd {
        SolveEnd {
            iterations,
            max_iterations: 100,
            converged,
        }
    }

    fn control() -> StepControl {
        StepControl::new(&TimeStep::default(), true)
    }

    #[test]
    fn an_unconverged_solve_is_redone_at_a_smaller_step_until_the_retries_or_dt_min_run_out() {
        let c = control();
        let failed = [end(3, true), end(100, false)];
        assert_eq!(c.retry(4e-3, &failed, 0), Some(2e-3));
        assert_eq!(c.retry(4e-3, &[end(100, true)], 0), None);
        assert_eq!(c.retry(4e-3, &failed, 3), None);
        assert_eq!(c.retry(1.5e-5, &failed, 0), Some(1e-5));
        assert_eq!(c.retry(1e-5, &failed, 0), None);
    }

    #[test]
    fn the_step_grows_only_after_light_solves_of_a_step_that_was_not_redone() {
        let c = control();
        let next = c.next_limit(1e-3, &[end(1, true), end(50, true)], 0);
        assert!((next - 1.1e-3).abs() < 1e-15);
        assert_eq!(c.next_limit(1e-3, &[end(1, true), end(51, true)], 0), 1e-3);
        assert_eq!(c.next_limit(5e-4, &[end(2, true)], 1), 5e-4);
        // a step that stands above tolerance (no retry left) does not let dt grow, even where
        // its iterations are within grow_below
        let all = StepControl::new(
            &TimeStep {
                grow_below: 1.0,
                ..Default::default()
            },
            true,
        );
        assert_eq!(all.next_limit(1e-3, &[end(100, false)], 0), 1e-3);
    }

    #[test]
    fn without_control_or_flow_there_is_no_limit_and_no_retry() {
        let off = TimeStep {
            control: false,
            ..Default::default()
        };
        for c in [
            StepControl::new(&off, true),
            StepControl::new(&TimeStep::default(), false),
        ] {
            assert_eq!(c.retry(4e-3, &[end(100, false)], 0), None);
            assert_eq!(c.next_limit(1e-3, &[end(1, true)], 0), f64::INFINITY);
        }
    }
}
