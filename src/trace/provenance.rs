//! What produced a trace: spinwing's version, the robot and every override applied to it, the
//! model and its step. Every output that carries results records it.

use serde::Serialize;

/// What produced a run.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Provenance {
    /// spinwing's version (the crate's).
    pub spinwing_version: String,
    /// The robot file's `name`.
    pub robot_name: String,
    /// Where the robot came from: a preset name or a file path.
    pub robot_origin: String,
    /// Every `key=value` override applied to the file, in order (`--set`, `--duration`, …).
    pub overrides: Vec<String>,
    /// The model: `reduced`, or `rigid` with its ratchet (`rigid (ideal ratchet)`).
    pub model: String,
    /// The time step: the reduced model's tolerance, or the rigid model's fixed step.
    pub step: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Trace sample rate, Hz.
    pub output_rate_hz: f64,
}

impl Provenance {
    /// spinwing's version.
    #[must_use]
    pub fn version() -> String {
        env!("CARGO_PKG_VERSION").to_string()
    }

    /// One line for plot titles and report headers: robot, overrides, model, step, duration.
    #[must_use]
    pub fn summary(&self) -> String {
        let sets = if self.overrides.is_empty() {
            String::new()
        } else {
            format!(" --set {}", self.overrides.join(" --set "))
        };
        format!(
            "robot {}{sets}; model {}, {}; {} s; spinwing {}",
            self.robot_origin, self.model, self.step, self.duration_s, self.spinwing_version
        )
    }

    /// The robot alone (for what no model produced, e.g. the prescribed kinematics of Fig. 3).
    #[must_use]
    pub fn robot_summary(&self) -> String {
        let sets = if self.overrides.is_empty() {
            String::new()
        } else {
            format!(" --set {}", self.overrides.join(" --set "))
        };
        format!(
            "robot {}{sets}; spinwing {}",
            self.robot_origin, self.spinwing_version
        )
    }

    /// The same as `# `-prefixed comment lines (CSV headers, TOML files).
    #[must_use]
    pub fn comment_lines(&self) -> String {
        let mut s = format!(
            "# written by spinwing {}\n# robot: {} ({})\n",
            self.spinwing_version, self.robot_name, self.robot_origin
        );
        for o in &self.overrides {
            s.push_str(&format!("# --set {o}\n"));
        }
        s.push_str(&format!(
            "# model: {}, {}; {} s at {} Hz output\n",
            self.model, self.step, self.duration_s, self.output_rate_hz
        ));
        s
    }
}
