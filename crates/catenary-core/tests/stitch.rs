//! Stitch wires: static equilibrium against an independent key-point computation of the three
//! strings written here, the elasticity's uniformity with and without them, and named errors.

mod common;
use catenary_core::elasticity::{static_elasticity, ElasticityRequest};
use catenary_core::mesh::Wire;
use catenary_core::scenario::load::GRAVITY;
use catenary_core::statics::static_line;
use catenary_core::{Scenario, ScenarioError};
use nalgebra::{DMatrix, DVector};

const CARRIER: (f64, f64) = (1.08, 21000.0); // kg/m, N
const CONTACT: (f64, f64) = (1.08, 27000.0);
const STITCH: (f64, f64, f64) = (0.31, 3500.0, 18.0); // kg/m, N, m
const STITCH_CLAMP: f64 = 0.2; // kg
const MAST: f64 = 5.0e5; // N/m
const ARM: f64 = 2000.0; // N/m
const ENCUMBRANCE: f64 = 1.6; // m
const DROPPER_CLAMPS: (f64, f64) = (0.2, 0.15); // kg, on the upper wire and on the contact wire
const DROPPER_MASS: f64 = 0.08; // kg/m, half of each dropper at either end

/// A Re330-like line of four 65 m spans (strings: bending stiffness 0.01 N m^2), seven droppers a
/// span, the outer two within the 18 m stitch wires' reach; two-sided droppers, a level wire.
fn stitched(element_length: f64, stitch: bool) -> Scenario {
    let stitch = if stitch {
        format!(
            "stitch_wire = {{ length = {}, tension = {}, mass_per_length = {}, clamp_mass = {STITCH_CLAMP} }}",
            STITCH.2, STITCH.1, STITCH.0
        )
    } else {
        String::new()
    };
    let text = format!(
        r#"
frame = "resting"
[catenary]
span_length = 65.0
spans = 4
encumbrance = {ENCUMBRANCE}
carrier_wire = {{ mass_per_length = {}, bending_stiffness = 0.01, tension = {}, damping = 0.0 }}
contact_wire = {{ mass_per_length = {}, bending_stiffness = 0.01, tension = {}, damping = 0.0 }}
masts = {{ stiffness = {MAST} }}
steady_arm = {{ mass = 0.0, stiffness = {ARM} }}
{stitch}
[catenary.droppers]
positions = [4.5, 11.5, 22.0, 32.5, 43.0, 53.5, 60.5]
stiffness = 1.0e5
kind = "two_sided"
pre_sag = 0.0
clamp_mass_carrier = {}
clamp_mass_contact = {}
mass_per_length = {DROPPER_MASS}
{}"#,
        CARRIER.0,
        CARRIER.1,
        CONTACT.0,
        CONTACT.1,
        DROPPER_CLAMPS.0,
        DROPPER_CLAMPS.1,
        common::scenarios::prescribed_force_tables(element_length, 10.0, 0.5)
    );
    Scenario::from_toml(&text).unwrap()
}

/// Heights (m) of the messenger and the contact wire at `points`, the stitch wires' nodes, and
/// the dropper tensions (N).
struct Strings {
    carrier: Vec<f64>,
    contact: Vec<f64>,
    stitch: Vec<f64>,
    tension: Vec<f64>,
}

