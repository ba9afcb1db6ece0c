//! The bead experiments of Holtzman et al. (2012) (seed L721–797): the Fig 99 patterns, the
//! Fig 100 phase boundaries, Eq 49's "5–6 orders of magnitude" and the critical diameter d_c.
//!
//! Report values: glass beads E = 70 GPa, μ_f = 0.3, cell L = 0.2 m, λ = 0.75 (L772);
//! η ≈ 1e-3 Pa·s, γ ≈ 0.07 N/m (L778); b = V/(πL²/4) "a few layers thick" (L793), taken as
//! b = 4d and varied over 2d–8d.

use capillary_core::DrainageRegime::*;
use capillary_core::*;

const D_FIG99: f64 = 360e-6;

fn experiment(q_ml_per_min: f64, w: f64, d: f64, b_over_d: f64) -> GranularExperiment {
    GranularExperiment::glass_beads(q_ml_per_min * MILLILITRE_PER_MINUTE, w, d, b_over_d * d)
        .unwrap()
}

fn relative_spread(values: &[f64]) -> f64 {
    let max = values.iter().copied().fold(f64::MIN, f64::max);
    let min = values.iter().copied().fold(f64::MAX, f64::min);
    max / min - 1.0
}

/// Fig 99 (L741): d = 360 µm; (a) w = 181 N, q = 100 mL/min; (b) w = 181 N, q = 0.1 mL/min;
/// (c) w = 3 N, q = 1 mL/min.
const FIG99: [(&str, f64, f64, DrainageRegime); 3] = [
    ("a", 100.0, 181.0, ViscousFingering),
    ("b", 0.1, 181.0, CapillaryFingering),
    ("c", 1.0, 3.0, Fracturing),
];

#[test]
fn fig99_patterns_are_vf_cf_fr_for_any_bed_of_two_to_eight_layers() {
    for (label, q, w, observed) in FIG99 {
        for b_over_d in [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] {
            let p = experiment(q, w, D_FIG99, b_over_d).predict();
            assert_eq!(p.classification.regime, observed, "Fig 99{label}, b = {b_over_d}d: {p}");
            // Clear of every boundary by more than the factor-3 band (no mixed pattern).
            assert!(!p.classification.is_transitional(), "Fig 99{label}, b = {b_over_d}d: {p}");
            assert!(p.frictional_sliding, "{p}");
        }
    }
    // At b = 4d, by hand: Ca* = η q L/(γ b d² χ) with χ(0.75) = 12/7 is 14.88 (a), 0.01488 (b),
    // 0.1488 (c); N_f = γL²(1 + Ca)/(μ_f w d) is 0.1498 (a), 0.1432 (b), 8.646 (c).
    let by_hand = [(14.884_354, 0.149_816), (0.014_884_354, 0.143_244), (0.148_843_54, 8.645_944)];
    for ((label, q, w, _), (ca_star, nf)) in FIG99.iter().zip(by_hand) {
        let g = experiment(*q, *w, D_FIG99, BED_THICKNESS_IN_DIAMETERS).dimensionless();
        assert!((g.modified_capillary_number / ca_star - 1.0).abs() < 1e-6, "{label}: {g:?}");
        assert!((g.fracturing_number / nf - 1.0).abs() < 1e-5, "{label}: {g:?}");
    }
}

