//! Measurable features of an invasion pattern and the capillary-fingering / viscous-fingering
//! classifier built on them (SPEC §3.4 item 5, Fig 90).
//!
//! The classifier uses the fraction of trapped water, calibrated on the same lattice by invasion
//! percolation with trapping (the Ca → 0 limit): a pattern is CF when it traps at least half as
//! much water, relative to its size, as IP does. Thin viscous fingers trap little water; fat
//! capillary fingers coalesce and trap much (L590–594). The box-counting dimension is reported
//! alongside, but at the sizes affordable here it is dominated by finite-size effects, as the
//! report warns (L620), so it does not vote; nor does the front roughness, reported for the
//! same reason (see `docs/pore-network.md`).

use crate::union_find::UnionFind;
use crate::{Error, FractalFit, Network, box_counting_dimension, box_sizes, sandbox_dimension};

/// Invasion regimes (Lenormand 1988; Fig 90).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Capillary fingering: fat clusters that trap water (D_f ≈ 1.82).
    CapillaryFingering,
    /// Viscous fingering: thin fingers that trap little water (D_f ≈ 1.64).
    ViscousFingering,
    /// Fracturing: on a deformable lattice, most invasions went through throats the grains
    /// opened, below their undeformed entry pressure (`classify_deformable`; D_f ≈ 1.43).
    Fracturing,
    /// The trapped fraction cannot tell: invasion percolation on the same lattice (the CF
    /// reference) traps no water, so "at least half of it" holds for any pattern.
    Undetermined,
}

/// Features of a gas pattern on an L×L lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternFeatures {
    /// Box-counting fit over 2 ≤ s ≤ max(L/8, 4).
    pub box_dimension: FractalFit,
    /// Sandbox fit (V7's estimator) over half-widths 4 … L/16, centres ≥ L/16 from every edge;
    /// `None` below L = 128 (fewer than four scales) or when no centre qualifies.
    pub sandbox_dimension: Option<FractalFit>,
    /// Water pores cut off from the outlet, over invaded + cut-off pores [-].
    pub trapped_fraction: f64,
    /// Invaded pores over all pores [-].
    pub invaded_fraction: f64,
    /// Roughness of the active front: σ_r/⟨r⟩ of the distances r from the centroid of the inlet
    /// pores to the front's pores (gas pores next to water that still reaches the outlet) [-].
    /// 0 for a circle about a point inlet; fingers spread the front over all radii. 0 when
    /// there is no front.
    pub front_roughness: f64,
}

/// The share of the IP trapped fraction at which the classifier switches [-].
pub const CF_TRAPPING_SHARE: f64 = 0.5;

/// Features of the gas occupancy `gas` on the L×L lattice `network` (pore j·L + i).
pub fn pattern_features(
    network: &Network,
    gas: &[bool],
    size: usize,
) -> Result<PatternFeatures, Error> {
    if gas.len() != network.pore_count() || size * size != gas.len() {
        return Err(Error::field(
            "gas",
            format!("needs one entry per pore of a {size}×{size} lattice"),
        ));
    }
    let n = gas.len();
    let mut uf = UnionFind::new(n, |p| network.is_outlet(p));
    for t in 0..network.throat_count() {
        let (a, b) = network.throat_pores(t);
        if !gas[a] && !gas[b] {
            uf.union(a, b);
        }
    }
    let trapped = (0..n).filter(|&p| !gas[p] && !uf.touches_outlet(p)).count();
    let front_roughness = front_roughness(network, gas, &mut uf);
    let invaded = gas.iter().filter(|&&g| g).count();
    let half_widths = box_sizes(4, size / 16);
    let sandbox = if half_widths.len() >= 4 {
        sandbox_dimension(gas, size, size, &half_widths).ok().filter(|f| f.points.len() >= 4)
    } else {
        None
    };
    Ok(PatternFeatures {
        box_dimension: box_counting_dimension(gas, size, size, &box_sizes(2, (size / 8).max(4)))?,
        sandbox_dimension: sandbox,
        trapped_fraction: trapped as f64 / (invaded + trapped).max(1) as f64,
        invaded_fraction: invaded as f64 / n as f64,
        front_roughness,
    })
}

