//! Heat conduction in specific enthalpy (Jeske et al. 2022, "Quantitative evaluation of SPH in
//! TIG spot welding", Comput. Part. Mech., doi 10.1007/s40571-022-00465-x), with the
//! pairwise-conservative Cleary & Monaghan 1999 Laplacian and the harmonic mean of the
//! conductivities. Walls are insulated, held at a temperature, or conduct with a material of
//! their own (walls.rs). In the `Heat` slot of a step, after the pressure solve and before
//! advection (the positions of the neighbour lists):
//! - heat sources and surface losses (heat_source.rs), when the scene has them;
//! - explicit (forward Euler, the step capped at the stable limit): `enthalpy.conduction` (and
//!   the walls') update h from the temperatures at the end of the last step;
//! - implicit (backward Euler, implicit.rs): Jacobi iterations for the new temperatures on
//!   the solver driver, then the conduction passes with those temperatures (conservative at
//!   any residual);
//!
//! then `enthalpy.temperature` (and the walls') take T, lambda and the liquid fraction from the
//! new h by the material's enthalpy table, with the thermal statistics (the stats columns).
//! Shaders: enthalpy_conduction.wgsl, enthalpy_implicit.wgsl, enthalpy_temperature.wgsl,
//! enthalpy_wall.wgsl, enthalpy_sources.wgsl; CPU reference: src/cpu/enthalpy.rs,
//! src/cpu/enthalpy_sources.rs.

use super::heat_source::HeatSources;
use super::implicit::Implicit;
use super::walls::Walls;
use crate::error::{GpuError, SceneError};
use crate::gpu::buffers::{self, Part, Readout};
use crate::gpu::{groups, shaders, GpuContext};
use crate::scene::{HeatSolver, Setup, ThermalSetup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per, View, ViewValue};
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::stats::{Cell, StepReport};
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

pub(super) const NAME: &str = "enthalpy";

/// Specific enthalpy h (J/kg, 0 at 293.15 K).
pub const ENTHALPY: &str = "heat.enthalpy";
/// (T in K, lambda in W/(m K), liquid fraction, tag) from h, at the end of a step.
pub const THERMAL: &str = "heat.thermal";
/// Per particle: bit 0 set for a particle of a prescribed-temperature (held) body, the bits
/// above its material (an index into the enthalpy tables; shaders/shared/thermal.wgsl).
pub const TAG: &str = "heat.tag";
/// The enthalpy tables (shaders/shared/enthalpy.wgsl): one header row per material, then rows.
pub const TABLE: &str = "heat.table";
/// The dynamic viscosity (Pa s) per row of TABLE, 0 on the header rows (mu(T) for viscosity).
pub const VISCOSITY_ROWS: &str = "heat.viscosity_rows";
/// The surface tension gamma (N/m) per row of `TABLE` (0 on the header rows and for materials
/// without one), for the surface tension's gamma(T).
pub const SURFACE_TENSION_ROWS: &str = "heat.surface_tension_rows";
/// Per wall particle (boundary order): (T in K, lambda, liquid fraction, tag); tag 0 and
/// T = -1: insulated (shaders/shared/thermal.wgsl).
pub const WALL_THERMAL: &str = "heat.wall_thermal";
/// Per wall particle: specific enthalpy (J/kg) of a conducting wall's particle; 0 for others.
pub const WALL_ENTHALPY: &str = "heat.wall_enthalpy";
/// Per workgroup of the temperature pass: (T min, T max, sum T, sum h), (sum f, 0, 0, 0).
const PARTIALS: &str = "heat.partials";
/// The same reduced over all particles.
const TOTALS: &str = "heat.totals";

/// The stats.csv columns of heat, and those conducting walls add (`finish` fills them in this
/// order).
const COLUMNS: &[&str] = &[
    "temperature_min_K",
    "temperature_mean_K",
    "temperature_max_K",
    "enthalpy_J",
    "liquid_fraction",
    "heat_iterations",
];
const WALL_COLUMNS: &[&str] = &[
    "wall_temperature_min_K",
    "wall_temperature_max_K",
    "wall_enthalpy_J",
];

