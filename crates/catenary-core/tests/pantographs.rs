//! Several pantographs in the moving frame: two at 200 m on the EN 50318 catenary agree with the
//! resting-frame section per pantograph; a pantograph driven from outside (a rig) leaves the
//! others to the model; bad groups are named errors.

mod common;
use catenary_core::simulation::{Observation, Simulation};
use catenary_core::{Scenario, ScenarioError};
use common::scenarios::paper;

/// The presets of two EN 50318 pantographs 200 m apart: the leading one from 200 m, the trailing
/// one from the first mast, until the trailing one is one span past the evaluated spans 480-600 m.
const RESTING: &str = "en50318-2002-two-pantographs";
const MOVING: &str = "en50318-2002-two-pantographs-moving";

/// Each pantograph's contact force (N) while it passes line positions `window` (m).
fn forces_over(s: &Scenario, window: (f64, f64)) -> Vec<Vec<f64>> {
    let mut sim = catenary_core::run::build(s).unwrap();
    let widths = sim.output_widths();
    let mut o = Observation::with_widths(widths);
    // Each pantograph's own path: its distance behind the leading one (count/spacing or trailing).
    let distances = s.pantograph.as_ref().unwrap().distances();
    let mut out = vec![Vec::new(); widths.pantographs];
    while sim.step_index() < sim.planned_steps() {
        sim.step().unwrap();
        sim.observe(&mut o);
        for (j, forces) in out.iter_mut().enumerate() {
            let x = o.pantograph_position - distances[j];
            if (window.0..=window.1).contains(&x) {
                forces.push(o.contact_force[j]);
            }
        }
    }
    out
}

