//! Pictures of the free body (the issue "Untethered", item 6): the `flight` camera that rises
//! with the robot beside a height scale, the HUD's flight lines, a liftoff video, and the glTF
//! export of the body's motion. A clamped frame is drawn exactly as before (the goldens in
//! tests/render.rs hold that); these tests hold where a free body is drawn.

use image::RgbaImage;
use spinwing::geometry::Part;
use spinwing::render::{
    project_to_pixel, Backend, BodyPose, CameraPreset, Frame, Overlay, RenderOptions, Renderer,
    View,
};
use spinwing::robot::Robot;
use spinwing::trace::{FlightSample, ModelKind, Trace};
use std::process::Command;
use std::sync::OnceLock;

const W: u32 = 480;
const H: u32 = 270;

fn held_robot(duration_s: f64) -> Robot {
    Robot::load(
        "calibrated",
        &[
            "flight.mode=free".to_string(),
            "flight.base_yaw_inertia_mg_mm2=1e7".to_string(),
            format!("simulation.duration_s={duration_s}"),
        ],
    )
    .expect("the held free robot loads")
}

/// 0.46 s of the held robot: on the table until ≈ 0.21 s, then climbing (≈ 40 mm up at the end;
/// a little past the 0.45 s the export test keys, so its last key is inside this trace).
fn liftoff() -> &'static (Robot, Trace) {
    static RUN: OnceLock<(Robot, Trace)> = OnceLock::new();
    RUN.get_or_init(|| {
        let robot = held_robot(0.46);
        let trace = robot
            .simulate(ModelKind::Rigid, &mut |_| {})
            .expect("simulates");
        (robot, trace)
    })
}

fn renderer(robot: &Robot) -> Renderer {
    Renderer::new(
        robot,
        &RenderOptions {
            width: W,
            height: H,
            backend: Backend::Auto,
        },
    )
    .unwrap_or_else(|e| {
        panic!("no renderer ({e}); this test needs Mesa's CPU drivers or a GPU, not a skip")
    })
}

/// Rows and columns of the pixels where `a` and `b` differ clearly (summed channel difference
/// above 60 of 765): the mean row, and how many.
fn changed(a: &RgbaImage, b: &RgbaImage) -> (f32, usize) {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (y, (ra, rb)) in a.rows().zip(b.rows()).enumerate() {
        for (pa, pb) in ra.zip(rb) {
            let d: i32 = (0..3).map(|k| (pa[k] as i32 - pb[k] as i32).abs()).sum();
            if d > 60 {
                sum += y as f64;
                n += 1;
            }
        }
    }
    ((sum / n.max(1) as f64) as f32, n)
}

/// The robot's mean image row in `frame`: the pixels it changes against the same frame with
/// every robot part hidden (no table, so no shadow on it counts).
fn robot_row(r: &mut Renderer, frame: &Frame) -> f32 {
    let with = r.render(frame).expect("renders");
    let without = r
        .render(&Frame {
            view: View {
                hidden: Part::ALL.to_vec(),
                ..frame.view.clone()
            },
            ..frame.clone()
        })
        .expect("renders");
    let (row, n) = changed(&with, &without);
    assert!(n > 500, "the robot covers only {n} pixels");
    row
}

