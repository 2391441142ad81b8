//! Time per moving-frame step: the paper case (Table I, one-span interior, 1444 DOF) and the
//! default three-span interior (3044 DOF), linear and slack droppers.

use catenary_core::moving::MovingSimulation;
use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use criterion::{criterion_group, criterion_main, Criterion};

fn scenario(name: &str, interior: &str) -> Scenario {
    let o = vec![
        ("moving_frame.interior_length".to_string(), interior.to_string()),
        ("integrator.duration".to_string(), "1000.0".to_string()),
    ];
    Scenario::from_toml_with_overrides(builtin::text(name).expect("built-in"), &o).expect("valid")
}

fn moving_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("moving_step");
    for (name, interior, label) in [
        ("paper-linear", "60.0", "paper_case_1444"),
        ("paper-linear", "180.0", "default_3044"),
        ("paper-nonlinear", "180.0", "default_slack_3044"),
    ] {
        let mut sim = MovingSimulation::from_scenario(&scenario(name, interior)).expect("model");
        for _ in 0..400 {
            sim.step().expect("warm-up");
        }
        group.bench_function(label, |b| b.iter(|| sim.step().expect("step")));
    }
    group.finish();
}

criterion_group!(benches, moving_step);
criterion_main!(benches);
