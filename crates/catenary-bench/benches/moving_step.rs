//! Time per moving-frame step: the paper presets as shipped (one-span interior with 120 m
//! absorbing layers, 2724 DOF), the seed paper's own model (Table I's 24 m layers, one-span
//! interior, 1444 DOF) and three spans with Table I's layers (3044 DOF, the presets' default
//! before their long layers), linear and slack droppers, with the default low-rank solver and,
//! for the paper case, the block refactorisation it replaced (what the low-rank form buys,
//! docs/benchmarks/step-time.md).

use catenary_core::moving::{MovingSimulation, MovingSolver};
use catenary_core::scenario::builtin;
use catenary_core::scenario::moving_frame::table_i_end_overrides;
use catenary_core::Scenario;
use criterion::{criterion_group, criterion_main, Criterion};

/// The preset with Table I's ends (`table_i_end_overrides`) and `interior` m of interior, or as shipped.
fn scenario(name: &str, table_i_interior: Option<&str>) -> Scenario {
    let mut o = vec![("integrator.duration".to_string(), "1000.0".to_string())];
    if let Some(interior) = table_i_interior {
        o.extend(table_i_end_overrides());
        o.push(("moving_frame.interior_length".to_string(), interior.to_string()));
    }
    Scenario::from_toml_with_overrides(builtin::text(name).expect("built-in"), &o).expect("valid")
}

fn moving_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("moving_step");
    for (name, table_i_interior, label, solver) in [
        ("paper-linear", None, "default_2724", MovingSolver::LowRank),
        ("paper-nonlinear", None, "default_slack_2724", MovingSolver::LowRank),
        ("paper-linear", Some("60.0"), "paper_case_1444", MovingSolver::LowRank),
        ("paper-linear", Some("60.0"), "paper_case_1444_refactor", MovingSolver::Refactor),
        ("paper-linear", Some("180.0"), "three_spans_3044", MovingSolver::LowRank),
        ("paper-nonlinear", Some("180.0"), "three_spans_slack_3044", MovingSolver::LowRank),
    ] {
        let mut sim = MovingSimulation::from_scenario(&scenario(name, table_i_interior)).expect("model");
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
