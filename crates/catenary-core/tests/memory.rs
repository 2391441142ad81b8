//! The memory estimate against the heap actually used: a peak-tracking allocator around building
//! a simulation and five steps (its peak), and the recorder's reservation, for both frames at
//! several mesh sizes. The estimate must cover the peak (a refusal protects the machine only if
//! it does not underestimate) and stay within 1.5x of it (so as not to refuse runs that fit).
//! One test in this binary: the allocator's counters are process-wide.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use catenary_core::memory::MemoryEstimate;
use catenary_core::record::Recorder;
use catenary_core::scenario::builtin;
use catenary_core::{ModelError, Scenario};

mod common;

struct PeakTracking;
static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for PeakTracking {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(now, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: PeakTracking = PeakTracking;

fn scenario(name: &str, overrides: &[(&str, &str)]) -> Scenario {
    let o: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Scenario::from_toml_with_overrides(builtin::text(name).unwrap(), &o).unwrap()
}

/// Then a run too large is refused (same test: the counters are process-wide).
#[test]
fn estimate_covers_the_measured_peak_within_one_and_a_half() {
    // The moving cases span both regimes: the statics section's transient (short or coarse-layered
    // domains, fine meshes) and the model itself (long domains).
    use common::scenarios::on_table_i_ends as table_i;
    let cases: Vec<(&str, Vec<(&str, &str)>)> = vec![
        ("paper-linear", vec![]),
        ("paper-linear", vec![("mesh.target_element_length", "0.05")]),
        ("paper-linear", vec![("mesh.target_element_length", "0.1")]),
        ("paper-linear", table_i(&[])),
        ("paper-linear", table_i(&[("mesh.target_element_length", "0.05")])),
        ("paper-linear", table_i(&[("moving_frame.interior_length", "1200.0")])),
        ("paper-nonlinear-resting", vec![]),
        ("paper-linear-resting", vec![("mesh.target_element_length", "0.1")]),
        ("en50318-2002", vec![]),
        ("en50318-2002-moving", vec![]),
    ];
    for (name, overrides) in cases {
        let mut o = overrides.clone();
        o.push(("integrator.duration", "0.05"));
        let s = scenario(name, &o);
        let estimate = MemoryEstimate::for_scenario(&s);
        let base = IN_USE.load(Ordering::Relaxed);
        PEAK.store(base, Ordering::Relaxed);
        let mut sim = catenary_core::run::build(&s).unwrap();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let model_peak = (PEAK.load(Ordering::Relaxed) - base) as f64;
        assert_eq!(estimate.dof, sim.dof_count(), "{name}: the estimate's mesh is the model's");
        let ratio = estimate.model_bytes / model_peak;
        println!(
            "{name} {overrides:?}: {} DOF, peak {model_peak:.0} B, estimate {:.0} B ({ratio:.2}x)",
            sim.dof_count(),
            estimate.model_bytes
        );
        assert!((1.0..=1.5).contains(&ratio), "{name} {overrides:?}: estimate / peak = {ratio:.3}");
        // The recorder's share is what it reserves, exactly.
        let before = IN_USE.load(Ordering::Relaxed);
        let recorder = Recorder::new(sim.as_ref(), &s.outputs);
        let reserved = (IN_USE.load(Ordering::Relaxed) - before) as f64;
        let samples = recorder.capacity as f64 * 8.0;
        // Reserved: the sample buffers plus the recorder's one observation scratch (widths only).
        assert!(
            estimate.recording_bytes >= reserved - 8.0 * 4096.0 && estimate.recording_bytes <= reserved + samples,
            "{name}: recording estimate {} B, reserved {reserved} B",
            estimate.recording_bytes
        );
        drop(recorder);
        drop(sim);
    }
    a_run_larger_than_the_memory_is_refused_before_allocating();
}

fn a_run_larger_than_the_memory_is_refused_before_allocating() {
    // 3e5 s of the paper case recorded at every step: the 34.6 GB.
    let s = scenario("paper-linear", &[("integrator.duration", "3e5")]);
    let estimate = MemoryEstimate::for_scenario(&s);
    assert!(estimate.recording_bytes > 30e9, "{estimate:?}");
    let before = IN_USE.load(Ordering::Relaxed);
    let err = catenary_core::run::Run::with_memory_limit(&s, Some(8 << 30)).err().expect("refused");
    let allocated = IN_USE.load(Ordering::Relaxed).saturating_sub(before);
    let message = err.to_string();
    assert!(matches!(err, ModelError::Memory { .. }), "{message}");
    assert!(message.contains("outputs.sample_interval") && message.contains("GB"), "{message}");
    assert!(allocated < 64 << 20, "{allocated} bytes allocated before the refusal");
}
