//! Symplectic Euler, position half, and the step statistics: the CPU twin of
//! shaders/advect.wgsl with shared/stats.wgsl and stats_reduce.wgsl:
//! x_i <- x_i + dt v_i, wrapped back into the domain along its periodic axes, then over the
//! fluid particles
//! - kinetic energy sum 1/2 m |v_i|^2 (J; J/m in 2D),
//! - potential energy sum -m g . (x_i - x_low) with the new x_i, x_low the domain's corner
//!   lowest along g (per axis: domain_min where g < 0, else domain_max), so each term is >= 0
//!   inside the domain; g's components along periodic axes left out (a body force there),
//! - volume sum m / rho_i (m^3; m^2 in 2D),
//! - max |v_i|^2 and the id of that particle, max rho_i / rho0 - 1 and its id (rho at the start
//!   of the step),
//! - bad particles: |v|^2, x_x + x_y + x_z or rho not finite (|value| <= 3e38, f32's range, as
//!   the shader tests it) or the new x outside [domain_min, domain_max]; their count and
//!   smallest id (u32::MAX if none).
//!
//! The maxima merge as stats_merge does (the right one replaces the left only where strictly
//! larger), folded in index order from particle 0's record: here a tie goes to the lowest
//! index and a NaN is never the maximum unless it is particle 0's. The GPU folds in its
//! reduction trees' order (slot l with slot l + stride), so its tie goes to whichever the
//! tree keeps on the left (of indices 1 and 64 in one workgroup: 64), and a NaN on the left of
//! a merge stays; compare the ids only where the maximum is unique and finite. The GPU sums in
//! f32 in its tree order; these in f64 in index order.

use glam::DVec3;

/// What advect.wgsl reads of SimParams.
#[derive(Clone, Copy, Debug)]
pub struct AdvectParams {
    /// The step (s).
    pub dt: f64,
    /// Fluid particle mass (kg; kg/m in 2D).
    pub mass: f64,
    /// rho0 (kg/m^3; kg/m^2 in 2D).
    pub rest_density: f64,
    /// m/s^2.
    pub gravity: DVec3,
    /// The domain's corners (m).
    pub domain_min: DVec3,
    pub domain_max: DVec3,
    /// The domain's length along each periodic axis (m), 0 along the others (Setup::period).
    pub period: DVec3,
}

/// The step statistics, the fields of shared/stats.wgsl `Stats` in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdvectStats {
    pub kinetic_energy: f64,
    pub potential_energy: f64,
    pub volume: f64,
    pub speed2_max: f64,
    pub speed_max_id: u32,
    pub compression_max: f64,
    pub compression_max_id: u32,
    pub bad: u32,
    pub bad_id: u32,
}

impl AdvectStats {
    /// stats_empty: the record of no particle.
    pub const EMPTY: AdvectStats = AdvectStats {
        kinetic_energy: 0.0,
        potential_energy: 0.0,
        volume: 0.0,
        speed2_max: 0.0,
        speed_max_id: u32::MAX,
        compression_max: -1.0e30,
        compression_max_id: u32::MAX,
        bad: 0,
        bad_id: u32::MAX,
    };

    /// stats_merge(self, b).
    fn merge(self, b: AdvectStats) -> AdvectStats {
        let mut r = self;
        r.kinetic_energy += b.kinetic_energy;
        r.potential_energy += b.potential_energy;
        r.volume += b.volume;
        if b.speed2_max > self.speed2_max {
            r.speed2_max = b.speed2_max;
            r.speed_max_id = b.speed_max_id;
        }
        if b.compression_max > self.compression_max {
            r.compression_max = b.compression_max;
            r.compression_max_id = b.compression_max_id;
        }
        r.bad += b.bad;
        r.bad_id = self.bad_id.min(b.bad_id);
        r
    }
}

