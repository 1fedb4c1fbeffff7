use super::*;
use crate::params::read_robot;

fn file(name: &str, overrides: &[&str]) -> RobotFile {
    let (origin, text) = read_robot(name).unwrap();
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    RobotFile::from_toml(&origin, &text, &o).unwrap()
}

fn law(overrides: &[&str]) -> PawlLaw {
    let f = file("mechanism", overrides);
    PawlLaw::new(&f, &PartGeometry::new(&f)).unwrap()
}

/// Grid points j where no beam changes face or lock between j − 2 and j + 2 (the table's
/// torque is smooth there).
fn smooth_points(l: &PawlLaw) -> Vec<usize> {
    let state = |j: usize| {
        let phi = l.grid_angle(j);
        (0..l.beams())
            .map(|i| {
                let b = l.beam(i, phi, 1.0).unwrap();
                (b.face, b.locked)
            })
            .collect::<Vec<_>>()
    };
    (2..GRID - 2)
        .filter(|&j| (j - 2..=j + 2).all(|k| state(k) == state(j)))
        .collect()
}

#[test]
fn frictionless_tips_give_the_torque_of_their_springs_energy() {
    //! Virtual work: with μ = 0 on both faces the law's torque on the shaft is dE/dφ of the
    //! beams' stored energy, for either slide sense (central differences of the tabulated
    //! energy, where no tip changes face), to 0.5 % of the largest torque.
    let l = law(&["contact.friction_steep=0", "contact.friction_gentle=0"]);
    let h = l.period / GRID as f64;
    let scale = l.torque[0].iter().fold(0.0_f64, |a, t| a.max(t.abs()));
    let mut worst = 0.0_f64;
    let points = smooth_points(&l);
    assert!(points.len() > GRID / 2, "{} smooth points", points.len());
    for j in points {
        let de = (l.energy[j + 1] - l.energy[j - 1]) / (2.0 * h);
        for s in 0..2 {
            worst = worst.max((l.torque[s][j] - de).abs());
        }
    }
    println!("worst |τ − dE/dφ| {worst:.2e} µN·m of {scale:.3}");
    assert!(worst < 5e-3 * scale, "{worst} of {scale}");
}

#[test]
fn friction_takes_work_whichever_way_the_tips_slide() {
    //! With friction the tips dissipate: τ(φ, +1) ≥ dE/dφ ≥ τ(φ, −1) (the ring advancing pushes
    //! harder than the springs alone, retreating it is pulled less), and every touching tip is
    //! pushed, never pulled (N ≥ 0).
    let l = law(&[]);
    let h = l.period / GRID as f64;
    // Off the locks: there τ(φ, +1) leaves out the wedged tip that dE/dφ still counts.
    for j in smooth_points(&l).into_iter().filter(|&j| !l.lock[j]) {
        let de = (l.energy[j + 1] - l.energy[j - 1]) / (2.0 * h);
        let slack = 1e-3;
        assert!(l.torque[1][j] >= de - slack, "τ+ at {j}");
        assert!(l.torque[0][j] <= de + slack, "τ− at {j}");
    }
    for j in (0..GRID).step_by(7) {
        for i in 0..l.beams() {
            for sigma in [-1.0, 1.0] {
                let b = l.beam(i, l.grid_angle(j), sigma).unwrap();
                assert!(b.normal_force_mn >= 0.0);
                assert_eq!(b.face == Face::None, b.deflection == 0.0);
            }
        }
    }
}

#[test]
fn trailing_tips_lock_on_the_lower_steep_face_and_leading_tips_do_not() {
    //! The mechanism's trailing tips (lean −70°) are wedged wherever one rests low on its steep
    //! face: the ratchet locks over ≈ 21 % of each 4° catch period, starting where a valley's
    //! tip first touches its steep face. Tips leading their roots (lean +55°, the README's
    //! failing design) are pulled off the steep face instead: no lock anywhere, and the law
    //! still builds (a broken design runs and explains itself).
    let l = law(&[]);
    assert!((l.period().to_degrees() - 4.0).abs() < 1e-9);
    println!("trailing: lock share {:.4}", l.lock_share());
    assert!((0.15..0.3).contains(&l.lock_share()), "{}", l.lock_share());
    let first = l.next_lock(0.0).unwrap();
    assert!(first > 0.0 && first < 0.1 * l.period(), "{first}");
    let b = l.beam(0, first + 1e-4, 1.0).unwrap();
    assert!(b.locked && b.face == Face::Steep);
    let leading = law(&["ratchet.beam_lean_deg=55"]);
    println!("leading: lock share {:.4}", leading.lock_share());
    assert_eq!(leading.next_lock(0.0), None);
}

#[test]
fn the_table_interpolates_the_law_between_its_points() {
    //! Between grid points the interpolated torque is the law's own to 1 % of the largest
    //! torque where no tip changes face, at the midpoints of every smooth cell.
    let l = law(&[]);
    let scale = l.torque[0].iter().fold(0.0_f64, |a, t| a.max(t.abs()));
    for j in smooth_points(&l).into_iter().step_by(5) {
        let phi = l.grid_angle(j) + 0.5 * l.period / GRID as f64;
        for (s, sigma) in [-1.0, 1.0].into_iter().enumerate() {
            let exact: f64 = (0..l.beams())
                .map(|i| l.beam(i, phi, sigma).unwrap())
                .filter(|b| !b.locked)
                .map(|b| b.torque_unm)
                .sum();
            let _ = s;
            assert!(
                (l.torque(phi, sigma) - exact).abs() < 0.01 * scale,
                "{} vs {exact} at {phi}",
                l.torque(phi, sigma)
            );
        }
    }
}

#[test]
fn a_profile_the_law_cannot_represent_names_its_key() {
    //! A tip ball too big for the teeth (more than a quarter of the tooth depth: it cannot
    //! reach the valley corner) is refused with the key, as the contact ratchet refuses it.
    let f = file("mechanism", &["contact.tip_radius_mm=0.04"]);
    match PawlLaw::new(&f, &PartGeometry::new(&f)) {
        Err(e) => {
            println!("{e}");
            assert!(e.to_string().contains("contact.tip_radius_mm"), "{e}");
        }
        Ok(l) => panic!("built a law with lock share {}", l.lock_share()),
    }
}

#[test]
fn a_shared_law_is_the_same_law_for_the_same_inputs_only() {
    //! `shared` hands out the law built before for the same ratchet, contact keys and geometry
    //! (the same allocation), equal to a fresh one; any input the law reads changes it.
    let f = file("mechanism", &[]);
    let g = PartGeometry::new(&f);
    let a = PawlLaw::shared(&f, &g).unwrap();
    let b = PawlLaw::shared(&f, &g).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &b));
    assert_eq!(*a, PawlLaw::new(&f, &g).unwrap());
    // A drive key is not an input: the same law.
    let volts = file("mechanism", &["drive.voltage_v=2.9"]);
    let c = PawlLaw::shared(&volts, &PartGeometry::new(&volts)).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &c));
    for set in [
        "contact.friction_steep=0.2",
        "ratchet.beam_lean_deg=-60",
        "contact.youngs_modulus_gpa=3",
    ] {
        let other = file("mechanism", &[set]);
        let og = PartGeometry::new(&other);
        let d = PawlLaw::shared(&other, &og).unwrap();
        assert!(!std::sync::Arc::ptr_eq(&a, &d), "{set}");
        assert_eq!(*d, PawlLaw::new(&other, &og).unwrap(), "{set}");
    }
}
