//! The critical time step of the explicit integration (Eq 6–7), computed from the actual
//! stiffnesses, masses and inertias of the current contact network (Lanczos), with a bound that
//! holds for any arrangement of the grains as the floor and the free-flight fallback.

use crate::network_limit::NetworkEstimate;
use crate::{BoxWalls, ContactModel, Grains};
use serde::{Deserialize, Serialize};

/// Fraction of the network limit used as the critical step [-]: it covers the Lanczos estimate
/// (a lower estimate of ω_max², measured within 1 % after warm starts) and contacts that form
/// between two estimates (an estimate is redone every [`RECOMPUTE_INTERVAL`] steps and whenever
/// the contact count moves by more than [`CONTACT_CHANGE`] of its value at the last one, or of
/// N/2 for sparser networks).
pub const SAFETY_FACTOR: f64 = 0.9;
/// Steps between two estimates of the network limit during a checked run when the contact count
/// has not moved by [`CONTACT_CHANGE`] (500 until the estimate's cost, 20 operator products,
/// was measured at 4 % of a dense run; the count trigger is what follows a rearranging bed).
pub const RECOMPUTE_INTERVAL: u64 = 2000;
/// Relative change of the contact count that triggers a new estimate [-].
pub const CONTACT_CHANGE: f64 = 0.05;

/// The stability limit of an assembly and the bounds it is made of.
///
/// ```text
/// velocity Verlet on the linearised network  M ü + C u̇ + K u = 0:
///   ω_max² = λ_K = max eig(M^-½ K M^-½),  λ_C = max eig(M^-½ C M^-½)   (Lanczos, warm-started)
///   δt_net = 2 / (√(λ_K + λ_C²/4) + λ_C/2)  = (2/ω)(√(1+ζ²) − ζ),  ζ = λ_C/(2ω)
///   (with local damping α, λ_K is taken as (1 + α) λ_K: a decelerating grain feels (1 + α) F)
///   δt_crit = max(SAFETY_FACTOR δt_net, δt_bound)         (δt_bound alone in free flight)
/// two equal disks, normal spring:        δt = 2 √(m_eff/k_n) = 2 √(m/(2 k_n)) ≈ 1.41 √(m/k_n)
/// two equal disks, tangential + spin:    1/m_t = 2/m + 2r²/I = 6/m  →  δt = 2 √(m/(6 k_s))
/// bound:  λ_K, λ_C bounded by Gershgorin rows with every grain surrounded by as many of the
///         lightest grains as fit (kissing number z; z/2 + 1 beside a wall, z/4 + 1 in a
///         corner), at the worst contact orientation
/// ```
/// The bound holds for any arrangement of the grains, so the critical step is never below it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StabilityLimit {
    /// The critical step used: max(SAFETY_FACTOR × network limit, bound) [s].
    pub critical: f64,
    /// The limit of the current contact network without the safety factor; `None` in free
    /// flight [s].
    pub network: Option<f64>,
    /// Lanczos estimate of the network's largest stiffness eigenvalue ω_max² [1/s²].
    pub network_stiffness_eigenvalue: f64,
    /// Lanczos estimate of the network's largest damping eigenvalue [1/s].
    pub network_damping_eigenvalue: f64,
    /// Touching grain–grain and grain–wall contacts of the network.
    pub network_contacts: usize,
    /// The arrangement-independent bound 2 / (√(λ_K + λ_C²/4) + λ_C/2) of the bounds below [s].
    pub bound: f64,
    /// Normal-spring limit of the lightest pair, 2 √(m_eff/k_n) [s].
    pub normal_pair: f64,
    /// Tangential-spring-with-rotation limit of the lightest pair, 2/√(k_s/m_t) [s].
    pub tangential_pair: f64,
    /// The characteristic time √(m_min/k_n) of Eq 6 [s].
    pub characteristic: f64,
    /// Arrangement-independent bound on the largest stiffness eigenvalue λ_K [1/s²].
    pub stiffness_eigenvalue: f64,
    /// Arrangement-independent bound on the largest damping eigenvalue λ_C [1/s].
    pub damping_eigenvalue: f64,
    /// Largest number of contacts assumed around one grain (walls included).
    pub max_contacts: usize,
}

/// Gershgorin row sums of one contact for grain i (mass m_i, radius r_i, inertia I_i) against a
/// partner (`None`: a wall), for unit stiffness (normal, tangential); returns (translational row,
/// rotational row) for the normal and tangential parts.
fn rows(
    mi: f64,
    ri: f64,
    ii: f64,
    partner: Option<(f64, f64, f64)>,
    kn: f64,
    ks: f64,
) -> (f64, f64) {
    // max over angle of |c|(|c| + |s|) is (1 + √2)/2.
    const MIX: f64 = 1.207_106_781_186_547_6;
    let ai = 1.0 / mi.sqrt();
    let bi = ri / ii.sqrt();
    let (ap, bp) = partner.map_or((0.0, 0.0), |(m, r, i)| (1.0 / m.sqrt(), r / i.sqrt()));
    let translational = kn * ai * (ai + ap) * MIX + ks * ai * ((ai + ap) * MIX + bi + bp);
    let rotational = ks * bi * (std::f64::consts::SQRT_2 * (ai + ap) + bi + bp);
    (translational, rotational)
}

/// Largest number of disks of radius `small` that fit around a disk of radius `r`.
fn kissing_number(r: f64, small: f64) -> usize {
    let half_angle = (small / (r + small)).asin();
    ((std::f64::consts::PI / half_angle) + 1e-9).floor() as usize
}

