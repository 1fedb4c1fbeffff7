fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let t0 = std::time::Instant::now();
    let robot = spinwing::params::Robot::load(&args[0], &args[1..]).unwrap();
    println!("load {:?}", t0.elapsed());
    let l = &robot.laws;
    println!(
        "b_scale {:.4} peak {:?} prescribed {:?} b {:.3} tau_loss {:.3} Icoil {}",
        l.actuator.coupling.scale(),
        l.geometric_peak,
        l.prescribed,
        l.aero.b,
        l.losses.torque,
        l.i_coil
    );
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut tr = spinwing::reduced::simulate(&robot).unwrap();
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        tr = spinwing::reduced::simulate(&robot).unwrap();
    }
    let el = t0.elapsed() / reps as u32;
    let m = tr.metrics(robot.file.simulation.steady_cycles, 30.0);
    println!("{:#?}\nelapsed {:?}", m, el);
}
