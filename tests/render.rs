//! Offscreen render tests: the pixels show the scene where the solver puts it.
//!
//! Each test renders the paper's gear set (Table 1) through the real pipeline (wgpu, a software
//! adapter such as lavapipe is enough) and checks, pixel by pixel, that the gear bodies, the tooth
//! gaps, the line of action and the contact markers lie where the solver's world coordinates say.
//! World → pixel conversion is done here, independently of the renderer:
//! `px = W/2 + (x − c_x)·s`, `py = H/2 − (y − c_y)·s` with the camera's centre c and scale s.
//!
//! Without a graphics adapter the tests print `SKIPPED render test …` and pass, unless
//! `GEARSCOPE_REQUIRE_GPU_TESTS=1` is set (CI), when they fail.
#![cfg(feature = "gui")]

/// Prints past the test harness's output capture (straight to the process's stderr), so that
/// a plain `cargo test` shows which rendering tests were skipped.
macro_rules! skipped_note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

use gearscope::app::snapshot::{render_snapshot, SnapshotSpec};
use gearscope::app::source::SceneSource;
use gearscope::contact::ContactKind;
use gearscope::geometry::GearPair;
use gearscope::render::{Camera, Headless, Image, RenderOptions, View};
use gearscope::Params;

fn headless_or_skip(test: &str) -> Option<Headless> {
    match Headless::new() {
        Ok(h) => Some(h),
        Err(e) => {
            if std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref() == Ok("1") {
                panic!("render test {test}: {e} (GEARSCOPE_REQUIRE_GPU_TESTS=1)");
            }
            skipped_note!("SKIPPED render test {test}: {e}");
            None
        }
    }
}

/// World point → pixel index (column, row) of the pixel containing it.
fn pixel_of(cam: &Camera, img: &Image, p: [f64; 2]) -> (i64, i64) {
    let s = cam.pixels_per_metre;
    let x = f64::from(img.width) / 2.0 + (p[0] - cam.centre[0]) * s;
    let y = f64::from(img.height) / 2.0 - (p[1] - cam.centre[1]) * s;
    (x.floor() as i64, y.floor() as i64)
}

/// Whether pixel (x, y) has `colour` (opaque, sRGB 0–1) to within `tol` levels per channel.
fn has_colour(img: &Image, (x, y): (i64, i64), colour: [f32; 4], tol: i32) -> bool {
    img.pixel(x, y).is_some_and(|p| {
        (0..3).all(|i| (i32::from(p[i]) - (colour[i] * 255.0).round() as i32).abs() <= tol)
    })
}

fn polar(centre: [f64; 2], radius: f64, angle: f64) -> [f64; 2] {
    [
        centre[0] + radius * angle.cos(),
        centre[1] + radius * angle.sin(),
    ]
}

/// The first pinion angle (scanning one mesh cycle in 0.05° steps) where the solver reports a
/// tip-rounding contact.
fn angle_with_tip_contact(source: &SceneSource) -> (f64, ContactKind) {
    let step = 0.05f64.to_radians();
    let n = (source.mesh_cycle_angle() / step).ceil() as usize;
    for k in 0..n {
        let g = -0.5 * source.mesh_cycle_angle() + step * k as f64;
        if let Some(c) = source
            .kinematic_frame(g)
            .contacts
            .iter()
            .find(|c| c.kind != ContactKind::InvoluteInvolute)
        {
            return (g, c.kind);
        }
    }
    panic!("the solver reports no tip-rounding contact over a mesh cycle");
}

