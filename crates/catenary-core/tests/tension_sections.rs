//! Tension sections and overlaps in the resting frame: the stacked statics are each section's own,
//! the pantograph passes from one contact wire to the next with the force shared and its sum
//! continuous, the contact forces' work is the catenary's energy change through an overlap, and
//! bad lines are named errors.

mod common;
use catenary_core::integrate::newmark::quadratic_form;
use catenary_core::resting::RestingSimulation;
use catenary_core::simulation::{Observation, Simulation};
use catenary_core::{Scenario, ScenarioError};
use common::scenarios::paper;

const PRESET: &str = "en50318-2002-tension-sections";

#[test]
fn stacked_statics_are_each_sections_own() {
    // The sections meet only at the pantograph: the stacked static sag is, block by block, the
    // sag of each section solved alone as a [catenary.line] (the same design and solve).
    let s = paper(PRESET, &[("integrator.duration", "0.01")]);
    let model = catenary_core::resting::RestingModel::build(&s).unwrap();
    let sections = s.catenary.tension_sections.as_ref().unwrap();
    let mut offset = 0;
    for (k, section) in sections.iter().enumerate() {
        let cat = section.as_catenary(&s.catenary);
        let mesh = catenary_core::resting::RestingModel::section_mesh(&cat, s.mesh.target_element_length);
        let (structure, _, alone) = catenary_core::statics::static_line(&cat, mesh, true).unwrap();
        let n = structure.dof_count();
        assert_eq!(&model.statics().displacement[offset..offset + n], alone.displacement.as_slice(), "section {k}");
        offset += n;
    }
    assert_eq!(offset, model.structure().dof_count());
    // In the common frame (a section's height plus its anchors' 0.5 m), the wire in running is at
    // the running height where the design puts it: at the droppers of a running span (each
    // section's second span from its start), and, in an overlap's middle span, both wires at its
    // mid-span dropper, where the pantograph is handed over (390 m). The design hits its targets
    // at the droppers to the static solve's round-off.
    let height = |k: usize, x: f64| {
        let p = &model.tension_sections().sections[k];
        let mesh = model.mesh();
        let g = mesh.displacement_at(mesh.locate(p.unfolded_start + x - p.start), catenary_core::mesh::Wire::Contact);
        p.anchor_height + g.dot(&model.statics().displacement)
    };
    for (k, x) in [(0, 125.0), (0, 150.0), (1, 545.0), (1, 570.0), (2, 845.0), (0, 390.0), (1, 390.0)] {
        assert!(height(k, x).abs() < 1e-6, "section {k} at {x} m: {} m", height(k, x));
    }
    // Out of running the wire is above it: the leaving wire 0.05 m up at 405 m in the middle
    // span's second half, the entering one as high at 375 m (design targets 0.05 m).
    assert!((height(0, 405.0) - 0.05).abs() < 0.01, "{}", height(0, 405.0));
    assert!((height(1, 375.0) - 0.05).abs() < 0.01, "{}", height(1, 375.0));
}

/// Line position, each section's share and the total contact force (N) at every step to `until`
/// (s), and the raw force's minimum.
fn passage(s: &Scenario) -> (Vec<f64>, Vec<Vec<f64>>, Vec<f64>) {
    let mut sim = RestingSimulation::from_scenario(s).unwrap();
    let mut o = Observation::with_widths(sim.output_widths());
    let (mut x, mut shares, mut total) = (vec![], vec![], vec![]);
    while !sim.finished() {
        sim.step().unwrap();
        sim.observe(&mut o);
        x.push(o.pantograph_position);
        shares.push(o.contact_force_by_section.clone());
        total.push(o.contact_force[0]);
    }
    (x, shares, total)
}

