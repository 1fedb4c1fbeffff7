//! Rendering: shaders validate on the CPU; a few views match golden images within a perceptual
//! tolerance (shadowed hero, the quarter-dollar scale view, a 1/1000 s motion-blurred still);
//! a blurred wing covers the sector the trace says it swept; `--exposure-us 0` is the instant
//! render byte for byte; overlays and readback do what they claim; a missing backend is a clear
//! error.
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
        subframes: Vec::new(),
        body: None,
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
        ("scale", CameraPreset::Scale, Overlay::default()),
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
            subframes: Vec::new(),
            body: None,
        })
        .expect("renders");
    let mut wide = renderer(128, 60);
    let b = wide
        .render(&Frame {
            beams: None,
            sample: sample(true),
            view: view(&wide),
            overlay: Overlay::default(),
            subframes: Vec::new(),
            body: None,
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
            subframes: Vec::new(),
            body: None,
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
        // Metal cannot exist on Linux: the fix is another backend, not a driver to install.
        assert!(e.to_string().contains("does not exist on linux"), "{e}");
        assert!(
            e.to_string().contains("--backend vulkan, gl or auto"),
            "{e}"
        );
        assert!(!e.to_string().contains("apt-get"), "{e}");
    }
}

#[test]
fn render_cli_without_adapter_exits_2_with_the_apt_hint() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("x.png");
    // Vulkan with its driver list pointed at nothing: the machine lacks the driver, so the
    // message gives the apt command that installs Mesa's.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args(["render", "--at", "0.01", "--backend", "vulkan", "--out"])
        .arg(&out)
        .env("VK_ICD_FILENAMES", dir.path().join("no-such-icd.json"))
        .env("VK_DRIVER_FILES", dir.path().join("no-such-icd.json"))
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("apt-get install"), "{stderr}");
    assert!(!out.exists(), "no partial output");
    // Metal, or WGPU_BACKEND=dx12 under `auto`: no driver would help on Linux; the message
    // says so and names the way out.
    for (args, env, needles) in [
        (
            ["--backend", "metal"],
            None,
            vec!["does not exist on linux"],
        ),
        (
            ["--backend", "auto"],
            Some("dx12"),
            vec!["WGPU_BACKEND=dx12", "unset WGPU_BACKEND"],
        ),
    ] {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"));
        c.args(["render", "--at", "0.01"])
            .args(args)
            .arg("--out")
            .arg(&out);
        if let Some(v) = env {
            c.env("WGPU_BACKEND", v);
        }
        let o = c.output().expect("runs");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        for n in needles {
            assert!(stderr.contains(n), "stderr should contain `{n}`: {stderr}");
        }
        assert!(!stderr.contains("apt-get"), "{stderr}");
        assert!(!out.exists(), "no partial output");
    }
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
            subframes: Vec::new(),
            body: None,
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

/// The calibrated robot's reduced-model trace over 1.92 s (at steady state from 1.5 s).
fn steady_trace() -> spinwing::trace::Trace {
    Robot::load("calibrated", &["simulation.duration_s=1.92".to_string()])
        .expect("the calibrated robot loads")
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .expect("simulates")
}

#[test]
fn render_golden_motion_blurred_still_matches() {
    // A 1/1000 s exposure at steady state: the wings a blurred sector, the coils smeared along
    // their swing, the shaft and base sharp.
    let trace = steady_trace();
    let mut r = renderer(384, 216);
    let t = 1900.0;
    let frame = Frame {
        subframes: r.shutter().poses(&trace, t, 1.0),
        ..Frame::instant(
            trace.at(t),
            CameraPreset::Hero.view(r.geometry()),
            Overlay::default(),
        )
    };
    assert!(
        (12..=24).contains(&frame.subframes.len()),
        "{} sub-frames for 1/1000 s at 47 rev/s (about one per degree of the wings' 17°)",
        frame.subframes.len()
    );
    let img = r.render(&frame).expect("renders");
    check_golden("hero-blurred-1ms", &img);
}

