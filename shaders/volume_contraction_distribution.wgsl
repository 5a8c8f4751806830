//! include particles
// The baselines of volume contraction whose support radius follows the particle distribution
// (src/sim/volume_contraction/distribution.rs): after x += dt v (slot Advanced), each
// particle's radius for the next step into pos.w, from this step's SPH density (`li_density`,
// after Li et al.) or neighbour count (`winchenbach2017`), no more than the cap where one is
// set. The rest density is params.rest_scale's for every particle (shared/particles.wgsl).
// CPU twin: src/cpu/volume_contraction.rs.
struct Rule {
    // the largest radius (m); 0: none
    cap: f32,
    // winchenbach2017: the neighbour count N_target, the particle itself included
    neighbours: f32,
    // the rest density's rate over the next step, (d rho0 / dt) / rho0 (1/s)
    rate: f32,
    _pad0: f32,
}
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> rule: Rule;
@group(0) @binding(2) var<storage, read_write> pos: array<vec4<f32>>;
// the SPH density at the step's start (kg/m^3, dfsph_factor)
@group(0) @binding(3) var<storage, read> rho: array<f32>;
// fluid | boundary << 16 neighbours in the step's lists (grid_neighbours)
@group(0) @binding(4) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(5) var<storage, read_write> rest_rate: array<f32>;
// [0]: the largest radius (f32 bits: a positive float orders as its bits), [1]: 1 + the id
// of a particle whose radius passed the neighbour grid's reach, 0: none
@group(0) @binding(6) var<storage, read_write> status: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read> ids: array<u32>;

fn set_support(i: u32, h_next: f32) {
    var h = h_next;
    if (rule.cap > 0.0) {
        h = min(h, rule.cap);
    }
    pos[i].w = h;
    rest_rate[i] = rule.rate;
    atomicMax(&status[0], bitcast<u32>(h));
    if (h > params.support_max) {
        atomicMax(&status[1], ids[i] + 1u);
    }
}

@compute @workgroup_size(WG_SIZE)
fn li_density(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    set_support(i, geometric_support(rho[i]));
}

@compute @workgroup_size(WG_SIZE)
fn winchenbach2017(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let c = nbr_count[i];
    let count = f32((c & 0xffffu) + (c >> 16u) + 1u);
    set_support(i, pos[i].w * dim_root(rule.neighbours / count));
}
