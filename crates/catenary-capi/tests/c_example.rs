//! examples/c/paper_case.c, compiled with the system's C compiler against the static library
//! and run: the header compiles as C, the restored continuation repeats bit for bit through the
//! byte encoding, a bad scenario and a NaN force come back as codes with messages. Its heights
//! are compared with the same run through the Rust API, bit for bit.

use std::path::{Path, PathBuf};
use std::process::Command;

use catenary_core::run::build;
use catenary_core::scenario::builtin;
use catenary_core::simulation::Observation;
use catenary_core::Scenario;

/// The static library, built by cargo for this test: `cargo test` builds only the crate's rlib,
/// so the test asks for the library itself, in the test profile (whose build of the core it
/// reuses), into the test binary's target directory.
fn static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let profile_dir = exe.parent().and_then(Path::parent).expect("target/<profile>").to_path_buf();
    let target_dir = profile_dir.parent().expect("target").to_path_buf();
    let status = Command::new(env!("CARGO"))
        .args(["build", "--locked", "--lib", "--profile", "test", "-p", "catenary-capi", "--target-dir"])
        .arg(&target_dir)
        .status()
        .expect("cargo");
    assert!(status.success(), "cargo build -p catenary-capi failed");
    profile_dir.join("libcatenary.a")
}

#[test]
fn the_c_example_builds_runs_and_agrees_with_rust() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let library = static_library();
    assert!(library.exists(), "{} was not built", library.display());
    let binary = std::env::temp_dir().join(format!("catenary-paper-case-{}", std::process::id()));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let status = Command::new(&cc)
        .args(["-std=c11", "-D_POSIX_C_SOURCE=200809L", "-Wall", "-Wextra", "-Werror", "-O2"])
        .arg(root.join("examples/c/paper_case.c"))
        .arg("-I")
        .arg(root.join("crates/catenary-capi/include"))
        .arg(&library)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&binary)
        .status()
        .expect("a C compiler");
    assert!(status.success(), "{cc} failed on examples/c/paper_case.c");
    let out = Command::new(&binary).arg("400").output().expect("run the example");
    let _ = std::fs::remove_file(&binary);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "exit {:?}: {stdout} {}", out.status, String::from_utf8_lossy(&out.stderr));
    for flag in ["\"restored_bit_identical\": true", "\"scenario_error_named\": true", "\"nan_refused\": true"] {
        assert!(stdout.contains(flag), "{flag} missing: {stdout}");
    }
    // The same 400 steps through the Rust API: the last height, to the last bit.
    let s = Scenario::from_toml(builtin::text("paper-linear").unwrap()).unwrap();
    let mut sim = build(&s).unwrap();
    let mut o = Observation::with_widths(sim.output_widths());
    let dt = sim.time_step();
    for k in 0..400 {
        sim.set_contact_force(100.0 + 10.0 * (2.0 * std::f64::consts::PI * 2.0 * k as f64 * dt).sin());
        sim.step().unwrap();
    }
    sim.observe(&mut o);
    let expected = format!("\"final_height_bits\": \"{:016x}\"", o.contact_point_height.to_bits());
    assert!(stdout.contains(&expected), "{expected} not in {stdout}");
}
