//! Fracturing numbers: when grain rearrangement (fracturing) beats fingering
//! (Eq 46 at L613 for a deformable lattice; Eq 49–50 and L776 for rigid frictional grains).
//!
//! The report writes μ both for viscosity and for the friction coefficient; here the friction
//! coefficient is `friction_coefficient` μ_f and the confining weight is `confining_weight` w, a
//! force in newtons (w = 3–181 N in the bead experiments).

use crate::capillary_number::check_disorder;
use crate::entry_pressure::check_surface_tension;
use crate::error::{Error, finite_positive};
use seep_core::{Allowed, require};

pub(crate) fn check_friction(friction_coefficient: f64) -> Result<f64, Error> {
    Ok(require("friction_coefficient", friction_coefficient, "-", Allowed::POSITIVE)?)
}

pub(crate) fn check_weight(confining_weight: f64) -> Result<f64, Error> {
    Ok(require("confining_weight", confining_weight, "N", Allowed::POSITIVE)?)
}

pub(crate) fn check_length(system_length: f64) -> Result<f64, Error> {
    Ok(require("system_length", system_length, "m", Allowed::POSITIVE)?)
}

pub(crate) fn check_youngs_modulus(youngs_modulus: f64) -> Result<f64, Error> {
    Ok(require("youngs_modulus", youngs_modulus, "Pa", Allowed::POSITIVE)?)
}

/// Eq 46: fracturing number of a deformable lattice, N_f = γ/(λ a E* ε0^½), the ratio of the
/// pressure-force increment γa after a pore drains to the elastic force increment λE*a²ε0^½,
/// from `surface_tension` γ [N/m], `disorder` λ [-], `pore_size` a [m], `constrained_modulus`
/// E* [Pa] and `prestrain` ε0 = h0/2a ∈ (0, 1) [-] [-].
///
/// Fracturing dominates for N_f ≫ 1, the crossover is at N_f ≈ 1 (Fig 91).
///
/// ```
/// let nf = capillary_core::fracturing_number_deformable(0.07, 0.3, 0.1e-6, 1e8, 0.05)?;
/// assert!((nf - 0.07 / (0.3 * 0.1e-6 * 1e8 * 0.05f64.sqrt())).abs() < 1e-12);
/// # Ok::<(), capillary_core::Error>(())
/// ```
pub fn fracturing_number_deformable(
    surface_tension: f64,
    disorder: f64,
    pore_size: f64,
    constrained_modulus: f64,
    prestrain: f64,
) -> Result<f64, Error> {
    let gamma = check_surface_tension(surface_tension)?;
    let lambda = check_disorder(disorder)?;
    let a = require("pore_size", pore_size, "m", Allowed::POSITIVE)?;
    let e = require("constrained_modulus", constrained_modulus, "Pa", Allowed::POSITIVE)?;
    let eps0 = require("prestrain", prestrain, "-", Allowed::open(0.0, 1.0))?;
    finite_positive("fracturing number", gamma / (lambda * a * e * eps0.sqrt()))
}

/// Eq 49: ratio of elastic to frictional resistance to pore opening in a pack of stiff grains,
/// Δf_e/Δf_f = λ E^{2/3} L^{4/3}/(μ_f w^{2/3}), from `disorder` λ [-], `youngs_modulus` E [Pa],
/// `system_length` L [m], `friction_coefficient` μ_f [-] and `confining_weight` w [N] [-].
///
/// Values ≫ 1 mean pores open by frictional sliding, so Eq 50 applies.
///
/// ```
/// // Glass beads (seed L770): E = 70 GPa, μ_f = 0.3, L = 0.2 m, λ = 0.75, w = 181 N.
/// let r = capillary_core::elastic_to_friction_ratio(0.75, 70e9, 0.2, 0.3, 181.0)?;
/// assert!(r > 1e5 && r < 1e6);
/// # Ok::<(), capillary_core::Error>(())
/// ```
pub fn elastic_to_friction_ratio(
    disorder: f64,
    youngs_modulus: f64,
    system_length: f64,
    friction_coefficient: f64,
    confining_weight: f64,
) -> Result<f64, Error> {
    let lambda = check_disorder(disorder)?;
    let e = check_youngs_modulus(youngs_modulus)?;
    let l = check_length(system_length)?;
    let mu_f = check_friction(friction_coefficient)?;
    let w = check_weight(confining_weight)?;
    let ratio = lambda * (e / w).powf(2.0 / 3.0) * l.powf(4.0 / 3.0) / mu_f;
    finite_positive("elastic-to-friction ratio", ratio)
}

/// Eq 50: fracturing number of rigid frictional grains, N_f = γL²(1 + Ca)/(μ_f w d), the ratio
/// of the pressure force γd(1 + Ca) at the front to the frictional resistance μ_f w d²/L², from
/// `surface_tension` γ [N/m], `system_length` L [m], `friction_coefficient` μ_f [-],
/// `confining_weight` w [N], `particle_diameter` d [m] and `capillary_number` Ca [-] [-].
///
/// ```
/// let nf = capillary_core::fracturing_number_frictional(0.07, 0.2, 0.3, 181.0, 360e-6, 0.0)?;
/// assert!((nf - 0.07 * 0.04 / (0.3 * 181.0 * 360e-6)).abs() < 1e-12);
/// # Ok::<(), capillary_core::Error>(())
/// ```
pub fn fracturing_number_frictional(
    surface_tension: f64,
    system_length: f64,
    friction_coefficient: f64,
    confining_weight: f64,
    particle_diameter: f64,
    capillary_number: f64,
) -> Result<f64, Error> {
    let gamma = check_surface_tension(surface_tension)?;
    let l = check_length(system_length)?;
    let mu_f = check_friction(friction_coefficient)?;
    let w = check_weight(confining_weight)?;
    let d = require("particle_diameter", particle_diameter, "m", Allowed::POSITIVE)?;
    let ca = require("capillary_number", capillary_number, "-", Allowed::NON_NEGATIVE)?;
    finite_positive("fracturing number", gamma * l * l * (1.0 + ca) / (mu_f * w * d))
}

