//! The hydrate-dissociation cases (V10 and NET-6): the Fig 96 permeability sweep against the
//! capillary bounds with self-preservation at every step, the Fig 95 timescale contrast, and the
//! methane balance of a Fig 94 run.

use crate::{
    Dissociation, DissociationControls, DissociationPhysics, DissociationScene, FR_SHARE,
    fracture_share,
};
use hydrate_kinetics::{KimBishnoi, Kwon2006};
use rayon::prelude::*;
use seep_core::eos::IdealGas;
use seep_core::verification::{Chart, ChartKind, Mode, Outcome, Series, median};
use std::sync::OnceLock;
use std::time::Instant;

/// Runs until the hydrate is used up (or at P_eq) and no meniscus is driven, within 2000 s.
const CONTROLS: DissociationControls = DissociationControls {
    duration: 2000.0,
    max_step: 1.0,
    max_steps: 10_000_000,
    stop_when_dissociated: true,
};

/// The scene at the verification size: L pores a side and `blocks` 3×3 crystals.
fn sized(mut scene: DissociationScene, mode: Mode) -> DissociationScene {
    if mode == Mode::Quick {
        scene.lattice.size = 40;
        scene.hydrate.count = 2;
    }
    scene
}

/// Runs a scene (on its deformable lattice); self-preservation (p_g < P_eq at every step) is a
/// hard check: `dissociate` returns an error if any cluster reaches P_eq, and the recorded ratio
/// must stay below 1.
fn run(scene: &DissociationScene) -> Result<(Dissociation, f64), String> {
    let eos = IdealGas::methane();
    let physics = DissociationPhysics {
        kinetics: KimBishnoi::CLARKE_BISHNOI_2001,
        eos: &eos,
        curve: &Kwon2006,
    };
    let start = Instant::now();
    let d = scene.run(physics, CONTROLS).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    if d.highest_equilibrium_ratio >= 1.0 || !d.finished {
        return Err(format!(
            "r̄ = {:e} m, L = {}: p_g/P_eq reached {}, finished {} (at {} s)",
            scene.lattice.mean_aperture,
            scene.lattice.size,
            d.highest_equilibrium_ratio,
            d.finished,
            d.time
        ));
    }
    Ok((d, seconds))
}

/// One run of the Fig 96 sweep: β, the scene, the run, its wall time [s].
type SweepRun = (f64, DissociationScene, Dissociation, f64);

/// The Fig 96 β sweep (rayon, each run on its own), computed once per mode for both cases.
fn sweep(mode: Mode) -> &'static Result<Vec<SweepRun>, String> {
    static QUICK: OnceLock<Result<Vec<SweepRun>, String>> = OnceLock::new();
    static FULL: OnceLock<Result<Vec<SweepRun>, String>> = OnceLock::new();
    let betas: &[f64] = match mode {
        Mode::Quick => &[1.0, 5.0, 20.0],
        Mode::Full => &[1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0],
    };
    let cell = if mode == Mode::Quick { &QUICK } else { &FULL };
    cell.get_or_init(|| {
        betas
            .par_iter()
            .map(|&beta| {
                let scene = sized(DissociationScene::fig96(beta), mode);
                run(&scene).map(|(d, s)| (beta, scene, d, s))
            })
            .collect()
    })
}

/// Where p_ex sits in the capillary band: 0 at p_c,min, 1 at p_c,max [-].
fn band_position(scene: &DissociationScene, d: &Dissociation) -> f64 {
    let (low, high) = scene.capillary_bounds();
    (d.peak_mean_overpressure - low) / (high - low)
}

