//! grain-dem's pore-fluid verification cases (issue #7): the uniaxial transient-flow test
//! against Eq 22–24 (V1), permeability against grain size and c_v·K_f against porosity (V2),
//! the explicit fluid step's stability limit (V13), the per-step fluid volume balance (V14) and
//! the undrained compaction's Biot coefficient (V3).

use crate::{
    Assembly, BoxWalls, Controls, DomainMerging, Error, FluidBoundary, FluidProperties,
    FluidStepping, Grains, PROFILE_TIMES, PoreFluid, PoreNetwork, SettlingProblem, Side, StepCheck,
    UndrainedCompactionTest, UniaxialFlowResult, UniaxialFlowTest, window_porosity,
};
use seep_core::verification::{Chart, ChartKind, Mode, Outcome, Series};
use seep_core::{consolidation_inflow, consolidation_outflow, consolidation_pressure};
use std::sync::OnceLock;
use std::time::Instant;

fn text(e: Error) -> String {
    e.to_string()
}

/// The 1,000-grain bed of the report's flow test (settled, consolidated), made once per process.
fn report_bed() -> Result<&'static Assembly, String> {
    static BED: OnceLock<Result<Assembly, String>> = OnceLock::new();
    BED.get_or_init(|| UniaxialFlowTest::report(1000).bed().map_err(text))
        .as_ref()
        .map_err(Clone::clone)
}

/// A 300-grain settled bed for the stability and balance cases.
fn small_bed() -> Result<&'static Assembly, String> {
    static BED: OnceLock<Result<Assembly, String>> = OnceLock::new();
    BED.get_or_init(|| UniaxialFlowTest::report(300).settled_bed().map_err(text))
        .as_ref()
        .map_err(Clone::clone)
}

/// The cell of a drained-top/bottom flow test on `bed`: top at `dp`, bottom at 0, sealed sides.
fn drained_cell(bed: &Assembly, dp: f64) -> Result<PoreFluid, Error> {
    let (x, r) = (bed.grains().positions(), bed.grains().radii());
    let fluid = FluidProperties::new(1e-3, 1e7)?;
    let network = PoreNetwork::new(x, r, fluid, DomainMerging::DEFAULT)?;
    let boundary = [
        FluidBoundary::Sealed,
        FluidBoundary::Sealed,
        FluidBoundary::Drained(0.0),
        FluidBoundary::Drained(dp),
    ];
    PoreFluid::new(network, boundary, 0.0)
}

fn flow_charts(r: &UniaxialFlowResult) -> Vec<Chart> {
    let tau = |t: f64| t / r.fitted_time;
    let inflow: Vec<[f64; 2]> = r.records.iter().map(|q| [tau(q.time), q.inflow]).collect();
    let outflow: Vec<[f64; 2]> = r.records.iter().map(|q| [tau(q.time), q.outflow]).collect();
    let grid: Vec<f64> = (0..=120).map(|k| 1e-4 * 10f64.powf(4.3 * f64::from(k) / 120.0)).collect();
    let mut profile_series = Vec::new();
    for p in &r.profiles {
        let pts: Vec<[f64; 2]> = p.layers.iter().map(|l| [l[0], l[1]]).collect();
        profile_series.push(Series::new(format!("DEM layers τ = {}", p.nominal_tau), pts));
        let exact: Vec<[f64; 2]> = (0..=100)
            .map(|k| {
                let xi = f64::from(k) / 100.0;
                [xi, consolidation_pressure(xi, p.tau)]
            })
            .collect();
        profile_series.push(Series::new(format!("Eq 22 τ = {:.4}", p.tau), exact));
    }
    vec![
        Chart {
            id: "flow-rates".into(),
            title: "Inflow and outflow against Eq 23–24 (report Fig 78)".into(),
            x_label: "τ = t/T_c [-]".into(),
            y_label: "Q_D [-]".into(),
            kind: ChartKind::Lines,
            series: vec![
                Series::new("DEM Q_D^in", inflow),
                Series::new("DEM Q_D^out", outflow),
                Series::new(
                    "Eq 23 Q_D^in",
                    grid.iter().map(|&t| [t, consolidation_inflow(t)]).collect(),
                ),
                Series::new(
                    "Eq 24 Q_D^out",
                    grid.iter().map(|&t| [t, consolidation_outflow(t)]).collect(),
                ),
            ],
        },
        Chart {
            id: "pressure-profiles".into(),
            title: "Layer-mean pore pressure against Eq 22 (report Fig 79)".into(),
            x_label: "ξ = x/H [-]".into(),
            y_label: "p_D [-]".into(),
            kind: ChartKind::Lines,
            series: profile_series,
        },
    ]
}

