//! A parsed scene checked key by key and resolved into a Setup: the particles sampled, the
//! fluid's material and viscosity, the walls, the probes, the heat stage's inputs. Each concern
//! is one function, called in the order of its keys, so a scene's first problem is its error.

use super::bounds::{boundary_bounds, fluid_bounds, inward_room};
use super::check::Check;
use super::materials;
use super::motion::{resolve_motion, RigidMotion};
use super::render::check_render;
use super::sampling;
use super::schema::{Axis, Material, Probe, Property, Scene};
use super::setup::{BodyRange, Setup};
use super::thermal::thermal_setup;
use crate::error::SceneError;
use glam::DVec3;
use std::path::Path;

/// The scene checked (its first problem is the error) and resolved into what the simulation
/// starts from.
pub(super) fn resolve(file: &Path, mut scene: Scene) -> Result<Setup, SceneError> {
    let c = Check { file };
    let dim = scene.dimension;
    check_top_level(&c, &scene)?;
    let radius = scene.particle_radius;
    let h = 4.0 * radius;
    let gravity = match &scene.gravity {
        Some(g) => c.vector("gravity", g, dim)?,
        None => DVec3::new(0.0, -9.81, 0.0),
    };
    let (dmin, dmax) = resolve_domain(&c, &scene, h)?;
    let periodic = resolve_periodic(&c, &scene, h, dmin, dmax)?;
    resolve_materials(&c, &mut scene)?;
    check_particle_counts(&c, &scene)?;
    let Fluids {
        positions: fluid_positions,
        velocities: fluid_velocities,
        bodies,
        rest_density,
    } = resolve_fluids(&c, &mut scene, dmin, dmax)?;
    let Boundaries {
        positions: boundary_positions,
        body: boundary_body,
        group: boundary_group,
        motions: boundary_motions,
    } = resolve_boundaries(&c, &mut scene, h, (dmin, dmax), periodic)?;
    check_time(&c, &scene)?;
    check_neighbours(&c, &scene)?;
    check_render(file, &scene)?;
    check_output(&c, &scene)?;
    let force_bodies = resolve_probes(&c, &scene, &bodies, dmin, dmax)?;
    if scene.heat.is_none() {
        check_no_heat(&c, &scene)?;
    }
    let thermal = match &scene.heat {
        Some(heat) => Some(thermal_setup(&c, &scene, heat, &bodies, &boundary_body, h)?),
        None => None,
    };
    let (grid_dims, cell) = grid_cells(dim, dmin, dmax, periodic, h);
    // a volume contraction method gives each particle its own support radius (its stage says
    // how large, below); the other methods' plans read that it does
    let variable_support = super::methods::volume_contraction(&scene);
    let setup = Setup {
        file: file.to_path_buf(),
        dim,
        radius,
        h,
        support_max: h,
        variable_support,
        rest_density,
        mass: rest_density * (2.0 * radius).powi(dim as i32)
            / crate::cpu::kernel::Kernel::new(h, dim).lattice_sum(dim, 2.0 * radius),
        gravity,
        domain_min: dmin,
        domain_max: dmax,
        fluid_positions,
        fluid_velocities,
        bodies,
        boundary_force_slot: boundary_body
            .iter()
            .map(|b| {
                force_bodies
                    .iter()
                    .position(|f| f == b)
                    .map_or(u32::MAX, |s| s as u32)
            })
            .collect(),
        force_bodies: force_bodies
            .iter()
            .map(|&b| scene.boundaries[b].name.clone())
            .collect(),
        boundary_positions,
        boundary_body: boundary_body.iter().map(|&b| b as u32).collect(),
        boundary_group,
        boundary_motions,
        grid_dims,
        cell,
        periodic,
        thermal,
        scene,
        schedule: Default::default(),
    };
    check_first_step(&c, &setup)?;
    let schedule = crate::sim::schedule::Schedule::new(&setup)?;
    let Some(support_max) = schedule.support_radius_max() else {
        return Ok(Setup {
            schedule: std::sync::Arc::new(schedule),
            ..setup
        });
    };
    // volume contraction: cells as wide as the largest support radius
    let support_max = support_max.max(h);
    let (grid_dims, cell) = grid_cells(dim, dmin, dmax, periodic, support_max);
    if let Some(a) = (0..dim as usize).find(|&a| periodic[a] && grid_dims[a] < 3) {
        return c.fail(
            "domain.periodic",
            format!(
                "the {} axis is {} m long, less than three times the largest support radius \
                 {support_max:.4e} m that volume contraction gives a particle",
                ["x", "y", "z"][a],
                dmax[a] - dmin[a]
            ),
        );
    }
    Ok(Setup {
        schedule: std::sync::Arc::new(schedule),
        support_max,
        grid_dims,
        cell,
        ..setup
    })
}

