//! `spinwing plot` and `spinwing paper`: the paper's figures and its numbers beside ours.

use super::common::RobotArgs;
use super::simulate::{metrics_of, simulate_model};
use crate::output::{ensure_dir, write_bytes};
use crate::trace::ModelKind;
use std::path::PathBuf;

/// Arguments of `plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model to simulate for Fig. 5.
    #[arg(long, value_enum, default_value_t = ModelKind::Reduced)]
    pub model: ModelKind,
    /// Simulated time, seconds (default: the robot file's).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "renders/plots")]
    pub out: PathBuf,
}

/// Runs `plot`: fig5-dynamics.{png,svg} and fig3-back-emf.{png,svg}.
pub fn run_plot(a: &PlotArgs) -> anyhow::Result<Vec<PathBuf>> {
    let extra: Vec<String> = a
        .duration
        .map(|d| format!("simulation.duration_s={d}"))
        .into_iter()
        .collect();
    let robot = a.robot.load(&extra)?;
    ensure_dir(&a.out)?;
    let trace = simulate_model(&robot, a.model)?;
    let mut written = crate::plot::fig5_dynamics(&trace).write(&a.out.join("fig5-dynamics"))?;
    written.extend(crate::plot::fig3_back_emf(&robot).write(&a.out.join("fig3-back-emf"))?);
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(written)
}

/// Arguments of `paper`.
#[derive(Debug, clap::Args)]
pub struct PaperArgs {
    /// Extra overrides applied to both the calibrated and the printed robot.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder for paper.md and paper.json.
    #[arg(long, default_value = "renders")]
    pub out: PathBuf,
}

/// Runs `paper`: prints the table, writes paper.md and paper.json.
pub fn run_paper(a: &PaperArgs) -> anyhow::Result<Vec<PathBuf>> {
    let cal = RobotArgs {
        robot: "calibrated".into(),
        set: a.set.clone(),
    }
    .load(&[])?;
    let printed = RobotArgs {
        robot: "printed".into(),
        set: a.set.clone(),
    }
    .load(&[])?;
    ensure_dir(&a.out)?;
    let mc = metrics_of(&cal, &simulate_model(&cal, ModelKind::Reduced)?);
    let mp = metrics_of(&printed, &simulate_model(&printed, ModelKind::Reduced)?);
    let rows = crate::paper::table(&cal, &mc, &mp);
    print!("{}", crate::paper::text(&rows));
    let md = a.out.join("paper.md");
    let json = a.out.join("paper.json");
    let header = "# The paper's numbers beside spinwing's\n\nCalibrated robot, reduced model, steady window of the last 100 coil cycles of 2 s \
                  (`spinwing paper`). Verdicts: match = within the paper's rounding or 2 %; close = within 10 %.\n\n";
    write_bytes(
        &md,
        format!("{header}{}", crate::paper::markdown(&rows)).as_bytes(),
    )?;
    write_bytes(&json, serde_json::to_string_pretty(&rows)?.as_bytes())?;
    println!("wrote {} and {}", md.display(), json.display());
    Ok(vec![md, json])
}