/// The tag of a particle (TAG).
pub fn thermal_tag(material: u32, held: bool) -> u32 {
    (material << 1) | held as u32
}

/// The tag of a conducting wall's particle: bit 0 set, its material above; held and
/// insulated walls have tag 0.
pub fn wall_tag(material: u32) -> u32 {
    (material << 1) | 1
}

/// shaders/shared/enthalpy.wgsl `ThermalCount`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ThermalCount {
    pub groups: u32,
    pub pad: [u32; 3],
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let (Some(heat), Some(t)) = (&setup.scene.heat, &setup.thermal) else {
        return Ok(None);
    };
    Ok(Some(Box::new(Enthalpy {
        implicit: heat.solver == HeatSolver::Implicit,
        sources: !t.sources.is_empty() || heat.convection > 0.0 || heat.emissivity > 0.0,
        conducting: t.conducting_walls(),
        dt_limit: t.dt_limit,
    })))
}

/// Heat as a scene sets it.
#[derive(Debug)]
pub struct Enthalpy {
    implicit: bool,
    /// Heat sources or surface losses.
    sources: bool,
    /// Some wall conducts.
    conducting: bool,
    /// The explicit solver's stable step (s); infinite for the implicit one.
    dt_limit: f64,
}

/// The rows of the enthalpy tables buffer: one header row per material (first row, row
/// count, density), then every material's rows.
fn table_rows(t: &ThermalSetup) -> Vec<[f32; 4]> {
    let mut rows: Vec<[f32; 4]> = Vec::new();
    let mut first = t.tables.len();
    for (table, rho) in t.tables.iter().zip(&t.densities) {
        rows.push([first as f32, table.rows.len() as f32, *rho as f32, 0.0]);
        first += table.rows.len();
    }
    for table in &t.tables {
        rows.extend(table.rows.iter().map(|r| r.map(|v| v as f32)));
    }
    rows
}

/// The walls' initial thermal state, per particle in scene order: insulated walls carry
/// T = -1, held ones their temperature, conducting ones (T, lambda, f) from their enthalpy.
fn wall_state(t: &ThermalSetup) -> Vec<[f32; 4]> {
    t.boundary_temperature
        .iter()
        .zip(&t.boundary_material)
        .zip(&t.boundary_enthalpy)
        .map(|((&temp, &m), &h)| match m {
            Some(m) => {
                let [temp, lambda, f] = t.tables[m as usize].state(h);
                [temp as f32, lambda as f32, f as f32, wall_tag(m) as f32]
            }
            None if temp.is_finite() => [temp as f32, 0.0, 0.0, 0.0],
            None => [-1.0, 0.0, 0.0, 0.0],
        })
        .collect()
}

