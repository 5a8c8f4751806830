//! The conjugate gradients of the solver driver (src/sim/linear/cg.rs) on the GPU against
//! their CPU twin (src/cpu/linear.rs `cg`), with an operator and a preconditioner of the
//! test's own: a chain Laplacian with a shift, (A x)_i = (2 + s) x_i - x_(i-1) - x_(i+1), on
//! one vec4 per unknown, and its Jacobi preconditioner.

mod common;

use smelt::cpu;
use smelt::gpu::buffers::{self, Readback};
use smelt::gpu::{shaders, timing::StageTimer, GpuContext};
use smelt::sim::encoding::Encoding;
use smelt::sim::fields::{Field, Fields, Per};
use smelt::sim::linear::cg::{CgFields, ConjugateGradient, Measure, Operator};
use smelt::sim::linear::{Convergence, GpuDecides};
use smelt::sim::params::Count;

const SHIFT: f64 = 0.05;

const SHADER: &str = "//! include params
@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<storage, read> p: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> r: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> z: array<vec4<f32>>;
const SHIFT: f32 = 0.05;

@compute @workgroup_size(WG_SIZE)
fn apply(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= count.n) {
        return;
    }
    var y = (2.0 + SHIFT) * p[i];
    if (i > 0u) {
        y -= p[i - 1u];
    }
    if (i + 1u < count.n) {
        y -= p[i + 1u];
    }
    ap[i] = y;
}

@compute @workgroup_size(WG_SIZE)
fn precondition(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < count.n) {
        z[i] = r[i] / (2.0 + SHIFT);
    }
}
";

const NAMES: CgFields = CgFields {
    x: "test.x",
    b: "test.b",
    r: "test.r",
    z: "test.z",
    p: "test.p",
    ap: "test.ap",
    partials: "test.partials",
    scalars: "test.scalars",
    control: "test.control",
};

struct Chain {
    apply: (wgpu::ComputePipeline, wgpu::BindGroup),
    precondition: (wgpu::ComputePipeline, wgpu::BindGroup),
    n: u32,
    _count: wgpu::Buffer,
}

impl Chain {
    fn new(ctx: &GpuContext, fields: &Fields, n: u32) -> Chain {
        let source = shaders::expand_includes(SHADER, "chain");
        let count = buffers::uniform(ctx, "chain.count", &Count::new(n));
        let f = |name: &str| fields.buffer(name);
        let apply = shaders::pipeline_from(ctx, "chain", &source, "apply");
        let apply_bg = buffers::bind(
            ctx,
            &apply,
            "chain.apply",
            &[(0, &count), (1, f(NAMES.p)), (2, f(NAMES.ap))],
        );
        let precondition = shaders::pipeline_from(ctx, "chain", &source, "precondition");
        let precondition_bg = buffers::bind(
            ctx,
            &precondition,
            "chain.precondition",
            &[(0, &count), (3, f(NAMES.r)), (4, f(NAMES.z))],
        );
        Chain {
            apply: (apply, apply_bg),
            precondition: (precondition, precondition_bg),
            n,
            _count: count,
        }
    }
}

impl Operator for Chain {
    fn encode_apply(&self, e: &mut Encoding) {
        e.dispatch("chain.apply", &self.apply.0, &self.apply.1, self.n);
    }

    fn encode_precondition(&self, e: &mut Encoding) {
        e.dispatch(
            "chain.precondition",
            &self.precondition.0,
            &self.precondition.1,
            self.n,
        );
    }
}

fn chain_apply(x: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let n = x.len();
    (0..n)
        .map(|i| {
            std::array::from_fn(|k| {
                let mut y = (2.0 + SHIFT) * x[i][k];
                if i > 0 {
                    y -= x[i - 1][k];
                }
                if i + 1 < n {
                    y -= x[i + 1][k];
                }
                y
            })
        })
        .collect()
}

