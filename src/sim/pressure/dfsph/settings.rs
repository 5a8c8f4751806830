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
    /// 2.5e-4) it starts from, in [0, 1]. Default 0.8 (the reference library takes 0.5; see
    /// the README, Choices). From 0.95 up a column at rest no longer settles (measured: it
    /// keeps sloshing and its pressure is up to 20 % low).
    pub warm_start: f64,
    /// Before the first step: this many constant-density solves (at a tenth of the
    /// tolerance, up to max(1000, max_iterations) iterations) applied to the positions alone,
    /// without gravity, leaving the velocities as set and frozen particles in place, so that the fluid starts at rest density where its
    /// sampling left it compressed (next to walls: up to 1.5 % in a 2D corner). Without it the
    /// first steps turn that compression into velocity, a kick growing as 1 / dt. Default 3;
    /// 0 starts from the sampled positions.
    pub initial_relaxation: u32,
    /// gamma: the Akinci boundary volumes count gamma times in the fluid's density and in the
    /// pressure force between fluid and walls (not in heat conduction or storage). 1 is Akinci
    /// 2012 as in the reference library; there a wall holds the fluid with the touching
    /// particle's own pressure once, so the particles touching a wall carry up to 50 % more
    /// pressure than their depth gives, and the rows behind them ring. With gamma = 6 and the
    /// layer further back (`offset` default: where a resting lattice has rest density), the
    /// wall's density gradient at the resting distance is twice a fluid row's, as if the
    /// wall mirrored the particle's pressure, while the force stays the gradient of the density
    /// estimate: those particles carry about 1-14 % instead (README, Validation). The cost: a
    /// stiffer wall, more pressure iterations in violent flow (3D dam break at 8000 particles,
    /// first 0.5 s: 6.4 instead of 5.0 per step). In (0, 20]; with [heat] only 1 (the heat
    /// stage's wall conduction and free-surface detection assume the layer at 1.2 R).
    /// Default 1.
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
