//! Time per moving-frame step: the paper case (Table I, one-span interior, 1444 DOF) and the
//! default three-span interior (3044 DOF), linear and slack droppers, with the default low-rank
//! solver and, for the paper case, the block refactorisation it replaced (what the low-rank form
//! buys, docs/benchmarks/step-time.md).

use catenary_core::moving::{MovingSimulation, MovingSolver};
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
    for (name, interior, label, solver) in [
        ("paper-linear", "60.0", "paper_case_1444", MovingSolver::LowRank),
        ("paper-linear", "60.0", "paper_case_1444_refactor", MovingSolver::Refactor),
        ("paper-linear", "180.0", "default_3044", MovingSolver::LowRank),
        ("paper-nonlinear", "180.0", "default_slack_3044", MovingSolver::LowRank),
    ] {
        let mut sim = MovingSimulation::from_scenario(&scenario(name, interior)).expect("model");
        sim.set_solver(solver);
        for _ in 0..400 {
            sim.step().expect("warm-up");
        }
        group.bench_function(label, |b| b.iter(|| sim.step().expect("step")));
    }
    group.finish();
}

criterion_group!(benches, moving_step);
criterion_main!(benches);
