//! Median and p99 of the moving step (us) over a number of steps after warm-up, for comparing two
//! builds side by side (the same file builds against either commit).
//! Arguments: interior length (m), element length (m), steps, time step (s; default the
//! scenario's 2.5 ms). Table I's domain ends (`END_KEYS` removed: a uniform mesh). Prints one JSON
//! line.
use catenary_core::moving::MovingSimulation;
use catenary_core::scenario::builtin;
use catenary_core::scenario::moving_frame::table_i_end_overrides;
use catenary_core::Scenario;

fn main() {
    let arg = |i: usize, default: &str| std::env::args().nth(i).unwrap_or_else(|| default.to_string());
    let (interior, element) = (arg(1, "60.0"), arg(2, "0.3"));
    let steps: usize = arg(3, "20000").parse().expect("steps");
    let mut o = table_i_end_overrides();
    o.extend([
        ("moving_frame.interior_length".to_string(), interior.clone()),
        ("mesh.target_element_length".to_string(), element.clone()),
        ("integrator.duration".to_string(), "100000.0".to_string()),
    ]);
    if let Some(dt) = std::env::args().nth(4) {
        o.push(("integrator.time_step".to_string(), dt));
    }
    let s = Scenario::from_toml_with_overrides(builtin::text("paper-linear").unwrap(), &o).unwrap();
    let mut sim = MovingSimulation::from_scenario(&s).unwrap();
    for _ in 0..steps / 10 {
        sim.step().unwrap();
    }
    let mut times = Vec::with_capacity(steps);
    for _ in 0..steps {
        let t0 = std::time::Instant::now();
        sim.step().unwrap();
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    println!(
        "{{\"interior_m\": {interior}, \"element_m\": {element}, \"dof\": {}, \"steps\": {steps}, \"median_us\": {:.2}, \"p99_us\": {:.2}, \"p999_us\": {:.2}, \"max_us\": {:.2}}}",
        catenary_core::simulation::Simulation::dof_count(&sim),
        q(0.5),
        q(0.99),
        q(0.999),
        q(1.0)
    );
}
