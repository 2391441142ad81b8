//! Time per resting-frame Newmark step against model size (linear droppers: no refactorisation).

use catenary_bench::{paper_resting, warmed_up};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn resting_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("resting_step");
    for spans in [2usize, 8, 34] {
        let scenario = paper_resting("paper-linear-resting", spans);
        let mut sim = warmed_up(&scenario, 20);
        group.throughput(Throughput::Elements(sim.model().dof_count() as u64));
        group.bench_with_input(BenchmarkId::new("linear", sim.model().dof_count()), &spans, |b, _| {
            b.iter(|| {
                if sim.finished() {
                    sim = warmed_up(&scenario, 20);
                }
                sim.step().expect("step")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, resting_step);
criterion_main!(benches);
