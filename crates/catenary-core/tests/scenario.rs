//! Bad scenario input: each class gives its typed error naming the key, the value and what is allowed.

use catenary_core::scenario::builtin;
use catenary_core::{Scenario, ScenarioError};

fn with(overrides: &[(&str, &str)]) -> Result<Scenario, ScenarioError> {
    let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Scenario::from_toml_with_overrides(builtin::text("paper-linear-resting").unwrap(), &o)
}

fn expect(overrides: &[(&str, &str)], key: &str, message_part: &str) {
    let err = with(overrides).expect_err("must be rejected");
    assert_eq!(err.key(), key, "{err}");
    let text = err.to_string();
    assert!(text.contains(message_part), "`{text}` lacks `{message_part}`");
}

#[test]
fn every_builtin_parses_and_round_trips() {
    for name in builtin::names() {
        let s = builtin::load(name).unwrap();
        assert_eq!(s.name, name);
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s, "{name} round trip");
    }
}

#[test]
fn unknown_key_names_its_path() {
    expect(&[("catenary.contact_wire.tensoin", "2e4")], "catenary.contact_wire.tensoin", "unknown field");
}

#[test]
fn wrong_type_names_its_path() {
    expect(&[("catenary.contact_wire.tension", "\"high\"")], "catenary.contact_wire.tension", "invalid type");
}

#[test]
fn missing_key_names_its_table() {
    let text = builtin::text("paper-linear-resting")
        .unwrap()
        .replace("tension = 15000.0           # N\ndamping = 0.2", "damping = 0.2");
    let err = Scenario::from_toml(&text).unwrap_err();
    assert_eq!(err.key(), "catenary.contact_wire", "{err}");
    assert!(err.to_string().contains("missing field `tension`"), "{err}");
}

#[test]
fn syntax_error_is_reported_with_position() {
    let err = Scenario::from_toml("frame = \"resting\"\n[catenary\n").unwrap_err();
    assert!(err.to_string().contains("line 2"), "{err}");
}

#[test]
fn non_physical_values_name_key_value_and_range() {
    expect(
        &[("catenary.carrier_wire.mass_per_length", "-0.6")],
        "catenary.carrier_wire.mass_per_length",
        "= -0.6 is out of range: allowed 0.001 ..= 1000 kg/m",
    );
    expect(&[("catenary.contact_wire.tension", "-15000")], "catenary.contact_wire.tension", "> 0 N");
    expect(&[("integrator.time_step", "0")], "integrator.time_step", "= 0 is out of range");
    expect(&[("integrator.time_step", "-0.001")], "integrator.time_step", "= -0.001");
    expect(&[("catenary.droppers.stiffness", "nan")], "catenary.droppers.stiffness", "NaN");
    expect(
        &[("mesh.target_element_length", "6.0")],
        "mesh.target_element_length",
        "<= the smallest dropper spacing 5 m",
    );
    expect(
        &[
            ("catenary.droppers.positions", "[5.0, 15.0, 14.0]"),
            ("catenary.droppers.unstretched_lengths", "[0.8, 0.6, 0.6]"),
        ],
        "catenary.droppers.positions[2]",
        "strictly increasing",
    );
    expect(
        &[("catenary.droppers.unstretched_lengths", "[0.8]")],
        "catenary.droppers.unstretched_lengths",
        "has 1 entries",
    );
    expect(&[("integrator.duration", "40")], "integrator.duration", "the load must stay on the 2040 m section");
    expect(
        &[("integrator.scheme", "\"custom\""), ("integrator.gamma", "0.4"), ("integrator.beta", "0.25")],
        "integrator.gamma",
        "0.5 ..= 1",
    );
    expect(&[("integrator.gamma", "0.6")], "integrator", "only read with scheme = \"custom\"");
    expect(
        &[("outputs.sample_interval", "0.003")],
        "outputs.sample_interval",
        "whole multiple of the time step 0.0025 s",
    );
    expect(&[("frame", "\"flying\"")], "frame", "unknown variant `flying`");
}

#[test]
fn unknown_builtin_lists_the_available_ones() {
    let err = builtin::load("paper-linaer").unwrap_err();
    assert!(err.to_string().contains("paper-linear-resting"), "{err}");
}

#[test]
fn an_empty_override_removes_the_key() {
    let text = builtin::text("paper-linear").unwrap();
    let o = |k: &str, v: &str| (k.to_string(), v.to_string());
    let s = Scenario::from_toml_with_overrides(
        text,
        &[o("integrator.scheme", "average_acceleration"), o("integrator.spectral_radius", "")],
    )
    .unwrap();
    assert_eq!(s.integrator.spectral_radius, None);
    let err = Scenario::from_toml_with_overrides(text, &[o("integrator.scheme", "average_acceleration")]).unwrap_err();
    assert_eq!(err.key(), "integrator.spectral_radius");
}

