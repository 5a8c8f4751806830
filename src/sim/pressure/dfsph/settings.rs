//! `[pressure]`: the DFSPH settings, with their checks.

use crate::error::SceneError;
use crate::scene::Check;
use serde::{Deserialize, Serialize};

/// DFSPH (Bender & Koschier 2017) settings. Errors are averages over the fluid, in percent.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Pressure {
    /// Constant-density solver: stop below this average density error (% of rho0). Default 0.05.
    pub density_error_percent: f64,
    /// Divergence-free solver: stop below this average error of dt D rho / Dt (% of rho0). Default 0.1.
    pub divergence_error_percent: f64,
    /// Constant-density solver: at least this many iterations. Default 2.
    pub min_iterations: u32,
    /// Constant-density solver: at most this many iterations. Default 100.
    pub max_iterations: u32,
    /// Run the divergence-free solver. Default true.
    pub divergence_solver: bool,
    /// Divergence-free solver: at most this many iterations (at least 1 runs). Default 100.
    pub divergence_max_iterations: u32,
    /// Constant-density solver: the fraction of the last step's pressure (kappa dt^2, capped at
    /// 2.5e-4) it starts from, in [0, 1]. Default 0.8 (the reference library takes 0.5;
    /// docs/design.md, Choices, has the measurements; from 0.95 up a column at rest no longer
    /// settles).
    pub warm_start: f64,
    /// Before the first step: this many constant-density solves (a tenth of the tolerance, up
    /// to max(1000, max_iterations) iterations) applied to the positions alone, the velocities
    /// kept, so that the fluid starts at rest density where its sampling left it compressed.
    /// Default 3; 0 starts from the sampled positions.
    pub initial_relaxation: u32,
    /// gamma: the Akinci boundary volumes count gamma times in the fluid's density and in the
    /// pressure force between fluid and walls (not in heat conduction or storage). 1 is Akinci
    /// 2012 as in the reference library; 6, with the layer further back, makes walls hold the
    /// fluid as if they mirrored its pressure (docs/design.md, Choices: wall pressures and the
    /// cost). In (0, 20]; with [heat] only 1. Default 1.
    pub boundary_volume_scale: f64,
}

impl Default for Pressure {
    fn default() -> Self {
        Pressure {
            density_error_percent: 0.05,
            divergence_error_percent: 0.1,
            min_iterations: 2,
            max_iterations: 100,
            divergence_solver: true,
            divergence_max_iterations: 100,
            warm_start: 0.8,
            initial_relaxation: 3,
            boundary_volume_scale: 1.0,
        }
    }
}

impl Pressure {
    /// Errors name the key (`pressure.max_iterations`) and what is wrong.
    pub fn check(&self, c: &Check) -> Result<(), SceneError> {
        c.positive("pressure.density_error_percent", self.density_error_percent)?;
        c.positive(
            "pressure.divergence_error_percent",
            self.divergence_error_percent,
        )?;
        if self.max_iterations == 0 {
            return c.fail("pressure.max_iterations", "must be at least 1");
        }
        if self.min_iterations > self.max_iterations {
            return c.fail(
                "pressure.min_iterations",
                format!(
                    "must not exceed pressure.max_iterations = {} (got {})",
                    self.max_iterations, self.min_iterations
                ),
            );
        }
        if self.divergence_max_iterations == 0 {
            return c.fail("pressure.divergence_max_iterations", "must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.warm_start) {
            return c.fail(
                "pressure.warm_start",
                format!("must be a fraction in [0, 1] (got {})", self.warm_start),
            );
        }
        Ok(())
    }
}
