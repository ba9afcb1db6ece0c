//! The viscous-drainage verification cases: explicit stability (V13), the rigid limit against
//! invasion percolation (NET-2), mass balance (NET-3), explicit-vs-implicit speed and
//! accuracy (NET-4) and the CF/VF transition of the Ca*–λ diagram (V8).

use crate::{CF_TRAPPING_SHARE, PhaseResult, Regime, phase_grid, run_phase_diagram};
use crate::{
    Drainage, DrainageControls, DrainageParameters, Error, Injection, InvasionOptions, LimitPolicy,
    Network, PressureScheme, SquareLattice, StopAt, drain, invade,
};
use seep_core::StabilityError;
use seep_core::verification::{Chart, ChartKind, Mode, Outcome, Series};
use std::time::Instant;

fn text(e: Error) -> String {
    e.to_string()
}

/// The report's Fig 89 fluids and pore size: a = 0.1 µm, γ = 0.07 N/m, μ = 1e-3 Pa·s; p0 = 0.
fn fig89(ca: f64, size: usize) -> Result<DrainageParameters, Error> {
    DrainageParameters::from_capillary_number(ca, size, 0.1e-6, 0.07, 1e-3, 0.0)
}

fn centre_lattice(size: usize, seed: u64) -> Result<Network, Error> {
    SquareLattice::report(size, 0.3, Injection::Centre).build(seed)
}

fn explicit(step_fraction: f64, limit_policy: LimitPolicy) -> DrainageControls {
    DrainageControls {
        scheme: PressureScheme::Explicit { step_fraction },
        limit_policy,
        ..DrainageControls::EXPLICIT
    }
}

fn implicit(max_step: f64) -> DrainageControls {
    DrainageControls { scheme: PressureScheme::Implicit { max_step }, ..DrainageControls::EXPLICIT }
}

pub(crate) fn explicit_stability(_: Mode) -> Result<Outcome, String> {
    let net = centre_lattice(21, 3).map_err(text)?;
    let params = fig89(1e-3, 21).map_err(text)?;
    let mut rows = Vec::new();
    let mut failures = 0;
    let bounded = drain(&net, params, explicit(0.9, LimitPolicy::Enforce));
    match &bounded {
        Ok(d) if d.breakthrough => {
            rows.push(format!("0.9×: bounded to breakthrough in {} steps", d.steps))
        }
        other => {
            failures += 1;
            rows.push(format!("0.9×: unexpected {other:?}"));
        }
    }
    for factor in [2.0, 3.0, 5.0] {
        match drain(&net, params, explicit(factor, LimitPolicy::Unchecked)) {
            Err(e @ Error::Stability(StabilityError::Diverged { .. })) => {
                rows.push(format!("{factor}× unchecked: {e}"))
            }
            other => {
                failures += 1;
                rows.push(format!(
                    "{factor}× unchecked: no instability error ({:?})",
                    other.map(|d| d.steps)
                ));
            }
        }
        match drain(&net, params, explicit(factor, LimitPolicy::Enforce)) {
            Err(Error::Stability(StabilityError::StepAboveLimit { .. })) => {}
            _ => {
                failures += 1;
                rows.push(format!("{factor}× enforced: not refused"));
            }
        }
    }
    Ok(Outcome::new("runs not behaving as V13 requires [-]", 0.0, failures as f64, failures as f64, 0.0).with_detail(format!(
        "L = 21 centre injection, λ = 0.3, Ca = 1e-3 (a = 0.1 µm, γ = 0.07 N/m, μ = 1 mPa·s). Limit \
         Δt_lim = min c_t V / ΣG (Gershgorin; exact on a uniform lattice). Divergence is detected \
         by the discrete maximum principle (every water pressure within [p0, max p_g]), which \
         forward Euler keeps iff Δt ≤ Δt_lim, so it trips at the first overshoot. Enforced runs \
         above 1× are refused before the first step. {}",
        rows.join("; ")
    )))
}

/// Length of the longest common subsequence of two pore sequences.
fn common_subsequence(a: &[usize], b: &[usize]) -> usize {
    let mut row = vec![0usize; b.len() + 1];
    for &x in a {
        let mut diagonal = 0;
        for (j, &y) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = if x == y { diagonal + 1 } else { up.max(row[j]) };
            diagonal = up;
        }
    }
    row[b.len()]
}

