//! The scenario reference (`catenary-rt schema`, `docs/scenario-reference.md`) against the parser
//! and the validator it describes: every key a scenario holds is documented with a unit, and
//! every documented bound is the one validation enforces (a value just past it is rejected with
//! that key, the bound itself is not).

use catenary_core::scenario::builtin;
use catenary_core::scenario::schema::{reference, KeyReference};
use catenary_core::{Scenario, ScenarioError};
use serde_json::Value;

/// Built-in scenarios as JSON values, the resting pantograph case first (it holds most tables).
fn builtins() -> Vec<(&'static str, Value)> {
    let mut names = builtin::names();
    names.sort_by_key(|n| *n != "en50318-2002");
    names.into_iter().map(|n| (n, serde_json::to_value(builtin::load(n).unwrap()).unwrap())).collect()
}

/// Keys present in a scenario value, arrays of tables written `key[]`.
fn keys_of(value: &Value, prefix: &str, out: &mut Vec<String>) {
    if let Value::Object(map) = value {
        for (name, v) in map {
            let key = if prefix.is_empty() { name.clone() } else { format!("{prefix}.{name}") };
            out.push(key.clone());
            match v {
                Value::Object(_) => keys_of(v, &key, out),
                Value::Array(items) if items.iter().all(Value::is_object) && !items.is_empty() => {
                    for item in items {
                        keys_of(item, &format!("{key}[]"), out)
                    }
                }
                _ => {}
            }
        }
    }
}

/// The object holding `key` (its last part removed), entering item 0 of each `[]`.
fn parent_mut<'v>(root: &'v mut Value, key: &str) -> Option<(&'v mut serde_json::Map<String, Value>, String)> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut current = root;
    for part in &parts[..parts.len() - 1] {
        let (name, item) = match part.strip_suffix("[]") {
            Some(name) => (name, true),
            None => (*part, false),
        };
        current = current.get_mut(name)?;
        if item {
            current = current.get_mut(0)?;
        }
    }
    Some((current.as_object_mut()?, parts[parts.len() - 1].to_string()))
}

/// Settings a key is only read with (validation rejects it otherwise).
fn prepare(scenario: &mut Value, key: &str) {
    if key.starts_with("catenary.irregularity.") {
        scenario["catenary"]["irregularity"] = serde_json::json!({
            "spectrum": { "wavelengths": [50.0, 2.0], "densities": [1e-5, 1e-5], "seed": 1 },
            "hard_spots": [{ "position": 100.0, "mass": 1.0 }],
        });
    }
    if key.starts_with("catenary.stitch_wire.") {
        scenario["catenary"]["stitch_wire"] =
            serde_json::json!({ "length": 18.0, "tension": 3500.0, "mass_per_length": 0.31, "clamp_mass": 0.2 });
    }
    if key.starts_with("catenary.line.") {
        scenario["catenary"].as_object_mut().unwrap().remove("spans");
        scenario["catenary"]["line"] = serde_json::json!({ "spans": [{}, {}, {}] });
    }
    if key.starts_with("pantograph.trailing[") && scenario.get("pantograph").is_some() {
        let pantograph = scenario["pantograph"].as_object_mut().unwrap();
        pantograph.remove("count");
        pantograph.remove("spacing");
        pantograph.insert(
            "trailing".into(),
            serde_json::json!([{
                "distance": 50.0,
                "stages": [{ "mass": 7.2, "stiffness": 4200.0, "damping": 10.0 }],
                "static_uplift_force": 120.0,
                "aerodynamic_uplift": { "quadratic": 0.0, "linear": 0.0, "constant": 0.0 },
                "contact_stiffness": 50000.0,
            }]),
        );
    }
    if key == "catenary.droppers.compression_stiffness" {
        scenario["catenary"]["droppers"]["kind"] = "bilinear".into();
    }
    if key == "integrator.gamma" || key == "integrator.beta" {
        let integrator = scenario["integrator"].as_object_mut().unwrap();
        integrator.remove("spectral_radius");
        integrator.insert("scheme".into(), "custom".into());
        integrator.insert("gamma".into(), 0.5.into());
        integrator.insert("beta".into(), 0.25.into());
    }
}

fn holds(base: &Value, key: &str) -> bool {
    let mut scenario = base.clone();
    parent_mut(&mut scenario, key).is_some_and(|(parent, name)| parent.contains_key(&name))
}

/// The scenario with `key` set to `value`, validated; `None` when it does not hold the key's table.
fn with_value(base: &Value, key: &str, value: Value) -> Option<Result<Scenario, ScenarioError>> {
    let mut scenario = base.clone();
    prepare(&mut scenario, key);
    let (parent, name) = parent_mut(&mut scenario, key)?;
    parent.insert(name, value);
    Some(Scenario::from_json(&scenario.to_string()))
}

