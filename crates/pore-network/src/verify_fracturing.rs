//! V9 (Fig 91, Fig 93): at Ca* ≈ 10, drainage on the deformable lattice turns from fingering to
//! fracturing as the fracturing number N_f (Eq 46) grows, the switch lying within
//! N_f ∈ [0.1, 10]; FR patterns have D_f near 1.43 (L616).

use crate::{PhaseResult, Regime, fracture_grid, run_phase_diagram};
use seep_core::verification::{Chart, ChartKind, Mode, Outcome, Series};

/// The V9 sweep's Ca* (Fig 93: Ca* ≈ 10) and disorder (Fig 93 gives none; Fig 92's λ = 0.1, and
/// lower disorder favours fracturing, L705).
const CA_STAR: f64 = 10.0;
const DISORDER: f64 = 0.1;

pub(crate) fn fracturing_transition(mode: Mode) -> Result<Outcome, String> {
    let size = if mode == Mode::Quick { 31 } else { 61 };
    let numbers = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0];
    let points = fracture_grid(&[CA_STAR], &numbers, DISORDER, 1, 91);
    let start = std::time::Instant::now();
    let results = run_phase_diagram(size, &points, 0, 1).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    let n_f = |r: &PhaseResult| r.point.fracturing_number.unwrap_or(f64::NAN);
    let fractured = |r: &PhaseResult| r.regime == Regime::Fracturing;
    // The switch: between the last fingering point and the first FR point above it (geometric
    // mean); every point beyond it must be FR too.
    let first_fr = results.iter().position(fractured);
    let switch =
        first_fr.filter(|&k| k > 0).map(|k| (n_f(&results[k - 1]) * n_f(&results[k])).sqrt());
    let monotone = first_fr.is_some_and(|k| results[k..].iter().all(fractured));
    let error = match switch {
        Some(s) if monotone => (0.1 / s).log10().max((s / 10.0).log10()).max(0.0),
        _ => f64::INFINITY,
    };
    let fr_dimensions: Vec<f64> = results
        .iter()
        .filter(|r| fractured(r))
        .map(|r| r.features.box_dimension.dimension)
        .collect();
    let rows: Vec<String> = results
        .iter()
        .map(|r| {
            format!(
                "N_f = {}: {:?}, {:.3} of invasions through opened throats, {} springs open, \
                 D_box {:.3}, ε0 = {:.2e}, {:.1} s",
                n_f(r),
                r.regime,
                r.fracture_share,
                r.open_springs,
                r.features.box_dimension.dimension,
                r.prestrain,
                r.seconds
            )
        })
        .collect();
    Ok(Outcome::new(
        "decades by which the fingering → FR switch lies outside N_f ∈ [0.1, 10] [-]",
        0.0,
        switch.unwrap_or(f64::NAN),
        error,
        0.0,
    )
    .with_detail(format!(
        "{size}×{size}, λ = {DISORDER}, Ca* = {CA_STAR}, E* = 1 GPa, rigid box, N_f set by ε0 \
         (Eq 46): switch at N_f = {} ({}monotone); FR D_box {:?} (report 1.43, L616); {}; \
         {seconds:.1} s in all.",
        switch.map_or("none".into(), |s| format!("{s:.3}")),
        if monotone { "" } else { "not " },
        fr_dimensions,
        rows.join("; ")
    ))
    .with_chart(Chart {
        id: "fr-share".into(),
        title: "Invasions through opened throats against N_f at Ca* = 10 (Fig 93 analogue)".into(),
        x_label: "log10 N_f [-]".into(),
        y_label: "share of invasions through throats opened by > λ [-]".into(),
        kind: ChartKind::Lines,
        series: vec![Series::new(
            "seep",
            results.iter().map(|r| [n_f(r).log10(), r.fracture_share]).collect(),
        )],
    }))
}
