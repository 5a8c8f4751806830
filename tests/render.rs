//! Offscreen pictures: known spheres at known pixels, depth order, the colour bar's ends,
//! occlusion culling that leaves the picture unchanged, and a picture from the live GPU buffers
//! equal to one from the saved frame.

mod common;

use glam::{DVec3, Vec3};
use smelt::render::{
    clipped_range, colormap, finish, overlay, Particles, Renderer, SavedRun, SetKind,
};
use smelt::run::{run, RunOptions};
use smelt::scene::{self, BoundaryDisplay, Camera, ClipPlane, ColormapName, Render};

const W: u32 = 160;
const H: u32 = 120;

/// Black background, fixed range 0..1, no shading: a sphere's centre pixel is its colour.
fn settings(camera: Camera, shading: bool) -> Render {
    Render {
        size: [W, H],
        colormap: ColormapName::Viridis,
        range: Some([0.0, 1.0]),
        background: [0.0, 0.0, 0.0],
        shading,
        camera,
        ..Default::default()
    }
}

fn ortho() -> Camera {
    Camera {
        position: Some(vec![0.0, 0.0, 5.0]),
        target: Some(vec![0.0, 0.0, 0.0]),
        extent: Some(2.0),
        ..Default::default()
    }
}

fn pixel(px: &[u8], x: f32, y: f32) -> [u8; 3] {
    let (x, y) = (x as usize, y as usize);
    let k = (y * W as usize + x) * 4;
    [px[k], px[k + 1], px[k + 2]]
}

fn expect(table: &[[f32; 4]], t: f32) -> [u8; 3] {
    let c = colormap::lookup(table, t);
    [0, 1, 2].map(|k| colormap::to_u8(c[k]))
}

fn close(a: [u8; 3], b: [u8; 3], tol: i32, what: &str) {
    for k in 0..3 {
        assert!(
            (a[k] as i32 - b[k] as i32).abs() <= tol,
            "{what}: got {a:?}, expected {b:?}"
        );
    }
}

fn renderer(ctx: &smelt::gpu::GpuContext, s: &Render) -> Renderer {
    Renderer::new(ctx, s, 3, DVec3::splat(-1.0), DVec3::splat(1.0)).unwrap()
}

#[test]
fn known_spheres_colours_depth_and_background() {
    let Some(ctx) = common::gpu() else { return };
    for camera in [
        ortho(),
        Camera {
            position: Some(vec![0.4, 0.3, 4.0]),
            target: Some(vec![0.0, 0.0, 0.0]),
            fov_deg: Some(40.0),
            ..Default::default()
        },
    ] {
        let s = settings(camera, false);
        let mut r = renderer(&ctx, &s);
        // the near sphere comes first in the buffer: only the depth test keeps it in front
        let a = [-0.5, 0.0, 0.0];
        let near = [0.5, 0.0, 0.5];
        let far = [0.5, 0.0, -0.5];
        let set = r.upload(
            &ctx,
            SetKind::Fluid,
            &[a, near, far],
            &[[0.0, 0.2], [0.5, 0.1], [1.0, 0.3]],
        );
        let raw = r.draw(&ctx, &set, None, None).unwrap();
        assert_eq!(raw.range, [0.0, 1.0]);
        let px = &raw.pixels;
        let at = |p: [f32; 3]| {
            let (x, y, _) = r.view.project(Vec3::from(p), W, H);
            (x, y)
        };
        let (x, y) = at(a);
        close(pixel(px, x, y), expect(&r.table, 0.0), 1, "sphere A");
        // along the ray through the near sphere's centre the far one is hidden
        let (x, y) = at(near);
        close(pixel(px, x, y), expect(&r.table, 0.5), 1, "near sphere");
        // beside the near sphere, inside the far one
        let (x, y) = at([0.5, 0.22, -0.5]);
        close(pixel(px, x, y), expect(&r.table, 1.0), 1, "far sphere");
        // empty corners are background
        for (x, y) in [(2.0, 2.0), (W as f32 - 3.0, H as f32 - 3.0)] {
            close(pixel(px, x, y), [0, 0, 0], 0, "background");
        }
    }
}

