//! Rendering: shaders validate on the CPU; a few views match golden images within a perceptual
//! tolerance; overlays and readback do what they claim; a missing backend is a clear error.
//!
//! Tests that render need an adapter (Mesa's lavapipe or llvmpipe on CI: `apt-get install -y
//! libvulkan1 mesa-vulkan-drivers`); without one they fail loudly rather than skip.
//! Regenerate the references with `SPINWING_BLESS=1 cargo test --release --test tests render`.

use std::path::{Path, PathBuf};

use image::RgbaImage;
use spinwing::render::{
    Backend, CameraPreset, Frame, Overlay, RenderError, RenderOptions, Renderer, View,
};
use spinwing::robot::Robot;
use spinwing::trace::Sample;
use spinwing::InputError as _;

fn robot() -> Robot {
    Robot::load("calibrated", &[]).expect("the calibrated robot loads")
}

fn renderer(width: u32, height: u32) -> Renderer {
    Renderer::new(
        &robot(),
        &RenderOptions {
            width,
            height,
            backend: Backend::Auto,
        },
    )
    .unwrap_or_else(|e| {
        panic!("no renderer ({e}); this test needs Mesa's CPU drivers or a GPU, not a skip")
    })
}

/// A fixed mid-cycle state: coil swung, ratchet engaged, steel spring wound.
fn sample(engaged: bool) -> Sample {
    Sample {
        t: 1234.5,
        theta_coil: 0.35,
        omega_coil: 0.2,
        theta_con: if engaged { 0.45 } else { 0.0 },
        theta_shaft: 2.1,
        theta_wing: if engaged { 1.65 } else { 2.1 },
        omega_wing: 0.296,
        engaged: if engaged { 1.0 } else { 0.0 },
        ..Sample::default()
    }
}