/// The neighbour grid: cells of edge `edge` (m) over the domain, or along a periodic axis as
/// many as fit, so that they tile its length; the cells per axis and their edges.
fn grid_cells(
    dim: u32,
    dmin: DVec3,
    dmax: DVec3,
    periodic: [bool; 3],
    edge: f64,
) -> ([u32; 3], DVec3) {
    let cells = |a: usize| {
        let n = (dmax[a] - dmin[a]) / edge;
        (if periodic[a] { n.floor() } else { n.ceil() } as u32).max(1)
    };
    let dims = [cells(0), cells(1), if dim == 3 { cells(2) } else { 1 }];
    let cell = DVec3::from_array(std::array::from_fn(|a| {
        if periodic[a] {
            (dmax[a] - dmin[a]) / dims[a] as f64
        } else {
            edge
        }
    }));
    (dims, cell)
}

/// The dimension, the particle radius and the end time.
fn check_top_level(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    let dim = scene.dimension;
    if dim != 2 && dim != 3 {
        return c.fail("dimension", format!("must be 2 or 3 (got {dim})"));
    }
    c.positive("particle_radius", scene.particle_radius)?;
    if !(scene.end_time.is_finite() && scene.end_time >= 0.0) {
        return c.fail(
            "end_time",
            format!(
                "must be a non-negative number of seconds (got {})",
                scene.end_time
            ),
        );
    }
    Ok(())
}

/// The domain's corners (domain.min, domain.max), at least two support radii `h` apart.
fn resolve_domain(c: &Check, scene: &Scene, h: f64) -> Result<(DVec3, DVec3), SceneError> {
    let dim = scene.dimension;
    let dmin = c.vector("domain.min", &scene.domain.min, dim)?;
    let dmax = c.vector("domain.max", &scene.domain.max, dim)?;
    for a in 0..dim as usize {
        if dmax[a] - dmin[a] < 2.0 * h {
            return c.fail(
                "domain.max",
                "must exceed domain.min by at least two support radii (8R) on every axis",
            );
        }
    }
    Ok((dmin, dmax))
}

/// The periodic axes (domain.periodic), each a named axis of the scene, once, along which the
/// domain is at least three support radii long.
fn resolve_periodic(
    c: &Check,
    scene: &Scene,
    h: f64,
    dmin: DVec3,
    dmax: DVec3,
) -> Result<[bool; 3], SceneError> {
    let dim = scene.dimension as usize;
    let mut periodic = [false; 3];
    for name in &scene.domain.periodic {
        let a = match name.as_str() {
            "x" => 0,
            "y" => 1,
            "z" if dim == 3 => 2,
            _ => {
                return c.fail(
                    "domain.periodic",
                    format!(
                        "`{name}` is not an axis of this {dim}D scene (take {})",
                        ["\"x\", \"y\"", "\"x\", \"y\", \"z\""][dim - 2]
                    ),
                )
            }
        };
        if periodic[a] {
            return c.fail("domain.periodic", format!("names `{name}` twice"));
        }
        let length = dmax[a] - dmin[a];
        // as many cells as fit (the grid's count), at least three
        if (length / h).floor() < 3.0 {
            return c.fail(
                "domain.periodic",
                format!(
                    "along {name} the domain is {length} m long, under three support radii \
                     ({} m): the nearest images would not be the only neighbours",
                    3.0 * h
                ),
            );
        }
        periodic[a] = true;
    }
    Ok(periodic)
}