/// The `flight` view raises the robot by the body's height and its camera rises with it: with
/// the camera left where it was the robot moves up the image by the height's projection; with
/// it following, the robot stays where it was in the frame and the height scale moves instead.
/// A body at height 0 and yaw 0 draws exactly the clamped robot, byte for byte.
#[test]
fn the_flight_camera_rises_with_the_body_beside_its_scale() {
    let (robot, trace) = liftoff();
    let mut r = renderer(robot);
    // The first moment 12 mm up: in the fixed camera's frame (64 mm tall) either way.
    let t_up = trace
        .flight
        .as_ref()
        .unwrap()
        .iter()
        .find(|f| f.height_mm > 12.0)
        .expect("the robot rises 12 mm")
        .t_ms;
    let up = Frame::of_trace(
        trace,
        t_up,
        CameraPreset::Flight.view(&robot.geometry),
        Overlay::default(),
    );
    let body = up
        .body
        .expect("a free trace's frame carries the body's pose");
    let height = body.height_mm as f32;
    assert!(height > 5.0, "the robot rose only {height} mm");
    let on_table = Frame {
        body: Some(BodyPose {
            height_mm: 0.0,
            yaw: 0.0,
            ..body
        }),
        ..up.clone()
    };
    let fixed = |f: &Frame| Frame {
        view: View {
            follow: false,
            table: false,
            height_scale: false,
            wake: false,
            ..f.view.clone()
        },
        ..f.clone()
    };
    let followed = |f: &Frame| Frame {
        view: View {
            table: false,
            height_scale: false,
            wake: false,
            ..f.view.clone()
        },
        ..f.clone()
    };
    // Where the wings' centre lands on screen at rest and raised, the camera fixed.
    let cam = CameraPreset::Flight.view(&robot.geometry).camera;
    let m = cam.clip_from_world(W as f32 / H as f32);
    let wc = robot.geometry.wings.center as f32;
    let p0 = project_to_pixel(&m, glam::Vec3::new(0.0, 0.0, -wc), W as f32, H as f32).unwrap();
    let p1 = project_to_pixel(
        &m,
        glam::Vec3::new(0.0, 0.0, -wc - height),
        W as f32,
        H as f32,
    )
    .unwrap();
    let expected = p0.1 - p1.1;
    let rest = robot_row(&mut r, &fixed(&on_table));
    let raised = robot_row(&mut r, &fixed(&up));
    // The robot's own pose (its angles) is the same in both: it moves as a whole, so its mean
    // row moves by the projection of the height (within 10 %: perspective on a 40 mm robot at
    // 120 mm).
    assert!(
        ((rest - raised) - expected).abs() < 0.1 * expected,
        "the robot moved up {} px, the height projects to {expected} px",
        rest - raised
    );
    let rest_followed = robot_row(&mut r, &followed(&on_table));
    let raised_followed = robot_row(&mut r, &followed(&up));
    assert!(
        (rest_followed - raised_followed).abs() < 0.05 * expected,
        "the following camera lets the robot move {} px",
        rest_followed - raised_followed
    );
    // The height scale is in the view, and it is what moves when the camera follows: its image
    // differs between the two heights where the robot's (hidden) does not.
    let scale_only = |f: &Frame| Frame {
        view: View {
            hidden: Part::ALL.to_vec(),
            table: false,
            wake: false,
            ..f.view.clone()
        },
        overlay: Overlay::default(),
        ..f.clone()
    };
    let a = r.render(&scale_only(&on_table)).expect("renders");
    let b = r.render(&scale_only(&up)).expect("renders");
    let bare = r
        .render(&Frame {
            view: View {
                height_scale: false,
                ..scale_only(&up).view
            },
            ..up.clone()
        })
        .expect("renders");
    assert!(changed(&b, &bare).1 > 200, "no height scale in the view");
    assert!(
        changed(&a, &b).1 > 50,
        "the scale did not move past the camera"
    );
    // At height 0 and yaw 0 the free body's frame is the clamped one, to the byte (the hero view:
    // no HUD, which only a following view adds).
    let hero = CameraPreset::Hero.view(&robot.geometry);
    let clamped = Frame {
        body: None,
        view: hero.clone(),
        ..on_table.clone()
    };
    let zero = Frame {
        view: hero,
        ..on_table.clone()
    };
    assert_eq!(
        r.render(&clamped).expect("renders").as_raw(),
        r.render(&zero).expect("renders").as_raw()
    );
}

/// The free body's yaw turns the whole robot: a frame turned by a quarter turn in yaw is the
/// unturned frame of a sample whose every angle is a quarter turn more (seen from below, where
/// only the robot turns).
#[test]
fn the_body_yaw_turns_every_part_with_it() {
    let (robot, trace) = liftoff();
    let mut r = renderer(robot);
    let t = 300.0;
    let base = Frame {
        body: None,
        ..Frame::of_trace(
            trace,
            t,
            CameraPreset::Bottom.view(&robot.geometry),
            Overlay::default(),
        )
    };
    let q = std::f64::consts::FRAC_PI_2;
    let yawed = Frame {
        body: Some(BodyPose {
            height_mm: 0.0,
            yaw: q,
            flight: FlightSample::default(),
        }),
        ..base.clone()
    };
    let mut s = base.sample;
    s.theta_coil += q;
    s.theta_shaft += q;
    s.theta_wing += q;
    // The base (angle 0) turns too in the yawed frame; in the other it stays: compare the wings'
    // disc, hiding the base's parts in both.
    let hide = |f: Frame| Frame {
        view: View {
            hidden: vec![
                Part::SupportBase,
                Part::MagnetHolder,
                Part::Magnet,
                Part::StopPosts,
                Part::LowerRod,
                Part::TitaniumSpring,
            ],
            ..f.view.clone()
        },
        ..f
    };
    let turned = Frame {
        sample: s,
        body: None,
        ..base.clone()
    };
    let a = r.render(&hide(yawed)).expect("renders");
    let b = r.render(&hide(turned)).expect("renders");
    let c = r.render(&hide(base)).expect("renders");
    let (_, same) = changed(&a, &b);
    let (_, moved) = changed(&a, &c);
    assert!(moved > 1000, "the yaw did not turn the robot ({moved} px)");
    assert!(
        same * 50 < moved,
        "the yawed frame differs from the turned sample in {same} px (vs {moved})"
    );
}