/// Critical particle diameter d_c ~ γL²/(μ_f w) below which rigid frictional grains fracture
/// (N_f = 1 in Eq 50 with Ca ≪ 1; seed L776), from `surface_tension` γ [N/m], `system_length`
/// L [m], `friction_coefficient` μ_f [-] and `confining_weight` w [N] [m].
///
/// ```
/// let dc = capillary_core::critical_particle_diameter(0.07, 0.2, 0.3, 181.0)?;
/// assert!(dc > 50e-6 && dc < 53e-6);
/// # Ok::<(), capillary_core::Error>(())
/// ```
pub fn critical_particle_diameter(
    surface_tension: f64,
    system_length: f64,
    friction_coefficient: f64,
    confining_weight: f64,
) -> Result<f64, Error> {
    let gamma = check_surface_tension(surface_tension)?;
    let l = check_length(system_length)?;
    let mu_f = check_friction(friction_coefficient)?;
    let w = check_weight(confining_weight)?;
    finite_positive("critical particle diameter", gamma * l * l / (mu_f * w))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bead_experiments_span_the_fracturing_crossover() {
        // Seed L770–776: γ = 0.07 N/m, L = 0.2 m, μ_f = 0.3, d = 360 µm, w = 3–181 N, Ca ≪ 1:
        // N_f = 0.0028/(0.3 w 3.6e-4) runs from 8.64 (w = 3 N) down to 0.1432 (w = 181 N), so the
        // FR/CF transition at N_f ≈ 1 lies inside the experiments (Fig 100b).
        let light = fracturing_number_frictional(0.07, 0.2, 0.3, 3.0, 360e-6, 0.0).unwrap();
        let heavy = fracturing_number_frictional(0.07, 0.2, 0.3, 181.0, 360e-6, 0.0).unwrap();
        assert!((light - 8.641_975_308_641_975).abs() < 1e-12);
        assert!((heavy - 0.143_237_159_811_745).abs() < 1e-12);
        // d_c is where N_f = 1.
        let dc = critical_particle_diameter(0.07, 0.2, 0.3, 181.0).unwrap();
        let at_dc = fracturing_number_frictional(0.07, 0.2, 0.3, 181.0, dc, 0.0).unwrap();
        assert!((at_dc - 1.0).abs() < 1e-14);
    }

    #[test]
    fn elastic_resistance_is_five_to_six_orders_above_friction() {
        // Seed L770: "5–6 orders of magnitude". By hand: 0.75 · (7e10/w)^{2/3} · 0.2^{4/3}/0.3
        // = 2.39e6 at w = 3 N and 1.55e5 at w = 181 N.
        let light = elastic_to_friction_ratio(0.75, 70e9, 0.2, 0.3, 3.0).unwrap();
        let heavy = elastic_to_friction_ratio(0.75, 70e9, 0.2, 0.3, 181.0).unwrap();
        assert!((light / 2.39e6 - 1.0).abs() < 5e-3, "{light}");
        assert!((heavy / 1.55e5 - 1.0).abs() < 5e-3, "{heavy}");
        // And it is exactly the ratio of the two forces the report derives (L768–770) for any d.
        let d: f64 = 360e-6;
        let elastic = 0.75
            * 70e9f64.powf(2.0 / 3.0)
            * 0.2f64.powf(-2.0 / 3.0)
            * 181f64.powf(1.0 / 3.0)
            * d
            * d;
        let friction = 0.3 * 181.0 / (0.2 / d).powi(2);
        assert!((elastic / friction - heavy).abs() < 1e-9 * heavy);
    }

    #[test]
    fn fracturing_number_is_gamma_a_over_the_elastic_increment() {
        // Seed L613: Δf_p ~ γa, Δf_c ~ λE*a²ε0^½.
        let (g, l, a, e, eps) = (0.07, 0.3, 0.1e-6, 3e7, 0.05);
        let nf = fracturing_number_deformable(g, l, a, e, eps).unwrap();
        let ratio = (g * a) / (l * e * a * a * eps.sqrt());
        assert!((nf - ratio).abs() < 1e-12 * ratio);
    }

    #[test]
    fn bad_input_names_the_parameter() {
        let e = fracturing_number_deformable(0.07, 0.3, 0.1e-6, 1e8, 1.5).unwrap_err().to_string();
        assert!(e.contains("`prestrain`"), "{e}");
        let e =
            fracturing_number_frictional(0.07, 0.2, 0.0, 1.0, 1e-4, 0.0).unwrap_err().to_string();
        assert!(e.contains("`friction_coefficient`"), "{e}");
        let e = critical_particle_diameter(0.07, 0.2, 0.3, f64::NAN).unwrap_err().to_string();
        assert!(e.contains("`confining_weight`"), "{e}");
        let e = elastic_to_friction_ratio(0.75, -1.0, 0.2, 0.3, 3.0).unwrap_err().to_string();
        assert!(e.contains("`youngs_modulus`"), "{e}");
    }
}
