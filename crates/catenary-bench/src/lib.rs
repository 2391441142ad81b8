//! Benchmark fixtures: the seed paper's scenarios at chosen sizes.

use catenary_core::resting::RestingSimulation;
use catenary_core::scenario::builtin;
use catenary_core::Scenario;

/// The paper's resting-frame scenario with `spans` spans, the load starting at the first mast.
pub fn paper_resting(name: &str, spans: usize) -> Scenario {
    let length = 60.0 * spans as f64;
    let overrides = vec![
        ("catenary.spans".to_string(), spans.to_string()),
        ("load.start_position".to_string(), "0.0".to_string()),
        ("integrator.duration".to_string(), format!("{}", 0.9 * length / 60.0)),
    ];
    Scenario::from_toml_with_overrides(builtin::text(name).expect("built-in"), &overrides).expect("valid")
}

/// A simulation advanced past its start-up so that the measured steps are typical.
pub fn warmed_up(scenario: &Scenario, steps: usize) -> RestingSimulation {
    let mut sim = RestingSimulation::from_scenario(scenario).expect("model builds");
    for _ in 0..steps {
        sim.step().expect("step");
    }
    sim
}