fn frame(r: &Renderer, preset: CameraPreset, engaged: bool, overlay: Overlay) -> Frame {
    Frame {
        beams: None,
        sample: sample(engaged),
        view: preset.view(r.geometry()),
        overlay,
    }
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// CIE L*a*b* of an sRGB pixel (D65).
fn lab(p: [u8; 4]) -> [f32; 3] {
    let lin = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let (r, g, b) = (lin(p[0]), lin(p[1]), lin(p[2]));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f32| {
        if t > 0.008856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// Per-pixel CIE76 colour difference ΔE*ab.
fn delta_e(a: &RgbaImage, b: &RgbaImage) -> Vec<f32> {
    a.pixels()
        .zip(b.pixels())
        .map(|(p, q)| {
            let (l1, l2) = (lab(p.0), lab(q.0));
            ((l1[0] - l2[0]).powi(2) + (l1[1] - l2[1]).powi(2) + (l1[2] - l2[2]).powi(2)).sqrt()
        })
        .collect()
}

/// The perceptual tolerance of the golden tests.
///
/// Mean ΔE ≤ 1.0 (a ΔE of ~2.3 is one just-noticeable difference, so the average pixel must be
/// indistinguishable) and at most 1 % of pixels with ΔE > 10 (clearly different colour). Mesa
/// versions and Vulkan vs GL differ by ±1 level in a few edge pixels (mean ΔE ≈ 0.01); a part
/// that moves, disappears or changes material covers well over 1 % of a view with ΔE ≫ 10.
fn within_tolerance(d: &[f32]) -> (bool, f32, f32) {
    let mean = d.iter().sum::<f32>() / d.len().max(1) as f32;
    let big = d.iter().filter(|&&e| e > 10.0).count() as f32 / d.len().max(1) as f32;
    (mean <= 1.0 && big <= 0.01, mean, big)
}

fn check_golden(name: &str, actual: &RgbaImage) {
    let dir = golden_dir();
    let reference = dir.join(format!("{name}.png"));
    if std::env::var_os("SPINWING_BLESS").is_some() {
        actual.save(&reference).expect("writing the reference");
        return;
    }
    let expected = image::open(&reference)
        .unwrap_or_else(|e| {
            panic!(
                "reading {}: {e} (bless with SPINWING_BLESS=1)",
                reference.display()
            )
        })
        .to_rgba8();
    assert_eq!(
        expected.dimensions(),
        actual.dimensions(),
        "{name}: size differs from the reference"
    );
    let d = delta_e(&expected, actual);
    let (ok, mean, big) = within_tolerance(&d);
    if !ok {
        actual.save(dir.join(format!("{name}-actual.png"))).ok();
        let diff = RgbaImage::from_fn(actual.width(), actual.height(), |x, y| {
            let e = d[(y * actual.width() + x) as usize];
            let v = (e * 8.0).min(255.0) as u8;
            image::Rgba([v, v, v, 255])
        });
        diff.save(dir.join(format!("{name}-difference.png"))).ok();
        panic!(
            "{name}: mean ΔE {mean:.3} (≤ 1.0), {:.2} % of pixels with ΔE > 10 (≤ 1 %); wrote \
             {name}-actual.png and {name}-difference.png in {}",
            big * 100.0,
            dir.display()
        );
    }
}

#[test]
fn render_every_wgsl_file_validates_with_naga() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("shaders/ exists") {
        let path = entry.expect("a directory entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let src = std::fs::read_to_string(&path).expect("readable shader");
        let module = naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        assert!(
            spinwing::render::shaders::ALL
                .iter()
                .any(|(n, s)| *n == name && *s == src),
            "{name} is not embedded by src/render/shaders.rs"
        );
        n += 1;
    }
    assert_eq!(
        n,
        spinwing::render::shaders::ALL.len(),
        "shader files vs embedded shaders"
    );
}

#[test]
fn render_golden_views_match() {
    let mut r = renderer(384, 216);
    let cases = [
        ("hero", CameraPreset::Hero, Overlay::default()),
        (
            "ratchet-engaged",
            CameraPreset::Ratchet,
            Overlay {
                engagement: true,
                ..Overlay::default()
            },
        ),
        ("exploded", CameraPreset::Exploded, Overlay::default()),
        (
            "steel-spring",
            CameraPreset::SteelSpring,
            Overlay {
                spring: true,
                ..Overlay::default()
            },
        ),
    ];
    for (name, preset, overlay) in cases {
        let img = r
            .render(&frame(&r, preset, true, overlay))
            .expect("renders");
        check_golden(name, &img);
    }
}

#[test]
fn render_tolerance_rejects_a_different_frame() {
    // The tolerance must not be so loose that the engaged and free states pass as equal.
    let mut r = renderer(384, 216);
    let overlay = Overlay {
        engagement: true,
        ..Overlay::default()
    };
    let a = r
        .render(&frame(&r, CameraPreset::Ratchet, true, overlay.clone()))
        .expect("renders");
    let b = r
        .render(&frame(&r, CameraPreset::Ratchet, false, overlay))
        .expect("renders");
    let (ok, mean, _) = within_tolerance(&delta_e(&a, &b));
    assert!(!ok, "engaged vs free passed the tolerance (mean ΔE {mean})");
    let (ok, mean, _) = within_tolerance(&delta_e(&a, &a));
    assert!(ok && mean == 0.0);
}

/// Pixels that carry the engaged tint (strongly green).
fn green_pixels(img: &RgbaImage) -> usize {
    img.pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0.map(u32::from);
            g > 110 && g * 10 > r * 16 && g * 10 > b * 16
        })
        .count()
}

#[test]
fn render_engagement_overlay_tints_the_ring_only_when_engaged() {
    let mut r = renderer(256, 192);
    let overlay = Overlay {
        engagement: true,
        ..Overlay::default()
    };
    let engaged = r
        .render(&frame(&r, CameraPreset::Ratchet, true, overlay.clone()))
        .expect("renders");
    let free = r
        .render(&frame(&r, CameraPreset::Ratchet, false, overlay))
        .expect("renders");
    let plain = r
        .render(&frame(&r, CameraPreset::Ratchet, true, Overlay::default()))
        .expect("renders");
    let total = (256 * 192) as f64;
    let share = |img: &RgbaImage| green_pixels(img) as f64 / total;
    // The ring (Ø4 mm) fills a large part of the close-up: its annulus alone is > 8 % of it.
    assert!(
        share(&engaged) > 0.08,
        "engaged tint covers {:.3}",
        share(&engaged)
    );
    assert!(
        share(&free) < 0.002,
        "free frame has green {:.4}",
        share(&free)
    );
    assert!(
        share(&plain) < 0.002,
        "no overlay has green {:.4}",
        share(&plain)
    );
}

#[test]
fn render_readback_of_an_unaligned_width_is_not_skewed() {
    // 100 px × 4 B = 400 B per row, padded to 512 on the GPU. With the same vertical field of view
    // and height, a 128 px wide image (512 B rows, no padding) shows the same pixels 14 columns
    // in: the 100 px image must equal that crop.
    let view = |r: &Renderer| CameraPreset::Hero.view(r.geometry());
    let mut narrow = renderer(100, 60);
    let a = narrow
        .render(&Frame {
            beams: None,
            sample: sample(true),
            view: view(&narrow),
            overlay: Overlay::default(),
        })
        .expect("renders");
    let mut wide = renderer(128, 60);
    let b = wide
        .render(&Frame {
            beams: None,
            sample: sample(true),
            view: view(&wide),
            overlay: Overlay::default(),
        })
        .expect("renders");
    let crop = image::imageops::crop_imm(&b, 14, 0, 100, 60).to_image();
    let mean_abs = |x: &RgbaImage, y: &RgbaImage| {
        x.as_raw()
            .iter()
            .zip(y.as_raw())
            .map(|(p, q)| (i32::from(*p) - i32::from(*q)).abs() as f64)
            .sum::<f64>()
            / x.as_raw().len() as f64
    };
    let same = mean_abs(&a, &crop);
    assert!(
        same < 1.0,
        "100×60 differs from the 128×60 crop by {same:.2} levels"
    );
    // The view is asymmetric, so the check above can tell a mirrored or sheared image apart.
    let flipped = image::imageops::flip_horizontal(&a);
    let mirror = mean_abs(&a, &flipped);
    assert!(
        mirror > 4.0 * same.max(0.5),
        "the test image is too symmetric ({mirror:.2})"
    );
    let lit = a.pixels().filter(|p| p.0[0] > 150).count();
    assert!(
        lit > 20,
        "the robot is missing from the frame ({lit} bright pixels)"
    );
}

#[test]
fn render_stream_delivers_every_frame_in_order() {
    let mut r = renderer(128, 64);
    let views: Vec<View> = CameraPreset::ALL
        .iter()
        .map(|p| p.view(r.geometry()))
        .collect();
    let frames: Vec<Frame> = views
        .iter()
        .map(|v| Frame {
            beams: None,
            sample: sample(true),
            view: v.clone(),
            overlay: Overlay::default(),
        })
        .collect();
    let singles: Vec<RgbaImage> = frames
        .iter()
        .map(|f| r.render(f).expect("renders"))
        .collect();
    let mut got = Vec::new();
    r.render_stream(frames, |i, img| {
        got.push((i, img));
        Ok(())
    })
    .expect("streams");
    assert_eq!(got.len(), singles.len());
    for (k, (i, img)) in got.iter().enumerate() {
        assert_eq!(*i, k);
        assert_eq!(
            img, &singles[k],
            "stream frame {k} differs from a single render"
        );
    }
}

#[test]
fn render_unknown_or_missing_backend_is_a_clear_error() {
    let e = "nonsense".parse::<Backend>().expect_err("not a backend");
    assert!(e.to_string().contains("expected auto, vulkan, gl"), "{e}");
    if cfg!(target_os = "linux") {
        let e = Renderer::new(
            &robot(),
            &RenderOptions {
                backend: Backend::Metal,
                ..RenderOptions::default()
            },
        )
        .expect_err("no Metal on Linux");
        assert!(matches!(e, RenderError::NoAdapter { .. }), "{e}");
        assert!(e.is_input_error());
        assert!(
            e.to_string()
                .contains("apt-get install -y libvulkan1 mesa-vulkan-drivers"),
            "{e}"
        );
    }
}

#[test]
fn render_cli_without_adapter_exits_2_with_the_apt_hint() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("x.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args(["render", "--at", "0.01", "--backend", "metal", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("apt-get install"), "{stderr}");
    assert!(!out.exists(), "no partial output");
}

#[test]
fn render_cli_writes_a_png() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("still.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args([
            "render",
            "--at",
            "0.05",
            "--camera",
            "ratchet",
            "--overlay",
            "--width",
            "200",
            "--height",
            "120",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (200, 120));
}

