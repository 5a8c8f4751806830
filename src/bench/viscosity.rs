//! `smelt bench viscosity`: what the implicit viscosity (Weiler 2018) costs in a viscous 3D
//! dam break: the reference's DamBreakModel block (1 m cube 0.05 m off the left wall and the
//! floor, centred in z) in the speed benchmark's tank at nu = 5 m^2/s, the SPlisHSPlasH
//! anchor's setting, at two sizes. Per size: CG iterations per step, the viscosity stage's GPU
//! ms per step and its share of the step's, ms per CG iteration against ms per constant-density
//! iteration. Writes viscosity.csv and viscosity.md.

use crate::error::Error;
use crate::gpu::GpuContext;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Particle radii (m): about 8k and 30k fluid particles; --quick: one coarse size.
pub const RADII: [f64; 2] = [0.025, 0.016];
pub const QUICK_RADII: [f64; 1] = [0.05];
/// Simulated time (s), full and --quick.
pub const UNTIL: f64 = 0.2;
pub const QUICK_UNTIL: f64 = 0.02;
/// Kinematic viscosity (m^2/s) of the reference anchor's run.
pub const NU: f64 = 5.0;

/// The settings on top of the speed benchmark's scene.
fn overrides(radius: f64) -> Vec<String> {
    vec![
        format!("particle_radius={radius}"),
        "fluid.0.shape={type=\"box\",min=[0.05,0.05,0.25],max=[1.05,1.05,1.25]}".into(),
        "viscosity={method=\"weiler2018\"}".into(),
        format!("materials.water.viscosity={}", NU * 1000.0),
    ]
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ViscosityRow {
    pub radius: f64,
    pub particles: u32,
    pub steps: u64,
    pub ms_per_step: f64,
    /// Mean CG iterations per step.
    pub cg_iterations: f64,
    /// GPU ms per step in the viscosity stage (its passes and the CG's), and its share of the
    /// step's GPU ms.
    pub viscosity_ms: f64,
    pub viscosity_share: f64,
    /// GPU ms of one CG iteration's passes (operator, preconditioner, the CG's own).
    pub ms_per_cg_iteration: f64,
    pub pressure_iterations: f64,
    /// GPU ms of the constant-density solve over its iterations (its cost depends on the flow:
    /// 5.3 ms at 8000 particles in the plain dam break, under 1 ms in this one).
    pub ms_per_pressure_iteration: f64,
}

/// The mean of a stats.csv column.
fn column_mean(stats: &Path, name: &str) -> Result<f64, Error> {
    let values = super::csv_series(stats, name)?
        .ok_or_else(|| super::accuracy::saved(stats, format!("no column {name}")))?;
    // the cells that do not parse are left out
    let finite: Vec<f64> = values
        .iter()
        .map(|v| v.1)
        .filter(|v| v.is_finite())
        .collect();
    Ok(finite.iter().sum::<f64>() / finite.len().max(1) as f64)
}

/// Runs the viscous dam break once per radius; the runs go to out/runs/.
pub fn run_sizes(
    ctx: &GpuContext,
    scene_file: &Path,
    radii: &[f64],
    until: f64,
    out: &Path,
) -> Result<Vec<ViscosityRow>, Error> {
    let mut rows = Vec::new();
    for &r in radii {
        let dir = out.join("runs").join(format!("r{r}"));
        let (_, s) = super::run_scene(ctx, scene_file, overrides(r), &dir, Some(until))?;
        let s = s?;
        let steps = s.steps.max(1) as f64;
        let stage = |prefix: &[&str]| -> f64 {
            s.stage_ms
                .iter()
                .filter(|(k, _)| prefix.iter().any(|p| k.starts_with(p)))
                .map(|(_, v)| v)
                .sum::<f64>()
                / steps
        };
        let all: f64 = s.stage_ms.values().sum::<f64>() / steps;
        // the CG's own passes are the shared solver's (linear.cg, linear.dot)
        let viscosity_ms = stage(&["viscosity.", "linear."]);
        let cg_iterations = column_mean(&dir.join("stats.csv"), "viscosity_iterations")?;
        let density_ms = stage(&["dfsph.density"]);
        // one CG iteration's passes: the CG's own, a preconditioning of the it + 1 per step
        // and an operator of the it + 2 (the setup's and the CG start's besides)
        let it = cg_iterations.max(1.0);
        let iteration_ms = (stage(&["linear."])
            + stage(&["viscosity.weiler2018.precondition"]) * it / (it + 1.0)
            + stage(&["viscosity.weiler2018.apply"]) * it / (it + 2.0))
            / it;
        rows.push(ViscosityRow {
            radius: r,
            particles: s.fluid_particles,
            steps: s.steps,
            ms_per_step: s.wall_s * 1e3 / steps,
            cg_iterations,
            viscosity_ms,
            viscosity_share: viscosity_ms / all.max(1e-12),
            ms_per_cg_iteration: iteration_ms,
            pressure_iterations: s.mean_pressure_iterations,
            ms_per_pressure_iteration: density_ms / s.mean_pressure_iterations.max(1.0),
        });
    }
    Ok(rows)
}

/// viscosity.csv and viscosity.md.
pub fn write(out: &Path, rows: &[ViscosityRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    let mut csv = String::from(
        "radius_m,particles,steps,ms_per_step,cg_iterations,viscosity_ms_per_step,\
         viscosity_share,ms_per_cg_iteration,pressure_iterations,ms_per_pressure_iteration\n",
    );
    let mut md = format!(
        "# Implicit viscosity (Weiler 2018) in a viscous dam break\n\nadapter: {adapter}\n\n\
         nu = {NU} m^2/s, the reference DamBreakModel's block; GPU ms per step from the \
         timestamp queries; ms/CG it. counts one iteration's passes, ms/pressure it. the \
         constant-density solve's ms over its iterations.\n\n| R (m) | fluid | steps | ms/step | CG it./step | viscosity ms/step \
         | share of the GPU time | ms/CG it. | pressure it./step | ms/pressure it. |\n\
         |---|---|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        writeln!(
            csv,
            "{},{},{},{:.3},{:.3},{:.3},{:.4},{:.4},{:.3},{:.4}",
            r.radius,
            r.particles,
            r.steps,
            r.ms_per_step,
            r.cg_iterations,
            r.viscosity_ms,
            r.viscosity_share,
            r.ms_per_cg_iteration,
            r.pressure_iterations,
            r.ms_per_pressure_iteration
        )
        .expect("write to a String");
        writeln!(
            md,
            "| {} | {} | {} | {:.1} | {:.2} | {:.2} | {:.0} % | {:.3} | {:.2} | {:.3} |",
            r.radius,
            r.particles,
            r.steps,
            r.ms_per_step,
            r.cg_iterations,
            r.viscosity_ms,
            100.0 * r.viscosity_share,
            r.ms_per_cg_iteration,
            r.pressure_iterations,
            r.ms_per_pressure_iteration
        )
        .expect("write to a String");
    }
    let paths = [out.join("viscosity.csv"), out.join("viscosity.md")];
    crate::output::write_atomic(&paths[0], csv.as_bytes())?;
    crate::output::write_atomic(&paths[1], md.as_bytes())?;
    Ok(paths.to_vec())
}