/// σ_r/⟨r⟩ of the distances from the inlet centroid to the gas pores that neighbour a water
/// pore of an outlet-connected set of `water_sets` (0 without such pores).
fn front_roughness(network: &Network, gas: &[bool], water_sets: &mut UnionFind) -> f64 {
    let d = network.data();
    let inlets = d.inlet.len() as f64;
    let centre = (
        d.inlet.iter().map(|&p| d.pore_x[p]).sum::<f64>() / inlets,
        d.inlet.iter().map(|&p| d.pore_y[p]).sum::<f64>() / inlets,
    );
    let radii: Vec<f64> = (0..gas.len())
        .filter(|&p| {
            gas[p] && network.neighbours(p).any(|(_, q)| !gas[q] && water_sets.touches_outlet(q))
        })
        .map(|p| (d.pore_x[p] - centre.0).hypot(d.pore_y[p] - centre.1))
        .collect();
    if radii.is_empty() {
        return 0.0;
    }
    let count = radii.len() as f64;
    let mean = radii.iter().sum::<f64>() / count;
    let variance = radii.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / count;
    if mean > 0.0 { variance.sqrt() / mean } else { 0.0 }
}

/// CF when the pattern's trapped fraction is at least [`CF_TRAPPING_SHARE`] of
/// `ip_trapped_fraction` (IP with trapping to breakthrough on the same lattice), else VF;
/// [`Regime::Undetermined`] when that reference is not positive (nothing to compare with).
pub fn classify(features: &PatternFeatures, ip_trapped_fraction: f64) -> Regime {
    if ip_trapped_fraction.is_nan() || ip_trapped_fraction <= 0.0 {
        Regime::Undetermined
    } else if features.trapped_fraction >= CF_TRAPPING_SHARE * ip_trapped_fraction {
        Regime::CapillaryFingering
    } else {
        Regime::ViscousFingering
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Injection, InvasionOptions, SquareLattice, StopAt, invade};

    #[test]
    fn an_ip_pattern_is_capillary_fingering_and_a_straight_finger_is_not() {
        let lat = SquareLattice::report(41, 0.3, Injection::Centre);
        let net = lat.build(2).unwrap();
        let inv =
            invade(&net, InvasionOptions { trapping: true, stop: StopAt::Breakthrough }).unwrap();
        let gas: Vec<bool> = (0..net.pore_count()).map(|p| inv.is_invaded(p)).collect();
        let ip = pattern_features(&net, &gas, 41).unwrap();
        assert!(ip.trapped_fraction > 0.0);
        assert_eq!(classify(&ip, ip.trapped_fraction), Regime::CapillaryFingering);
        let finger: Vec<bool> =
            (0..net.pore_count()).map(|p| p / 41 == 20 && p % 41 >= 20).collect();
        let thin = pattern_features(&net, &finger, 41).unwrap();
        assert!(thin.trapped_fraction.abs() < 1e-15);
        assert_eq!(classify(&thin, ip.trapped_fraction), Regime::ViscousFingering);
        assert!(thin.box_dimension.dimension < 1.2, "{:?}", thin.box_dimension);
        // A straight finger from the centre: front radii 0, 1, …, 20 spacings (all 21 pores
        // touch water), σ/⟨r⟩ = √(770/21)/10 ≈ 0.606.
        let expected =
            (((0..=20).map(|r| (r as f64 - 10.0).powi(2)).sum::<f64>()) / 21.0).sqrt() / 10.0;
        assert!((thin.front_roughness - expected).abs() < 1e-12, "{}", thin.front_roughness);
        assert!(ip.front_roughness > 0.05 && ip.front_roughness < thin.front_roughness);
    }

    /// A disc of gas about the centre pore has a front at nearly one radius: roughness far
    /// below a finger's.
    #[test]
    fn a_disc_has_a_smooth_front() {
        let size = 61;
        let net = SquareLattice::report(size, 0.3, Injection::Centre).build(1).unwrap();
        let c = 30.0;
        let disc: Vec<bool> = (0..size * size)
            .map(|p| ((p % size) as f64 - c).hypot((p / size) as f64 - c) <= 20.0)
            .collect();
        let f = pattern_features(&net, &disc, size).unwrap();
        assert!(f.front_roughness < 0.03, "{}", f.front_roughness);
    }

    /// Regression (review): with an IP reference that traps nothing, `trapped ≥ ½ · 0` held for
    /// every pattern and everything was called CF.
    #[test]
    fn no_reference_trapping_is_undetermined_not_capillary_fingering() {
        let net = SquareLattice::report(21, 0.3, Injection::Centre).build(1).unwrap();
        let finger: Vec<bool> =
            (0..net.pore_count()).map(|p| p / 21 == 10 && p % 21 >= 10).collect();
        let thin = pattern_features(&net, &finger, 21).unwrap();
        assert_eq!(classify(&thin, 0.0), Regime::Undetermined);
        assert_eq!(classify(&thin, f64::NAN), Regime::Undetermined);
        assert_eq!(classify(&thin, 0.1), Regime::ViscousFingering);
    }
}
