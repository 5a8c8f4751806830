//! The scene file format (TOML). Every field states its SI unit and default; unknown keys are
//! rejected with their name and line. Vectors are written with as many components as the
//! scene's dimension (`[x, y]` in 2D, `[x, y, z]` in 3D), except the `[render]` camera and
//! clip vectors, which are 3D in every scene (a 2D scene lies in the z = 0 plane).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::sim::pressure::dfsph::Pressure;

/// A whole scene: one case or paper figure.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Case name, written to run.json. Default: the file name without extension.
    #[serde(default)]
    pub name: String,
    /// Free text: what the case shows and where its reference comes from. Default: empty.
    #[serde(default)]
    pub description: String,
    /// Spatial dimension, 2 or 3. Required.
    pub dimension: u32,
    /// Particle radius R (m). Fluid particles sit on a lattice of spacing 2R; the support
    /// radius is h = 4R. Required.
    pub particle_radius: f64,
    /// Simulated time at which the run ends (s). Required.
    pub end_time: f64,
    /// Gravitational acceleration (m/s^2). Default: 9.81 m/s^2 along -y.
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
    /// The simulated region; a particle that leaves it stops the run. Required.
    pub domain: Domain,
    /// Named materials, referenced by bodies. `water` is always defined
    /// (density 1000 kg/m^3, viscosity 1.0e-3 Pa s) unless the scene redefines it.
    #[serde(default)]
    pub materials: BTreeMap<String, Material>,
    /// Fluid bodies, filled with particles at spacing 2R. At least one.
    #[serde(default, rename = "fluid")]
    pub fluids: Vec<FluidBody>,
    /// Static rigid walls, sampled with Akinci 2012 boundary particles.
    #[serde(default, rename = "boundary")]
    pub boundaries: Vec<BoundaryBody>,
    /// Pressure solver settings (DFSPH).
    #[serde(default)]
    pub pressure: Pressure,
    /// Viscosity: `method` names the model, the rest of the table is its settings; the
    /// coefficient is each material's dynamic viscosity (Pa s). Default: none.
    /// `monaghan2005`: the explicit SPH Laplacian, no settings.
    /// `weiler2018`: the same Laplacian by backward Euler, solved for the velocity change dv
    /// by conjugate gradients (src/sim/viscosity/weiler2018.rs): `tolerance` (converged at
    /// |r| <= tolerance |dv|, between 0 and 1, default 0.01), `max_iterations` (1 to 10 000,
    /// default 100), `form` ("implicit", default; "explicit": the same operator applied
    /// explicitly, a baseline), `walls` ("no_slip", default: the walls' particles in the
    /// viscous term with the fluid particle's mu, each moving at minus the fluid's mean velocity
    /// around it (Adami et al. 2012), so the velocity vanishes at the wall; "at_rest": the same
    /// particles at rest, as SPlisHSPlasH's boundary viscosity; "slip": none), `operator`
    /// ("weiler2018", default: central pair forces, keeps rigid rotation; "morris1997": each
    /// velocity component diffused alone, exact for shear on a square lattice where Weiler's
    /// sees 65 % of it, but damps rotation).
    #[serde(default)]
    pub viscosity: Option<toml::Table>,
    /// Surface tension: `method` names the model, the rest of the table is its settings; the
    /// coefficient is each fluid material's `surface_tension` (N/m). Default: none.
    /// `jeske2023`: the implicit cohesion of Jeske et al. 2023, linearised over the step and
    /// solved for the velocity change by conjugate gradients
    /// (src/sim/surface_tension/jeske2023.rs): `tolerance` (converged at |r| <= tolerance |dv|,
    /// between 0 and 1, default 1e-5), `max_iterations` (1 to 10 000, default 1000).
    #[serde(default)]
    pub surface_tension: Option<toml::Table>,
    /// Volume contraction: a rest density that changes, with constant particle mass, so that
    /// each particle's support radius follows its rest density. `method`: `geometric` (the
    /// seed's rule h_i = h (rho0_ref / rho0_i)^(1/d), h = 4R at the density the particles are
    /// sampled at; src/sim/volume_contraction/geometric.rs). Its setting
    /// `rest_density_scale`: rho0(t) as rows [time (s), factor of the material's density],
    /// linear between rows and held beyond them, the factor 1 at t = 0 (a synthetic program,
    /// the seed's Figure 4 column); without it, with [heat], the fluid material's density
    /// table rho0(T). Default: none (constant rest density).
    #[serde(default)]
    pub volume_contraction: Option<toml::Table>,
    /// Time step control.
    #[serde(default)]
    pub time: TimeStep,
    /// Neighbour search settings.
    #[serde(default)]
    pub neighbours: Neighbours,
    /// What the run writes and how often.
    #[serde(default)]
    pub output: Output,
    /// Named measurements written to probes.csv at every output time.
    #[serde(default, rename = "probe")]
    pub probes: Vec<Probe>,
    /// Particle pictures (`smelt run --render`, `smelt render`).
    #[serde(default)]
    pub render: Render,
    /// Heat conduction with phase change (enthalpy). Default: off (no thermal stage at all).
    #[serde(default)]
    pub heat: Option<Heat>,
    /// Heat sources, with [heat]. Default: none.
    #[serde(default, rename = "heat_source")]
    pub heat_sources: Vec<HeatSource>,
    /// Whether particles move. Default: they do.
    #[serde(default)]
    pub flow: Flow,
}

