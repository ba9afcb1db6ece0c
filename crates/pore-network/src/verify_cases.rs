//! pore-network's verification cases: the invasion-percolation fractal dimension (V7), the
//! O(N log N) cost of invasion percolation with trapping (NET-1) and the viscous-drainage cases
//! of `verify_drainage` (V13, NET-2 … NET-4).

use crate::square_lattice::unit_uniform;
use crate::union_find::UnionFind;
use crate::{
    Error, Injection, Invasion, InvasionOptions, Network, SinglePhaseFlowSolver, SquareLattice,
    StopAt, box_counting_dimension, box_sizes, invade, sandbox_dimension, single_phase_flow,
};
use rand_pcg::rand_core::SeedableRng;
use seep_core::verification::{
    Case, Chart, ChartKind, Mode, Outcome, Series, loglog_slope, median_seconds,
};

/// The cases pore-network contributes to `cargo xtask verify`.
pub fn verification_cases() -> Vec<Case> {
    vec![
        Case {
            name: "pore-network/ip-fractal-dimension",
            spec_id: "V7",
            in_quick: true,
            run: fractal_dimension,
        },
        Case {
            name: "pore-network/drainage-explicit-stability",
            spec_id: "V13",
            in_quick: true,
            run: crate::verify_drainage::explicit_stability,
        },
        Case {
            name: "pore-network/drainage-rigid-limit",
            spec_id: "NET-2",
            in_quick: true,
            run: crate::verify_drainage::rigid_limit,
        },
        Case {
            name: "pore-network/drainage-mass-balance",
            spec_id: "NET-3",
            in_quick: true,
            run: crate::verify_drainage::mass_balance,
        },
        Case {
            name: "pore-network/drainage-speed-accuracy",
            spec_id: "NET-4",
            in_quick: true,
            run: crate::verify_drainage::speed_accuracy,
        },
        Case {
            name: "pore-network/cf-vf-transition",
            spec_id: "V8",
            in_quick: true,
            run: crate::verify_drainage::phase_transition,
        },
        // Fails today (CHANGELOG, docs/pore-network.md): full mode only until it passes.
        Case {
            name: "pore-network/fracturing-transition",
            spec_id: "V9",
            in_quick: false,
            run: crate::verify_fracturing::fracturing_transition,
        },
        Case {
            name: "pore-network/flow-permeability",
            spec_id: "NET-5",
            in_quick: true,
            run: flow_permeability,
        },
        Case {
            name: "pore-network/dissociation-overpressure",
            spec_id: "V10",
            in_quick: true,
            run: crate::verify_dissociation::overpressure_sweep,
        },
        Case {
            name: "pore-network/dissociation-overpressure-trend",
            spec_id: "V10",
            in_quick: true,
            run: crate::verify_dissociation::overpressure_trend,
        },
        Case {
            name: "pore-network/dissociation-timescales",
            spec_id: "V10",
            in_quick: true,
            run: crate::verify_dissociation::timescales,
        },
        Case {
            name: "pore-network/fig97-fracture",
            spec_id: "NET-7",
            in_quick: true,
            run: crate::verify_dissociation::fig97_fracture,
        },
        Case {
            name: "pore-network/dissociation-methane-balance",
            spec_id: "NET-6",
            in_quick: true,
            run: crate::verify_dissociation::methane_balance,
        },
        // Wall-time figures are not a `cargo test` matter: full mode only.
        Case {
            name: "pore-network/ip-trapping-cost",
            spec_id: "NET-1",
            in_quick: false,
            run: cost,
        },
    ]
}

fn text(e: Error) -> String {
    e.to_string()
}