fn rejected_for(result: &Result<Scenario, ScenarioError>, key: &str) -> bool {
    let strip = |k: &str| {
        let mut out = String::new();
        let mut skipping = false;
        for c in k.chars() {
            match c {
                '[' => {
                    skipping = true;
                    out.push_str("[]")
                }
                ']' => skipping = false,
                _ if !skipping => out.push(c),
                _ => {}
            }
        }
        out
    };
    // Out of range, or (an integer below an unsigned type's 0) refused by the parser, naming the key.
    matches!(result, Err(ScenarioError::OutOfRange { key: k, .. } | ScenarioError::Invalid { key: k, .. }) if strip(k) == key)
}

fn numeric(row: &KeyReference) -> bool {
    row.kind == "number" || row.kind == "integer"
}

#[test]
fn every_key_has_a_meaning_and_every_number_a_unit() {
    let rows = reference();
    assert!(rows.len() > 60, "{} rows", rows.len());
    for row in &rows {
        assert!(!row.meaning.is_empty(), "{} has no meaning", row.key);
        if numeric(row) || row.kind == "array of numbers" {
            assert!(row.unit.is_some(), "{} has no unit", row.key);
        }
        if row.kind == "word" || row.kind == "array of words" {
            assert!(row.choices.len() >= 2 && row.choices.iter().all(|c| !c.meaning.is_empty()), "{}", row.key);
        }
    }
}

#[test]
fn every_key_of_every_builtin_is_documented() {
    let documented: Vec<String> = reference().into_iter().map(|r| r.key).collect();
    for (name, value) in builtins() {
        let mut keys = Vec::new();
        keys_of(&value, "", &mut keys);
        for key in keys {
            assert!(documented.contains(&key), "{name}: `{key}` is not in the reference");
        }
    }
}

#[test]
fn defaults_are_the_values_the_parser_fills_in() {
    // Remove each defaulted key from every built-in that has it: the parsed value must equal the
    // documented default. A built-in whose other keys rule the default out (the paper presets'
    // 40 m bare part and a 24 m default layer) is skipped for that key, but each key present in
    // some built-in must be checked in one.
    for row in reference().iter().filter(|r| r.default.is_some() && numeric(r)) {
        let default: f64 = row.default.as_ref().unwrap().parse().unwrap();
        let (mut present, mut checked) = (false, false);
        for (name, base) in builtins() {
            let mut scenario = base.clone();
            let Some((parent, field)) = parent_mut(&mut scenario, &row.key) else { continue };
            if parent.remove(&field).is_none() {
                continue;
            }
            present = true;
            let Ok(parsed) = Scenario::from_json(&scenario.to_string()) else { continue };
            let mut parsed = serde_json::to_value(parsed).unwrap();
            let (parent, field) = parent_mut(&mut parsed, &row.key).unwrap();
            assert_eq!(parent[&field].as_f64(), Some(default), "{name}: {}", row.key);
            checked = true;
        }
        assert!(checked || !present, "{}: no built-in takes its default", row.key);
    }
}

#[test]
fn documented_bounds_are_the_enforced_ones() {
    let cases = builtins();
    let mut checked = 0;
    for row in reference().iter().filter(|r| numeric(r)) {
        let integer = row.kind == "integer";
        let nudge = |v: f64| if integer { 1.0 } else { 1e-9_f64.max(v.abs() * 1e-9) };
        let json = |v: f64| if integer { Value::from(v as i64) } else { Value::from(v) };
        // (value, must be rejected for this key)
        let mut probes = Vec::new();
        if let Some(lo) = row.exclusive_minimum {
            probes.push((lo, true));
            probes.push((lo - nudge(lo), true));
        }
        if let Some(lo) = row.minimum {
            probes.push((lo, false));
            probes.push((lo - nudge(lo), true));
        }
        if let Some(hi) = row.maximum {
            probes.push((hi, false));
            probes.push((hi + nudge(hi), true));
        }
        for (value, must_reject) in probes {
            // The built-ins that give the key; when none does, those whose table could hold it.
            let giving: Vec<_> = cases.iter().filter(|(_, base)| holds(base, &row.key)).collect();
            let bases = if giving.is_empty() { cases.iter().collect() } else { giving };
            let results: Vec<_> =
                bases.iter().filter_map(|(_, base)| with_value(base, &row.key, json(value))).collect();
            assert!(!results.is_empty(), "no built-in scenario holds {}", row.key);
            if must_reject {
                // Out of range is out of range in every scenario.
                for r in &results {
                    assert!(
                        rejected_for(r, &row.key),
                        "{} = {value} accepted or rejected for another key: {r:?}",
                        row.key
                    );
                }
            } else {
                // The bound itself is allowed (in at least one scenario; other keys may then clash).
                assert!(
                    results.iter().any(|r| !rejected_for(r, &row.key)),
                    "{} = {value} (the documented bound) is rejected: {:?}",
                    row.key,
                    results[0]
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 80, "only {checked} probes");
}

#[test]
fn the_json_schema_is_draft_2020_12_and_closed() {
    let schema = catenary_core::scenario::schema::json_schema();
    assert_eq!(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
    assert_eq!(schema["additionalProperties"], false);
    for (name, def) in schema["$defs"].as_object().unwrap() {
        if def.get("properties").is_some() {
            assert_eq!(def["additionalProperties"], false, "{name} accepts unknown keys");
        }
    }
}