/// Fluid motion.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Flow {
    /// false: particles stay where they are (no pressure solve, forces or advection), for
    /// heat-only cases. Default true.
    pub enabled: bool,
}

impl Default for Flow {
    fn default() -> Self {
        Flow { enabled: true }
    }
}

/// Heat: specific enthalpy per particle, conduction after Cleary & Monaghan 1999.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Heat {
    /// `explicit` (forward Euler; the time step is capped at its stability limit) or `implicit`
    /// (backward Euler in temperature by Jacobi iterations, no step limit). Default explicit.
    pub solver: HeatSolver,
    /// The explicit solver's step: dt <= explicit_dt_factor * rho0 cp_min h^2 / lambda_max
    /// (cp_min, lambda_max over the material's tables; h = 4R). Default 0.025, i.e.
    /// alpha dt / (2R)^2 = 0.1 (a 2D test diverges at 0.1 and holds at 0.05).
    pub explicit_dt_factor: f64,
    /// Implicit solver: stop once an iteration changes no temperature by more than this (K).
    /// Default 1e-3 K.
    pub tolerance: f64,
    /// Implicit solver: at most this many Jacobi iterations per step. Default 200.
    pub max_iterations: u32,
    /// Implicit solver: read the residual back every this many iterations. Default 8.
    pub check_every: u32,
    /// Convective loss h_c (T - T_amb) at the free surface (W/(m^2 K)). Default 0.
    pub convection: f64,
    /// Radiative loss eps sigma_SB (T^4 - T_amb^4) at the free surface: the emissivity eps
    /// (0..1). Default 0.
    pub emissivity: f64,
    /// The ambient temperature of the losses (K). Default 293.15.
    pub ambient: f64,
}

/// A heat source (power in W; in 2D per metre of depth, W/m). Sources move with `velocity`
/// from `position` (the place at t = 0).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum HeatSource {
    /// An arc: the Gaussian surface flux q(r) = P / (2 pi r_q^2) exp(-r^2 / (2 r_q^2)) (3D;
    /// in 2D P / (sqrt(2 pi) r_q) exp(...)), P = efficiency voltage current, r the distance
    /// from the arc's axis, on free-surface particles that face the arc.
    GaussianSurface {
        /// Arc efficiency eta (0..1). Required.
        efficiency: f64,
        /// V. Required.
        voltage: f64,
        /// A. Required.
        current: f64,
        /// r_q (m). Required.
        radius: f64,
        /// A point on the arc's axis at t = 0 (m). Required.
        position: Vec<f64>,
        /// m/s. Default zero.
        #[serde(default)]
        velocity: Option<Vec<f64>>,
        /// The arc's direction, towards the work piece. Default -y.
        #[serde(default)]
        direction: Option<Vec<f64>>,
    },
    /// The Goldak double ellipsoid (3D, volumetric): q = 6 sqrt(3) f P / (a b c pi sqrt(pi))
    /// exp(-3 x^2/a^2 - 3 y^2/b^2 - 3 z^2/c^2) about the moving centre, x along the travel
    /// (+x front with a_front and f_front, -x rear with a_rear and f_rear), y the depth, z the
    /// width.
    Goldak {
        /// P (W). Required.
        power: f64,
        /// The centre at t = 0 (m). Required.
        position: Vec<f64>,
        /// m/s. Default zero.
        #[serde(default)]
        velocity: Option<Vec<f64>>,
        /// Semi-axes (m). Required.
        a_front: f64,
        a_rear: f64,
        b: f64,
        c: f64,
        /// Shares of the power, f_front + f_rear = 2. Default 0.6 and 1.4.
        #[serde(default = "goldak_front")]
        f_front: f64,
        #[serde(default = "goldak_rear")]
        f_rear: f64,
    },
}