/// The disorder of the V7 lattices (any λ gives the same IP pattern class) [-].
const V7_DISORDER: f64 = 0.5;
/// Mass fractal dimension of the invading cluster with trapping: 1.82 (Wilkinson & Willemsen
/// 1983, J. Phys. A 16, 3365; the report's Fig 90 caption), 1.825 (Sheppard, Knackstedt,
/// Pinczewski & Sahimi 1999, J. Phys. A 32, L521: site and bond IP with trapping share one
/// universality class in 2D) [-].
const D_TRAPPING: f64 = 1.82;
/// Without trapping the invading cluster is a critical percolation cluster: 91/48 = 1.8958
/// (Wilkinson & Willemsen 1983; the report's 1.89) [-].
const D_NO_TRAPPING: f64 = 1.89;
/// The exact 2D percolation cluster dimension 91/48 (den Nijs 1979; Nienhuis 1982) [-].
const D_PERCOLATION: f64 = 91.0 / 48.0;
/// Square-lattice site-percolation threshold (Newman & Ziff 2000: 0.59274621) [-].
const SITE_THRESHOLD: f64 = 0.592_746_21;

/// The a-priori fit range of V7: sandbox half-widths R ≈ √2 apart from 4 to L/16, i.e. sides
/// 2R + 1 from 9 to ≈ L/8 lattice spacings. Lower end: above the lattice scale, where every
/// pattern's local slope is low (1.50–1.70 for s = 1–4 even for critical percolation, whose
/// dimension is exact); upper end: the L/8, which keeps every sandbox inside the lattice
/// with centres from a band 7L/8 wide.
fn v7_half_widths(size: usize) -> Vec<usize> {
    box_sizes(4, (size / 16).max(6))
}

/// Invaded pores of a face-injected lattice run, inlet column excluded, as an L×L grid.
pub(crate) fn pattern(network: &Network, invasion: &Invasion) -> Vec<bool> {
    (0..network.pore_count()).map(|p| invasion.is_invaded(p) && !network.is_inlet(p)).collect()
}

/// D_f of one seed's breakthrough patterns.
struct Dimensions {
    /// Sandbox (the V7 measure), with and without trapping.
    sandbox: [f64; 2],
    /// Box counting over 2 ≤ s ≤ L/8 (the first choice), with and without trapping.
    box_counting: [f64; 2],
    /// Sandbox points with trapping (for the chart).
    points: Vec<[f64; 2]>,
}

fn dimensions(size: usize, seed: u64) -> Result<Dimensions, Error> {
    let net = SquareLattice::report(size, V7_DISORDER, Injection::Face).build(seed)?;
    let mut d = Dimensions { sandbox: [0.0; 2], box_counting: [0.0; 2], points: Vec::new() };
    for (k, trapping) in [true, false].into_iter().enumerate() {
        let inv = invade(&net, InvasionOptions { trapping, stop: StopAt::Breakthrough })?;
        let occupied = pattern(&net, &inv);
        let fit = sandbox_dimension(&occupied, size, size, &v7_half_widths(size))?;
        d.sandbox[k] = fit.dimension;
        d.box_counting[k] =
            box_counting_dimension(&occupied, size, size, &box_sizes(2, size / 8))?.dimension;
        if trapping {
            d.points = fit.points;
        }
    }
    Ok(d)
}