/// The built-in materials added where the scene does not define them, and every material's
/// density, viscosity and surface tension checked.
fn resolve_materials(c: &Check, scene: &mut Scene) -> Result<(), SceneError> {
    let contraction = super::methods::volume_contraction(scene);
    for (name, m) in materials::builtin() {
        scene.materials.entry(name.into()).or_insert(m);
    }
    for (name, m) in &scene.materials {
        let key = format!("materials.{name}.density");
        if let Property::Table(_) = m.density {
            if !contraction || scene.heat.is_none() {
                return c.fail(
                    key,
                    "a table over temperature (rho0(T)) needs [heat] and [volume_contraction] \
                     (method = \"geometric\"); else give a constant (kg/m^3)",
                );
            }
            if let Some(problem) = m.density.problem() {
                return c.fail(key, problem);
            }
        }
        c.positive(&key, m.rest_density())?;
        match &m.viscosity {
            Property::Constant(v) if !(v.is_finite() && *v >= 0.0) => {
                return c.fail(
                    format!("materials.{name}.viscosity"),
                    format!("must be >= 0 Pa s (got {v})"),
                );
            }
            p => {
                if let (Property::Table(_), Some(problem)) = (p, p.problem()) {
                    return c.fail(format!("materials.{name}.viscosity"), problem);
                }
            }
        }
        if let Some(problem) = m.surface_tension.as_ref().and_then(Property::problem) {
            return c.fail(format!("materials.{name}.surface_tension"), problem);
        }
    }
    Ok(())
}

/// The fluid bodies' particles (id order), their ranges, and the material they share (the
/// first body's).
struct Fluids {
    positions: Vec<DVec3>,
    velocities: Vec<DVec3>,
    bodies: Vec<BodyRange>,
    /// The rest density the particles are sampled at (kg/m^3): the material's at the bodies'
    /// initial temperature.
    rest_density: f64,
}

/// Each fluid body named, checked and sampled.
/// About how many (fluid, boundary) particles the scene's shapes hold, from their sizes,
/// without sampling them (sampling::fluid_count, boundary_count).
pub fn particle_estimate(scene: &Scene) -> (f64, f64) {
    let (dim, r) = (scene.dimension, scene.particle_radius);
    let fluid = scene
        .fluids
        .iter()
        .map(|b| sampling::fluid_count(&b.shape, dim, r))
        .sum();
    let boundary = scene
        .boundaries
        .iter()
        .map(|b| match b.spacing.unwrap_or(2.0 * r) {
            s if s > 0.0 => b.layers as f64 * sampling::boundary_count(&b.shape, dim, s),
            _ => 0.0,
        })
        .sum();
    (fluid, boundary)
}

/// Particles smelt indexes at most (32-bit indices, with room for the grid's sentinels).
const MAX_PARTICLES: f64 = 2_000_000_000.0;
/// Host memory per particle while a scene is sampled and uploaded (bytes): positions and
/// velocities in f64, their f32 copies for the GPU, ids; a scene of 15.6 million particles
/// held 1.1 GB when the adapter refused it.
const HOST_BYTES_PER_PARTICLE: f64 = 100.0;

/// The particle counts estimated from the shapes, before any is sampled, so that a scene too
/// large for 32-bit indices or for the host's memory is refused at once (sampling it would
/// take minutes and then the machine's memory) and names the count, the bytes and the limit.
fn check_particle_counts(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    let r = scene.particle_radius;
    if r.is_nan() || r <= 0.0 {
        // refused with its own message where it is checked
        return Ok(());
    }
    let (fluid, boundary) = particle_estimate(scene);
    let total = fluid + boundary;
    let counts = format!(
        "about {total:.3e} particles ({fluid:.3e} fluid, {boundary:.3e} boundary) at R = {r} m"
    );
    if total > MAX_PARTICLES {
        return c.fail(
            "particle_radius",
            format!("{counts}; smelt holds at most {MAX_PARTICLES:.1e}: use a larger particle_radius or smaller bodies"),
        );
    }
    if let Some(available) = crate::sim::host_available_bytes() {
        let needed = total * HOST_BYTES_PER_PARTICLE;
        if needed > 0.8 * available as f64 {
            return c.fail(
                "particle_radius",
                format!(
                    "{counts}; sampling them needs about {:.1} GB of host memory ({HOST_BYTES_PER_PARTICLE} B each) and this machine has {:.1} GB available: use a larger particle_radius or smaller bodies",
                    needed / 1e9,
                    available as f64 / 1e9
                ),
            );
        }
    }
    Ok(())
}

