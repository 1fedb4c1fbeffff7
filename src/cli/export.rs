//! `spinwing export`: the animated robot as a binary glTF 2.0 file for Blender, three.js or any
//! glTF viewer.

use std::path::PathBuf;

use super::args::{ModelArg, RobotArgs};
use spinwing::commands::export::{export, ExportSpec, LOOP_HINT_DEG};

/// Arguments of `export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which model.
    #[arg(long, value_enum, default_value_t = ModelArg::Reduced)]
    pub model: ModelArg,
    /// Start of the window, seconds of simulated time (the animation's time 0).
    #[arg(long, default_value_t = 1.9, allow_negative_numbers = true)]
    pub from: f64,
    /// End of the window, seconds.
    #[arg(long, default_value_t = 1.912, allow_negative_numbers = true)]
    pub to: f64,
    /// Slow-motion factor of the animation (100: a 4 ms coil cycle plays in 0.4 s; 1: real time,
    /// where 47 rev/s aliases at a viewer's frame rate).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub slowmo: f64,
    /// The robot's scale in the file: 1 is its real size in glTF's metres (4 cm across, a speck
    /// in a viewer that does not frame the scene), 25 about a metre.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub scale: f64,
    /// Cut the window to the whole number of coil cycles, up to --to, whose loop has the
    /// smallest seam, and key both ends at exactly their times: a viewer's loop then meets itself
    /// (the seam left, in degrees, is printed and kept in the file).
    #[arg(long = "loop")]
    pub looped: bool,
    /// Output file (.glb).
    #[arg(long, default_value = "renders/robot.glb")]
    pub out: PathBuf,
}

/// Runs `export`.
pub fn run(a: &ExportArgs) -> anyhow::Result<()> {
    let robot = a.robot.load(None, &[])?;
    let model: spinwing::trace::ModelKind = a.model.into();
    let spec = ExportSpec {
        from_s: a.from,
        to_s: a.to,
        slowmo: a.slowmo,
        scale: a.scale,
        looped: a.looped,
        args: &spinwing::params::CLI_ARGS,
    };
    let e = export(super::args::runner(), &robot, model, &spec, &a.out)?;
    println!(
        "wrote {} ({} kB: {} nodes, {:.3}–{:.3} s at {}× slow motion, {} model)",
        e.path.display(),
        e.bytes / 1024,
        e.nodes,
        a.from,
        e.window.to_ms * 1e-3,
        a.slowmo,
        model
    );
    if let Some(c) = e.looped {
        println!("{}", c.summary());
        if c.wing_seam_deg > LOOP_HINT_DEG {
            println!(
                "a longer window (--to) holds more cycle counts to choose from, and a smaller seam"
            );
        }
    }
    if e.window.scale == 1.0 {
        println!(
            "the robot is {:.1} cm across at its real size (glTF's units are metres): a \
             viewer that does not frame the scene shows a speck; zoom to it, or export with \
             --scale 25 for about a metre",
            e.span_cm
        );
    }
    Ok(())
}
