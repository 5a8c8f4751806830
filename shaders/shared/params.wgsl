// Simulation parameters shared by every stage.
// Keep in sync with src/sim/params.rs (`SimParams`); a test checks the size.
struct SimParams {
    n_fluid: u32,
    n_boundary: u32,
    dim: u32,
    nbr_cap: u32,           // neighbour-list slots per fluid particle
    grid_min: vec4<f32>,    // xyz: lower corner of the neighbour grid (m)
    grid_dims: vec4<u32>,   // xyz: cells per axis, w: total cells
    periodic: u32,          // bit a: axis a is periodic (params.period)
    h: f32,                 // support radius (m)
    radius: f32,            // particle radius R (m)
    rest_density: f32,      // rho0 (kg/m^3)
    mass: f32,              // fluid particle mass (kg)
    volume: f32,            // fluid rest volume m / rho0 (m^3)
    dt: f32,                // this step (s)
    dt_prev: f32,           // previous step (s), scales the divergence-free warm start
    boundary_volume_scale: f32, // gamma: weight of the Akinci volumes in density and pressure force
    moving_boundary: u32,   // 1: a boundary body moves, its velocities are in the boundary's `bvel`
    // rho0(t) / rho0_ref where the support radius follows the distribution; 0: from h_i
    rest_scale: f32,
    support_max: f32,       // the largest support radius present (m): the neighbour lists' reach
    gravity: vec4<f32>,     // m/s^2
    domain_min: vec4<f32>,  // m
    domain_max: vec4<f32>,  // m
    cell: vec4<f32>,        // xyz: the grid's cell edges (m), each >= the support radius
    period: vec4<f32>,      // xyz: the domain's length along a periodic axis (m), else 0
}

// Threads per workgroup of every per-particle pass; keep in sync with src/gpu/mod.rs (WORKGROUP_SIZE).
const WG_SIZE: u32 = 128u;

// Count passed to passes that run over another array than the fluid (grid passes, scans).
struct Count {
    n: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}
