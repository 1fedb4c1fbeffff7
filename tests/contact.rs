//! The contact ratchet (`ratchet.kind = "contact"`): one way only, converged in its step, the
//! limits it must approach, its torque and energy balances, and its guards.

use spinwing::robot::Robot;
use spinwing::trace::events::EventKind;
use spinwing::trace::{Metrics, ModelKind};
use std::sync::OnceLock;

fn robot(overrides: &[&str]) -> Robot {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Robot::load("calibrated", &o).unwrap()
}

fn rigid(r: &Robot) -> (Metrics, spinwing::rigid::RigidRun) {
    let run = r.run_rigid(&r.rigid_settings(), &mut |_| {}).unwrap();
    let m = r.metrics(&run.trace).unwrap();
    (m, run)
}

/// The shipped mechanism (`--robot mechanism`, the contact ratchet) 2 s from rest, run once for
/// the tests that read it.
fn mechanism_contact() -> &'static Metrics {
    static RUN: OnceLock<Metrics> = OnceLock::new();
    RUN.get_or_init(|| {
        let r = Robot::load("mechanism", &[]).unwrap();
        r.metrics(&r.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
            .unwrap()
    })
}

/// 0.5 s of the calibrated robot with the contact ratchet from rest, at the shipped settings.
fn from_rest() -> &'static (Metrics, spinwing::rigid::RigidRun) {
    static RUN: OnceLock<(Metrics, spinwing::rigid::RigidRun)> = OnceLock::new();
    RUN.get_or_init(|| {
        rigid(&robot(&[
            "ratchet.kind=contact",
            "simulation.duration_s=0.5",
        ]))
    })
}

#[test]
fn the_shaft_never_slips_back_past_a_steep_face() {
    //! Over 0.5 s from rest no tip passes a steep face the locking way, no tip sinks past the
    //! guard, and nothing warns about either; the wings spin up.
    let (m, _) = from_rest();
    let c = &m.contact;
    println!(
        "f_wing {:.3} rev/s, tunnelling {:?}, overlap {:?} mm, loaded {:?}",
        m.f_wing_rev_s, c.tunnelling_events, c.max_overlap_mm, c.loaded_beams_mean
    );
    assert_eq!(c.tunnelling_events, Some(0));
    assert!(c.max_overlap_mm.unwrap() < 0.03);
    assert!(!m
        .warnings
        .iter()
        .any(|w| w.contains("tunnelling") || w.contains("sank")));
    assert!(m.f_wing_rev_s > 15.0, "{}", m.f_wing_rev_s);
    assert!(c.mean_tip_force_mn.unwrap() > 0.5);
    // Its events: catches and releases only, each catch of a beam ended by its release (at
    // most one catch a beam still open when the run ends: 10 beams), and at least one beam's
    // catch starts every engagement of the ratchet.
    let e = &c.events;
    assert_eq!(
        (e.slip, e.tunnel, e.overlap),
        (Some(0), Some(0), Some(0)),
        "{e:?}"
    );
    let (catch, release) = (e.catch.unwrap(), e.release.unwrap());
    assert!(catch > 100 && catch.abs_diff(release) <= 10, "{e:?}");
    assert!(
        e.catches_per_cycle.unwrap() >= m.engagements_per_cycle,
        "{e:?}"
    );
}