fn goldak_front() -> f64 {
    0.6
}

fn goldak_rear() -> f64 {
    1.4
}

impl Default for Heat {
    fn default() -> Self {
        Heat {
            solver: HeatSolver::Explicit,
            explicit_dt_factor: 0.025,
            tolerance: 1e-3,
            max_iterations: 200,
            check_every: 8,
            convection: 0.0,
            emissivity: 0.0,
            ambient: 293.15,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum HeatSolver {
    #[default]
    Explicit,
    Implicit,
}

/// A material property: a constant, or a table of [temperature (K), value] rows with strictly
/// increasing temperatures, linear in between and constant beyond its ends.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum Property {
    Constant(f64),
    Table(Vec<[f64; 2]>),
}

impl Default for Property {
    fn default() -> Self {
        Property::Constant(0.0)
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower corner (m). Required.
    pub min: Vec<f64>,
    /// Upper corner (m). Required.
    pub max: Vec<f64>,
    /// Axes along which the domain repeats ("x", "y", "z" of the scene's dimension): a
    /// particle leaving through one face comes in through the other, and pairs across the
    /// faces interact through their nearest images. Along such an axis the domain is at least
    /// three support radii (12R) long, and sampling that fills it should fit it (a fluid box
    /// or a wall plane of the domain's length at a spacing that divides it); wall particles on
    /// the upper face are those of the lower face. Gravity along it is a body force with no
    /// potential energy. Default: none.
    #[serde(default)]
    pub periodic: Vec<String>,
}

/// A material: the density, the viscosity and the thermal properties (needed when the scene
/// has [heat]), each a constant or a table over temperature (the density's only with [heat]
/// and [volume_contraction]).
#[derive(Clone, Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Rest density rho0 (kg/m^3), > 0. Required. A constant, or with [heat] and
    /// [volume_contraction] a table over temperature (rho0(T) per particle).
    pub density: Property,
    /// Dynamic viscosity mu (Pa s), >= 0: a constant, or a table over temperature (then the
    /// scene needs [heat], and the viscosity stage takes mu(T) of each particle). Default: 0.
    #[serde(default)]
    pub viscosity: Property,
    /// Specific heat capacity cp (J/(kg K)), > 0. Required with [heat].
    #[serde(default)]
    pub heat_capacity: Option<Property>,
    /// Thermal conductivity lambda (W/(m K)), > 0. Required with [heat].
    #[serde(default)]
    pub conductivity: Option<Property>,
    /// Latent heat of fusion (J/kg), released linearly over [solidus, liquidus]. Default 0.
    #[serde(default)]
    pub latent_heat: f64,
    /// Solidus and liquidus temperatures (K), solidus < liquidus. Default: none (always
    /// liquid; then latent_heat must be 0).
    #[serde(default)]
    pub solidus: Option<f64>,
    #[serde(default)]
    pub liquidus: Option<f64>,
    /// Surface tension sigma (N/m), > 0: what `[surface_tension]` takes (a constant; a table
    /// over temperature is refused until sigma(T) is modelled). Default: none (water: 0.0728).
    #[serde(default)]
    pub surface_tension: Option<Property>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBody {
    /// Body name, used by probes. Default: `fluid<index>`.
    #[serde(default)]
    pub name: String,
    /// The region filled with fluid. Required.
    pub shape: FluidShape,
    /// Material name. Default: `water`.
    #[serde(default = "default_material")]
    pub material: String,
    /// Initial velocity (m/s). Default: zero.
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
    /// Initial temperature (K), with [heat]. Default 293.15 K.
    #[serde(default)]
    pub temperature: Option<f64>,
    /// With [heat]: hold the body at its temperature (a prescribed-temperature region: it
    /// gives and takes heat, its own enthalpy does not change). Default false.
    #[serde(default)]
    pub hold_temperature: bool,
}

fn default_material() -> String {
    "water".into()
}

/// Regions a fluid body fills. In 2D, a sphere is a disc and a cylinder its axial section.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FluidShape {
    /// Axis-aligned box from `min` to `max` (m).
    Box { min: Vec<f64>, max: Vec<f64> },
    /// Ball of `radius` (m) around `center` (m).
    Sphere { center: Vec<f64>, radius: f64 },
    /// Cylinder from `base` (m) along `axis` (m, its length is the height), of `radius` (m).
    Cylinder {
        base: Vec<f64>,
        axis: Vec<f64>,
        radius: f64,
    },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryBody {
    /// Body name. Default: `boundary<index>`.
    #[serde(default)]
    pub name: String,
    /// The wall surface. Required.
    pub shape: BoundaryShape,
    /// Distance between boundary particles on the surface (m). Default: 2R.
    #[serde(default)]
    pub spacing: Option<f64>,
    /// How far behind the wall surface (away from the fluid) the particle layer sits (m).
    /// Default with pressure.boundary_volume_scale = 1: 1.2 R, calibrated so that a resting
    /// fluid lattice whose first particles are R in front of the wall has rest density there
    /// (within 1.5 % in 2D and 3D). With another scale: that distance computed for this
    /// body's spacing and layers (a plane; 1.96 R in 2D and 1.90 R in 3D at scale 6).
    #[serde(default)]
    pub offset: Option<f64>,
    /// Layers of boundary particles, each `spacing` further behind the surface than the last
    /// (a thick wall: a substrate that stores and conducts heat). Default 1.
    #[serde(default = "one")]
    pub layers: u32,
    /// With [heat] and no `material`: the wall's temperature (K), held fixed; the fluid
    /// exchanges heat with its particles (pair conductivity: the fluid's). With `material`:
    /// the wall's initial temperature, default 293.15 K. Default: none, an insulated wall.
    #[serde(default)]
    pub temperature: Option<f64>,
    /// With [heat]: the wall conducts heat as this material (its density, heat capacity,
    /// conductivity, latent heat), in itself and with the fluid (harmonic mean of the two
    /// conductivities); each particle stores heat in its Akinci volume. The wall stays rigid
    /// whatever its temperature. Default: none (held at `temperature`, or insulated).
    #[serde(default)]
    pub material: Option<String>,
    /// A prescribed rigid motion (a moving lid, a substrate under a torch, a fed wire, a
    /// stirrer). Default: none, the body stays where it is sampled.
    #[serde(default)]
    pub motion: Option<Motion>,
    /// With [surface_tension]: how strongly the wall attracts the fluid (N/m), >= 0, on the
    /// same scale as the fluid's surface tension: the adhesion of Jeske et al. 2023 against this
    /// body's particles, its coefficient taken from this value as the cohesion's from gamma.
    /// Default 0: no adhesion.
    #[serde(default)]
    pub adhesion: f64,
}

/// A boundary body's rigid motion from t = 0: each particle at x(t) = c + v t + R(w t)
/// (x(0) - c), R the rotation by the angle |w| t about w, moving at v + w x (x - c - v t). Its
/// velocity enters the pressure solves' divergence and the implicit viscosity's walls, so the
/// fluid is dragged along. Along a periodic axis the body wraps around; along the others its
/// path must stay inside the domain until end_time.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// Translation velocity v (m/s). Default: at rest.
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
    /// Angular velocity w (rad/s): one value in 2D (about z, counter-clockwise positive),
    /// [wx, wy, wz] in 3D. Default: none.
    #[serde(default)]
    pub angular_velocity: Option<Vec<f64>>,
    /// The centre c of the rotation at t = 0 (m). Default: the centre of the body's shape
    /// (a box's middle, a sphere's centre, a cylinder's mid-axis, a plane's point).
    #[serde(default)]
    pub center: Option<Vec<f64>>,
}

fn one() -> u32 {
    1
}

/// Wall surfaces, sampled with one layer of boundary particles.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum BoundaryShape {
    /// The faces of an axis-aligned box from `min` to `max` (m). `inside = true` (default): a
    /// tank, the fluid is inside; false: an obstacle. `open_top = true` leaves out the face at
    /// max y (default false).
    Box {
        min: Vec<f64>,
        max: Vec<f64>,
        #[serde(default = "yes")]
        inside: bool,
        #[serde(default)]
        open_top: bool,
    },
    /// A rectangle (a segment in 2D) centred at `point` (m) with normal `normal` pointing
    /// towards the fluid, of side lengths `size` (m; one value in 2D, two in 3D).
    Plane {
        point: Vec<f64>,
        normal: Vec<f64>,
        size: Vec<f64>,
    },
    /// Sphere surface (a circle in 2D) of `radius` (m) around `center` (m); `inside = false`
    /// (default): an obstacle, true: a spherical container.
    Sphere {
        center: Vec<f64>,
        radius: f64,
        #[serde(default)]
        inside: bool,
    },
    /// Cylinder mantle from `base` along `axis` (m) of `radius` (m); `caps` closes both ends
    /// (default false); `inside = true` (default): a pipe or crucible, false: a rod. 3D only.
    Cylinder {
        base: Vec<f64>,
        axis: Vec<f64>,
        radius: f64,
        #[serde(default)]
        caps: bool,
        #[serde(default = "yes")]
        inside: bool,
    },
}

fn yes() -> bool {
    true
}

/// The time step: dt = clamp(cfl_factor * 0.4 * 2R / v_max, dt_min, dt_max), within the
/// methods' limits and, with `control`, within what the pressure solves carry (sim::control).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeStep {
    /// Multiplies the CFL bound 0.4 * 2R / v_max. Default 0.5.
    pub cfl_factor: f64,
    /// Smallest time step (s); a step that needs less stops the run as unstable. Default 1e-5.
    pub dt_min: f64,
    /// Largest time step (s). Default 5e-3.
    pub dt_max: f64,
    /// First time step (s). Default 1e-3; no longer than the CFL bound at the fluid's initial
    /// velocity, then clamped to [dt_min, dt_max].
    pub dt_initial: f64,
    /// Step control by the solvers (with flow): a step whose constant-density,
    /// divergence-free or implicit viscosity solve ends at its iteration limit above its tolerance is redone from its
    /// start at `retry_factor` times its dt (at most `max_retries` times, not below dt_min);
    /// dt grows by at most `growth` per step, only after steps whose solves converged within
    /// `grow_below` of their iteration limit, so that it also ramps up from dt_initial.
    /// Default true; false: the CFL bound alone.
    pub control: bool,
    /// The time step of a redone step, a fraction of the failed one's, in (0, 1). Default 0.5.
    pub retry_factor: f64,
    /// Redone attempts per step, at most 10; then the step stands (counted as not converged)
    /// and the solvers' diagnosis judges it. Default 3.
    pub max_retries: u32,
    /// The most dt grows from one step to the next, a factor of at least 1. Default 1.1 (as
    /// SPlisHSPlasH's cflMethod 2).
    pub growth: f64,
    /// dt grows only after steps whose solves converged within this fraction of their
    /// iteration limit, in (0, 1]. Default 0.5.
    pub grow_below: f64,
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep {
            cfl_factor: 0.5,
            dt_min: 1e-5,
            dt_max: 5e-3,
            dt_initial: 1e-3,
            control: true,
            retry_factor: 0.5,
            max_retries: 3,
            growth: 1.1,
            grow_below: 0.5,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Neighbours {
    /// Neighbour-list slots per fluid particle (fluid neighbours rounded up to a multiple of
    /// 4, plus boundary neighbours), a multiple of 4 from 8 to 4096. Default 64.
    pub capacity: u32,
}

impl Default for Neighbours {
    fn default() -> Self {
        Neighbours { capacity: 64 }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Simulated time between output times (s): a probes.csv row each, a frame every
    /// `frame_every`-th. Default 0.02.
    pub interval: f64,
    /// Write a VTK frame every this many output times; 0 writes none. Default 1.
    pub frame_every: u32,
    /// Write a checkpoint every this many steps (and always at the end). Default 500.
    pub checkpoint_every: u64,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            interval: 0.02,
            frame_every: 1,
            checkpoint_every: 500,
        }
    }
}

/// A named measurement, one column of probes.csv.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Probe {
    /// The largest (`end = "max"`, default) or smallest coordinate along `axis` (x, y or z) of
    /// the particles of fluid body `body` (default: all fluid) (m). The dam-break front.
    Extent {
        name: String,
        #[serde(default)]
        body: Option<String>,
        axis: Axis,
        #[serde(default)]
        end: End,
    },
    /// A field interpolated at `point` (m) with the SPH kernel (Shepard-normalised):
    /// pressure (Pa), density (kg/m^3), speed (m/s), velocity_x/y/z (m/s), and with [heat]
    /// temperature (K) or liquid_fraction; NaN where no particle is within h.
    Field {
        name: String,
        field: ProbeField,
        point: Vec<f64>,
    },
    /// Where an interpolated `field` first crosses `value` on the segment `from` -> `to` (m):
    /// the distance from `from` (m), sampled every R/2 and linear in between; NaN if it does
    /// not cross. An isotherm (field temperature) or the melt front (liquid_fraction, 0.5).
    Crossing {
        name: String,
        field: ProbeField,
        value: f64,
        from: Vec<f64>,
        to: Vec<f64>,
    },
    /// The pressure force the fluid exerts on the boundary body `body`, its component along
    /// `axis` (x, y or z) in N (in 2D N per metre of depth): the reaction of the Akinci 2012
    /// boundary term, sum_i m (kappa_i + kappa_v,i) sum_b V_b grad W_ib over that body's
    /// particles b, each step's value averaged over the output interval (NaN at t = 0, before
    /// any step). The viscous shear of walls with `viscosity.walls` no_slip or at_rest
    /// (weiler2018) is not in it. Needs flow. Read wall loads here rather than from the pressure of the particles that touch
    /// the wall (docs/validation.md).
    Force {
        name: String,
        body: String,
        axis: Axis,
    },
    /// A sum over the particles of `body` (default: all fluid): volume (m^3, sum of m/rho)
    /// or kinetic_energy (J).
    Total {
        name: String,
        #[serde(default)]
        body: Option<String>,
        quantity: Quantity,
    },
}

