//! Scenario helpers: the built-in paper scenarios with overrides.
#![allow(dead_code)]

use catenary_core::scenario::builtin;
use catenary_core::Scenario;

/// A built-in scenario with `key = value` overrides (values in TOML syntax).
pub fn paper(name: &str, overrides: &[(&str, &str)]) -> Scenario {
    let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Scenario::from_toml_with_overrides(builtin::text(name).unwrap(), &o).unwrap()
}

/// A short section of the paper catenary for fast tests: 5 spans, load from the 2nd mast, 2 s.
pub fn short_paper(name: &str, extra: &[(&str, &str)]) -> Scenario {
    let mut o = vec![("catenary.spans", "5"), ("load.start_position", "60.0"), ("integrator.duration", "2.0")];
    o.extend_from_slice(extra);
    paper(name, &o)
}