#[test]
fn render_large_unwrapped_angles_draw_like_their_remainder() {
    // A 600 s run (the longest the robot file allows) at 47 rev/s leaves the wings' unwrapped
    // angle at ~1.8e5 rad, where an f32 is only good to 0.016 rad: the angle must still draw
    // as its remainder.
    let mut r = renderer(256, 144);
    let mut s = sample(true);
    let view = CameraPreset::Hero.view(r.geometry());
    let mut at = |s: Sample| {
        r.render(&Frame {
            beams: None,
            sample: s,
            view: view.clone(),
            overlay: Overlay::default(),
        })
        .expect("renders")
    };
    let small = at(s);
    let turns = std::f64::consts::TAU * 28_200.0;
    s.theta_wing += turns;
    s.theta_shaft += turns;
    let large = at(s);
    let (ok, mean, _) = within_tolerance(&delta_e(&small, &large));
    assert!(
        ok && mean < 0.05,
        "28 200 turns later the image differs (mean ΔE {mean})"
    );
}

#[test]
fn render_vulkan_and_gl_agree() {
    // Both Mesa CPU drivers are installed on CI; they differ by ±1 level in a few pixels.
    let r = robot();
    let mut images = Vec::new();
    for backend in [Backend::Vulkan, Backend::Gl] {
        let mut ren = Renderer::new(
            &r,
            &RenderOptions {
                width: 256,
                height: 144,
                backend,
            },
        )
        .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let f = frame(&ren, CameraPreset::SteelSpring, true, Overlay::all());
        images.push(ren.render(&f).expect("renders"));
    }
    let (ok, mean, big) = within_tolerance(&delta_e(&images[0], &images[1]));
    assert!(
        ok && mean < 0.2,
        "Vulkan vs GL: mean ΔE {mean}, {big} of pixels > 10"
    );
}

