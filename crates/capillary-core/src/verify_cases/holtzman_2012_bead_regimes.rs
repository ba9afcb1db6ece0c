//! CAP-5 — the three Fig 99 bead experiments land in the regimes the report observed, on the
//! (Ca*, N_f) diagram of Fig 101, for any bed of two to eight layers.
//!
//! Reference: Holtzman, Szulczewski & Juanes (2012), "Capillary fracturing in granular media"
//! (seed L721–797): Fig 99 (L741) shows viscous fingering (a), capillary fingering (b) and
//! fracturing (c); Fig 101 (L780, L791) places FR at N_f ≫ 1 and the CF/VF transition at Ca* ≈ 1.
//! Goal: Eq 48 and Eq 50 with the report's material values classify each experiment as observed,
//! whatever the unstated bed thickness b ("a few layers thick", L793) within 2d–8d.
//!
//! ```text
//!   N_f                               Ca* = η q L/(γ b d² χ(λ))           (Eq 48)
//!    │  ● c (FR)                      N_f = γL²(1 + Ca)/(μ_f w d)          (Eq 50)
//!  1 ┼───────────────────────         (a) w = 181 N, q = 100 mL/min
//!    │ ● b (CF)   │    ● a (VF)       (b) w = 181 N, q = 0.1 mL/min
//!    └────────────┼────────── Ca*     (c) w = 3 N,   q = 1 mL/min
//!                 1
//! ```
//!
//! Parameters: d = 360 µm, b = 2d, 3d, …, 8d; glass E = 70 GPa, μ_f = 0.3, L = 0.2 m,
//! λ = 0.75 (L772); η = 1e-3 Pa·s, γ = 0.07 N/m (L778).
//!
//! Tolerance 0 misclassified of 21: the regime is categorical, and every prediction sits more
//! than a factor 6 from the nearest boundary (reported as the margin), so neither rounding nor
//! the choice of b within the range can flip it; one mismatch is a wrong formula or constant.

use super::text;
use crate::{
    DrainageRegime, GranularExperiment, GranularGroups, GranularSetup, MILLILITRE_PER_MINUTE,
    critical_particle_diameter,
};
use seep_core::verification::{Chart, ChartKind, Mode, Outcome, Series};

const BEAD_DIAMETER: f64 = 360e-6;
const BED_LAYERS: [f64; 7] = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];

/// Factor by which a point clears the boundaries of its own regime (Fig 101).
fn margin(regime: DrainageRegime, g: &GranularGroups) -> f64 {
    let (ca, nf) = (g.modified_capillary_number, g.fracturing_number);
    match regime {
        DrainageRegime::Fracturing => nf,
        DrainageRegime::ViscousFingering => ca.min(1.0 / nf),
        DrainageRegime::CapillaryFingering => (1.0 / ca).min(1.0 / nf),
    }
}

pub(super) fn run(_mode: Mode) -> Result<Outcome, String> {
    let experiments = [
        ("a", 100.0, 181.0, DrainageRegime::ViscousFingering),
        ("b", 0.1, 181.0, DrainageRegime::CapillaryFingering),
        ("c", 1.0, 3.0, DrainageRegime::Fracturing),
    ];
    let mut misclassified = Vec::new();
    let mut worst_margin = f64::INFINITY;
    let mut series = Vec::new();
    let mut at_4d = Vec::new();
    for (label, q, w, observed) in experiments {
        let mut points = Vec::new();
        for layers in BED_LAYERS {
            let d = BEAD_DIAMETER;
            let p = GranularExperiment::glass_beads(q * MILLILITRE_PER_MINUTE, w, d, layers * d)
                .map_err(text)?
                .predict();
            let g = p.groups;
            let regime = p.classification.regime;
            if regime != observed || !p.frictional_sliding {
                misclassified.push(format!("Fig 99{label} at b = {layers}d: {p}"));
            } else {
                worst_margin = worst_margin.min(margin(regime, &g));
            }
            if layers == 4.0 {
                at_4d.push(format!("({label}) {p}"));
            }
            points.push([g.modified_capillary_number, g.fracturing_number]);
        }
        series.push(Series::new(
            format!("Fig 99{label}, observed {}, b = 2d…8d", observed.abbreviation()),
            points,
        ));
    }
    series.push(Series::new("N_f = 1 (FR above)", vec![[1e-3, 1.0], [1e2, 1.0]]));
    series.push(Series::new("Ca* = 1 (VF right, N_f < 1)", vec![[1.0, 1e-2], [1.0, 1.0]]));
    let setup = GranularSetup::HOLTZMAN_2012;
    let dc = critical_particle_diameter(
        setup.fluids().surface_tension(),
        setup.system_length(),
        setup.material().friction_coefficient(),
        181.0,
    )
    .map_err(text)?;
    let chart = Chart {
        id: "fig101-bead-experiments".into(),
        title: "Fig 99 experiments on the Fig 101 diagram (Eq 48, Eq 50)".into(),
        x_label: "modified capillary number Ca* [-]".into(),
        y_label: "fracturing number N_f [-]".into(),
        kind: ChartKind::LogLog,
        series,
    };
    let count = misclassified.len() as f64;
    let detail = if misclassified.is_empty() {
        format!(
            "at b = 4d: {}; every prediction clears its boundaries by ≥ {worst_margin:.1}×; \
             d_c at 181 N = {:.1} µm (L782)",
            at_4d.join("; "),
            dc * 1e6
        )
    } else {
        misclassified.join("; ")
    };
    Ok(Outcome::new(
        "Fig 99 experiments misclassified on Fig 101, 3 experiments × 7 bed thicknesses [count]",
        0.0,
        count,
        count,
        0.0,
    )
    .with_detail(detail)
    .with_chart(chart))
}
