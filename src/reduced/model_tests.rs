//! The reduced model's unit tests: the AVX2 build's bits, the step controller's shortcut, the
//! cost of tight tolerances (a child of `model`, in its own file to keep that one about the model).

use super::next_step;

thread_local! {
    /// Steps (accepted, rejected) taken on this thread by the run loops (test builds only).
    pub(super) static STEPS: std::cell::Cell<(u64, u64)> = const { std::cell::Cell::new((0, 0)) };
}

/// Runs the calibrated robot with `set`, returning the trace and the (accepted, rejected)
/// steps of the baseline run loop.
fn counted(set: &[&str]) -> (crate::trace::Trace, (u64, u64)) {
    let overrides: Vec<String> = set.iter().map(|s| (*s).to_string()).collect();
    let file = crate::params::RobotFile::from_toml(
        "calibrated",
        crate::params::CALIBRATED_TOML,
        &overrides,
    )
    .unwrap();
    let laws = crate::laws::Laws::new(&file).unwrap();
    let settings = super::ReducedSettings::from_file(&file);
    STEPS.with(|c| c.set((0, 0)));
    let trace = super::run(&laws, &settings, &mut |_| {}).unwrap();
    (trace, STEPS.with(std::cell::Cell::get))
}

/// The wheel's friction is the mode's (−τ·dir), so a step that overshoots ω_wing = 0 sees a
/// smooth right-hand side and the stick is located as a root: a tight tolerance costs what
/// a fifth-order method's does (h ∝ rtol^⅕), not ten times the steps per decade, as when the
/// friction's sign flipped inside the step (0.1 s at rtol 1e-11 took 2 × 10⁶ steps and
/// 5 × 10⁶ rejections then; 1e-12 took 13 s).
#[test]
fn tight_tolerances_cost_what_a_fifth_order_method_costs() {
    let (_, (loose, _)) = counted(&["simulation.duration_s=0.1", "simulation.rtol=1e-8"]);
    let (_, (tight, rejected)) = counted(&["simulation.duration_s=0.1", "simulation.rtol=1e-12"]);
    // Four decades at order 5: 10^(4/5) ≈ 6.3 times the steps; 10 allows for the events
    // and the step cap, which sets most steps at 1e-8. The old law took ≈ 10⁴ times.
    assert!(
        tight < 10 * loose,
        "{tight} steps at 1e-12 against {loose} at 1e-8"
    );
    assert!(rejected < tight / 2, "{rejected} rejected of {tight}");
}

/// The run loop compiled for AVX2 gives the same bits as the baseline build, in every
/// channel of every sample, over a spin-up with its ratchet events.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_build_gives_the_baseline_bits() {
    if !std::is_x86_feature_detected!("avx2") {
        eprintln!("no AVX2 here: nothing to compare");
        return;
    }
    let file = crate::params::RobotFile::from_toml(
        "calibrated",
        crate::params::CALIBRATED_TOML,
        &[
            "simulation.duration_s=0.3".into(),
            "drive.voltage_v=3.1".into(),
        ],
    )
    .unwrap();
    let laws = crate::laws::Laws::new(&file).unwrap();
    let set = super::ReducedSettings::from_file(&file);
    let base = super::run(&laws, &set, &mut |_| {}).unwrap();
    // SAFETY: the processor has AVX2, checked above.
    let avx2 = unsafe { super::simulate_avx2(&laws, &set, &mut |_| {}) }.unwrap();
    assert_eq!(base.samples.len(), avx2.samples.len());
    assert!(base.samples.len() > 2000);
    for (a, b) in base.samples.iter().zip(&avx2.samples) {
        let bits = |s: &crate::trace::Sample| s.channels().map(f64::to_bits);
        assert_eq!(bits(a), bits(b), "at t = {} ms", a.t);
    }
    assert!(base.samples.last().unwrap().engagements > 50.0);
}

#[test]
fn next_step_skips_the_power_only_where_it_cannot_matter() {
    //! Bit for bit the step-size formula it short-cuts, on a grid of step ratios and error
    //! ratios that straddle the shortcut's threshold (0.9·h/h_max)⁵ ever more closely.
    let full = |h: f64, err: f64, h_max: f64| {
        let grow = if err > 0.0 {
            (0.9 * err.powf(-0.2)).min(5.0)
        } else {
            5.0
        };
        (h * grow).min(h_max)
    };
    let mut n = 0;
    for h_max in [0.125, 0.1 / 3.0, 1.0, 7.3e-4] {
        for ratio in [
            1.0_f64,
            0.999_999_9,
            0.9,
            0.5,
            0.2,
            0.2 + 1e-16,
            0.2 - 1e-16,
            0.199,
            0.1,
        ] {
            let h = h_max * ratio;
            let threshold = (0.9 * ratio).powi(5);
            for rel in [-1e-3, -1e-8, -1e-9, -1e-10, -1e-14, 0.0, 1e-14, 1e-10, 1e-3] {
                for err in [threshold * (1.0 + rel), threshold * 1e-6, 0.0, 1.0] {
                    assert_eq!(
                        next_step(h, err, h_max).to_bits(),
                        full(h, err, h_max).to_bits(),
                        "h {h} err {err} h_max {h_max}"
                    );
                    n += 1;
                }
            }
        }
    }
    assert!(n > 1000);
}