#[test]
fn a_locking_face_far_from_radial_without_friction_slips_and_the_guard_says_so() {
    //! A locking face that slopes far from radial (ratchet.ring_steep_fraction = 0.7: it spans
    //! 70 % of the pitch, ≈ 70° from radial) with frictionless tips cannot lock: the tips are
    //! pushed up it and over the hills backwards, the tunnelling counter sees it and the metrics
    //! carry the WARNING (and no misleading diagnosis of the coil's resonance).
    let r = robot(&[
        "ratchet.kind=contact",
        "simulation.duration_s=0.15",
        "ratchet.ring_steep_fraction=0.7",
        "contact.friction_steep=0",
        "contact.friction_gentle=0",
    ]);
    let (m, run) = rigid(&r);
    let trace = &run.trace;
    let n = m.contact.tunnelling_events.unwrap();
    println!("tunnelling {n}, f_wing {:.3}", m.f_wing_rev_s);
    assert!(n > 0, "no tunnelling counted");
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("went back over the steep face")),
        "{:?}",
        m.warnings
    );
    // Each crossing is an event with its time and beam, slip or tunnel, and the counter's
    // steps are exactly those events: the trace's tunnelling column rises across each.
    let e = &m.contact.events;
    assert_eq!(e.slips_and_tunnels(), n, "{e:?}");
    let c = trace.contact.as_ref().unwrap();
    let crossings: Vec<_> = c
        .events
        .events
        .iter()
        .filter(|x| matches!(x.kind, EventKind::Slip | EventKind::Tunnel))
        .collect();
    assert_eq!(crossings.len() as u64, n);
    for x in crossings.iter().take(50) {
        assert!(x.beam.is_some_and(|b| b < 10), "{x:?}");
        let s = &trace.samples;
        let after = s.partition_point(|y| y.t < x.t_ms).min(s.len() - 1);
        let before = s.partition_point(|y| y.t < x.t_ms - 0.2).saturating_sub(1);
        assert!(
            c.samples[after].tunnelling > c.samples[before].tunnelling,
            "{x:?}: counter {} → {}",
            c.samples[before].tunnelling,
            c.samples[after].tunnelling
        );
    }
    // A catch starts each beam's load and a release ends it, alternately.
    for b in 0..10 {
        let mut last = None;
        for x in c.events.events.iter().filter(|x| x.beam == Some(b)) {
            if matches!(x.kind, EventKind::Catch | EventKind::Release) {
                assert_ne!(last, Some(x.kind), "beam {b}: two {:?} in a row", x.kind);
                last = Some(x.kind);
            }
        }
    }
    assert!(
        !m.warnings.iter().any(|w| w.contains("resonance")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn tip_torques_add_up_to_what_the_shaft_receives_and_the_ledger_closes() {
    //! Σ tip torques (read from the contacts) against the shaft assembly's angular momentum
    //! balance: RMS difference within 2 % of the RMS transmitted torque (the contact spike
    //! measured 0.4 %: what remains is the solver's unconverged impulses within a step). The
    //! energy ledger, with the ratchet's line booked from the assembly's balance, closes within
    //! 0.5 % of the energy in.
    let (m, run) = from_rest();
    let d = &run.diagnostics;
    println!(
        "torque mismatch RMS {:.4} of {:.3} µN·m RMS (max {:.3}); ledger {:?}",
        d.rms_torque_mismatch_unm,
        d.rms_transmitted_torque_unm,
        d.max_torque_mismatch_unm,
        m.ledger
    );
    assert!(d.rms_transmitted_torque_unm > 1.0);
    assert!(d.rms_torque_mismatch_unm < 0.02 * d.rms_transmitted_torque_unm);
    assert!(m.ledger.residual_relative < 5e-3, "{:?}", m.ledger);
    assert!(m.ledger.e_ratchet_uj > 0.0);
    assert!(
        m.p_ratchet_mw > 0.1 && m.p_ratchet_mw < 6.0,
        "{}",
        m.p_ratchet_mw
    );
}

#[test]
fn a_warm_started_window_costs_little_and_starts_where_the_clutch_was() {
    //! The contact ratchet from the ideal clutch's state at t = 0.6 s: the trace is the ideal
    //! clutch's up to there (same samples as an ideal run), the contact channels start there,
    //! and the contact metrics cover only the contact part, with a warning that the steady
    //! window reaches into the warm start.
    let warm = robot(&[
        "ratchet.kind=contact",
        "contact.start_s=0.6",
        "simulation.duration_s=0.65",
    ]);
    let ideal = robot(&["simulation.duration_s=0.65"]);
    let (m, run) = rigid(&warm);
    let (_, ideal_run) = rigid(&ideal);
    let t = &run.trace;
    let c = t.contact.as_ref().unwrap();
    assert!((c.start_ms - 600.0).abs() < 0.02, "{}", c.start_ms);
    let i = t.samples.partition_point(|s| s.t < 599.0);
    assert!(t.samples[..i] == ideal_run.trace.samples[..i]);
    assert!(c.samples[..i].iter().all(|s| s.loaded_beams == 0.0));
    assert!(c.samples[i + 200..].iter().any(|s| s.loaded_beams > 0.0));
    assert!(
        m.warnings.iter().any(|w| w.contains("warm start")),
        "{:?}",
        m.warnings
    );
    assert_eq!(m.contact.tunnelling_events, Some(0));
}

#[test]
fn halving_the_step_moves_the_steady_numbers_little() {
    //! 2 s from rest at the shipped 10 µs and at 5 µs (both at steady state over the last 0.4 s,
    //! where the spin-up's path no longer matters): f_wing within 0.5 %, the mean tip force
    //! within 2 %, the ratchet's loss within 2 %. The peak force is not converged (it follows the
    //! contact softness and the step): the metrics say so.
    // On the calibrated robot as these numbers were first established (500 Hz, k_coil 955, all
    // 6 mW on the flywheel, no stop): a design whose contact ratchet settles in 2 s (the
    // recalibrated robot's light-shaft contact ratchet is still wandering between two catch
    // locks at 2 s, README "Why the contact ratchet is slower"); the solver is what is tested.
    let run = |step: &str| {
        let r = robot(&[
            "ratchet.kind=contact",
            "simulation.duration_s=2",
            &format!("contact.step_us={step}"),
            "drive.frequency_hz=500",
            "titanium_spring.stiffness=955",
            "losses.power_mw=6",
            "losses.coil_power_mw=0",
            "field_fit.p_mech_mw=8.8",
            "structure.stop_stiffness=0",
        ]);
        rigid(&r).0
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| run("10"));
        let b = s.spawn(|| run("5"));
        (a.join().unwrap(), b.join().unwrap())
    });
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    let (fa, fb) = (
        a.contact.mean_tip_force_mn.unwrap(),
        b.contact.mean_tip_force_mn.unwrap(),
    );
    println!(
        "f_wing {:.4} / {:.4} rev/s, mean tip force {fa:.4} / {fb:.4} mN, ratchet {:.4} / {:.4} mW, \
         peak force {:?} / {:?} mN",
        a.f_wing_rev_s,
        b.f_wing_rev_s,
        a.p_ratchet_mw,
        b.p_ratchet_mw,
        a.contact.peak_tip_force_mn,
        b.contact.peak_tip_force_mn
    );
    assert!(a.steady_state.steady && b.steady_state.steady);
    assert!(rel(a.f_wing_rev_s, b.f_wing_rev_s) < 5e-3);
    assert!(rel(fa, fb) < 0.02);
    assert!(rel(a.p_ratchet_mw, b.p_ratchet_mw) < 0.02);
    let dependent = a.contact.setting_dependent.as_ref().unwrap();
    assert!(dependent.iter().any(|k| k == "contact.peak_tip_force_mn"));
    assert!(!dependent.iter().any(|k| k == "contact.mean_tip_force_mn"));
}

