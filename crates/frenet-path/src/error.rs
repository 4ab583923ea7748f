//! The error type of path loading, building and validation.

use std::path::PathBuf;

/// Why a path could not be loaded, built or validated. Every message names the field (as a
/// TOML path such as `path.b` or `path.waypoints[3]`) and, for geometric checks, the arc length
/// s (and the curve parameter t where there is one) where the check fails.
#[derive(Debug, thiserror::Error)]
pub enum PathError {
    /// The file could not be read.
    #[error("{file}: cannot read: {error}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        // In the message, not a `source()`: the chain printers would repeat it.
        error: std::io::Error,
    },
    /// The file is not valid TOML, has no `[path]` table, or a field has a wrong type or value.
    #[error("{file}: {field}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// The field path, e.g. `path.b`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A field has a value the curve cannot be built from.
    #[error("{field}: {message}")]
    Invalid {
        /// The field path, e.g. `path.t1`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A formula could not be parsed.
    // The column first, so that a message that names another column (the '(' a missing ')'
    // should close) does not read "… at column 9 at column 13".
    #[error("{field}: column {column}: {message}")]
    Expr {
        /// The field path, e.g. `path.x`.
        field: String,
        /// What is wrong.
        message: String,
        /// 1-based column (in characters) of the offending token.
        column: usize,
    },
    /// A formula evaluates to NaN or ±∞ (or the curve's speed |dr/dt| is zero).
    #[error("{field}: {what} at t = {t}")]
    NonFinite {
        /// The field path, e.g. `path.y`.
        field: String,
        /// What is not finite.
        what: String,
        /// Curve parameter where it happens.
        t: f64,
    },
    /// The curvature falls below the threshold `kappa_min` (a straight piece).
    #[error(
        "{field}: curvature κ = {kappa:e} 1/m is below kappa_min = {kappa_min:e} 1/m at s = {s} m{} \
         (the Serret–Frenet frame needs κ > 0 everywhere)",
        fmt_t(*t)
    )]
    LowCurvature {
        /// The field that defines the geometry, e.g. `path.waypoints`.
        field: String,
        /// The curvature found [1/m].
        kappa: f64,
        /// The threshold [1/m].
        kappa_min: f64,
        /// Arc length where it happens [m].
        s: f64,
        /// Curve parameter where it happens (formula and spline curves).
        t: Option<f64>,
    },
    /// The normal flips between two samples: κ passes through zero (an inflection point).
    #[error(
        "{field}: inflection point near s = {s} m{}: the normal N flips and κ drops to {kappa:e} 1/m \
         (the Serret–Frenet frame is undefined there)",
        fmt_t(*t)
    )]
    Inflection {
        /// The field that defines the geometry.
        field: String,
        /// Arc length of the smallest curvature found in the bracket [m].
        s: f64,
        /// Curve parameter there.
        t: Option<f64>,
        /// The smallest curvature found in the bracket [1/m].
        kappa: f64,
    },
}

fn fmt_t(t: Option<f64>) -> String {
    match t {
        Some(t) => format!(" (t = {t})"),
        None => String::new(),
    }
}

impl PathError {
    /// Shorthand for [`PathError::Invalid`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> PathError {
        PathError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl PathError {
    /// The field the error is about (`path.b`, `path.waypoints[3]`); empty for an I/O error.
    pub fn field(&self) -> &str {
        match self {
            PathError::Invalid { field, .. }
            | PathError::Expr { field, .. }
            | PathError::NonFinite { field, .. }
            | PathError::LowCurvature { field, .. }
            | PathError::Inflection { field, .. }
            | PathError::Parse { field, .. } => field,
            PathError::Io { .. } => "",
        }
    }

    /// The message without its leading `field: ` (and without the file of a file error).
    pub fn detail(&self) -> String {
        match self {
            PathError::Parse { message, .. } => message.clone(),
            PathError::Io { error, .. } => format!("cannot read: {error}"),
            _ => {
                let full = self.to_string();
                full.strip_prefix(&format!("{}: ", self.field()))
                    .map_or(full.clone(), str::to_string)
            }
        }
    }
}

/// A serde/TOML message with Rust type names said in words (`expected f64` → `expected a
/// number`), for the scenario and path loaders.
pub fn plain_serde_message(message: &str) -> String {
    const WORDS: [(&str, &str); 8] = [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        (
            "expected u32",
            "expected a whole number from 0 to 4294967295",
        ),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u8", "expected a whole number from 0 to 255"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
    ];
    let mut m = message.trim().to_string();
    for (rust, words) in WORDS {
        // Whole words only: `expected u32` but not `expected u3200`.
        let mut out = String::with_capacity(m.len());
        let mut rest = m.as_str();
        while let Some(i) = rest.find(rust) {
            let after = &rest[i + rust.len()..];
            out.push_str(&rest[..i]);
            if after.starts_with(|c: char| c.is_alphanumeric() || c == '_') {
                out.push_str(rust);
            } else {
                out.push_str(words);
            }
            rest = after;
        }
        out.push_str(rest);
        m = out;
    }
    // `expected struct SimulationSection`: a Rust type name, where the file needs a table.
    while let Some(i) = m.find("expected struct ") {
        let name_start = i + "expected struct ".len();
        let name_len = m[name_start..]
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(m.len() - name_start);
        m.replace_range(i..name_start + name_len, "expected a table");
    }
    m.replace("expected a sequence", "expected a list")
}

#[cfg(test)]
mod tests {
    #[test]
    fn rust_type_names_become_words() {
        use super::plain_serde_message as p;
        assert_eq!(
            p("invalid type: string \"long\", expected f64"),
            "invalid type: string \"long\", expected a number"
        );
        assert_eq!(
            p("invalid value: integer `-1`, expected u32"),
            "invalid value: integer `-1`, expected a whole number from 0 to 4294967295"
        );
        assert_eq!(p("expected u3200 things"), "expected u3200 things");
        assert_eq!(
            p("invalid type: integer `3`, expected struct SimulationSection"),
            "invalid type: integer `3`, expected a table"
        );
        assert_eq!(
            p("invalid type: string \"a\", expected a sequence"),
            "invalid type: string \"a\", expected a list"
        );
        assert_eq!(
            p("unknown field `x`, expected one of `a`, `b`"),
            "unknown field `x`, expected one of `a`, `b`"
        );
    }
}
