//! The free body's channels (`flight.mode = "free"`, rigid model): one [`FlightSample`] per trace
//! sample, `flight.csv` beside `trace.csv`, and the flight's metrics in `metrics.json`.

use serde::Serialize;
use std::io::Write;

/// One sample of the free body, at a trace instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct FlightSample {
    /// Time, ms.
    pub t_ms: f64,
    /// Height of the base above the table, mm.
    pub height_mm: f64,
    /// Climb speed, m/s (up positive).
    pub climb_m_per_s: f64,
    /// The base's yaw angle, degrees (positive with the wings' spin).
    pub yaw_deg: f64,
    /// The base's yaw rate, rev/s.
    pub yaw_rate_rev_s: f64,
    /// The wings' speed relative to the air, rev/s.
    pub wing_air_rev_s: f64,
    /// Lift, mN.
    pub lift_mn: f64,
    /// The robot's weight, mN.
    pub weight_mn: f64,
    /// The ground effect's factor on the lift.
    pub ground_factor: f64,
    /// 1 while the base stands on the table.
    pub on_table: f64,
}

impl FlightSample {
    /// The sample a share `u` of the way from `a` to `b`, at time `t` ms: every channel
    /// linear, `on_table` from `a`.
    #[must_use]
    pub fn lerp(a: &Self, b: &Self, u: f64, t: f64) -> Self {
        let l = |x: f64, y: f64| x + (y - x) * u;
        Self {
            t_ms: t,
            height_mm: l(a.height_mm, b.height_mm),
            climb_m_per_s: l(a.climb_m_per_s, b.climb_m_per_s),
            yaw_deg: l(a.yaw_deg, b.yaw_deg),
            yaw_rate_rev_s: l(a.yaw_rate_rev_s, b.yaw_rate_rev_s),
            wing_air_rev_s: l(a.wing_air_rev_s, b.wing_air_rev_s),
            lift_mn: l(a.lift_mn, b.lift_mn),
            weight_mn: l(a.weight_mn, b.weight_mn),
            ground_factor: l(a.ground_factor, b.ground_factor),
            on_table: a.on_table,
        }
    }

    /// The values in [`FLIGHT_COLUMNS`]' order.
    #[must_use]
    pub fn values(&self) -> [f64; 10] {
        [
            self.t_ms,
            self.height_mm,
            self.climb_m_per_s,
            self.yaw_deg,
            self.yaw_rate_rev_s,
            self.wing_air_rev_s,
            self.lift_mn,
            self.weight_mn,
            self.ground_factor,
            self.on_table,
        ]
    }
}

/// The CSV header of [`FlightSample`]'s columns, in order.
pub const FLIGHT_COLUMNS: [&str; 10] = [
    "t_ms",
    "height_mm",
    "climb_m_per_s",
    "yaw_deg",
    "yaw_rate_rev_s",
    "wing_air_rev_s",
    "lift_mn",
    "weight_mn",
    "ground_factor",
    "on_table",
];

/// Writes `samples` as CSV (the provenance `comment` lines first).
pub fn write_flight_csv(
    comment: &str,
    samples: &[FlightSample],
    mut w: impl Write,
) -> std::io::Result<()> {
    w.write_all(comment.as_bytes())?;
    writeln!(w, "{}", FLIGHT_COLUMNS.join(","))?;
    for s in samples {
        let row: Vec<String> = s.values().iter().map(f64::to_string).collect();
        writeln!(w, "{}", row.join(","))?;
    }
    Ok(())
}

/// What a free run shows: liftoff, height, yaw and the lift's margin over the weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightMetrics {
    /// When the base first left the table, s; `None`: it never did.
    pub liftoff_s: Option<f64>,
    /// The largest lift − weight over the run, mN (negative: it never lifted the robot).
    pub max_margin_mn: f64,
    /// The same in mg.
    pub max_margin_mg: f64,
    /// The largest lift over the weight.
    pub max_lift_to_weight: f64,
    /// The highest the base rose, mm.
    pub max_height_mm: f64,
    /// The height at the end, mm.
    pub final_height_mm: f64,
    /// The fastest climb, m/s.
    pub max_climb_m_per_s: f64,
    /// The base's yaw rate at the end, rev/s.
    pub final_yaw_rate_rev_s: f64,
    /// The largest magnitude of the base's yaw rate, rev/s.
    pub max_abs_yaw_rate_rev_s: f64,
    /// The wings' speed in the air at the end, rev/s.
    pub final_wing_air_rev_s: f64,
}

impl FlightMetrics {
    /// The metrics of `samples` (at least one).
    #[must_use]
    pub fn of(samples: &[FlightSample]) -> Option<Self> {
        let last = samples.last()?;
        let max =
            |f: fn(&FlightSample) -> f64| samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let max_margin = max(|s| s.lift_mn - s.weight_mn);
        Some(Self {
            liftoff_s: samples
                .iter()
                .find(|s| s.on_table == 0.0)
                .map(|s| s.t_ms / 1000.0),
            max_margin_mn: max_margin,
            max_margin_mg: crate::units::milligrams_force_from_mn(max_margin),
            max_lift_to_weight: max(|s| s.lift_mn / s.weight_mn),
            max_height_mm: max(|s| s.height_mm).max(0.0),
            final_height_mm: last.height_mm.max(0.0),
            max_climb_m_per_s: max(|s| s.climb_m_per_s),
            final_yaw_rate_rev_s: last.yaw_rate_rev_s,
            max_abs_yaw_rate_rev_s: max(|s| s.yaw_rate_rev_s.abs()),
            final_wing_air_rev_s: last.wing_air_rev_s,
        })
    }
}