/// V10, Fig 96: the mean overpressure p_ex = max p̄_g − p0 of each β lies between
/// p_c,min = 2γ/((1+λ) r̄) and p_c,max = 2γ/((1−λ) r̄) in at least 90 % of the runs.
pub(crate) fn overpressure_sweep(mode: Mode) -> Result<Outcome, String> {
    let runs = sweep(mode).as_ref().map_err(Clone::clone)?;
    let mut rows = Vec::new();
    let (mut outside, mut highest_ratio) = (0, 0.0f64);
    let (mut measured, mut low_line, mut high_line) = (Vec::new(), Vec::new(), Vec::new());
    for (beta, scene, d, seconds) in runs {
        let (low, high) = scene.capillary_bounds();
        let p_ex = d.peak_mean_overpressure;
        let inside = p_ex > low && p_ex < high;
        outside += usize::from(!inside);
        highest_ratio = highest_ratio.max(d.highest_equilibrium_ratio);
        let (a, r) = (scene.lattice.pore_size, scene.lattice.mean_aperture);
        // The uniform lattice's Darcy permeability π r̄⁴/(8 (2a)²) (NET-5), in millidarcy.
        let k_md = std::f64::consts::PI * r.powi(4) / (8.0 * (2.0 * a).powi(2)) / 9.869_233e-16;
        measured.push([k_md, p_ex / 1e6]);
        low_line.push([k_md, low / 1e6]);
        high_line.push([k_md, high / 1e6]);
        rows.push(format!(
            "β = {beta}: p_ex {:.4} MPa in [{:.4}, {:.4}] (at {:.2} of the band), {} invasions, \
             {:.1} s simulated, {:.1} s wall",
            p_ex / 1e6,
            low / 1e6,
            high / 1e6,
            band_position(scene, d),
            d.events.len(),
            d.time,
            seconds
        ));
    }
    let fraction = outside as f64 / runs.len() as f64;
    let l = runs[0].1.lattice.size;
    Ok(Outcome::new(
        "share of the Fig 96 runs whose p_ex lies outside [p_c,min, p_c,max] [-]",
        0.0,
        fraction,
        fraction,
        0.1,
    )
    .with_detail(format!(
        "{l}×{l}, λ = 0.1, ΔT = 10 °C, E* = 2 GPa, ε0 = 0.01 (rigid box), {} blocks of 3×3 \
         crystals; p_g/P_eq ≤ {highest_ratio:.4} over every step of every run. {}.",
        runs[0].1.hydrate.count,
        rows.join("; ")
    ))
    .with_chart(Chart {
        id: "fig96-overpressure".into(),
        title: "Mean overpressure against permeability (Fig 96 analogue)".into(),
        x_label: "lattice permeability [mD]".into(),
        y_label: "p_ex [MPa]".into(),
        kind: ChartKind::LogLog,
        series: vec![
            Series::new("p_ex (seep)", measured),
            Series::new("p_c,min = 2γ/((1+λ) r̄)", low_line),
            Series::new("p_c,max = 2γ/((1−λ) r̄)", high_line),
        ],
    }))
}

/// V10, Fig 96: p_ex moves towards p_c,min as the permeability falls (deformation and the
/// sampling of only the widest throats, L705): the band position of the least permeable run is
/// below that of the most permeable one.
pub(crate) fn overpressure_trend(mode: Mode) -> Result<Outcome, String> {
    let runs = sweep(mode).as_ref().map_err(Clone::clone)?;
    let (first, last) = (&runs[0], &runs[runs.len() - 1]);
    let (high_k, low_k) = (band_position(&first.1, &first.2), band_position(&last.1, &last.2));
    let positions: Vec<String> =
        runs.iter().map(|r| format!("β = {}: {:.3}", r.0, band_position(&r.1, &r.2))).collect();
    let change = low_k - high_k;
    Ok(Outcome::new(
        "band position (p_ex − p_c,min)/(p_c,max − p_c,min) at the lowest permeability minus at \
         the highest [-]",
        0.0,
        change,
        change.max(0.0),
        0.0,
    )
    .with_detail(format!(
        "β = {} (most permeable) {high_k:.3} → β = {} (least) {low_k:.3}; all: {}. The rigid \
         lattice gives 0.20 / 0.26 / 0.24 at β = 1 / 10 / 20 (100², `docs/pore-network.md`).",
        first.0,
        last.0,
        positions.join(", ")
    )))
}

/// V10, Fig 95: dissociation builds pressure much more slowly than drainage dissipates it:
/// median t_d / median t_p ≥ 10⁴ (report: t_d ~ 1 s, t_p ~ 10⁻⁵ s).
pub(crate) fn timescales(mode: Mode) -> Result<Outcome, String> {
    let scene = sized(DissociationScene::fig95(), mode);
    let (d, seconds) = run(&scene)?;
    let t_p = median(d.relaxation_times(1.0));
    let t_d = median(d.buildup_times.clone());
    let ratio = t_d / t_p;
    let series = |f: fn(&crate::DissociationRecord) -> f64| {
        d.records.iter().map(|r| [r.time, f(r) / 1e6]).collect::<Vec<_>>()
    };
    let l = scene.lattice.size;
    Ok(Outcome::new("10⁴ / (median t_d / median t_p) [-]", 1.0, 1e4 / ratio, 1e4 / ratio, 1.0)
        .with_detail(format!(
            "{l}×{l}, λ = 0.1, ΔT = 1.5 °C: t_p median {t_p:.3e} s over {} invasions (peak of the \
             largest water overpressure to 1/e above its plateau), t_d median {t_d:.3e} s \
             ((P_eq − p_g)/ṗ_g when the tracked cluster's menisci come to rest), ratio \
             {ratio:.3e}; p_g/P_eq ≤ {:.4}; {} steps, {seconds:.2} s.",
            d.events.len(),
            d.highest_equilibrium_ratio,
            d.steps
        ))
        .with_chart(Chart {
            id: "fig95-pressures".into(),
            title: "Pressures during dissociation (Fig 95 analogue)".into(),
            x_label: "time [s]".into(),
            y_label: "pressure [MPa]".into(),
            kind: ChartKind::Lines,
            series: vec![
                Series::new("p_g, tracked cluster", series(|r| r.tracked_gas_pressure)),
                Series::new("p̄_g", series(|r| r.mean_gas_pressure)),
                Series::new(
                    "p_w ahead of it",
                    d.records
                        .iter()
                        .filter(|r| r.adjacent_water_pressure.is_finite())
                        .map(|r| [r.time, r.adjacent_water_pressure / 1e6])
                        .collect(),
                ),
            ],
        }))
}

