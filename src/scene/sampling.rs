//! Particles from shapes: fluid bodies on a lattice of spacing 2R (the lattice whose cells are
//! the particles' volumes), boundary surfaces with one layer of particles at a given spacing.

use super::schema::{BoundaryShape, FluidShape};
use glam::DVec3;

/// Lattice points (cell centres of a lattice of spacing 2R) inside a fluid shape.
pub fn sample_fluid(shape: &FluidShape, dim: u32, radius: f64) -> Vec<DVec3> {
    let d = 2.0 * radius;
    let mut out = Vec::new();
    match shape {
        FluidShape::Box { min, max } => {
            let (lo, hi) = (vec(min), vec(max));
            let n = ((hi - lo) / d + 1e-9).floor();
            let nz = if dim == 3 { n.z as i64 } else { 1 };
            for k in 0..nz {
                for j in 0..n.y as i64 {
                    for i in 0..n.x as i64 {
                        let mut p =
                            lo + DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * d;
                        if dim == 2 {
                            p.z = 0.0;
                        }
                        out.push(p);
                    }
                }
            }
        }
        FluidShape::Sphere { center, radius: r } => {
            let c = vec(center);
            let m = (r / d).ceil() as i64 + 1;
            let kz = if dim == 3 { m } else { 0 };
            for k in -kz..=kz {
                for j in -m..=m {
                    for i in -m..=m {
                        let off = DVec3::new(i as f64, j as f64, k as f64) * d;
                        if off.length() < *r {
                            out.push(c + off);
                        }
                    }
                }
            }
        }
        FluidShape::Cylinder {
            base,
            axis,
            radius: r,
        } => {
            let (b, a) = (vec(base), vec(axis));
            let len = a.length();
            let e = a / len;
            let (u, w) = perpendicular(e, dim);
            let na = (len / d + 1e-9).floor() as i64;
            let m = (r / d).ceil() as i64 + 1;
            let kw = if dim == 3 { m } else { 0 };
            for s in 0..na {
                for k in -kw..=kw {
                    for j in -m..=m {
                        let radial = u * (j as f64 * d) + w * (k as f64 * d);
                        if radial.length() < *r {
                            out.push(b + e * ((s as f64 + 0.5) * d) + radial);
                        }
                    }
                }
            }
        }
    }
    out
}

/// About how many particles `sample_fluid` puts into a shape, from its volume, without
/// sampling it (a shape with missing or negative sizes counts 0; the scene check refuses it).
pub fn fluid_count(shape: &FluidShape, dim: u32, radius: f64) -> f64 {
    let d = 2.0 * radius;
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    let n = match shape {
        FluidShape::Box { min, max } => (0..dim as usize)
            .map(|a| ((at(max, a) - at(min, a)) / d + 1e-9).floor().max(0.0))
            .product(),
        FluidShape::Sphere { radius: r, .. } => {
            let q = (r / d).max(0.0);
            if dim == 3 {
                4.0 / 3.0 * pi * q.powi(3)
            } else {
                pi * q * q
            }
        }
        FluidShape::Cylinder {
            axis, radius: r, ..
        } => {
            let len = (0..dim as usize)
                .map(|a| at(axis, a).powi(2))
                .sum::<f64>()
                .sqrt();
            let q = (r / d).max(0.0);
            (len / d).floor() * if dim == 3 { pi * q * q } else { 2.0 * q }
        }
    };
    if n.is_finite() {
        n
    } else {
        f64::INFINITY
    }
}

/// About how many particles one layer of `sample_boundary` at `spacing` holds, from the
/// shape's surface, without sampling it.
pub fn boundary_count(shape: &BoundaryShape, dim: u32, spacing: f64) -> f64 {
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    // a surface of these sides (m) in units of the spacing: lengths in 2D, areas in 3D
    let cells = |sides: f64| sides / spacing.powi(dim as i32 - 1);
    let n = match shape {
        BoundaryShape::Box { min, max, .. } => {
            let e: Vec<f64> = (0..dim as usize)
                .map(|a| (at(max, a) - at(min, a)).abs())
                .collect();
            if dim == 3 {
                cells(2.0 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2]))
            } else {
                cells(2.0 * (e[0] + e[1]))
            }
        }
        BoundaryShape::Plane { size, .. } => cells(if dim == 3 {
            at(size, 0) * at(size, 1)
        } else {
            at(size, 0)
        }),
        BoundaryShape::Sphere { radius, .. } => cells(if dim == 3 {
            4.0 * pi * radius * radius
        } else {
            2.0 * pi * radius.abs()
        }),
        BoundaryShape::Cylinder { axis, radius, .. } => {
            let len = (0..3).map(|a| at(axis, a).powi(2)).sum::<f64>().sqrt();
            cells(2.0 * pi * radius.abs() * (len + radius.abs()))
        }
    };
    if n.is_finite() {
        n.max(1.0)
    } else {
        f64::INFINITY
    }
}

