//! What §V's untethered robot needs (`spinwing flight`): the robot let go, its lift margin and
//! liftoff against the drive voltage, and §V's lighter wing with the payload it frees.
//!
//! Three robots, each a change to the caller's robot file (the calibrated robot by default),
//! with the numbers of `assets/flight-study.toml`:
//! - **as built** (Table III's masses),
//! - **lighter wing**: §V's wing 30 mg lighter at the same rotational inertia (the wing assembly
//!   and the robot's total both 30 mg less; the flywheel's inertia unchanged),
//! - **untethered**: the lighter robot carrying §V's 20 mg electronics unit and 8 mg solar cell
//!   (on the frame, at the axis).
//!
//! At each drive voltage every robot runs twice from rest: clamped with the reduced model (the
//! lift a balance reads, §III, against the robot's weight: the margin) and free with the rigid
//! model (`flight.mode = "free"`, ground effect on), its base held in yaw — as built the base
//! recoils with the coil and the wings do not start, which one more run, the robot let go exactly
//! as built at the file's voltage, shows. The margin is exact arithmetic on the clamped lift, so
//! the lighter robots' margins differ from the as-built one's by their mass changes alone (the
//! flywheel is the same); their liftoffs differ also by the body's lighter climb.
//!
//! Long file: the study's cases, its runs, its budget arithmetic and its two reports (CSV and
//! Markdown) read as one piece; the report's sentences quote the cases' fields by name.

use crate::robot::{Robot, SimError};
use crate::trace::{FlightSample, Metrics, ModelKind};
use rayon::prelude::*;
use serde::Deserialize;

/// The study's cases as written (`assets/flight-study.toml`, embedded).
pub const STUDY_TOML: &str = include_str!("../../assets/flight-study.toml");

/// `assets/flight-study.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// §V's lighter wing.
    pub lighter_wing: LighterWing,
    /// §V's payload.
    pub payload: Payload,
    /// How the free runs hold the base.
    pub held: Held,
    /// The clamped runs.
    pub clamped: Clamped,
}

/// `[clamped]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clamped {
    /// The clamped runs' least duration, s.
    pub min_duration_s: f64,
}

/// `[lighter_wing]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LighterWing {
    /// Mass taken off the wings at the same inertia, mg (§V: 30).
    pub mass_saved_mg: f64,
}

/// `[payload]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// The on-board electronics unit, mg (§V: ≤ 20).
    pub electronics_mg: f64,
    /// The photovoltaic cell, mg (§V: 8).
    pub solar_cell_mg: f64,
}

/// `[held]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Held {
    /// The held base's yaw inertia, mg·mm² (`flight.base_yaw_inertia_mg_mm2`).
    pub base_yaw_inertia_mg_mm2: f64,
    /// The free runs' arena, mm (`flight.arena_height_mm`).
    pub arena_height_mm: f64,
}

impl StudyFile {
    /// The embedded cases; why not when the file does not parse or holds a value out of range.
    pub fn embedded() -> Result<Self, String> {
        let f: Self = toml::from_str(STUDY_TOML)
            .map_err(|e| format!("assets/flight-study.toml: {}", e.message()))?;
        for (key, v) in [
            ("lighter_wing.mass_saved_mg", f.lighter_wing.mass_saved_mg),
            ("payload.electronics_mg", f.payload.electronics_mg),
            ("payload.solar_cell_mg", f.payload.solar_cell_mg),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "assets/flight-study.toml: {key} must be ≥ 0, not {v}"
                ));
            }
        }
        for (key, v) in [
            (
                "held.base_yaw_inertia_mg_mm2",
                f.held.base_yaw_inertia_mg_mm2,
            ),
            ("held.arena_height_mm", f.held.arena_height_mm),
            ("clamped.min_duration_s", f.clamped.min_duration_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "assets/flight-study.toml: {key} must be > 0, not {v}"
                ));
            }
        }
        Ok(f)
    }

    /// The payload, mg.
    #[must_use]
    pub fn payload_mg(&self) -> f64 {
        self.payload.electronics_mg + self.payload.solar_cell_mg
    }
}

/// One of the study's robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Short name (a table row, a CSV cell).
    pub name: &'static str,
    /// What it is.
    pub label: String,
    /// Overrides on the base robot (its masses).
    pub overrides: Vec<String>,
    /// Whether its free runs hold the base in yaw.
    pub held: bool,
}