/// A random right-hand side, from a zero start and from a warm start, the residual measured
/// against b and against the solution: the GPU's iteration count within 2 of the CPU twin's,
/// its solution within 1e-4 of the twin's, and its true residual |b - A x| / |b| (or / |x|, in
/// f64) within twice the tolerance; then b = 0 from a warm start gives x = 0 at once.
#[test]
fn conjugate_gradients_match_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    // more entries than the dot products' partial sums (8192): each sums a strided share
    let n = 20000u32;
    let mut fields = vec![
        Field::new("test", NAMES.x, Per::Other, n as u64, 16),
        Field::new("test", NAMES.b, Per::Other, n as u64, 16),
    ];
    fields.extend(NAMES.fields("test", Per::Other, n as u64));
    let fields = Fields::allocate(&ctx, &fields);
    let mut seed = 0x2545F4914F6CDD1Du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let b: Vec<[f64; 4]> = (0..n).map(|_| [next(), next(), next(), 0.0]).collect();
    let b32: Vec<[f32; 4]> = b.iter().map(|v| v.map(|c| c as f32)).collect();
    ctx.queue
        .write_buffer(fields.buffer(NAMES.b), 0, bytemuck::cast_slice(&b32));
    let conv = Convergence {
        min_iterations: 1,
        max_iterations: 500,
        tolerance: 1e-5,
        dt_power: 0,
    };
    let chain = Chain::new(&ctx, &fields, n);
    let mut timer = StageTimer::disabled(&ctx);
    let mut readback = Readback::new();
    for measure in [Measure::RightHandSide, Measure::Solution] {
        let cg = ConjugateGradient::new(&ctx, &fields, &NAMES, &conv, measure);
        let mut x_cpu = vec![[0.0f64; 4]; n as usize];
        let mut gpu_stop = GpuDecides { last: 8 };
        let mut cpu_stop = GpuDecides { last: 8 };
        for start in ["zero", "warm"] {
            if start == "warm" {
                // half of the solution: the warm start of a solve
                for x in &mut x_cpu {
                    *x = x.map(|c| 0.5 * c);
                }
            }
            let x32: Vec<[f32; 4]> = x_cpu.iter().map(|v| v.map(|c| c as f32)).collect();
            ctx.queue
                .write_buffer(fields.buffer(NAMES.x), 0, bytemuck::cast_slice(&x32));
            let mut e = Encoding::new(&ctx, &mut timer, &mut readback, 0.0);
            let gpu = cg.solve(&mut e, &chain, &mut gpu_stop).unwrap();
            e.submit();
            let cpu = cpu::linear::cg(
                &mut cpu_stop,
                &conv,
                measure,
                chain_apply,
                |r| r.iter().map(|v| v.map(|c| c / (2.0 + SHIFT))).collect(),
                &b,
                &mut x_cpu,
            );
            let x_gpu: Vec<[f32; 4]> = {
                let enc = ctx.device.create_command_encoder(&Default::default());
                let bytes = readback
                    .read(&ctx, enc, &[(fields.buffer(NAMES.x), n as u64 * 16)])
                    .unwrap();
                buffers::cast_vec(&bytes[0])
            };
            let x_gpu: Vec<[f64; 4]> = x_gpu.iter().map(|v| v.map(|c| c as f64)).collect();
            let (gi, ci) = (gpu.control.iterations, cpu.control.iterations);
            eprintln!(
            "{measure:?}, {start} start: GPU {gi} iterations, residual {:.3e}; CPU {ci}, {:.3e}",
            gpu.control.residual, cpu.control.residual
        );
            assert!(ci > 10, "{start}: {ci} iterations test little");
            assert!(
                gi.abs_diff(ci) <= 2,
                "{start}: {gi} against {ci} iterations"
            );
            let norm = |v: &[[f64; 4]]| v.iter().flatten().map(|c| c * c).sum::<f64>().sqrt();
            let diff: Vec<[f64; 4]> = x_gpu
                .iter()
                .zip(&x_cpu)
                .map(|(g, c)| std::array::from_fn(|k| g[k] - c[k]))
                .collect();
            let e_x = norm(&diff) / norm(&x_cpu);
            let ax = chain_apply(&x_gpu);
            let r: Vec<[f64; 4]> = b
                .iter()
                .zip(&ax)
                .map(|(b, a)| std::array::from_fn(|k| b[k] - a[k]))
                .collect();
            let against = match measure {
                Measure::RightHandSide => norm(&b),
                Measure::Solution => norm(&x_gpu),
            };
            let true_residual = norm(&r) / against;
            assert!(e_x < 1e-4, "{start}: x {e_x:.2e} off the CPU's");
            assert!(
                true_residual < 2.0 * conv.tolerance as f64,
                "{measure:?}, {start}: |b - A x| / |b| or |x| = {true_residual:.2e}"
            );
        }
        // b = 0 from the last solution as the warm start: x = 0 at once, converged
        let zero = vec![[0.0f32; 4]; n as usize];
        ctx.queue
            .write_buffer(fields.buffer(NAMES.b), 0, bytemuck::cast_slice(&zero));
        let mut e = Encoding::new(&ctx, &mut timer, &mut readback, 0.0);
        let gpu = cg.solve(&mut e, &chain, &mut gpu_stop).unwrap();
        e.submit();
        let enc = ctx.device.create_command_encoder(&Default::default());
        let bytes = readback
            .read(&ctx, enc, &[(fields.buffer(NAMES.x), n as u64 * 16)])
            .unwrap();
        let x: Vec<[f32; 4]> = buffers::cast_vec(&bytes[0]);
        assert!(
            x.iter().flatten().all(|&c| c == 0.0),
            "{measure:?}: b = 0 left x"
        );
        assert_eq!(
            (
                gpu.control.done,
                gpu.control.iterations,
                gpu.control.residual
            ),
            (1, 0, 0.0),
            "{measure:?}"
        );
        ctx.queue
            .write_buffer(fields.buffer(NAMES.b), 0, bytemuck::cast_slice(&b32));
    }
}
