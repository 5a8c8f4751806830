//! Preconditioned conjugate gradients on the solver driver (shaders/linear_cg.wgsl with the
//! dot products of shaders/linear_dot.wgsl), for a symmetric positive definite system whose
//! operator and preconditioner are passes of the method that owns the solve (`Operator`).
//! The unknowns are vec4 per entry (a vector per particle, w taking part like the others).
//! The owner registers the solution `x` (its warm start) and the right-hand side `b`; `fields`
//! adds the solve's own vectors and scalars. Convergence: |r| <= tolerance |b| after
//! min_iterations, in the control block (residual = |r| / |b|), or |r| <= tolerance |x| where
//! the owner measures against the solution (`Measure`). CPU twin: src/cpu/linear.rs `cg`.

use super::{Convergence, Iterations, Solved, Stopping};
use crate::error::GpuError;
use crate::gpu::{buffers, groups, shaders, GpuContext};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::params::Count;
use bytemuck::{Pod, Zeroable};

/// What the residual |r| is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// |b|, once per solve.
    RightHandSide,
    /// |x|, the current solution, each iteration: for a solution much smaller than b (a stiff
    /// system, A >= I), a bound on the solution's relative error (|e| <= |r| there).
    Solution,
}

/// The names of a solve's fields (the owner's `x` and `b`, then the solve's own).
pub struct CgFields {
    pub x: &'static str,
    pub b: &'static str,
    pub r: &'static str,
    pub z: &'static str,
    pub p: &'static str,
    pub ap: &'static str,
    /// The dot products' partial sums, two per entry (up to DOT_PARTIALS entries).
    pub partials: &'static str,
    /// CgScalars (shaders/shared/linear.wgsl).
    pub scalars: &'static str,
    pub control: &'static str,
}

/// Keep in sync with `CgScalars` in shaders/shared/linear.wgsl (a test checks the size).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CgScalars {
    pub rz: f32,
    pub rz_new: f32,
    pub rr: f32,
    pub pap: f32,
    pub bb: f32,
    pub b_norm2: f32,
    pub _pad: [f32; 2],
}

/// The scalar slots the dot products write: (rz_new, rr), pap, (bb, b_norm2): (b . b or x . x,
/// b . b).
const RZ_RR: u32 = 1;
const PAP: u32 = 3;
const BB: u32 = 4;

/// The most partial sums of a dot product (invocations of linear_dot.wgsl `partial`).
const DOT_PARTIALS: u32 = 8192;

/// The partial sums of a dot product over `n` entries: one per entry up to DOT_PARTIALS.
fn partials(n: u32) -> u32 {
    n.clamp(1, DOT_PARTIALS)
}

/// Keep in sync with `DotOut` in shaders/linear_dot.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct DotOut {
    first: u32,
    partials: u32,
    pair: u32,
    _pad: u32,
}

impl CgFields {
    /// The solve's own fields for `n` unknowns (x and b are the owner's).
    pub fn fields(&self, stage: &'static str, per: Per, n: u64) -> Vec<Field> {
        let sums = partials(n as u32) as u64;
        let mut out: Vec<Field> = [self.r, self.z, self.p, self.ap]
            .iter()
            .map(|name| Field::new(stage, name, per, n, 16))
            .collect();
        out.extend([
            Field::new(stage, self.partials, Per::Other, sums, 8),
            Field::new(stage, self.scalars, Per::Other, 1, 32),
            Field::new(stage, self.control, Per::Other, 1, 16),
        ]);
        out
    }
}

/// The method's part of a solve: its passes read and write the solve's fields by name.
pub trait Operator {
    /// ap = A p.
    fn encode_apply(&self, e: &mut Encoding);
    /// z = M^-1 r.
    fn encode_precondition(&self, e: &mut Encoding);
}

/// One dot product pair: its two passes' bind groups.
struct Dot {
    partial: wgpu::BindGroup,
    total: wgpu::BindGroup,
    _out: wgpu::Buffer,
}

pub struct ConjugateGradient {
    start: (wgpu::ComputePipeline, wgpu::BindGroup),
    begin: (wgpu::ComputePipeline, wgpu::BindGroup),
    update: (wgpu::ComputePipeline, wgpu::BindGroup),
    direction: (wgpu::ComputePipeline, wgpu::BindGroup),
    close: (wgpu::ComputePipeline, wgpu::BindGroup),
    partial: wgpu::ComputePipeline,
    total: wgpu::ComputePipeline,
    rz_rr: Dot,
    pap: Dot,
    /// (b . b or x . x, b . b) into the slots (bb, b_norm2).
    norm: Dot,
    measure: Measure,
    x: wgpu::Buffer,
    p: wgpu::Buffer,
    control: wgpu::Buffer,
    convergence: wgpu::Buffer,
    max_iterations: u32,
    n: u32,
    _count: wgpu::Buffer,
}

