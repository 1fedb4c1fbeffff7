//! A run's metrics with every warning the robot's numbers call for: the contact ratchet's guards,
//! the compliant law that never locks, wings that do not spin up (from the coil's resonances),
//! springs past their limits and wings turning backwards.

use super::{Robot, SimError};
use crate::laws::Laws;
use crate::trace::{Metrics, ModelKind, Trace};

impl Robot {
    /// The contact ratchet's guards (tunnelling, overlap: DESIGN §7's silent failures made
    /// loud) and the warm start's reach into the steady window, as WARNING lines.
    fn contact_warnings(&self, m: &mut Metrics) {
        let c = &self.file.contact;
        let fmt = crate::params::fmt_value;
        if let Some(n) = m.contact.tunnelling_events {
            if n > u64::from(c.max_tunnelling_events) {
                let e = &m.contact.events;
                let (slip, tunnel) = (e.slip.unwrap_or(0), e.tunnel.unwrap_or(n));
                let beams = match (&e.beams_slipped, e.first_slip_s) {
                    (Some(list), Some(first)) => {
                        let list: Vec<String> = list.iter().map(u32::to_string).collect();
                        format!(
                            ", the first at {first:.4} s, by beam{} {}",
                            if list.len() == 1 { "" } else { "s" },
                            list.join(", ")
                        )
                    }
                    _ => String::new(),
                };
                let why = if tunnel > slip {
                    "most went through the tooth, the tip sunk past contact.max_overlap_mm on the \
                     way: the solver, not the design; try a smaller contact.step_us, more \
                     contact.substeps or a stiffer contact.contact_frequency_per_ms (DESIGN §7)"
                } else {
                    "most rode over the crest within the overlap guard: the design lets go, not \
                     the solver (tips leading their roots, ratchet.beam_lean_deg ≥ 0; a steep face \
                     too far from radial or too slippery, contact.friction_steep; a beam too soft \
                     for the load)"
                };
                m.warnings.push(format!(
                    "the contact ratchet slipped: {n} times a tip went back over the steep face it \
                     locks on ({slip} slips, {tunnel} tunnelling{beams}; events.csv lists each), \
                     more than contact.max_tunnelling_events = {}: {why}",
                    c.max_tunnelling_events
                ));
            }
        }
        if let Some(o) = m.contact.max_overlap_mm {
            if o > c.max_overlap_mm {
                m.warnings.push(format!(
                    "a beam tip sank {} mm into a tooth, more than contact.max_overlap_mm = {} mm: \
                     the contacts are too soft for the load (raise \
                     contact.contact_frequency_per_ms) or the step too coarse (lower \
                     contact.step_us)",
                    crate::params::fmt_sig(o),
                    fmt(c.max_overlap_mm)
                ));
            }
        }
        if c.start_s > 0.0 && m.window_start_s < c.start_s - 1e-9 {
            let w = format!(
                "the steady window ({:.3}–{:.3} s) starts before the contact ratchet takes over at \
                 contact.start_s = {} s: its first {:.3} s are the ideal clutch's warm start, and \
                 the contact metrics cover only the rest; for the contact ratchet's own steady \
                 state run it from rest or start it earlier",
                m.window_start_s,
                m.window_end_s,
                fmt(c.start_s),
                c.start_s - m.window_start_s
            );
            // About the metrics' window, not the run: what a picture of it leaves out.
            m.window_warnings.push(w.clone());
            m.warnings.push(w);
        }
    }