fn resolve_fluids(
    c: &Check,
    scene: &mut Scene,
    dmin: DVec3,
    dmax: DVec3,
) -> Result<Fluids, SceneError> {
    let dim = scene.dimension;
    let radius = scene.particle_radius;
    if scene.fluids.is_empty() {
        return c.fail("fluid", "the scene has no [[fluid]] body");
    }
    let mut fluid_positions = Vec::new();
    let mut fluid_velocities = Vec::new();
    let mut bodies = Vec::new();
    let mut material: Option<(String, Material, f64)> = None;
    for (i, body) in scene.fluids.iter_mut().enumerate() {
        let key = format!("fluid[{i}]");
        if body.name.is_empty() {
            body.name = format!("fluid{i}");
        }
        let Some(m) = scene.materials.get(&body.material) else {
            return c.fail(
                format!("{key}.material"),
                format!("no material named `{}`", body.material),
            );
        };
        // the rest density the body is sampled at: rho0(T) at its initial temperature
        let start = m.density.at(body
            .temperature
            .unwrap_or(super::thermal::DEFAULT_TEMPERATURE));
        match &material {
            Some((first, fm, rho))
                if *rho != start || (scene.heat.is_none() && fm.viscosity != m.viscosity) =>
            {
                return c.fail(
                    format!("{key}.material"),
                    format!("all fluid bodies must start at one density (and without [heat] share one viscosity) in this version: one particle mass (`{first}` at {rho} kg/m^3 and `{}` at {start} kg/m^3); their thermal properties may differ", body.material),
                );
            }
            None => material = Some((body.material.clone(), m.clone(), start)),
            _ => {}
        }
        let (lo, hi) = fluid_bounds(c, &key, &body.shape, dim)?;
        c.inside(&format!("{key}.shape"), lo, hi, dmin, dmax, dim)?;
        let v = match &body.velocity {
            Some(v) => c.vector(&format!("{key}.velocity"), v, dim)?,
            None => DVec3::ZERO,
        };
        let pts = sampling::sample_fluid(&body.shape, dim, radius);
        if pts.is_empty() {
            return c.fail(
                format!("{key}.shape"),
                format!("holds no particle at particle_radius = {radius} m"),
            );
        }
        let start = fluid_positions.len() as u32;
        fluid_velocities.extend(std::iter::repeat_n(v, pts.len()));
        fluid_positions.extend(pts);
        bodies.push(BodyRange {
            name: body.name.clone(),
            start,
            end: fluid_positions.len() as u32,
        });
    }
    let (_, _, rest_density) = material.expect("at least one fluid");
    Ok(Fluids {
        positions: fluid_positions,
        velocities: fluid_velocities,
        bodies,
        rest_density,
    })
}