impl Method for Enthalpy {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Initial, Slot::Heat]
    }

    fn describe(&self) -> String {
        let solver = if self.implicit {
            "implicit (Jacobi), no step limit".to_string()
        } else {
            format!("explicit, stable dt <= {:.3e} s", self.dt_limit)
        };
        format!(
            "heat: {solver}{}{}",
            if self.sources {
                ", heat sources or surface losses"
            } else {
                ""
            },
            if self.conducting {
                ", conducting walls"
            } else {
                ""
            }
        )
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let t = setup.thermal.as_ref().expect("a scene with heat");
        let n = setup.fluid_positions.len() as u64;
        let nb = setup.boundary_positions.len() as u64;
        let rows = table_rows(t).len() as u64;
        let wg = groups(n as u32) as u64;
        let mut out = vec![
            Field::new(NAME, ENTHALPY, Per::Fluid, n, 4).persistent(),
            // follows from h and the tag (the `Initial` slot, also after a restore)
            Field::new(NAME, THERMAL, Per::Fluid, n, 16).sorted(),
            Field::new(NAME, TAG, Per::Fluid, n, 4).persistent(),
            Field::new(NAME, TABLE, Per::Other, rows, 16),
            Field::new(NAME, VISCOSITY_ROWS, Per::Other, rows, 4),
            Field::new(NAME, SURFACE_TENSION_ROWS, Per::Other, rows, 4),
            Field::new(NAME, WALL_THERMAL, Per::Boundary, nb, 16).sorted(),
            Field::new(NAME, WALL_ENTHALPY, Per::Boundary, nb, 4)
                .sorted()
                .checkpointed(),
            Field::new(NAME, PARTIALS, Per::Other, 2 * wg, 16),
            Field::new(NAME, TOTALS, Per::Other, 2, 16),
        ];
        if self.sources {
            out.extend(HeatSources::fields(setup));
        }
        if self.implicit {
            out.extend(Implicit::fields(setup, self.conducting));
        }
        if self.conducting {
            out.extend(Walls::fields(setup));
        }
        out
    }

    /// Temperature (K), specific enthalpy (J/kg), liquid fraction (0 solid .. 1 liquid).
    fn views(&self, _setup: &Setup) -> Vec<View> {
        let component = |c| ViewValue::Scalar {
            field: THERMAL,
            words: 4,
            component: c,
        };
        vec![
            View {
                name: "temperature",
                value: component(0),
            },
            View {
                name: "enthalpy",
                value: ViewValue::Scalar {
                    field: ENTHALPY,
                    words: 1,
                    component: 0,
                },
            },
            View {
                name: "liquid_fraction",
                value: component(2),
            },
        ]
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        let mut c = COLUMNS.to_vec();
        if self.conducting {
            c.extend(WALL_COLUMNS);
        }
        c
    }

    fn shaders(&self) -> &'static [&'static str] {
        &[
            "enthalpy_conduction",
            "enthalpy_implicit",
            "enthalpy_sources",
            "enthalpy_temperature",
            "enthalpy_wall",
        ]
    }

    fn dt_limit(&self) -> f64 {
        self.dt_limit
    }

    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        let t = setup.thermal.as_ref().expect("a scene with heat");
        let write =
            |name: &str, bytes: &[u8]| ctx.queue.write_buffer(fields.buffer(name), 0, bytes);
        let h: Vec<f32> = t.enthalpy.iter().map(|&h| h as f32).collect();
        write(ENTHALPY, bytemuck::cast_slice(&h));
        let tags: Vec<u32> = t
            .material
            .iter()
            .zip(&t.held)
            .map(|(&m, &held)| thermal_tag(m, held))
            .collect();
        write(TAG, bytemuck::cast_slice(&tags));
        write(TABLE, bytemuck::cast_slice(&table_rows(t)));
        // mu per row, for the viscosity stage's mu(T); 0 on the header rows
        let mut mu = vec![0f32; t.tables.len()];
        for table in &t.tables {
            mu.extend(table.viscosity.iter().map(|&v| v as f32));
        }
        write(VISCOSITY_ROWS, bytemuck::cast_slice(&mu));
        let mut gamma = vec![0f32; t.tables.len()];
        for table in &t.tables {
            gamma.extend(table.surface_tension.iter().map(|&v| v as f32));
        }
        write(SURFACE_TENSION_ROWS, bytemuck::cast_slice(&gamma));
        write(WALL_THERMAL, bytemuck::cast_slice(&wall_state(t)));
        let wall_h: Vec<f32> = t.boundary_enthalpy.iter().map(|&h| h as f32).collect();
        write(WALL_ENTHALPY, bytemuck::cast_slice(&wall_h));
        if self.sources {
            HeatSources::init(ctx, setup, fields);
        }
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let fields = b.fields;
        let f = |name: &str| fields.buffer(name);
        let n = fields.field(state::POS).entries as u32;
        let count = buffers::uniform(
            ctx,
            "enthalpy.count",
            &ThermalCount {
                groups: groups(n),
                pad: [0; 3],
            },
        );
        let conduction = shaders::pipeline(ctx, "enthalpy_conduction", "main");
        let temperature = shaders::pipeline(ctx, "enthalpy_temperature", "temperature");
        let temperature_bg = buffers::bind(
            ctx,
            &temperature,
            "enthalpy.temperature",
            &[
                (0, b.params),
                (2, f(TABLE)),
                (3, f(ENTHALPY)),
                (4, f(TAG)),
                (5, f(THERMAL)),
                (6, f(PARTIALS)),
            ],
        );
        let reduce = shaders::pipeline(ctx, "enthalpy_temperature", "reduce");
        let reduce_bg = buffers::bind(
            ctx,
            &reduce,
            "enthalpy.reduce",
            &[(1, &count), (6, f(PARTIALS)), (7, f(TOTALS))],
        );
        let walls = self
            .conducting
            .then(|| Walls::new(ctx, b.params, fields, &reduce));
        let implicit = self.implicit.then(|| {
            let setup_heat = b.setup.scene.heat.as_ref().expect("a scene with heat");
            Implicit::new(
                ctx,
                b.params,
                fields,
                &conduction,
                walls.as_ref(),
                setup_heat,
            )
        });
        let sources = self
            .sources
            .then(|| HeatSources::new(ctx, b.params, fields, b.setup));
        let conduction_bg = conduction_bind(
            ctx,
            &conduction,
            b.params,
            fields,
            f(THERMAL),
            f(WALL_THERMAL),
        );
        let totals = b.readback.add(f(TOTALS), 2);
        let wall_totals = walls.as_ref().map(|w| b.readback.add(w.totals(), 2));
        Box::new(EnthalpyStage {
            n,
            mass: b.setup.mass,
            conduction: (conduction, conduction_bg),
            temperature: (temperature, temperature_bg),
            reduce: (reduce, reduce_bg),
            implicit,
            sources,
            walls,
            totals,
            wall_totals,
            explicit_limit: self.dt_limit.is_finite(),
            iterations: 0,
            _count: count,
        })
    }
}