    /// Why wings at rest do not spin, from the model's numbers: where the drive sits between the
    /// coil's resonance alone and with the steel spring engaged (the load the ratchet adds each
    /// cycle), against where the calibrated robot's sits, and the titanium stiffness that would
    /// put it there.
    fn no_spin_warning(&self, m: &Metrics) -> String {
        let l = &self.laws;
        let k_con = l.steel_spring.stiffness;
        let k = l.titanium_spring.stiffness;
        let drive = m.drive_coil_frequency_hz;
        let (alone, loaded) = (resonance_hz(l, k), resonance_hz(l, k + k_con));
        let share = |k: f64| drive_share(l, drive, k);
        let here = share(k);
        let (place, fix) = if here < 0.0 {
            (
                "below even the coil's resonance alone",
                "lower titanium_spring.stiffness or raise drive.frequency_hz (2·f_coil)",
            )
        } else if here > 1.0 {
            (
                "above even its loaded resonance",
                "raise titanium_spring.stiffness or lower drive.frequency_hz (2·f_coil)",
            )
        } else if here < 0.5 {
            (
                "just above the coil's resonance alone",
                "lower titanium_spring.stiffness or raise drive.frequency_hz (2·f_coil)",
            )
        } else {
            (
                "just below its loaded resonance",
                "raise titanium_spring.stiffness or lower drive.frequency_hz (2·f_coil)",
            )
        };
        // The calibrated robot's drive share, and the k_coil that gives this robot the same.
        let suggestion =
            crate::params::RobotFile::from_toml("calibrated", crate::params::CALIBRATED_TOML, &[])
                .ok()
                .and_then(|f| {
                    let c = Self::from_file("calibrated", f).ok()?;
                    let cl = &c.laws;
                    let chz = |k: f64| resonance_hz(cl, k);
                    let ck = cl.titanium_spring.stiffness;
                    let cd = 0.5 * c.file.drive.frequency_hz;
                    let target = drive_share(cl, cd, ck);
                    // share(k) falls as k rises: bisect for share(k) = target.
                    let (mut lo, mut hi) = (1e-3 * k, 1e3 * k);
                    for _ in 0..200 {
                        let mid = (lo * hi).sqrt();
                        if share(mid) > target {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    Some(format!(
                "; the calibrated robot's drive sits {:.0} % of the way from its alone to its \
                 loaded resonance ({:.1} → {:.1} Hz, driven at {:.1} Hz): here that takes \
                 titanium_spring.stiffness ≈ {:.0} µN·m/rad",
                100.0 * target,
                chz(ck),
                chz(ck + cl.steel_spring.stiffness),
                cd,
                hi
            ))
                })
                .unwrap_or_default();
        format!(
            "the wings do not spin up (f_wing {:.3} rev/s): the drive pushes the coil at {:.2} Hz, \
             {place} — {:.2} Hz alone and {:.2} Hz with the steel spring engaged — and an \
             open-loop square wave cannot pump a swing there (README \"Calibration\"); \
             {fix}{suggestion}",
            m.f_wing_rev_s,
            drive,
            alone,
            loaded,
        )
    }

    /// Warns of what the robot file says the parts cannot take or the mechanism must not do:
    /// either torsion spring twisted past its rotation limit (Tables I and II), the wings
    /// turning backwards (§II: they only ever turn anticlockwise).
    fn spring_and_sense_warnings(&self, m: &mut Metrics) {
        let f = &self.file;
        let steel = f.steel_spring.max_rotation_deg;
        if m.theta_con_max_deg > steel {
            m.warnings.push(format!(
                "the steel spring twists to θ_con = {:.1}°, past its {}° limit before failure \
                 (steel_spring.max_rotation_deg, Table II): the real spring would break; lower the \
                 drive or stiffen steel_spring.stiffness",
                m.theta_con_max_deg,
                crate::params::fmt_value(steel)
            ));
        }
        let ti = f.titanium_spring.max_rotation_deg;
        let swing = m.theta_coil_abs_max_deg;
        if swing > ti {
            m.warnings.push(format!(
                "the titanium spring twists to |θ_coil| max = {swing:.2}° (theta_coil_abs_max_deg), past \
                 its {}° limit before \
                 failure (titanium_spring.max_rotation_deg, Table I)",
                crate::params::fmt_value(ti)
            ));
        }
        if m.f_wing_rev_s < -0.01 {
            m.warnings.push(format!(
                "the wings turn backwards (f_wing {:.3} rev/s): the ratchet drives them clockwise \
                 seen from below, against the sense it is built for (§II); a slipping or \
                 wrong-way ratchet (ratchet.beam_lean_deg, the ring's faces) does this",
                m.f_wing_rev_s
            ));
        }
    }

    /// The warnings about a run of this robot that a command showing it (render, snapshots,
    /// video, export) prints before its files: [`Robot::metrics`]' warnings less those that
    /// judge only the metrics' window ([`Metrics::run_warnings`]). A run whose metrics cannot be
    /// computed (too few samples, a non-finite value) says so as its one warning.
    #[must_use]
    pub fn run_warnings(&self, trace: &Trace) -> Vec<String> {
        if trace.samples.len() < 2 {
            return Vec::new();
        }
        match self.metrics(trace) {
            Ok(m) => m.run_warnings(),
            Err(e) => vec![format!("the run's metrics cannot be computed: {e}")],
        }
    }

    /// Whether a picture of `trace` at the instants `times_ms` draws a beam's tip inside a
    /// tooth deeper than `contact.max_overlap_mm`: with the contact ratchet its simulated pose
    /// (soft contacts overlap a little, the guard's depth), otherwise the pose the renderer gives
    /// it (the least bend that clears the teeth, [`crate::geometry::PartGeometry::clear_deflection`],
    /// at rest where none does). The WARNING names the deepest, its beam and instant.
    #[must_use]
    pub fn drawn_tips_warning(&self, trace: &Trace, times_ms: &[f64]) -> Option<String> {
        let g = &self.geometry;
        let guard = self.file.contact.max_overlap_mm;
        let mut worst: Option<(f64, u32, f64)> = None;
        let mut frames = 0;
        for &t in times_ms {
            let s = trace.at(t);
            let phi = s.theta_coil - s.theta_shaft;
            let beams = trace.beams_at(t);
            let mut inside = false;
            for i in 0..g.beams.count {
                let d = match beams.as_ref().and_then(|b| b.get(i as usize)) {
                    Some(b) => f64::from(b.deflection),
                    None => g.clear_deflection(i, phi).unwrap_or(0.0),
                };
                let depth = -g.tip_clearance(i, d, phi);
                if depth > guard {
                    inside = true;
                    if worst.is_none_or(|w| depth > w.0) {
                        worst = Some((depth, i, t));
                    }
                }
            }
            frames += usize::from(inside);
        }
        let (depth, beam, t) = worst?;
        Some(format!(
            "beam {beam}'s tip is drawn {} mm inside a tooth at t = {:.4} s (in {frames} of {} \
             pictures), deeper than contact.max_overlap_mm = {} mm: {}",
            crate::params::fmt_sig(depth),
            t / 1000.0,
            times_ms.len(),
            crate::params::fmt_value(guard),
            if trace.contact.is_some() {
                "the contact ratchet's own pose (its tip sank or tunnelled: see the run's \
                 warnings and events.csv)"
            } else {
                "no bend of the beam clears the ring's teeth at that ring–shaft angle (a tip too \
                 big for the teeth, a beam too short or leaning into them): the picture cannot \
                 pose it clear"
            }
        ))
    }

    /// Computes the steady-state metrics of a trace of this robot (window and coil stop from the
    /// robot file), with the warnings that need the robot's laws to explain (wings that do not
    /// spin: where the coil resonates against where the drive pushes it; a ratchet kind the
    /// reduced model does not have). A metric that comes out NaN or infinite is an error.
    pub fn metrics(&self, trace: &Trace) -> Result<Metrics, SimError> {
        let mut m = trace.metrics(
            self.file.simulation.steady_cycles,
            self.file.structure.max_coil_angle_deg,
        );
        if let Some(field) = m.first_non_finite() {
            return Err(SimError::NonFinite {
                what: format!("the metric `{field}`"),
                at: String::new(),
                likely: self.suspects(),
            });
        }
        if trace.model == ModelKind::Reduced
            && self.file.ratchet.kind == crate::params::RatchetKind::Toothed
        {
            m.warnings.push(
                "ratchet.kind = toothed applies to the rigid model only: the reduced model uses \
                 the ideal clutch of Eq. (13) for it (the compliant law, ratchet.kind = \
                 \"compliant\", is the toothed mechanism both models share)"
                    .to_string(),
            );
        }
        if trace.contact.is_some() {
            self.contact_warnings(&mut m);
        }
        // The law is the geometry's own analysis: a contact run of the same beams and teeth
        // cannot lock where the law finds no wedge either.
        if let Some(law) = &self.pawl {
            if law.next_lock(0.0).is_none() {
                m.warnings.push(format!(
                    "the ratchet's beams and teeth never lock: at no ring–shaft angle is a tip \
                     wedged on a steep face (the compliant-pawl law's analysis of the drawn \
                     profile; ratchet.beam_lean_deg = {}: tips leading their roots are pulled off \
                     the face; or faces too far from radial for contact.friction_steep = {}), so \
                     the ring drives the shaft only through the tips' friction drag; lean the beams \
                     back (the shipped −70°) for a one-way ratchet",
                    crate::params::fmt_value(self.file.ratchet.beam_lean_deg),
                    crate::params::fmt_value(self.file.contact.friction_steep)
                ));
            }
        }
        // Wings still at rest mean "they do not spin up" only after the whole steady window, or
        // when the coil, over at least 10 cycles, does not follow the drive (the cause this
        // explains); a shorter run has its own warning (simulate longer).
        let long_enough = m.window_cycles >= self.file.simulation.steady_cycles
            || (!m.phase_locked && m.window_cycles >= 10);
        // A contact ratchet that slips explains still wings better (its own warning says so).
        let slipped = m
            .contact
            .tunnelling_events
            .is_some_and(|n| n > u64::from(self.file.contact.max_tunnelling_events));
        if !m.spun_up && long_enough && !slipped {
            let why = match &m.flight {
                Some(f) => self.recoil_warning(&m, f),
                None => self.no_spin_warning(&m),
            };
            m.warnings.insert(0, why);
        }
        if let Some(f) = &m.flight {
            if m.spun_up && f.liftoff_s.is_none() {
                m.warnings.push(format!(
                    "the free robot never leaves the table: its lift peaks at {:.3} of its weight \
                     ({:+.1} mg short of lifting it; ground effect included, \
                     flight.ground_effect); raise drive.voltage_v or lighten the robot \
                     (structure.total_mass_mg, flywheel.assembly_mass_mg)",
                    f.max_lift_to_weight, f.max_margin_mg
                ));
            }
        }
        self.spring_and_sense_warnings(&mut m);
        for w in m.warnings.iter_mut().chain(&mut m.window_warnings) {
            *w = crate::units::tidy_negative_zeros(w);
        }
        Ok(m)
    }
}

/// The coil rotor's resonance on a spring of stiffness `k` (µN·m/rad) with the laws' I_coil, Hz.
impl Robot {
    /// Why a free robot's wings stay still: the base turns with the coil's reaction, and the
    /// coil's resonance moves to that of two bodies on the titanium spring.
    fn recoil_warning(&self, m: &Metrics, f: &crate::trace::FlightMetrics) -> String {
        let l = &self.laws;
        let base = crate::rigid::bodies::yaw_inertia(&crate::rigid::bodies::free_base(
            &self.file,
            &self.geometry,
        ));
        let k = l.titanium_spring.stiffness;
        let clamped = resonance_hz(l, k);
        let free = clamped * (1.0 + l.i_coil / base).sqrt();
        let at_stop = k * self.file.structure.max_coil_angle_deg.to_radians();
        format!(
            "the wings do not spin up (f_wing {:.3} rev/s) because the free base turns with the \
             coil's reaction (its yaw rate reached {:.3} rev/s): the titanium spring and the \
             Lorentz torque push the base as hard as the coil ({} µN·m at the stop angle), and \
             the table's friction (flight.table_friction) holds it only while the coil barely \
             moves, so the coil swings against a base of yaw inertia {} mg·mm² \
             (flight.base_yaw_inertia_mg_mm2) beside its own {} mg·mm², and its resonance moves \
             from {:.2} Hz (clamped) towards {:.2} Hz, away from the drive's {:.2} Hz; give the \
             base a yaw inertia far above the coil's, or balance the coil's reaction (a drive \
             tuned to the free base does not start either: the table holds the base while the \
             swing is small)",
            m.f_wing_rev_s,
            f.max_abs_yaw_rate_rev_s,
            crate::params::fmt_sig(at_stop),
            crate::params::fmt_sig(base),
            crate::params::fmt_sig(l.i_coil),
            clamped,
            free,
            m.drive_coil_frequency_hz,
        )
    }
}

fn resonance_hz(l: &Laws, k: f64) -> f64 {
    1000.0 / crate::laws::TorsionSpring { stiffness: k }.period(l.i_coil)
}

/// Where a coil drive of `drive_hz` sits between the rotor's resonance on the titanium spring
/// `k` alone (0) and with the steel spring engaged beside it (1).
fn drive_share(l: &Laws, drive_hz: f64, k: f64) -> f64 {
    let alone = resonance_hz(l, k);
    (drive_hz - alone) / (resonance_hz(l, k + l.steel_spring.stiffness) - alone)
}
