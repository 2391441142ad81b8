//! Runs the paper case's moving step in a loop for a profiler (`perf record` on this example).
//! Arguments: interior length (m, default 60), steps (default 40 000), element length (m, default 0.3).
//! Table I's domain ends (`END_KEYS` removed), the seed paper's model.
use catenary_core::moving::MovingSimulation;
use catenary_core::scenario::builtin;
use catenary_core::scenario::moving_frame::table_i_end_overrides;
use catenary_core::Scenario;

fn main() {
    let interior = std::env::args().nth(1).unwrap_or_else(|| "60.0".to_string());
    let element = std::env::args().nth(3).unwrap_or_else(|| "0.3".to_string());
    let mut o = table_i_end_overrides();
    o.extend([
        ("moving_frame.interior_length".to_string(), interior),
        ("mesh.target_element_length".to_string(), element),
        ("integrator.duration".to_string(), "1000.0".to_string()),
    ]);
    let s = Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap();
    let mut sim = MovingSimulation::from_scenario(&s).unwrap();
    if std::env::var_os("CATENARY_REFACTOR").is_some() {
        sim.set_solver(catenary_core::moving::MovingSolver::Refactor);
    }
    eprintln!(
        "local-solve halo: {:?} nodes; distinct node blocks of M, C, K: {:?}",
        sim.low_rank_halo(),
        sim.model().distinct_product_nodes()
    );
    if let Some(f) = sim.model().wire_factors() {
        eprintln!("distinct wire factor nodes: {} of {}", f.distinct_nodes(), f.node_count());
    }
    let t0 = std::time::Instant::now();
    let steps: usize = std::env::args().nth(2).map(|s| s.parse().expect("steps")).unwrap_or(40_000);
    for _ in 0..steps {
        sim.step().unwrap();
    }
    println!("{} DOF: {:.1} us per step", sim.model().dof_count(), t0.elapsed().as_secs_f64() * 1e6 / steps as f64);
}