/// The angular runs (degrees, each a (start, length)) of a circle of world radius `radius_mm` at
/// world height z = `z_mm` around the spin axis where `img` differs from `reference` by more than
/// `threshold` levels in some channel.
fn covered_runs(
    view: &View,
    img: &RgbaImage,
    reference: &RgbaImage,
    radius_mm: f32,
    z_mm: f32,
    threshold: u8,
) -> Vec<(f32, f32)> {
    let (w, h) = img.dimensions();
    let m = view.camera.clip_from_world(w as f32 / h as f32);
    let steps = 1440;
    let covered: Vec<bool> = (0..steps)
        .map(|k| {
            let a = (k as f32 * 360.0 / steps as f32).to_radians();
            let p = glam::Vec3::new(radius_mm * a.cos(), radius_mm * a.sin(), z_mm);
            let (x, y) = spinwing::render::project_to_pixel(&m, p, w as f32, h as f32)
                .expect("in front of the camera");
            let (x, y) = (x as u32, y as u32);
            assert!(x < w && y < h, "the circle leaves the image");
            let (a, b) = (img.get_pixel(x, y).0, reference.get_pixel(x, y).0);
            (0..3).any(|c| a[c].abs_diff(b[c]) > threshold)
        })
        .collect();
    // Runs of covered samples, joined across 0°.
    let start = covered
        .iter()
        .position(|&c| !c)
        .expect("somewhere uncovered");
    let mut runs = Vec::new();
    let mut k = 0;
    while k < steps {
        let i = (start + k) % steps;
        if covered[i] {
            let mut n = 0;
            while n < steps && covered[(start + k + n) % steps] {
                n += 1;
            }
            runs.push((
                i as f32 * 360.0 / steps as f32,
                n as f32 * 360.0 / steps as f32,
            ));
            k += n;
        } else {
            k += 1;
        }
    }
    runs
}

#[test]
fn render_blurred_wing_covers_the_swept_sector() {
    //! Seen along the spin axis, a wing through an exposure e covers the sector it sweeps,
    //! 2π·f_wing·e, beyond its own width: measured on a circle at 85 % of the wing's length, the
    //! covered arc through 1/1000 s minus the arc of the instant must equal the trace's sweep
    //! within 3° (the box shutter's first and last sub-frames are (N−1)/N of the sweep apart,
    //! 1° short of it at N = 17, and the run's ends are found to the 0.25° of the sampling).
    let trace = steady_trace();
    let mut r = renderer(512, 384);
    let t = 1900.0;
    let e = 1.0;
    // The bottom view from twice as far, so the whole wing circle is in frame.
    let mut view = CameraPreset::Bottom.view(r.geometry());
    view.camera.eye = view.camera.target + 2.0 * (view.camera.eye - view.camera.target);
    view.spin_arrow = false;
    let no_wings = View {
        hidden: vec![spinwing::geometry::Part::Wings],
        ..view.clone()
    };
    let s = trace.at(t);
    let instant = r
        .render(&Frame::instant(s, view.clone(), Overlay::default()))
        .expect("renders");
    let blurred = r
        .render(&Frame {
            subframes: r.shutter().poses(&trace, t, e),
            ..Frame::instant(s, view.clone(), Overlay::default())
        })
        .expect("renders");
    let reference = r
        .render(&Frame::instant(s, no_wings, Overlay::default()))
        .expect("renders");
    let g = r.geometry();
    let radius = 0.85 * g.wings.tip_radius as f32;
    let z = -(g.wings.center as f32);
    let runs = |img: &RgbaImage| covered_runs(&view, img, &reference, radius, z, 1);
    let (sharp, blur) = (runs(&instant), runs(&blurred));
    assert_eq!(sharp.len(), 2, "two wings in the instant: {sharp:?}");
    assert_eq!(blur.len(), 2, "two blurred wings: {blur:?}");
    // f_wing from the wings' speed at t (rad/ms): the sweep 2π·f_wing·e.
    let expected = (s.omega_wing * e).to_degrees() as f32;
    assert!(
        (14.0..20.0).contains(&expected),
        "47 rev/s sweeps ~17° in 1 ms, got {expected}"
    );
    for (b, a) in blur.iter().zip(&sharp) {
        let swept = b.1 - a.1;
        eprintln!(
            "blurred arc {:.2}° − instant {:.2}° = {swept:.2}° vs {expected:.2}°",
            b.1, a.1
        );
        assert!(
            (swept - expected).abs() < 3.0,
            "blurred arc {:.2}° − instant {:.2}° = {swept:.2}°, trace sweep {expected:.2}°",
            b.1,
            a.1
        );
    }
}

