//! Moving boundary bodies (`[[boundary]] motion`): a prescribed rigid motion, each particle
//! placed at the end of every step from where it started, x(t) = c(t) + R(w t) (x(0) - c(0)),
//! by the closed form of scene::RigidMotion (R and c(t) in f64 on the host, per body), wrapped
//! into the domain along its periodic axes, with its velocity v + w x (x - c(t)). The
//! boundary grid sorts the new positions at the start of the next step (sim::grid). The velocity
//! enters the pressure solves' divergence (dfsph_factor.wgsl, shared/dfsph_divergence.wgsl) and
//! the implicit viscosity's walls (viscosity_weiler2018.wgsl); the Akinci volumes stay those of
//! the body alone (akinci2012.rs). Built only for a scene with a moving body.
//! Shader: boundary_rigid_motion.wgsl; closed form: src/scene/motion.rs.

use super::akinci2012::{POS, POS_IN, VEL};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, shaders, GpuContext};
use crate::scene::{RigidMotion, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::params::vec4;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

const NAME: &str = "boundary.motion";
/// Per boundary particle, in grid order: its position at t = 0 (m), w = its motion group.
pub const REST: &str = "boundary.rest";
/// Per moving body: its transform at the end of the step (`Transform`).
pub const TRANSFORMS: &str = "boundary.transforms";

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    Ok(setup.moving_boundary().then(|| {
        Box::new(RigidMotions {
            motions: setup.boundary_motions.clone(),
        }) as Box<dyn Method>
    }))
}

/// Keep in sync with `RigidTransform` in shaders/boundary_rigid_motion.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Transform {
    /// The columns of R(w t).
    rotation: [[f32; 4]; 3],
    /// c(0) and c(t) (m).
    center0: [f32; 4],
    center: [f32; 4],
    /// v (m/s) and w (rad/s).
    velocity: [f32; 4],
    angular: [f32; 4],
}

impl Transform {
    fn at(m: &RigidMotion, t: f64) -> Transform {
        let r = m.rotation(t);
        Transform {
            rotation: [
                vec4(r.x_axis, 0.0),
                vec4(r.y_axis, 0.0),
                vec4(r.z_axis, 0.0),
            ],
            center0: vec4(m.center, 0.0),
            center: vec4(m.center_at(t), 0.0),
            velocity: vec4(m.velocity, 0.0),
            angular: vec4(m.angular_velocity, 0.0),
        }
    }
}

#[derive(Debug)]
pub struct RigidMotions {
    motions: Vec<RigidMotion>,
}

impl Method for RigidMotions {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Advect]
    }

    fn describe(&self) -> String {
        let bodies: Vec<String> = self
            .motions
            .iter()
            .map(|m| {
                format!(
                    "{} (v = {:?} m/s, w = {:?} rad/s about {:?} m)",
                    m.body,
                    m.velocity.to_array(),
                    m.angular_velocity.to_array(),
                    m.center.to_array()
                )
            })
            .collect();
        format!("moving boundary bodies: {}", bodies.join(", "))
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let nb = setup.boundary_positions.len() as u64;
        vec![
            Field::new(NAME, REST, Per::Boundary, nb, 16).sorted(),
            Field::new(NAME, TRANSFORMS, Per::Other, self.motions.len() as u64, 112),
        ]
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["boundary_rigid_motion"]
    }

    /// Where each particle starts, and how fast it moves there.
    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        let (rest, vel): (Vec<[f32; 4]>, Vec<[f32; 4]>) = setup
            .boundary_positions
            .iter()
            .zip(&setup.boundary_group)
            .map(|(&x, &g)| {
                let v = match g {
                    0 => glam::DVec3::ZERO,
                    g => self.motions[g as usize - 1].velocity_of(x, 0.0),
                };
                (vec4(x, g as f32), vec4(v, 0.0))
            })
            .unzip();
        ctx.queue
            .write_buffer(fields.buffer(REST), 0, bytemuck::cast_slice(&rest));
        ctx.queue
            .write_buffer(fields.buffer(VEL), 0, bytemuck::cast_slice(&vel));
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let pipeline = shaders::pipeline(b.ctx, "boundary_rigid_motion", "main");
        let f = |name: &str| b.fields.buffer(name);
        let bind_group = buffers::bind(
            b.ctx,
            &pipeline,
            "boundary.motion",
            &[
                (0, b.params),
                (1, f(TRANSFORMS)),
                (2, f(REST)),
                (3, f(POS_IN)),
                (4, f(POS)),
                (5, f(VEL)),
            ],
        );
        Box::new(RigidMotionStage {
            motions: self.motions.clone(),
            pipeline,
            bind_group,
            transforms: f(TRANSFORMS).clone(),
            n: b.fields.field(POS).entries as u32,
        })
    }
}

pub struct RigidMotionStage {
    motions: Vec<RigidMotion>,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    transforms: wgpu::Buffer,
    n: u32,
}

impl Stage for RigidMotionStage {
    /// Places every moving body where it is at the end of the step (nothing to do where time
    /// does not advance: the initial relaxation).
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        if e.dt == 0.0 {
            return Ok(());
        }
        let t = e.time + e.dt;
        let transforms: Vec<Transform> = self.motions.iter().map(|m| Transform::at(m, t)).collect();
        // applies before the submission that holds the pass (nothing recorded earlier reads it)
        e.ctx
            .queue
            .write_buffer(&self.transforms, 0, bytemuck::cast_slice(&transforms));
        e.dispatch("boundary.motion", &self.pipeline, &self.bind_group, self.n);
        Ok(())
    }
}