pub(crate) fn rigid_limit(mode: Mode) -> Result<Outcome, String> {
    let size = if mode == Mode::Quick { 41 } else { 101 };
    let net = centre_lattice(size, 3).map_err(text)?;
    let ip = invade(&net, InvasionOptions { trapping: true, stop: StopAt::Breakthrough })
        .map_err(text)?;
    let start = Instant::now();
    let d = drain(&net, fig89(1e-9, size).map_err(text)?, implicit(1.0)).map_err(text)?;
    let seconds = start.elapsed().as_secs_f64();
    // Pores IP with trapping never invades but drainage does: water cut off from the outlet is
    // compressible here (c_t), so such a cluster takes gas once p_g exceeds its raised threshold
    // ("soft trapping"). Every other drainage event must follow IP's order exactly: as Ca → 0
    // the water relaxes to p0 between invasions (the rate control holds every meniscus while
    // the injected volume runs ahead), so the next meniscus to move is the one of lowest
    // p0 + 2γ/r — IP's rule. The tolerance is therefore 0 mismatches.
    let all: Vec<usize> = d.events.iter().map(|e| e.pore).collect();
    let kept: Vec<usize> = all.iter().copied().filter(|&p| ip.is_invaded(p)).collect();
    let soft = all.len() - kept.len();
    let k = kept.len().min(ip.steps.len()).min(1000);
    let same = kept[..k].iter().zip(&ip.steps[..k]).filter(|(x, y)| **x == y.pore).count();
    let mismatches = k - same;
    let raw = all.iter().zip(&ip.steps).take(1000).filter(|(x, y)| **x == y.pore).count();
    let lcs = common_subsequence(
        &all[..all.len().min(1000)],
        &ip.steps[..ip.steps.len().min(1000)].iter().map(|s| s.pore).collect::<Vec<_>>(),
    );
    Ok(Outcome::new(
        "mismatches of the drainage order against IP with trapping, soft-trapped pores removed [-]",
        0.0,
        mismatches as f64,
        mismatches as f64,
        0.0,
    )
    .with_detail(format!(
        "L = {size} centre injection, λ = 0.3, Ca = 1e-9, implicit (max step 1 s): {} \
         invasions in {} steps, {seconds:.2} s; IP with trapping: {} to breakthrough. {soft} \
         drainage invasions enter water that IP traps (soft trapping: compressible water cut off \
         from the outlet is entered once p_g exceeds its raised threshold). With those removed, \
         the first {k} drainage invasions match IP position by position: {same} of {k}. \
         Without removing them, {raw} of the first 1000 positions agree and the longest common \
         subsequence is {lcs}: every soft-trapping event shifts the later positions by one.",
        d.events.len(),
        d.steps,
        ip.steps.len(),
    )))
}

fn run_timed(
    net: &Network,
    params: DrainageParameters,
    controls: DrainageControls,
) -> Result<(Drainage, f64), String> {
    let start = Instant::now();
    let d = drain(net, params, controls).map_err(text)?;
    Ok((d, start.elapsed().as_secs_f64()))
}

pub(crate) fn mass_balance(mode: Mode) -> Result<Outcome, String> {
    let size = if mode == Mode::Quick { 21 } else { 51 };
    let net = centre_lattice(size, 5).map_err(text)?;
    let mut worst: f64 = 0.0;
    let mut rows = Vec::new();
    for ca in [1e-4, 1e-2, 1e-1] {
        let params = fig89(ca, size).map_err(text)?;
        for (name, controls) in
            [("explicit 0.9×", explicit(0.9, LimitPolicy::Enforce)), ("implicit", implicit(1e-3))]
        {
            let (d, _) = run_timed(&net, params, controls)?;
            let gas = d.volumes.gas_volume();
            let e = d.volumes.relative_imbalance();
            let e_gas = (gas - d.swept_throat_volume).abs() / gas;
            worst = worst.max(e).max(e_gas);
            rows.push(format!(
                "Ca = {ca:e} {name}: water {e:.2e}, gas {e_gas:.2e}, slivers {:.2e} of the gas \
                 ({} invasions)",
                d.volumes.arrival_slivers / gas,
                d.events.len()
            ));
        }
    }
    Ok(Outcome::new(
        "worst relative imbalance, water and gas balances [-]",
        0.0,
        worst,
        worst,
        1e-10,
    )
    .with_detail(format!(
        "L = {size} centre injection, λ = 0.3, to breakthrough. Water: displaced by the menisci \
         through the pressure update = out of the drained boundary + compressibility storage \
         Σ c_t V (p − p0) + storage the invaded pores held. Gas: meniscus displacement + the \
         implicit arrival slivers (what is left of a throat when the backward-Euler arrival \
         search stops, ≤ 1e-10 of it; reported, not balanced) = Σ A (length − ℓ) from the \
         meniscus positions. Both close to round-off \
         (tolerance 1e-10 ≈ steps × ε). {}",
        rows.join("; ")
    )))
}