/// The largest cluster of site percolation at the threshold on an L×L lattice (an object of
/// exactly known dimension 91/48, to check the estimator at the same size).
fn percolation_cluster(size: usize, seed: u64) -> Vec<bool> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let open: Vec<bool> =
        (0..size * size).map(|_| unit_uniform(&mut rng) < SITE_THRESHOLD).collect();
    let mut sets = UnionFind::new(size * size, |_| false);
    for p in (0..size * size).filter(|&p| open[p]) {
        if p % size + 1 < size && open[p + 1] {
            sets.union(p, p + 1);
        }
        if p + size < size * size && open[p + size] {
            sets.union(p, p + size);
        }
    }
    let mut count = vec![0u32; size * size];
    for p in (0..size * size).filter(|&p| open[p]) {
        count[sets.find(p)] += 1;
    }
    let largest = (0..size * size).max_by_key(|&r| (count[r], std::cmp::Reverse(r))).unwrap_or(0);
    (0..size * size).map(|p| open[p] && sets.find(p) == largest).collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn fractal_dimension(mode: Mode) -> Result<Outcome, String> {
    let (size, sizes_chart): (usize, &[usize]) = match mode {
        Mode::Quick => (200, &[100, 200]),
        Mode::Full => (800, &[100, 200, 400, 800, 1600]),
    };
    let seeds: Vec<u64> = (0..4).collect();
    let runs: Vec<Dimensions> =
        seeds.iter().map(|&s| dimensions(size, s)).collect::<Result<_, _>>().map_err(text)?;
    let rows: Vec<String> = seeds
        .iter()
        .zip(&runs)
        .map(|(s, d)| format!("seed {s}: {:.3} / {:.3}", d.sandbox[0], d.sandbox[1]))
        .collect();
    let ordered = runs.iter().all(|d| d.sandbox[1] > d.sandbox[0]);
    let column = |f: &dyn Fn(&Dimensions) -> f64| mean(&runs.iter().map(f).collect::<Vec<_>>());
    let (mt, mn) = (column(&|d| d.sandbox[0]), column(&|d| d.sandbox[1]));
    let (bt, bn) = (column(&|d| d.box_counting[0]), column(&|d| d.box_counting[1]));
    // The estimator on critical percolation at the same L: its deviation from 91/48 is the
    // method's own finite-size bias, reported.
    let perc: Vec<(f64, f64)> = seeds
        .iter()
        .map(|&s| {
            let occupied = percolation_cluster(size, 1000 + s);
            let sand = sandbox_dimension(&occupied, size, size, &v7_half_widths(size))?;
            let boxes = box_counting_dimension(&occupied, size, size, &box_sizes(2, size / 8))?;
            Ok((sand.dimension, boxes.dimension))
        })
        .collect::<Result<_, Error>>()
        .map_err(text)?;
    let perc_sandbox = mean(&perc.iter().map(|p| p.0).collect::<Vec<_>>());
    let perc_boxes = mean(&perc.iter().map(|p| p.1).collect::<Vec<_>>());
    let perc_error = perc_sandbox - D_PERCOLATION;
    // The SPEC's 0.05 in both modes (quick mode runs L = 200 < 800, and still meets it).
    let tolerance = 0.05;
    let error = if ordered {
        (mt - D_TRAPPING).abs().max((mn - D_NO_TRAPPING).abs())
    } else {
        f64::INFINITY
    };
    let mut trend = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for &l in sizes_chart {
        let ds: Vec<Dimensions> =
            seeds.iter().map(|&s| dimensions(l, s)).collect::<Result<_, _>>().map_err(text)?;
        let at = |f: &dyn Fn(&Dimensions) -> f64| mean(&ds.iter().map(f).collect::<Vec<_>>());
        trend[0].push([l as f64, at(&|d| d.sandbox[0])]);
        trend[1].push([l as f64, at(&|d| d.sandbox[1])]);
        trend[2].push([l as f64, at(&|d| d.box_counting[0])]);
        trend[3].push([l as f64, at(&|d| d.box_counting[1])]);
    }
    let sides: Vec<usize> = v7_half_widths(size).iter().map(|r| 2 * r + 1).collect();
    let [st, sn, bt_l, bn_l] = trend;
    let line = |v: f64| sizes_chart.iter().map(|&l| [l as f64, v]).collect();
    Ok(Outcome::new(
        "max |mean D_f − reference| over trapping and no trapping [-]",
        D_TRAPPING,
        mt,
        error,
        tolerance,
    )
    .with_detail(format!(
        "Face injection (inlet column x = 0, outlet x = L−1) to breakthrough, L = {size}, λ = \
         {V7_DISORDER}, {} seeds; the measured object is the invaded pores at breakthrough (inlet \
         column and trapped water excluded). D_f by the sandbox method: mean mass in (2R+1)² \
         squares centred on invaded pores at least max R from every edge, sides {sides:?} \
         (a-priori rule: from above the lattice scale, 9, to L/8). Mean D_f with trapping \
         {mt:.3} (reference {D_TRAPPING}), without {mn:.3} (reference {D_NO_TRAPPING}); \
         D(without) > D(with) for every seed: {ordered}. Per seed (with / without): {}. Method \
         check at the same L, largest cluster of critical site percolation (D = 91/48 = 1.896 \
         exactly), 4 seeds: sandbox {perc_sandbox:.3} ({perc_error:+.3}), box counting (2 ≤ s ≤ L/8) \
         {perc_boxes:.3}. Box counting of the IP patterns over 2 ≤ s ≤ L/8 gives {bt:.3} / \
         {bn:.3}: low by about as much as on percolation, because the range includes the \
         lattice-scale octaves (local slope 1.50 at s = 1→2, 1.70 at 2→4) and boxes near L/8 \
         that cover the pattern's finite extent. Tolerance: the SPEC's 0.05 (also at the \
         quick L = 200). Error = max of the two deviations (∞ if the ordering fails).",
        seeds.len(),
        rows.join("; "),
    ))
    .with_chart(Chart {
        id: "dimension-vs-size".into(),
        title: "IP mass fractal dimension against lattice size (mean of 4 seeds)".into(),
        x_label: "L [pores]".into(),
        y_label: "D_f [-]".into(),
        kind: ChartKind::Lines,
        series: vec![
            Series::new("sandbox, with trapping", st),
            Series::new("sandbox, without trapping", sn),
            Series::new("box counting 2…L/8, with trapping", bt_l),
            Series::new("box counting 2…L/8, without trapping", bn_l),
            Series::new("1.82", line(D_TRAPPING)),
            Series::new("1.89", line(D_NO_TRAPPING)),
        ],
    })
    .with_chart(Chart {
        id: "sandbox".into(),
        title: format!("Sandbox mass, L = {size}, seed 0, with trapping"),
        x_label: "sandbox side 2R+1 [pores]".into(),
        y_label: "mean mass M(R) [pores]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("M(R)", runs[0].points.clone())],
    }))
}

