//! Criterion benchmark: invasion percolation with trapping, full invasion of face-injected
//! lattices L = 100 … 1600 (N = L² pores); `examples/ip_scaling.rs` fits the exponent from medians.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pore_network::{Injection, InvasionOptions, SquareLattice, StopAt, invade};
use std::hint::black_box;

fn invasion_with_trapping(c: &mut Criterion) {
    let mut group = c.benchmark_group("ip-trapping-all");
    group.sample_size(10);
    for size in [100usize, 200, 400, 800, 1600] {
        let net =
            SquareLattice::report(size, 0.5, Injection::Face).build(1).expect("valid lattice");
        let options = InvasionOptions { trapping: true, stop: StopAt::All };
        group.bench_with_input(BenchmarkId::from_parameter(size), &net, |b, net| {
            b.iter(|| invade(black_box(net), options).expect("invasion"))
        });
    }
    group.finish();
}

criterion_group!(benches, invasion_with_trapping);
criterion_main!(benches);