/// One layer of boundary particles about `spacing` apart, `offset` behind the wall surface
/// (on the side away from the fluid).
pub fn sample_boundary(shape: &BoundaryShape, dim: u32, spacing: f64, offset: f64) -> Vec<DVec3> {
    let mut out = Vec::new();
    match shape {
        BoundaryShape::Box {
            min,
            max,
            inside,
            open_top,
        } => {
            let grow = if *inside { offset } else { -offset };
            let mut g = DVec3::splat(grow);
            if dim == 2 {
                g.z = 0.0;
            }
            let (lo, mut hi) = (vec(min) - g, vec(max) + g);
            if *open_top {
                // the side walls end at the top of the box
                hi.y = vec(max).y;
            }
            let steps = |l: f64| ((l / spacing).ceil() as i64).max(1);
            let n = [
                steps(hi.x - lo.x),
                steps(hi.y - lo.y),
                if dim == 3 { steps(hi.z - lo.z) } else { 0 },
            ];
            for k in 0..=n[2] {
                for j in 0..=n[1] {
                    for i in 0..=n[0] {
                        let on_x = i == 0 || i == n[0];
                        let on_y = j == 0 || (j == n[1] && !open_top);
                        let on_z = dim == 3 && (k == 0 || k == n[2]);
                        if !(on_x || on_y || on_z) {
                            continue;
                        }
                        let t = |c: i64, n: i64| if n == 0 { 0.0 } else { c as f64 / n as f64 };
                        let mut p = lo + (hi - lo) * DVec3::new(t(i, n[0]), t(j, n[1]), t(k, n[2]));
                        if dim == 2 {
                            p.z = 0.0;
                        }
                        out.push(p);
                    }
                }
            }
        }
        BoundaryShape::Plane {
            point,
            normal,
            size,
        } => {
            let nrm = vec(normal).normalize();
            let c = vec(point) - nrm * offset;
            let (t1, t2) = perpendicular(nrm, dim);
            let n1 = ((size[0] / spacing).ceil() as i64).max(1);
            let n2 = if dim == 3 {
                ((size[1] / spacing).ceil() as i64).max(1)
            } else {
                0
            };
            for j in 0..=n2 {
                for i in 0..=n1 {
                    let a = (i as f64 / n1 as f64 - 0.5) * size[0];
                    let b = if dim == 3 {
                        (j as f64 / n2 as f64 - 0.5) * size[1]
                    } else {
                        0.0
                    };
                    out.push(c + t1 * a + t2 * b);
                }
            }
        }
        BoundaryShape::Sphere {
            center,
            radius,
            inside,
        } => {
            let c = vec(center);
            let radius = &(radius + if *inside { offset } else { -offset });
            if dim == 2 {
                ring(&mut out, c, DVec3::X, DVec3::Y, *radius, spacing);
            } else {
                let n = ((4.0 * std::f64::consts::PI * radius * radius) / (spacing * spacing))
                    .round()
                    .max(4.0) as usize;
                // Fibonacci sphere: n nearly evenly spaced points
                let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
                for i in 0..n {
                    let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                    let r = (1.0 - y * y).sqrt();
                    let phi = golden * i as f64;
                    out.push(c + DVec3::new(r * phi.cos(), y, r * phi.sin()) * *radius);
                }
            }
        }
        BoundaryShape::Cylinder {
            base,
            axis,
            radius,
            caps,
            inside,
        } => {
            let (mut b, mut a) = (vec(base), vec(axis));
            let e = a.normalize();
            let s = if *inside { offset } else { -offset };
            if *caps {
                b -= e * s;
                a += e * (2.0 * s);
            }
            let radius = &(radius + s);
            let len = a.length();
            let (u, w) = perpendicular(e, 3);
            let na = ((len / spacing).ceil() as i64).max(1);
            for s in 0..=na {
                ring(
                    &mut out,
                    b + a * (s as f64 / na as f64),
                    u,
                    w,
                    *radius,
                    spacing,
                );
            }
            if *caps {
                for end in [b, b + a] {
                    out.push(end);
                    let nr = (radius / spacing).ceil() as i64;
                    for k in 1..nr {
                        ring(&mut out, end, u, w, radius * k as f64 / nr as f64, spacing);
                    }
                }
            }
        }
    }
    out
}