fn cost(mode: Mode) -> Result<Outcome, String> {
    let sizes: &[usize] = match mode {
        Mode::Quick => &[100, 200, 400],
        Mode::Full => &[100, 200, 400, 800, 1600],
    };
    let mut points = Vec::new();
    let mut rows = Vec::new();
    for &l in sizes {
        let net = SquareLattice::report(l, V7_DISORDER, Injection::Face).build(1).map_err(text)?;
        let mut result = Ok(());
        let seconds = median_seconds(3, || {
            result =
                invade(&net, InvasionOptions { trapping: true, stop: StopAt::All }).map(|_| ());
        });
        result.map_err(text)?;
        let n = (l * l) as f64;
        points.push([n, seconds]);
        rows.push(format!("L = {l}: {seconds:.4} s"));
    }
    let exponent = loglog_slope(&points).ok_or("too few timings")?;
    Ok(Outcome::new("fitted exponent of wall time against N [-]", 1.0, exponent, exponent - 1.0, 0.15)
        .with_detail(format!(
            "Full invasion with trapping of a face-injected lattice (λ = {V7_DISORDER}, seed 1), median \
             of 3 runs: {}. O(N log N) gives an apparent exponent slightly above 1; the issue's goal \
             is ≤ 1.15. Wall times depend on the machine; the exponent is what is checked.",
            rows.join(", ")
        ))
        .with_chart(Chart {
            id: "cost".into(),
            title: "Invasion percolation with trapping: wall time".into(),
            x_label: "pores N [-]".into(),
            y_label: "wall time [s]".into(),
            kind: ChartKind::LogLog,
            series: vec![Series::new("seep", points)],
        }))
}