/// The study's robots on `base`: as built and held, §V's lighter wing, the lighter robot with
/// §V's payload, and the robot let go exactly as built (its base free in yaw).
#[must_use]
pub fn variants(base: &Robot, s: &StudyFile) -> Vec<Variant> {
    let f = &base.file;
    let saved = s.lighter_wing.mass_saved_mg;
    let per_wing = saved / f64::from(f.aero.wing_count.max(1));
    let v = crate::params::fmt_value;
    let lighter = |extra: f64| {
        vec![
            format!(
                "flywheel.assembly_mass_mg={}",
                v(f.flywheel.assembly_mass_mg - saved)
            ),
            format!(
                "flywheel.wing_mass_mg={}",
                v(f.flywheel.wing_mass_mg - per_wing)
            ),
            format!(
                "structure.total_mass_mg={}",
                v(f.structure.total_mass_mg - saved + extra)
            ),
        ]
    };
    vec![
        Variant {
            name: "as-built",
            label: format!(
                "as built ({} mg), base held in yaw",
                v(f.structure.total_mass_mg)
            ),
            overrides: Vec::new(),
            held: true,
        },
        Variant {
            name: "lighter-wing",
            label: format!(
                "§V's wing −{} mg at the same inertia ({} mg)",
                v(saved),
                v(f.structure.total_mass_mg - saved)
            ),
            overrides: lighter(0.0),
            held: true,
        },
        Variant {
            name: "untethered",
            label: format!(
                "lighter wing + §V's {} mg electronics and {} mg solar cell ({} mg)",
                v(s.payload.electronics_mg),
                v(s.payload.solar_cell_mg),
                v(f.structure.total_mass_mg - saved + s.payload_mg())
            ),
            overrides: lighter(s.payload_mg()),
            held: true,
        },
        Variant {
            name: "let-go",
            label: format!(
                "as built, let go: the base free in yaw ({} mg)",
                v(f.structure.total_mass_mg)
            ),
            overrides: Vec::new(),
            held: false,
        },
    ]
}

/// Why a variant does not fit `base` (its mass changes put a key out of range), naming the
/// study's file; checked before any run.
pub fn check_variants(base: &Robot, variants: &[Variant]) -> Result<(), String> {
    for v in variants {
        if let Err(e) = base.with_overrides(&v.overrides) {
            return Err(format!(
                "the flight study's robot \"{}\" ({}, from assets/flight-study.toml) does not \
                 fit this robot: {e}",
                v.name, v.label
            ));
        }
    }
    Ok(())
}

/// A robot at a voltage.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The robot.
    pub variant: Variant,
    /// Drive voltage, V.
    pub voltage_v: f64,
}

/// Every held robot at every voltage, and the robot let go at the base file's voltage.
#[must_use]
pub fn points(variants: &[Variant], voltages: &[f64], base_voltage_v: f64) -> Vec<Point> {
    let mut out = Vec::new();
    for v in variants {
        let volts: &[f64] = if v.held {
            voltages
        } else {
            std::slice::from_ref(&base_voltage_v)
        };
        out.extend(volts.iter().map(|&voltage_v| Point {
            variant: v.clone(),
            voltage_v,
        }));
    }
    out
}

/// A free run: its metrics (its `flight` block set) and its flight samples.
#[derive(Debug, Clone)]
pub struct FreeRun {
    /// The run's metrics.
    pub metrics: Metrics,
    /// flight.csv's rows.
    pub samples: Vec<FlightSample>,
}

/// A point and what its two runs gave.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The point.
    pub point: Point,
    /// The robot's weight, mg (`structure.total_mass_mg`).
    pub weight_mg: f64,
    /// Clamped, the reduced model: the lift a balance reads.
    pub clamped: Result<Metrics, String>,
    /// Free on the table, the rigid model.
    pub free: Result<FreeRun, String>,
}

impl Outcome {
    /// Clamped lift − weight, mg.
    #[must_use]
    pub fn margin_mg(&self) -> Option<f64> {
        self.clamped
            .as_ref()
            .ok()
            .map(|m| m.lift_mg - self.weight_mg)
    }

    /// Clamped lift / weight.
    #[must_use]
    pub fn lift_to_weight(&self) -> Option<f64> {
        self.clamped
            .as_ref()
            .ok()
            .map(|m| m.lift_mg / self.weight_mg)
    }

    /// The free run's flight metrics.
    #[must_use]
    pub fn flight(&self) -> Option<&crate::trace::FlightMetrics> {
        self.free
            .as_ref()
            .ok()
            .and_then(|r| r.metrics.flight.as_ref())
    }
}

