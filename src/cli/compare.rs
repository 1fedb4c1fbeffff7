//! `spinwing compare`: the reduced and the rigid-body model on one robot, side by side.

use super::args::{simulate, RobotArgs, RunLength};
use super::simulate::write_run;
use spinwing::output::{check_dir, FileSet};
use spinwing::plot::{compare_overlay_png, OverlayStyle};
use spinwing::study::compare;
use spinwing::trace::ModelKind;
use std::path::PathBuf;

/// Arguments of `compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Simulated time, seconds (default: the robot file's simulation.duration_s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "renders/compare")]
    pub out: PathBuf,
}

/// Runs `compare`.
pub fn run(a: &CompareArgs) -> anyhow::Result<()> {
    if let Some(d) = a.duration {
        super::args::check_seconds(
            "--duration (simulation.duration_s)",
            d,
            0.0,
            true,
            spinwing::params::MAX_DURATION_S,
        )?;
    }
    let robot = a.robot.load(a.duration.map(RunLength::duration), &[])?;
    robot.check(ModelKind::Rigid)?;
    check_dir(&a.out)?;
    // A robot with the mechanism gets a third run: the rigid model with the other mechanism
    // (the contact ratchet beside the compliant law, or the law beside the contacts).
    let third_robot = match compare::third_kind(robot.file.ratchet.kind) {
        Some(kind) => {
            let r = robot.with_overrides(&[format!("ratchet.kind={}", kind.name())])?;
            r.check(ModelKind::Rigid)?;
            Some(r)
        }
        None => None,
    };
    let reduced = simulate(&robot, ModelKind::Reduced)?;
    let rigid = simulate(&robot, ModelKind::Rigid)?;
    let third = match &third_robot {
        Some(r) => Some(simulate(r, ModelKind::Rigid)?),
        None => None,
    };
    let (ma, mb) = (robot.metrics(&reduced)?, robot.metrics(&rigid)?);
    let mc = match (&third_robot, &third) {
        (Some(r), Some(t)) => Some(r.metrics(t)?),
        _ => None,
    };
    let rows = compare::rows3(&ma, &mb, mc.as_ref());
    let mut set = FileSet::begin(&a.out)?;
    write_run(&mut set, "reduced/", &reduced, &ma)?;
    write_run(&mut set, "rigid/", &rigid, &mb)?;
    if let (Some(t), Some(m)) = (&third, &mc) {
        write_run(&mut set, "third/", t, m)?;
    }
    let csv = set.write("compare.csv", |w| {
        compare::write_csv3(&ma, &mb, mc.as_ref(), &rows, w)
    })?;
    let md =
        spinwing::units::tidy_negative_zeros(&compare::markdown3(&ma, &mb, mc.as_ref(), &rows));
    let md_path = set.write_bytes("compare.md", md.as_bytes())?;
    let mut traces = vec![&reduced, &rigid];
    traces.extend(third.as_ref());
    let png = compare_overlay_png(&traces, &OverlayStyle::default())?;
    let png_path = set.write_bytes("compare.png", &png)?;
    set.commit()?;
    print!("{md}");
    let third_dir = if third.is_some() {
        format!(" and {}", a.out.join("third").display())
    } else {
        String::new()
    };
    println!(
        "wrote {}, {}, {}, and the traces in {} and {}{third_dir}",
        csv.display(),
        md_path.display(),
        png_path.display(),
        a.out.join("reduced").display(),
        a.out.join("rigid").display()
    );
    Ok(())
}
