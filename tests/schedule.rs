//! The schedule's extension point: a method added through the registry alone. A toy
//! non-pressure force (a constant acceleration) is a Method and a Stage here, its shader a
//! text, and one line puts its Registration into a copy of the registry; nothing else of smelt
//! changes for it.

mod common;

use common::case::Case;
use smelt::error::{GpuError, SceneError};
use smelt::gpu::{buffers, shaders};
use smelt::scene::{self, Setup};
use smelt::sim::encoding::Encoding;
use smelt::sim::schedule::{Build, Method, Registration, Schedule, Slot, Stage, REGISTRY};
use smelt::sim::{state, Simulation};

/// The toy's acceleration (m/s^2).
const A: [f32; 4] = [0.8, -0.3, 0.0, 0.0];

/// a_i += A, in the `Forces` slot.
const SHADER: &str = "//! include params
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> toy: vec4<f32>;
@group(0) @binding(2) var<storage, read_write> accel: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    accel[i] = vec4<f32>(accel[i].xyz + toy.xyz, 0.0);
}
";

const NAME: &str = "toy.constant_acceleration";

const TOY: Registration = Registration {
    category: None,
    plan,
};

fn plan(_setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    Ok(Some(Box::new(ConstantAcceleration)))
}

#[derive(Debug)]
struct ConstantAcceleration;

impl Method for ConstantAcceleration {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Forces]
    }

    fn describe(&self) -> String {
        format!("a constant acceleration {A:?} m/s^2")
    }

    fn shaders(&self) -> &'static [&'static str] {
        &[]
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let source = shaders::expand_includes(SHADER, "toy");
        let pipeline = shaders::pipeline_from(b.ctx, "toy", &source, "main");
        let uniform = buffers::uniform(b.ctx, "toy.acceleration", &A);
        let bind_group = buffers::bind(
            b.ctx,
            &pipeline,
            "toy",
            &[
                (0, b.params),
                (1, &uniform),
                (2, b.fields.buffer(state::ACCEL)),
            ],
        );
        Box::new(ToyStage {
            pipeline,
            bind_group,
            n: b.fields.field(state::POS).entries as u32,
            _uniform: uniform,
        })
    }
}

struct ToyStage {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for ToyStage {
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        e.dispatch("toy", &self.pipeline, &self.bind_group, self.n);
        Ok(())
    }
}

/// A free block without gravity but with the toy force moves exactly as the same block under
/// gravity A without it (v* = v + dt (g + a) either way): bitwise the same positions and
/// velocities over 20 steps, and it moved by about A t^2 / 2.
#[test]
fn a_method_added_through_the_registry_runs_in_its_slot() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.01, 0.02)
        .domain(&[-0.5, -0.5], &[0.5, 0.5])
        .fluid_box(&[-0.1, -0.1], &[0.1, 0.1])
        .table("time", "dt_max = 1e-3")
        .file("toy-force");
    let toy = scene::load(&file, &["gravity=[0.0, 0.0]".into()]).unwrap();
    let gravity = format!("gravity=[{}, {}]", A[0], A[1]);
    let falling = scene::load(&file, &[gravity]).unwrap();
    // the registry with the toy after the viscosity methods: the one line a method adds
    let mut registry = REGISTRY.to_vec();
    registry.insert(2, TOY);
    let schedule = Schedule::from_registry(&toy, &registry).unwrap();
    assert!(schedule.method(NAME).is_some());
    assert!(falling.schedule.method(NAME).is_none());
    let mut a = Simulation::with_schedule(&ctx, &toy, &schedule).unwrap();
    let mut b = Simulation::new(&ctx, &falling).unwrap();
    a.prepare().unwrap();
    b.prepare().unwrap();
    let start = a.read_frame(false).unwrap();
    for step in 0..20 {
        let (ra, rb) = (a.step().unwrap(), b.step().unwrap());
        assert_eq!(ra.dt, rb.dt, "step {step}");
        let (fa, fb) = (a.read_frame(false).unwrap(), b.read_frame(false).unwrap());
        assert_eq!(fa.pos, fb.pos, "positions after step {step}");
        assert_eq!(
            fa.values("velocity"),
            fb.values("velocity"),
            "velocities after step {step}"
        );
    }
    let end = a.read_frame(false).unwrap();
    let t = a.time;
    let mean_dx = end
        .pos
        .iter()
        .zip(&start.pos)
        .map(|(e, s)| (e[0] - s[0]) as f64)
        .sum::<f64>()
        / end.pos.len() as f64;
    let want = 0.5 * A[0] as f64 * t * t;
    assert!(
        (mean_dx / want - 1.0).abs() < 0.1,
        "moved {mean_dx} m along x, A t^2 / 2 = {want} m"
    );
}
