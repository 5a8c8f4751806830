//! The freezing surrogate, the CPU twin of shaders/freeze_hold.wgsl: a particle whose liquid
//! fraction is <= 0 is held still, v_i = 0 (a NaN fraction leaves it moving, as on the GPU).

use glam::DVec3;

/// The velocities (m/s) after the pass, from each particle's liquid fraction (thermal.z, this
/// step's heat stage; 0 solid, 1 liquid) and velocity.
pub fn freeze_hold(liquid_fraction: &[f64], v: &[DVec3]) -> Vec<DVec3> {
    liquid_fraction
        .iter()
        .zip(v)
        .map(|(&f, &v)| if f <= 0.0 { DVec3::ZERO } else { v })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Solid (fraction 0 or below) stops exactly; any liquid, however little, keeps its
    /// velocity bit for bit, and so does a NaN fraction.
    #[test]
    fn only_solid_particles_stop() {
        let f = [0.0, -0.0, -1e-3, 1e-7, 0.5, 1.0, f64::NAN];
        let v: Vec<DVec3> = (0..f.len())
            .map(|i| DVec3::new(1.0 + i as f64, -0.25, 3e-3))
            .collect();
        let out = freeze_hold(&f, &v);
        for i in 0..f.len() {
            let want = if i < 3 { DVec3::ZERO } else { v[i] };
            assert_eq!(out[i], want, "fraction {}", f[i]);
        }
    }
}
