//! Boundary particle volume V_b = 1 / sum_k W(x_b - x_k), b included (Akinci et al. 2012, eq. 4);
//! the CPU twin of shaders/akinci2012_volume.wgsl. The fluid's pressure force on boundary
//! bodies: the twin of shaders/akinci2012_force.wgsl. Where the boundary layer sits behind a
//! wall surface so that the fluid in front of it has rest density (`rest_density_offset`).

use super::dfsph::boundary_kappa;
use super::kernel::Kernel;
use glam::DVec3;

pub fn boundary_volumes(boundary: &[DVec3], kernel: &Kernel) -> Vec<f64> {
    boundary_volumes_by_group(boundary, &vec![0; boundary.len()], kernel)
}

/// The same over the particles of each one's motion group only (`groups`, one per particle:
/// 0 every static body, k a moving body alone), as akinci2012_volume.wgsl.
pub fn boundary_volumes_by_group(boundary: &[DVec3], groups: &[u32], kernel: &Kernel) -> Vec<f64> {
    boundary
        .iter()
        .zip(groups)
        .map(|(b, g)| {
            1.0 / boundary
                .iter()
                .zip(groups)
                .filter(|(_, k)| *k == g)
                .map(|(k, _)| kernel.w((*b - *k).length()))
                .sum::<f64>()
        })
        .collect()
}

/// The pressure force the fluid exerts on each boundary body `s < slots`: sum_i m k_i
/// sum_{b: slot_b = s} V_b grad W(x_i - x_b) (V_b as given: gamma times the Akinci volume,
/// pressure.boundary_volume_scale), with k_i = kappa_i + kappa_v,i, each counted
/// where its magnitude exceeds 1e-5 (as the boundary term of the pressure acceleration).
/// Brute force over all pairs.
pub fn boundary_force(
    x: &[DVec3],
    kappa: &[(f64, f64)],
    boundary: &[(DVec3, f64, u32)],
    slots: usize,
    mass: f64,
    kernel: &Kernel,
) -> Vec<DVec3> {
    let mut out = vec![DVec3::ZERO; slots];
    for (xi, &(kd, kv)) in x.iter().zip(kappa) {
        let k = boundary_kappa(kd) + boundary_kappa(kv);
        for &(xb, vb, s) in boundary {
            if (s as usize) < slots {
                out[s as usize] += mass * k * vb * kernel.grad(*xi - xb);
            }
        }
    }
    out
}