#[test]
fn many_shallow_teeth_approach_the_toothed_limit_of_the_same_catch_pitch() {
    //! 0.6 s from rest, f_wing of the contact ratchet over that of the toothed joint limit with
    //! the same catch positions: on the paper-like 20 teeth the beams' drag up the slopes and
    //! their give at each catch cost a third (measured 0.64); on 80 teeth a quarter as deep
    //! (hills at Ø3.5 mm, a 10 µm tip ball, stiffer contacts for the smaller overlap allowed) the
    //! mechanism comes within 15 % of the limit (measured 0.89). Stiffer beams do not help: the
    //! drag in the free direction grows with K (×3 Kapton: 0.69 on 80 teeth, 0.05 on 20;
    //! README "The contact ratchet"), which is why this limit is taken in the tooth depth.
    let f = |o: &[&str]| {
        let mut all = vec!["simulation.duration_s=0.6"];
        all.extend_from_slice(o);
        rigid(&robot(&all)).0.f_wing_rev_s
    };
    let shallow = [
        "ratchet.ring_teeth=80",
        "ratchet.ring_tooth_tip_diameter_mm=3.5",
        "contact.tip_radius_mm=0.01",
        "contact.contact_frequency_per_ms=1000",
    ];
    let (c20, c80) = std::thread::scope(|s| {
        let a = s.spawn(|| f(&["ratchet.kind=contact"]));
        let mut o = vec!["ratchet.kind=contact"];
        o.extend_from_slice(&shallow);
        let b = s.spawn(move || f(&o));
        (a.join().unwrap(), b.join().unwrap())
    });
    let t20 = f(&["ratchet.kind=toothed"]);
    let t80 = f(&["ratchet.kind=toothed", "ratchet.ring_teeth=80"]);
    let (r20, r80) = (c20 / t20, c80 / t80);
    println!(
        "20 teeth: {c20:.3} / {t20:.3} = {r20:.3}; 80 shallow: {c80:.3} / {t80:.3} = {r80:.3}"
    );
    assert!(r80 > 0.85, "{r80}");
    assert!(r80 > r20 + 0.15, "{r20} {r80}");
}

