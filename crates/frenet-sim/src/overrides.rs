//! The one override grammar: `dotted.field=VALUE`, applied to a scenario file's TOML before it
//! is validated, so an overridden value meets exactly the checks and messages of one written in
//! the file. `frenet run --set`, `frenet bench --set` (and the sweeps and the Python package)
//! use it; nothing else parses overrides.
//!
//! - FIELD is a dotted path of TOML keys (`controller.dynamic.k_p`, `simulation.duration`);
//!   missing tables on the way are created, a key that is not a table on the way is an error.
//! - VALUE is a TOML value: `30`, `1e-3`, `true`, `"text"`, `[5.0, 5.0, 5.0]`,
//!   `{ gain = 2.0 }`. A bare word that is not valid TOML (`pd-gravity`, `radau5`) is taken as a
//!   string, so `--set controller.dynamic.type=pd-gravity` needs no quotes.
//! - Overrides apply in order; a later one replaces an earlier one. The whole scenario is then
//!   validated, so changing `controller.dynamic.type` re-validates its whole section (the other
//!   type's fields are refused by name).

/// One parsed `dotted.field=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The keys of the dotted path.
    pub keys: Vec<String>,
    pub value: toml::Value,
    /// Where it came from, for messages: `--set FIELD=VALUE` as written (a caller that builds
    /// one from another option may say so instead, e.g. `--duration 5`).
    pub source: String,
}

impl Override {
    /// Parses `dotted.field=VALUE`. The error says what was expected.
    pub fn parse(s: &str) -> Result<Override, String> {
        let Some((field, value)) = s.split_once('=') else {
            return Err(format!(
                "'{s}': expected FIELD=VALUE, e.g. simulation.duration=5 or controller.dynamic.k_p=[5, 5, 5, 5, 5, 5, 5]"
            ));
        };
        let field = field.trim();
        let keys: Vec<String> = field.split('.').map(|k| k.trim().to_string()).collect();
        if keys.iter().any(|k| k.is_empty() || !is_bare_key(k)) {
            return Err(format!(
                "'{s}': the field '{field}' must be dotted keys of letters, digits, '_' and '-' (e.g. controller.kinematic.k_k)"
            ));
        }
        let value_text = value.trim();
        if value_text.is_empty() {
            return Err(format!("'{s}': no value after '='"));
        }
        let value = match toml::from_str::<toml::Table>(&format!("v = {value_text}")) {
            Ok(mut t) => t.remove("v").expect("the key parsed above"),
            Err(e) if is_bare_key(value_text) && !looks_numeric(value_text) => {
                let _ = e;
                toml::Value::String(value_text.to_string())
            }
            Err(e) => {
                let why = e.message().trim().to_string();
                return Err(format!(
                    "'{s}': the value '{value_text}' is not a TOML value ({why}); strings with spaces need quotes"
                ));
            }
        };
        Ok(Override {
            keys,
            value,
            source: format!("--set {s}"),
        })
    }

    /// The dotted field, e.g. `controller.dynamic.k_p`.
    pub fn field(&self) -> String {
        self.keys.join(".")
    }

    /// Sets the value in `doc`, creating missing tables on the way.
    pub fn apply(&self, doc: &mut toml::Table) -> Result<(), String> {
        let (last, path) = self.keys.split_last().expect("at least one key (parsed)");
        let mut table = doc;
        for (i, key) in path.iter().enumerate() {
            let entry = table
                .entry(key.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = match entry {
                toml::Value::Table(t) => t,
                other => {
                    return Err(format!(
                        "'{}' is a {}, not a table, so nothing can be set in it",
                        self.keys[..=i].join("."),
                        other.type_str(),
                    ));
                }
            };
        }
        table.insert(last.clone(), self.value.clone());
        Ok(())
    }
}

fn is_bare_key(k: &str) -> bool {
    !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// `1e` or `5.` and the like: meant as a number, so a parse error is reported, not a string.
fn looks_numeric(v: &str) -> bool {
    v.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_toml_and_bare_words_are_strings() {
        let o = Override::parse("simulation.duration=5").unwrap();
        assert_eq!(o.keys, ["simulation", "duration"]);
        assert_eq!(o.value, toml::Value::Integer(5));
        let o = Override::parse("controller.dynamic.k_p = [1.0, 2]").unwrap();
        assert_eq!(o.value.as_array().unwrap().len(), 2);
        let o = Override::parse("controller.dynamic.type=pd-gravity").unwrap();
        assert_eq!(o.value, toml::Value::String("pd-gravity".into()));
        let o = Override::parse("name=\"with space\"").unwrap();
        assert_eq!(o.value.as_str(), Some("with space"));
        let o = Override::parse("simulation.limits.stop_at_joint_limits=false").unwrap();
        assert_eq!(o.value, toml::Value::Boolean(false));
    }

    #[test]
    fn malformed_overrides_say_what_was_expected() {
        for (bad, needle) in [
            ("simulation.duration", "FIELD=VALUE"),
            ("=5", "dotted keys"),
            ("a..b=1", "dotted keys"),
            ("a.b=", "no value"),
            ("a.b=1e", "not a TOML value"),
            ("a.b=[1, 2", "not a TOML value"),
            ("a b=1", "dotted keys"),
        ] {
            let e = Override::parse(bad).unwrap_err();
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn apply_creates_tables_and_refuses_to_descend_into_a_value() {
        let mut doc: toml::Table =
            toml::from_str("name = \"x\"\n[plant]\nmass_scale = 1.0\n").unwrap();
        Override::parse("plant.mass_scale=2.0")
            .unwrap()
            .apply(&mut doc)
            .unwrap();
        Override::parse("sensors.noise_q=1e-5")
            .unwrap()
            .apply(&mut doc)
            .unwrap();
        assert_eq!(doc["plant"]["mass_scale"].as_float(), Some(2.0));
        assert_eq!(doc["sensors"]["noise_q"].as_float(), Some(1e-5));
        let e = Override::parse("name.first=1")
            .unwrap()
            .apply(&mut doc)
            .unwrap_err();
        assert!(e.contains("'name' is a string, not a table"), "{e}");
    }
}