/// The exact key-point equilibrium of three kinds of string (as in tests/line.rs: exact because
/// the segments between point forces are parabolas): messenger and contact wire on `points`
/// (masts, droppers, clamps), each stitch wire on its own nodes, its ends the messenger's
/// unknowns at the clamps. `droppers`: (position, l0, kd, stitch node or None).
fn strings(
    points: &[f64],
    masts: &[f64],
    stitch_nodes: &[f64],
    droppers: &[(f64, f64, f64, Option<usize>)],
) -> Strings {
    let n = points.len();
    let ns = stitch_nodes.len();
    let at = |x: f64| points.iter().position(|&p| (p - x).abs() < 1e-6).unwrap();
    let (m, c, s) = (|i: usize| i, |i: usize| n + i, |k: usize| 2 * n + k);
    let mut a = DMatrix::<f64>::zeros(2 * n + ns, 2 * n + ns);
    let mut f = DVector::<f64>::zeros(2 * n + ns);
    let segment = |a: &mut DMatrix<f64>, f: &mut DVector<f64>, i: usize, j: usize, t: f64, q: f64, l: f64| {
        a[(i, i)] += t / l;
        a[(j, j)] += t / l;
        a[(i, j)] -= t / l;
        a[(j, i)] -= t / l;
        f[i] -= q * l / 2.0;
        f[j] -= q * l / 2.0;
    };
    for w in 0..n - 1 {
        let l = points[w + 1] - points[w];
        segment(&mut a, &mut f, m(w), m(w + 1), CARRIER.1, CARRIER.0 * GRAVITY, l);
        segment(&mut a, &mut f, c(w), c(w + 1), CONTACT.1, CONTACT.0 * GRAVITY, l);
    }
    // Each stitch wire: the nodes of one support (within 9 m of it), ends at the clamps.
    for &mast in &masts[1..masts.len() - 1] {
        let (ca, cb) = (mast - STITCH.2 / 2.0, mast + STITCH.2 / 2.0);
        let mine: Vec<usize> = (0..ns).filter(|&k| (stitch_nodes[k] - mast).abs() < STITCH.2 / 2.0).collect();
        let mut chain: Vec<(f64, usize)> = vec![(ca, m(at(ca)))];
        chain.extend(mine.iter().map(|&k| (stitch_nodes[k], s(k))));
        chain.push((cb, m(at(cb))));
        for pair in chain.windows(2) {
            segment(&mut a, &mut f, pair[0].1, pair[1].1, STITCH.1, STITCH.0 * GRAVITY, pair[1].0 - pair[0].0);
        }
        f[m(at(ca))] -= STITCH_CLAMP * GRAVITY;
        f[m(at(cb))] -= STITCH_CLAMP * GRAVITY;
    }
    for &x in masts {
        a[(m(at(x)), m(at(x)))] += MAST;
        a[(c(at(x)), c(at(x)))] += ARM;
    }
    let upper = |d: &(f64, f64, f64, Option<usize>)| d.3.map_or(m(at(d.0)), s);
    for d in droppers {
        let (u, lower) = (upper(d), c(at(d.0)));
        // Its clamps' weights: the upper one on the wire it hangs from.
        f[u] -= (DROPPER_CLAMPS.0 + 0.5 * DROPPER_MASS * d.1) * GRAVITY;
        f[lower] -= (DROPPER_CLAMPS.1 + 0.5 * DROPPER_MASS * d.1) * GRAVITY;
        for (row, sign) in [(u, 1.0), (lower, -1.0)] {
            a[(row, u)] += sign * d.2;
            a[(row, lower)] -= sign * d.2;
            f[row] -= sign * d.2 * (ENCUMBRANCE - d.1);
        }
    }
    for r in [m(0), m(n - 1), c(0), c(n - 1)] {
        a.row_mut(r).fill(0.0);
        a[(r, r)] = 1.0;
        f[r] = 0.0;
    }
    let w = a.lu().solve(&f).unwrap();
    Strings {
        carrier: (0..n).map(|i| w[m(i)]).collect(),
        contact: (0..n).map(|i| w[c(i)]).collect(),
        stitch: (0..ns).map(|k| w[s(k)]).collect(),
        tension: droppers.iter().map(|d| d.2 * (ENCUMBRANCE + w[upper(d)] - w[c(at(d.0))] - d.1)).collect(),
    }
}