/// A picture of the contact ratchet late in a run from rest says how to warm-start it, with a
/// start that the robot file accepts; nothing is said for a warm start, another model or ratchet,
/// or an early frame.
#[test]
fn a_late_picture_from_rest_says_how_to_warm_start() {
    let r = robot(&["ratchet.kind=contact"]);
    let note = r
        .contact_window_note(ModelKind::Rigid, 1.9)
        .expect("a note at 1.9 s");
    assert!(note.contains("contact.start_s=1.880"), "{note}");
    let start = note.split("contact.start_s=").nth(1).unwrap();
    let start = start.split('`').next().unwrap();
    let warm = r
        .with_overrides(&[
            format!("contact.start_s={start}"),
            "simulation.duration_s=1.901".into(),
        ])
        .expect("the suggested start is accepted");
    assert_eq!(warm.contact_window_note(ModelKind::Rigid, 1.9), None);
    assert_eq!(r.contact_window_note(ModelKind::Reduced, 1.9), None);
    assert_eq!(r.contact_window_note(ModelKind::Rigid, 0.1), None);
    assert_eq!(robot(&[]).contact_window_note(ModelKind::Rigid, 1.9), None);
}

/// The deepest any drawn beam reaches into the ring's teeth over `run` (mm; < 0 inside), each
/// beam drawn as the renderer draws it (its pseudo-rigid-body centre line, `BeamGeometry::
/// centre_line`) at the deflection `deflection(sample index, beam)`.
fn deepest_beam_point(
    r: &Robot,
    run: &spinwing::rigid::RigidRun,
    from_ms: f64,
    deflection: &dyn Fn(usize, u32) -> f64,
) -> f64 {
    let g = &r.geometry;
    let mut deepest = f64::INFINITY;
    for (k, s) in run
        .trace
        .samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.t >= from_ms)
    {
        let turn = glam::DVec2::from_angle(-(s.theta_coil - s.theta_shaft));
        for i in 0..g.beams.count {
            for p in g.beams.centre_line(i, deflection(k, i), 24) {
                deepest = deepest.min(g.ring.profile.signed_distance(turn.rotate(p)));
            }
        }
    }
    deepest
}

/// No beam is drawn through a tooth: with the contact ratchet's simulated poses, and with the
/// poses the renderer gives the joint-limit ratchets (pressed just clear of the teeth), every
/// point of every drawn beam stays out of the teeth but for at most its tip ball's radius (the
/// drawn centre line ends at the ball's centre), at every sample.
#[test]
fn no_beam_is_drawn_through_a_tooth() {
    let (_, run) = from_rest();
    let r = robot(&["ratchet.kind=contact", "simulation.duration_s=0.5"]);
    let c = run.trace.contact.as_ref().expect("contact channels");
    let tip = r.geometry.beams.tip_radius;
    let d = deepest_beam_point(&r, run, 0.0, &|k, i| {
        f64::from(c.beams_of(k)[i as usize].deflection)
    });
    println!("contact: deepest drawn beam point {d:.4} mm (tip radius {tip} mm)");
    assert!(d >= -tip, "a simulated beam is drawn {d} mm into a tooth");
    // The ideal clutch, whose beams are not simulated: the renderer's rule.
    let r = robot(&["simulation.duration_s=0.3"]);
    let (_, run) = rigid(&r);
    let g = &r.geometry;
    let samples = &run.trace.samples;
    let d = deepest_beam_point(&r, &run, 0.0, &|k, i| {
        let s = &samples[k];
        g.clear_deflection(i, s.theta_coil - s.theta_shaft)
            .unwrap_or(0.0)
    });
    println!("ideal: deepest drawn beam point {d:.4} mm");
    assert!(
        d >= -tip,
        "a beam posed by clear_deflection is drawn {d} mm into a tooth"
    );
}

