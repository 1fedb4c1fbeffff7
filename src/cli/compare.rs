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
    let reduced = simulate(&robot, ModelKind::Reduced)?;
    let rigid = simulate(&robot, ModelKind::Rigid)?;
    let (ma, mb) = (robot.metrics(&reduced)?, robot.metrics(&rigid)?);
    let rows = compare::rows(&ma, &mb);
    let mut set = FileSet::begin(&a.out)?;
    write_run(&mut set, "reduced/", &reduced, &ma)?;
    write_run(&mut set, "rigid/", &rigid, &mb)?;
    let csv = set.write("compare.csv", |w| compare::write_csv(&ma, &mb, &rows, w))?;
    let md = spinwing::units::tidy_negative_zeros(&compare::markdown(&ma, &mb, &rows));
    let md_path = set.write_bytes("compare.md", md.as_bytes())?;
    let png = compare_overlay_png(&[&reduced, &rigid], &OverlayStyle::default())?;
    let png_path = set.write_bytes("compare.png", &png)?;
    set.commit()?;
    print!("{md}");
    println!(
        "wrote {}, {}, {}, and the traces in {} and {}",
        csv.display(),
        md_path.display(),
        png_path.display(),
        a.out.join("reduced").display(),
        a.out.join("rigid").display()
    );
    Ok(())
}