/// `spinwing video --camera flight` of a free run: the liftoff as frames with the flight HUD; and
/// `spinwing export` of it: the body's nodes under a `free body` node keyed with the height and
/// the yaw, which the Khronos validator accepts.
#[test]
fn the_liftoff_video_and_gltf_show_the_body_rising() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let o = Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args(["video", "--model", "rigid", "--camera", "flight"])
        .args(["--set", "flight.mode=free"])
        .args(["--set", "flight.base_yaw_inertia_mg_mm2=1e7"])
        .args([
            "--from", "0.15", "--to", "0.45", "--slowmo", "1", "--fps", "20",
        ])
        .args(["--width", "320", "--height", "180", "--format", "png"])
        .arg("--out")
        .arg(&frames)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut pngs: Vec<_> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    pngs.sort();
    assert_eq!(
        pngs.len(),
        7,
        "0.15 to 0.45 s at 20 frames a second, both ends: {pngs:?}"
    );
    // The HUD's panel (top left) changes as the body climbs; the first frames stand on the table.
    let first = image::open(&pngs[0]).unwrap().to_rgba8();
    let last = image::open(&pngs[6]).unwrap().to_rgba8();
    let corner = |img: &RgbaImage| image::imageops::crop_imm(img, 0, 0, 120, 60).to_image();
    assert!(changed(&corner(&first), &corner(&last)).1 > 20);

    let glb = dir.path().join("flight.glb");
    let o = Command::new(env!("CARGO_BIN_EXE_spinwing"))
        .args(["export", "--model", "rigid"])
        .args(["--set", "flight.mode=free"])
        .args(["--set", "flight.base_yaw_inertia_mg_mm2=1e7"])
        .args(["--from", "0.3", "--to", "0.45", "--slowmo", "1", "--out"])
        .arg(&glb)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&glb).unwrap();
    assert_eq!(super::export::validator_errors(&bytes), 0);
    let (json, bin) = super::export::chunks(&bytes);
    let nodes = json["nodes"].as_array().unwrap();
    let body = nodes
        .iter()
        .position(|n| {
            n["name"]
                .as_str()
                .is_some_and(|s| s.starts_with("free body"))
        })
        .expect("a free body node");
    assert_eq!(nodes[body]["children"].as_array().map(Vec::len), Some(6));
    let channels = json["animations"][0]["channels"].as_array().unwrap();
    let samplers = json["animations"][0]["samplers"].as_array().unwrap();
    let translation = channels
        .iter()
        .find(|c| c["target"]["node"] == body && c["target"]["path"] == "translation")
        .expect("the body's height is keyed");
    let sampler = &samplers[translation["sampler"].as_u64().unwrap() as usize];
    let accessor = |k: &str| sampler[k].as_u64().unwrap() as usize;
    let keys = super::export::floats(&json, bin, accessor("output"));
    let times = super::export::floats(&json, bin, accessor("input"));
    // glTF's +y is up, in metres: the last key is the trace's height at the last key's time
    // (animation seconds at 1× from the window's start).
    let (_, trace) = liftoff();
    let t_ms = 300.0 + 1000.0 * f64::from(*times.last().unwrap());
    let h = trace.flight_at(t_ms).unwrap().height_mm;
    let y = keys[keys.len() - 2];
    assert!(
        ((f64::from(y) - h * 1e-3) / (h * 1e-3)).abs() < 1e-5,
        "key {y} m against {h} mm"
    );
    assert!(keys[1] < y, "the body rises through the window");
}
