use catenary_core::run::Run;
use catenary_core::scenario::{builtin, Signal};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper-linear-resting".into());
    let dur = std::env::args().nth(2).unwrap_or("12".into());
    let text = builtin::text(&name).unwrap();
    let s = catenary_core::Scenario::from_toml_with_overrides(text, &[("integrator.duration".into(), dur)]).unwrap();
    let mut run = Run::new(&s).unwrap();
    let st = &run.simulation.model.statics;
    let mesh = run.simulation.model.mesh();
    println!("dof {} static iters {}", run.simulation.model.dof_count(), st.iterations);
    // carrier sag at mid-span of span 10
    let mid = mesh.node_at(630.0).unwrap();
    let mast = mesh.node_at(600.0).unwrap();
    println!(
        "carrier w mid {:.4} mast {:.5}; contact w at droppers:",
        st.displacement[4 * mid],
        st.displacement[4 * mast]
    );
    for k in 0..6 {
        let x = 605.0 + 10.0 * k as f64;
        let n = mesh.node_at(x).unwrap();
        print!("{:.4} ", st.displacement[4 * n + 2]);
    }
    println!();
    println!("dropper forces span 10: {:?}", &st.dropper_force[60..66]);
    let r = run.run_to_end();
    println!("{:?}", r);
    let stats = run.statistics();
    println!("{:?}", stats);
    let ch = run.recorder.channel(Signal::ContactPointDisplacement).unwrap();
    let v = &ch.values;
    let n = v.len();
    let (mn, mx) = v.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    println!("contact disp min {mn:.5} max {mx:.5} mean {:.5} last {:.5}", v.iter().sum::<f64>() / n as f64, v[n - 1]);
}
