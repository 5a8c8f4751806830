//! The freezing surrogate (the seed, section 3.2): particles with liquid fraction 0 are held
//! still (velocity zero before advection), still part of density and pressure as obstacles and
//! still conducting; they move again once they melt. Built with heat and flow when a material
//! has a melting range. Shader: freeze_hold.wgsl; CPU reference: src/cpu/freeze.rs.

use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, shaders};
use crate::scene::Setup;
use crate::sim::encoding::Encoding;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::{state, thermal::enthalpy};

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

const NAME: &str = "freeze";

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let melts = setup
        .thermal
        .as_ref()
        .is_some_and(|t| t.tables.iter().any(|tb| tb.rows.iter().any(|r| r[3] < 1.0)));
    Ok((melts && setup.scene.flow.enabled).then(|| Box::new(Freeze) as Box<dyn Method>))
}

#[derive(Debug)]
pub struct Freeze;

impl Method for Freeze {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Advect]
    }

    fn describe(&self) -> String {
        "freezing surrogate: particles with liquid fraction 0 are held still".into()
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["freeze_hold"]
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let pipeline = shaders::pipeline(b.ctx, "freeze_hold", "main");
        let bind_group = buffers::bind(
            b.ctx,
            &pipeline,
            "freeze.hold",
            &[
                (0, b.params),
                (1, b.fields.buffer(enthalpy::THERMAL)),
                (2, b.fields.buffer(state::VEL)),
            ],
        );
        Box::new(FreezeStage {
            pipeline,
            bind_group,
            n: b.fields.field(state::POS).entries as u32,
        })
    }
}

pub struct FreezeStage {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    n: u32,
}

impl Stage for FreezeStage {
    /// Zeroes the velocity of every frozen particle.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        e.dispatch("freeze.hold", &self.pipeline, &self.bind_group, self.n);
        Ok(())
    }
}
