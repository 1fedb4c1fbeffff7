//! Rendering throughput: the full robot at 1280×720 with 4× MSAA and the key light's shadow map,
//! including readback and PNG encoding, through the double-buffered frame stream with PNG
//! encoding on a worker thread; and a motion-blurred 1/1000 s still (its sub-frames averaged).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use spinwing::output::png::encode_rgba;
use spinwing::render::{Backend, CameraPreset, Frame, Overlay, RenderOptions, Renderer};
use spinwing::robot::Robot;
use spinwing::trace::Sample;
use std::sync::mpsc;
use std::time::Instant;

const FRAMES: usize = 12;

/// A turning robot: FRAMES samples over one coil cycle.
fn samples() -> Vec<Sample> {
    (0..FRAMES)
        .map(|i| {
            let u = i as f64 / FRAMES as f64;
            let phase = std::f64::consts::TAU * u;
            Sample {
                t: 4.0 * u,
                theta_coil: 0.45 * phase.sin(),
                theta_shaft: 1.2 * u + 0.3,
                theta_wing: 1.2 * u,
                theta_con: 0.3,
                omega_wing: 0.3,
                engaged: if u < 0.6 { 1.0 } else { 0.0 },
                ..Sample::default()
            }
        })
        .collect()
}

/// Renders the samples, encoding each PNG on a worker thread while the next frame renders.
/// Returns the total PNG bytes (so nothing is optimised away).
fn render_and_encode(r: &mut Renderer, view: &spinwing::render::View, s: &[Sample]) -> usize {
    let (tx, rx) = mpsc::channel::<image::RgbaImage>();
    let worker = std::thread::spawn(move || {
        rx.iter()
            .map(|img| encode_rgba(&img).map(|b| b.len()).unwrap_or(0))
            .sum::<usize>()
    });
    r.render_samples(s.iter().copied(), view, &Overlay::all(), |_, img| {
        tx.send(img).map_err(|e| e.to_string().into())
    })
    .expect("renders");
    drop(tx);
    worker.join().expect("encoder thread")
}

fn bench(c: &mut Criterion) {
    let robot = Robot::load("calibrated", &[]).expect("robot");
    let mut r = Renderer::new(
        &robot,
        &RenderOptions {
            width: 1280,
            height: 720,
            backend: Backend::Auto,
        },
    )
    .expect("a renderer (install mesa-vulkan-drivers on a machine without a GPU)");
    let view = CameraPreset::Hero.view(r.geometry());
    let s = samples();
    // One timed pass printed as frames per second, for the report.
    render_and_encode(&mut r, &view, &s);
    let t0 = Instant::now();
    let bytes = render_and_encode(&mut r, &view, &s);
    let dt = t0.elapsed().as_secs_f64();
    eprintln!(
        "render: {} ({} triangles, {}× MSAA) 1280×720 + readback + PNG: {:.1} fps ({:.1} ms/frame, {} kB/frame)",
        r.adapter_name(),
        r.mesh().triangle_count(),
        r.msaa_samples(),
        FRAMES as f64 / dt,
        dt * 1000.0 / FRAMES as f64,
        bytes / FRAMES / 1024
    );
    let mut g = c.benchmark_group("render");
    g.throughput(Throughput::Elements(FRAMES as u64));
    g.sample_size(10);
    g.bench_function("hero_1280x720_msaa4_readback_png_stream", |b| {
        b.iter(|| render_and_encode(&mut r, &view, &s))
    });
    g.finish();

    // A 1/1000 s exposure at steady state (47 rev/s), sub-frames from the reduced model's trace.
    let trace = Robot::load("calibrated", &["simulation.duration_s=1.92".to_string()])
        .expect("robot")
        .simulate(spinwing::trace::ModelKind::Reduced, &mut |_| {})
        .expect("simulates");
    let t = 1900.0;
    let frame = Frame {
        subframes: r.shutter().poses(&trace, t, 1.0),
        ..Frame::instant(trace.at(t), view.clone(), Overlay::default())
    };
    let blurred = |r: &mut Renderer| {
        let img = r.render(&frame).expect("renders");
        encode_rgba(&img).expect("encodes").len()
    };
    let t0 = Instant::now();
    blurred(&mut r);
    eprintln!(
        "render: 1/1000 s blurred still, 1280×720 + PNG: {} sub-frames in {:.2} s",
        frame.subframes.len(),
        t0.elapsed().as_secs_f64()
    );
    let mut g = c.benchmark_group("render_blurred");
    g.sample_size(10);
    g.bench_function("hero_1280x720_exposure_1ms_png", |b| {
        b.iter(|| blurred(&mut r))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
