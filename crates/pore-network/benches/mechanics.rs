//! Criterion benchmark: the deformable lattice at L = 100, 200, 400, a `LatticeMechanics::new`
//! (pattern and symbolic factorisation) and one `solve` after a localised pressure change: a
//! 5×5 gas cluster at the centre, alternately with and without one more pore next to it. Two
//! regimes: under constant stress at E* = 0.1 GPa, ε0 = 0.05, Δp = 1.5 MPa (≈ the entry
//! pressure 2γ/r̄; nothing opens), and the fracturing runs' rigid box at E* = 1 GPa, ε0 = 5e-6,
//! Δp = 5 MPa (f(h0) = 3e-13 N against pushes of 3.5e-8 N; the cluster's rim opens).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pore_network::{
    Confinement, DEFAULT_COHESION, Injection, LatticeMechanics, MechanicsParameters, SquareLattice,
};
use std::hint::black_box;

const PARAMS: MechanicsParameters = MechanicsParameters {
    constrained_modulus: 1e8,
    prestrain: 0.05,
    cohesion: DEFAULT_COHESION,
    confinement: Confinement::ConstantStress,
};

const FRACTURING: MechanicsParameters = MechanicsParameters {
    constrained_modulus: 1e9,
    prestrain: 5e-6,
    cohesion: DEFAULT_COHESION,
    confinement: Confinement::RigidBox,
};

fn mechanics(c: &mut Criterion) {
    let mut group = c.benchmark_group("deformable-lattice");
    group.sample_size(10);
    for size in [100usize, 200, 400] {
        let lattice = SquareLattice::report(size, 0.5, Injection::Centre);
        let net = lattice.build(1).expect("valid lattice");
        group.bench_with_input(BenchmarkId::new("new", size), &net, |b, net| {
            b.iter(|| LatticeMechanics::new(&lattice, black_box(net), PARAMS).expect("mechanics"))
        });
        for (name, params, lambda, dp) in [
            ("solve-after-local-change", PARAMS, 0.5, 1.5e6),
            ("solve-fracturing", FRACTURING, 0.3, 5e6),
        ] {
            let lattice = SquareLattice::report(size, lambda, Injection::Centre);
            let net = lattice.build(1).expect("valid lattice");
            let c = size / 2;
            let mut cluster = vec![0.0; size * size];
            for (i, j) in (c - 2..=c + 2).flat_map(|i| (c - 2..=c + 2).map(move |j| (i, j))) {
                cluster[lattice.pore(i, j)] = dp;
            }
            let mut grown = cluster.clone();
            grown[lattice.pore(c + 3, c)] = dp;
            let mut mech = LatticeMechanics::new(&lattice, &net, params).expect("mechanics");
            let first = mech.solve(0, &cluster).expect("balance");
            let grow = mech.solve(1, &grown).expect("balance");
            let shrink = mech.solve(2, &cluster).expect("balance");
            eprintln!(
                "{name}, L = {size}: Newton iterations {} (from rest), {} (grow), {} (shrink), \
                 {} springs open",
                first.iterations, grow.iterations, shrink.iterations, shrink.open
            );
            let mut flip = false;
            group.bench_function(BenchmarkId::new(name, size), |b| {
                b.iter(|| {
                    flip = !flip;
                    mech.solve(3, black_box(if flip { &grown } else { &cluster })).expect("balance")
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, mechanics);
criterion_main!(benches);
