//! Volume contraction: a rest density that changes (a time program, or rho0(T) of the
//! material), with constant particle mass, so that the volume a particle stands for changes
//! and its support radius follows (shaders/shared/particles.wgsl: the per-particle radius in
//! pos.w, the pair's kernel of the mean radius).
pub mod distribution;
pub mod geometric;

use crate::error::SceneError;
use crate::scene::{table_at, Check};
use crate::sim::fields::{Field, Per, View, ViewValue};
use crate::sim::state;
use crate::sim::stats::{Cell, StepReport};

/// Per fluid particle: the rest density's rate over the next step, (d rho0_i / dt) / rho0_i
/// (1/s), which the divergence-free solve lets the velocity field have (dfsph_factor).
pub const REST_RATE: &str = "volume_contraction.rest_rate";
/// The output of each particle's support radius h_i (m; frames, probes, pictures, which draw
/// a particle at h_i / 4).
pub const SUPPORT_RADIUS: &str = "support_radius";

/// stats.csv: the largest support radius of the next step (m).
pub const SUPPORT_MAX_COLUMN: &str = "support_radius_max_m";
/// The stage's per-step status: [0] the largest support radius it wrote (f32 bits), [1] the
/// distribution rules' particle past the grid's reach (1 + id; 0: none).
const STATUS: &str = "volume_contraction.status";

/// The status field and its readback.
fn status_field(stage: &'static str) -> Field {
    Field::new(stage, STATUS, Per::Other, 2, 4)
}

/// The largest support radius of a step's status as its stats column.
fn report_support_max(status: &[u32], report: &mut StepReport) -> f64 {
    let largest = f32::from_bits(status[0]) as f64;
    report
        .columns
        .push((SUPPORT_MAX_COLUMN, Cell::Real(largest)));
    largest
}

/// The view of each particle's support radius h_i, pos.w.
fn support_view() -> View {
    View {
        name: SUPPORT_RADIUS,
        value: ViewValue::Scalar {
            field: state::POS,
            words: 4,
            component: 3,
        },
    }
}

/// The program's rate (d rho0 / dt) / rho0 (1/s) over the step after the one that starts at
/// `time` and lasts `dt` (s), taken as long as this one: what the divergence-free solve of
/// that step lets the velocity field have.
fn next_rate(rows: &[[f64; 2]], time: f64, dt: f64) -> f64 {
    let (f0, f1) = (table_at(rows, time + dt), table_at(rows, time + 2.0 * dt));
    (f1 - f0) / (dt * f1)
}

/// The program's rows: times finite, >= 0 and strictly increasing; factors finite and > 0;
/// the factor at t = 0 is 1 (the particles are sampled at the material's density).
fn check_program(c: &Check, key: &str, rows: &[[f64; 2]]) -> Result<(), SceneError> {
    if rows.is_empty() {
        return c.fail(key, "the program has no rows");
    }
    for (k, r) in rows.iter().enumerate() {
        if !(r[0].is_finite() && r[0] >= 0.0) {
            return c.fail(key, format!("row {k}: time {} s must be >= 0", r[0]));
        }
        if k > 0 && r[0] <= rows[k - 1][0] {
            return c.fail(
                key,
                format!(
                    "row {k}: time {} s does not increase on row {} ({} s)",
                    r[0],
                    k - 1,
                    rows[k - 1][0]
                ),
            );
        }
        if !(r[1].is_finite() && r[1] > 0.0) {
            return c.fail(key, format!("row {k}: factor {} must be > 0", r[1]));
        }
    }
    let start = table_at(rows, 0.0);
    if (start - 1.0).abs() > 1e-12 {
        return c.fail(
            key,
            format!(
                "the factor at t = 0 is {start}, not 1: the particles are sampled at the \
                 material's density, so the program starts there"
            ),
        );
    }
    Ok(())
}