#[test]
fn the_pantograph_passes_from_one_wire_to_the_next() {
    // From 120 m through the first overlap (300-480 m; the wires hand over at 390 m) to 500 m.
    let s = paper(PRESET, &[("integrator.duration", "4.56")]);
    let (x, shares, total) = passage(&s);
    let x = &x;
    let inside = |lo: f64, hi: f64| (0..x.len()).filter(move |&i| x[i] >= lo && x[i] < hi);
    for i in 0..x.len() {
        // The force is the sum of the shares (the head carries both contacts).
        let sum: f64 = shares[i].iter().sum();
        assert!((sum - total[i]).abs() <= 1e-9 * total[i].abs().max(1.0), "{} m: {sum} vs {}", x[i], total[i]);
        assert!(shares[i].iter().all(|&f| f >= 0.0), "{} m: a pull {:?}", x[i], shares[i]);
    }
    // Before the middle span only the first section's wire is touched, after it only the second's.
    assert!(inside(200.0, 360.0).all(|i| shares[i][1] == 0.0 && shares[i][2] == 0.0));
    assert!(inside(425.0, 500.0).all(|i| shares[i][0] == 0.0));
    // In the middle span both carry the head for a stretch: the transfer is shared, not a jump.
    let both = inside(360.0, 420.0).filter(|&i| shares[i][0] > 1.0 && shares[i][1] > 1.0).count();
    let step = s.load.speed * s.integrator.time_step;
    eprintln!("both wires in contact over {:.1} m", both as f64 * step);
    assert!(both as f64 * step > 10.0, "both wires carry the head over {} m only", both as f64 * step);
    // No contact lost through the overlap (the geometry holds the head at the running height):
    // the raw force stays above zero from the overlap's first support to its last.
    let lowest = inside(300.0, 480.0).map(|i| total[i]).fold(f64::INFINITY, f64::min);
    eprintln!("lowest contact force through the overlap {lowest:.1} N");
    assert!(lowest > 0.0, "contact lost in the overlap: {lowest} N");
    // The sum is continuous: its largest step-to-step change through the hand-over (370-410 m)
    // is of the order of the ones on the plain wire (240-300 m, dropper and support passings),
    // while a handover by switching wires would jump by the whole force (~100 N).
    let jump = |lo: f64, hi: f64| inside(lo, hi).skip(1).map(|i| (total[i] - total[i - 1]).abs()).fold(0.0, f64::max);
    let (handover, plain) = (jump(370.0, 410.0), jump(240.0, 300.0));
    eprintln!("largest force change per step: {handover:.2} N in the hand-over, {plain:.2} N on the plain wire");
    assert!(handover < 2.0 * plain && handover < 20.0, "{handover} N against {plain} N");
}

#[test]
fn contact_work_is_the_catenarys_energy_change_through_an_overlap() {
    // Damping off, linear (two-sided) droppers, the average-acceleration rule, and the head's
    // motion prescribed (raised 60 mm over 0.3 s, then held: about the uplift a 120 N pantograph
    // gives this wire, so it presses the wires through the hand-over): the catenary is a linear undamped system
    // driven by the contact forces f_n = sum_c g_c,n F_c,n. For it the trapezoidal rule keeps
    //   E_{n+1} - E_n = (f_n + f_{n+1}) / 2 . (u_{n+1} - u_n),  E = v M v / 2 + u K u / 2,
    // exactly in exact arithmetic (both wires' contacts included), so the work summed over the
    // passage equals the energy change to round-off: relative 1e-9 of the energy reached.
    let s = paper(
        PRESET,
        &[
            ("catenary.carrier_wire.damping", "0.0"),
            ("catenary.contact_wire.damping", "0.0"),
            ("catenary.carrier_wire.stiffness_damping", "0.0"),
            ("catenary.contact_wire.stiffness_damping", "0.0"),
            ("catenary.droppers.kind", "two_sided"),
            ("integrator.scheme", "average_acceleration"),
            ("integrator.spectral_radius", ""),
            ("pantograph.head", "prescribed"),
            ("load.start_position", "250.0"),
            ("integrator.duration", "2.2"),
        ],
    );
    let mut sim = RestingSimulation::from_scenario(&s).unwrap();
    let model = sim.model().clone();
    let k = model.stiffness_with_droppers(&model.statics().dropper_slack);
    let mass = model.structure().mass.clone();
    let energy = |u: &[f64], v: &[f64]| 0.5 * quadratic_form(&mass, v) + 0.5 * quadratic_form(&k, u);
    let load = |sim: &RestingSimulation| {
        let mut f = vec![0.0; model.dof_count()];
        for (g, force) in sim.wire_contacts() {
            g.scatter_add(force, &mut f);
        }
        f
    };
    let (mut f_old, mut u_old) = (load(&sim), sim.state().dynamics().displacement().to_vec());
    let e0 = energy(&u_old, sim.state().dynamics().velocity());
    let (mut work, mut largest, mut shared) = (0.0, 0.0_f64, 0);
    let dt = s.integrator.time_step;
    while !sim.finished() {
        let t = (sim.step_index() + 1) as f64 * dt;
        let (rise, rate) = if t < 0.3 { (0.06 * t / 0.3, 0.2) } else { (0.06, 0.0) };
        sim.set_head_motion(rise, rate);
        sim.step().unwrap();
        let (f, u) = (load(&sim), sim.state().dynamics().displacement().to_vec());
        work += (0..f.len()).map(|i| 0.5 * (f_old[i] + f[i]) * (u[i] - u_old[i])).sum::<f64>();
        largest = largest.max((energy(&u, sim.state().dynamics().velocity()) - e0).abs());
        shared += (sim.wire_contacts().filter(|c| c.1 > 0.0).count() > 1) as usize;
        (f_old, u_old) = (f, u);
    }
    let change = energy(&u_old, sim.state().dynamics().velocity()) - e0;
    eprintln!("work {work:.6e} J, energy change {change:.6e} J, both wires in contact for {shared} steps");
    assert!(shared > 100, "the passage must cross the hand-over: {shared} shared steps");
    assert!((work - change).abs() <= 1e-9 * largest, "work {work} J against the energy change {change} J");
}