pub(crate) fn speed_accuracy(mode: Mode) -> Result<Outcome, String> {
    let size = if mode == Mode::Quick { 21 } else { 41 };
    let net = centre_lattice(size, 7).map_err(text)?;
    let params = fig89(1e-1, size).map_err(text)?;
    let invasions = 5;
    let cap = |c: DrainageControls| DrainageControls { max_invasions: invasions, ..c };
    let (reference, _) = run_timed(&net, params, cap(explicit(0.01, LimitPolicy::Enforce)))?;
    let t_ref = reference.time;
    let mut explicit_points = Vec::new();
    let mut implicit_points = Vec::new();
    let mut rows = Vec::new();
    for f in [0.9, 0.4, 0.16, 0.064] {
        let (d, s) = run_timed(&net, params, cap(explicit(f, LimitPolicy::Enforce)))?;
        let e = (d.time / t_ref - 1.0).abs();
        explicit_points.push([s, e.max(1e-16)]);
        rows.push(format!("explicit {f}×: {e:.2e} in {s:.3} s ({} steps)", d.steps));
    }
    for dt in [1e-10, 3e-11, 1e-11, 3e-12] {
        let (d, s) = run_timed(&net, params, cap(implicit(dt)))?;
        let e = (d.time / t_ref - 1.0).abs();
        implicit_points.push([s, e.max(1e-16)]);
        rows.push(format!("implicit Δt ≤ {dt:e} s: {e:.2e} in {s:.3} s ({} steps)", d.steps));
    }
    let best_implicit = implicit_points.last().map_or(f64::INFINITY, |p| p[1]);
    Ok(Outcome::new(
        "relative error of the time of the fifth invasion, finest implicit run [-]",
        t_ref,
        t_ref * (1.0 + best_implicit),
        best_implicit,
        1e-2,
    )
    .with_detail(format!(
        "L = {size} centre injection, λ = 0.3, Ca = 0.1; reference: explicit at 0.01× the limit \
             (t = {t_ref:e} s). Both schemes converge to it at first order in Δt, to the reference's own \
             error (≈ 1e-3); tolerance 1 % on the finest implicit step. {}",
        rows.join("; ")
    ))
    .with_chart(Chart {
        id: "speed-accuracy".into(),
        title: "Viscous drainage: explicit vs implicit pressure update".into(),
        x_label: "wall time [s]".into(),
        y_label: "relative error of t(5th invasion) [-]".into(),
        kind: ChartKind::SpeedAccuracy,
        series: vec![
            Series::new("explicit (0.9 … 0.064 × limit)", explicit_points),
            Series::new("implicit (Δt ≤ 1e-10 … 3e-12 s)", implicit_points),
        ],
    }))
}

