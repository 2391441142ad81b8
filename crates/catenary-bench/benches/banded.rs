//! Factor vs solve of the band LU on the moving frame's effective matrix at three spans with Table
//! I's ends (3044 DOF): the general band kernels (the resting frame's solver). The moving step itself no
//! longer factors the band (docs/moving-frame.md).

use catenary_core::linalg::{BandedLu, BandedMatrix};
use catenary_core::moving::MovingModel;
use catenary_core::scenario::builtin;
use catenary_core::scenario::moving_frame::table_i_end_overrides;
use catenary_core::Scenario;
use criterion::{criterion_group, criterion_main, Criterion};

fn effective() -> BandedMatrix {
    let mut o = table_i_end_overrides();
    o.push(("moving_frame.interior_length".to_string(), "180.0".to_string()));
    let s = Scenario::from_toml_with_overrides(builtin::text("paper-linear").expect("built-in"), &o).expect("valid");
    let m = MovingModel::build(&s).expect("model");
    let (cm, cc, ck) = s.integrator.newmark().effective_coefficients(s.integrator.time_step);
    let mut k = m.mass().clone();
    k.set_linear_combination(&[(cm, m.mass()), (cc, m.damping()), (ck, m.stiffness())]);
    k
}

fn banded(c: &mut Criterion) {
    let a = effective();
    let mut lu = BandedLu::factor(&a).expect("factorable");
    let mut x = vec![1.0; a.dim()];
    let mut group = c.benchmark_group("moving_effective_3044");
    group.bench_function("refactor", |b| b.iter(|| lu.refactor(&a).expect("factor")));
    group.bench_function("solve", |b| b.iter(|| lu.solve_in_place(&mut x)));
    group.finish();
}

criterion_group!(benches, banded);
criterion_main!(benches);
