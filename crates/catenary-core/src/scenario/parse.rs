//! TOML/JSON text to [`Scenario`], with dotted key paths in every error.

use super::Scenario;
use crate::ScenarioError;

pub(super) fn parse(text: &str, overrides: &[(String, String)]) -> Result<Scenario, ScenarioError> {
    let mut table: toml::Table = toml::from_str(text)
        .map_err(|e| ScenarioError::Invalid { key: "(toml syntax)".into(), message: syntax_message(text, &e) })?;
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

/// Most characters of the offending line quoted in a syntax error: a 100 000-character line
/// (deeply nested arrays) would otherwise be printed whole.
const QUOTED_LINE_CHARS: usize = 80;

/// A TOML syntax error as one line: where, what, and the start of the line it is on.
fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else { return e.message().trim().to_string() };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    let whole = text[line_start..].lines().next().unwrap_or("");
    let quoted: String = whole.chars().take(QUOTED_LINE_CHARS).collect();
    let more = if whole.chars().count() > QUOTED_LINE_CHARS { " ..." } else { "" };
    format!("TOML parse error at line {line}, column {column}: {} (the line: {quoted:?}{more})", e.message().trim())
}

pub(super) fn parse_json(text: &str) -> Result<Scenario, ScenarioError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de)
        .map_err(|e| ScenarioError::Invalid { key: e.path().to_string(), message: e.inner().to_string() })
}

/// A JSON value (a number, string, boolean, array or object) as TOML value text for an override:
/// how a program hands typed values to [`Scenario::from_toml_with_overrides`].
pub fn toml_value_from_json(json: &str) -> Result<String, ScenarioError> {
    let invalid = |message: String| ScenarioError::Invalid { key: "(override value)".into(), message };
    let value: toml::Value =
        serde_json::from_str(json).map_err(|e| invalid(format!("{json} is not a TOML value: {e}")))?;
    Ok(value.to_string())
}

/// A word of letters, digits, `_` and `-`, starting with a letter: the names of choices.
fn is_bare_word(text: &str) -> bool {
    text.starts_with(|c: char| c.is_ascii_alphabetic())
        && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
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
        // A bare word (`--set integrator.scheme=custom`) is taken as that string; anything else
        // that is not a TOML value is an error rather than a string the schema would misreport.
        Err(_) if is_bare_word(value.trim()) => toml::Value::String(value.trim().to_string()),
        Err(e) => {
            return Err(ScenarioError::Invalid {
                key: key.into(),
                message: format!(
                    "the value {value:?} is not a TOML value ({}); text goes in quotes: \"...\"",
                    e.message().trim()
                ),
            })
        }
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
