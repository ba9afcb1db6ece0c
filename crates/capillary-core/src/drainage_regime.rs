//! Drainage regimes (capillary fingering, viscous fingering, fracturing) and the classification
//! of a point (Ca*, N_f) of the phase diagram of Holtzman et al. (2012), Fig 101 (seed L780,
//! caption L791).
//!
//! ```text
//!   N_f
//!    │            FR                 fracturing where N_f > 1;
//!  1 ┼──────────────────────────     below, viscous fingering where Ca* > 1,
//!    │     CF      │     VF          capillary fingering otherwise
//!    └─────────────┼──────────── Ca*
//!                  1
//! ```
//!
//! The report draws the boundaries as dashed lines at "approximate locations" and says the
//! regimes "display transition zones" (L745). A classification therefore also lists the regimes
//! found within a factor `band` of the point in Ca* and in N_f (default [`TRANSITION_BAND`]).

use crate::error::Error;
use seep_core::{Allowed, require};
use std::fmt;

/// Ca* at the capillary/viscous fingering boundary of Fig 101 (seed L780: "Ca* ≈ 1") [-].
pub const VISCOUS_FINGERING_BOUNDARY: f64 = 1.0;

/// N_f at the fingering/fracturing boundary of Fig 101 (seed L780, Fig 91: N_f ≈ 1) [-].
pub const FRACTURING_BOUNDARY: f64 = 1.0;

/// Default half-width of the transition zones: a point is transitional when a regime other than
/// its own lies within this factor of it in Ca* or N_f (our reading of "transition zones",
/// seed L745; Fig 100a marks VF/CF points) [-].
pub const TRANSITION_BAND: f64 = 3.0;

/// The drainage regimes of the bead experiments (Fig 99–101) and of the lattice models
/// (Fig 90–91), in the order capillary fingering, viscous fingering, fracturing.
///
/// ```
/// use capillary_core::DrainageRegime;
/// assert_eq!(DrainageRegime::Fracturing.abbreviation(), "FR");
/// assert_eq!(DrainageRegime::ViscousFingering.to_string(), "viscous fingering");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DrainageRegime {
    /// Capillary fingering: intermittent, irregular invasion that traps water (Fig 99b).
    CapillaryFingering,
    /// Viscous fingering: thin radial fingers growing at many tips at once (Fig 99a).
    ViscousFingering,
    /// Capillary fracturing: grains pushed apart, long straight fingers (Fig 99c).
    Fracturing,
}

impl DrainageRegime {
    /// All regimes, in order.
    pub const ALL: [DrainageRegime; 3] = [
        DrainageRegime::CapillaryFingering,
        DrainageRegime::ViscousFingering,
        DrainageRegime::Fracturing,
    ];

    /// The report's abbreviation: `CF`, `VF` or `FR` (Fig 100–101).
    pub fn abbreviation(self) -> &'static str {
        match self {
            DrainageRegime::CapillaryFingering => "CF",
            DrainageRegime::ViscousFingering => "VF",
            DrainageRegime::Fracturing => "FR",
        }
    }
}

impl fmt::Display for DrainageRegime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DrainageRegime::CapillaryFingering => "capillary fingering",
            DrainageRegime::ViscousFingering => "viscous fingering",
            DrainageRegime::Fracturing => "fracturing",
        })
    }
}

/// The regime of a point of the Fig 101 diagram and the other regimes within its transition band.
///
/// Displays as the report's labels: `VF`, or `VF/CF` for a viscous-fingering point near the
/// capillary-fingering boundary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DrainageClassification {
    /// The regime on the point's side of both boundaries.
    pub regime: DrainageRegime,
    /// The other regimes within the band, in [`DrainageRegime::ALL`] order; empty when the point
    /// is clear of every boundary.
    pub neighbours: Vec<DrainageRegime>,
}

impl DrainageClassification {
    /// Whether the point lies in a transition zone (some other regime within the band).
    pub fn is_transitional(&self) -> bool {
        !self.neighbours.is_empty()
    }
}

impl fmt::Display for DrainageClassification {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.regime.abbreviation())?;
        for n in &self.neighbours {
            write!(f, "/{}", n.abbreviation())?;
        }
        Ok(())
    }
}

/// The regimes that meet the box [Ca*_lo, Ca*_hi] × [N_f_lo, N_f_hi] of the diagram, in order.
fn regimes_in(ca: (f64, f64), nf: (f64, f64)) -> impl Iterator<Item = DrainageRegime> {
    let fingering = nf.0 <= FRACTURING_BOUNDARY;
    [
        fingering && ca.0 <= VISCOUS_FINGERING_BOUNDARY,
        fingering && ca.1 > VISCOUS_FINGERING_BOUNDARY,
        nf.1 > FRACTURING_BOUNDARY,
    ]
    .into_iter()
    .zip(DrainageRegime::ALL)
    .filter_map(|(inside, regime)| inside.then_some(regime))
}