/// The boundary volume scale, then each boundary body named, checked and sampled: its
/// particles, and per particle the index of its body.
fn resolve_boundaries(
    c: &Check,
    scene: &mut Scene,
    h: f64,
    (dmin, dmax): (DVec3, DVec3),
    periodic: [bool; 3],
) -> Result<Boundaries, SceneError> {
    let dim = scene.dimension;
    let radius = scene.particle_radius;
    let gamma = scene.pressure.boundary_volume_scale;
    if !(gamma.is_finite() && gamma > 0.0 && gamma <= 20.0) {
        return c.fail(
            "pressure.boundary_volume_scale",
            format!("must be in (0, 20] (got {gamma})"),
        );
    }
    if gamma != 1.0 && scene.heat.is_some() {
        return c.fail(
            "pressure.boundary_volume_scale",
            format!(
                "{gamma} with [heat]: the heat stage (fluid-wall conduction, the free surface \
                 that takes heat sources and losses) is calibrated for walls at scale 1 only"
            ),
        );
    }
    let end_time = scene.end_time;
    let surface_tension = scene.surface_tension.is_some();
    let mut boundary_positions = Vec::new();
    // per boundary particle: the index of its body, and its motion group
    let mut boundary_body = Vec::new();
    let mut boundary_group = Vec::new();
    let mut motions = Vec::new();
    let mut boundary_names = std::collections::HashSet::new();
    for (i, body) in scene.boundaries.iter_mut().enumerate() {
        let key = format!("boundary[{i}]");
        if body.name.is_empty() {
            body.name = format!("boundary{i}");
        }
        if !boundary_names.insert(body.name.clone()) {
            return c.fail(
                format!("{key}.name"),
                format!("`{}` names another boundary body too", body.name),
            );
        }
        let spacing = body.spacing.unwrap_or(2.0 * radius);
        c.positive(&format!("{key}.spacing"), spacing)?;
        if spacing > h {
            return c.fail(
                format!("{key}.spacing"),
                format!("{spacing} m leaves gaps wider than the support radius {h} m"),
            );
        }
        if body.layers == 0 {
            return c.fail(format!("{key}.layers"), "must be at least 1");
        }
        let offset = match body.offset {
            Some(offset) => offset,
            None if gamma == 1.0 => 1.2 * radius,
            None => match crate::cpu::akinci2012::rest_density_offset(
                dim,
                radius,
                spacing,
                body.layers,
                gamma,
            ) {
                Some(offset) => offset,
                None => {
                    return c.fail(
                        "pressure.boundary_volume_scale",
                        format!(
                            "{gamma} is too small for {key}: even with its layer on the \
                             surface the fluid in front of it stays below rest density"
                        ),
                    )
                }
            },
        };
        if !(offset.is_finite() && (0.0..h).contains(&offset)) {
            return c.fail(
                format!("{key}.offset"),
                format!("must be >= 0 and below the support radius {h} m (got {offset})"),
            );
        }
        if !(body.adhesion.is_finite() && body.adhesion >= 0.0) {
            return c.fail(
                format!("{key}.adhesion"),
                format!("must be >= 0 (N/m; got {})", body.adhesion),
            );
        }
        if body.adhesion > 0.0 && !surface_tension {
            return c.fail(
                format!("{key}.adhesion"),
                "needs [surface_tension] (method = \"jeske2023\"): adhesion is part of it",
            );
        }
        // the resolved values, for `smelt check` and run.json
        body.spacing = Some(spacing);
        body.offset = Some(offset);
        boundary_bounds(c, &key, &body.shape, dim)?;
        let depth = offset + (body.layers - 1) as f64 * spacing;
        if let Some(room) = inward_room(&body.shape, dim) {
            if depth >= room {
                return c.fail(
                    format!("{key}.layers"),
                    format!(
                        "{} layers reach {depth} m behind the surface, through the body \
                         ({room} m to its middle)",
                        body.layers
                    ),
                );
            }
        }
        let mut pts: Vec<DVec3> = (0..body.layers)
            .flat_map(|k| {
                sampling::sample_boundary(&body.shape, dim, spacing, offset + k as f64 * spacing)
            })
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| {
                (a.min(*p), b.max(*p))
            });
        c.inside(&format!("{key}.shape"), lo, hi, dmin, dmax, dim)?;
        if periodic.contains(&true) {
            pts = sampling::onto_lower_faces(pts, (dmin, dmax), periodic, spacing);
        }
        let group = match &body.motion {
            Some(motion) => {
                motions.push(resolve_motion(
                    c,
                    &key,
                    &body.name,
                    motion,
                    &body.shape,
                    &pts,
                    dim,
                    end_time,
                    (dmin, dmax),
                    periodic,
                )?);
                motions.len() as u32
            }
            None => 0,
        };
        boundary_group.extend(std::iter::repeat_n(group, pts.len()));
        boundary_body.extend(std::iter::repeat_n(i, pts.len()));
        boundary_positions.extend(pts);
    }
    Ok(Boundaries {
        positions: boundary_positions,
        body: boundary_body,
        group: boundary_group,
        motions,
    })
}