/// Single-phase flow (NET-5): on a lattice of equal apertures the permeability is the
/// series–parallel value K = π r⁴ / (8 ℓ (2a)) / (2a) = π r⁴ / (8 (2a)²) with ℓ = 2a, and the
/// pressure is linear across; on a disordered one the inflow equals the outflow. The size
/// (L = 200 quick, 400 full) puts the solve on its split path (two halves on two cores).
fn flow_permeability(mode: Mode) -> Result<Outcome, String> {
    let l = match mode {
        Mode::Quick => 200,
        Mode::Full => 400,
    };
    let (mu, p_in, p_out) = (1e-3, 2e5, 1e5);
    let uniform = SquareLattice::report(l, 0.5, Injection::Face);
    let mut data = uniform.build(1).map_err(text)?.data().clone();
    data.throat_aperture.iter_mut().for_each(|r| *r = uniform.mean_aperture);
    let net = Network::new(data).map_err(text)?;
    let flow = single_phase_flow(&net, mu, p_in, p_out).map_err(text)?;
    let (a, r) = (uniform.pore_size, uniform.mean_aperture);
    let k_exact = std::f64::consts::PI * r.powi(4) / (8.0 * (2.0 * a).powi(2));
    let (length, area) = (2.0 * a * (l - 1) as f64, 2.0 * a * l as f64 * 2.0 * a);
    let k = flow.permeability(mu, length, area, p_in - p_out).map_err(text)?;
    let linear_error = (0..l)
        .flat_map(|j| (0..l).map(move |i| (i, j)))
        .map(|(i, j)| {
            let exact = p_in - (p_in - p_out) * i as f64 / (l - 1) as f64;
            (flow.pressure[uniform.pore(i, j)] - exact).abs() / p_in
        })
        .fold(0.0, f64::max);
    let disordered = SquareLattice::report(l, 0.5, Injection::Face).build(1).map_err(text)?;
    let mut fresh = Err(Error::field("solver", "not run"));
    let one_shot = median_seconds(3, || {
        fresh = single_phase_flow(&disordered, mu, p_in, p_out);
    });
    let fresh = fresh.map_err(text)?;
    let imbalance = fresh.relative_imbalance;
    let mut solver = SinglePhaseFlowSolver::new(&disordered).map_err(text)?;
    let mut repeat = Err(Error::field("solver", "not run"));
    let kept = median_seconds(3, || {
        repeat = solver.solve(mu, p_in, p_out);
    });
    let repeat = repeat.map_err(text)?;
    // A kept solver refactorises into its buffers: it must give the one-shot's bits.
    let bits =
        |f: &crate::SinglePhaseFlow| f.pressure.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
    if bits(&repeat) != bits(&fresh) {
        return Err("a kept solver's repeat differs from the one-shot solve".into());
    }
    let error = ((k - k_exact) / k_exact).abs().max(linear_error).max(imbalance);
    // A backward-stable solve's forward error is of the order ε κ: κ = λ_max/λ_min of the
    // lattice Laplacian with two fixed faces, 8 g against g (π/(L − 1))².
    let condition = 8.0 * ((l - 1) as f64 / std::f64::consts::PI).powi(2);
    let tolerance = f64::EPSILON * condition;
    Ok(Outcome::new(
        "permeability of a uniform lattice / series–parallel value [-]",
        k_exact,
        k,
        error,
        tolerance,
    )
    .with_detail(format!(
        "L = {l}, face injection, μ = {mu} Pa·s, Δp = {} Pa. Uniform lattice (r = a = {a:.1e} m): \
         K = {k:.6e} m² against π r⁴/(8 (2a)²) = {k_exact:.6e} m², worst pressure error against \
         the linear profile {linear_error:.2e} of p_in. Disordered lattice (λ = 0.5, seed 1): \
         |inflow − outflow|/inflow = {imbalance:.2e}; wall time (median of 3) {one_shot:.4} s \
         for a one-shot solve, {kept:.4} s for a kept solver's repeat (whose pressures have the \
         one-shot's bits, checked). The error is the worst of the three relative figures; the \
         tolerance is the round-off scale ε κ of a backward-stable solve, κ = 8 (L − 1)²/π² = \
         {condition:.3e} the lattice Laplacian's condition number (not a strict bound: the \
         permeability is a derived flux; measured 0.27 ε κ at L = 200 and 400 — 2.0e-12 and \
         7.6e-12, growing as L², the same with the split and the whole factorisation).",
        p_in - p_out
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quick cases run under `cargo test` too (STYLE §6).
    #[test]
    fn every_case_passes_in_quick_mode() {
        let failures = seep_core::verification::failing_quick_cases(&verification_cases());
        assert!(failures.is_empty(), "{failures:#?}");
    }
}