/// The overrides of a point's two runs on `base`: (clamped, free).
fn point_overrides(p: &Point, s: &StudyFile, duration_s: f64) -> (Vec<String>, Vec<String>) {
    let v = crate::params::fmt_value;
    let mut clamped = p.variant.overrides.clone();
    clamped.push(format!("drive.voltage_v={}", v(p.voltage_v)));
    clamped.push("flight.mode=clamped".into());
    clamped.push(format!(
        "simulation.duration_s={}",
        v(duration_s.max(s.clamped.min_duration_s))
    ));
    let mut free = p.variant.overrides.clone();
    free.push(format!("drive.voltage_v={}", v(p.voltage_v)));
    free.push("flight.mode=free".into());
    free.push(format!(
        "flight.arena_height_mm={}",
        v(s.held.arena_height_mm)
    ));
    if p.variant.held {
        free.push(format!(
            "flight.base_yaw_inertia_mg_mm2={}",
            v(s.held.base_yaw_inertia_mg_mm2)
        ));
    }
    (clamped, free)
}

/// Runs every point on `base` in parallel (the free runs are the long ones), calling `tick`
/// after each point. Every robot is checked for both models first, so a bad override or a base
/// robot neither model can run fails before any work.
pub fn run(
    base: &Robot,
    points: &[Point],
    s: &StudyFile,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Outcome>, SimError> {
    let mut robots = Vec::with_capacity(points.len());
    for p in points {
        let (c, f) = point_overrides(p, s, base.file.simulation.duration_s);
        let clamped = base.with_overrides(&c)?;
        clamped.check(ModelKind::Reduced)?;
        let free = base.with_overrides(&f)?;
        free.check(ModelKind::Rigid)?;
        robots.push((clamped, free));
    }
    Ok(points
        .par_iter()
        .zip(robots.par_iter())
        .map(|(p, (clamped, free))| {
            let metrics = |r: &Robot, model| {
                r.simulate(model, &mut |_| {})
                    .and_then(|t| r.metrics(&t).map(|m| (m, t)))
                    .map_err(|e| e.to_string())
            };
            let c = metrics(clamped, ModelKind::Reduced).map(|(m, _)| m);
            let f = metrics(free, ModelKind::Rigid).map(|(metrics, t)| FreeRun {
                metrics,
                samples: t.flight.unwrap_or_default(),
            });
            tick();
            Outcome {
                point: p.clone(),
                weight_mg: clamped.file.structure.total_mass_mg,
                clamped: c,
                free: f,
            }
        })
        .collect())
}

/// What §V's lighter wing asks of the wings' mass: at the tip radius R the wings' mass m can
/// hold at most m·R² (all of it at the tips), so the flywheel's I_wing needs m ≥ I_wing/R².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingBudget {
    /// The wings' mass as built, mg (wing_count × flywheel.wing_mass_mg).
    pub wings_mg: f64,
    /// The wings' mass after §V's saving, mg.
    pub lighter_mg: f64,
    /// The flywheel's inertia, mg·mm².
    pub inertia_mg_mm2: f64,
    /// The most inertia the lighter wings can hold at R (all at the tips), mg·mm².
    pub lighter_max_inertia_mg_mm2: f64,
    /// The least wing mass that holds the inertia at R, mg.
    pub least_wings_mg: f64,
}

impl WingBudget {
    /// The budget of `robot`'s wings with `saved` mg taken off.
    #[must_use]
    pub fn of(robot: &Robot, saved: f64) -> Self {
        let f = &robot.file;
        let r = f.aero.wing_length_mm;
        let wings_mg = f.flywheel.wing_mass_mg * f64::from(f.aero.wing_count);
        let lighter_mg = wings_mg - saved;
        Self {
            wings_mg,
            lighter_mg,
            inertia_mg_mm2: robot.laws.i_wing,
            lighter_max_inertia_mg_mm2: lighter_mg * r * r,
            least_wings_mg: robot.laws.i_wing / (r * r),
        }
    }

    /// Whether the lighter wings can hold the inertia at all.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.lighter_max_inertia_mg_mm2 >= self.inertia_mg_mm2
    }
}

