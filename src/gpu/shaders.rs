//! WGSL sources, embedded at compile time. A stage file names the shared files it needs on its
//! first line (`//! include params kernel ...`); they are prepended in that order.

use super::GpuContext;

/// Shared definitions in shaders/shared/.
const SHARED: &[(&str, &str)] = &[
    (
        "conduction",
        include_str!("../../shaders/shared/conduction.wgsl"),
    ),
    ("dfsph", include_str!("../../shaders/shared/dfsph.wgsl")),
    (
        "dfsph_divergence",
        include_str!("../../shaders/shared/dfsph_divergence.wgsl"),
    ),
    (
        "dfsph_pressure_accel",
        include_str!("../../shaders/shared/dfsph_pressure_accel.wgsl"),
    ),
    (
        "enthalpy",
        include_str!("../../shaders/shared/enthalpy.wgsl"),
    ),
    ("grid", include_str!("../../shaders/shared/grid.wgsl")),
    ("kernel", include_str!("../../shaders/shared/kernel.wgsl")),
    (
        "neighbours",
        include_str!("../../shaders/shared/neighbours.wgsl"),
    ),
    ("params", include_str!("../../shaders/shared/params.wgsl")),
    ("render", include_str!("../../shaders/shared/render.wgsl")),
    ("stats", include_str!("../../shaders/shared/stats.wgsl")),
    ("thermal", include_str!("../../shaders/shared/thermal.wgsl")),
    (
        "thermal_stats",
        include_str!("../../shaders/shared/thermal_stats.wgsl"),
    ),
];

/// One compute stage per file in shaders/.
pub const STAGES: &[(&str, &str)] = &[
    ("advect", include_str!("../../shaders/advect.wgsl")),
    (
        "akinci2012_force",
        include_str!("../../shaders/akinci2012_force.wgsl"),
    ),
    (
        "akinci2012_volume",
        include_str!("../../shaders/akinci2012_volume.wgsl"),
    ),
    (
        "bench_pairs",
        include_str!("../../shaders/bench_pairs.wgsl"),
    ),
    (
        "dfsph_apply",
        include_str!("../../shaders/dfsph_apply.wgsl"),
    ),
    (
        "dfsph_check",
        include_str!("../../shaders/dfsph_check.wgsl"),
    ),
    (
        "dfsph_factor",
        include_str!("../../shaders/dfsph_factor.wgsl"),
    ),
    (
        "dfsph_jacobi",
        include_str!("../../shaders/dfsph_jacobi.wgsl"),
    ),
    (
        "dfsph_pressure_accel",
        include_str!("../../shaders/dfsph_pressure_accel.wgsl"),
    ),
    (
        "dfsph_source",
        include_str!("../../shaders/dfsph_source.wgsl"),
    ),
    (
        "enthalpy_conduction",
        include_str!("../../shaders/enthalpy_conduction.wgsl"),
    ),
    (
        "enthalpy_implicit",
        include_str!("../../shaders/enthalpy_implicit.wgsl"),
    ),
    (
        "enthalpy_sources",
        include_str!("../../shaders/enthalpy_sources.wgsl"),
    ),
    (
        "enthalpy_temperature",
        include_str!("../../shaders/enthalpy_temperature.wgsl"),
    ),
    (
        "enthalpy_wall",
        include_str!("../../shaders/enthalpy_wall.wgsl"),
    ),
    (
        "freeze_hold",
        include_str!("../../shaders/freeze_hold.wgsl"),
    ),
    ("grid_count", include_str!("../../shaders/grid_count.wgsl")),
    (
        "grid_neighbours",
        include_str!("../../shaders/grid_neighbours.wgsl"),
    ),
    (
        "grid_permute",
        include_str!("../../shaders/grid_permute.wgsl"),
    ),
    (
        "integrate_velocity",
        include_str!("../../shaders/integrate_velocity.wgsl"),
    ),
    ("prefix_sum", include_str!("../../shaders/prefix_sum.wgsl")),
    (
        "render_cull",
        include_str!("../../shaders/render_cull.wgsl"),
    ),
    (
        "render_field",
        include_str!("../../shaders/render_field.wgsl"),
    ),
    (
        "render_particles",
        include_str!("../../shaders/render_particles.wgsl"),
    ),
    (
        "render_resolve",
        include_str!("../../shaders/render_resolve.wgsl"),
    ),
    (
        "stats_reduce",
        include_str!("../../shaders/stats_reduce.wgsl"),
    ),
    (
        "viscosity_monaghan2005",
        include_str!("../../shaders/viscosity_monaghan2005.wgsl"),
    ),
];

/// The full source of a stage: its shared includes, then the stage itself.
pub fn source(stage: &str) -> String {
    let (_, text) = STAGES
        .iter()
        .find(|(n, _)| *n == stage)
        .unwrap_or_else(|| panic!("no shader stage `{stage}`"));
    let mut out = String::new();
    if let Some(first) = text.lines().next() {
        if let Some(list) = first.strip_prefix("//! include ") {
            for name in list.split_whitespace() {
                let (_, shared) = SHARED.iter().find(|(n, _)| *n == name).unwrap_or_else(|| {
                    panic!("shader `{stage}` includes unknown shared file `{name}`")
                });
                out.push_str(shared);
                out.push('\n');
            }
        }
    }
    out.push_str(text);
    out
}

/// The module of a stage, labelled by its name.
pub fn module(ctx: &GpuContext, stage: &str) -> wgpu::ShaderModule {
    ctx.device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(stage),
            source: wgpu::ShaderSource::Wgsl(source(stage).into()),
        })
}

/// A compute pipeline for one entry point of a stage, labelled `stage.entry`; the bind group
/// layout is derived from the shader.
pub fn pipeline(ctx: &GpuContext, stage: &str, entry: &str) -> wgpu::ComputePipeline {
    let label = format!("{stage}.{entry}");
    let module = module(ctx, stage);
    ctx.device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(&label),
            layout: None,
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
}
