//! Heat sources and surface losses, the CPU twin of shaders/enthalpy_sources.wgsl, by brute
//! force over all pairs:
//! h_i <- h_i + dt P_i / m (held particles keep h), P_i (W; W/m in 2D) the power particle i
//! takes:
//! - free surface: the colour gradient g_i = sum_j m / rho_j grad W_ij + sum_b V_b grad W_ib
//!   (V_b the Akinci volume of every wall particle, whatever its thermal kind) points into the
//!   body; particle i is on the free surface where |g_i| 2R > SURFACE, its outward normal
//!   n_i = -g_i / |g_i|, its area A = (2R)^(d-1);
//! - Gaussian surface flux (an arc along the unit direction d through the centre c(t) =
//!   x_0 + u t): q = P / (2 pi r_q^2) exp(-r^2 / (2 r_q^2)) in 3D, P / (sqrt(2 pi) r_q)
//!   exp(-r^2 / (2 r_q^2)) in 2D, r the distance of x_i from the arc's axis; P_i += q A on
//!   surface particles facing the arc (n_i . d < 0);
//! - Goldak double ellipsoid (3D): q = 6 sqrt(3) f P / (a b c pi^(3/2)) exp(-3 x^2 / a^2 -
//!   3 y^2 / b^2 - 3 z^2 / c^2), (x, y, z) = x_i - c(t), front (x >= 0) with a_front and
//!   f_front, rear with a_rear and f_rear; P_i += q m / rho0 on every particle;
//! - losses at the free surface: P_i -= (h_c (T_i - T_amb) + eps sigma_SB (T_i^4 - T_amb^4)) A,
//!   with T_i from the end of the last step.

use super::enthalpy::HeatParticles;
use super::kernel::Kernel;
use crate::scene::SourceSetup;
use glam::DVec3;
use std::f64::consts::PI;

/// |g_i| 2R above which a particle is on the free surface.
pub const SURFACE: f64 = 0.25;
/// sigma_SB (W/(m^2 K^4)).
pub const STEFAN_BOLTZMANN: f64 = 5.670374e-8;

/// What enthalpy_sources reads of SimParams and HeatParams.
#[derive(Clone, Copy, Debug)]
pub struct SourceStep {
    /// 2 or 3.
    pub dim: u32,
    /// The particle radius R (m): the lattice spacing 2R sets the surface test and the area.
    pub radius: f64,
    /// rho0 (kg/m^3): a particle stands for the volume m / rho0 in the Goldak source.
    pub rest_density: f64,
    /// The step (s).
    pub dt: f64,
    /// Simulated time at the start of the step (s): where the moving sources are.
    pub time: f64,
    /// h_c (W/(m^2 K)), the emissivity eps and T_amb (K) of the surface losses.
    pub convection: f64,
    pub emissivity: f64,
    pub ambient: f64,
}

/// What the pass gives one particle: the GPU's power (P, surface) and its new enthalpy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heating {
    /// P_i (W; W/m in 2D), held or not.
    pub power: f64,
    pub surface: bool,
    /// h_i after the pass (J/kg).
    pub h: f64,
}

/// g_i, the colour gradient (1/m).
fn colour_gradient(p: &HeatParticles, kernel: &Kernel, i: usize) -> DVec3 {
    let xi = p.x[i];
    let mut g = DVec3::ZERO;
    for j in 0..p.x.len() {
        if j != i {
            g += p.mass / p.rho[j] * kernel.grad(xi - p.x[j]);
        }
    }
    for (b, vb) in p.bx.iter().zip(p.bvol) {
        g += vb * kernel.grad(xi - *b);
    }
    g
}