/// A bind group of the explicit conduction pass with the temperatures in `temps` (T in x,
/// lambda in y, tag in w) and `wall_temps` (the walls').
pub(super) fn conduction_bind(
    ctx: &GpuContext,
    pipeline: &wgpu::ComputePipeline,
    params: &wgpu::Buffer,
    fields: &Fields,
    temps: &wgpu::Buffer,
    wall_temps: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let f = |name: &str| fields.buffer(name);
    buffers::bind(
        ctx,
        pipeline,
        "enthalpy.conduction",
        &[
            (0, params),
            (1, f(state::POS)),
            (2, f(state::RHO)),
            (3, f(grid::NBRS)),
            (4, f(grid::NBR_COUNT)),
            (5, temps),
            (6, f(boundary::akinci2012::POS)),
            (7, wall_temps),
            (8, f(ENTHALPY)),
            (9, f(grid::NBRS)),
        ],
    )
}

pub struct EnthalpyStage {
    n: u32,
    mass: f64,
    conduction: (wgpu::ComputePipeline, wgpu::BindGroup),
    temperature: (wgpu::ComputePipeline, wgpu::BindGroup),
    reduce: (wgpu::ComputePipeline, wgpu::BindGroup),
    implicit: Option<Implicit>,
    sources: Option<HeatSources>,
    walls: Option<Walls>,
    totals: Part<[f32; 4]>,
    wall_totals: Option<Part<[f32; 4]>>,
    /// The explicit solver, whose step is capped (for the diagnosis's hint).
    explicit_limit: bool,
    /// This step's implicit iterations.
    iterations: u32,
    _count: wgpu::Buffer,
}

