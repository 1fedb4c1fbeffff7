//! The contact ratchet's own channels, beside a trace's samples: per beam and per sample, the
//! beam's deflection, the force on its tip and whether it touches; per sample, the beams carrying
//! load, the tunnelling counter, the deepest overlap and the friction work.

/// One beam at one instant (f32: these are many, and drawn or summarised, not integrated).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamSample {
    /// Deflection of the beam's link from rest, rad (about the spin axis).
    pub deflection: f32,
    /// Resultant contact force on the tip in the robot frame, x and y, mN.
    pub force: [f32; 2],
    /// Normal contact force, summed over the tip's contacts, mN.
    pub normal_force: f32,
    /// Torque of the contact forces on the tip about the spin axis, µN·m (> 0 drives the shaft).
    pub tip_torque: f32,
    /// Overlap of the tip ball with the teeth, mm.
    pub overlap: f32,
    /// The tip touched the ring (1) or not (0).
    pub contact: f32,
}

impl BeamSample {
    /// The resultant force's magnitude, mN.
    #[must_use]
    pub fn force_mn(&self) -> f64 {
        f64::from(self.force[0]).hypot(f64::from(self.force[1]))
    }

    /// The beam at fraction `u` from `a` to `b`: continuous values blended, the contact flag
    /// `a`'s.
    #[must_use]
    pub fn lerp(a: &Self, b: &Self, u: f64) -> Self {
        let l = |x: f32, y: f32| x + (y - x) * u as f32;
        Self {
            deflection: l(a.deflection, b.deflection),
            force: [l(a.force[0], b.force[0]), l(a.force[1], b.force[1])],
            normal_force: l(a.normal_force, b.normal_force),
            tip_torque: l(a.tip_torque, b.tip_torque),
            overlap: l(a.overlap, b.overlap),
            contact: a.contact,
        }
    }
}

/// The whole mechanism at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactSample {
    /// Beams whose tip torque exceeds `contact.load_threshold_unm`.
    pub loaded_beams: f64,
    /// Tunnelling events so far (a tip passing a steep face the locking way).
    pub tunnelling: f64,
    /// Deepest tip overlap of the last step, mm.
    pub max_overlap: f64,
    /// Cumulative friction work at the tips, µJ (part of `Sample::e_ratchet`).
    pub e_friction: f64,
}

/// The contact ratchet's channels of a trace: `beams` [`BeamSample`]s and one [`ContactSample`]
/// per trace sample, aligned with `Trace::samples`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ContactChannels {
    /// Beams per sample.
    pub beams: usize,
    /// Catch positions per turn of the geometry, lcm(beams, teeth).
    pub catch_positions_per_turn: u32,
    /// A beam's end face, thickness × height, mm²: the tip's contact area for a pressure estimate.
    pub tip_area_mm2: f64,
    /// Euler buckling load of a real beam, mN (the pseudo-rigid-body link cannot buckle).
    pub buckling_load_mn: f64,
    /// When the contact ratchet took over from the warm start, ms (0 when it ran from rest);
    /// before it the beams are at rest and carry nothing.
    pub start_ms: f64,
    /// Per sample, the beams in order: `beams` entries each.
    pub beam_samples: Vec<BeamSample>,
    /// Per sample.
    pub samples: Vec<ContactSample>,
    /// The ratchet's events, as the steps found them (events.csv).
    pub events: super::events::EventLog,
}

impl ContactChannels {
    /// Empty channels for `beams` beams, the contact ratchet starting at `start_ms`.
    #[must_use]
    pub fn new(beams: usize, start_ms: f64) -> Self {
        Self {
            beams,
            catch_positions_per_turn: 0,
            tip_area_mm2: 0.0,
            buckling_load_mn: 0.0,
            start_ms,
            beam_samples: Vec::new(),
            samples: Vec::new(),
            events: super::events::EventLog::default(),
        }
    }