/// A body's wall particles in a periodic domain: those on an upper face of a periodic axis
/// moved onto the lower face, where the same particle sampled there is kept once (within a
/// thousandth of the spacing).
pub fn onto_lower_faces(
    pts: Vec<DVec3>,
    (lo, hi): (DVec3, DVec3),
    periodic: [bool; 3],
    spacing: f64,
) -> Vec<DVec3> {
    let grain = 1e-3 * spacing;
    let mut seen = std::collections::HashSet::new();
    pts.into_iter()
        .map(|mut p| {
            for a in (0..3).filter(|&a| periodic[a]) {
                if p[a] >= hi[a] - grain {
                    p[a] = (p[a] - (hi[a] - lo[a])).max(lo[a]);
                }
            }
            p
        })
        .filter(|p| seen.insert((*p / grain).round().as_i64vec3().to_array()))
        .collect()
}

fn ring(out: &mut Vec<DVec3>, c: DVec3, u: DVec3, w: DVec3, r: f64, spacing: f64) {
    let n = ((2.0 * std::f64::consts::PI * r / spacing).round() as usize).max(3);
    for i in 0..n {
        let phi = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        out.push(c + (u * phi.cos() + w * phi.sin()) * r);
    }
}

/// Two unit vectors perpendicular to `e` (and to each other); in 2D the second is zero.
fn perpendicular(e: DVec3, dim: u32) -> (DVec3, DVec3) {
    if dim == 2 {
        return (DVec3::new(-e.y, e.x, 0.0), DVec3::ZERO);
    }
    let helper = if e.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let u = e.cross(helper).normalize();
    (u, e.cross(u))
}

/// A scene vector (2 or 3 components, validated before) as a 3-vector with z = 0 in 2D.
pub fn vec(v: &[f64]) -> DVec3 {
    DVec3::new(v[0], v[1], v.get(2).copied().unwrap_or(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_from_the_shapes_match_the_sampling() {
        let fluids = [
            FluidShape::Box {
                min: vec![0.0, 0.0, 0.0],
                max: vec![1.0, 0.5, 0.3],
            },
            FluidShape::Sphere {
                center: vec![0.0, 0.0, 0.0],
                radius: 0.3,
            },
            FluidShape::Cylinder {
                base: vec![0.0, 0.0, 0.0],
                axis: vec![0.0, 0.4, 0.0],
                radius: 0.2,
            },
        ];
        for dim in [2, 3] {
            for s in &fluids {
                let (n, estimate) = (
                    sample_fluid(s, dim, 0.01).len() as f64,
                    fluid_count(s, dim, 0.01),
                );
                assert!(
                    (estimate / n - 1.0).abs() < 0.1,
                    "{s:?} {dim}D: {n} sampled, {estimate} estimated"
                );
            }
        }
        let walls = [
            BoundaryShape::Box {
                min: vec![0.0, 0.0, 0.0],
                max: vec![1.0, 0.5, 0.3],
                inside: true,
                open_top: false,
            },
            BoundaryShape::Plane {
                point: vec![0.0, 0.0, 0.0],
                normal: vec![0.0, 1.0, 0.0],
                size: vec![1.0, 0.5],
            },
            BoundaryShape::Sphere {
                center: vec![0.0, 0.0, 0.0],
                radius: 0.3,
                inside: false,
            },
        ];
        for dim in [2, 3] {
            for s in &walls {
                let (n, estimate) = (
                    sample_boundary(s, dim, 0.02, 0.0).len() as f64,
                    boundary_count(s, dim, 0.02),
                );
                assert!(
                    (estimate / n - 1.0).abs() < 0.15,
                    "{s:?} {dim}D: {n} sampled, {estimate} estimated"
                );
            }
        }
    }

    #[test]
    fn box_fill_tiles_the_box() {
        let shape = FluidShape::Box {
            min: vec![0.0, 0.0, 0.0],
            max: vec![1.0, 0.5, 0.25],
        };
        let p = sample_fluid(&shape, 3, 0.025);
        assert_eq!(p.len(), 20 * 10 * 5);
        assert!(p
            .iter()
            .all(|x| x.min_element() >= 0.025 - 1e-12 && x.x <= 0.975 + 1e-12));
    }

    #[test]
    fn box_walls_have_no_duplicates() {
        let shape = BoundaryShape::Box {
            min: vec![0.0, 0.0],
            max: vec![1.0, 1.0],
            inside: true,
            open_top: false,
        };
        let p = sample_boundary(&shape, 2, 0.1, 0.0);
        assert_eq!(p.len(), 40);
        let shape = BoundaryShape::Box {
            min: vec![0.0; 3],
            max: vec![1.0; 3],
            inside: true,
            open_top: false,
        };
        let p = sample_boundary(&shape, 3, 0.5, 0.0);
        assert_eq!(p.len(), 27 - 1);
        // the layer sits `offset` outside a tank's faces
        let p = sample_boundary(&shape, 3, 0.5, 0.1);
        assert!(p
            .iter()
            .all(|x| x.min_element() >= -0.1 - 1e-12 && x.max_element() <= 1.1 + 1e-12));
        assert!(p.iter().any(|x| (x.x + 0.1).abs() < 1e-12));
    }
}