#[test]
fn render_geometry_keys_are_range_checked() {
    for (set, key) in [
        (
            "ratchet.ring_tooth_tip_diameter_mm=2.0",
            "ratchet.ring_tooth_tip_diameter_mm",
        ),
        ("ratchet.ring_teeth=2", "ratchet.ring_teeth"),
        ("ratchet.beams=0", "ratchet.beams"),
        (
            "geometry.kapton_tube_inner_diameter_mm=0.2",
            "geometry.kapton_tube_inner_diameter_mm",
        ),
        ("geometry.base_side_mm=-1", "geometry.base_side_mm"),
        (
            "geometry.wing_root_radius_mm=19.5",
            "geometry.wing_root_radius_mm",
        ),
    ] {
        let e = Robot::load("calibrated", &[set.to_string()]).expect_err(set);
        assert!(e.to_string().contains(key), "{set}: {e}");
    }
}

/// Beam pixels lying over the ring's teeth deeper than a tip ball's radius (plus the edge's
/// blur), in a straight-down view of the beams alone with the ring turned `ring_deg` from the
/// shaft; and how many beam pixels there are.
fn beam_pixels_in_teeth(
    r: &mut Renderer,
    ring_deg: f64,
    beams: Option<Vec<spinwing::trace::BeamSample>>,
) -> (usize, usize) {
    use glam::{DVec2, Vec3};
    use spinwing::geometry::{Part, PartGeometry};
    use spinwing::render::{project_to_pixel, Camera};
    let g = r.geometry().clone();
    let z = PartGeometry::z(g.beams.center) as f32;
    let target = Vec3::new(0.0, 0.0, z);
    let camera = Camera {
        eye: target + Vec3::new(0.0, 0.0, -9.0),
        target,
        up: Vec3::Y,
        fov_y_deg: 30.0,
    };
    let view = View {
        camera,
        hidden: Part::ALL
            .into_iter()
            .filter(|p| *p != Part::KaptonBeams)
            .collect(),
        explode: false,
        labels: false,
        spin_arrow: false,
    };
    let sample = Sample {
        theta_coil: ring_deg.to_radians(),
        ..Sample::default()
    };
    let (w, h) = (480_u32, 480_u32);
    let img = r
        .render(&Frame {
            sample,
            beams,
            view: view.clone(),
            overlay: Overlay::default(),
        })
        .expect("renders");
    // Kapton's amber against the blue-grey background.
    let is_beam = |x: f32, y: f32| {
        let (x, y) = (x.round() as i64, y.round() as i64);
        (0..i64::from(w)).contains(&x)
            && (0..i64::from(h)).contains(&y)
            && img.get_pixel(x as u32, y as u32).0[0] as i32
                - img.get_pixel(x as u32, y as u32).0[2] as i32
                > 60
    };
    let beam_pixels = img
        .pixels()
        .filter(|p| i32::from(p.0[0]) - i32::from(p.0[2]) > 60)
        .count();
    let clip = camera.clip_from_world(w as f32 / h as f32);
    let mm_per_px = 2.0 * 9.0 * (15f64).to_radians().tan() / f64::from(h);
    let margin = g.beams.tip_radius + 3.0 * mm_per_px;
    let ring_turn = DVec2::from_angle(-ring_deg.to_radians());
    let r_out = g.ring.outer_radius;
    let mut inside = 0;
    let n = 400;
    for i in 0..n {
        for j in 0..n {
            let p = DVec2::new(
                -r_out + 2.0 * r_out * f64::from(i) / f64::from(n - 1),
                -r_out + 2.0 * r_out * f64::from(j) / f64::from(n - 1),
            );
            if p.length() > r_out || g.ring.profile.signed_distance(ring_turn.rotate(p)) > -margin {
                continue;
            }
            let world = PartGeometry::point(p.length(), p.y.atan2(p.x), g.beams.center).as_vec3();
            if let Some((x, y)) = project_to_pixel(&clip, world, w as f32, h as f32) {
                if is_beam(x, y) {
                    inside += 1;
                }
            }
        }
    }
    (inside, beam_pixels)
}

