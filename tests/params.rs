//! Robot files: both presets load, they differ only where calibration requires, and bad input is
//! rejected with the key named.

use spinwing::params::{ParamError, CALIBRATED_TOML, MECHANISM_TOML, PRINTED_TOML};
use spinwing::robot::{Robot, RobotError};

fn err(text: &str, set: &[&str]) -> String {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    match Robot::from_toml("test", text, &set) {
        Ok(_) => panic!("accepted bad input {set:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn presets_differ_only_in_the_calibrated_keys() {
    //! The calibrated robot is the printed one with the CALIBRATED keys changed (and its name):
    //! the drive's frequency, k_coil, the B(y) fit's target and the split of the losses; nothing
    //! else. The mechanism is the calibrated one with its FITTED keys changed.
    let p = Robot::load("printed", &[]).unwrap();
    let c = Robot::load("calibrated", &[]).unwrap();
    let mut p2 = p.file.clone();
    p2.titanium_spring.stiffness = c.file.titanium_spring.stiffness;
    p2.drive.frequency_hz = c.file.drive.frequency_hz;
    p2.field_fit.p_mech_mw = c.file.field_fit.p_mech_mw;
    p2.losses = c.file.losses.clone();
    p2.name = c.file.name.clone();
    assert_eq!(p2, c.file);
    assert_eq!(p.file.titanium_spring.stiffness, 1100.0);
    assert_eq!(p.file.drive.frequency_hz, 500.0);
    let m = Robot::load("mechanism", &[]).unwrap();
    let mut c2 = c.file.clone();
    c2.name = m.file.name.clone();
    c2.titanium_spring.stiffness = m.file.titanium_spring.stiffness;
    c2.field_fit.p_mech_mw = m.file.field_fit.p_mech_mw;
    c2.losses = m.file.losses.clone();
    c2.ratchet = m.file.ratchet.clone();
    c2.rigid.shaft_inertia_mg_mm2 = m.file.rigid.shaft_inertia_mg_mm2;
    c2.contact.substeps = m.file.contact.substeps;
    assert_eq!(c2, m.file);
}

#[test]
fn every_number_in_the_printed_file_cites_its_source() {
    //! Each `key = value` line carries a comment citing the paper (§, Table, Eq.) or marking the
    //! number as chosen / not in the paper.
    for (name, text) in [
        ("printed", PRINTED_TOML),
        ("calibrated", CALIBRATED_TOML),
        ("mechanism", MECHANISM_TOML),
    ] {
        for line in text.lines() {
            let l = line.trim();
            if l.is_empty() || l.starts_with('#') || l.starts_with('[') || l.starts_with("name") {
                continue;
            }
            let comment = l.split_once('#').map(|x| x.1).unwrap_or("");
            let cited = [
                "§",
                "Table",
                "Eq.",
                "CHOSEN",
                "NOT IN THE PAPER",
                "CALIBRATED",
                "FITTED",
                "MECHANISM",
            ]
            .iter()
            .any(|c| comment.contains(c));
            assert!(cited, "{name}: uncited value: {l}");
        }
    }
}

#[test]
fn overrides_apply_and_keep_types() {
    let r = Robot::load(
        "calibrated",
        &["drive.voltage_v=3".into(), "ratchet.kind=toothed".into()],
    )
    .unwrap();
    assert_eq!(r.file.drive.voltage_v, 3.0);
    assert_eq!(r.file.ratchet.kind, spinwing::params::RatchetKind::Toothed);
}

#[test]
fn bad_input_names_the_key() {
    //! Malformed TOML, unknown key, missing key, non-positive mass / resistance / stiffness, NaN,
    //! duration ≤ 0: each error names what is wrong.
    assert!(err("name = [", &[]).contains("not valid TOML"));
    let unknown = PRINTED_TOML.replace("[coil]\n", "[coil]\nturns = 3\n");
    assert!(
        err(&unknown, &[]).contains("coil.turns"),
        "{}",
        err(&unknown, &[])
    );
    let missing = PRINTED_TOML.replace("resistance_ohm = 108.0", "");
    let e = err(&missing, &[]);
    assert!(e.contains("coil") && e.contains("resistance_ohm"), "{e}");
    for (set, key) in [
        ("coil.mass_mg=-1", "coil.mass_mg"),
        ("coil.mass_mg=0", "coil.mass_mg"),
        ("coil.resistance_ohm=0", "coil.resistance_ohm"),
        ("titanium_spring.stiffness=-5", "titanium_spring.stiffness"),
        ("steel_spring.stiffness=0", "steel_spring.stiffness"),
        ("flywheel.inertia_mg_mm2=nan", "flywheel.inertia_mg_mm2"),
        ("simulation.duration_s=0", "simulation.duration_s"),
        ("simulation.duration_s=-1", "simulation.duration_s"),
        ("drive.voltag=1", "drive.voltag"),
    ] {
        let e = err(PRINTED_TOML, &[set]);
        assert!(e.contains(key), "{set}: {e}");
    }
    assert!(matches!(
        Robot::load("/nonexistent/robot.toml", &[]),
        Err(RobotError::Param(ParamError::Io { .. }))
    ));
}

#[test]
fn renamed_and_removed_keys_name_their_replacement() {
    //! A robot file (or a `--set`) written for an earlier spinwing that uses a renamed or removed
    //! key gets an error naming the key that replaced it, not a bare "unknown field".
    let old_ratchet = PRINTED_TOML.replace("beams = 10 ", "teeth = 10 ");
    assert!(old_ratchet.contains("teeth = 10 "), "fixture");
    let e = err(&old_ratchet, &[]);
    assert!(
        e.contains("ratchet.teeth")
            && e.contains("ratchet.beams")
            && e.contains("ratchet.ring_teeth"),
        "{e}"
    );
    let old_rigid = PRINTED_TOML.replace("[rigid]\n", "[rigid]\nshaft_length_mm = 3.0\n");
    let e = err(&old_rigid, &[]);
    assert!(e.contains("ratchet.shaft_height_mm"), "{e}");
    let old_geometry = PRINTED_TOML.replace("[geometry]\n", "[geometry]\nring_teeth = 20\n");
    let e = err(&old_geometry, &[]);
    assert!(
        e.contains("ratchet.ring_teeth") && !e.contains("unknown field"),
        "{e}"
    );
    for (set, new) in [
        ("ratchet.teeth=20", "ratchet.ring_teeth"),
        ("geometry.kapton_beam_lean_deg=50", "ratchet.beam_lean_deg"),
        ("rigid.ring_height_mm=0.4", "ratchet.ring_height_mm"),
    ] {
        let e = err(PRINTED_TOML, &[set]);
        assert!(e.contains(new) && !e.contains("no key"), "{set}: {e}");
    }
    // Every entry of the table is handled the same way.
    for (old, _) in spinwing::params::RENAMED {
        let e = err(PRINTED_TOML, &[&format!("{old}=1")]);
        assert!(e.contains("is no longer a robot-file key"), "{old}: {e}");
    }
}

#[test]
fn the_coil_stop_refuses_what_is_no_stop() {
    //! A stop angle outside (0°, 90°), a negative stiffness or a restitution outside [0, 1] is
    //! refused naming the key (0 stiffness is allowed: no stop, the paper's Eq. 10).
    for (set, key) in [
        (
            "structure.max_coil_angle_deg=0",
            "structure.max_coil_angle_deg",
        ),
        (
            "structure.max_coil_angle_deg=90",
            "structure.max_coil_angle_deg",
        ),
        ("structure.stop_stiffness=-1", "structure.stop_stiffness"),
        (
            "structure.stop_restitution=1.5",
            "structure.stop_restitution",
        ),
        (
            "structure.stop_restitution=-0.1",
            "structure.stop_restitution",
        ),
    ] {
        let e = err(CALIBRATED_TOML, &[set]);
        assert!(e.contains(key), "{set}: {e}");
    }
    let none = Robot::load("calibrated", &["structure.stop_stiffness=0".into()]).unwrap();
    assert!(!none.laws.coil_stop.is_present());
}