#[test]
fn shaded_sphere_is_lit_towards_the_light() {
    let Some(ctx) = common::gpu() else { return };
    let s = settings(ortho(), true);
    let mut r = renderer(&ctx, &s);
    let set = r.upload(&ctx, SetKind::Fluid, &[[0.0; 3]], &[[1.0, 0.8]]);
    let raw = r.draw(&ctx, &set, None, None).unwrap();
    let lum = |p: [u8; 3]| p.iter().map(|&c| c as u32).sum::<u32>();
    let (cx, cy, _) = r.view.project(Vec3::ZERO, W, H);
    // the light comes from above right: the upper-right rim is brighter than the lower-left
    let rim = 0.7 * 0.8;
    let (ux, uy, _) = r.view.project(Vec3::new(rim * 0.5, rim * 0.85, 0.0), W, H);
    let (lx, ly, _) = r
        .view
        .project(Vec3::new(-rim * 0.5, -rim * 0.85, 0.0), W, H);
    let (c, up, low) = (
        lum(pixel(&raw.pixels, cx, cy)),
        lum(pixel(&raw.pixels, ux, uy)),
        lum(pixel(&raw.pixels, lx, ly)),
    );
    assert!(up > low + 60, "lit side {up} vs shadow side {low}");
    assert!(c > low, "centre {c} vs shadow side {low}");
}

/// A block of fluid-like particles: a lattice of `side`^3 spheres jittered by up to a fifth of
/// the spacing (fixed seed), radii 0.8 to 1.0 times half the spacing, valued by height; and a
/// wall of spheres behind it.
fn block(side: usize) -> (Particles, Particles) {
    let mut seed = 7u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5
    };
    let spacing = 1.2 / side as f32;
    let mut pos = Vec::new();
    let mut values = Vec::new();
    for k in 0..side * side * side {
        let ijk = [k % side, (k / side) % side, k / (side * side)];
        let p = ijk.map(|i| (i as f32 + 0.5) * spacing - 0.6 + 0.4 * spacing * next());
        values.push([p[1] + 0.5, 0.5 * spacing * (0.9 + 0.2 * next())]);
        pos.push(p);
    }
    let wall: Vec<[f32; 3]> = (0..40 * 40)
        .map(|k| {
            [
                (k % 40) as f32 * 0.04 - 0.8,
                (k / 40) as f32 * 0.04 - 0.8,
                -0.75,
            ]
        })
        .collect();
    let wall_values = vec![[0.0, 0.02]; wall.len()];
    ((pos, values), (wall, wall_values))
}

#[test]
fn culling_leaves_the_picture_unchanged() {
    let Some(ctx) = common::gpu() else { return };
    let ((pos, values), (wall, wall_values)) = block(20);
    let perspective = Camera {
        position: Some(vec![1.2, 1.0, 2.4]),
        target: Some(vec![0.0, 0.0, 0.0]),
        fov_deg: Some(45.0),
        ..Default::default()
    };
    // from inside the block: spheres reach the eye plane
    let inside = Camera {
        position: Some(vec![0.1, 0.05, 0.3]),
        target: Some(vec![0.0, 0.0, -1.0]),
        fov_deg: Some(70.0),
        ..Default::default()
    };
    let cut = ClipPlane {
        point: vec![0.0, 0.0, 0.2],
        normal: vec![0.3, 0.0, 1.0],
    };
    let oblique = Camera {
        position: Some(vec![2.0, 1.5, 4.0]),
        target: Some(vec![0.0, 0.0, 0.0]),
        extent: Some(2.0),
        ..Default::default()
    };
    let cases = [
        (oblique, None, BoundaryDisplay::Shown),
        (perspective.clone(), None, BoundaryDisplay::Faint),
        (perspective, Some(cut), BoundaryDisplay::Shown),
        (inside, None, BoundaryDisplay::Shown),
    ];
    for (k, (camera, clip, boundary)) in cases.into_iter().enumerate() {
        let s = Render {
            size: [480, 360],
            supersample: 2,
            clip,
            boundary,
            ..settings(camera, true)
        };
        let mut r = renderer(&ctx, &s);
        let fluid = r.upload(&ctx, SetKind::Fluid, &pos, &values);
        let walls = r.upload(&ctx, SetKind::Boundary, &wall, &wall_values);
        let culled = r.draw(&ctx, &fluid, None, Some(&walls)).unwrap().pixels;
        let drawn = r.drawn(&ctx, &fluid).unwrap();
        r.culling = false;
        let all = r.draw(&ctx, &fluid, None, Some(&walls)).unwrap().pixels;
        let all_drawn = r.drawn(&ctx, &fluid).unwrap();
        let differ = culled
            .chunks_exact(4)
            .zip(all.chunks_exact(4))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 0, "case {k}: {differ} pixels differ with culling");
        eprintln!("case {k}: {drawn} of {all_drawn} drawn");
        // seen from outside, a quarter of this 20-deep block at least is hidden (llvmpipe: 31 to
        // 50 % are left out)
        if k < 3 {
            assert!(
                (drawn as f32) < 0.75 * all_drawn as f32,
                "case {k}: {drawn} of {all_drawn} drawn after culling"
            );
        }
    }
}