/// No beam is drawn through a tooth, by the pixels: the beams alone, seen along the axis, cover
/// no point that lies deeper in the teeth than a tip ball's radius — with the ring at rest, part
/// way up a slope and at the next catch, and with a contact run's simulated poses. The same check
/// finds beams left straight at rest with the ring half a pitch on (so it can fail).
#[test]
fn render_no_beam_is_drawn_through_a_tooth() {
    let mut r = renderer(480, 480);
    let pitch = 360.0 / f64::from(r.geometry().ring.profile.teeth);
    for share in [0.0, 0.2, 0.45, 0.7, 0.95, -0.3] {
        let (inside, beams) = beam_pixels_in_teeth(&mut r, share * pitch, None);
        assert!(
            beams > 200,
            "only {beams} beam pixels at {share} of a pitch"
        );
        assert_eq!(
            inside, 0,
            "{inside} beam pixels inside the teeth at {share} of a pitch"
        );
    }
    let n = r.geometry().beams.count as usize;
    let (inside, _) = beam_pixels_in_teeth(&mut r, 0.5 * pitch, Some(vec![Default::default(); n]));
    assert!(
        inside > 20,
        "straight beams half a pitch on show only {inside} pixels in the teeth"
    );
    // A contact run's own poses, mid-catch.
    let (trace, k) = contact_mid_catch();
    let c = trace.contact.as_ref().unwrap();
    let s = &trace.samples[*k];
    let beams = c.beams_of(*k).to_vec();
    // Draw that pose with the shaft at 0 (the check above turns only the ring).
    let rel = (s.theta_coil - s.theta_shaft).to_degrees();
    let (inside, count) = beam_pixels_in_teeth(&mut r, rel, Some(beams));
    assert!(count > 200);
    assert_eq!(
        inside, 0,
        "{inside} pixels of simulated beams inside the teeth"
    );
}