#[test]
fn the_calibrated_mechanism_is_the_robot_section_iii_measured() {
    //! The shipped mechanism (`--robot mechanism`: the contact ratchet on Table III's shaft, the
    //! coil's stop in place, §III's ±2.75 V at 505 Hz), 2 s from rest: θ_coil,max 26 ± 1.5°,
    //! f_wing 47 ± 1 rev/s, lift ≥ 138 mg, engaged 40–60 % of a cycle, the coil never on its
    //! stop, steady, no tip tunnelling, and the ledger closed to 0.2 % (the contact ratchet's
    //! own accounting, README). Its speed is a catch lock: 17 pitches of 4° a coil cycle.
    let r = Robot::load("mechanism", &[]).unwrap();
    let m = mechanism_contact();
    println!(
        "mechanism: f_wing {:.3}, θ {:.2}/{:.2}, engaged {:.3}, lift {:.1} mg, stop hits {}, \
         ratchet {:.3} mW",
        m.f_wing_rev_s,
        m.theta_coil_max_deg,
        m.theta_coil_min_deg,
        m.engaged_fraction,
        m.lift_mg,
        m.stop_hits_per_s,
        m.p_ratchet_mw
    );
    assert!((m.theta_coil_max_deg - 26.0).abs() <= 1.5, "θ_max");
    assert!((m.f_wing_rev_s - 47.0).abs() <= 1.0, "f_wing");
    assert!(m.lift_mg >= 138.0, "lift");
    assert!((0.40..=0.60).contains(&m.engaged_fraction), "engaged");
    assert!(!m.coil_hits_stop && m.theta_coil_min_deg > -30.0, "stop");
    assert!(m.steady_state.steady);
    assert_eq!(m.contact.tunnelling_events, Some(0));
    assert!(m.ledger.residual_relative < 2e-3, "{:?}", m.ledger);
    let f_1 = 4.0 / 360.0 * 0.5 * r.file.drive.frequency_hz;
    assert_eq!(
        spinwing::study::lockin::lock_ratio(m.f_wing_rev_s / f_1),
        Some((17, 1))
    );
}