/// CPU twin of shaders/enthalpy_sources.wgsl, in the order of its bindings: `step` (SimParams
/// and HeatParams), `sources` (as the scene resolves them; kind 0 Gaussian, 1 Goldak), the
/// particles `p` (positions m, densities kg/m^3, mass kg, thermal state with T in K and held;
/// boundary positions and Akinci volumes V_b, m^3; `p.walls` is not read), and the specific
/// enthalpies `h` (J/kg). The kernel's support h is 4R in the scenes.
pub fn enthalpy_sources(
    step: &SourceStep,
    sources: &[SourceSetup],
    p: &HeatParticles,
    h: &[f64],
    kernel: &Kernel,
) -> Vec<Heating> {
    let spacing = 2.0 * step.radius;
    let area = if step.dim == 3 {
        spacing * spacing
    } else {
        spacing
    };
    let volume = p.mass / step.rest_density;
    (0..p.x.len())
        .map(|i| {
            let g = colour_gradient(p, kernel, i);
            let surface = g.length() * spacing > SURFACE;
            let normal = -g / g.length().max(1e-30);
            let mut power = 0.0;
            for s in sources {
                let r = p.x[i] - (s.position + s.velocity * step.time);
                let [watts, p1, p2, p3, p4, p5, p6] = s.params;
                if s.kind == 0 {
                    let d = s.direction;
                    if !surface || normal.dot(d) >= 0.0 {
                        continue;
                    }
                    let across = r - r.dot(d) * d;
                    let rq = p1;
                    let e = (-across.length_squared() / (2.0 * rq * rq)).exp();
                    let peak = if step.dim == 3 {
                        watts / (2.0 * PI * rq * rq)
                    } else {
                        watts / ((2.0 * PI).sqrt() * rq)
                    };
                    power += peak * e * area;
                } else {
                    let (a, f) = if r.x >= 0.0 { (p1, p5) } else { (p2, p6) };
                    let (b, c) = (p3, p4);
                    let e = (-3.0
                        * (r.x * r.x / (a * a) + r.y * r.y / (b * b) + r.z * r.z / (c * c)))
                        .exp();
                    power +=
                        6.0 * 3f64.sqrt() * f * watts / (a * b * c * PI * PI.sqrt()) * e * volume;
                }
            }
            let th = p.thermal[i];
            if surface {
                let (t, ta) = (th.t, step.ambient);
                power -= (step.convection * (t - ta)
                    + step.emissivity * STEFAN_BOLTZMANN * (t.powi(4) - ta.powi(4)))
                    * area;
            }
            Heating {
                power,
                surface,
                h: if th.held {
                    h[i]
                } else {
                    h[i] + step.dt * power / p.mass
                },
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::akinci2012::{boundary_volumes, rest_density_offset};
    use crate::cpu::enthalpy::Thermal;
    use crate::cpu::lattice;

    /// R = 0.125 mm (spacing s = 0.25 mm, h = 0.5 mm), rho0 = 7000 kg/m^3.
    const R: f64 = 1.25e-4;
    const S: f64 = 2.0 * R;
    const RHO0: f64 = 7000.0;

    fn step(dim: u32) -> SourceStep {
        SourceStep {
            dim,
            radius: R,
            rest_density: RHO0,
            dt: 1e-4,
            time: 0.0,
            convection: 0.0,
            emissivity: 0.0,
            ambient: 300.0,
        }
    }

    fn kernel(dim: u32) -> Kernel {
        Kernel::new(4.0 * R, dim)
    }

    /// The mass that puts a lattice of spacing 2R at rest density.
    fn lattice_mass(dim: u32) -> f64 {
        RHO0 * S.powi(dim as i32) / kernel(dim).lattice_sum(dim, S)
    }

    /// `f` of fluid particles at `x` (density rho0, T = 300 K, not held) of mass `mass`, with
    /// the walls (positions, volumes).
    fn with_particles<T>(
        x: &[DVec3],
        mass: f64,
        walls: (&[DVec3], &[f64]),
        f: impl FnOnce(&HeatParticles) -> T,
    ) -> T {
        let rho = vec![RHO0; x.len()];
        let state = Thermal {
            t: 300.0,
            lambda: 20.0,
            held: false,
        };
        f(&HeatParticles {
            x,
            rho: &rho,
            thermal: &vec![state; x.len()],
            mass,
            bx: walls.0,
            bvol: walls.1,
            walls: &[],
        })
    }

    /// The pass with h = 0 everywhere.
    fn heat(
        step: &SourceStep,
        sources: &[SourceSetup],
        x: &[DVec3],
        mass: f64,
        walls: (&[DVec3], &[f64]),
    ) -> Vec<Heating> {
        let h = vec![0.0; x.len()];
        with_particles(x, mass, walls, |p| {
            enthalpy_sources(step, sources, p, &h, &kernel(step.dim))
        })
    }

    /// A 6^3 block at rest density: its outer layer is the free surface, the 4^3 inside not
    /// (|g| 2R = 0.51 at a face's middle, 0 inside, to 0.01); a wall under it at the
    /// rest-density distance (one layer, Akinci volumes) takes the bottom face's middle off the
    /// surface (|g| 2R = 0.07).
    #[test]
    fn free_surface_is_the_outer_layer() {
        let x = lattice([6; 3], S, DVec3::ZERO);
        let mass = lattice_mass(3);
        let out = heat(&step(3), &[], &x, mass, (&[], &[]));
        for (p, o) in x.iter().zip(&out) {
            let k = (*p / S).round();
            let on_face = k.min_element() == 0.0 || k.max_element() == 5.0;
            assert_eq!(o.surface, on_face, "{p}");
        }
        // |g| 2R of particles (2, 0, 2), the bottom face's middle, (2, 2, 2) inside and
        // (2, 5, 2), the top face's middle
        let index = |j: usize| (2 * 6 + j) * 6 + 2;
        let colour = |walls: (&[DVec3], &[f64])| {
            with_particles(&x, mass, walls, |p| {
                [0, 2, 5].map(|j| colour_gradient(p, &kernel(3), index(j)).length() * S)
            })
        };
        let [bottom, inside, top] = colour((&[], &[]));
        assert!(
            (bottom - 0.51).abs() < 0.01 && top == bottom,
            "{bottom} {top}"
        );
        assert!(inside < 1e-12, "{inside}");

        let offset = rest_density_offset(3, R, S, 1, 1.0).unwrap();
        let bx = lattice(
            [10, 1, 10],
            S,
            DVec3::new(-2.0 * S, -(R + offset), -2.0 * S),
        );
        let bvol = boundary_volumes(&bx, &kernel(3));
        let [wetted, _, top] = colour((&bx, &bvol));
        assert!(
            (wetted - 0.07).abs() < 0.01 && (top - 0.51).abs() < 0.01,
            "{wetted}"
        );
        let out = heat(&step(3), &[], &x, mass, (&bx, &bvol));
        assert!(!out[index(0)].surface && out[index(5)].surface);
    }

    /// An arc of r_q = 1 mm over a slab 8 mm wide (+-4 r_q), 3 layers deep, in 2D (100 W/m)
    /// and 3D (100 W), travelling to x = 0 at t = 1 s: the top layer takes the power P within
    /// 1 % (the tails beyond 4 r_q hold 1e-4 of it), its middle particle P A / (sqrt(2 pi) r_q)
    /// in 2D, P A / (2 pi r_q^2) in 3D (1e-12), the layer facing away nothing, the middle layer
    /// nothing but at the side faces (less than 1e-3 of the peak); the same arc pointing up
    /// from below heats the bottom layer alike.
    #[test]
    fn gaussian_arc_heats_the_surface_facing_it() {
        for dim in [2u32, 3] {
            let n = [33, 3, if dim == 3 { 33 } else { 1 }];
            let origin = DVec3::new(-16.0 * S, 0.0, if dim == 3 { -16.0 * S } else { 0.0 });
            let x = lattice(n, S, origin);
            let st = SourceStep {
                time: 1.0,
                ..step(dim)
            };
            let (p, rq) = (100.0, 1e-3);
            let area = S.powi(dim as i32 - 1);
            let peak = if dim == 3 {
                p / (2.0 * PI * rq * rq)
            } else {
                p / ((2.0 * PI).sqrt() * rq)
            } * area;
            for (y, d, layer) in [(5.0 * S, -DVec3::Y, 2.0 * S), (-3.0 * S, DVec3::Y, 0.0)] {
                // 1 mm/s along x from x = -1 mm, and along the arc (no effect)
                let arc = SourceSetup {
                    kind: 0,
                    position: DVec3::new(-1e-3, y, 0.0),
                    velocity: DVec3::new(1e-3, 0.0, 0.0) + 2e-3 * d,
                    direction: d,
                    params: [p, rq, 0.0, 0.0, 0.0, 0.0, 0.0],
                };
                let out = heat(&st, &[arc], &x, lattice_mass(dim), (&[], &[]));
                let (mut total, mut peaked) = (0.0, false);
                for (xi, o) in x.iter().zip(&out) {
                    if xi.y == layer {
                        total += o.power;
                        if xi.x == 0.0 && xi.z == 0.0 {
                            peaked = true;
                            assert!((o.power - peak).abs() <= 1e-12 * peak, "{dim}D {}", o.power);
                        }
                    } else if xi.y == S {
                        // the middle layer: only the side faces, whose normal is horizontal to
                        // rounding (n . d is 0 but for its sign), 4 r_q from the axis
                        let side = xi.x.abs().max(xi.z.abs()) > 15.5 * S;
                        assert!(o.power == 0.0 || side, "{dim}D {xi}");
                        assert!(o.power <= 1e-3 * peak, "{dim}D {xi}: {}", o.power);
                    } else {
                        assert_eq!(o.power, 0.0, "{dim}D {xi}: the layer facing away");
                    }
                }
                assert!(
                    peaked && (total / p - 1.0).abs() < 0.01,
                    "{dim}D: {total} of {p}"
                );
            }
        }
    }

    /// A Goldak source (500 W; a_front 1 mm, a_rear 2 mm, b = c = 1 mm, f 0.6 / 1.4), standing
    /// still at the origin on the top surface (y = 0) of a body below it, summed over a lattice
    /// of spacing 0.25 mm (particle volume m / rho0 = s^3; the planes x = (k + 1/2) s and
    /// y = -(k + 1/2) s, none on a cut of the ellipsoid) out to 2 semi-axes: the front takes
    /// f_front P / 2, the rear f_rear P / 2, all P, each within 1 %. The normalisation counts
    /// the half y < 0 only: with the body on both sides of the centre the particles take 2 P.
    #[test]
    fn goldak_power_integrates_to_p() {
        let (p, a_front, a_rear, b, c) = (500.0, 1e-3, 2e-3, 1e-3, 1e-3);
        let goldak = SourceSetup {
            kind: 1,
            position: DVec3::ZERO,
            velocity: DVec3::ZERO,
            direction: DVec3::X,
            params: [p, a_front, a_rear, b, c, 0.6, 1.4],
        };
        let power = |ny: usize| {
            let x = lattice([24, ny, 17], S, DVec3::new(-15.5 * S, -7.5 * S, -8.0 * S));
            let out = heat(
                &step(3),
                std::slice::from_ref(&goldak),
                &x,
                RHO0 * S.powi(3),
                (&[], &[]),
            );
            let front: f64 = x
                .iter()
                .zip(&out)
                .filter(|(x, _)| x.x > 0.0)
                .map(|(_, o)| o.power)
                .sum();
            let all: f64 = out.iter().map(|o| o.power).sum();
            (front, all - front, all)
        };
        let (front, rear, all) = power(8);
        for (got, want) in [(front, 0.3 * p), (rear, 0.7 * p), (all, p)] {
            assert!((got / want - 1.0).abs() < 0.01, "{got} W of {want}");
        }
        let (_, _, both_sides) = power(16);
        assert!(
            (both_sides / (2.0 * p) - 1.0).abs() < 0.01,
            "{both_sides} W"
        );
    }

    /// Losses only (h_c 20 W/(m^2 K), emissivity 0.4, 300 K around) on a 2D block of 8 x 4 at
    /// 1500 K, one surface particle held and one at the ambient temperature: surface
    /// particles lose (h_c dT + eps sigma (T^4 - T_amb^4)) A (1e-12), the one at ambient
    /// nothing, the inside nothing; h changes by dt P / m except on the held particle, which
    /// still reports its power.
    #[test]
    fn losses_and_the_enthalpy_update() {
        let x = lattice([8, 4, 1], S, DVec3::ZERO);
        let n = x.len();
        let st = SourceStep {
            convection: 20.0,
            emissivity: 0.4,
            ..step(2)
        };
        let (held, ambient) = (0, 7); // (0, 0) and (0, 7 S): corner and side of the block
        let thermal: Vec<Thermal> = (0..n)
            .map(|i| Thermal {
                t: if i == ambient { 300.0 } else { 1500.0 },
                lambda: 20.0,
                held: i == held,
            })
            .collect();
        let h: Vec<f64> = (0..n).map(|i| 1e6 + i as f64).collect();
        let rho = vec![RHO0; n];
        let mass = lattice_mass(2);
        let p = HeatParticles {
            x: &x,
            rho: &rho,
            thermal: &thermal,
            mass,
            bx: &[],
            bvol: &[],
            walls: &[],
        };
        let out = enthalpy_sources(&st, &[], &p, &h, &kernel(2));
        let loss =
            (20.0 * 1200.0 + 0.4 * STEFAN_BOLTZMANN * (1500f64.powi(4) - 300f64.powi(4))) * S;
        let mut surface = 0;
        for i in 0..n {
            let k = (x[i] / S).round();
            let on_edge = k.x == 0.0 || k.x == 7.0 || k.y == 0.0 || k.y == 3.0;
            assert_eq!(out[i].surface, on_edge, "{}", x[i]);
            let want = if on_edge && i != ambient { -loss } else { 0.0 };
            assert!(
                (out[i].power - want).abs() <= 1e-12 * loss,
                "{i}: {}",
                out[i].power
            );
            if i == held {
                assert_eq!(out[i].h, h[i]);
            } else {
                let dh = st.dt * want / mass;
                assert!((out[i].h - h[i] - dh).abs() <= 1e-12 * h[i], "{i}");
            }
            surface += on_edge as usize;
        }
        assert_eq!(surface, 20);
        assert!(out[held].power < 0.0 && out[ambient].surface);
    }
}