#[test]
fn fig100a_ca_star_is_invariant_along_q_over_b_proportional_to_d_squared() {
    // w = 181 N. Ca* = η (q/b) L/(γ d² χ) = 1 on q/b = K d² with K = γχ/(ηL) = 600 1/s.
    let setup = GranularSetup::HOLTZMAN_2012;
    let chi = disorder_factor(setup.disorder()).unwrap();
    let (eta, gamma) = (setup.fluids().viscosity(), setup.fluids().surface_tension());
    let k = gamma * chi / (eta * setup.system_length());
    assert!((k / 600.0 - 1.0).abs() < 1e-15);
    let diameters = [100e-6, 200e-6, 360e-6, 500e-6, 1000e-6];
    let groups = |d: f64, factor: f64| {
        let b = BED_THICKNESS_IN_DIAMETERS * d;
        GranularExperiment::new(setup, factor * k * d * d * b, 181.0, d, b).unwrap()
    };
    let on_line: Vec<f64> = diameters
        .iter()
        .map(|&d| groups(d, 1.0).dimensionless().modified_capillary_number)
        .collect();
    // About 17 roundings (K, q, v, Ca, χ, Ca*) of at most ε/2 each.
    for ca_star in &on_line {
        assert!((ca_star - 1.0).abs() <= 16.0 * f64::EPSILON, "{on_line:?}");
    }
    // A wrong scaling (q/b ∝ d) is not invariant: Ca* falls tenfold over the decade of d.
    let wrong: Vec<f64> = diameters
        .iter()
        .map(|&d| groups(d, 1e-4 / d).dimensionless().modified_capillary_number)
        .collect();
    assert!(relative_spread(&wrong) > 8.0, "{wrong:?}");
    // The VF/CF boundary is the line: just above VF, just below CF; within a factor 3 the
    // other fingering regime is a neighbour (a VF/CF point), beyond it not.
    for &d in &diameters {
        let regime = |factor| groups(d, factor).predict().classification;
        assert!(groups(d, 1.0).dimensionless().fracturing_number < 1.0);
        assert_eq!(regime(1.0 + 1e-6).regime, ViscousFingering, "d = {d}");
        assert_eq!(regime(1.0 - 1e-6).regime, CapillaryFingering, "d = {d}");
        assert!(regime(2.0).neighbours.contains(&CapillaryFingering), "d = {d}");
        assert!(regime(0.5).neighbours.contains(&ViscousFingering), "d = {d}");
        assert!(!regime(4.0).neighbours.contains(&CapillaryFingering), "d = {d}");
        assert!(!regime(0.25).neighbours.contains(&ViscousFingering), "d = {d}");
    }
}

#[test]
fn fig100b_nf_is_invariant_along_w_proportional_to_one_over_d() {
    // q = 0.1 mL/min, b = 4d. N_f = 1 + Ca on w = w_c(d) = γL²/(μ_f d) (93 N at 100 µm, 9.3 N at
    // 1 mm), where Ca ≤ 6e-4.
    let setup = GranularSetup::HOLTZMAN_2012;
    let w_d = setup.fluids().surface_tension() * 0.04 / setup.material().friction_coefficient();
    let diameters = [100e-6, 200e-6, 360e-6, 500e-6, 1000e-6];
    let at = |d: f64, w: f64| experiment(0.1, w, d, BED_THICKNESS_IN_DIAMETERS);
    let mut on_line = Vec::new();
    for &d in &diameters {
        let g = at(d, w_d / d).dimensionless();
        assert!(g.capillary_number < 6e-4, "{g:?}");
        // The capillary part γL²/(μ_f w d) is 1 to rounding.
        let capillary_part = g.fracturing_number / (1.0 + g.capillary_number);
        assert!((capillary_part - 1.0).abs() <= 16.0 * f64::EPSILON, "{capillary_part}");
        on_line.push(g.fracturing_number);
        // The CF/FR boundary: 1% lighter fractures, 1% heavier fingers.
        assert_eq!(at(d, 0.99 * w_d / d).predict().classification.regime, Fracturing);
        assert_eq!(at(d, 1.01 * w_d / d).predict().classification.regime, CapillaryFingering);
    }
    assert!(relative_spread(&on_line) < 1e-3, "{on_line:?}");
    // A wrong scaling (w ∝ 1/d²) is not invariant.
    let wrong: Vec<f64> = diameters
        .iter()
        .map(|&d| at(d, w_d * 1e-4 / (d * d)).dimensionless().fracturing_number)
        .collect();
    assert!(relative_spread(&wrong) > 8.0, "{wrong:?}");
}

#[test]
fn fig100c_fracturing_does_not_depend_on_q_over_b() {
    // d = 360 µm, b = 4d; the FR/CF boundary is at w_c = γL²/(μ_f d) = 25.9 N.
    let q_decades: Vec<f64> = (0..=8).map(|i| 1e-4 * 10f64.powf(i as f64 / 2.0)).collect();
    for w in [3.0, 20.0, 35.0, 181.0] {
        // Four decades of q/b, 1e-4 to 1 mL/min, where Ca ≤ 4.6e-4 ≪ 1.
        let runs: Vec<GranularGroups> = q_decades
            .iter()
            .map(|&q| experiment(q, w, D_FIG99, BED_THICKNESS_IN_DIAMETERS).dimensionless())
            .collect();
        let nf: Vec<f64> = runs.iter().map(|g| g.fracturing_number).collect();
        assert!(relative_spread(&nf) < 1e-3, "w = {w}: {nf:?}");
        let ca_star: Vec<f64> = runs.iter().map(|g| g.modified_capillary_number).collect();
        assert!(relative_spread(&ca_star) > 9_000.0, "{ca_star:?}");
        // Over the report's range q = 0.01–100 mL/min (Ca ≤ 0.046) fracturing or not is
        // decided by w alone, while the fingering type changes with q.
        let fractures = w < 25.9;
        let mut fingering = Vec::new();
        for q in [0.01, 0.1, 1.0, 10.0, 100.0] {
            let regime = experiment(q, w, D_FIG99, BED_THICKNESS_IN_DIAMETERS)
                .predict()
                .classification
                .regime;
            assert_eq!(regime == Fracturing, fractures, "w = {w} N, q = {q} mL/min");
            fingering.push(regime);
        }
        if !fractures {
            assert_eq!(fingering.first(), Some(&CapillaryFingering), "w = {w}");
            assert_eq!(fingering.last(), Some(&ViscousFingering), "w = {w}");
        }
    }
}