impl EnthalpyStage {
    /// T, lambda, liquid fraction from h, and the reduced statistics (fluid, then walls).
    fn encode_temperature(&self, e: &mut Encoding) {
        let mut pass = e.pass("enthalpy.temperature");
        pass.set_pipeline(&self.temperature.0);
        pass.set_bind_group(0, &self.temperature.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        pass.set_pipeline(&self.reduce.0);
        pass.set_bind_group(0, &self.reduce.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        if let Some(w) = &self.walls {
            w.encode_temperature(&mut pass, &self.reduce.0);
        }
    }

    /// h += dt / rho div(lambda grad T) with the temperatures bound in `bg` (and the walls'
    /// with `walls`, the opposite flux).
    pub(super) fn encode_conduction(
        e: &mut Encoding,
        pipeline: &wgpu::ComputePipeline,
        bg: &wgpu::BindGroup,
        n: u32,
        walls: Option<(&Walls, &wgpu::BindGroup)>,
    ) {
        let mut pass = e.pass("enthalpy.conduction");
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bg, &[]);
        pass.dispatch_workgroups(groups(n), 1, 1);
        if let Some((w, bg)) = walls {
            w.encode_conduction(&mut pass, bg);
        }
    }

    /// The heat step up to the new enthalpy: sources, then conduction (explicit), or the
    /// implicit solve then conduction with its temperatures.
    fn encode_step(&mut self, e: &mut Encoding) -> Result<(), GpuError> {
        if let Some(s) = &mut self.sources {
            s.encode(e, self.n);
        }
        self.iterations = 0;
        match &mut self.implicit {
            None => {
                let walls = self.walls.as_ref().map(|w| (w, w.conduction_bind()));
                Self::encode_conduction(e, &self.conduction.0, &self.conduction.1, self.n, walls);
            }
            Some(im) => {
                self.iterations = im.encode(e, &self.conduction.0, self.walls.as_ref(), self.n)?;
            }
        }
        Ok(())
    }
}

impl Stage for EnthalpyStage {
    fn encode(&mut self, slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        if slot == Slot::Heat {
            self.encode_step(e)?;
        }
        self.encode_temperature(e);
        Ok(())
    }

    fn finish(&mut self, read: &Readout, r: &mut StepReport) -> Result<(), String> {
        let v = read.get(self.totals);
        let n = self.n.max(1) as f64;
        let (t_min, t_max) = (v[0][0] as f64, v[0][1] as f64);
        let values = [
            Cell::Real(t_min),
            Cell::Real(v[0][2] as f64 / n),
            Cell::Real(t_max),
            Cell::Real(v[0][3] as f64 * self.mass),
            Cell::Real(v[1][0] as f64 / n),
            Cell::Int(self.iterations as u64),
        ];
        r.columns.extend(COLUMNS.iter().copied().zip(values));
        let bad = |lo: f64, hi: f64| !(lo.is_finite() && hi.is_finite()) || lo <= 0.0;
        let hint = if self.explicit_limit {
            "the explicit heat solver diverges above its stable step; lower heat.explicit_dt_factor"
        } else {
            "a heat source or loss too strong for the step, or a diverging implicit solve"
        };
        let walls = self.wall_totals.map(|p| {
            let w = read.get(p);
            (w[0][0] as f64, w[0][1] as f64, w[0][3] as f64)
        });
        if let Some((lo, hi, h)) = walls {
            let values = [Cell::Real(lo), Cell::Real(hi), Cell::Real(h)];
            r.columns.extend(WALL_COLUMNS.iter().copied().zip(values));
        }
        if bad(t_min, t_max) {
            return Err(format!(
                "temperature out of range: min {t_min:.4e} K, max {t_max:.4e} K ({hint})"
            ));
        }
        if let Some((lo, hi, _)) = walls.filter(|w| bad(w.0, w.1)) {
            return Err(format!(
                "conducting wall temperature out of range: min {lo:.4e} K, max {hi:.4e} K ({hint})"
            ));
        }
        Ok(())
    }

    fn save(&self) -> serde_json::Value {
        self.implicit
            .as_ref()
            .map_or(serde_json::Value::Null, |im| im.save())
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        match &mut self.implicit {
            Some(im) => im.restore(state),
            None => Ok(()),
        }
    }
}
