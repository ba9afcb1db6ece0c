//! Fracturing (FR) among the invasion regimes (SPEC §3.4 item 5, Fig 91; L602–606, L705): on a
//! deformable lattice, a throat the grains have opened by more than the aperture disorder
//! itself (r/r0 − 1 > λ) was chosen by the deformation, not by the disorder: "fracturing allows
//! gas invasion at a capillary pressure lower than the original threshold p_c^e in the
//! undeformed system" (L705). A pattern is FR when at least [`FR_SHARE`] of its invasions went
//! through such throats; otherwise the rigid classifier ([`classify`]) decides between CF and VF.
//! The fractal dimension is reported beside it (D_f ≈ 1.43 for FR, L616), not voted with, for
//! the reason `pattern_regime` gives.

use crate::{Error, Network, PatternFeatures, Regime, classify};

/// The share of invasions through opened throats at which a pattern is FR [-].
pub const FR_SHARE: f64 = 0.5;

/// The share of `invasions` — (throat, its aperture when it was invaded [m]) — through throats
/// wider than (1 + `opening`) times their aperture in `undeformed` (the network before any
/// deformation); `opening` is typically the disorder λ [-]. 0 without invasions.
pub fn fracture_share(
    undeformed: &Network,
    invasions: impl IntoIterator<Item = (usize, f64)>,
    opening: f64,
) -> Result<f64, Error> {
    let opening = seep_core::require("opening", opening, "-", seep_core::Allowed::POSITIVE)?;
    let (mut opened, mut count) = (0usize, 0usize);
    for (t, aperture) in invasions {
        if t >= undeformed.throat_count() {
            return Err(Error::at("invasions", count, format!("throat {t} does not exist")));
        }
        if !(aperture.is_finite() && aperture > 0.0) {
            return Err(Error::at("invasions", count, format!("aperture {aperture} m")));
        }
        opened += usize::from(aperture > (1.0 + opening) * undeformed.aperture(t));
        count += 1;
    }
    Ok(if count == 0 { 0.0 } else { opened as f64 / count as f64 })
}

/// FR when `fracture_share` ≥ [`FR_SHARE`], else [`classify`] (CF/VF from the trapped water
/// against invasion percolation's `ip_trapped_fraction`).
pub fn classify_deformable(
    features: &PatternFeatures,
    ip_trapped_fraction: f64,
    fracture_share: f64,
) -> Regime {
    if fracture_share >= FR_SHARE {
        Regime::Fracturing
    } else {
        classify(features, ip_trapped_fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Injection, SquareLattice, pattern_features};

    #[test]
    fn invasions_through_throats_opened_past_the_disorder_make_a_fracture() {
        let net = SquareLattice::report(21, 0.3, Injection::Centre).build(1).unwrap();
        let r = |t: usize| net.aperture(t);
        // Undeformed, or opened by less than λ = 0.3: not FR.
        let within = [(0, r(0)), (5, r(5) * 1.29), (9, r(9) * 0.8)];
        assert_eq!(fracture_share(&net, within, 0.3).unwrap(), 0.0);
        let mixed = [(0, r(0)), (5, r(5) * 1.31), (9, r(9) * 2.0), (12, r(12))];
        assert_eq!(fracture_share(&net, mixed, 0.3).unwrap(), 0.5);
        assert_eq!(fracture_share(&net, [], 0.3).unwrap(), 0.0);
        assert!(fracture_share(&net, [(10_000, 1e-7)], 0.3).is_err());
        assert!(fracture_share(&net, [(0, f64::NAN)], 0.3).is_err());
        assert!(fracture_share(&net, [(0, 1e-7)], 0.0).is_err());
        let finger: Vec<bool> =
            (0..net.pore_count()).map(|p| p / 21 == 10 && p % 21 >= 10).collect();
        let thin = pattern_features(&net, &finger, 21).unwrap();
        assert_eq!(classify_deformable(&thin, 0.1, 0.5), Regime::Fracturing);
        assert_eq!(classify_deformable(&thin, 0.1, 0.49), Regime::ViscousFingering);
    }
}