    /// These channels from sample `i0` (at time `t`, ms) on.
    #[must_use]
    pub fn since(&self, i0: usize, t: f64) -> Self {
        let i0 = i0.min(self.samples.len());
        // The tunnelling counter counts from `t` (the crossings before it taken off), as the
        // events do.
        let before = self
            .events
            .events
            .iter()
            .take_while(|e| e.t_ms < t)
            .filter(|e| e.kind.is_crossing())
            .count() as f64;
        Self {
            beam_samples: self.beam_samples[(i0 * self.beams).min(self.beam_samples.len())..]
                .to_vec(),
            samples: self.samples[i0..]
                .iter()
                .map(|s| ContactSample {
                    tunnelling: (s.tunnelling - before).max(0.0),
                    ..*s
                })
                .collect(),
            start_ms: self.start_ms.max(t),
            events: self.events.since(t),
            ..*self
        }
    }

    /// Appends one sample.
    pub fn push(&mut self, beams: &[BeamSample], sample: ContactSample) {
        debug_assert_eq!(beams.len(), self.beams);
        self.beam_samples.extend_from_slice(beams);
        self.samples.push(sample);
    }

    /// The beams of sample `i`.
    #[must_use]
    pub fn beams_of(&self, i: usize) -> &[BeamSample] {
        &self.beam_samples[i * self.beams..(i + 1) * self.beams]
    }

    /// The beams between samples `i` and `i + 1` at fraction `u` (contact state from `i`).
    #[must_use]
    pub fn beams_between(&self, i: usize, u: f64) -> Vec<BeamSample> {
        let a = self.beams_of(i);
        match self.samples.get(i + 1) {
            Some(_) => {
                let b = self.beams_of(i + 1);
                a.iter()
                    .zip(b)
                    .map(|(x, y)| BeamSample::lerp(x, y, u))
                    .collect()
            }
            None => a.to_vec(),
        }
    }

    /// The CSV columns these channels add after [`super::COLUMNS`], in order: the mechanism's
    /// four, then three per beam.
    #[must_use]
    pub fn headers(&self) -> Vec<String> {
        let mut h: Vec<String> = Self::MECHANISM.map(String::from).to_vec();
        for i in 0..self.beams {
            h.extend(Self::PER_BEAM.map(|what| format!("beam{i}_{what}")));
        }
        h
    }

    /// The value of extra column `j` ([`Self::headers`]'s order) at sample `k`, in the CSV's
    /// unit (deflections in degrees).
    #[must_use]
    pub fn value(&self, k: usize, j: usize) -> f64 {
        let m = &self.samples[k];
        match j {
            0 => m.loaded_beams,
            1 => m.tunnelling,
            2 => m.max_overlap,
            3 => m.e_friction,
            _ => {
                let (beam, what) = ((j - 4) / 3, (j - 4) % 3);
                let b = &self.beams_of(k)[beam];
                match what {
                    0 => f64::from(b.deflection) * crate::units::DEG_PER_RAD,
                    1 => b.force_mn(),
                    _ => f64::from(b.contact),
                }
            }
        }
    }

    /// The mechanism's columns (then [`Self::PER_BEAM`] for each beam).
    const MECHANISM: [&'static str; 4] = [
        "loaded_beams",
        "tunnelling_events",
        "max_overlap_mm",
        "e_ratchet_friction_uj",
    ];