fn spinwing_cli(args: &[&str], out: &Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args(args)
        .arg(out)
        .output()
        .expect("runs")
}

#[test]
fn render_exposure_zero_is_the_instant_byte_for_byte() {
    // `--exposure-us 0` must be today's instant render (shadows included), and every render,
    // blurred or not, the same bytes run to run.
    let dir = tempfile::tempdir().expect("temp dir");
    let base = [
        "render", "--at", "0.2", "--width", "192", "--height", "128", "--camera", "hero",
    ];
    let run = |extra: &[&str], name: &str| {
        let out = dir.path().join(name);
        let args: Vec<&str> = base
            .iter()
            .chain(extra)
            .chain(&["--out"])
            .copied()
            .collect();
        let o = spinwing_cli(&args, &out);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(&out).expect("a PNG")
    };
    let plain = run(&[], "plain.png");
    let zero = run(&["--exposure-us", "0"], "zero.png");
    assert!(plain == zero, "--exposure-us 0 differs from no flag");
    let blur_a = run(&["--exposure-us", "1000"], "blur-a.png");
    let blur_b = run(&["--exposure-us", "1000"], "blur-b.png");
    assert!(blur_a == blur_b, "a blurred still differs run to run");
    assert!(blur_a != plain, "1000 µs drew the instant");
}

#[test]
fn render_bad_exposure_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (args, needle) in [
        (
            vec!["render", "--at", "0.1", "--exposure-us", "-5", "--out"],
            "--exposure-us -5",
        ),
        (
            vec!["render", "--at", "0.1", "--exposure-us", "NaN", "--out"],
            "--exposure-us",
        ),
        (
            vec![
                "video",
                "--debug",
                "--from",
                "0.1",
                "--to",
                "0.101",
                "--exposure-us",
                "20",
                "--out",
            ],
            "debug view stays sharp",
        ),
        (
            vec![
                "video",
                "--slowmo",
                "1",
                "--fps",
                "30",
                "--from",
                "0.1",
                "--to",
                "0.2",
                "--exposure-us",
                "40000",
                "--out",
            ],
            "between two frames",
        ),
    ] {
        let out = dir.path().join("x.png");
        let o = spinwing_cli(&args, &out);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!out.exists(), "no partial output");
    }
}