#[test]
fn mesh_view_shows_the_tip_contact_the_line_of_action_and_both_bodies_where_the_solver_puts_them() {
    let Some(mut gpu) = headless_or_skip("mesh_view") else {
        return;
    };
    let params = Params::default();
    let source = SceneSource::new(&params).expect("paper geometry");
    let (angle, kind) = angle_with_tip_contact(&source);
    // The trace runs along the line of action and would hide it; checked in another test.
    let options = RenderOptions {
        show_trace: false,
        ..RenderOptions::default()
    };
    let spec = SnapshotSpec {
        pinion_angle: angle,
        view: View::Mesh,
        width: 1280,
        height: 800,
        trace_samples: 0,
        options,
    };
    let shot = render_snapshot(&source, &spec, &mut gpu).expect("render");
    let (img, cam, pal) = (&shot.image, &shot.camera, &options.palette);
    assert_eq!((img.width, img.height), (1280, 800));

    // Contact markers: the pixel holding each contact point has its type's colour (the unloaded
    // marker's centre dot, 1.5 px radius, covers the pixel whose centre is ≤ 0.71 px away);
    // 3 levels of tolerance for the 8-bit blend.
    let tip: Vec<_> = shot
        .frame
        .contacts
        .iter()
        .filter(|c| c.kind == kind)
        .collect();
    assert!(!tip.is_empty());
    for c in &shot.frame.contacts {
        let px = pixel_of(cam, img, c.point);
        assert!(
            has_colour(img, px, pal.contact(c.kind), 3),
            "{:?} contact at {:?} m → pixel {px:?} is {:?}",
            c.kind,
            c.point,
            img.pixel(px.0, px.1)
        );
    }
    // ... and 12 px to either side across the line of action it is not (the unloaded marker is 5 px).
    for c in &tip {
        let n = [c.normal[1], -c.normal[0]];
        for side in [-1.0, 1.0] {
            let off = 12.0 / cam.pixels_per_metre * side;
            let q = [c.point[0] + off * n[0], c.point[1] + off * n[1]];
            assert!(!has_colour(
                img,
                pixel_of(cam, img, q),
                pal.contact(c.kind),
                3
            ));
        }
    }

    // The path of contact (drawn 3.6 px wide): at least 80 % of 200 points along it are its
    // colour (outlines and markers cross it in a few places), while 8 px to the side almost none.
    let [a, b] = source.scene.path_of_contact;
    let d = [b[0] - a[0], b[1] - a[1]];
    let len = d[0].hypot(d[1]);
    let side = [
        -d[1] / len * 8.0 / cam.pixels_per_metre,
        d[0] / len * 8.0 / cam.pixels_per_metre,
    ];
    let (mut on, mut off) = (0, 0);
    for k in 1..=200 {
        let t = k as f64 / 201.0;
        let p = [a[0] + t * d[0], a[1] + t * d[1]];
        on += usize::from(has_colour(
            img,
            pixel_of(cam, img, p),
            pal.line_of_action,
            3,
        ));
        let q = [p[0] + side[0], p[1] + side[1]];
        off += usize::from(has_colour(
            img,
            pixel_of(cam, img, q),
            pal.line_of_action,
            3,
        ));
    }
    assert!(
        on >= 160,
        "only {on}/200 points of the path of contact have its colour"
    );
    assert!(
        off <= 10,
        "{off}/200 points 8 px beside the path have its colour"
    );

    // Bodies: 1 mm inside each root circle on the line of centres (solid material, no line there).
    let pair = GearPair::new(&params);
    let pin = shot.frame.pinion_pose.centre;
    let gear = shot.frame.gear_pose.centre;
    let p_in = polar(pin, pair.pinion.root_radius - 1e-3, 0.0);
    let g_in = polar(gear, pair.gear.root_radius - 1e-3, std::f64::consts::PI);
    assert!(
        has_colour(img, pixel_of(cam, img, p_in), pal.pinion_fill, 3),
        "pinion body"
    );
    assert!(
        has_colour(img, pixel_of(cam, img, g_in), pal.gear_fill, 3),
        "gear body"
    );
}

#[test]
fn pair_view_shows_every_tooth_and_gap_at_the_solver_pose() {
    let Some(mut gpu) = headless_or_skip("pair_view") else {
        return;
    };
    let params = Params::default();
    let source = SceneSource::new(&params).expect("paper geometry");
    let angle = 7.0f64.to_radians();
    let options = RenderOptions::default();
    let spec = SnapshotSpec {
        pinion_angle: angle,
        view: View::Pair,
        width: 1280,
        height: 800,
        trace_samples: 0,
        options,
    };
    let shot = render_snapshot(&source, &spec, &mut gpu).expect("render");
    let (img, cam, pal) = (&shot.image, &shot.camera, &options.palette);
    let pair = GearPair::new(&params);
    // Frames (crate docs): tooth 0 of the pinion lies just below its local +x axis with its
    // working (upper) flank through the pitch point, so its centre line is at −ψ, ψ = s/(2r) the
    // half tooth angle at the reference circle; tooth k is turned by +k·2π/z. The gear's tooth 0
    // lies just above its local −x axis (centre line π − ψ), tooth k turned by −k·2π/z. Poses add
    // the solver's rotation. Samples: on the tooth centre line 0.4 m inside the reference circle
    // (solid tooth, 1 mm = 6 px from the base circle), and on the gap's centre line 0.5 m outside
    // it (empty unless the other gear's tooth is there, i.e. within 40° of the line of centres).
    let m = params.geometry.module;
    use std::f64::consts::PI;
    let mut checked = 0;
    let psi = |g: &gearscope::geometry::GearGeometry| g.thickness_at_pitch / (2.0 * g.pitch_radius);
    for (geo, pose, step_sign, centre0, fill, toward_mesh) in [
        (
            &pair.pinion,
            shot.frame.pinion_pose,
            1.0,
            -psi(&pair.pinion),
            pal.pinion_fill,
            0.0,
        ),
        (
            &pair.gear,
            shot.frame.gear_pose,
            -1.0,
            PI - psi(&pair.gear),
            pal.gear_fill,
            PI,
        ),
    ] {
        let pitch = geo.angular_pitch();
        for k in 0..geo.teeth as i32 {
            let tooth = pose.angle + centre0 + step_sign * f64::from(k) * pitch;
            let gap = tooth + step_sign * 0.5 * pitch;
            // Near the mesh the contact markers and the line of action cover the teeth and the
            // other gear fills the gaps; the mesh-view test checks that zone.
            let near_mesh = |a: f64| {
                (a - toward_mesh).sin().atan2((a - toward_mesh).cos()).abs() < 40f64.to_radians()
            };
            if !near_mesh(tooth) {
                let p = polar(pose.centre, geo.pitch_radius - 0.4 * m, tooth);
                let px = pixel_of(cam, img, p);
                assert!(
                    has_colour(img, px, fill, 3),
                    "tooth {k}: pixel {px:?} is {:?}",
                    img.pixel(px.0, px.1)
                );
                checked += 1;
            }
            if !near_mesh(gap) {
                let q = polar(pose.centre, geo.pitch_radius + 0.5 * m, gap);
                assert!(
                    has_colour(img, pixel_of(cam, img, q), pal.background, 3),
                    "gap after tooth {k}: {:?}",
                    img.pixel(pixel_of(cam, img, q).0, pixel_of(cam, img, q).1)
                );
                checked += 1;
            }
        }
    }
    // 20 teeth per gear at 18° pitch: at least 14 teeth and 14 gaps of each lie outside the ±40°
    // band around the line of centres.
    assert!(checked >= 2 * 2 * 14, "only {checked} samples checked");
}

