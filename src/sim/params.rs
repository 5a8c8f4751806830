//! Host mirrors of the WGSL structs in shaders/shared/params.wgsl.

use bytemuck::{Pod, Zeroable};

/// Keep in sync with `SimParams` in shaders/shared/params.wgsl (a test checks the size).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SimParams {
    pub n_fluid: u32,
    pub n_boundary: u32,
    pub dim: u32,
    pub nbr_cap: u32,
    pub grid_min: [f32; 4],
    pub grid_dims: [u32; 4],
    /// Bit a: axis a is periodic.
    pub periodic: u32,
    pub h: f32,
    pub radius: f32,
    pub rest_density: f32,
    pub mass: f32,
    pub volume: f32,
    pub dt: f32,
    pub dt_prev: f32,
    /// gamma of pressure.boundary_volume_scale: the Akinci volumes' weight in density and
    /// pressure force.
    pub boundary_volume_scale: f32,
    /// 1 where a boundary body moves (`[[boundary]] motion`): the passes read the boundary's
    /// velocities (akinci2012::VEL); 0: the boundary is at rest.
    pub moving_boundary: u32,
    /// rho0(t) / rho0_ref of every fluid particle where the support radius follows the
    /// particle distribution (sim::volume_contraction::distribution); 0: the rest density
    /// follows from each particle's radius (the geometric rule) or is rho0_ref.
    pub rest_scale: f32,
    /// The largest support radius a particle may have (m), the neighbour lists' reach: `h`
    /// without volume contraction.
    pub support_max: f32,
    pub gravity: [f32; 4],
    pub domain_min: [f32; 4],
    pub domain_max: [f32; 4],
    /// xyz: the grid's cell edges (m).
    pub cell: [f32; 4],
    /// xyz: the domain's length along a periodic axis (m), else 0.
    pub period: [f32; 4],
}

/// Keep in sync with `Count` in shaders/shared/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Count {
    pub n: u32,
    pub _pad: [u32; 3],
}

impl Count {
    pub fn new(n: u32) -> Count {
        Count { n, _pad: [0; 3] }
    }
}

pub(crate) fn vec4(v: glam::DVec3, w: f32) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w]
}