/// Classifies a point of the Fig 101 diagram from its `modified_capillary_number` Ca* ≥ 0
/// (Eq 48) [-] and `fracturing_number` N_f ≥ 0 (Eq 50 or Eq 46) [-]: fracturing when
/// N_f > 1, else viscous fingering when Ca* > 1, else capillary fingering. The neighbours are
/// the other regimes met by changing Ca* and N_f each by at most a factor `band` ≥ 1 [-]
/// (use [`TRANSITION_BAND`]; `band` = 1 lists none).
///
/// ```
/// use capillary_core::{DrainageRegime, TRANSITION_BAND, classify_drainage};
/// let c = classify_drainage(2.0, 0.1, TRANSITION_BAND)?;
/// assert_eq!(c.regime, DrainageRegime::ViscousFingering);
/// assert_eq!(c.to_string(), "VF/CF");
/// assert!(!classify_drainage(20.0, 0.1, TRANSITION_BAND)?.is_transitional());
/// # Ok::<(), capillary_core::Error>(())
/// ```
pub fn classify_drainage(
    modified_capillary_number: f64,
    fracturing_number: f64,
    band: f64,
) -> Result<DrainageClassification, Error> {
    let ca = require(
        "modified_capillary_number",
        modified_capillary_number,
        "-",
        Allowed::NON_NEGATIVE,
    )?;
    let nf = require("fracturing_number", fracturing_number, "-", Allowed::NON_NEGATIVE)?;
    let band = require("band", band, "-", Allowed::new(1.0, true, f64::INFINITY, false))?;
    Ok(classify_checked(ca, nf, band))
}

/// [`classify_drainage`] for arguments already checked: Ca*, N_f ≥ 0 finite, band ≥ 1.
pub(crate) fn classify_checked(ca: f64, nf: f64, band: f64) -> DrainageClassification {
    let regime = if nf > FRACTURING_BOUNDARY {
        DrainageRegime::Fracturing
    } else if ca > VISCOUS_FINGERING_BOUNDARY {
        DrainageRegime::ViscousFingering
    } else {
        DrainageRegime::CapillaryFingering
    };
    // Products may overflow to +∞, which still compares correctly with the boundaries.
    let neighbours = regimes_in((ca / band, ca * band), (nf / band, nf * band))
        .filter(|&r| r != regime)
        .collect();
    DrainageClassification { regime, neighbours }
}

#[cfg(test)]
mod tests {
    use super::*;
    use DrainageRegime::*;

    fn at(ca: f64, nf: f64) -> DrainageClassification {
        classify_drainage(ca, nf, TRANSITION_BAND).unwrap()
    }

    #[test]
    fn a_point_has_exactly_one_regime_and_the_boundaries_belong_below() {
        assert_eq!(at(0.5, 0.5).regime, CapillaryFingering);
        assert_eq!(at(2.0, 0.5).regime, ViscousFingering);
        assert_eq!(at(0.5, 2.0).regime, Fracturing);
        assert_eq!(at(2.0, 2.0).regime, Fracturing);
        // On a boundary: Ca* = 1 is CF, N_f = 1 is fingering (d = d_c does not fracture).
        assert_eq!(at(1.0, 0.5).regime, CapillaryFingering);
        assert_eq!(at(0.5, 1.0).regime, CapillaryFingering);
        assert_eq!(at(1.0 + 1e-12, 1.0).regime, ViscousFingering);
        assert_eq!(at(0.5, 1.0 + 1e-12).regime, Fracturing);
        assert_eq!(at(0.0, 0.0).regime, CapillaryFingering);
    }

    #[test]
    fn neighbours_are_the_regimes_within_a_factor_three() {
        // Clear of both boundaries by more than 3×.
        for (ca, nf) in [(0.1, 0.1), (10.0, 0.1), (0.1, 10.0), (10.0, 10.0), (1.0, 4.0)] {
            assert!(!at(ca, nf).is_transitional(), "{ca}, {nf}: {}", at(ca, nf));
        }
        assert_eq!(at(0.5, 0.1).neighbours, [ViscousFingering]);
        assert_eq!(at(2.9, 0.1).neighbours, [CapillaryFingering]);
        assert!(!at(3.1, 0.1).is_transitional());
        assert_eq!(at(0.1, 0.4).neighbours, [Fracturing]);
        assert!(!at(0.1, 0.3).is_transitional());
        assert_eq!(at(0.1, 2.0).neighbours, [CapillaryFingering]);
        assert_eq!(at(10.0, 2.0).neighbours, [ViscousFingering]);
        // Near the triple point every regime is within reach.
        assert_eq!(at(1.5, 1.5).neighbours, [CapillaryFingering, ViscousFingering]);
        assert_eq!(at(0.5, 0.5).neighbours, [ViscousFingering, Fracturing]);
        // Above N_f = 3 the Ca* boundary no longer exists.
        assert!(!at(1.0, 3.5).is_transitional());
        assert_eq!(at(1.5, 0.5).to_string(), "VF/CF/FR");
    }

    #[test]
    fn band_one_lists_only_boundary_points() {
        assert!(!classify_drainage(1.01, 0.99, 1.0).unwrap().is_transitional());
        assert_eq!(classify_drainage(1.0, 0.5, 1.0).unwrap().neighbours, []);
        assert_eq!(classify_drainage(0.5, 1.0, 1.0).unwrap().neighbours, []);
        let wide = classify_drainage(1e-3, 1e-3, 1e4).unwrap();
        assert_eq!(wide.neighbours, [ViscousFingering, Fracturing]);
    }

    #[test]
    fn bad_input_names_the_parameter() {
        for (ca, nf, band, name) in [
            (f64::NAN, 1.0, 3.0, "modified_capillary_number"),
            (-1.0, 1.0, 3.0, "modified_capillary_number"),
            (f64::INFINITY, 1.0, 3.0, "modified_capillary_number"),
            (1.0, -0.1, 3.0, "fracturing_number"),
            (1.0, 1.0, 0.5, "band"),
            (1.0, 1.0, f64::NAN, "band"),
        ] {
            let e = classify_drainage(ca, nf, band).unwrap_err().to_string();
            assert!(e.contains(&format!("`{name}`")), "{e}");
        }
        // Huge but finite values overflow the band's products to ∞, which is fine.
        let c = classify_drainage(f64::MAX, f64::MAX, f64::MAX).unwrap();
        assert_eq!(c.regime, Fracturing);
    }
}