/// The sampled walls: per boundary particle its position, body and motion group (0: static,
/// k: moving as motions[k - 1]).
struct Boundaries {
    positions: Vec<DVec3>,
    body: Vec<usize>,
    group: Vec<u32>,
    motions: Vec<RigidMotion>,
}

/// The time step's settings.
fn check_time(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    let t = &scene.time;
    c.positive("time.cfl_factor", t.cfl_factor)?;
    c.positive("time.dt_min", t.dt_min)?;
    c.positive("time.dt_max", t.dt_max)?;
    c.positive("time.dt_initial", t.dt_initial)?;
    if t.dt_min > t.dt_max {
        return c.fail(
            "time.dt_min",
            format!("{} s is above time.dt_max = {} s", t.dt_min, t.dt_max),
        );
    }
    if !(t.retry_factor > 0.0 && t.retry_factor < 1.0) {
        return c.fail(
            "time.retry_factor",
            format!("must be a fraction in (0, 1) (got {})", t.retry_factor),
        );
    }
    if t.max_retries > 10 {
        return c.fail(
            "time.max_retries",
            format!("must be at most 10 (got {})", t.max_retries),
        );
    }
    if !(t.growth >= 1.0 && t.growth.is_finite()) {
        return c.fail(
            "time.growth",
            format!("must be a factor of at least 1 (got {})", t.growth),
        );
    }
    if !(t.grow_below > 0.0 && t.grow_below <= 1.0) {
        return c.fail(
            "time.grow_below",
            format!("must be a fraction in (0, 1] (got {})", t.grow_below),
        );
    }
    Ok(())
}

/// The neighbour list capacity.
fn check_neighbours(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    let cap = scene.neighbours.capacity;
    if !(8..=4096).contains(&cap) || !cap.is_multiple_of(4) {
        return c.fail(
            "neighbours.capacity",
            format!("must be a multiple of 4 between 8 and 4096 (got {cap})"),
        );
    }
    Ok(())
}

/// The output settings.
fn check_output(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    c.positive("output.interval", scene.output.interval)?;
    if scene.output.checkpoint_every == 0 {
        return c.fail("output.checkpoint_every", "must be at least 1 step");
    }
    Ok(())
}

