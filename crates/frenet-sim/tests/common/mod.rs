//! Helpers shared by the closed-loop test files.

use frenet_sim::scenario::PAPER_HELIX_TOML;
use frenet_sim::{RunResult, Scenario};

/// The paper's scenario with text replacements applied (each must match).
#[allow(dead_code)] // not every test file uses it
pub fn scenario(edit: &[(&str, &str)]) -> Scenario {
    let mut text = PAPER_HELIX_TOML.to_string();
    for (from, to) in edit {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    Scenario::from_toml(&text, "test.toml", "test", None).unwrap()
}

/// A recorded column by name.
#[allow(dead_code)] // not every test file uses it
pub fn column(r: &RunResult, name: &str) -> Vec<f64> {
    r.recorder.column(r.recorder.index(name).unwrap()).collect()
}