#[test]
fn colour_bar_ends_match_the_colour_map() {
    let Some(ctx) = common::gpu() else { return };
    for map in [
        ColormapName::Viridis,
        ColormapName::Inferno,
        ColormapName::Coolwarm,
    ] {
        let mut s = settings(ortho(), false);
        s.colormap = map;
        s.size = [640, 360];
        let mut r = Renderer::new(&ctx, &s, 3, DVec3::splat(-1.0), DVec3::splat(1.0)).unwrap();
        let set = r.upload(&ctx, SetKind::Fluid, &[[0.0; 3]], &[[0.5, 0.1]]);
        let raw = r.draw(&ctx, &set, None, None).unwrap();
        let img = finish(&r, raw, 0.25);
        let (x, y, w, h) = overlay::bar_rect(640, 360);
        let get = |yy: u32| {
            let p = img.get_pixel(x + w / 2, yy).0;
            [p[0], p[1], p[2]]
        };
        close(get(y), expect(&r.table, 1.0), 0, "bar top = max");
        close(get(y + h - 1), expect(&r.table, 0.0), 0, "bar bottom = min");
    }
}

/// The automatic range: min..max without a clip; with the default 1 % clip a few spikes (a
/// pressure peak 50 times the rest) no longer set it, while a handful of values keeps min..max.
/// The GPU's range equals the CPU twin's (render::clipped_range) within one bin of the final
/// histogram (GPU division and fused multiply-adds may round differently), also for values
/// whose range is not a binary fraction (temperatures 290..410 K with hot outliers).
#[test]
fn automatic_range_leaves_out_the_outliers() {
    let Some(ctx) = common::gpu() else { return };
    // 10 000 values spread over 0..1 (a fixed pseudo-random sequence), 20 spikes at 50
    let mut values: Vec<f32> = (0..10_000u32)
        .map(|k| (k.wrapping_mul(2_654_435_761) >> 8) as f32 / (1u32 << 24) as f32)
        .collect();
    values.extend([50.0; 20]);
    let gpu_range = |values: &[f32], clip: f64| {
        let pos: Vec<[f32; 3]> = (0..values.len())
            .map(|k| [k as f32 * 1e-4, 0.0, 0.0])
            .collect();
        let pairs: Vec<[f32; 2]> = values.iter().map(|&v| [v, 1e-5]).collect();
        let mut s = settings(ortho(), false);
        s.range = None;
        s.range_clip_percent = clip;
        let mut r = renderer(&ctx, &s);
        let set = r.upload(&ctx, SetKind::Fluid, &pos, &pairs);
        let raw = r.draw(&ctx, &set, None, None).unwrap();
        let cpu = clipped_range(values, (clip / 100.0) as f32);
        let bin = (cpu[1] - cpu[0]) / 256.0;
        for k in 0..2 {
            assert!(
                (raw.range[k] - cpu[k]).abs() <= bin,
                "clip {clip} %: GPU {:?} vs CPU {cpu:?}",
                raw.range
            );
        }
        raw.range
    };
    for (clip, lo_max, hi_range) in [(0.0, 1e-3, (50.0, 50.0)), (1.0, 0.02, (0.98, 1.0))] {
        let [lo, hi] = gpu_range(&values, clip);
        assert!(
            lo >= 0.0 && lo < lo_max && hi >= hi_range.0 && hi <= hi_range.1,
            "clip {clip} %: range {lo}..{hi}"
        );
    }
    // temperatures 290..410 K, 30 outliers at 2000 K
    let mut temps: Vec<f32> = values[..10_000]
        .iter()
        .map(|&v| 290.0 + 120.0 * v)
        .collect();
    temps.extend([2000.0; 30]);
    let [lo, hi] = gpu_range(&temps, 1.0);
    assert!(
        (290.0..292.0).contains(&lo) && (407.0..411.0).contains(&hi),
        "{lo}..{hi}"
    );
    // three values: their min and max, clipped or not
    assert_eq!(clipped_range(&[0.0, 0.5, 1.0], 0.01), [0.0, 1.0]);
}

const SCENE: &str = r#"
dimension = 2
particle_radius = 0.01
end_time = 0.1
[domain]
min = [-0.1, -0.1]
max = [1.1, 0.8]
[[fluid]]
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.4] }
[[boundary]]
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 0.7] }
[output]
interval = 0.05
[render]
size = [320, 200]
"#;