    /// Each beam's columns, after `beam{i}_`: its deflection, the resultant on its tip, and
    /// whether it touches.
    const PER_BEAM: [&'static str; 3] = ["deflection_deg", "force_mn", "contact"];

    /// The first non-finite value, if any: (sample index, what).
    #[must_use]
    pub fn first_non_finite(&self) -> Option<(usize, &'static str)> {
        for (i, s) in self.samples.iter().enumerate() {
            if !(s.loaded_beams.is_finite()
                && s.tunnelling.is_finite()
                && s.max_overlap.is_finite()
                && s.e_friction.is_finite())
            {
                return Some((i, "the contact channels"));
            }
            for b in self.beams_of(i) {
                let ok = [
                    b.deflection,
                    b.force[0],
                    b.force[1],
                    b.normal_force,
                    b.tip_torque,
                    b.overlap,
                ]
                .iter()
                .all(|x| x.is_finite());
                if !ok {
                    return Some((i, "a beam channel"));
                }
            }
        }
        None
    }
}

/// What the contact ratchet's channels say over a metrics window (every field `None` for a
/// trace without them, so every run has the same columns).
///
/// "While driving" means the samples in which some beam carries load. Setting-dependent (they
/// move with the contact softness and the step, see [`ContactMetrics::SETTING_DEPENDENT`]): the
/// peak forces and pressures, the load shares and the overlap; the mean forces, the transmitted
/// torque, f_wing and the ratchet loss converge (DESIGN §7).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ContactMetrics {
    /// Tip tunnelling events over the whole contact run (a tip passing a steep face the wrong
    /// way: the one-way mechanism failed).
    pub tunnelling_events: Option<u64>,
    /// Deepest tip overlap with the teeth over the whole contact run, mm.
    pub max_overlap_mm: Option<f64>,
    /// Mean over the beams of each one's mean resultant tip force while driving, mN.
    pub mean_tip_force_mn: Option<f64>,
    /// Largest resultant tip force in the window, any beam, mN.
    pub peak_tip_force_mn: Option<f64>,
    /// Each beam's mean resultant tip force while driving, mN.
    pub mean_tip_force_per_beam_mn: Option<Vec<f64>>,
    /// Each beam's peak resultant tip force in the window, mN.
    pub peak_tip_force_per_beam_mn: Option<Vec<f64>>,
    /// Mean contact pressure on a loaded tip while driving (its force over the beam's end face),
    /// MPa.
    pub mean_contact_pressure_mpa: Option<f64>,
    /// Peak contact pressure on a tip, MPa.
    pub peak_contact_pressure_mpa: Option<f64>,
    /// Euler buckling load of a real beam, mN: tip forces above it are beyond what a real
    /// 13 µm beam carries straight (the pseudo-rigid-body link cannot buckle).
    pub buckling_load_mn: Option<f64>,
    /// Mean number of beams carrying load while driving.
    pub loaded_beams_mean: Option<f64>,
    /// Largest share of the driving torque one beam carried (1/beams when all share equally).
    pub load_share_max: Option<f64>,
    /// Smallest share.
    pub load_share_min: Option<f64>,
    /// Catch positions per turn of the geometry, lcm(beams, teeth).
    pub catch_positions_per_turn: Option<u32>,
    /// Distinct catch positions seen in the window (ring–shaft angles at which a catch began,
    /// to the nearest catch position).
    pub catch_positions_seen: Option<u32>,
    /// Mean power the tips' friction dissipated (part of `p_ratchet_mw`), mW.
    pub friction_loss_mw: Option<f64>,
    /// The metrics that depend on the solver's settings (contact softness, step), by name.
    pub setting_dependent: Option<Vec<String>>,
    /// The ratchet's events (events.csv) counted: over the whole contact run, and per cycle in
    /// the window.
    pub events: super::events::EventSummary,
}

impl ContactMetrics {
    /// The fields that move with the solver's settings (the contact spike: peak force 15–100 mN,
    /// load share 0.18–0.62 across settings; mean force within 2 %).
    pub const SETTING_DEPENDENT: [&'static str; 6] = [
        "contact.peak_tip_force_mn",
        "contact.peak_tip_force_per_beam_mn",
        "contact.peak_contact_pressure_mpa",
        "contact.load_share_max",
        "contact.load_share_min",
        "contact.max_overlap_mm",
    ];