impl Probe {
    pub fn name(&self) -> &str {
        match self {
            Probe::Extent { name, .. }
            | Probe::Field { name, .. }
            | Probe::Total { name, .. }
            | Probe::Force { name, .. }
            | Probe::Crossing { name, .. } => name,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum End {
    #[default]
    Max,
    Min,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ProbeField {
    Pressure,
    Density,
    Speed,
    VelocityX,
    VelocityY,
    VelocityZ,
    /// With [heat] (K).
    Temperature,
    /// With [heat] (0 solid .. 1 liquid).
    LiquidFraction,
}

impl ProbeField {
    /// Whether the field exists only with [heat].
    pub fn needs_heat(self) -> bool {
        matches!(self, ProbeField::Temperature | ProbeField::LiquidFraction)
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    Volume,
    KineticEnergy,
}

/// Offscreen particle pictures: what is drawn, how it is coloured, and from where.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Render {
    /// Image width and height (pixels), each 16 to 8192. Default [1280, 720].
    pub size: [u32; 2],
    /// The field that colours the fluid. Default velocity (the speed, m/s).
    pub field: RenderField,
    /// Colour map: viridis, inferno, or coolwarm (diverging, for signed fields). Default viridis.
    pub colormap: ColormapName,
    /// Colour range [min, max] in the field's unit. Default: taken from each frame's fluid
    /// (see `range_clip_percent`).
    pub range: Option<[f64; 2]>,
    /// The automatic range leaves out this share of the fluid particles (percent, 0 to 25) at
    /// each end, so that a few outliers (a pressure spike) do not wash out the picture; beyond
    /// it the colour map's end colours. 0: the frame's smallest and largest value. Default 1.
    pub range_clip_percent: f64,
    /// Background colour, sRGB components in 0..1. Default [1, 1, 1] (white).
    pub background: [f64; 3],
    /// Boundary particles: hidden, shown (grey), or faint (grey, close to the background).
    /// Default faint.
    pub boundary: BoundaryDisplay,
    /// Shade particles as lit spheres (3D). 2D scenes are always drawn as flat discs. Default true.
    pub shading: bool,
    /// Samples per pixel along each axis (1 to 4), averaged into one pixel. Default 2.
    pub supersample: u32,
    /// Where the camera is. Default: the whole domain in view.
    pub camera: Camera,
    /// A clip plane: particles whose centre lies on the side its normal points to are not drawn
    /// (a cut through a weld shows the pool). Default: none.
    pub clip: Option<ClipPlane>,
}

impl Default for Render {
    fn default() -> Self {
        Render {
            size: [1280, 720],
            field: RenderField::Velocity,
            colormap: ColormapName::Viridis,
            range: None,
            range_clip_percent: 1.0,
            background: [1.0, 1.0, 1.0],
            boundary: BoundaryDisplay::Faint,
            shading: true,
            supersample: 2,
            camera: Camera::default(),
            clip: None,
        }
    }
}

/// The fields a picture can be coloured by.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RenderField {
    /// Speed |v| (m/s).
    Velocity,
    /// Pressure (Pa), as written to the frames.
    Pressure,
    /// Density (kg/m^3).
    Density,
    /// Temperature (K), with [heat].
    Temperature,
    /// Liquid fraction (0 solid .. 1 liquid), with [heat].
    LiquidFraction,
    /// Rest density rho0_i (kg/m^3), with `[volume_contraction] method = "geometric"`.
    RestDensity,
}

impl RenderField {
    /// (name, unit) for the colour bar.
    pub fn label(self) -> (&'static str, &'static str) {
        match self {
            RenderField::Velocity => ("speed", "m/s"),
            RenderField::Pressure => ("pressure", "Pa"),
            RenderField::Density => ("density", "kg/m^3"),
            RenderField::Temperature => ("temperature", "K"),
            RenderField::LiquidFraction => ("liquid fraction", "1"),
            RenderField::RestDensity => ("rest density", "kg/m^3"),
        }
    }

    /// Whether the field exists only with [heat].
    pub fn needs_heat(self) -> bool {
        matches!(self, RenderField::Temperature | RenderField::LiquidFraction)
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ColormapName {
    Viridis,
    Inferno,
    Coolwarm,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryDisplay {
    Hidden,
    Shown,
    Faint,
}

/// A perspective camera (the default in 3D) or, with `extent`, an orthographic one (the default
/// in 2D, looking along -z). All coordinates have three components, also in 2D.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Camera {
    /// Eye position (m). Default: in front of the domain (+z), raised and to the right, far
    /// enough to see all of it.
    pub position: Option<Vec<f64>>,
    /// The point looked at (m). Default: the domain's centre.
    pub target: Option<Vec<f64>>,
    /// The direction that is up in the picture. Default [0, 1, 0].
    pub up: Option<Vec<f64>>,
    /// Vertical field of view of the perspective camera (degrees, 1 to 150). Default 35.
    pub fov_deg: Option<f64>,
    /// Height of the view of an orthographic camera (m); setting it selects one.
    /// Default in 2D: the domain with a 5 % margin.
    pub extent: Option<f64>,
}

/// A plane through `point` (m) with normal `normal`; three components each.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ClipPlane {
    pub point: Vec<f64>,
    pub normal: Vec<f64>,
}