#[test]
fn live_picture_equals_the_saved_frame_picture() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::scene_file("render-live", SCENE);
    let setup = scene::load(&file, &[]).unwrap();
    let out = common::temp_dir("render-live-out");
    run(
        &ctx,
        &setup,
        &RunOptions {
            render: true,
            ..common::quiet_run(&out)
        },
    )
    .unwrap();
    let saved = SavedRun::open(&out, &[]).unwrap();
    assert_eq!(saved.frames.len(), 3);
    let mut r = saved.renderer(&ctx).unwrap();
    let boundary = saved.boundary(&ctx, &r).unwrap();
    assert!(boundary.is_some(), "the run wrote boundary.vtp");
    for k in 0..saved.frames.len() {
        let png = out
            .join("frames")
            .join(saved.frames[k].1.replace(".vtp", ".png"));
        let live = image::open(&png).unwrap().to_rgba8();
        let again = saved.render(&ctx, &mut r, boundary.as_ref(), k).unwrap();
        assert_eq!(live.dimensions(), (320, 200));
        let worst = common::worst_level(&live, &again);
        assert!(worst <= 1, "frame {k}: pictures differ by {worst} levels");
        // something was drawn: the fluid is not all background
        let coloured = live
            .pixels()
            .filter(|p| p.0[0] != p.0[1] || p.0[1] != p.0[2])
            .count();
        assert!(coloured > 500, "frame {k}: only {coloured} coloured pixels");
    }
    // an animated GIF of the run: every frame, close to its PNG (256 colours per frame)
    let gif = out.join("run.gif");
    let frames = (0..saved.frames.len()).map(|k| saved.render(&ctx, &mut r, boundary.as_ref(), k));
    assert_eq!(smelt::render::write_gif(&gif, 10.0, frames).unwrap(), 3);
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&gif).unwrap(),
    ))
    .unwrap();
    let decoded = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .unwrap();
    assert_eq!(decoded.len(), 3);
    for (k, frame) in decoded.iter().enumerate() {
        assert_eq!(
            frame.delay().numer_denom_ms(),
            (100, 1),
            "10 frames per second"
        );
        let png = out
            .join("frames")
            .join(saved.frames[k].1.replace(".vtp", ".png"));
        let png = image::open(&png).unwrap().to_rgba8();
        let img = frame.buffer();
        assert_eq!(img.dimensions(), png.dimensions());
        let diff: f64 = img
            .pixels()
            .zip(png.pixels())
            .map(|(a, b)| {
                (0..3)
                    .map(|c| (a.0[c] as f64 - b.0[c] as f64).abs())
                    .sum::<f64>()
            })
            .sum::<f64>()
            / (3 * img.width() * img.height()) as f64;
        assert!(
            diff < 4.0,
            "GIF frame {k} differs from its PNG by {diff:.2} levels on average"
        );
    }
    // another field and size from the saved run, checked like the scene
    let other = SavedRun::open(
        &out,
        &[
            "render.field=\"pressure\"".into(),
            "render.size=[200, 100]".into(),
        ],
    )
    .unwrap();
    let mut r2 = other.renderer(&ctx).unwrap();
    let img = other.render(&ctx, &mut r2, None, 2).unwrap();
    assert_eq!(img.dimensions(), (200, 100));
    // a range is its field's: another field without a range of its own takes its frames'
    let mut ranged = other.scene.clone();
    ranged.render.range = Some([0.0, 3.0]);
    let json = out.join("run.json");
    let with = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|a| a.to_string()).collect();
        smelt::scene::override_render(&json, &ranged, &o)
            .unwrap()
            .render
            .range
    };
    assert_eq!(with(&["render.field=\"density\""]), None);
    assert_eq!(
        with(&["render.field=\"density\"", "render.range = [1.0, 2.0]"]),
        Some([1.0, 2.0])
    );
    assert_eq!(with(&["render.size=[200, 100]"]), Some([0.0, 3.0]));
    let err = SavedRun::open(&out, &["render.size=[4, 100]".into()])
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("run.json") && err.contains("render.size") && err.contains("16 to 8192"),
        "{err}"
    );
    let err = SavedRun::open(&out, &["particle_radius=0.02".into()])
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("only change `render.*`"), "{err}");
}

#[test]
fn bad_render_table_names_file_and_key() {
    for (text, key) in [
        ("[render]\nsupersample = 9", "render.supersample"),
        ("[render]\nrange = [2.0, 1.0]", "render.range"),
        (
            "[render.camera]\nposition = [1.0, 2.0]",
            "render.camera.position",
        ),
        (
            "[render.clip]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]",
            "render.clip.normal",
        ),
    ] {
        let scene_text = SCENE.replace("[render]\nsize = [320, 200]\n", "") + text;
        let file = common::scene_file("bad-render", &scene_text);
        let err = scene::load(&file, &[]).err().unwrap().to_string();
        assert!(
            err.contains("bad-render.toml") && err.contains(key),
            "{text}: {err}"
        );
    }
}
