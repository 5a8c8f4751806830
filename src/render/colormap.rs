//! Perceptual colour maps as 256-entry tables, shared by the GPU (a storage buffer) and the colour
//! bar drawn on the host, so that both look a value up the same way (`lookup`).
//! viridis and inferno: the matplotlib maps (van der Walt & Smith 2015) as tabulated by the
//! `colorous` crate; coolwarm: Moreland 2009, "Diverging Color Maps for Scientific
//! Visualization", interpolated in his Msh space between his blue and red end points.

use crate::scene::ColormapName;

/// Entries in a table.
pub const ENTRIES: usize = 256;

/// sRGB colours in 0..1, alpha 1.
pub fn table(name: ColormapName) -> Vec<[f32; 4]> {
    (0..ENTRIES)
        .map(|i| {
            let t = i as f64 / (ENTRIES - 1) as f64;
            let [r, g, b] = match name {
                ColormapName::Viridis => from_colorous(colorous::VIRIDIS.eval_continuous(t)),
                ColormapName::Inferno => from_colorous(colorous::INFERNO.eval_continuous(t)),
                ColormapName::Coolwarm => coolwarm(t),
            };
            [r as f32, g as f32, b as f32, 1.0]
        })
        .collect()
}

fn from_colorous(c: colorous::Color) -> [f64; 3] {
    [c.r as f64 / 255.0, c.g as f64 / 255.0, c.b as f64 / 255.0]
}

/// The colour at t in 0..1: linear between neighbouring entries. Keep in step with `colormap()`
/// in shaders/render_particles.wgsl.
pub fn lookup(table: &[[f32; 4]], t: f32) -> [f32; 4] {
    let x = t.clamp(0.0, 1.0) * (ENTRIES - 1) as f32;
    let i = (x.floor() as usize).min(ENTRIES - 2);
    let f = x - i as f32;
    let (a, b) = (table[i], table[i + 1]);
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * f)
}

/// 0..1 to an 8-bit channel, rounding to nearest as a unorm render target does.
pub fn to_u8(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

// --- Moreland's diverging map ------------------------------------------------------------

const WHITE: [f64; 3] = [0.95047, 1.0, 1.08883];

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn lab_f(t: f64) -> f64 {
    if t > 0.008856 {
        t.cbrt()
    } else {
        7.787 * t + 16.0 / 116.0
    }
}

fn lab_f_inv(t: f64) -> f64 {
    if t > 0.20689 {
        t * t * t
    } else {
        (t - 16.0 / 116.0) / 7.787
    }
}

/// sRGB (0..1) to Msh: magnitude, saturation, hue of CIELAB in polar form.
fn msh(rgb: [f64; 3]) -> [f64; 3] {
    let [r, g, b] = rgb.map(srgb_to_linear);
    let x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
    let (fx, fy, fz) = (
        lab_f(x / WHITE[0]),
        lab_f(y / WHITE[1]),
        lab_f(z / WHITE[2]),
    );
    let (l, a, bb) = (116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz));
    let m = (l * l + a * a + bb * bb).sqrt();
    [m, (l / m).acos(), bb.atan2(a)]
}

fn msh_to_srgb([m, s, h]: [f64; 3]) -> [f64; 3] {
    let (l, a, b) = (m * s.cos(), m * s.sin() * h.cos(), m * s.sin() * h.sin());
    let fy = (l + 16.0) / 116.0;
    let (x, y, z) = (
        WHITE[0] * lab_f_inv(fy + a / 500.0),
        WHITE[1] * lab_f_inv(fy),
        WHITE[2] * lab_f_inv(fy - b / 200.0),
    );
    let r = 3.2406 * x - 1.5372 * y - 0.4986 * z;
    let g = -0.9689 * x + 1.8758 * y + 0.0415 * z;
    let bl = 0.0557 * x - 0.2040 * y + 1.0570 * z;
    [r, g, bl].map(linear_to_srgb)
}

/// The hue of an unsaturated end, spun so the ramp does not turn through another hue.
fn adjust_hue([m, s, h]: [f64; 3], m_unsat: f64) -> f64 {
    if m >= m_unsat {
        return h;
    }
    let spin = s * (m_unsat * m_unsat - m * m).sqrt() / (m * s.sin());
    if h > -std::f64::consts::FRAC_PI_3 {
        h + spin
    } else {
        h - spin
    }
}

fn coolwarm(t: f64) -> [f64; 3] {
    let mut a = msh([59.0 / 255.0, 76.0 / 255.0, 192.0 / 255.0]);
    let mut b = msh([180.0 / 255.0, 4.0 / 255.0, 38.0 / 255.0]);
    let mut t = t;
    // distinct saturated end points pass through white in the middle
    if a[1] > 0.05 && b[1] > 0.05 && (a[2] - b[2]).abs() > std::f64::consts::FRAC_PI_3 {
        let mid = a[0].max(b[0]).max(88.0);
        if t < 0.5 {
            b = [mid, 0.0, 0.0];
            t *= 2.0;
        } else {
            a = [mid, 0.0, 0.0];
            t = 2.0 * t - 1.0;
        }
    }
    if a[1] < 0.05 && b[1] > 0.05 {
        a[2] = adjust_hue(b, a[0]);
    } else if b[1] < 0.05 && a[1] > 0.05 {
        b[2] = adjust_hue(a, b[0]);
    }
    msh_to_srgb(std::array::from_fn(|k| (1.0 - t) * a[k] + t * b[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u8s(c: [f32; 4]) -> [u8; 3] {
        [to_u8(c[0]), to_u8(c[1]), to_u8(c[2])]
    }

    #[test]
    fn end_points_are_the_published_colours() {
        // matplotlib: viridis #440154 .. #fde725, inferno #000004 .. #fcffa4
        let v = table(ColormapName::Viridis);
        assert_eq!(u8s(v[0]), [0x44, 0x01, 0x54]);
        assert_eq!(u8s(v[255]), [0xfd, 0xe7, 0x25]);
        let i = table(ColormapName::Inferno);
        assert_eq!(u8s(i[0]), [0x00, 0x00, 0x04]);
        assert_eq!(u8s(i[255]), [0xfc, 0xff, 0xa4]);
        // Moreland's table: 0 -> (59, 76, 192), 0.5 -> (221, 221, 221), 1 -> (180, 4, 38)
        let c = table(ColormapName::Coolwarm);
        for (got, want) in [(c[0], [59, 76, 192]), (c[255], [180, 4, 38])] {
            let g = u8s(got);
            for k in 0..3 {
                assert!((g[k] as i32 - want[k]).abs() <= 1, "{g:?} vs {want:?}");
            }
        }
        let mid = u8s(lookup(&c, 0.5));
        for k in 0..3 {
            assert!((mid[k] as i32 - 221).abs() <= 2, "coolwarm middle {mid:?}");
        }
    }

    #[test]
    fn lookup_interpolates_and_clamps() {
        let v = table(ColormapName::Viridis);
        assert_eq!(lookup(&v, -1.0), v[0]);
        assert_eq!(lookup(&v, 2.0), v[255]);
        let half = lookup(&v, 0.5 / 255.0);
        for k in 0..3 {
            assert!((half[k] - 0.5 * (v[0][k] + v[1][k])).abs() < 1e-6);
        }
    }
}