#[test]
fn eq49_elastic_resistance_is_five_to_six_and_a_half_orders_above_friction() {
    // Seed L772: "5–6 orders of magnitude" for w = 3–181 N. By hand 2.388e6 (3 N, 10^6.38)
    // and 1.552e5 (181 N, 10^5.19); it does not depend on q, d or b.
    for w in [3.0, 10.0, 30.0, 100.0, 181.0] {
        for (q, d) in [(0.1, 360e-6), (100.0, 100e-6), (1.0, 1e-3)] {
            let p = experiment(q, w, d, BED_THICKNESS_IN_DIAMETERS).predict();
            let orders = p.groups.elastic_to_friction_ratio.log10();
            assert!((5.0..=6.5).contains(&orders), "w = {w}: 10^{orders}");
            assert!(p.frictional_sliding && !p.to_string().contains("does not apply"), "{p}");
        }
    }
    let ratio = |w| experiment(1.0, w, D_FIG99, 4.0).dimensionless().elastic_to_friction_ratio;
    assert!((ratio(3.0) / 2_387_616.252_218_895_6 - 1.0).abs() < 1e-13);
    assert!((ratio(181.0) / 155_212.363_784_051_7 - 1.0).abs() < 1e-13);
}

#[test]
fn predicted_regime_switches_to_fracturing_at_the_critical_diameter() {
    // q = 0.01 mL/min, b = 4d, so Ca(d_c) ≤ 2.3e-4. N_f = (d_c/d)(1 + Ca(d)) = 1 puts the
    // switch at d_s = d_c (1 + Ca(d_s)), i.e. d_s/d_c − 1 = Ca(d_c) + O(Ca²).
    let setup = GranularSetup::HOLTZMAN_2012;
    let (gamma, mu_f) = (setup.fluids().surface_tension(), setup.material().friction_coefficient());
    let fractures = |d: f64, w: f64| {
        experiment(0.01, w, d, BED_THICKNESS_IN_DIAMETERS).predict().classification.regime
            == Fracturing
    };
    for w in [3.0, 30.0, 181.0] {
        let dc = critical_particle_diameter(gamma, setup.system_length(), mu_f, w).unwrap();
        let ca_at_dc =
            experiment(0.01, w, dc, BED_THICKNESS_IN_DIAMETERS).dimensionless().capillary_number;
        assert!(ca_at_dc < 2.3e-4, "w = {w}: Ca(d_c) = {ca_at_dc}");
        let (mut fine, mut coarse) = (dc / 10.0, dc * 10.0);
        assert!(fractures(fine, w) && !fractures(coarse, w), "w = {w}");
        for _ in 0..80 {
            let mid = 0.5 * (fine + coarse);
            if fractures(mid, w) { fine = mid } else { coarse = mid }
        }
        let shift = fine / dc - 1.0;
        assert!((shift - ca_at_dc).abs() <= 3.0 * ca_at_dc * ca_at_dc + 1e-12, "w = {w}: {shift}");
        assert!(shift < 1e-3);
        assert!(fractures(dc * (1.0 - 1e-3), w) && !fractures(dc * (1.0 + 1e-3), w), "w = {w}");
    }
    // At 181 N (Fig 99a, b) d_c = γL²/(μ_f w) = 51.6 µm, far below the 360 µm beads, which
    // fracture only under less than 25.9 N (Fig 99c: 3 N).
    let dc = critical_particle_diameter(gamma, 0.2, mu_f, 181.0).unwrap();
    assert!((dc / 5.156_537_753_222_836e-5 - 1.0).abs() < 1e-14);
}
