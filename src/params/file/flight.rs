//! `[flight]`: whether the robot is clamped to its stand (the paper's measurement, §III) or let
//! go on a table as a free body (§V's untethered robot, the issue "Untethered"). Absent means
//! clamped: every run of a file without it is the run it was before the section existed.

use serde::{Deserialize, Serialize};

/// How the support base is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FlightMode {
    /// Fixed to the world, as the paper measured it (§III: lift read off a balance).
    #[default]
    Clamped,
    /// A free body standing on a table: free to rise and to yaw (rigid model only).
    Free,
}

impl FlightMode {
    /// The mode's name in the robot file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Clamped => "clamped",
            Self::Free => "free",
        }
    }
}

/// `[flight]` (none of these are in the paper; each default says why it was chosen).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightParams {
    /// `"clamped"` (default) or `"free"`.
    pub mode: FlightMode,
    /// Coulomb friction coefficient between the support base's aluminium (§II-H) and the table
    /// (chosen: 0.35, dry aluminium on a wooden or plastic bench top: handbook values 0.3–0.4;
    /// it only matters while the robot stands on the table).
    pub table_friction: f64,
    /// Ground effect on the lift near the table (Cheeseman & Bennett 1955), on by default
    /// (chosen: a robot on a table lifts off in it).
    pub ground_effect: bool,
    /// The arena's height above the table, mm (chosen: 1000, a bench enclosure): a free body
    /// that rises past it ends the run with an error naming this key.
    pub arena_height_mm: f64,
    /// The base's yaw inertia about the spin axis, mg·mm²; −1 (default) takes it from Table III's
    /// parts where the geometry puts them (≈ 430: the 24 mg magnet 4 mm out), a value > 0 sets
    /// it (its mass unchanged) to explore how much the base must resist the coil's reaction.
    pub base_yaw_inertia_mg_mm2: f64,
}

impl Default for FlightParams {
    fn default() -> Self {
        Self {
            mode: FlightMode::Clamped,
            table_friction: 0.35,
            ground_effect: true,
            arena_height_mm: 1000.0,
            base_yaw_inertia_mg_mm2: -1.0,
        }
    }
}
