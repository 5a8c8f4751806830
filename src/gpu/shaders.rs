//! WGSL sources, embedded at compile time (build.rs lists every file of shaders/ and
//! shaders/shared/). A file names the shared files it uses on its first line,
//! `//! include params kernel ...`; a shared file may name its own. The source of a stage is
//! every shared file it needs, each once, each after the files it names, then the stage.

use super::GpuContext;

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The shared files a WGSL text names on its first line.
fn includes(text: &str) -> impl Iterator<Item = &str> {
    text.lines()
        .next()
        .and_then(|first| first.strip_prefix("//! include "))
        .into_iter()
        .flat_map(str::split_whitespace)
}

/// The shared file `name` (its name and text), which `by` includes.
fn shared(name: &str, by: &str) -> (&'static str, &'static str) {
    SHARED
        .iter()
        .find(|(n, _)| *n == name)
        .copied()
        .unwrap_or_else(|| panic!("shader `{by}` includes unknown shared file `{name}`"))
}

/// Appends `name` and what it includes, depth first, each file once; `open` holds the files
/// being expanded, so that a cycle is named instead of looping.
fn expand(name: &str, by: &str, order: &mut Vec<&'static str>, open: &mut Vec<&'static str>) {
    let (name, text) = shared(name, by);
    if order.contains(&name) {
        return;
    }
    if open.contains(&name) {
        panic!(
            "shared shader files include each other: {} -> {name}",
            open.join(" -> ")
        );
    }
    open.push(name);
    for inner in includes(text) {
        expand(inner, name, order, open);
    }
    open.pop();
    order.push(name);
}

/// The shared files a stage's source holds, in the order they are prepended.
pub fn shared_files(stage: &str) -> Vec<&'static str> {
    let text = stage_text(stage);
    let mut order = Vec::new();
    for name in includes(text) {
        expand(name, stage, &mut order, &mut Vec::new());
    }
    order
}

fn stage_text(stage: &str) -> &'static str {
    STAGES
        .iter()
        .find(|(n, _)| *n == stage)
        .map(|(_, text)| *text)
        .unwrap_or_else(|| panic!("no shader stage `{stage}`"))
}

/// The full source of a stage: its shared files, then the stage itself.
pub fn source(stage: &str) -> String {
    let mut out = String::new();
    for name in shared_files(stage) {
        out.push_str(shared(name, stage).1);
        out.push('\n');
    }
    out.push_str(stage_text(stage));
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
