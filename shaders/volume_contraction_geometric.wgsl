//! include particles enthalpy
// Volume contraction, the seed's geometric support radius (section 3.3): h_i = h (rho0_ref /
// rho0_i)^(1/d), written into pos.w for the next step (shared/particles.wgsl). Runs after
// x += dt v (slot Advanced), so that the step's statistics are taken at the step's own rest
// densities and the next neighbour lists reach h_i. The rest density comes from a program (one
// radius for all, `from_program`) or from each particle's temperature at the end of this step
// (`from_temperature`: rho0(T) per row of the enthalpy tables, interpolated as T is; a frozen
// particle's rest density follows its temperature, but asks the flow for no contraction).
// CPU twin: src/cpu/volume_contraction.rs.
struct Program {
    // the support radius of every particle for the next step (m): from the program's rest
    // density at the end of that step
    support: f32,
    // the rest density's rate over the next step, (d rho0 / dt) / rho0 (1/s)
    rate: f32,
    _pad0: f32,
    _pad1: f32,
}
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> program: Program;
@group(0) @binding(2) var<storage, read_write> pos: array<vec4<f32>>;
// per particle: the rest density's rate (1/s) for the next step's divergence-free solve
// (dfsph_factor)
@group(0) @binding(7) var<storage, read_write> rest_rate: array<f32>;
// [0]: the largest radius written (f32 bits: a positive float orders as its bits)
@group(0) @binding(8) var<storage, read_write> status: array<atomic<u32>>;

@compute @workgroup_size(WG_SIZE)
fn from_program(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    pos[i].w = program.support;
    rest_rate[i] = program.rate;
    atomicMax(&status[0], bitcast<u32>(program.support));
}

@group(0) @binding(3) var<storage, read> enthalpy_table: array<vec4<f32>>;
// rho0 (kg/m^3) per row of enthalpy_table (0 on the header rows)
@group(0) @binding(4) var<storage, read> density_rows: array<f32>;
@group(0) @binding(5) var<storage, read> enthalpy: array<f32>;
// per particle: its thermal tag (shared/thermal.wgsl: the material above bit 0)
@group(0) @binding(6) var<storage, read> tags: array<u32>;
// (T, lambda, liquid fraction, held) from this step's heat stage
@group(0) @binding(9) var<storage, read> thermal: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn from_temperature(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let at = table_row(enthalpy[i], tags[i]);
    let rho0 = row_value(at, density_rows[at.lo], density_rows[at.lo + 1u]);
    // the rate over this step, from the rest density the step ran with; none for a frozen
    // particle, which the freezing surrogate holds still: the divergence-free solve would
    // otherwise draw the melt into the frozen shell as the shell cools
    let before = fluid_rest_density(pos[i].w);
    let frozen = thermal[i].z <= 0.0;
    rest_rate[i] = select((rho0 - before) / (params.dt * rho0), 0.0, frozen);
    let h = geometric_support(rho0);
    pos[i].w = h;
    atomicMax(&status[0], bitcast<u32>(h));
}