#[test]
fn render_strobe_video_with_an_exposure_still_works() {
    // Stroboscopic frames (one per coil cycle) through a 500 µs shutter.
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("strobe");
    let o = spinwing_cli(
        &[
            "video",
            "--strobe",
            "90",
            "--from",
            "1.0",
            "--to",
            "1.016",
            "--exposure-us",
            "500",
            "--format",
            "png",
            "--width",
            "64",
            "--height",
            "64",
            "--out",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let frames = std::fs::read_dir(&out).expect("frames").count();
    assert_eq!(frames, 4, "one frame per 4 ms coil cycle over 16 ms");
}

/// Kapton-coloured pixels of the ratchet close-up (with the ring hidden) whose point on the
/// beams' mid-plane lies more than `margin_mm` inside the ring's teeth.
fn beam_pixels_in_teeth(r: &Renderer, frame: &Frame, img: &RgbaImage, margin_mm: f64) -> usize {
    let g = r.geometry();
    let (w, h) = img.dimensions();
    let world_from_clip = frame
        .view
        .camera
        .clip_from_world(w as f32 / h as f32)
        .inverse();
    let z = -(g.beams.center as f32);
    let ring_outer = g.ring.outer_radius;
    let mut n = 0;
    for (x, y, p) in img.enumerate_pixels() {
        let [red, green, blue, _] = p.0.map(f32::from);
        // Amber Kapton: red well above green, blue far below it (copper's blue is not).
        if !(red > 80.0 && red > 1.15 * green && blue < 0.5 * green) {
            continue;
        }
        let ndc = glam::Vec2::new(
            (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / h as f32 * 2.0,
        );
        let a = world_from_clip.project_point3(ndc.extend(0.0));
        let b = world_from_clip.project_point3(ndc.extend(1.0));
        let s = (z - a.z) / (b.z - a.z);
        let q = a + (b - a) * s;
        let world = glam::DVec2::new(f64::from(q.x), f64::from(q.y));
        if world.length() > ring_outer {
            continue;
        }
        let ring = glam::DVec2::from_angle(-frame.sample.theta_coil).rotate(world);
        if g.ring.profile.signed_distance(ring) < -margin_mm {
            n += 1;
        }
    }
    n
}

#[test]
fn render_no_beam_is_drawn_through_a_tooth() {
    //! Over a coil cycle of the ideal clutch (beams bent just clear of the teeth at each
    //! ring–shaft angle), no pixel of a Kapton beam lies inside the ring's teeth, seen with the
    //! ring hidden on the beams' mid-plane; 0.05 mm of margin covers the beams' sides seen in
    //! perspective (0.35 mm tall at ~1.7 mm from the axis, 11 mm from the camera). Control: the
    //! same check sees the beams in the teeth when they are held straight with the ring half a
    //! tooth round.
    let trace = steady_trace();
    let mut r = renderer(512, 384);
    let mut view = CameraPreset::Ratchet.view(r.geometry());
    view.hidden.push(spinwing::geometry::Part::Ring);
    for k in 0..16 {
        let t = 1896.0 + 0.25 * f64::from(k);
        let frame = Frame::of_trace(&trace, t, view.clone(), Overlay::default());
        let img = r.render(&frame).expect("renders");
        let bad = beam_pixels_in_teeth(&r, &frame, &img, 0.05);
        assert_eq!(bad, 0, "t = {t} ms: {bad} beam pixels inside the teeth");
    }
    let pitch = r.geometry().ring.profile.pitch();
    let mut s = trace.at(1896.0);
    s.theta_coil = s.theta_shaft + 0.5 * pitch;
    let straight = Frame {
        beams: Some(vec![Default::default(); r.geometry().beams.count as usize]),
        ..Frame::instant(s, view.clone(), Overlay::default())
    };
    let img = r.render(&straight).expect("renders");
    let bad = beam_pixels_in_teeth(&r, &straight, &img, 0.05);
    assert!(
        bad > 50,
        "straight beams half a tooth round: only {bad} pixels in the teeth"
    );
}

/// 0.1 s of the calibrated robot with the contact ratchet from rest (rigid model).
fn contact_trace() -> &'static spinwing::trace::Trace {
    static TRACE: std::sync::OnceLock<spinwing::trace::Trace> = std::sync::OnceLock::new();
    TRACE.get_or_init(|| {
        Robot::load(
            "calibrated",
            &[
                "ratchet.kind=contact".to_string(),
                "simulation.duration_s=0.1".to_string(),
            ],
        )
        .expect("the calibrated robot loads")
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .expect("simulates")
    })
}

/// The time (ms) of the last coil cycle of `trace` at which its beams carry the most force.
fn mid_catch(trace: &spinwing::trace::Trace) -> f64 {
    let end = trace.end_time();
    let load = |t: f64| -> f32 {
        trace
            .beams_at(t)
            .expect("a contact trace")
            .iter()
            .map(|b| b.normal_force)
            .sum()
    };
    (0..80)
        .map(|k| end - 4.0 + 0.05 * f64::from(k))
        .max_by(|a, b| load(*a).total_cmp(&load(*b)))
        .expect("times")
}

#[test]
fn render_contact_beams_drawn_from_their_poses_stay_out_of_the_teeth() {
    //! The contact ratchet's beams drawn at their simulated deflections: over the last coil
    //! cycle of a 0.1 s run none is drawn inside the teeth (the solver keeps tip overlap below
    //! 0.03 mm and the drawn beam ends at the tip ball's centre), and a loaded frame differs
    //! from the same frame drawn with the beams straight (the poses are used).
    let trace = contact_trace();
    let mut r = renderer(512, 384);
    let mut view = CameraPreset::Ratchet.view(r.geometry());
    view.hidden.push(spinwing::geometry::Part::Ring);
    let end = trace.end_time();
    for k in 0..8 {
        let t = end - 4.0 + 0.5 * f64::from(k);
        let frame = Frame::of_trace(trace, t, view.clone(), Overlay::default());
        assert_eq!(
            frame.beams.as_ref().map(Vec::len),
            Some(r.geometry().beams.count as usize)
        );
        let img = r.render(&frame).expect("renders");
        let bad = beam_pixels_in_teeth(&r, &frame, &img, 0.05);
        assert_eq!(bad, 0, "t = {t} ms: {bad} beam pixels inside the teeth");
    }
    let t = mid_catch(trace);
    let posed = Frame::of_trace(trace, t, view.clone(), Overlay::default());
    // Straight beams, still in contact (the arrows stay): only the poses differ.
    let straight = Frame {
        beams: posed.beams.as_ref().map(|b| {
            b.iter()
                .map(|x| spinwing::trace::BeamSample {
                    deflection: 0.0,
                    ..*x
                })
                .collect()
        }),
        ..posed.clone()
    };
    let (a, b) = (
        r.render(&posed).expect("renders"),
        r.render(&straight).expect("renders"),
    );
    assert!(a != b, "the simulated deflections change nothing");
}

#[test]
fn render_golden_contact_close_up_mid_catch_matches() {
    // The ratchet close-up of the contact ratchet at the most loaded instant of its last coil
    // cycle, the beams at their simulated deflections, engagement tint on.
    let trace = contact_trace();
    let mut r = renderer(384, 216);
    let t = mid_catch(trace);
    let frame = Frame::of_trace(
        trace,
        t,
        CameraPreset::Ratchet.view(r.geometry()),
        Overlay {
            engagement: true,
            ..Overlay::default()
        },
    );
    let img = r.render(&frame).expect("renders");
    check_golden("ratchet-contact-mid-catch", &img);
}

/// With the ratchet overlay, tips in contact get a dot and a force arrow (and the key says how
/// many): the same frame with its tips marked out of contact differs only by them.
#[test]
fn render_tip_force_arrows_mark_the_tips_in_contact() {
    let trace = contact_trace();
    let mut r = renderer(640, 360);
    let frame = Frame::of_trace(
        trace,
        mid_catch(trace),
        CameraPreset::Ratchet.view(r.geometry()),
        Overlay {
            engagement: true,
            ..Overlay::default()
        },
    );
    let touching = frame
        .beams
        .as_ref()
        .expect("a contact trace gives the frame its beams")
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

/// A motion-blurred frame of the contact ratchet poses its beams at each sub-frame's instant
/// (they were the frame's centre instant's for every sub-frame): the shutter's poses carry the
/// trace's beams, they move within the exposure, and the render differs from one that holds
/// the centre's beams.
#[test]
fn blurred_contact_frames_move_their_beams() {
    let robot = Robot::load(
        "calibrated",
        &[
            "ratchet.kind=contact".into(),
            // Late enough in the spin-up that the wings move far within the exposure.
            "contact.start_s=0.3".into(),
            "simulation.duration_s=0.31".into(),
        ],
    )
    .expect("loads");
    let trace = robot
        .simulate(spinwing::trace::ModelKind::Rigid, &mut |_| {})
        .expect("simulates");
    let mut r = Renderer::new(
        &robot,
        &RenderOptions {
            width: 320,
            height: 180,
            backend: Backend::Auto,
        },
    )
    .expect("a renderer");
    let (t, e) = (305.0, 8.0);
    let poses = r.shutter().poses(&trace, t, e);
    assert!(poses.len() >= 3, "{} sub-frames", poses.len());
    let deflection = |p: &spinwing::render::Pose| {
        p.beams
            .as_ref()
            .expect("a contact trace's poses carry beams")[0]
            .deflection
    };
    for p in &poses {
        assert!((p.sample.t - t).abs() <= 0.5 * e);
        assert_eq!(p.beams, trace.beams_at(p.sample.t));
    }
    let (lo, hi) = poses
        .iter()
        .map(deflection)
        .fold((f32::MAX, f32::MIN), |(lo, hi), d| (lo.min(d), hi.max(d)));
    assert!(
        hi - lo > 0.1_f32.to_radians(),
        "beam 0 moves {}°",
        (hi - lo).to_degrees()
    );
    let frame = Frame {
        subframes: poses.clone(),
        ..Frame::of_trace(
            &trace,
            t,
            CameraPreset::Ratchet.view(r.geometry()),
            Overlay::default(),
        )
    };
    let held = Frame {
        subframes: poses
            .into_iter()
            .map(|p| spinwing::render::Pose { beams: None, ..p })
            .collect(),
        ..frame.clone()
    };
    let moving = r.render(&frame).expect("renders");
    let still = r.render(&held).expect("renders");
    let changed = moving
        .pixels()
        .zip(still.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 100, "{changed} pixels differ");
}