/// The least voltage at which `variant`'s clamped margin reaches zero, by linear interpolation
/// between the grid's points (None when no two neighbouring points bracket it).
#[must_use]
pub fn liftoff_voltage(outcomes: &[Outcome], variant: &str) -> Option<f64> {
    let mut pts: Vec<(f64, f64)> = outcomes
        .iter()
        .filter(|o| o.point.variant.name == variant)
        .filter_map(|o| o.margin_mg().map(|m| (o.point.voltage_v, m)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    if pts.first().is_some_and(|p| p.1 >= 0.0) {
        return None;
    }
    pts.windows(2).find_map(|w| {
        let ((v0, m0), (v1, m1)) = (w[0], w[1]);
        (m0 < 0.0 && m1 >= 0.0).then(|| v0 + (v1 - v0) * (-m0) / (m1 - m0))
    })
}

/// The CSV's columns.
pub const COLUMNS: [&str; 21] = [
    "robot",
    "held",
    "weight_mg",
    "voltage_v",
    "clamped_f_wing_rev_s",
    "clamped_theta_coil_max_deg",
    "clamped_stop_hits_per_s",
    "clamped_lift_mg",
    "margin_mg",
    "lift_to_weight",
    "p_net_mw",
    "lift_to_power_g_per_w",
    "liftoff_s",
    "max_lift_to_weight_free",
    "max_height_mm",
    "final_height_mm",
    "max_climb_m_per_s",
    "final_yaw_rate_rev_s",
    "free_f_wing_rev_s",
    "free_theta_coil_max_deg",
    "status",
];

/// One CSV row per outcome, in [`COLUMNS`]' order (empty cells where a run has no value).
#[must_use]
pub fn csv_rows(outcomes: &[Outcome]) -> Vec<Vec<String>> {
    let f = |x: f64| crate::params::fmt_value(x);
    let opt = |x: Option<f64>| x.map_or_else(String::new, f);
    outcomes
        .iter()
        .map(|o| {
            let p = &o.point;
            let c = o.clamped.as_ref().ok();
            let r = o.free.as_ref().ok();
            let fl = o.flight();
            let mut status = Vec::new();
            if let Err(e) = &o.clamped {
                status.push(format!("clamped: {e}"));
            }
            if let Err(e) = &o.free {
                status.push(format!("free: {e}"));
            }
            vec![
                p.variant.name.to_string(),
                p.variant.held.to_string(),
                f(o.weight_mg),
                f(p.voltage_v),
                opt(c.map(|m| m.f_wing_rev_s)),
                opt(c.map(|m| m.theta_coil_abs_max_deg)),
                opt(c.map(|m| m.stop_hits_per_s)),
                opt(c.map(|m| m.lift_mg)),
                opt(o.margin_mg()),
                opt(o.lift_to_weight()),
                opt(c.map(|m| m.p_net_mw)),
                opt(c.map(|m| m.lift_to_power_g_per_w)),
                opt(fl.and_then(|x| x.liftoff_s)),
                opt(fl.map(|x| x.max_lift_to_weight)),
                opt(fl.map(|x| x.max_height_mm)),
                opt(fl.map(|x| x.final_height_mm)),
                opt(fl.map(|x| x.max_climb_m_per_s)),
                opt(fl.map(|x| x.final_yaw_rate_rev_s)),
                opt(r.map(|x| x.metrics.f_wing_rev_s)),
                opt(r.map(|x| x.metrics.theta_coil_abs_max_deg)),
                if status.is_empty() {
                    "ok".into()
                } else {
                    status.join("; ")
                },
            ]
        })
        .collect()
}

/// flight.csv's text: the provenance line, [`COLUMNS`] and [`csv_rows`].
#[must_use]
pub fn csv_text(outcomes: &[Outcome], provenance: &str) -> String {
    let line = super::sweep::csv_line;
    let header: Vec<String> = COLUMNS.iter().map(|c| (*c).to_string()).collect();
    let mut s = format!("# {provenance}\n{}\n", line(&header));
    for row in csv_rows(outcomes) {
        s.push_str(&line(&row));
        s.push('\n');
    }
    s
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// The report (Markdown): the robot let go, the margins and liftoffs against the voltage, the
/// lighter wing's budget and the payload it frees.
#[must_use]
pub fn markdown(
    outcomes: &[Outcome],
    s: &StudyFile,
    budget: &WingBudget,
    base_voltage_v: f64,
    provenance: &str,
) -> String {
    use std::fmt::Write as _;
    let mut md = String::from("# Untethered: §V's robot let go\n\n");
    let _ = writeln!(
        md,
        "Base robot: {provenance}. Each robot at each voltage runs twice from rest: clamped \
         with the reduced model for at least {} s (the steady lift a balance reads, §III; \
         **margin** = lift − weight) and \
         free on the table with the rigid model (`flight.mode = \"free\"`, ground effect on), \
         its base held in yaw (`flight.base_yaw_inertia_mg_mm2 = {}`, chosen: it stands for \
         whatever takes up the coil's reaction). The free runs' f_wing is relative to the base.\n",
        crate::params::fmt_value(s.clamped.min_duration_s),
        crate::params::fmt_value(s.held.base_yaw_inertia_mg_mm2)
    );

    // The robot let go as built.
    if let Some(o) = outcomes.iter().find(|o| !o.point.variant.held) {
        let _ = writeln!(md, "## Let go as built ({:.2} V)\n", o.point.voltage_v);
        match &o.free {
            Ok(r) => {
                let fl = r.metrics.flight.as_ref();
                let _ = writeln!(
                    md,
                    "f_wing {:.2} rev/s relative to the base, coil swing {:.1}°, liftoff {}, \
                     body yaw {} rev/s at the end.",
                    r.metrics.f_wing_rev_s,
                    r.metrics.theta_coil_abs_max_deg,
                    fl.and_then(|f| f.liftoff_s)
                        .map_or("never".into(), |t| format!("at {t:.3} s")),
                    num(fl.map(|f| f.final_yaw_rate_rev_s), 2),
                );
                for w in r.metrics.warnings.iter().take(2) {
                    let _ = writeln!(md, "\n> {w}");
                }
                let _ = writeln!(md);
            }
            Err(e) => {
                let _ = writeln!(md, "The run failed: {e}\n");
            }
        }
    }

    let _ = writeln!(md, "## Lift margin and liftoff against the drive voltage\n");
    let _ = writeln!(
        md,
        "| robot | weight (mg) | V | f_wing (rev/s) | max \\|θ_coil\\| (°) | lift (mg) | margin (mg) | lift/weight | P_net (mW) | g/W | liftoff (s) | max height (mm) | max climb (m/s) | body yaw at end (rev/s) |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for o in outcomes.iter().filter(|o| o.point.variant.held) {
        let c = o.clamped.as_ref().ok();
        let fl = o.flight();
        let liftoff = match (&o.free, fl) {
            (Err(e), _) => format!("failed: {e}"),
            (Ok(_), Some(f)) => f.liftoff_s.map_or("never".into(), |t| format!("{t:.3}")),
            (Ok(_), None) => "—".into(),
        };
        let _ = writeln!(
            md,
            "| {} | {:.0} | {:.2} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            o.point.variant.name,
            o.weight_mg,
            o.point.voltage_v,
            num(c.map(|m| m.f_wing_rev_s), 2),
            num(c.map(|m| m.theta_coil_abs_max_deg), 1),
            num(c.map(|m| m.lift_mg), 1),
            num(o.margin_mg(), 1),
            num(o.lift_to_weight(), 3),
            num(c.map(|m| m.p_net_mw), 1),
            num(c.map(|m| m.lift_to_power_g_per_w), 2),
            liftoff,
            num(fl.map(|f| f.max_height_mm), 0),
            num(fl.map(|f| f.max_climb_m_per_s), 2),
            num(fl.map(|f| f.final_yaw_rate_rev_s), 2),
        );
        if let Err(e) = &o.clamped {
            let _ = writeln!(md, "\n(clamped run failed: {e})\n");
        }
    }
    let _ = writeln!(md);
    let hops: Vec<String> = outcomes
        .iter()
        .filter(|o| o.point.variant.held && o.margin_mg().is_some_and(|m| m < 0.0))
        .filter_map(|o| {
            let f = o.flight()?;
            f.liftoff_s.map(|_| {
                format!(
                    "{} at {:.2} V (up to {:.0} mm)",
                    o.point.variant.name, o.point.voltage_v, f.max_height_mm
                )
            })
        })
        .collect();
    if !hops.is_empty() {
        let _ = writeln!(
            md,
            "Leaving the table is not flying: near it the ground effect raises the lift by up to \
             4/3 (Cheeseman & Bennett, held below half a wing length; `flight.ground_effect`), \
             so a robot short of its weight in free air still rises into the cushion, on the \
             speed it gains there a little above it, and sinks back: {}.\n",
            hops.join(", ")
        );
    }
    for name in ["as-built", "lighter-wing", "untethered"] {
        let v = liftoff_voltage(outcomes, name);
        let first = outcomes
            .iter()
            .filter(|o| o.point.variant.name == name)
            .filter_map(|o| o.margin_mg().map(|m| (o.point.voltage_v, m)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let line = match (v, first) {
            (Some(v), _) => format!("the clamped lift first carries it at ≈ {v:.2} V"),
            (None, Some((v0, m))) if m >= 0.0 => {
                format!("its clamped lift carries it already at {v0:.2} V, the grid's lowest")
            }
            (None, Some(_)) => "no voltage of the grid lifts it".into(),
            (None, None) => "no run".into(),
        };
        let _ = writeln!(md, "- **{name}**: {line}.");
    }

    let _ = writeln!(md, "\n## §V's lighter wing and the payload it frees\n");
    let _ = writeln!(
        md,
        "§V takes {} mg off the wings' {:.0} mg at the same inertia ({:.0} mg·mm²). At the tips \
         (R = the wing length) {:.0} mg of wing holds at most {:.0} mg·mm²{}; the least wing mass \
         that holds the inertia at R is {:.1} mg, a saving of at most {:.1} mg. The study runs §V's \
         number as written (the flywheel's inertia unchanged).",
        crate::params::fmt_value(s.lighter_wing.mass_saved_mg),
        budget.wings_mg,
        budget.inertia_mg_mm2,
        budget.lighter_mg,
        budget.lighter_max_inertia_mg_mm2,
        if budget.feasible() {
            ""
        } else {
            " — less than the inertia asked: §V's saving cannot keep the inertia with the mass at \
             the tip radius, only with longer wings"
        },
        budget.least_wings_mg,
        budget.wings_mg - budget.least_wings_mg,
    );
    let at = |name: &str| {
        outcomes
            .iter()
            .filter(|o| o.point.variant.name == name)
            .min_by(|a, b| {
                (a.point.voltage_v - base_voltage_v)
                    .abs()
                    .total_cmp(&(b.point.voltage_v - base_voltage_v).abs())
            })
    };
    if let (Some(light), Some(unt)) = (at("lighter-wing"), at("untethered")) {
        if let (Some(m), Some(mu)) = (light.margin_mg(), unt.margin_mg()) {
            let _ = writeln!(
                md,
                "\nAt {:.2} V the lighter robot's lift exceeds its weight by {m:.1} mg: the payload \
                 it could carry. §V's electronics and solar cell weigh {} mg, leaving {mu:+.1} mg; \
                 the untethered robot {}.",
                light.point.voltage_v,
                crate::params::fmt_value(s.payload_mg()),
                match unt.flight().map(|f| f.liftoff_s) {
                    Some(Some(t)) => format!("lifts off at {t:.3} s (base held in yaw)"),
                    Some(None) => "does not lift off in the run".into(),
                    None => "did not run free".into(),
                }
            );
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_cases_parse_with_the_papers_numbers() {
        let s = StudyFile::embedded().unwrap();
        assert_eq!(s.lighter_wing.mass_saved_mg, 30.0);
        assert_eq!(s.payload_mg(), 28.0);
    }

    fn outcome(name: &'static str, v: f64, margin: f64) -> Outcome {
        // Any metrics will do but the lift: those of a trivial two-sample trace.
        let trace = crate::trace::Trace {
            model: ModelKind::Reduced,
            provenance: Default::default(),
            drive_frequency_hz: 500.0,
            samples: vec![
                crate::trace::Sample::default(),
                crate::trace::Sample {
                    t: 1.0,
                    ..crate::trace::Sample::default()
                },
            ],
            contact: None,
            flight: None,
        };
        let mut m = trace.metrics(1, 30.0);
        m.lift_mg = 100.0 + margin;
        Outcome {
            point: Point {
                variant: Variant {
                    name,
                    label: String::new(),
                    overrides: Vec::new(),
                    held: true,
                },
                voltage_v: v,
            },
            weight_mg: 100.0,
            clamped: Ok(m),
            free: Err("not run".into()),
        }
    }

    #[test]
    fn the_liftoff_voltage_interpolates_the_first_crossing() {
        let o = vec![
            outcome("a", 3.0, 10.0),
            outcome("a", 2.0, -10.0),
            outcome("a", 2.5, -2.0),
        ];
        // Between 2.5 V (−2 mg) and 3.0 V (+10 mg): 2.5 + 0.5·2/12.
        let v = liftoff_voltage(&o, "a").unwrap();
        assert!((v - (2.5 + 0.5 * 2.0 / 12.0)).abs() < 1e-12);
        assert_eq!(liftoff_voltage(&o, "b"), None);
        let all_up = vec![outcome("a", 2.0, 1.0), outcome("a", 3.0, 5.0)];
        assert_eq!(liftoff_voltage(&all_up, "a"), None);
    }
}
