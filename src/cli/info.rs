//! `smelt info`: the adapters wgpu can see and their limits.

use smelt::gpu::context;

pub fn info_command() {
    let adapters = context::list_adapters();
    if adapters.is_empty() {
        println!("no adapters; install a Vulkan driver or mesa-vulkan-drivers (software)");
    }
    for a in adapters {
        let i = a.get_info();
        let l = a.limits();
        println!(
            "{} ({:?}, {:?}), driver {} {}",
            i.name, i.backend, i.device_type, i.driver, i.driver_info
        );
        println!(
            "  max_storage_buffer_binding_size {} MiB, max_buffer_size {} MiB, storage buffers/stage {}, \
             workgroups/dim {}, invocations/workgroup {}, timestamps {}, early depth test {}",
            l.max_storage_buffer_binding_size >> 20,
            l.max_buffer_size >> 20,
            l.max_storage_buffers_per_shader_stage,
            l.max_compute_workgroups_per_dimension,
            l.max_compute_invocations_per_workgroup,
            a.features().contains(wgpu::Features::TIMESTAMP_QUERY),
            a.features().contains(wgpu::Features::SHADER_EARLY_DEPTH_TEST)
        );
    }
}