fn mean_and_deviation(v: &[f64]) -> (f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (mean, (v.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt())
}

#[test]
fn two_pantographs_at_200_m_agree_in_both_frames() {
    // The resting section: 18 spans (1080 m), so that the leading pantograph has four spans of
    // run-in before the window, as in the standard's single-pantograph case; the waves it sends
    // ahead, reflected at the far anchor, reach the trailing one only after it has left the
    // window. The moving domain: the three-span interior around each pantograph, 428 m in all.
    let window = (480.0, 600.0);
    let reference = forces_over(&paper(RESTING, &[]), window);
    let moving = forces_over(&paper(MOVING, &[]), window);
    let mut deviations = Vec::new();
    for (j, (r, m)) in reference.iter().zip(&moving).enumerate() {
        // Same time step and line positions: the same samples (2880 at 0.5 ms over 120 m at 300 km/h).
        assert_eq!(r.len(), m.len(), "pantograph {j}");
        assert!(r.len() > 2800, "pantograph {j}: {} samples", r.len());
        let ((rm, rs), (mm, ms)) = (mean_and_deviation(r), mean_and_deviation(m));
        eprintln!(
            "pantograph {j}: mean {rm:.2} -> {mm:.2} N, sigma {rs:.2} -> {ms:.2} N ({:+.2} %)",
            100.0 * (ms / rs - 1.0)
        );
        // The bars, on the unfiltered force (its sigma holds the high frequencies the
        // standard's 20 Hz filter removes: the harder comparison).
        assert!((mm - rm).abs() < 2.0, "pantograph {j}: mean {rm} vs {mm} N");
        assert!((ms / rs - 1.0).abs() < 0.05, "pantograph {j}: sigma {rs} vs {ms} N");
        deviations.push(rs);
    }
    // The trailing pantograph rides on the leading one's waves: at 200 m and 300 km/h its force
    // varies far more (the literature's finding, and the reason multiple operation is assessed).
    assert!(deviations[1] > 1.3 * deviations[0], "sigma leading {} N, trailing {} N", deviations[0], deviations[1]);
}

#[test]
fn the_domain_covers_every_pantograph() {
    let s = paper(MOVING, &[]);
    let sim = catenary_core::moving::MovingSimulation::from_scenario(&s).unwrap();
    let mesh = sim.model().mesh();
    // Half the 180 m interior ahead of the leading one (200 m) and behind the trailing one (0 m),
    // and a 24 m sponge beyond each.
    assert!((mesh.start() - (0.0 - 90.0 - 24.0)).abs() < 1e-9, "{}", mesh.start());
    assert!((mesh.end() - (200.0 + 90.0 + 24.0)).abs() < 1e-9, "{}", mesh.end());
    assert_eq!(sim.model().pantographs().positions(), &[200.0, 0.0]);
    assert_eq!(sim.model().pantographs().chained(), &[0, 1]);
    assert_eq!(sim.output_widths().pantographs, 2);
}

#[test]
fn an_external_pantograph_is_driven_by_its_force_and_the_others_by_the_model() {
    // The rig drives the trailing pantograph: the model integrates the leading one alone, the
    // prescribed force acts at the trailing contact point, and the rig is answered the wire there.
    let s = paper(MOVING, &[("pantograph.external", "1"), ("integrator.duration", "0.5")]);
    let sim = catenary_core::moving::MovingSimulation::from_scenario(&s).unwrap();
    assert_eq!(sim.model().pantographs().chained(), &[0]);
    assert_eq!(sim.state().dynamics().pantographs().len(), 1);
    // At rest the external pantograph presses with its uplift, like the simulated one.
    let uplift = s.pantograph.as_ref().unwrap().total_uplift(s.load.speed);
    assert_eq!(sim.state().dynamics().prescribed_force(), uplift);
    let mut obs = Observation::with_widths(sim.output_widths());
    sim.observe(&mut obs);
    assert_eq!(obs.contact_force[1], uplift);
    assert!(obs.pantograph_head_displacement[1].is_nan());
    assert!((obs.contact_force[0] - uplift).abs() < 1e-9, "{}", obs.contact_force[0]);
    // The rig's wire is the trailing contact point's: a harder push there lifts it, not the leading one.
    let lifted = |force: f64| {
        let mut sim = sim.clone();
        for _ in 0..200 {
            sim.set_contact_force(force);
            sim.step().unwrap();
        }
        (sim.contact_wire_motion().height, sim.contact_wire_motion_of(0).height)
    };
    let ((rig_low, lead_low), (rig_high, lead_high)) = (lifted(uplift), lifted(uplift + 100.0));
    assert!(rig_high - rig_low > 0.01, "the rig's wire rose {} m", rig_high - rig_low);
    // The leading pantograph is 200 m ahead: after 0.1 s no wave from the rig's point has reached it
    // (the fastest travels 122 m/s forward less the 83 m/s of the frame).
    assert!((lead_high - lead_low).abs() < 1e-9, "the leading wire moved {} m", lead_high - lead_low);
}

#[test]
fn bad_pantograph_groups_are_named() {
    let expect = |name: &str, extra: &[(&str, &str)], key: &str, says: &str| {
        let o: Vec<(String, String)> = extra.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        let text = catenary_core::scenario::builtin::text(name).unwrap();
        let err = Scenario::from_toml_with_overrides(text, &o).unwrap_err();
        let message = err.to_string();
        let named = match &err {
            ScenarioError::OutOfRange { key: k, .. } | ScenarioError::Inconsistent { key: k, .. } => k == key,
            _ => false,
        };
        assert!(named && message.contains(says), "{extra:?}: {message}");
    };
    let two = [("pantograph.count", "2")];
    // Overlapping contact points: closer than a pantograph frame, or within one element.
    expect("en50318-2002-moving", &[two[0], ("pantograph.spacing", "0.0")], "pantograph.spacing", ">= 2 m");
    expect("en50318-2002-moving", &[two[0], ("pantograph.spacing", "1.5")], "pantograph.spacing", "overlap");
    expect(
        "en50318-2002-moving",
        &[two[0], ("pantograph.spacing", "3.0"), ("mesh.target_element_length", "4.0")],
        "pantograph.spacing",
        ">= 4 m",
    );
    // An external pantograph that is not one of the train's, or outside the real-time model.
    expect(
        "en50318-2002-moving",
        &[two[0], ("pantograph.spacing", "200.0"), ("pantograph.external", "2")],
        "pantograph.external",
        "0 ..= 1",
    );
    expect("en50318-2002", &[("pantograph.external", "0")], "pantograph.external", "frame = \"moving\"");
    expect("en50318-2002-moving", &[("pantograph.count", "9")], "pantograph.count", "1 ..= 8");
}

#[test]
fn pantographs_that_would_leave_a_line_are_named() {
    // A 480 m line of eight 60 m spans: a domain around two pantographs 200 m apart needs 428 m of
    // it, so the leading one must start at 314 m or later and the run is short.
    let spans = (0..8).map(|_| "{ length = 60.0 }").collect::<Vec<_>>().join(", ");
    let line = format!("{{ spans = [{spans}] }}");
    let o = |start: &str, duration: &str| {
        vec![
            ("catenary.line".to_string(), line.clone()),
            ("pantograph.count".to_string(), "2".to_string()),
            ("pantograph.spacing".to_string(), "200.0".to_string()),
            ("load.start_position".to_string(), start.to_string()),
            ("integrator.duration".to_string(), duration.to_string()),
        ]
    };
    let text = catenary_core::scenario::builtin::text("en50318-2002-moving").unwrap();
    let err = Scenario::from_toml_with_overrides(text, &o("250.0", "0.1")).unwrap_err().to_string();
    assert!(err.contains("load.start_position") && err.contains("314"), "{err}");
    let err = Scenario::from_toml_with_overrides(text, &o("320.0", "2.0")).unwrap_err().to_string();
    assert!(err.contains("integrator.duration") && err.contains("0.552"), "{err}");
    assert!(Scenario::from_toml_with_overrides(text, &o("320.0", "0.05")).is_ok());
}

/// Contact-force histories of every pantograph over the whole run (N), one row per step.
fn contact_forces(s: &Scenario) -> Vec<Vec<f64>> {
    let mut sim = catenary_core::run::build(s).unwrap();
    let mut o = Observation::with_widths(sim.output_widths());
    let mut out = Vec::new();
    while sim.step_index() < sim.planned_steps() {
        sim.step().unwrap();
        sim.observe(&mut o);
        out.push(o.contact_force.clone());
    }
    out
}

#[test]
fn a_trailing_list_of_the_same_design_is_count_and_spacing() {
    // The presets' [[pantograph.trailing]] entry (the leading pantograph's design at 200 m) is the
    // count = 2, spacing = 200 m train, to the last bit, in both frames.
    for name in [RESTING, MOVING] {
        let short = [("integrator.duration", "0.4")];
        let counted =
            [short[0], ("pantograph.trailing", "[]"), ("pantograph.count", "2"), ("pantograph.spacing", "200.0")];
        let listed = paper(name, &short);
        assert_eq!(listed.pantograph.as_ref().unwrap().trailing.len(), 1);
        assert_eq!(contact_forces(&listed), contact_forces(&paper(name, &counted)), "{name}");
    }
}

#[test]
fn each_pantograph_has_its_own_design_and_distance() {
    // Three pantographs at 0, 30 m (a coupled unit) and 230 m, the second pressing 90 N, the third
    // 150 N with a stiffer head suspension. Each chain's momentum balance over a window of T,
    // summed over its stages (the springs between stages cancel):
    //   mean(F_contact) = F_uplift - k_roof mean(y_roof) - c_roof mean(v_roof) - sum_i m_i dv_i / T
    // with its own uplift, roof spring and masses. Newmark's weighted force points and the sample
    // mean differ by O(dt max F / T) ~ 0.05 N: a pantograph integrated with another's design
    // misses by the 30 N between uplifts.
    let trailing = "[{ distance = 30.0, static_uplift_force = 90.0 }, { distance = 230.0, static_uplift_force = \
                    150.0, stages = [{ mass = 7.2, stiffness = 6000.0, damping = 10.0 }, { mass = 15.0, stiffness = \
                    80.0, damping = 120.0 }] }]";
    let o = [("pantograph.trailing", trailing), ("load.start_position", "230.0"), ("integrator.duration", "4.0")];
    let s = paper(MOVING, &o);
    let spec = s.pantograph.as_ref().unwrap();
    assert_eq!(spec.distances(), vec![0.0, 30.0, 230.0]);
    let mut sim = catenary_core::moving::MovingSimulation::from_scenario(&s).unwrap();
    assert_eq!(sim.model().pantographs().positions(), &[230.0, 200.0, 0.0]);
    // After 1 s of run-in from rest, over 3 s (250 m, four spans).
    let (start, steps) = (2000, 6000);
    let momentum = |sim: &catenary_core::moving::MovingSimulation, j: usize| -> f64 {
        let p = &sim.state().dynamics().pantographs()[j];
        spec.design(j).stages.iter().zip(p.velocity()).map(|(stage, v)| stage.mass * v).sum()
    };
    let mut sums = [[0.0; 3]; 3]; // per pantograph: contact force, roof displacement, roof velocity
    let mut before = [0.0; 3];
    for step in 0..start + steps {
        if step == start {
            before = [0, 1, 2].map(|j| momentum(&sim, j));
        }
        sim.step().unwrap();
        if step >= start {
            for (j, sum) in sums.iter_mut().enumerate() {
                let p = &sim.state().dynamics().pantographs()[j];
                let last = p.stage_count() - 1;
                sum[0] += p.contact_force();
                sum[1] += p.displacement()[last];
                sum[2] += p.velocity()[last];
            }
        }
    }
    let duration = steps as f64 * s.integrator.time_step;
    for (j, sum) in sums.iter().enumerate() {
        let design = spec.design(j);
        let roof = design.stages.last().unwrap();
        let [force, rise, rate] = sum.map(|v| v / steps as f64);
        let balance = design.total_uplift(s.load.speed)
            - roof.stiffness * rise
            - roof.damping * rate
            - (momentum(&sim, j) - before[j]) / duration;
        eprintln!("pantograph {j}: mean contact force {force:.3} N, momentum balance {balance:.3} N");
        assert!((force - balance).abs() < 0.5, "pantograph {j}: {force} N against its own balance {balance} N");
    }
}

#[test]
fn bad_trailing_lists_are_named() {
    let expect = |extra: &[(&str, &str)], key: &str, says: &str| {
        let mut o: Vec<(String, String)> = vec![("load.start_position".into(), "300.0".into())];
        o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
        let err = Scenario::from_toml_with_overrides(catenary_core::scenario::builtin::text(MOVING).unwrap(), &o)
            .unwrap_err();
        let named = match &err {
            ScenarioError::OutOfRange { key: k, .. } | ScenarioError::Inconsistent { key: k, .. } => k == key,
            _ => false,
        };
        assert!(named && err.to_string().contains(says), "{extra:?}: {err}");
    };
    let one = [("pantograph.count", "1"), ("pantograph.spacing", "0.0")];
    // Beside count and spacing: one way of listing the train, not both.
    expect(
        &[("pantograph.count", "2"), ("pantograph.spacing", "100.0")],
        "pantograph.count",
        "not with pantograph.trailing",
    );
    // Distances must grow by a pantograph frame's length at least.
    expect(
        &[one[0], one[1], ("pantograph.trailing", "[{ distance = 100.0 }, { distance = 101.0 }]")],
        "pantograph.trailing[1].distance",
        "100 m + >= 2 m",
    );
    expect(
        &[one[0], one[1], ("pantograph.trailing", "[{ distance = 0.0 }]")],
        "pantograph.trailing[0].distance",
        "overlap",
    );
    // A trailing pantograph's own design is checked under its own key.
    expect(
        &[
            one[0],
            one[1],
            (
                "pantograph.trailing",
                "[{ distance = 100.0, stages = [{ mass = -1.0, stiffness = 1.0, damping = 1.0 }] }]",
            ),
        ],
        "pantograph.trailing[0].stages[0].mass",
        "",
    );
    expect(
        &[one[0], one[1], ("pantograph.trailing", "[{ distance = 100.0, contact_stiffness = 0.0 }]")],
        "pantograph.trailing[0].contact_stiffness",
        "",
    );
    let eight = (1..=8).map(|k| format!("{{ distance = {} }}", 10 * k)).collect::<Vec<_>>().join(", ");
    expect(&[one[0], one[1], ("pantograph.trailing", &format!("[{eight}]"))], "pantograph.trailing", "at most 7");
    // Off the resting section: the trailing pantograph would start before the first mast.
    let err = Scenario::from_toml_with_overrides(
        catenary_core::scenario::builtin::text(RESTING).unwrap(),
        &[("pantograph.trailing".into(), "[{ distance = 250.0 }]".into())],
    )
    .unwrap_err();
    assert!(err.to_string().contains("load.start_position") && err.to_string().contains(">= 250 m"), "{err}");
}
