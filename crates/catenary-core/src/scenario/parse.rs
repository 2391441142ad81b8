//! TOML/JSON text to [`Scenario`], with dotted key paths in every error.

use super::Scenario;
use crate::ScenarioError;

pub(super) fn parse(text: &str, overrides: &[(String, String)]) -> Result<Scenario, ScenarioError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|e| ScenarioError::Invalid {
        key: "(toml syntax)".into(),
        message: e.to_string().trim().to_string(),
    })?;
    for (key, value) in overrides {
        set_dotted(&mut table, key, value)?;
    }
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let key = e.path().to_string();
        ScenarioError::Invalid {
            key: if key == "." { "(top level)".into() } else { key },
            message: e.inner().message().to_string(),
        }
    })
}

pub(super) fn parse_json(text: &str) -> Result<Scenario, ScenarioError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de)
        .map_err(|e| ScenarioError::Invalid { key: e.path().to_string(), message: e.inner().to_string() })
}

/// Sets `a.b.c = value` (value in TOML syntax; a bare word is taken as a string); an empty value
/// removes the key.
fn set_dotted(table: &mut toml::Table, key: &str, value: &str) -> Result<(), ScenarioError> {
    let parts: Vec<&str> = key.split('.').collect();
    if value.trim().is_empty() {
        let mut current = table;
        for part in &parts[..parts.len() - 1] {
            match current.get_mut(*part).and_then(|v| v.as_table_mut()) {
                Some(t) => current = t,
                None => return Ok(()),
            }
        }
        current.remove(parts[parts.len() - 1]);
        return Ok(());
    }
    if value.contains(['\n', '\r']) {
        return Err(ScenarioError::Invalid {
            key: key.into(),
            message: format!("the value {value:?} spans several lines: an override is one TOML value on one line"),
        });
    }
    let parsed: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) if t.len() == 1 => t.remove("v").expect("just parsed"),
        Ok(_) => {
            return Err(ScenarioError::Invalid {
                key: key.into(),
                message: format!("the value {value:?} is more than one TOML value"),
            })
        }
        Err(_) => toml::Value::String(value.to_string()),
    };
    if parts.iter().any(|p| p.is_empty()) {
        return Err(ScenarioError::Invalid {
            key: key.into(),
            message: "an override key is dotted words, like integrator.duration".into(),
        });
    }
    let mut current = table;
    for part in &parts[..parts.len() - 1] {
        let entry = current.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        current = entry.as_table_mut().ok_or_else(|| ScenarioError::Invalid {
            key: key.into(),
            message: format!("`{part}` is a value, not a table"),
        })?;
    }
    current.insert(parts[parts.len() - 1].to_string(), parsed);
    Ok(())
}