/// The finite-element statics and the strings with its designed lengths: (fe, exact).
fn compare(element_length: f64) -> (Strings, Strings) {
    let s = stitched(element_length, true);
    let cat = &s.catenary;
    let mesh = catenary_core::resting::RestingModel::mesh_for(&s);
    let (structure, _, statics) = static_line(cat, mesh, true).unwrap();
    let st = &structure.stitch;
    let masts = structure.mast_positions.clone();
    let mut points: Vec<f64> = masts.clone();
    points.extend(structure.droppers.iter().map(|d| d.position));
    for &x in &masts[1..masts.len() - 1] {
        points.extend([x - STITCH.2 / 2.0, x + STITCH.2 / 2.0]);
    }
    points.sort_by(f64::total_cmp);
    let droppers: Vec<_> = structure
        .droppers
        .iter()
        .enumerate()
        .map(|(i, d)| (d.position, statics.unstretched_length[i], statics.dropper_stiffness[i], st.dropper_node[i]))
        .collect();
    let exact = strings(&points, &masts, &st.nodes, &droppers);
    let n = structure.dof_count();
    let q = &statics.displacement;
    let at = |wire, x: f64| structure.mesh.displacement_at(structure.mesh.locate(x), wire).dot(q);
    let fe = Strings {
        carrier: points.iter().map(|&x| at(Wire::Carrier, x)).collect(),
        contact: points.iter().map(|&x| at(Wire::Contact, x)).collect(),
        stitch: (0..st.node_count()).map(|k| q[n + k]).collect(),
        tension: statics.dropper_force.clone(),
    };
    (fe, exact)
}

fn errors(fe: &Strings, exact: &Strings) -> (Vec<f64>, f64) {
    let pairs = [(&fe.carrier, &exact.carrier), (&fe.contact, &exact.contact), (&fe.stitch, &exact.stitch)];
    let heights = pairs.iter().flat_map(|(a, b)| a.iter().zip(b.iter()).map(|(x, y)| x - y)).collect();
    let tension = fe.tension.iter().zip(&exact.tension).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    (heights, tension)
}

#[test]
fn stitch_wire_statics_meet_the_three_string_equilibrium() {
    let (coarse, coarse_exact) = compare(0.25);
    let (fine, fine_exact) = compare(0.125);
    let (e_coarse, t_coarse) = errors(&coarse, &coarse_exact);
    let (e_fine, t_fine) = errors(&fine, &fine_exact);
    let worst = |e: &[f64]| e.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let (h_coarse, h_fine) = (worst(&e_coarse), worst(&e_fine));
    let residual = e_coarse.iter().zip(&e_fine).map(|(c, f)| (2.0 * f - c).abs()).fold(0.0, f64::max);
    let sag = worst(&coarse_exact.stitch);
    eprintln!(
        "stitch sag at its nodes up to {sag:.3} m; h 0.25 m: {h_coarse:.3e} m, {t_coarse:.3e} N; h 0.125 m: \
         {h_fine:.3e} m, {t_fine:.3e} N; Richardson residual {residual:.3e} m"
    );
    // As for the line of spans (tests/line.rs): the C1 wire elements round the kinks, an error
    // first order in the element length; the stitch wire's own linear elements are exact at its
    // nodes. Bounds: 2 mm and 2 N at 0.25 m, halving (1.8 .. 2.2), Richardson to 0.5 %.
    assert!(h_coarse < 2e-3 && t_coarse < 2.0, "{h_coarse} m, {t_coarse} N");
    assert!((1.8..2.2).contains(&(h_coarse / h_fine)), "ratio {}", h_coarse / h_fine);
    assert!(residual < 5e-3 * h_coarse, "Richardson residual {residual} m");
    assert!(!coarse.stitch.is_empty() && sag > 0.01, "the stitch wires carry their droppers: {sag} m");
}

#[test]
fn a_stitch_wire_evens_the_elasticity() {
    let request = ElasticityRequest { uplift_force: 100.0, spans: 2, spacing: 0.5 };
    let plain = static_elasticity(&stitched(0.25, false), &request).unwrap();
    let with = static_elasticity(&stitched(0.25, true), &request).unwrap();
    eprintln!(
        "uniformity without stitch {:.1} % (max {:.3}, min {:.3} mm/N), with {:.1} % (max {:.3}, min {:.3} mm/N)",
        100.0 * plain.uniformity(),
        1e3 * plain.maximum(),
        1e3 * plain.minimum(),
        100.0 * with.uniformity(),
        1e3 * with.maximum(),
        1e3 * with.minimum()
    );
    // The stitch wire softens the line at its supports, where it is stiffest: the minimum rises
    // and the uniformity coefficient falls (the reason lines have them).
    assert!(with.minimum() > 1.2 * plain.minimum(), "{} {}", with.minimum(), plain.minimum());
    assert!(with.uniformity() < plain.uniformity() - 0.05, "{} {}", with.uniformity(), plain.uniformity());
}

