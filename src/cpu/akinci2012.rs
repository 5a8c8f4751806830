//! Boundary particle volume V_b = 1 / sum_k W(x_b - x_k), b included (Akinci et al. 2012, eq. 4);
//! the CPU twin of shaders/akinci2012_volume.wgsl.

use super::kernel::Kernel;
use glam::DVec3;

pub fn boundary_volumes(boundary: &[DVec3], kernel: &Kernel) -> Vec<f64> {
    boundary
        .iter()
        .map(|b| {
            1.0 / boundary
                .iter()
                .map(|k| kernel.w((*b - *k).length()))
                .sum::<f64>()
        })
        .collect()
}