#[test]
fn the_end_keys_removed_give_table_i_ends() {
    use catenary_core::scenario::moving_frame::END_KEYS;
    // Every [moving_frame] key but the interior's length, as serialised (the optional element
    // length set so that it is written): a key added to the spec and not to END_KEYS would keep a
    // preset's value in the Table I comparisons.
    let mut s = Scenario::from_toml(builtin::text("paper-linear").unwrap()).unwrap();
    s.moving_frame.as_mut().unwrap().sponge_element_length = Some(0.5);
    let table: toml::Table = toml::from_str(&s.to_toml()).unwrap();
    let mut keys: Vec<String> =
        table["moving_frame"].as_table().unwrap().keys().map(|k| format!("moving_frame.{k}")).collect();
    keys.retain(|k| k != "moving_frame.interior_length");
    keys.sort();
    let mut expected: Vec<String> = END_KEYS.iter().map(|k| k.to_string()).collect();
    expected.sort();
    assert_eq!(keys, expected);
    // Removed, they are the schema's defaults: Table I's 24 m pair, no coarse or bare part.
    let o = catenary_core::scenario::moving_frame::table_i_end_overrides();
    let t = Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap();
    let m = t.moving_frame.unwrap();
    assert_eq!((m.sponge_length, m.sponge_element_length, m.bare_length, m.fade_length), (24.0, None, 0.0, 6.0));
    assert_eq!((m.trailing_sponge_damping, m.leading_sponge_damping), (40.0, 90.0));
}

#[test]
fn an_override_that_is_not_toml_is_an_error_not_a_string() {
    // `6O` (letter O) would otherwise reach the schema as the string "6O".
    expect(&[("catenary.span_length", "6O")], "catenary.span_length", "not a TOML value");
    expect(&[("name", "two words")], "name", "text goes in quotes");
    // A bare word is the string it spells: the names of choices.
    let s = with(&[("integrator.scheme", "damped")]).unwrap();
    assert_eq!(s.integrator.scheme, catenary_core::scenario::Scheme::Damped);
}

#[test]
fn json_values_become_toml_override_text() {
    use catenary_core::scenario::toml_value_from_json;
    assert_eq!(toml_value_from_json("2.5").unwrap(), "2.5");
    assert_eq!(toml_value_from_json(r#""a \"b\"""#).unwrap(), r#"'a "b"'"#);
    let table = toml_value_from_json(r#"{"mass": 0.5, "stiffness": 0}"#).unwrap();
    let parsed: toml::Table = toml::from_str(&format!("v = {table}")).unwrap();
    assert_eq!(parsed["v"]["mass"].as_float(), Some(0.5));
    assert!(toml_value_from_json("null").is_err());
}

#[test]
fn physically_absurd_values_name_the_key_and_the_physics() {
    // A dropper as long as the encumbrance (1 m) or longer hangs the contact wire below its supports.
    expect(
        &[("catenary.droppers.unstretched_lengths", "[1.0, 0.625, 0.515, 0.515, 0.625, 0.845]")],
        "catenary.droppers.unstretched_lengths[0]",
        "< catenary.encumbrance = 1 m",
    );
    // 0.625 s (37.5 m a step at 60 m/s) cannot resolve the contact force's 20 Hz band.
    expect(
        &[("integrator.time_step", "0.625")],
        "integrator.time_step",
        "allowed 1e-7 ..= 0.01 s (five steps a period",
    );
    // Within it, droppers 0.5 m apart at 100 m/s still pass between 10 ms steps (1 m a step).
    expect(
        &[
            ("catenary.droppers.positions", "[5.0, 5.5, 25.0, 35.0, 45.0, 55.0]"),
            ("load.speed", "100.0"),
            ("integrator.time_step", "0.01"),
        ],
        "integrator.time_step",
        "a step moves 1.000 m, more than the smallest dropper spacing 0.5 m",
    );
    // A bending stiffness that leaves the static stiffness singular to round-off.
    expect(
        &[("catenary.carrier_wire.bending_stiffness", "1e30")],
        "catenary.carrier_wire.bending_stiffness",
        "allowed 0 ..= 1e6 N m^2",
    );
}

#[test]
fn the_moving_frames_parts_are_blamed_for_themselves() {
    let moving = |overrides: &[(&str, &str)]| {
        let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap_err()
    };
    // The element, not the interior it is too long for.
    assert_eq!(moving(&[("mesh.target_element_length", "100")]).key(), "mesh.target_element_length");
    // No layer: the layer's length, not the bare part it can no longer hold.
    let err = moving(&[("moving_frame.sponge_length", "0")]);
    assert_eq!(err.key(), "moving_frame.sponge_length", "{err}");
    assert!(err.to_string().contains("bare_length = 40 m"), "{err}");
}