    /// The metrics of channels `c` over samples `i0..` of `samples` (the window), from where
    /// the contact ratchet took over if that is later.
    #[must_use]
    pub fn compute(c: &ContactChannels, samples: &[super::Sample], i0: usize) -> Self {
        let n = samples.len();
        if c.samples.len() != n || n == 0 || c.beams == 0 {
            return Self::default();
        }
        // Only what the contact ratchet ran: not its warm start.
        let i0 = i0
            .max(samples.partition_point(|s| s.t < c.start_ms))
            .min(n - 1);
        let beams = c.beams;
        let mut sum = vec![0.0; beams];
        let mut peak = vec![0.0_f64; beams];
        let mut torque = vec![0.0; beams];
        let (mut driving, mut loaded_sum) = (0usize, 0.0);
        let (mut pressure_sum, mut pressure_n) = (0.0, 0usize);
        // No area (channels built without a mechanism): no pressure.
        let area = if c.tip_area_mm2 > 0.0 {
            c.tip_area_mm2
        } else {
            f64::INFINITY
        };
        for k in i0..n {
            let bs = c.beams_of(k);
            for (j, b) in bs.iter().enumerate() {
                peak[j] = peak[j].max(b.force_mn());
            }
            if c.samples[k].loaded_beams > 0.0 {
                driving += 1;
                loaded_sum += c.samples[k].loaded_beams;
                for (j, b) in bs.iter().enumerate() {
                    sum[j] += b.force_mn();
                    torque[j] += f64::from(b.tip_torque).max(0.0);
                    if b.contact > 0.0 && b.force_mn() > 0.0 {
                        pressure_sum += b.force_mn() / area;
                        pressure_n += 1;
                    }
                }
            }
        }
        let tunnelling = c.samples[n - 1].tunnelling as u64;
        let max_overlap = c.samples.iter().map(|s| s.max_overlap).fold(0.0, f64::max);
        let per_beam: Vec<f64> = sum
            .iter()
            .map(|x| if driving > 0 { x / driving as f64 } else { 0.0 })
            .collect();
        let total_torque: f64 = torque.iter().sum();
        let shares: Vec<f64> = torque
            .iter()
            .map(|t| {
                if total_torque > 0.0 {
                    t / total_torque
                } else {
                    0.0
                }
            })
            .collect();
        // Catch positions: where (to the nearest catch position) each engagement began.
        let catches = c.catch_positions_per_turn.max(1);
        let pitch = std::f64::consts::TAU / f64::from(catches);
        let mut seen = std::collections::BTreeSet::new();
        for k in i0.max(1)..n {
            if samples[k].engaged > 0.0 && samples[k - 1].engaged == 0.0 {
                let phi = (samples[k].theta_coil - samples[k].theta_shaft)
                    .rem_euclid(std::f64::consts::TAU);
                seen.insert(((phi / pitch).round() as u32) % catches);
            }
        }
        let (t0, t1) = (samples[i0].t, samples[n - 1].t);
        let e_friction = c.samples[n - 1].e_friction - c.samples[i0].e_friction;
        let max_peak = peak.iter().copied().fold(0.0, f64::max);
        Self {
            tunnelling_events: Some(tunnelling),
            max_overlap_mm: Some(max_overlap),
            mean_tip_force_mn: Some(per_beam.iter().sum::<f64>() / beams as f64),
            peak_tip_force_mn: Some(max_peak),
            mean_tip_force_per_beam_mn: Some(per_beam),
            peak_tip_force_per_beam_mn: Some(peak),
            mean_contact_pressure_mpa: Some(if pressure_n > 0 {
                pressure_sum / pressure_n as f64 / 1000.0
            } else {
                0.0
            }),
            peak_contact_pressure_mpa: Some(max_peak / area / 1000.0),
            buckling_load_mn: Some(c.buckling_load_mn),
            loaded_beams_mean: Some(if driving > 0 {
                loaded_sum / driving as f64
            } else {
                0.0
            }),
            load_share_max: Some(shares.iter().copied().fold(0.0, f64::max)),
            load_share_min: Some(shares.iter().copied().fold(1.0, f64::min)),
            catch_positions_per_turn: Some(catches),
            catch_positions_seen: Some(seen.len() as u32),
            friction_loss_mw: Some(if t1 > t0 { e_friction / (t1 - t0) } else { 0.0 }),
            setting_dependent: Some(Self::SETTING_DEPENDENT.map(String::from).to_vec()),
            events: super::events::EventSummary::default(),
        }
    }
}
