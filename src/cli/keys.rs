//! `spinwing keys`: every robot-file key with its unit, value, accepted range and source, the
//! paper's symbols that stand for it; optionally only the keys matching a word.

use super::args::RobotArgs;
use spinwing::params::{key_table, read_robot, RobotFile};

/// Arguments of `keys`.
#[derive(Debug, clap::Args)]
pub struct KeysArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Show only keys whose name, alias, unit or source contains this (e.g. `stiffness`,
    /// `k_con`, `Table II`), case-insensitive.
    pub filter: Option<String>,
    /// Print JSON (one object per key) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `keys`.
pub fn run(a: &KeysArgs) -> anyhow::Result<()> {
    let (origin, text) = read_robot(&a.robot.robot)?;
    let file = RobotFile::from_toml(&origin, &text, &a.robot.set)?;
    let mut rows = key_table(&file, &text);
    if let Some(f) = &a.filter {
        let f = f.to_lowercase();
        rows.retain(|k| {
            k.key.to_lowercase().contains(&f)
                || k.aliases.iter().any(|x| x.to_lowercase() == f)
                || k.source.to_lowercase().contains(&f)
                || k.unit.to_lowercase() == f
        });
    }
    if let (Some(f), true) = (&a.filter, rows.is_empty()) {
        // Nothing matched: a typo most likely, so an error (exit 2) with the nearest keys.
        let all = key_table(&file, &text);
        let near = spinwing::params::suggest::did_you_mean(f, all.iter().map(|k| k.key.as_str()));
        anyhow::bail!(super::args::BadInput(format!(
            "keys {f}: no key, paper symbol, unit or source matches{near}; `spinwing keys` \
             lists them all"
        )));
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    println!(
        "keys of robot `{}` ({origin}); set any with --set KEY=VALUE:",
        file.name
    );
    for k in &rows {
        let alias = if k.aliases.is_empty() {
            String::new()
        } else {
            format!("  (paper: {})", k.aliases.join(", "))
        };
        println!("{} = {} [{}]{alias}", k.key, k.value, k.unit);
        println!("    range:  {}", k.range);
        println!("    source: {}", k.source);
    }
    Ok(())
}