#[test]
fn bad_tension_sections_are_named() {
    let expect = |frame: &str, extra: &[(&str, &str)], key: &str, says: &str| {
        let o: Vec<(String, String)> = extra.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        let text = catenary_core::scenario::builtin::text(frame).unwrap();
        let err = Scenario::from_toml_with_overrides(text, &o).unwrap_err();
        let named = err.key() == key;
        assert!(named && err.to_string().contains(says), "{extra:?}: {err}");
    };
    let spans = "[{}, {}, {}, {}, {}, {}]";
    let two = |second: f64| {
        format!("[{{ start = 0.0, anchor_height = 0.5, spans = {spans} }}, {{ start = {second}, anchor_height = 0.5, spans = {spans} }}]")
    };
    // No room: an overlap shorter than a span, or a gap between the sections.
    expect(PRESET, &[("catenary.tension_sections", &two(330.0))], "catenary.tension_sections[1].start", "room");
    expect(PRESET, &[("catenary.tension_sections", &two(400.0))], "catenary.tension_sections[1].start", "inside");
    // A third section reaching into the first: three wires at one point.
    let three = format!(
        "[{{ start = 0.0, anchor_height = 0.5, spans = {spans} }}, {{ start = 180.0, anchor_height = 0.5, spans = {spans} }}, \
         {{ start = 300.0, anchor_height = 0.5, spans = {spans} }}]"
    );
    expect(PRESET, &[("catenary.tension_sections", &three)], "catenary.tension_sections[2].start", "at most two");
    // The pantograph must start under one wire.
    expect(PRESET, &[("load.start_position", "400.0")], "load.start_position", "in an overlap");
    // An anchor below the running height, a height at the anchor, a section's own bad span.
    let low = format!("[{{ start = 0.0, anchor_height = 0.0, spans = {spans} }}, {{ start = 240.0, anchor_height = 0.5, spans = {spans} }}]");
    expect(PRESET, &[("catenary.tension_sections", &low)], "catenary.tension_sections[0].anchor_height", "0.05");
    let at_anchor = format!("[{{ start = 0.0, anchor_height = 0.5, spans = [{{ contact_wire_height = 0.1 }}, {{}}] }}, {{ start = 30.0, anchor_height = 0.5, spans = {spans} }}]");
    expect(
        PRESET,
        &[("catenary.tension_sections", &at_anchor)],
        "catenary.tension_sections[0].spans[0].contact_wire_height",
        "anchor",
    );
    let short = format!("[{{ start = 0.0, anchor_height = 0.5, spans = [{{}}, {{ length = 0.5 }}] }}, {{ start = 30.0, anchor_height = 0.5, spans = {spans} }}]");
    expect(PRESET, &[("catenary.tension_sections", &short)], "catenary.tension_sections[0].spans[1].length", "");
    // A prescribed force instead of a pantograph: which wire would it push?
    let err = Scenario::from_toml_with_overrides(
        catenary_core::scenario::builtin::text(PRESET).unwrap(),
        &[("pantograph".to_string(), "".to_string()), ("load.force".to_string(), "100.0".to_string())],
    )
    .unwrap_err();
    assert!(err.key() == "catenary.tension_sections" && err.to_string().contains("[pantograph]"), "{err}");
    // Not beside spans, nor in the moving frame (yet).
    expect(PRESET, &[("catenary.spans", "10")], "catenary.spans", "not with catenary.tension_sections");
    let o = vec![("catenary.tension_sections".to_string(), two(240.0))];
    let text = catenary_core::scenario::builtin::text("en50318-2002-moving").unwrap();
    let err = Scenario::from_toml_with_overrides(text, &o).unwrap_err();
    assert!(matches!(&err, ScenarioError::Inconsistent { key, .. } if key == "catenary.tension_sections"), "{err}");
    assert!(err.to_string().contains("moving frame"), "{err}");
}
