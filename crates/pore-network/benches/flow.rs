//! Criterion benchmark: single-phase flow across face-injected lattices L = 100 … 800, a
//! one-shot `single_phase_flow` (ordering, symbolic and numeric factorisation, solve) and the
//! repeat solve of a kept `SinglePhaseFlowSolver`; `examples/flow_scaling.rs` prints medians.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pore_network::{Injection, SinglePhaseFlowSolver, SquareLattice, single_phase_flow};
use std::hint::black_box;

fn flow(c: &mut Criterion) {
    let mut group = c.benchmark_group("single-phase-flow");
    group.sample_size(10);
    for size in [100usize, 200, 400, 800] {
        let net =
            SquareLattice::report(size, 0.5, Injection::Face).build(1).expect("valid lattice");
        group.bench_with_input(BenchmarkId::new("one-shot", size), &net, |b, net| {
            b.iter(|| single_phase_flow(black_box(net), 1e-3, 1e5, 0.0).expect("flow"))
        });
        let mut solver = SinglePhaseFlowSolver::new(&net).expect("solver");
        group.bench_function(BenchmarkId::new("kept-solver", size), |b| {
            b.iter(|| solver.solve(black_box(1e-3), 1e5, 0.0).expect("flow"))
        });
    }
    group.finish();
}

criterion_group!(benches, flow);
criterion_main!(benches);