/// NET-7, Fig 97: on the deformable lattice, the less permeable sample (β = 10) is invaded by
/// fracture opening and the more permeable one (β = 1) by fingering — by the FR classifier
/// (`classify_deformable`: FR when at least half the invasions went through throats the grains
/// opened by more than the disorder λ, L705).
pub(crate) fn fig97_fracture(mode: Mode) -> Result<Outcome, String> {
    let results: Vec<(f64, Dissociation, f64, f64, f64)> = [1.0, 10.0]
        .par_iter()
        .map(|&beta| {
            let scene = sized(DissociationScene::fig97(beta), mode);
            let n_f = scene.fracturing_number().map_err(|e| e.to_string())?.unwrap_or(f64::NAN);
            let (network, _) = scene.build().map_err(|e| e.to_string())?;
            let (d, seconds) = run(&scene)?;
            let share = fracture_share(
                &network,
                d.events.iter().map(|e| (e.throat, e.aperture)),
                scene.lattice.disorder,
            )
            .map_err(|e| e.to_string())?;
            Ok((beta, d, share, seconds, n_f))
        })
        .collect::<Result<_, String>>()?;
    let fractured = |share: f64| share >= FR_SHARE;
    let wrong = usize::from(fractured(results[0].2)) + usize::from(!fractured(results[1].2));
    let rows: Vec<String> = results
        .iter()
        .map(|(beta, d, share, seconds, n_f)| {
            format!(
                "β = {beta} (N_f = {n_f:.3}): {:.3} of {} invasions through throats opened by > λ ({}), {} \
                 springs open, p_ex {:.4} MPa, {seconds:.1} s",
                share,
                d.events.len(),
                if fractured(*share) { "FR" } else { "fingering" },
                d.records.last().map_or(0, |r| r.open_springs),
                d.peak_mean_overpressure / 1e6
            )
        })
        .collect();
    let l = sized(DissociationScene::fig97(1.0), mode).lattice.size;
    Ok(Outcome::new(
        "samples of Fig 97 misclassified (β = 10 must be FR, β = 1 not) [-]",
        0.0,
        wrong as f64,
        wrong as f64,
        0.0,
    )
    .with_detail(format!(
        "{l}×{l}, λ = 0.05, E* = 1.85 GPa, ε0 = 1e-3 (our choice, the report gives none), \
         crystals near the centre: {}.",
        rows.join("; ")
    )))
}

/// NET-6: methane in hydrate + gas over a Fig 94 run (ΔT = 10 °C, λ = 0.2) is conserved to
/// 10⁻⁹ relative through dissociation, invasions and cluster merging.
pub(crate) fn methane_balance(mode: Mode) -> Result<Outcome, String> {
    let mut scene = DissociationScene::fig94();
    scene.lattice.size = if mode == Mode::Quick { 40 } else { 100 };
    scene.hydrate.count = if mode == Mode::Quick { 3 } else { 12 };
    let (d, seconds) = run(&scene)?;
    let imbalance = d.methane_imbalance();
    let l = scene.lattice.size;
    Ok(Outcome::new("|methane end − start| / start [-]", 0.0, imbalance, imbalance, 1e-9)
        .with_detail(format!(
            "{l}×{l}, λ = 0.2, ΔT = 10 °C, {} blocks: {:.4e} mol at the start, {} invasions, \
             {:.2e} mol left in hydrate after {:.1} s; {} steps, {seconds:.2} s.",
            scene.hydrate.count,
            d.methane.0,
            d.events.len(),
            d.records.last().map_or(f64::NAN, |r| r.hydrate_moles),
            d.time,
            d.steps
        )))
}
