//! Particle state: struct-of-arrays GPU buffers. Fluid arrays are in the order of the last
//! neighbour sort; `ids` maps each slot to the particle's initial index.

use crate::gpu::{buffers, GpuContext};

/// A per-particle array that lives across steps and is permuted by the neighbour sort,
/// with the scratch buffer the sort scatters into (which then holds the previous order).
pub struct Persistent {
    pub name: &'static str,
    pub main: wgpu::Buffer,
    pub sorted: wgpu::Buffer,
    /// Bytes per particle: 16 (vec4) or 4 (u32 / f32).
    pub stride: u64,
}

impl Persistent {
    pub fn new(ctx: &GpuContext, name: &'static str, bytes: &[u8], stride: u64) -> Persistent {
        let n = bytes.len() as u64;
        let main = buffers::storage(ctx, name, bytes);
        let sorted = buffers::storage_zeroed(ctx, &format!("{name} (sorted)"), n);
        Persistent {
            name,
            main,
            sorted,
            stride,
        }
    }
}

/// Fluid particles.
pub struct FluidState {
    pub n: u32,
    /// xyz position (m), w unused.
    pub pos: Persistent,
    /// xyz velocity (m/s), w unused.
    pub vel: Persistent,
    /// Initial index of the particle in each slot.
    pub ids: Persistent,
    /// Constant-density solver unknown kappa = p / rho^2 (rho0 units, m^2/s^2), warm start.
    pub kappa: Persistent,
    /// Divergence-free solver unknown, warm start.
    pub kappa_v: Persistent,
    /// Density (kg/m^3) at the start of the step.
    pub rho: wgpu::Buffer,
    /// vec2 per particle: the DFSPH factor alpha_i and the source term of the running solver
    /// (one load in each Jacobi pass).
    pub alpha_source: wgpu::Buffer,
    /// Scratch acceleration (pressure acceleration inside solvers, non-pressure forces between).
    pub accel: wgpu::Buffer,
    /// xyz: the Akinci boundary gradient sum sum_b V_b grad W_ib of this step (dfsph_factor);
    /// boundaries are static within a step, so the solver passes read it instead of looping
    /// over the boundary neighbours. w unused.
    pub boundary_grad: wgpu::Buffer,
    /// With heat: the thermal arrays (sorted with the rest).
    pub thermal: Option<ThermalState>,
}

/// Per fluid particle, with heat (src/sim/thermal/enthalpy.rs).
pub struct ThermalState {
    /// Specific enthalpy h (J/kg, 0 at 293.15 K).
    pub enthalpy: Persistent,
    /// (T in K, lambda in W/(m K), liquid fraction, tag) from h, at the end of a step.
    pub state: Persistent,
    /// Per particle: bit 0 set for a particle of a prescribed-temperature (held) body, the bits
    /// above its material (an index into the enthalpy tables).
    pub tag: Persistent,
}

/// The tag of a particle (ThermalState::tag).
pub fn thermal_tag(material: u32, held: bool) -> u32 {
    (material << 1) | held as u32
}

/// The tag of a conducting wall's particle (shared/thermal.wgsl): bit 0 set, its material (an
/// index into the enthalpy tables) above; held and insulated walls have tag 0.
pub fn wall_tag(material: u32) -> u32 {
    (material << 1) | 1
}

impl ThermalState {
    pub fn new(ctx: &GpuContext, enthalpy: &[f32], tag: &[u32]) -> ThermalState {
        let n = enthalpy.len() as u64;
        ThermalState {
            enthalpy: Persistent::new(ctx, "fluid.enthalpy", bytemuck::cast_slice(enthalpy), 4),
            state: Persistent::new(ctx, "fluid.thermal", &vec![0u8; (n * 16) as usize], 16),
            tag: Persistent::new(ctx, "fluid.thermal_tag", bytemuck::cast_slice(tag), 4),
        }
    }

    /// Bytes per particle: enthalpy, state and tag with their sort copies.
    pub const BYTES_PER_PARTICLE: u64 = 2 * (4 + 16 + 4);
}

impl FluidState {
    pub fn new(
        ctx: &GpuContext,
        pos: &[[f32; 4]],
        vel: &[[f32; 4]],
        ids: &[u32],
        kappa: &[f32],
        kappa_v: &[f32],
        thermal: Option<ThermalState>,
    ) -> FluidState {
        let n = pos.len() as u32;
        let scalar = |name: &str| buffers::storage_zeroed(ctx, name, n as u64 * 4);
        FluidState {
            n,
            pos: Persistent::new(ctx, "fluid.pos", bytemuck::cast_slice(pos), 16),
            vel: Persistent::new(ctx, "fluid.vel", bytemuck::cast_slice(vel), 16),
            ids: Persistent::new(ctx, "fluid.ids", bytemuck::cast_slice(ids), 4),
            kappa: Persistent::new(ctx, "fluid.kappa", bytemuck::cast_slice(kappa), 4),
            kappa_v: Persistent::new(ctx, "fluid.kappa_v", bytemuck::cast_slice(kappa_v), 4),
            rho: scalar("fluid.rho"),
            alpha_source: buffers::storage_zeroed(ctx, "fluid.alpha_source", n as u64 * 8),
            accel: buffers::storage_zeroed(ctx, "fluid.accel", n as u64 * 16),
            boundary_grad: buffers::storage_zeroed(ctx, "fluid.boundary_grad", n as u64 * 16),
            thermal,
        }
    }

    /// The arrays the neighbour sort permutes.
    pub fn persistent(&self) -> Vec<&Persistent> {
        let mut all = vec![&self.pos, &self.vel, &self.ids, &self.kappa, &self.kappa_v];
        if let Some(t) = &self.thermal {
            all.extend([&t.enthalpy, &t.state, &t.tag]);
        }
        all
    }

    /// Bytes of fluid state per particle, without the neighbour list and grid.
    pub const BYTES_PER_PARTICLE: u64 = 2 * (16 + 16 + 4 + 4 + 4) + 4 + 8 + 16 + 16;
}
