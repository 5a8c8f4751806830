//! A conjugate-gradient solve for a velocity change per particle, as the implicit force stages
//! run it (Weiler 2018 viscosity, Jeske 2023 surface tension): the solve on the driver with its
//! stopping rule's memory (restored for a redone step, kept in checkpoints), its two stats.csv
//! columns, how it ended for the step control, and the diagnosis of a solve that diverged (the
//! particle with the largest residual). A force that joins another's solve (the surface
//! tension the implicit viscosity's: one system, as Jeske et al. 2023 solve them) adds its
//! operator's part as a `JointTerm`.

use super::cg::{CgFields, ConjugateGradient, Measure, Operator};
use super::{Convergence, GpuDecides, Solved};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, GpuContext};
use crate::scene::Check;
use crate::sim::control::SolveEnd;
use crate::sim::encoding::Encoding;
use crate::sim::fields::Fields;
use crate::sim::state;
use crate::sim::stats::{Cell, StepReport};

/// The most CG iterations a scene may ask for.
const MAX_ITERATIONS: u32 = 10_000;

/// A velocity solve's `tolerance` (a fraction of the velocity change, in (0, 1)) and
/// `max_iterations` (1 to 10 000) from the scene's table `category`, checked, as the
/// convergence settings.
pub fn convergence(
    c: &Check,
    category: &str,
    tolerance: f64,
    max_iterations: u32,
) -> Result<Convergence, SceneError> {
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return c.fail(
            format!("{category}.tolerance"),
            format!(
                "must lie between 0 and 1 (a fraction of the velocity change; got {tolerance})"
            ),
        );
    }
    if !(1..=MAX_ITERATIONS).contains(&max_iterations) {
        return c.fail(
            format!("{category}.max_iterations"),
            format!("must be 1 to {MAX_ITERATIONS} (got {max_iterations})"),
        );
    }
    Ok(Convergence {
        min_iterations: 1,
        max_iterations,
        tolerance: tolerance as f32,
        dt_power: 0,
    })
}

/// Another implicit force's part of a solve it joins: a pass that adds (A_term - I) p to
/// the owner's A p (bound to the owner's CG vectors). Its b and A's diagonal it leaves in
/// fields of its own, which the owner's right-hand side and preconditioner read.
pub struct JointTerm {
    pub label: &'static str,
    pub apply: (wgpu::ComputePipeline, wgpu::BindGroup),
    pub n: u32,
}

/// The owner's operator with the terms that join it; the owner's preconditioner.
pub struct Joint<'a> {
    pub own: &'a dyn Operator,
    pub terms: &'a [JointTerm],
}

impl Operator for Joint<'_> {
    fn encode_apply(&self, e: &mut Encoding) {
        self.own.encode_apply(e);
        for t in self.terms {
            e.dispatch(t.label, &t.apply.0, &t.apply.1, t.n);
        }
    }

    fn encode_precondition(&self, e: &mut Encoding) {
        self.own.encode_precondition(e);
    }
}

/// The tighter of two solves' settings, for one that solves both.
pub fn tighter(a: Convergence, b: Convergence) -> Convergence {
    Convergence {
        min_iterations: a.min_iterations.max(b.min_iterations),
        max_iterations: a.max_iterations.max(b.max_iterations),
        tolerance: a.tolerance.min(b.tolerance),
        dt_power: a.dt_power,
    }
}

pub struct VelocitySolve {
    cg: ConjugateGradient,
    stop: GpuDecides,
    /// The rule's memory at the start of the attempt (a redone step starts from it).
    stop_at_start: GpuDecides,
    solved: Solved,
    conv: Convergence,
    r: wgpu::Buffer,
    ids: wgpu::Buffer,
    n: u32,
    /// A diverged solve's particle with the largest residual: (id, |r| in m/s).
    worst: Option<(u32, f32)>,
    /// The solve's name in messages ("viscosity", "surface tension").
    what: &'static str,
    /// Its stats.csv columns: iterations, residual.
    columns: [&'static str; 2],
}

impl VelocitySolve {
    /// The solve of `names` (x: the velocity change, its warm start), converged at
    /// |r| <= tolerance |x|.
    pub fn new(
        ctx: &GpuContext,
        fields: &Fields,
        names: &CgFields,
        conv: Convergence,
        what: &'static str,
        columns: [&'static str; 2],
    ) -> VelocitySolve {
        VelocitySolve {
            cg: ConjugateGradient::new(ctx, fields, names, &conv, Measure::Solution),
            stop: GpuDecides { last: 1 },
            stop_at_start: GpuDecides { last: 1 },
            solved: Solved::default(),
            conv,
            r: fields.buffer(names.r).clone(),
            ids: fields.buffer(state::IDS).clone(),
            n: fields.field(names.x).entries as u32,
            worst: None,
            what,
            columns,
        }
    }

    /// Solves with the owner's operator; finds the worst particle where it diverged.
    pub fn solve(&mut self, e: &mut Encoding, op: &dyn Operator) -> Result<(), GpuError> {
        self.stop_at_start = self.stop;
        self.solved = self.cg.solve(e, op, &mut self.stop)?;
        self.worst = None;
        if self.diverged() {
            self.find_worst(e)?;
        }
        Ok(())
    }

    /// The solve ran away: its residual is not finite.
    fn diverged(&self) -> bool {
        !self.solved.control.residual.is_finite()
    }

    /// The particle with the largest residual (for the diagnosis).
    fn find_worst(&mut self, e: &mut Encoding) -> Result<(), GpuError> {
        let n = self.n as u64;
        let bytes = e.read(&[(&self.r, n * 16), (&self.ids, n * 4)])?;
        let r: Vec<[f32; 4]> = buffers::cast_vec(&bytes[0]);
        let ids: Vec<u32> = buffers::cast_vec(&bytes[1]);
        let size = |v: &[f32; 4]| {
            let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if s.is_nan() {
                f32::INFINITY
            } else {
                s
            }
        };
        self.worst = r
            .iter()
            .zip(&ids)
            .map(|(v, &id)| (id, size(v)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        Ok(())
    }

    /// Its stats.csv columns, and the diagnosis of a solve that diverged.
    pub fn finish(&self, r: &mut StepReport) -> Result<(), String> {
        let c = self.solved.control;
        let values = [
            Cell::Int(c.iterations as u64),
            Cell::Real(c.residual as f64),
        ];
        r.columns.extend(self.columns.iter().copied().zip(values));
        if self.diverged() {
            let (id, size) = self.worst.unwrap_or((0, f32::NAN));
            return Err(format!(
                "{} solve diverged: residual {:.3e} of the velocity change after {} \
                 conjugate-gradient iterations (tolerance {:.1e}), largest at particle {id} \
                 ({size:.3e} m/s): the system lost its definiteness, e.g. from particles that \
                 overlap; lower time.dt_max",
                self.what, c.residual, c.iterations, self.conv.tolerance
            ));
        }
        Ok(())
    }

    /// How the solve ended, for the step control.
    pub fn end(&self) -> SolveEnd {
        SolveEnd {
            iterations: self.solved.control.iterations,
            max_iterations: self.conv.max_iterations,
            converged: self.solved.control.residual <= self.conv.tolerance,
        }
    }

    /// The step is redone: the stopping rule as the attempt found it.
    pub fn redo(&mut self) {
        self.stop = self.stop_at_start;
    }

    pub fn save(&self) -> serde_json::Value {
        serde_json::to_value(self.stop).expect("the rule serialises")
    }

    pub fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        self.stop = serde_json::from_value(state.clone()).map_err(|e| e.to_string())?;
        Ok(())
    }
}