/// The stitched line with overrides (TOML values).
fn stitched_with(element_length: f64, overrides: &[(&str, &str)]) -> Scenario {
    let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Scenario::from_toml_with_overrides(&stitched(element_length, true).to_toml(), &o).unwrap()
}

/// Energy of the dynamic part: `v M v / 2 + u K u / 2` over the wires, droppers and stitch
/// wires, assembled here from the model's parts.
fn energy(model: &catenary_core::resting::RestingModel, u: &[f64], v: &[f64]) -> f64 {
    let s = model.structure();
    let n = s.dof_count();
    let quadratic = |m: &catenary_core::linalg::BandedMatrix, x: &[f64]| {
        let mut y = vec![0.0; n];
        m.mul_vec(&x[..n], &mut y);
        y.iter().zip(&x[..n]).map(|(a, b)| a * b).sum::<f64>()
    };
    let mut e = 0.5 * quadratic(&s.mass, v) + 0.5 * quadratic(&s.stiffness, u);
    for (k, m) in s.stitch.mass.iter().enumerate() {
        e += 0.5 * m * v[n + k] * v[n + k];
    }
    for d in model.droppers() {
        e += 0.5 * d.stiffness * d.elongation.dot(u).powi(2);
    }
    for &(i, j, t) in &s.stitch.elements {
        e += 0.5 * t * (u[n + i] - u[n + j]).powi(2);
    }
    for (node, g, t) in &s.stitch.ties {
        e += 0.5 * t * (u[n + node] - g.dot(u)).powi(2);
    }
    e
}

#[test]
fn a_stitched_line_keeps_the_energy_balance_of_a_constant_force() {
    // Undamped, linear (two-sided droppers), average acceleration: the discrete energy of the
    // dynamic part plus the constant force's potential is conserved exactly, so
    // E(t) = F (w_contact(t) - 0) at every step, to round-off. Any term the step's products and
    // its effective matrix do not share (a stitch wire's tie, a dropper on a stitch node, its
    // lumped masses) breaks it at once. A 100 N force at rest 1 m from the support, where the
    // stitch droppers carry it.
    let s =
        stitched_with(0.25, &[("load.speed", "0.0"), ("load.start_position", "131.0"), ("integrator.duration", "1.0")]);
    let mut sim = catenary_core::resting::RestingSimulation::from_scenario(&s).unwrap();
    let model = sim.model().clone();
    let contact = model.structure().mesh.displacement_at(model.structure().mesh.locate(131.0), Wire::Contact);
    let mut worst = 0.0_f64;
    let mut peak = 0.0_f64;
    while !sim.finished() {
        sim.step().unwrap();
        let d = sim.state().dynamics();
        let work = 100.0 * contact.dot(d.displacement());
        let e = energy(&model, d.displacement(), d.velocity());
        peak = peak.max(e);
        worst = worst.max((e - work).abs());
    }
    eprintln!("energy balance: worst {worst:.3e} J of a peak {peak:.3e} J");
    assert!(peak > 1e-3 && worst < 1e-9 * peak.max(1.0), "{worst:e} J against {peak:e} J");
}