fn per_tau_text(r: &UniaxialFlowResult) -> String {
    r.profiles
        .iter()
        .map(|p| {
            format!(
                "τ = {} (t/T_c = {:.5}): p_D {:.3}, Q_in {:.3}, Q_out {:.3}",
                p.nominal_tau, p.tau, p.error, p.inflow_error, p.outflow_error
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn worst_error(r: &UniaxialFlowResult) -> f64 {
    r.profile_error.max(r.flow_error[0]).max(r.flow_error[1])
}

/// V1 at all six τ of the report, full size, with the speed–accuracy study.
pub(crate) fn uniaxial_transient_flow(mode: Mode) -> Result<Outcome, String> {
    let test = UniaxialFlowTest::report(1000);
    let bed = report_bed()?;
    let r = test.run_on(bed).map_err(text)?;
    let err = worst_error(&r);
    let offset = r.boundary_offsets[0].abs().max(r.boundary_offsets[1].abs());
    let early = |tau: f64| offset / (std::f64::consts::PI * tau).sqrt();
    let mut outcome = Outcome::new(
        "largest error over τ = 0.000242…1.404: layer-mean p_D, Q_D^out, Q_D^in (relative above 1) [-]",
        0.0,
        err,
        err,
        0.02,
    )
    .with_detail(format!(
        "1,000 grains, r ∈ [1, 5/3] cm, W = 0.7 m, settled under gravity (seed 2009) and \
         consolidated isotropically to 0.1 MPa between frictionless walls; {} domains \
         ({} triangles merged), {} throats; drained boundaries one grain diameter inside the bed; \
         H = {:.3} m from the steady profile. Per τ: {}. k = {:.3e} m² (Eq 25; report 0.289e-6), \
         T_c fitted {:.3e} s vs {:.3e} s predicted from the storage, c_v = {:.3e} 1/Pa (Eq 26), \
         c_v·K_f = {:.3} vs network porosity {:.3}. The same method on a homogeneous pack \
         (grain-dem/uniaxial-flow-lattice) passes from τ = 0.00671 on (at τ = 0.000242 the front \
         is inside the first pore layer), so these errors are the \
         random pack's heterogeneity near the boundaries: the steady profile of the free layer \
         below the top is offset from the straight line by e_s = {:+.4} (above the bottom {:+.4}), \
         and an offset of the boundary shows early in the transient as ≈ e_s/√(πτ), the slope \
         of Eq 22 there: {:.3} at τ = 0.000242 (an upper estimate while the front is inside \
         the first layer), {:.3} at 0.00671, {:.3} at 0.0275. Within 0.02 \
         at τ = 0.000242 needs |e_s| ≤ 5.5e-4 near both boundaries (steady-state layer error \
         {:.3}; other seeds and sizes in docs/grain-dem-fluids.md). Backward Euler, {} steps, \
         volume balance {:.1e}.",
        r.domains,
        r.merged_triangles,
        r.throats,
        r.height,
        per_tau_text(&r),
        r.permeability,
        r.fitted_time,
        r.predicted_time,
        r.consolidation_coefficient,
        r.consolidation_coefficient * test.fluid.bulk_modulus,
        r.network_porosity,
        r.boundary_offsets[0],
        r.boundary_offsets[1],
        early(PROFILE_TIMES[0]),
        early(PROFILE_TIMES[1]),
        early(PROFILE_TIMES[2]),
        r.profiles.last().map_or(f64::NAN, |p| p.error),
        r.steps,
        r.mass_balance
    ));
    for c in flow_charts(&r) {
        outcome = outcome.with_chart(c);
    }
    if mode == Mode::Full {
        let (chart, summary) = speed_accuracy()?;
        outcome.detail.push_str(&summary);
        outcome = outcome.with_chart(chart);
    }
    Ok(outcome)
}

/// V1's method on a homogeneous pack (hexagonal lattice): the same test, no packing
/// heterogeneity.
pub(crate) fn uniaxial_flow_lattice(mode: Mode) -> Result<Outcome, String> {
    let n = if mode == Mode::Quick { 500 } else { 1000 };
    let test = UniaxialFlowTest::report(n);
    let bed = test.lattice_bed().map_err(text)?;
    let r = test.run_on(&bed).map_err(text)?;
    let first = PROFILE_TIMES[0];
    let err = r
        .profiles
        .iter()
        .map(|p| {
            let inflow = if p.nominal_tau > first { p.inflow_error } else { 0.0 };
            p.error.max(p.outflow_error).max(inflow)
        })
        .fold(0.0, f64::max);
    let mut outcome = Outcome::new(
        "largest error over the six τ: layer-mean p_D, Q_D^out, Q_D^in (relative above 1; from τ = 0.00671) [-]",
        0.0,
        err,
        err,
        0.02,
    )
    .with_detail(format!(
        "{} equal grains (r = 4/3 cm) on a jittered hexagonal lattice, {} domains, drained top \
         and bottom: the V1 method without the heterogeneity of a settled pack. Per τ: {}. \
         Q_D^in at τ = 0.000242 (Eq 23: 36; the front is 0.6 grain diameters deep, inside the \
         first layer of pores) is reported, not tested. k = {:.3e} m², c_v·K_f = {:.3} vs \
         network porosity {:.3}; T_c fitted/predicted = {:.3}.",
        bed.grains().len(),
        r.domains,
        per_tau_text(&r),
        r.permeability,
        r.consolidation_coefficient * test.fluid.bulk_modulus,
        r.network_porosity,
        r.fitted_time / r.predicted_time
    ));
    for c in flow_charts(&r) {
        outcome = outcome.with_chart(c);
    }
    Ok(outcome)
}

/// Error against the analytic solution at τ ≥ 0.0829 and against a converged run, against wall
/// time: grain counts (implicit) and explicit vs implicit stepping at 1,000 grains.
fn speed_accuracy() -> Result<(Chart, String), String> {
    let late = |r: &UniaxialFlowResult| {
        r.profiles.iter().filter(|p| p.nominal_tau >= 0.08).map(|p| p.error).fold(0.0, f64::max)
    };
    let mut by_size = Vec::new();
    for n in [250, 1000, 4000] {
        let test = UniaxialFlowTest::report(n);
        let start = Instant::now();
        let r = test.run().map_err(text)?;
        by_size.push([start.elapsed().as_secs_f64(), late(&r)]);
    }
    let bed = report_bed()?;
    let reference = {
        let mut t = UniaxialFlowTest::report(1000);
        t.stepping = FluidStepping::Implicit { steps_per_sample: 1000 };
        t.run_on(bed).map_err(text)?
    };
    let against_reference = |r: &UniaxialFlowResult| {
        r.profiles
            .iter()
            .zip(&reference.profiles)
            .flat_map(|(a, b)| a.layers.iter().zip(&b.layers).map(|(x, y)| (x[1] - y[1]).abs()))
            .fold(0.0, f64::max)
    };
    let mut implicit = Vec::new();
    for steps in [1, 3, 10, 30, 100] {
        let mut t = UniaxialFlowTest::report(1000);
        t.stepping = FluidStepping::Implicit { steps_per_sample: steps };
        let r = t.run_on(bed).map_err(text)?;
        implicit.push([r.step_seconds, against_reference(&r)]);
    }
    let mut explicit = Vec::new();
    for fraction in [0.9, 0.45] {
        let mut t = UniaxialFlowTest::report(1000);
        t.stepping = FluidStepping::Explicit { fraction };
        let r = t.run_on(bed).map_err(text)?;
        explicit.push([r.step_seconds, against_reference(&r)]);
    }
    let fmt = |v: &[[f64; 2]]| {
        v.iter().map(|p| format!("{:.2} s → {:.2e}", p[0], p[1])).collect::<Vec<_>>().join(", ")
    };
    let summary = format!(
        " Speed–accuracy: vs Eq 22 at τ ≥ 0.0829 for 250/1,000/4,000 grains (settling included): \
         {}; vs a converged run (1,000 backward-Euler steps per record), backward Euler with \
         1/3/10/30/100 steps per record: {}; explicit at 0.9 and 0.45 δt_crit: {}.",
        fmt(&by_size),
        fmt(&implicit),
        fmt(&explicit)
    );
    let chart = Chart {
        id: "speed-accuracy".into(),
        title: "V1 error against wall time".into(),
        x_label: "wall time [s] (with settling for grain counts; stepping alone otherwise)".into(),
        y_label: "error [-]".into(),
        kind: ChartKind::SpeedAccuracy,
        series: vec![
            Series::new("vs Eq 22 at τ ≥ 0.0829, 250/1,000/4,000 grains (incl. settling)", by_size),
            Series::new(
                "vs converged run, backward Euler 1/3/10/30/100 steps per record",
                implicit,
            ),
            Series::new("vs converged run, explicit at 0.9 and 0.45 δt_crit", explicit),
        ],
    };
    Ok((chart, summary))
}

/// V2: the same packing at r_min = 1 cm and 1 mm (geometrically scaled): k ratio and c_v·K_f
/// against the porosity.
pub(crate) fn permeability_vs_grain_size(_: Mode) -> Result<Outcome, String> {
    let bed = report_bed()?;
    let test = UniaxialFlowTest::report(1000);
    let coarse = test.run_on(bed).map_err(text)?;
    let scale = 0.1;
    let (x, r) = (bed.grains().positions(), bed.grains().radii());
    let xs: Vec<[f64; 2]> = x.iter().map(|p| [p[0] * scale, p[1] * scale]).collect();
    let rs: Vec<f64> = r.iter().map(|r| r * scale).collect();
    let grains = Grains::new(bed.grains().density(), &xs, &rs).map_err(text)?;
    let walls = BoxWalls::open_top(0.0, bed.walls().width() * scale, 0.0).map_err(text)?;
    let mut controls = Controls::new(bed.controls().dt * scale).map_err(text)?;
    controls.skin = bed.controls().skin * scale;
    let model = SettlingProblem::model().map_err(text)?;
    let fine_bed = Assembly::new(grains, walls, model, 0.0, controls).map_err(text)?;
    let fine_test = UniaxialFlowTest { min_radius: 0.001, width: test.width * scale, ..test };
    let fine = fine_test.run_on(&fine_bed).map_err(text)?;
    let ratio = coarse.permeability / fine.permeability;
    let k_f = test.fluid.bulk_modulus;
    let storage = |r: &UniaxialFlowResult| r.consolidation_coefficient * k_f;
    let window = |a: &Assembly, res: &UniaxialFlowResult, s: f64| {
        let d = 2.0 * 4.0 / 3.0 * 0.01 * s;
        window_porosity(a, [d, a.walls().width() - d, res.bottom, res.bottom + res.height])
    };
    let porosity = [window(bed, &coarse, 1.0), window(&fine_bed, &fine, scale)];
    let storage_error =
        [(storage(&coarse) / porosity[0] - 1.0).abs(), (storage(&fine) / porosity[1] - 1.0).abs()];
    let ratio_error = (ratio / 100.0 - 1.0).abs();
    // Both criteria in one figure: each error over its tolerance (3 %, 15 %).
    let score = (ratio_error / 0.03).max(storage_error[0] / 0.15).max(storage_error[1] / 0.15);
    Ok(Outcome::new(
        "max(|k ratio/100 − 1|/0.03, |c_v·K_f/φ − 1|/0.15 at both sizes) [-]",
        0.0,
        score,
        score,
        1.0,
    )
    .with_detail(format!(
        "The 1,000-grain bed (settled, consolidated to 0.1 MPa) at r_min = 1 cm and the same packing scaled by 1/10 (r_min = \
         1 mm; the report's Table 1 gives k = 0.289e-6 and 0.289e-8 m², the same digits, i.e. a \
         similar packing). k = {:.4e} and {:.4e} m² (Eq 25): ratio {ratio:.4} (error {:.1e}, \
         tolerance 3 %). c_v·K_f (Eq 26 with the fitted T_c) = {:.4} and {:.4} against the \
         porosity of the cell between the drained boundaries {:.4} and {:.4} (errors {:.1} % and \
         {:.1} %, tolerance 15 %; report 0.161 and 0.156); network porosity of the free domains \
         {:.4}. Bulk porosity of the bed {:.4}.",
        coarse.permeability,
        fine.permeability,
        ratio_error,
        storage(&coarse),
        storage(&fine),
        porosity[0],
        porosity[1],
        100.0 * storage_error[0],
        100.0 * storage_error[1],
        coarse.network_porosity,
        coarse.bed_porosity
    )))
}

/// V13: the explicit fluid step at 0.9, 2 and 5 × the network limit, and a refused step.
pub(crate) fn fluid_stability(_: Mode) -> Result<Outcome, String> {
    let bed = small_bed()?;
    let dp = 1e3;
    let mut cell = drained_cell(bed, dp).map_err(text)?;
    let limit = cell.stability_limit();
    let run = |fraction: f64, steps: u64| -> Result<(), Error> {
        let mut c = cell.clone();
        for _ in 0..steps {
            c.step_explicit(fraction * limit.critical, StepCheck::Unchecked, None)?;
        }
        let worst = c.pressures().iter().fold(0.0_f64, |a, p| a.max(p.abs()));
        if worst > 2.0 * dp {
            return Err(Error::InvalidInput(format!("unbounded: {worst:e} Pa")));
        }
        Ok(())
    };
    let steps = 20_000;
    let bounded = run(0.9, steps);
    let twice = run(2.0, steps);
    let five = run(5.0, steps);
    let refused = cell.step_explicit(1.01 * limit.critical, StepCheck::Enforced, None);
    // Bisection of the actual limit (divergence within 5,000 steps).
    let (mut lo, mut hi) = (0.9, 1.2);
    for _ in 0..8 {
        let mid = 0.5 * (lo + hi);
        let mut c = cell.clone();
        let diverged = (0..5000)
            .any(|_| c.step_explicit(mid * limit.critical, StepCheck::Unchecked, None).is_err());
        if diverged { hi = mid } else { lo = mid }
    }
    let stopped = |r: &Result<(), Error>| matches!(r, Err(Error::Instability { .. }));
    let all = bounded.is_ok()
        && stopped(&twice)
        && stopped(&five)
        && matches!(refused, Err(Error::TimeStepAboveLimit { .. }));
    let show = |r: &Result<(), Error>| match r {
        Ok(()) => "bounded".to_string(),
        Err(Error::Instability { step, .. }) => format!("stopped at step {step}"),
        Err(e) => e.to_string(),
    };
    let (x, r) = (bed.grains().positions(), bed.grains().radii());
    let throats = cell.network().throats();
    let mean_c: f64 = throats
        .iter()
        .filter_map(|t| {
            let [a, b] = t.grains;
            let gap = ((x[a][0] - x[b][0]).hypot(x[a][1] - x[b][1])) - r[a] - r[b];
            capillary_core::ThroatGeometry::between(r[a], r[b], gap).ok()
        })
        .map(|g| g.dimensionless_conductance())
        .sum::<f64>()
        / throats.len() as f64;
    let eq14 = 1e-3 / (mean_c * 1e7);
    Ok(Outcome::new(
        "outcomes at 0.9×, 2×, 5× and a refused 1.01× (1 = all as required) [-]",
        1.0,
        if all { 1.0 } else { 0.0 },
        if all { 0.0 } else { 1.0 },
        0.0,
    )
    .with_detail(format!(
        "300-grain settled bed, {} domains, drained top and bottom, K_f = 1e7 Pa, μ = 1e-3 Pa·s. \
         δt_crit = 2/λ_max = {:.4e} s (Lanczos λ_max = {:.4e} 1/s, residual {:.1e}); Eq 13 \
         corrected (min V_p/(K_f Σ C_j/L_j), always stable) {:.4e} s = {:.3} δt_crit; Eq 13 as \
         printed {:.4e} s = {:.0} δt_crit; Eq 14 scale μ/(C̃ K_f) with the mean C̃ {:.3e} s. \
         {steps} unchecked steps: 0.9×: {}; 2×: {}; 5×: {}; enforced 1.01×: {}. Divergence \
         found by bisection between {lo:.4} and {hi:.4} δt_crit (found/predicted ≈ {:.3}).",
        cell.network().domains().len(),
        limit.critical,
        limit.largest_eigenvalue,
        limit.residual,
        limit.pore_time_scale,
        limit.pore_time_scale / limit.critical,
        limit.printed_eq13,
        limit.printed_eq13 / limit.critical,
        eq14,
        show(&bounded),
        show(&twice),
        show(&five),
        match &refused {
            Err(Error::TimeStepAboveLimit { .. }) => "refused".to_string(),
            Err(e) => e.to_string(),
            Ok(_) => "taken".to_string(),
        },
        0.5 * (lo + hi)
    )))
}

/// V14: the fluid volume balance of every step, explicit, implicit, and with grain motion.
pub(crate) fn fluid_mass_balance(_: Mode) -> Result<Outcome, String> {
    let bed = small_bed()?;
    let dp = 1e3;
    let mut cell = drained_cell(bed, dp).map_err(text)?;
    let dt = 0.9 * cell.stability_limit().critical;
    let mut worst = [0.0_f64; 3];
    let rel = |b: &crate::StepBalance| b.imbalance().abs() / b.throughput().max(f64::MIN_POSITIVE);
    let mut explicit = cell.clone();
    for _ in 0..2000 {
        let b = explicit.step_explicit(dt, StepCheck::Enforced, None).map_err(text)?;
        worst[0] = worst[0].max(rel(&b));
    }
    let mut implicit = cell.clone();
    for k in 0..200 {
        let b = implicit.step_implicit(dt * 50.0 * f64::from(1 + k % 3)).map_err(text)?;
        worst[1] = worst[1].max(rel(&b));
    }
    // Grain motion: a sealed cell compressed by 1e-4 per step about its centre; the pressure
    // rise is K_f δV/V and the balance Σ V δp/K_f + Σ δV = 0.
    for side in Side::ALL {
        cell.set_boundary(side, FluidBoundary::Sealed).map_err(text)?;
    }
    let (x, r) = (bed.grains().positions(), bed.grains().radii());
    let centre = x.iter().fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let centre = [centre[0] / x.len() as f64, centre[1] / x.len() as f64];
    let mut rise = 0.0_f64;
    for step in 1..=20 {
        let s = 1.0 - 1e-4 * f64::from(step);
        let moved: Vec<[f64; 2]> = x
            .iter()
            .map(|p| [centre[0] + s * (p[0] - centre[0]), centre[1] + s * (p[1] - centre[1])])
            .collect();
        let dv = cell.move_grains(&moved, r).map_err(text)?;
        let b = cell.step_explicit(dt, StepCheck::Enforced, Some(&dv)).map_err(text)?;
        worst[2] = worst[2].max(rel(&b));
        rise = cell.pressures().iter().sum::<f64>() / cell.pressures().len() as f64;
    }
    let m = worst.iter().copied().fold(0.0, f64::max);
    Ok(Outcome::new("largest per-step |stored + δV − inflow| / throughput [-]", 0.0, m, m, 1e-12)
        .with_detail(format!(
            "300-grain settled bed, drained top (1 kPa) and bottom: 2,000 explicit steps at 0.9 \
             δt_crit: {:.1e}; 200 backward-Euler steps of 50–150 δt_crit: {:.1e}; sealed cell \
             compressed by 1e-4 per step for 20 steps (Eq 11 with −δV_p): {:.1e}, mean pore \
             pressure rise {:.3e} Pa. Tolerance 1e-12: round-off of sums over ~10³ domains.",
            worst[0], worst[1], worst[2], rise
        )))
}

/// V3: the undrained uniaxial compaction of a cemented and an unconsolidated sample; b fitted
/// so that σ − b p recovers the dry curve (Eq 27), against b = 1 − K/K_s,2D.
pub(crate) fn biot_undrained_compaction(mode: Mode) -> Result<Outcome, String> {
    let grains = if mode == Mode::Full { 1000 } else { 300 };
    let start = Instant::now();
    let mut worst: f64 = 0.0;
    let mut lines = Vec::new();
    let mut series = Vec::new();
    for (name, bond) in [("cemented", 1e6), ("unconsolidated", 1e2)] {
        let test = UndrainedCompactionTest::report(grains, bond);
        let t0 = Instant::now();
        let sample = test.consolidated_sample().map_err(text)?;
        let consolidate = t0.elapsed().as_secs_f64();
        let r = test.run_on(&sample).map_err(text)?;
        let b_ok = r.fitted_biot > 0.0 && r.fitted_biot <= 1.0;
        worst = worst.max(if b_ok { r.recovery_error } else { f64::INFINITY });
        let last = r.saturated[r.saturated.len() - 1];
        let dry_last = r.dry[r.dry.len() - 1];
        lines.push(format!(
            "{name} (σ̄_c = τ̄_c = {bond:e} Pa): b fitted {:.4}, closed form 1 − K/K_s,2D = {:.4} \
             (K = {:.3e} Pa from the dry curve, K_s,2D = 1.5 K_s = {:.2e} Pa; difference {:.4}); \
             dry curve recovered within {:.4} of the dry stress rise; at ε = {:.4}: σ_dry = {:.1} \
             kPa, σ_total = {:.1} kPa, p = {:.1} kPa; fluid volume imbalance {:.1e} m³; \
             consolidation {consolidate:.1} s, both compactions {:.1} s",
            r.fitted_biot,
            r.closed_form_biot,
            r.drained_bulk_modulus,
            1.5 * test.solid_bulk_modulus,
            (r.fitted_biot - r.closed_form_biot).abs(),
            r.recovery_error,
            last.strain,
            dry_last.vertical_stress / 1e3,
            last.total_vertical_stress / 1e3,
            last.pressure / 1e3,
            r.fluid_imbalance,
            t0.elapsed().as_secs_f64() - consolidate,
        ));
        let pct = |e: f64| 100.0 * e;
        series.push(Series::new(
            format!("{name}: dry σ_v"),
            r.dry.iter().map(|p| [pct(p.strain), p.vertical_stress / 1e3]).collect(),
        ));
        series.push(Series::new(
            format!("{name}: undrained total σ_v"),
            r.saturated.iter().map(|p| [pct(p.strain), p.total_vertical_stress / 1e3]).collect(),
        ));
        series.push(Series::new(
            format!("{name}: σ_v − b p"),
            r.saturated
                .iter()
                .map(|p| {
                    [pct(p.strain), (p.total_vertical_stress - r.fitted_biot * p.pressure) / 1e3]
                })
                .collect(),
        ));
        if bond > 1e3 {
            // Rigid grains: Eq 10 off, the closed form is b = 1.
            let rigid = UndrainedCompactionTest { solid_bulk_modulus: f64::INFINITY, ..test };
            let r = rigid.run_on(&sample).map_err(text)?;
            worst = worst.max(r.recovery_error);
            lines.push(format!(
                "the cemented sample with rigid grains (K_s = ∞): b fitted {:.4} (closed form 1), \
                 recovered within {:.4}",
                r.fitted_biot, r.recovery_error
            ));
        }
    }
    let outcome = Outcome::new(
        "largest |σ − b p − σ_dry| / dry stress rise over both samples (b fitted, in (0, 1]) [-]",
        0.0,
        worst,
        worst,
        0.05,
    )
    .with_detail(format!(
        "{grains} grains, r ∈ [1, 5/3] cm, k_n = 1e7 N/m, k_n/k_s = 2.5, μ̄ = 0.5 (walls \
         frictionless), K_f = 1e7 Pa, K_s = 1e7 Pa (not given in the report; Eq 10), settled, \
         consolidated isotropically to 0.1 MPa (drained), bonded, sealed, compacted uniaxially to \
         ε = 0.5 % at 2 cm/s; the dry test from the same sample. {}. Eq 10 is a sphere's law: a \
         disk's area changes by −2p/(3K_s), so the 2D closed form uses K_s,2D = 3K_s/2. \
         Tolerance 0.05 (SPEC V3: dry curve recovered within 5 %). {:.1} s in all.",
        lines.join("; "),
        start.elapsed().as_secs_f64()
    ))
    .with_chart(Chart {
        id: "biot".into(),
        title: "Undrained and dry compaction; σ − b p recovers the dry curve (report Fig 80)"
            .into(),
        x_label: "vertical strain ε [%]".into(),
        y_label: "vertical stress [kPa]".into(),
        kind: ChartKind::Lines,
        series,
    });
    Ok(outcome)
}
