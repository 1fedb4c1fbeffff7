//! The κ(y) tables of the shipped presets, tabulated at build time by `build.rs` with
//! [`CouplingTable::compute`] itself: a preset starts without the ≈ 12 ms quadrature, with the
//! same bits (the tests below recompute every table and compare them bit for bit).

use super::field::{CouplingTable, WindingGeometry};

// Defines `PRESET_TABLES: &[([u64; 9], &[u64])]`: each preset's `WindingGeometry::key` and its
// geometric κ values as `f64::to_bits`.
include!(concat!(env!("OUT_DIR"), "/field_presets.rs"));

/// Returns the build-time table of geometry `g` if it is a preset's, else `None`.
#[must_use]
pub fn table(g: &WindingGeometry) -> Option<CouplingTable> {
    let key = g.key();
    PRESET_TABLES
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, bits)| {
            CouplingTable::from_values(g, bits.iter().map(|&b| f64::from_bits(b)).collect())
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{read_robot, RobotFile};

    #[test]
    fn presets_take_their_build_time_tables() {
        for preset in ["printed", "calibrated", "mechanism"] {
            let (origin, text) = read_robot(preset).expect("the preset reads");
            let file = RobotFile::from_toml(&origin, &text, &[]).expect("the preset loads");
            let g = super::super::winding_geometry(&file);
            assert!(table(&g).is_some(), "no build-time κ table for `{preset}`");
        }
    }

    #[test]
    fn build_time_tables_are_the_full_computation_bit_for_bit() {
        //! Each table `build.rs` wrote equals, bit for bit, what `CouplingTable::compute` gives
        //! here (built with the library's own optimisation, not the build script's).
        assert!(!PRESET_TABLES.is_empty());
        for (key, bits) in PRESET_TABLES {
            let g = WindingGeometry {
                magnet_radius: f64::from_bits(key[0]),
                magnet_height: f64::from_bits(key[1]),
                remanence: f64::from_bits(key[2]),
                inner_radius: f64::from_bits(key[3]),
                outer_radius: f64::from_bits(key[4]),
                height: f64::from_bits(key[5]),
                turns: f64::from_bits(key[6]),
                half_range: f64::from_bits(key[7]),
                points: key[8] as usize,
            };
            assert_eq!(g.key(), *key);
            let full = CouplingTable::compute(&g);
            let full: Vec<u64> = full
                .geometric_values()
                .iter()
                .map(|v| v.to_bits())
                .collect();
            assert_eq!(
                full.as_slice(),
                *bits,
                "build-time κ table differs for {g:?}"
            );
        }
    }
}