/// V8: the CF → VF switch along Ca* for each disorder with a VF window (L/χ(λ) ≥ 100). Full
/// mode is the 6 × 6 grid at L = 200 (one seed per point); quick, L = 41 with 3 seeds.
pub(crate) fn phase_transition(mode: Mode) -> Result<Outcome, String> {
    let (size, disorders, ca_stars, seeds): (usize, &[f64], &[f64], usize) = match mode {
        Mode::Quick => (41, &[0.1, 0.3], &[0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0], 3),
        Mode::Full => (200, &[0.1, 0.2, 0.3, 0.45, 0.6, 0.8], &[0.1, 0.3, 1.0, 3.0, 10.0, 30.0], 1),
    };
    // Full mode: the `phase_diagram` example's seeds (base 1000), so that it reproduces the case.
    let base_seed = if mode == Mode::Quick { 100 } else { 1000 };
    let points = phase_grid(ca_stars, disorders, seeds, base_seed);
    let start = Instant::now();
    let results = run_phase_diagram(size, &points, 0, 1).map_err(text)?;
    let seconds = start.elapsed().as_secs_f64();
    let mut error: f64 = 0.0;
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut first_switch = f64::NAN;
    let mut undetermined = 0;
    for &lambda in disorders {
        let chi = capillary_core::disorder_factor(lambda).map_err(|e| e.to_string())?;
        let mut curve = Vec::new();
        let mut switch = None;
        for &ca in ca_stars {
            let here: Vec<&PhaseResult> = results
                .iter()
                .filter(|r| r.point.disorder == lambda && r.point.modified_capillary_number == ca)
                .collect();
            let vf = here.iter().filter(|r| r.regime == Regime::ViscousFingering).count();
            let judged = here.iter().filter(|r| r.regime != Regime::Undetermined).count();
            undetermined += here.len() - judged;
            if judged > 0 {
                curve.push([ca.log10(), vf as f64 / judged as f64]);
            }
            if switch.is_none() && 2 * vf > judged {
                switch = Some(ca);
            }
        }
        let window = size as f64 / chi;
        let judged = window >= 100.0;
        let miss = match switch {
            Some(s) if judged => (0.1f64.log10() - s.log10()).max(s.log10() - 1.0).max(0.0),
            None if judged => f64::INFINITY,
            _ => 0.0,
        };
        error = error.max(miss);
        if first_switch.is_nan() {
            first_switch = switch.unwrap_or(f64::NAN);
        }
        rows.push(format!(
            "λ = {lambda} (L/χ = {window:.0}, {}): first VF majority at Ca* = {}",
            if judged { "judged" } else { "no VF window, not judged" },
            switch.map_or("none".into(), |s| format!("{s}"))
        ));
        series.push(Series::new(format!("λ = {lambda}"), curve));
    }
    // Sandbox D_f (V7's estimator; needs L ≥ 128) per regime, against the report's 1.82 / 1.64.
    let sandbox_mean = |regime: Regime| {
        let values: Vec<f64> = results
            .iter()
            .filter(|r| r.regime == regime)
            .filter_map(|r| r.features.sandbox_dimension.as_ref().map(|f| f.dimension))
            .collect();
        if values.is_empty() {
            "not measured (L < 128)".to_string()
        } else {
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            format!("{mean:.3} over {} runs", values.len())
        }
    };
    rows.push(format!(
        "sandbox D_f (half-widths 4 … L/16): CF {} (report 1.82), VF {} (report 1.64)",
        sandbox_mean(Regime::CapillaryFingering),
        sandbox_mean(Regime::ViscousFingering)
    ));
    // Front roughness σ_r/⟨r⟩ per regime (reported, does not vote).
    let roughness = |regime: Regime| {
        let values: Vec<f64> = results
            .iter()
            .filter(|r| r.regime == regime)
            .map(|r| r.features.front_roughness)
            .collect();
        let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        format!("{mean:.3} ({lo:.3}–{hi:.3}, {} runs)", values.len())
    };
    rows.push(format!(
        "front roughness σ_r/⟨r⟩: CF {}, VF {}",
        roughness(Regime::CapillaryFingering),
        roughness(Regime::ViscousFingering)
    ));
    Ok(Outcome::new(
        "decades by which the CF→VF switch falls outside Ca* ∈ [0.1, 10] [-]",
        1.0,
        first_switch,
        error,
        0.0,
    )
    .with_detail(format!(
        "Centre injection to breakthrough, L = {size}, {seeds} seeds per point, implicit pressure \
             update, {} runs in {seconds:.1} s. Regime per run from the trapped-water fraction \
             against IP with trapping on the same lattice (CF when ≥ {CF_TRAPPING_SHARE} of it); \
             the switch is the first Ca* with a VF majority among the runs whose IP reference \
             traps water ({undetermined} undetermined runs left out). Only disorders with a viscous window \
             (Ca* = 1 at Ca ≤ 0.01, i.e. L/χ(λ) ≥ 100) are judged: above Ca ≈ 0.1 the water is \
             undrained at the pore scale and growth turns compact. Measured = switch for the first \
             λ. {}",
        results.len(),
        rows.join("; ")
    ))
    .with_chart(Chart {
        id: "phase-diagram".into(),
        title: format!("Fraction of runs classified VF, L = {size}"),
        x_label: "log10 Ca* [-]".into(),
        y_label: "VF fraction [-]".into(),
        kind: ChartKind::Lines,
        series,
    }))
}
