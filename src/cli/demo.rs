//! `spinwing demo`: the paper's robot end to end into one folder, with an index (README.md) that
//! lists and shows every output ([`spinwing::commands::demo`]).

use spinwing::commands::demo::{demo, DemoOptions};
use std::path::PathBuf;

/// Arguments of `demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(long, default_value = "renders")]
    pub out: PathBuf,
    /// Simulated time of the main runs, seconds (shorten for a quick look; default 2).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub duration: f64,
}

/// Runs the demo.
pub fn run(a: &DemoArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let d = demo(
        super::args::runner(),
        &DemoOptions {
            out: a.out.clone(),
            duration_s: a.duration,
            args: &spinwing::params::CLI_ARGS,
        },
    )?;
    println!(
        "demo finished in {:.1} s: {} files, index {}",
        started.elapsed().as_secs_f64(),
        d.entries.len() + 1,
        d.index.display()
    );
    Ok(())
}
