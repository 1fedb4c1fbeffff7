//! The free body's sections: `[flight]` (the table and the arena) and `[hover]` (the height
//! loop of `spinwing hover`).

use crate::params::checker::{fmt_value, Checker};

/// `[flight]`: a friction coefficient and an arena the free body can use.
pub(super) fn flight(c: &mut Checker, k: &crate::params::file::FlightParams) {
    c.non_negative("flight.table_friction", k.table_friction);
    c.at_most("flight.table_friction", k.table_friction, 10.0, "");
    c.positive("flight.arena_height_mm", k.arena_height_mm);
    c.at_most("flight.arena_height_mm", k.arena_height_mm, 1.0e6, " mm");
    let j = k.base_yaw_inertia_mg_mm2;
    c.require(
        j == -1.0 || (j.is_finite() && j > 0.0 && j <= 1.0e9),
        "flight.base_yaw_inertia_mg_mm2",
        || fmt_value(j),
        "-1 (from the parts) or a finite inertia > 0 and ≤ 1e9 mg·mm²",
    );
}

/// `[hover]`: a target inside the arena, finite gains, a period and a voltage range.
pub(super) fn hover(c: &mut Checker, k: &crate::params::file::HoverParams, arena_mm: f64) {
    c.positive("hover.target_height_mm", k.target_height_mm);
    c.require(
        k.target_height_mm < arena_mm || k.target_height_mm.is_nan(),
        "hover.target_height_mm",
        || fmt_value(k.target_height_mm),
        &format!(
            "a height below flight.arena_height_mm, here {} mm",
            fmt_value(arena_mm)
        ),
    );
    c.positive("hover.climb_rate_mm_per_s", k.climb_rate_mm_per_s);
    c.at_most(
        "hover.climb_rate_mm_per_s",
        k.climb_rate_mm_per_s,
        1.0e6,
        " mm/s",
    );
    c.positive("hover.natural_frequency_hz", k.natural_frequency_hz);
    c.at_most(
        "hover.natural_frequency_hz",
        k.natural_frequency_hz,
        100.0,
        " Hz",
    );
    c.positive("hover.damping_ratio", k.damping_ratio);
    c.at_most("hover.damping_ratio", k.damping_ratio, 100.0, "");
    c.non_negative("hover.integral_time_s", k.integral_time_s);
    c.at_most("hover.integral_time_s", k.integral_time_s, 1.0e6, " s");
    c.non_negative("hover.kp_v_per_rev_s", k.kp_v_per_rev_s);
    c.at_most(
        "hover.kp_v_per_rev_s",
        k.kp_v_per_rev_s,
        1000.0,
        " V/(rev/s)",
    );
    c.non_negative("hover.ki_v_per_rev", k.ki_v_per_rev);
    c.at_most("hover.ki_v_per_rev", k.ki_v_per_rev, 1.0e6, " V/rev");
    c.positive("hover.period_cycles", k.period_cycles);
    c.at_most("hover.period_cycles", k.period_cycles, 10_000.0, " cycles");
    c.positive("hover.band_mm", k.band_mm);
    c.at_most("hover.band_mm", k.band_mm, 1.0e6, " mm");
    super::sections::voltage_range(c, "hover", k.voltage_min_v, k.voltage_max_v);
}