#[test]
fn the_regression_triangle_compliant_law_in_both_models_and_the_contacts() {
    //! The mechanism's three models, 2 s from rest: the compliant-pawl law in the reduced model
    //! and in the rigid model (10 µs step) agree to 0.2 % in f_wing, 0.1° in θ_coil and 1 point
    //! of engaged fraction; both agree with the contact ratchet to 2 % in f_wing and 1.5° in
    //! θ_coil,max. The engaged fraction is held to 10 points, not the 5: the contact
    //! ratchet engages ≈ 0.3 ms less of each 4 ms cycle (0.59 against the law's 0.68) — its
    //! catch comes ≈ 0.1 ms later (its tips close their 5 µm clearance through soft contacts)
    //! and its tips bounce after it (≈ 5.7 engagements a cycle against 1, the gaps counted
    //! out) — which a quasi-static, inelastic law cannot have; the engagements per cycle are
    //! their own row in `compare`.
    let law = Robot::load("mechanism", &["ratchet.kind=compliant".into()]).unwrap();
    let reduced = law
        .metrics(&law.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
        .unwrap();
    let fixed = law
        .with_overrides(&["simulation.rigid_step_us=10".into()])
        .unwrap();
    let rigid = fixed
        .metrics(&fixed.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
        .unwrap();
    let contact = mechanism_contact();
    for (name, m) in [
        ("reduced", &reduced),
        ("rigid", &rigid),
        ("contact", contact),
    ] {
        println!(
            "{name}: f_wing {:.4}, θ {:.3}/{:.3}, engaged {:.4}, ledger {:.1e}",
            m.f_wing_rev_s,
            m.theta_coil_max_deg,
            m.theta_coil_min_deg,
            m.engaged_fraction,
            m.ledger.residual_relative
        );
    }
    let rel = |a: &Metrics, b: &Metrics| (a.f_wing_rev_s - b.f_wing_rev_s).abs() / b.f_wing_rev_s;
    assert!(rel(&rigid, &reduced) < 2e-3, "rigid vs reduced f_wing");
    assert!((rigid.theta_coil_max_deg - reduced.theta_coil_max_deg).abs() < 0.1);
    assert!((rigid.theta_coil_min_deg - reduced.theta_coil_min_deg).abs() < 0.1);
    assert!((rigid.engaged_fraction - reduced.engaged_fraction).abs() < 0.01);
    for m in [&reduced, &rigid] {
        assert!(rel(m, contact) < 0.02, "f_wing against the contacts");
        assert!((m.theta_coil_max_deg - contact.theta_coil_max_deg).abs() < 1.5);
        assert!((m.engaged_fraction - contact.engaged_fraction).abs() < 0.10);
        assert!(m.ledger.residual_relative.abs() < 1e-3, "{:?}", m.ledger);
    }
}

#[test]
fn the_reduced_model_carries_table_iii_s_shaft_as_the_rigid_one_does() {
    //! With the shaft's own 7 mg (`rigid.shaft_inertia_mg_mm2 = -1`) and the ideal clutch, the
    //! reduced model (the shaft a third body) and the rigid model at a 5 µs step agree to
    //! 0.2 % in f_wing (measured 0.14 %; the rigid model's error is first order in its step,
    //! 10 µs gives twice it), as they do for the massless shaft.
    let r = Robot::load(
        "calibrated",
        &[
            "rigid.shaft_inertia_mg_mm2=-1".into(),
            "simulation.rigid_step_us=5".into(),
            "simulation.duration_s=1.5".into(),
        ],
    )
    .unwrap();
    let reduced = r
        .metrics(&r.simulate(ModelKind::Reduced, &mut |_| {}).unwrap())
        .unwrap();
    let rigid = r
        .metrics(&r.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
        .unwrap();
    println!(
        "Table III shaft: reduced {:.4}, rigid {:.4} rev/s",
        reduced.f_wing_rev_s, rigid.f_wing_rev_s
    );
    let rel = (rigid.f_wing_rev_s - reduced.f_wing_rev_s).abs() / reduced.f_wing_rev_s;
    assert!(rel < 2e-3, "{rel}");
    assert!((rigid.engaged_fraction - reduced.engaged_fraction).abs() < 0.01);
}

#[test]
fn tips_leading_their_roots_run_and_say_why_they_cannot_lock() {
    //! The design the README explains as the one that fails — tips ahead of their roots
    //! (`ratchet.beam_lean_deg = 55`) — runs with the contact ratchet instead of being refused,
    //! and its warnings say what fails: the geometry never locks (the compliant law's analysis),
    //! the tips slip over the steep faces (tunnelling), and the wings are dragged backwards.
    let r = Robot::load(
        "mechanism",
        &[
            "ratchet.beam_lean_deg=55".into(),
            "simulation.duration_s=0.15".into(),
        ],
    )
    .unwrap();
    let m = r
        .metrics(&r.simulate(ModelKind::Rigid, &mut |_| {}).unwrap())
        .unwrap();
    let all = m.warnings.join("\n");
    println!("f_wing {:.2} rev/s\n{all}", m.f_wing_rev_s);
    assert!(all.contains("never lock"), "{all}");
    assert!(all.contains("the design lets go"), "{all}");
    assert!(m.contact.tunnelling_events.unwrap_or(0) > 100);
    // The tips ride over the crests (slips), not through the teeth (tunnelling), every beam.
    let e = &m.contact.events;
    assert!(e.slip > e.tunnel, "{e:?}");
    assert_eq!(e.beams_slipped.as_ref().map(Vec::len), Some(10), "{e:?}");
    assert!(m.f_wing_rev_s < 0.0 && all.contains("backwards"), "{all}");
}
