//! Median, p99 and p99.9 of one step (us) of any built-in scenario through `run::build` (either frame),
//! for comparing two builds side by side: the same file builds against any commit that has
//! `run::build` and the `Simulation` trait.
//! Arguments: built-in name, steps, then `key=value` overrides, and `observe` to time each step
//! with the contact point's observation after it (what a co-simulation period reads). Prints one
//! JSON line.
use catenary_core::run::build;
use catenary_core::scenario::builtin;
use catenary_core::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("paper-linear", String::as_str);
    let steps: usize = args.get(2).map_or("20000", String::as_str).parse().expect("steps");
    let observe = args.iter().skip(3).any(|a| a == "observe");
    let overrides: Vec<(String, String)> = args[3.min(args.len())..]
        .iter()
        .filter(|a| *a != "observe")
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect("key=value");
            (k.to_string(), v.to_string())
        })
        .collect();
    let s = Scenario::from_toml_with_overrides(builtin::text(name).expect("built-in"), &overrides).expect("valid");
    let mut sim = build(&s).expect("model builds");
    for _ in 0..steps / 10 {
        sim.step().expect("step");
    }
    let mut times = Vec::with_capacity(steps);
    let mut observation = catenary_core::simulation::Observation::with_widths(sim.output_widths());
    for _ in 0..steps {
        let t0 = std::time::Instant::now();
        sim.step().expect("step");
        if observe {
            sim.observe_contact_point(&mut observation);
        }
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    println!(
        "{{\"scenario\": \"{name}\", \"dof\": {}, \"steps\": {steps}, \"median_us\": {:.2}, \"p99_us\": {:.2}, \"p999_us\": {:.2}}}",
        sim.dof_count(),
        q(0.5),
        q(0.99),
        q(0.999)
    );
}