#[test]
fn a_slow_force_lifts_the_stitched_line_by_its_static_elasticity() {
    // 100 N moving at 1 m/s from 55 m to 75 m (across the support at 65 m, through both stitch
    // droppers' reach), wires damped (3 kg/(s m): the start's transient decays by e^-14 in 10 s):
    // the contact point follows the static elasticity (a different code path: the bordered
    // statics, checked against the strings above) at every point of the last 10 m, within 1 %
    // (the remaining inertia and damping lag: v / c ~ 1 %, to 0.3 % seen).
    let damped = "{ mass_per_length = 1.08, bending_stiffness = 0.01, tension = 21000.0, damping = 3.0 }";
    let contact = "{ mass_per_length = 1.08, bending_stiffness = 0.01, tension = 27000.0, damping = 3.0 }";
    let s = stitched_with(
        0.25,
        &[
            ("catenary.carrier_wire", damped),
            ("catenary.contact_wire", contact),
            ("load.speed", "1.0"),
            ("load.start_position", "55.0"),
            ("integrator.duration", "20.0"),
            ("integrator.time_step", "0.01"),
        ],
    );
    let request = ElasticityRequest { uplift_force: 100.0, spans: 4, spacing: 0.25 };
    let static_profile = static_elasticity(&s, &request).unwrap();
    let mut sim = catenary_core::resting::RestingSimulation::from_scenario(&s).unwrap();
    let mut o =
        catenary_core::simulation::Observation::with_widths(catenary_core::simulation::Simulation::output_widths(&sim));
    let mut worst = 0.0_f64;
    while !sim.finished() {
        sim.step().unwrap();
        catenary_core::simulation::Simulation::observe(&sim, &mut o);
        if o.pantograph_position >= 65.0 {
            let k = static_profile.positions.iter().position(|&x| (x - o.pantograph_position).abs() < 1e-6);
            if let Some(k) = k {
                let expected = 100.0 * static_profile.elasticity[k];
                worst = worst.max((o.contact_point_displacement - expected).abs() / expected);
            }
        }
    }
    eprintln!("quasi-static uplift against the static elasticity: worst {:.3} %", 100.0 * worst);
    assert!(worst > 0.0 && worst < 0.01, "{:.3} %", 100.0 * worst);
}

#[test]
fn bad_stitch_wires_are_named_and_the_dynamics_say_not_yet() {
    let base = stitched(0.25, true).to_toml();
    let err = |key: &str, value: &str| -> ScenarioError {
        match Scenario::from_toml_with_overrides(&base, &[(key.into(), value.into())]) {
            Ok(_) => panic!("{key} = {value} accepted"),
            Err(e) => e,
        }
    };
    let e = err("catenary.stitch_wire.length", "70.0");
    assert!(format!("{e}").contains("catenary.stitch_wire.length") && format!("{e}").contains("shortest span"), "{e}");
    let e = err("catenary.stitch_wire.length", "9.0");
    assert!(format!("{e}").contains("catenary.droppers.positions[0]"), "a dropper at the clamp: {e}");
    let e = err("catenary.stitch_wire.tension", "0.0");
    assert!(format!("{e}").contains("catenary.stitch_wire.tension"), "{e}");
    // The moving frame does not carry them on a repeated line yet: it says so rather than run
    // the line without them.
    let ten = "{ spans = [{}, {}, {}, {}, {}, {}, {}, {}, {}, {}], repeat = true }";
    let s = re330("moving", &[("catenary.line", ten)]);
    match catenary_core::run::build(&s) {
        Ok(_) => panic!("a stitched line ran without its stitch wires"),
        Err(e) => assert!(format!("{e}").contains("catenary.stitch_wire") && format!("{e}").contains("not yet"), "{e}"),
    }
}

/// The Re330-like stitched preset in one frame, a prescribed 100 N instead of its pantograph,
/// with overrides (TOML values).
fn re330(frame: &str, extra: &[(&str, &str)]) -> Scenario {
    let name = if frame == "moving" { "re330-stitched-moving" } else { "re330-stitched" };
    let mut o: Vec<(String, String)> = vec![
        ("pantograph".into(), String::new()),
        ("load.force".into(), "100.0".into()),
        ("load.start_position".into(), "260.0".into()),
        ("integrator.duration".into(), "1.5".into()),
    ];
    o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    Scenario::from_toml_with_overrides(catenary_core::scenario::builtin::text(name).unwrap(), &o).unwrap()
}

#[test]
fn both_frames_carry_the_stitch_wires() {
    // 100 N at 300 km/h over the Re330-like line's spans 4 and 5 (260 m to 385 m), the same
    // mesh and step: the moving frame's contact-point displacement within 2 % RMS of the resting
    // frame's (the issue's bar), and the stitch wires matter: without them the line moves
    // differently by far more.
    let run = common::scenarios::contact_displacement;
    let resting = run(&re330("resting", &[]));
    let moving = run(&re330("moving", &[]));
    let plain = run(&re330("resting", &[("catenary.stitch_wire", "")]));
    common::scenarios::assert_frames_carry_stitch_wires("stitched line", &resting, &moving, &plain);
}