#[test]
fn offscreen_render_of_the_paper_set_is_deterministic() {
    let Some(mut gpu) = headless_or_skip("deterministic") else {
        return;
    };
    let source = SceneSource::new(&Params::default()).expect("paper geometry");
    let spec = SnapshotSpec {
        width: 320,
        height: 200,
        ..SnapshotSpec::default()
    };
    let a = render_snapshot(&source, &spec, &mut gpu).expect("render");
    let b = render_snapshot(&source, &spec, &mut gpu).expect("render");
    assert_eq!(a.image, b.image);
}

#[test]
fn a_tip_rounding_zoomed_to_2000_px_radius_is_drawn_on_the_true_circle() {
    let Some(mut gpu) = headless_or_skip("tip_rounding_zoom") else {
        return;
    };
    use gearscope::render::{Builder, SceneInput};
    let params = Params::default();
    let source = SceneSource::new(&params).expect("paper geometry");
    let frame = source.kinematic_frame(0.0);
    let profile = source.kinematics.pinion_profile();
    let limits = profile.flank_limits();
    // Pinion tooth 5, a quarter turn from the mesh: nothing else is drawn near its tip.
    let tooth = 5;
    let on_rounding = |u: f64| {
        let s = limits.involute_end + u * (limits.tip_rounding_end - limits.involute_end);
        let fp = profile.flank_point(tooth, s);
        (
            frame.pinion_pose.apply(fp.position),
            fp.normal,
            fp.curvature_radius,
        )
    };
    let r = params.geometry.tip_rounding_radius;
    // 2000 px for the 0.25 mm radius: the arc's curvature is visible across the 800 px image.
    let (mid, _, rc) = on_rounding(0.5);
    assert!(
        (rc - r).abs() < 1e-12,
        "the flank point at mid-rounding has radius r"
    );
    let camera = Camera {
        centre: mid,
        pixels_per_metre: 2000.0 / r,
    };
    let options = RenderOptions {
        show_circles: false,
        ..RenderOptions::default()
    };
    let trace = [];
    let mut builder = Builder::new();
    let list = builder
        .build(
            &SceneInput {
                scene: &source.scene,
                frame: &frame,
                trace: &trace,
                camera: &camera,
                options: &options,
            },
            [800, 800],
        )
        .clone();
    let img = gpu.render(&list).expect("render");
    let fill = options.palette.pinion_fill;
    let rot = |v: [f64; 2]| {
        let (s, c) = frame.pinion_pose.angle.sin_cos();
        [c * v[0] - s * v[1], s * v[0] + c * v[1]]
    };
    // Along the true (analytic) outward normal at 41 points of the rounding: the last pixel of
    // solid fill must lie within the stroke's half width (0.65 px) plus one pixel of the true
    // edge. Drawn as the straight polyline of the solver's outline points (refinement switched
    // off with `max_segment_px = 1e9`), the same check finds the edge 3.4 px off: the chords'
    // sagitta at this zoom.
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for k in 0..=40 {
        let (p, n_local, _) = on_rounding(0.05 + 0.9 * k as f64 / 40.0);
        let n = rot(n_local);
        let (px, _) = pixel_of(&camera, &img, p);
        if !(40..760).contains(&px) || !(40..760).contains(&pixel_of(&camera, &img, p).1) {
            continue;
        }
        // Walk from 8 px inside to 8 px outside in 0.1 px steps; find the last fill pixel.
        let mut edge = None;
        for i in 0..=160 {
            let t = -8.0 + 0.1 * f64::from(i);
            let q = [
                p[0] + n[0] * t / camera.pixels_per_metre,
                p[1] + n[1] * t / camera.pixels_per_metre,
            ];
            if has_colour(&img, pixel_of(&camera, &img, q), fill, 3) {
                edge = Some(t);
            }
        }
        let edge = edge.expect("fill inside the rounding");
        worst = worst.max(edge.abs());
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} rounding points in view");
    assert!(
        worst < 2.0,
        "the drawn edge strays {worst} px from the true tip rounding"
    );
}