/// Eq 7 with damping: the velocity-Verlet limit 2 / (√(λ_K + λ_C²/4) + λ_C/2) [s].
fn damped_limit(lambda_k: f64, lambda_c: f64) -> f64 {
    2.0 / ((lambda_k + 0.25 * lambda_c * lambda_c).sqrt() + 0.5 * lambda_c)
}

/// The stability limit of `grains` in `walls` with `model` and the network estimate (`None`:
/// free flight).
pub(crate) fn stability_limit(
    grains: &Grains,
    walls: &BoxWalls,
    model: &ContactModel,
    network: Option<&NetworkEstimate>,
) -> StabilityLimit {
    let (kn, ks) = (model.normal_stiffness(), model.shear_stiffness());
    let (gn, gt) = (model.normal_damping(), model.shear_damping());
    let n = grains.len();
    let (mut m_min, mut r_small) = (f64::INFINITY, f64::INFINITY);
    let mut k_light = 0;
    for k in 0..n {
        if grains.mass[k] < m_min {
            m_min = grains.mass[k];
            k_light = k;
        }
        r_small = r_small.min(grains.radius[k]);
    }
    let walls_possible = walls.walls().iter().filter(|w| w.active).count().min(2);
    let lightest = (grains.mass[k_light], grains.radius[k_light], grains.inertia[k_light]);
    let (mut lambda_k, mut lambda_c, mut max_contacts) = (0.0_f64, 0.0_f64, 0usize);
    // Grains of equal radius give the same rows; evaluate each distinct radius once.
    let mut index: Vec<usize> = (0..n).collect();
    index.sort_by(|&a, &b| grains.radius[a].total_cmp(&grains.radius[b]));
    index.dedup_by_key(|k| grains.radius[*k].to_bits());
    for &k in &index {
        let (m, r, i) = (grains.mass[k], grains.radius[k], grains.inertia[k]);
        // A disk touching one wall has its grain neighbours in the open half-plane (at most
        // z/2 + 1 of them), one in a corner in a quarter (z/4 + 1).
        let z = kissing_number(r, r_small);
        let configurations = [(z, 0), (z / 2 + 1, 1), (z / 4 + 1, 2)];
        let m_eff = m * lightest.0 / (m + lightest.0);
        let (kt, kr) = rows(m, r, i, Some(lightest), kn, ks);
        let (ct, cr) = rows(m, r, i, Some(lightest), gn * m_eff, gt * m_eff);
        let (wt, wr) = rows(m, r, i, None, kn, ks);
        let (wct, wcr) = rows(m, r, i, None, gn * m, gt * m);
        for (grains_touching, walls_touching) in configurations {
            if walls_touching > walls_possible {
                continue;
            }
            max_contacts = max_contacts.max(grains_touching + walls_touching);
            let (z, w) = (grains_touching as f64, walls_touching as f64);
            lambda_k = lambda_k.max(z * kt + w * wt).max(z * kr + w * wr);
            lambda_c = lambda_c.max(z * ct + w * wct).max(z * cr + w * wcr);
        }
    }
    // Local damping turns a decelerating grain's force into (1 + α) F: the stiffness seen by
    // the scheme is at most (1 + α) K.
    let stiffening = 1.0 + model.local_damping();
    let bound = damped_limit(stiffening * lambda_k, lambda_c);
    let network_limit = network.map(|e| damped_limit(stiffening * e.stiffness, e.damping));
    let critical = network_limit.map_or(bound, |l| (SAFETY_FACTOR * l).max(bound));
    let (m, r, i) = lightest;
    let m_eff = 0.5 * m;
    let inv_mt = 2.0 / m + 2.0 * r * r / i;
    StabilityLimit {
        critical,
        network: network_limit,
        network_stiffness_eigenvalue: network.map_or(0.0, |e| e.stiffness),
        network_damping_eigenvalue: network.map_or(0.0, |e| e.damping),
        network_contacts: network.map_or(0, |e| e.contacts),
        bound,
        normal_pair: 2.0 * (m_eff / kn).sqrt(),
        tangential_pair: 2.0 / (ks * inv_mt).sqrt(),
        characteristic: (m_min / kn).sqrt(),
        stiffness_eigenvalue: lambda_k,
        damping_eigenvalue: lambda_c,
        max_contacts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_limits_match_the_closed_forms() {
        let g = Grains::new(2650.0, &[[0.0, 0.0], [0.03, 0.0]], &[0.01, 0.01]).unwrap();
        let walls = BoxWalls::open_top(-1.0, 1.0, -1.0).unwrap();
        let model = ContactModel::new(1e7, 1e7, 0.5).unwrap();
        let s = stability_limit(&g, &walls, &model, None);
        let tau = s.characteristic;
        assert!((s.normal_pair / tau - 2f64.sqrt()).abs() < 1e-12);
        assert!((s.tangential_pair / tau - 2.0 / 6f64.sqrt()).abs() < 1e-12);
        assert!(s.critical < s.tangential_pair);
        assert!((s.critical / s.bound - 1.0).abs() < 1e-15);
        assert_eq!(s.max_contacts, 6);
    }

    #[test]
    fn kissing_numbers() {
        assert_eq!(kissing_number(1.0, 1.0), 6);
        assert!(kissing_number(5.0 / 3.0, 1.0) >= 7);
    }
}