/// How far behind a planar wall surface the first boundary layer must sit for a fluid lattice
/// particle R in front of the surface to have rest density: the fluid a half lattice of spacing
/// 2R (mass rho0 (2R)^d / lattice sum, as the scene samples it), the wall `layers` square layers
/// `spacing` apart, each particle of volume `volume_scale` V_b (Akinci V_b of its layer, over
/// all layers). The
/// particle sits above a boundary particle. None where no offset in [0, h - R) gives rest
/// density (a volume scale too small to hold the fluid even with the layer on the surface).
pub fn rest_density_offset(
    dim: u32,
    radius: f64,
    spacing: f64,
    layers: u32,
    volume_scale: f64,
) -> Option<f64> {
    let h = 4.0 * radius;
    let kernel = Kernel::new(h, dim);
    let s = 2.0 * radius;
    let reach = |step: f64| (h / step).ceil() as i64 + 1;
    let plane = |step: f64| square_plane(dim, step, reach(step));
    // the fluid particle at the origin, its lattice rows at y = 2R j above the row at y = 0
    let fluid: f64 = (0..=reach(s))
        .flat_map(|j| plane(s).into_iter().map(move |(x, z)| (x, j as f64 * s, z)))
        .map(|(x, y, z)| kernel.w(DVec3::new(x, y, z).length()))
        .sum::<f64>()
        * s.powi(dim as i32)
        / kernel.lattice_sum(dim, s);
    let wall = plane(spacing);
    // the kernel sum of one layer's plane at a distance d from a point on its normal
    let plane_sum = |d: f64| -> f64 {
        wall.iter()
            .map(|&(x, z)| kernel.w(DVec3::new(x, d, z).length()))
            .sum()
    };
    // gamma V_b of each layer: its sum over every layer of the wall, itself included
    let volumes: Vec<f64> = (0..layers as i64)
        .map(|l| {
            volume_scale
                / (0..layers as i64)
                    .map(|k| plane_sum((l - k) as f64 * spacing))
                    .sum::<f64>()
        })
        .collect();
    let density = |offset: f64| {
        fluid
            + volumes
                .iter()
                .enumerate()
                .map(|(l, v)| v * plane_sum(radius + offset + l as f64 * spacing))
                .sum::<f64>()
    };
    let (mut lo, mut hi) = (0.0, h - radius);
    if density(lo) < 1.0 || density(hi) > 1.0 {
        return None;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if density(mid) > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The in-plane coordinates (x, z) of a square lattice of spacing `step`, `n` points to either
/// side of the origin (a line along x in 2D).
fn square_plane(dim: u32, step: f64, n: i64) -> Vec<(f64, f64)> {
    let zs: Vec<i64> = if dim == 3 {
        (-n..=n).collect()
    } else {
        vec![0]
    };
    (-n..=n)
        .flat_map(|i| zs.iter().map(move |&k| (i as f64 * step, k as f64 * step)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The offsets worked out by hand on the same lattices (one layer at spacing 2R): the
    /// default 1.2 R for volume scale 1 is within 0.03 R of the rest-density distance in 2D
    /// and 3D; a larger scale puts the layer further back; a scale too small has no offset.
    #[test]
    fn rest_density_offsets_of_a_planar_wall() {
        let r = 0.01;
        for (dim, scale, want) in [
            (2, 1.0, 1.225),
            (3, 1.0, 1.196),
            (2, 6.0, 1.962),
            (3, 6.0, 1.901),
        ] {
            let got = rest_density_offset(dim, r, 2.0 * r, 1, scale).unwrap() / r;
            assert!((got - want).abs() < 2e-3, "{dim}D scale {scale}: {got} R");
        }
        assert!(rest_density_offset(3, r, 2.0 * r, 1, 0.05).is_none());
        // a second layer behind the first lowers V_b, so the first layer must come closer
        let two = rest_density_offset(2, r, 2.0 * r, 2, 1.0).unwrap();
        assert!(two < rest_density_offset(2, r, 2.0 * r, 1, 1.0).unwrap());
    }

    /// The mirror condition behind scale 6: at the rest-density offset the wall's density
    /// gradient at a particle R in front of it is about twice that of the fluid row above the
    /// particle (within 3 %), where at scale 1 it is only 1.15 times.
    #[test]
    fn scale_six_doubles_the_walls_density_gradient() {
        let r = 0.01;
        let (h, s) = (4.0 * r, 2.0 * r);
        for dim in [2u32, 3] {
            let kernel = Kernel::new(h, dim);
            let mass = s.powi(dim as i32) / kernel.lattice_sum(dim, s); // in rho0
            let plane = square_plane(dim, s, 3);
            // d rho / d y of the particle at the origin from the row one spacing above it
            let row: f64 = plane
                .iter()
                .map(|&(x, z)| mass * kernel.grad(DVec3::new(-x, -s, -z)).y)
                .sum();
            let wall = |scale: f64| {
                let offset = rest_density_offset(dim, r, s, 1, scale).unwrap();
                let vb = 1.0
                    / plane
                        .iter()
                        .map(|&(x, z)| kernel.w(DVec3::new(x, 0.0, z).length()))
                        .sum::<f64>();
                plane
                    .iter()
                    .map(|&(x, z)| scale * vb * kernel.grad(DVec3::new(-x, r + offset, -z)).y)
                    .sum::<f64>()
            };
            let (one, six) = (wall(1.0) / -row, wall(6.0) / -row);
            assert!((one - 1.15).abs() < 0.03, "{dim}D scale 1: {one}");
            assert!((six - 2.0).abs() < 0.06, "{dim}D scale 6: {six}");
        }
    }
}