/// 0.1 s of the contact ratchet from rest, and its last sample with the most beams loaded
/// (mid-catch, the drive stroke of the last coil cycle).
fn contact_mid_catch() -> &'static (spinwing::trace::Trace, usize) {
    static RUN: std::sync::OnceLock<(spinwing::trace::Trace, usize)> = std::sync::OnceLock::new();
    RUN.get_or_init(|| {
        let robot = Robot::load(
            "calibrated",
            &[
                "ratchet.kind=contact".into(),
                "simulation.duration_s=0.1".into(),
            ],
        )
        .unwrap();
        let trace = robot
            .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
            .unwrap();
        let c = trace.contact.as_ref().unwrap();
        let last_cycle = trace.samples.last().unwrap().t - trace.coil_period_ms();
        let k = (0..trace.samples.len())
            .filter(|&k| trace.samples[k].t >= last_cycle)
            .max_by(|&a, &b| {
                c.samples[a]
                    .loaded_beams
                    .total_cmp(&c.samples[b].loaded_beams)
            })
            .unwrap();
        assert!(
            c.samples[k].loaded_beams >= 1.0,
            "no beam is loaded in the last cycle"
        );
        (trace, k)
    })
}

/// The contact ratchet's close-up mid-catch, beams in their simulated poses, against its golden.
#[test]
fn render_golden_contact_mid_catch() {
    let (trace, k) = contact_mid_catch();
    let r = renderer(640, 360);
    let t = trace.samples[*k].t;
    let frame = Frame::of_trace(
        trace,
        t,
        CameraPreset::Ratchet.view(r.geometry()),
        Overlay {
            engagement: true,
            ..Overlay::default()
        },
    );
    assert!(
        frame.beams.is_some(),
        "a contact trace gives the frame its beams"
    );
    let mut r = r;
    let img = r.render(&frame).expect("renders");
    check_golden("contact-mid-catch", &img);
}

/// With the ratchet overlay, tips in contact get a dot and a force arrow (and the key says how
/// many): the same frame with its tips marked out of contact differs only by them.
#[test]
fn render_tip_force_arrows_mark_the_tips_in_contact() {
    let (trace, k) = contact_mid_catch();
    let mut r = renderer(640, 360);
    let frame = Frame::of_trace(
        trace,
        trace.samples[*k].t,
        CameraPreset::Ratchet.view(r.geometry()),
        Overlay {
            engagement: true,
            ..Overlay::default()
        },
    );
    let touching = frame
        .beams
        .as_ref()
        .unwrap()
        .iter()
        .filter(|b| b.contact > 0.5)
        .count();
    assert!(touching >= 1);
    let with = r.render(&frame).expect("renders");
    let mut apart = frame.clone();
    for b in apart.beams.as_mut().unwrap() {
        b.contact = 0.0;
    }
    let without = r.render(&apart).expect("renders");
    let differ = with
        .pixels()
        .zip(without.pixels())
        .filter(|(a, b)| a.0 != b.0)
        .count();
    assert!(
        differ > 40 * touching,
        "{touching} tips in contact change only {differ} pixels"
    );
    // The beams' poses are the same: the two renders differ by the 2-D marks alone, so the
    // change is confined to a small share of the image.
    assert!(differ < with.pixels().len() / 10, "{differ} pixels changed");
}
