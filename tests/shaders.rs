//! Every WGSL stage parses and validates with naga (no GPU needed), and the host mirrors of the
//! WGSL structs have the sizes naga lays out.

use smelt::gpu::shaders::{source, STAGES};

fn module(stage: &str) -> naga::Module {
    naga::front::wgsl::parse_str(&source(stage))
        .unwrap_or_else(|e| panic!("{stage}: {}", e.emit_to_string(&source(stage))))
}

#[test]
fn every_stage_validates() {
    for (stage, _) in STAGES {
        let m = module(stage);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&m)
        .unwrap_or_else(|e| panic!("{stage}: {}", e.emit_to_string(&source(stage))));
        assert!(!m.entry_points.is_empty(), "{stage} has no entry point");
    }
}

fn wgsl_size(stage: &str, name: &str) -> u32 {
    let m = module(stage);
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(m.to_ctx()).unwrap();
    let (handle, _) = m
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("{name} not in {stage}"));
    layouter[handle].size
}

#[test]
fn host_structs_match_wgsl_layout() {
    use smelt::sim::{params, pressure::dfsph, stats};
    assert_eq!(
        wgsl_size("dfsph_factor", "SimParams") as usize,
        size_of::<params::SimParams>()
    );
    assert_eq!(
        wgsl_size("grid_count", "Count") as usize,
        size_of::<params::Count>()
    );
    assert_eq!(
        wgsl_size("dfsph_jacobi", "SolverParams") as usize,
        size_of::<dfsph::SolverParams>()
    );
    assert_eq!(
        wgsl_size("dfsph_jacobi", "SolverControl") as usize,
        size_of::<dfsph::SolverControl>()
    );
    assert_eq!(
        wgsl_size("advect", "Stats") as usize,
        size_of::<stats::GpuStats>()
    );
    use smelt::render::gpu;
    assert_eq!(
        wgsl_size("render_particles", "RenderUniform") as usize,
        size_of::<gpu::RenderUniform>()
    );
    assert_eq!(
        wgsl_size("render_cull", "CullParams") as usize,
        size_of::<gpu::CullParams>()
    );
    assert_eq!(
        wgsl_size("render_cull", "RenderUniform") as usize,
        size_of::<gpu::RenderUniform>()
    );
    assert_eq!(
        wgsl_size("enthalpy_sources", "HeatParams") as usize,
        size_of::<smelt::sim::thermal::enthalpy::HeatParams>()
    );
    assert_eq!(
        wgsl_size("enthalpy_sources", "HeatSource") as usize,
        size_of::<smelt::sim::thermal::enthalpy::GpuHeatSource>()
    );
    assert_eq!(
        wgsl_size("enthalpy_temperature", "ThermalCount") as usize,
        size_of::<smelt::sim::thermal::enthalpy::ThermalCount>()
    );
    assert_eq!(
        wgsl_size("render_field", "FieldParams") as usize,
        size_of::<gpu::FieldParams>()
    );
    assert_eq!(
        wgsl_size("render_resolve", "ResolveParams") as usize,
        size_of::<gpu::ResolveParams>()
    );
}