impl ConjugateGradient {
    pub fn new(
        ctx: &GpuContext,
        fields: &Fields,
        names: &CgFields,
        conv: &Convergence,
        measure: Measure,
    ) -> Self {
        let f = |name: &str| fields.buffer(name);
        let n = fields.field(names.x).entries as u32;
        let count = buffers::uniform(ctx, "cg.count", &Count::new(n));
        let convergence = buffers::uniform(ctx, "cg.convergence", conv);
        // every binding of linear_cg.wgsl; each entry point's layout holds those it uses
        let all: [(u32, &wgpu::Buffer); 10] = [
            (0, &count),
            (1, &convergence),
            (2, f(names.x)),
            (3, f(names.b)),
            (4, f(names.r)),
            (5, f(names.z)),
            (6, f(names.p)),
            (7, f(names.ap)),
            (8, f(names.scalars)),
            (9, f(names.control)),
        ];
        let pass = |entry: &str, bindings: &[u32]| {
            buffers::entry_pass(ctx, "linear_cg", entry, &all, bindings)
        };
        let start = pass("start", &[0, 3, 4, 7]);
        let begin = pass("begin", &[0, 1, 2, 5, 6, 8, 9]);
        let update = pass("update", &[0, 2, 4, 6, 7, 8, 9]);
        let direction = pass("direction", &[0, 1, 5, 6, 8, 9]);
        let close = pass("close", &[1, 8, 9]);
        let partial = shaders::pipeline(ctx, "linear_dot", "partial");
        let total = shaders::pipeline(ctx, "linear_dot", "total");
        // (u0 . v0, u1 . v1) into the slots from `first`; one product where the pair repeats it
        // and the second slot is not asked for
        let dot = |a: &str, b: &str, c: &str, d: &str, first: u32, both: bool| {
            let pair = both || (a, b) != (c, d);
            let out = buffers::uniform(
                ctx,
                "linear_dot.out",
                &DotOut {
                    first,
                    partials: partials(n),
                    pair: pair as u32,
                    _pad: 0,
                },
            );
            let partial_bg = buffers::bind(
                ctx,
                &partial,
                "linear_dot.partial",
                &[
                    (0, &count),
                    (1, &out),
                    (2, f(a)),
                    (3, f(b)),
                    (4, f(c)),
                    (5, f(d)),
                    (6, f(names.partials)),
                    (8, f(names.control)),
                ],
            );
            let total_bg = buffers::bind(
                ctx,
                &total,
                "linear_dot.total",
                &[
                    (1, &out),
                    (6, f(names.partials)),
                    (7, f(names.scalars)),
                    (8, f(names.control)),
                ],
            );
            Dot {
                partial: partial_bg,
                total: total_bg,
                _out: out,
            }
        };
        let rz_rr = dot(names.r, names.z, names.r, names.r, RZ_RR, false);
        let pap = dot(names.p, names.ap, names.p, names.ap, PAP, false);
        let against = match measure {
            Measure::RightHandSide => names.b,
            Measure::Solution => names.x,
        };
        let norm = dot(against, against, names.b, names.b, BB, true);
        ConjugateGradient {
            start,
            begin,
            update,
            direction,
            close,
            partial,
            total,
            rz_rr,
            pap,
            norm,
            measure,
            x: f(names.x).clone(),
            p: f(names.p).clone(),
            control: f(names.control).clone(),
            convergence,
            max_iterations: conv.max_iterations,
            n,
            _count: count,
        }
    }

    /// Replaces the convergence settings.
    pub fn set_convergence(&mut self, ctx: &GpuContext, conv: &Convergence) {
        ctx.queue
            .write_buffer(&self.convergence, 0, bytemuck::bytes_of(conv));
        self.max_iterations = conv.max_iterations;
    }

    fn run(e: &mut Encoding, pass: &(wgpu::ComputePipeline, wgpu::BindGroup), n: u32) {
        e.dispatch("linear.cg", &pass.0, &pass.1, n);
    }

    fn dot(&self, e: &mut Encoding, d: &Dot) {
        let mut pass = e.pass("linear.dot");
        pass.set_pipeline(&self.partial);
        pass.set_bind_group(0, &d.partial, &[]);
        pass.dispatch_workgroups(groups(partials(self.n)), 1, 1);
        pass.set_pipeline(&self.total);
        pass.set_bind_group(0, &d.total, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// Solves from the owner's x (the warm start) for its b: the start's passes, then
    /// iterations on the driver as `stop` asks. x holds the solution after.
    pub fn solve(
        &self,
        e: &mut Encoding,
        op: &dyn Operator,
        stop: &mut dyn Stopping,
    ) -> Result<Solved, GpuError> {
        // the control block is not done yet: the dots of the start compute
        e.encoder().clear_buffer(&self.control, 0, None);
        e.encoder()
            .copy_buffer_to_buffer(&self.x, 0, &self.p, 0, self.n as u64 * 16);
        op.encode_apply(e);
        Self::run(e, &self.start, self.n);
        op.encode_precondition(e);
        self.dot(e, &self.rz_rr);
        self.dot(e, &self.norm);
        Self::run(e, &self.begin, self.n);
        super::solve(e, &CgIterations { cg: self, op }, stop)
    }
}

struct CgIterations<'a> {
    cg: &'a ConjugateGradient,
    op: &'a dyn Operator,
}

impl Iterations for CgIterations<'_> {
    /// The operator's and the preconditioner's passes run after convergence too (the CG's own
    /// passes return at once then, so x stays).
    fn encode(&self, e: &mut Encoding, _done: u32, count: u32) {
        let cg = self.cg;
        for _ in 0..count {
            self.op.encode_apply(e);
            cg.dot(e, &cg.pap);
            ConjugateGradient::run(e, &cg.update, cg.n);
            self.op.encode_precondition(e);
            cg.dot(e, &cg.rz_rr);
            if cg.measure == Measure::Solution {
                cg.dot(e, &cg.norm);
            }
            ConjugateGradient::run(e, &cg.direction, cg.n);
            ConjugateGradient::run(e, &cg.close, 1);
        }
    }

    fn control(&self) -> &wgpu::Buffer {
        &self.cg.control
    }

    fn max_iterations(&self) -> u32 {
        self.cg.max_iterations
    }
}