/// Each probe checked: a usable, unique name, its axis, point, field and body; returns the
/// boundary bodies that force probes read, in the order of their first probe.
fn resolve_probes(
    c: &Check,
    scene: &Scene,
    bodies: &[BodyRange],
    dmin: DVec3,
    dmax: DVec3,
) -> Result<Vec<usize>, SceneError> {
    let dim = scene.dimension;
    let mut names = std::collections::HashSet::new();
    // boundary bodies with a force probe, in the order of their first probe
    let mut force_bodies = Vec::new();
    for (i, probe) in scene.probes.iter().enumerate() {
        let key = format!("probe[{i}]");
        let name = probe.name();
        if name.is_empty() || name == "time" || name.contains([',', '"', '\n']) {
            return c.fail(
                format!("{key}.name"),
                format!("`{name}` is not a usable column name"),
            );
        }
        if !names.insert(name.to_string()) {
            return c.fail(
                format!("{key}.name"),
                format!("`{name}` is used by another probe"),
            );
        }
        let body = match probe {
            Probe::Extent { body, axis, .. } => {
                check_axis(c, &key, *axis, dim)?;
                body
            }
            Probe::Total { body, .. } => body,
            Probe::Force { body, axis, .. } => {
                check_axis(c, &key, *axis, dim)?;
                if !scene.flow.enabled {
                    return c.fail(
                        format!("{key}.type"),
                        "a force probe needs flow (flow.enabled = true): without it there is no pressure",
                    );
                }
                let Some(b) = scene.boundaries.iter().position(|w| &w.name == body) else {
                    return c.fail(
                        format!("{key}.body"),
                        format!("no boundary body named `{body}`"),
                    );
                };
                if !force_bodies.contains(&b) {
                    force_bodies.push(b);
                }
                &None
            }
            Probe::Field { point, field, .. } => {
                let p = c.vector(&format!("{key}.point"), point, dim)?;
                let n = dim as usize;
                if (0..n).any(|a| p[a] < dmin[a] || p[a] > dmax[a]) {
                    let f = |v: DVec3| format!("{:?}", &v.to_array()[..n]);
                    return c.fail(
                        format!("{key}.point"),
                        format!(
                            "{} lies outside the domain {} .. {}",
                            f(p),
                            f(dmin),
                            f(dmax)
                        ),
                    );
                }
                if field.needs_heat() && scene.heat.is_none() {
                    return c.fail(format!("{key}.field"), "exists only in a scene with [heat]");
                }
                &None
            }
            Probe::Crossing {
                from,
                to,
                field,
                value,
                ..
            } => {
                let a = c.vector(&format!("{key}.from"), from, dim)?;
                let b = c.vector(&format!("{key}.to"), to, dim)?;
                if (b - a).length() <= 0.0 {
                    return c.fail(format!("{key}.to"), "must differ from `from`");
                }
                if !value.is_finite() {
                    return c.fail(format!("{key}.value"), "must be a finite number");
                }
                if field.needs_heat() && scene.heat.is_none() {
                    return c.fail(format!("{key}.field"), "exists only in a scene with [heat]");
                }
                &None
            }
        };
        if let Some(b) = body {
            if !bodies.iter().any(|r| &r.name == b) {
                return c.fail(format!("{key}.body"), format!("no fluid body named `{b}`"));
            }
        }
    }
    Ok(force_bodies)
}

/// A probe's axis exists in the scene's dimension.
fn check_axis(c: &Check, key: &str, axis: Axis, dim: u32) -> Result<(), SceneError> {
    if dim == 2 && axis == Axis::Z {
        return c.fail(format!("{key}.axis"), "a 2D scene has no z axis");
    }
    Ok(())
}

/// Thermal settings in a scene without [heat]: errors, as they would be silently ignored.
fn check_no_heat(c: &Check, scene: &Scene) -> Result<(), SceneError> {
    if !scene.heat_sources.is_empty() {
        return c.fail("heat_source", "heat sources need [heat]");
    }
    for (i, b) in scene.fluids.iter().enumerate() {
        if b.temperature.is_some() {
            return c.fail(
                format!("fluid[{i}].temperature"),
                "temperatures need [heat]",
            );
        }
        if b.hold_temperature {
            return c.fail(
                format!("fluid[{i}].hold_temperature"),
                "holding a temperature needs [heat]",
            );
        }
    }
    for (i, b) in scene.boundaries.iter().enumerate() {
        if b.temperature.is_some() {
            return c.fail(
                format!("boundary[{i}].temperature"),
                "temperatures need [heat]",
            );
        }
        if b.material.is_some() {
            return c.fail(
                format!("boundary[{i}].material"),
                "a wall's material is for heat conduction: it needs [heat]",
            );
        }
    }
    Ok(())
}

/// time.dt_min no longer than the CFL bound at the fastest initial velocity.
fn check_first_step(c: &Check, setup: &Setup) -> Result<(), SceneError> {
    // a body launched so fast that even dt_min breaks the CFL bound would stop at step 1
    let dt_min = setup.scene.time.dt_min;
    if let Some(cfl) = setup.initial_cfl_dt().filter(|&cfl| cfl < dt_min) {
        return c.fail(
            "time.dt_min",
            format!(
                "{dt_min} s is above the CFL bound {cfl:.3e} s of the fastest initial velocity: \
                 the run would stop at its first step; lower time.dt_min"
            ),
        );
    }
    Ok(())
}