/// The new positions (m) and the statistics, from the velocities (m/s, after the pressure
/// solves and freezing), densities (kg/m^3, from the start of the step), particle ids and
/// positions (m) of the fluid particles, in the shader's binding order.
pub fn advect(
    params: &AdvectParams,
    v: &[DVec3],
    rho: &[f64],
    ids: &[u32],
    x: &[DVec3],
) -> (Vec<DVec3>, AdvectStats) {
    let finite = |a: f64| a.abs() <= 3.0e38;
    let periodic = params.period.cmpgt(DVec3::ZERO);
    let g = DVec3::select(periodic, DVec3::ZERO, params.gravity);
    let lowest = DVec3::select(g.cmplt(DVec3::ZERO), params.domain_min, params.domain_max);
    let mut stats: Option<AdvectStats> = None;
    let moved = (0..x.len())
        .map(|i| {
            let xi = x[i] + params.dt * v[i];
            let wrapped = xi - params.period * ((xi - params.domain_min) / params.period).floor();
            let xi = DVec3::select(periodic, wrapped, xi);
            let v2 = v[i].length_squared();
            let inside = xi.cmpge(params.domain_min).all() && xi.cmple(params.domain_max).all();
            let ok = finite(v2) && finite(xi.x + xi.y + xi.z) && finite(rho[i]) && inside;
            let s = AdvectStats {
                kinetic_energy: 0.5 * params.mass * v2,
                potential_energy: -params.mass * g.dot(xi - lowest),
                volume: params.mass / rho[i],
                speed2_max: v2,
                speed_max_id: ids[i],
                compression_max: rho[i] / params.rest_density - 1.0,
                compression_max_id: ids[i],
                bad: !ok as u32,
                bad_id: if ok { u32::MAX } else { ids[i] },
            };
            stats = Some(stats.map_or(s, |a| a.merge(s)));
            xi
        })
        .collect();
    (moved, stats.unwrap_or(AdvectStats::EMPTY))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> AdvectParams {
        AdvectParams {
            dt: 0.1,
            mass: 2.0,
            rest_density: 1000.0,
            gravity: DVec3::new(0.0, -10.0, 0.0),
            domain_min: DVec3::ZERO,
            domain_max: DVec3::ONE,
            period: DVec3::ZERO,
        }
    }

    /// Three particles worked out by hand: one stays inside, one leaves through the top, one
    /// through z = 0 (ids 7, 3, 5).
    #[test]
    fn statistics_of_three_particles() {
        let x = [
            DVec3::new(0.5, 0.5, 0.5),
            DVec3::new(0.5, 0.95, 0.5),
            DVec3::new(0.2, 0.2, 0.2),
        ];
        let v = [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.0, 0.0, -3.0),
        ];
        let rho = [1000.0, 1010.0, 995.0];
        let (moved, s) = advect(&params(), &v, &rho, &[7, 3, 5], &x);
        let want_x = [
            DVec3::new(0.6, 0.5, 0.5),
            DVec3::new(0.5, 1.15, 0.5),
            DVec3::new(0.2, 0.2, -0.1),
        ];
        for (got, want) in moved.iter().zip(want_x) {
            assert!((*got - want).length() < 1e-15, "{got} {want}");
        }
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        // 1/2 2 (1 + 4 + 9); 2 10 (0.5 + 1.15 + 0.2); 2/1000 + 2/1010 + 2/995
        assert!(close(s.kinetic_energy, 14.0), "{}", s.kinetic_energy);
        assert!(close(s.potential_energy, 37.0), "{}", s.potential_energy);
        assert!(
            close(s.volume, 0.002 + 2.0 / 1010.0 + 2.0 / 995.0),
            "{}",
            s.volume
        );
        assert_eq!((s.speed2_max, s.speed_max_id), (9.0, 5));
        assert!(close(s.compression_max, 0.01) && s.compression_max_id == 3);
        assert_eq!((s.bad, s.bad_id), (2, 3));
    }

    /// Along a periodic x a particle leaving through x = 1 comes back at x = 0 + what it went
    /// beyond, one leaving through x = 0 at 1 - it, and gravity along x adds no potential.
    #[test]
    fn periodic_axes_wrap_and_carry_no_potential() {
        let p = AdvectParams {
            gravity: DVec3::new(4.0, -10.0, 0.0),
            period: DVec3::new(1.0, 0.0, 0.0),
            ..params()
        };
        let x = [DVec3::new(0.95, 0.5, 0.5), DVec3::new(0.02, 0.5, 0.5)];
        let v = [DVec3::new(1.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)];
        let (moved, s) = advect(&p, &v, &[1000.0; 2], &[0, 1], &x);
        assert!((moved[0].x - 0.05).abs() < 1e-12 && (moved[1].x - 0.92).abs() < 1e-12);
        assert_eq!(s.bad, 0);
        // 2 kg at y = 0.5 above y = 0 under 10 m/s^2, twice; nothing from g_x
        assert!(
            (s.potential_energy - 20.0).abs() < 1e-12,
            "{}",
            s.potential_energy
        );
    }

    /// Gravity along +x measures from domain_max.x; a tie in speed keeps the lowest index's id;
    /// a NaN velocity is bad and not the maximum; no particles give the empty record.
    #[test]
    fn corner_ties_nan_and_empty() {
        let p = AdvectParams {
            gravity: DVec3::new(4.0, 0.0, 0.0),
            ..params()
        };
        let x = [DVec3::splat(0.25), DVec3::splat(0.5), DVec3::splat(0.75)];
        let v = [DVec3::Y, DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Z];
        let (_, s) = advect(&p, &v, &[1000.0; 3], &[9, 4, 2], &x);
        // 2 4 ((1 - 0.25) + (1 - 0.75)) from the finite particles, NaN with the other
        assert!(s.potential_energy.is_nan() && s.kinetic_energy.is_nan());
        assert_eq!((s.speed2_max, s.speed_max_id), (1.0, 9));
        assert_eq!((s.bad, s.bad_id), (1, 4));
        let (_, s) = advect(&p, &[v[0], v[2]], &[1000.0; 2], &[9, 2], &[x[0], x[2]]);
        assert!(
            (s.potential_energy - 8.0).abs() < 1e-12,
            "{}",
            s.potential_energy
        );
        assert_eq!(
            s.compression_max_id, 9,
            "equal compression: the lower index"
        );
        assert_eq!(advect(&p, &[], &[], &[], &[]), (vec![], AdvectStats::EMPTY));
    }
}
