//! When a step stops the run, and the next step's length: the checks every scene has (an
//! overflowing neighbour list, a non-finite state or a particle outside the domain; the
//! stages add theirs in `Stage::finish`), and the CFL bound (docs/design.md, "When a run
//! stops").

use super::state;
use super::stats::{GpuStats, StepReport};
use super::step::Simulation;
use crate::error::SimError;

impl Simulation<'_> {
    pub(super) fn unstable(&self, diagnosis: String) -> crate::error::Error {
        SimError::Unstable {
            step: self.step,
            time: self.time,
            diagnosis,
        }
        .into()
    }

    /// What can go wrong in every scene: an overflowing neighbour list, a non-finite state or
    /// a particle outside the domain.
    pub(super) fn diagnose(
        &mut self,
        s: &GpuStats,
        status: [u32; 2],
    ) -> Result<(), crate::error::Error> {
        if status[0] > self.grid.capacity {
            let id = self
                .read_field::<u32>(state::IDS)?
                .get(status[1] as usize)
                .copied();
            return Err(self.unstable(format!(
                "neighbour list overflow: particle {} needs {} list slots (its fluid neighbours rounded \
                 up to 4, plus its boundary neighbours), more than neighbours.capacity = {} \
                 (strong compression: the run went unstable, or raise the capacity)",
                id.unwrap_or(u32::MAX),
                status[0],
                self.grid.capacity
            )));
        }
        if s.bad > 0 {
            return Err(self.unstable(format!(
                "{} particle(s) have non-finite position, velocity or density, or left the domain (first: particle {})",
                s.bad, s.bad_id
            )));
        }
        Ok(())
    }

    /// The next step (s): with flow the CFL bound at the fastest speed plus the speed gravity
    /// adds over this step, within [dt_min, dt_max], the stages' limits and the step
    /// control's `limit` (below dt_min the run stops); without flow dt_max and the stages'
    /// limits.
    pub(super) fn next_dt(
        &self,
        report: &StepReport,
        limit: f64,
    ) -> Result<f64, crate::error::Error> {
        if !self.flow {
            // nothing moves: no CFL bound
            return Ok(self.dt_max.min(self.dt_limit));
        }
        let v = report.v_max + self.gravity * report.dt;
        let dt_cfl =
            crate::scene::cfl_bound(self.cfl_factor, self.params.radius as f64, v.max(1e-9));
        if dt_cfl < self.dt_min {
            return Err(self.unstable(format!(
                "CFL condition violated at time.dt_min = {:.3e} s: speed {:.4e} m/s at particle {} needs dt <= {:.3e} s",
                self.dt_min, report.v_max, report.speed_max_id, dt_cfl
            )));
        }
        Ok(dt_cfl.min(self.dt_max).min(self.dt_limit).min(limit))
    }
}
