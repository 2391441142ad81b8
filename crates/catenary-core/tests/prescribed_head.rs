//! A prescribed pantograph head (`pantograph.head = "prescribed"`, the FMU's and the C API's
//! co-simulation input) commanded along the head trajectory of the monolithic run must give the
//! monolithic run's contact force: the catenary then sees the same penalty force step by step.
//! The two solve different (but equivalent) systems, the chain's compliance inside or outside the
//! contact solve, so they agree to round-off, not bit for bit.

use catenary_core::run::build;
use catenary_core::scenario::{builtin, HeadDrive};
use catenary_core::Scenario;

fn scenario(name: &str, duration: f64) -> Scenario {
    let mut s = Scenario::from_toml(builtin::text(name).unwrap()).unwrap();
    s.integrator.duration = duration;
    s
}

/// Contact forces (N) of the monolithic run, and of the prescribed head commanded with the
/// monolithic head's displacement and velocity after each step.
fn monolithic_and_prescribed(name: &str, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let chain = scenario(name, steps as f64 * 1e-3);
    let mut prescribed = chain.clone();
    prescribed.pantograph.as_mut().unwrap().head = HeadDrive::Prescribed;
    let mut a = build(&chain).unwrap();
    let mut b = build(&prescribed).unwrap();
    let (mut fa, mut fb) = (Vec::new(), Vec::new());
    for _ in 0..steps {
        a.step().unwrap();
        let head = a.snapshot().dynamics().pantographs()[0].clone();
        b.set_head_motion(head.head_displacement(), head.head_velocity());
        b.step().unwrap();
        fa.push(a.contact_force());
        fb.push(b.contact_force());
    }
    (fa, fb)
}

fn assert_same_forces(name: &str, steps: usize) {
    let (fa, fb) = monolithic_and_prescribed(name, steps);
    let scale = fa.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    assert!(scale > 50.0, "{name}: the pantograph presses ({scale} N)");
    let worst = fa.iter().zip(&fb).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs())) / scale;
    eprintln!("{name}: largest difference {worst:.1e} of the largest force");
    // Round-off of ~1e3 steps of a 1e4-DOF solve, relative to the largest force: 1e-9 leaves
    // four orders of headroom over what we see (3e-14) and catches any missing term (the
    // head's compliance left in the contact solve would be a 1e-2 difference).
    for (i, (a, b)) in fa.iter().zip(&fb).enumerate() {
        assert!((a - b).abs() <= 1e-9 * scale, "{name}: step {i}: monolithic {a} N, prescribed head {b} N");
    }
}

#[test]
fn prescribed_head_reproduces_the_monolithic_contact_force_moving_frame() {
    assert_same_forces("en50318-2002-moving", 800);
}

#[test]
fn prescribed_head_reproduces_the_monolithic_contact_force_resting_frame() {
    assert_same_forces("en50318-2002", 400);
}

/// A head that rises away from the wire loses contact: the force is zero, not negative.
#[test]
fn prescribed_head_leaving_the_wire_loses_contact() {
    let mut s = scenario("en50318-2002-moving", 0.1);
    s.pantograph.as_mut().unwrap().head = HeadDrive::Prescribed;
    let mut sim = build(&s).unwrap();
    sim.set_head_motion(-0.05, 0.0);
    for _ in 0..20 {
        sim.step().unwrap();
    }
    assert_eq!(sim.contact_force(), 0.0);
}

#[test]
fn prescribed_head_needs_one_pantograph() {
    let mut s = scenario("en50318-2002", 0.1);
    let p = s.pantograph.as_mut().unwrap();
    p.head = HeadDrive::Prescribed;
    p.count = 2;
    p.spacing = 100.0;
    let text = toml::to_string(&s).unwrap();
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(err.contains("pantograph.count") && err.contains("prescribed"), "{err}");
}
