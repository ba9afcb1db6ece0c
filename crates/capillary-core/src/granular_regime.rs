//! Capillary fracturing of rigid frictional grains: the glass-bead experiments of Holtzman,
//! Szulczewski & Juanes (2012), "Capillary fracturing in granular media" (seed L721–797), mapped
//! to the dimensionless groups of Eq 48–50 and classified on their Fig 101.
//!
//! ```text
//!        w (weight on the lid)
//!   ┌────▼─────────────────────┐
//!   │ ○○○○○○○○○○○○○○○○○○○○○○○○ │ b   bed of beads of diameter d, water-saturated,
//!   │ ○○○○○○○○○○○○○○○○○○○○○○○○ │     in a cell of inner diameter L; air injected at
//!   └────────────▲─────────────┘     rate q into the centre (Fig 98)
//!                q
//!   v   ~ q/(b d)                          front velocity (L749)
//!   Ca  = η v/γ                            capillary number (L762)
//!   Ca* = Ca (L/d)/χ(λ) = η q L/(γ b d² χ(λ)),  χ = λ/(1 − λ²)     (Eq 48)
//!   N_f = γ L² (1 + Ca)/(μ_f w d)                                   (Eq 50)
//!   Δf_e/Δf_f = λ E^{2/3} L^{4/3}/(μ_f w^{2/3})  ≫ 1 for Eq 50 to hold (Eq 49)
//! ```
//!
//! The groups come from the crate's own functions ([`capillary_number`],
//! [`modified_capillary_number`], [`fracturing_number_frictional`],
//! [`elastic_to_friction_ratio`]); the regime from [`classify_drainage`].

use crate::capillary_number::check_disorder;
use crate::drainage_regime::classify_checked;
use crate::entry_pressure::check_surface_tension;
use crate::error::{Error, finite_positive};
use crate::fracturing_number::{check_friction, check_length, check_weight, check_youngs_modulus};
use crate::throat_geometry::check_viscosity;
use crate::{
    DrainageClassification, TRANSITION_BAND, capillary_number, classify_drainage,
    elastic_to_friction_ratio, fracturing_number_frictional, modified_capillary_number,
};
use seep_core::{Allowed, require};
use std::fmt;

/// One millilitre per minute, the report's unit of injection rate (Fig 99–100) [m³/s].
pub const MILLILITRE_PER_MINUTE: f64 = 1e-6 / 60.0;

/// Bed thickness in bead diameters used for the report's experiments, b = 4d: our reading of
/// "a few layers thick" (seed L793; b = V/(πL²/4) is not given as a number) [-].
pub const BED_THICKNESS_IN_DIAMETERS: f64 = 4.0;

/// Smallest elastic-to-friction resistance ratio (Eq 49) taken as "≫ 1", one order of
/// magnitude: below it grain deformation is not negligible and Eq 50 does not apply [-].
pub const FRICTIONAL_SLIDING_MIN_RATIO: f64 = 10.0;

/// The invading/defending fluid pair: viscosity η of the defending liquid and interfacial
/// tension γ.
///
/// ```
/// use capillary_core::FluidPair;
/// assert!((FluidPair::AIR_WATER.surface_tension() - 0.07).abs() < 1e-15);
/// assert!(FluidPair::new(1e-3, -0.07).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidPair {
    /// Dynamic viscosity η of the defending liquid [Pa·s].
    viscosity: f64,
    /// Interfacial tension γ [N/m].
    surface_tension: f64,
}

impl FluidPair {
    /// Air displacing water, η ≈ 1e-3 Pa·s ([`seep_core::constants::WATER_VISCOSITY`]) and
    /// γ ≈ 0.07 N/m (seed L778).
    pub const AIR_WATER: FluidPair =
        FluidPair { viscosity: seep_core::constants::WATER_VISCOSITY, surface_tension: 0.07 };

    /// A fluid pair from the defending liquid's `viscosity` η > 0 [Pa·s] and the
    /// `surface_tension` γ > 0 [N/m].
    ///
    /// ```
    /// let oil = capillary_core::FluidPair::new(0.05, 0.03)?;
    /// assert!((oil.viscosity() - 0.05).abs() < 1e-15);
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn new(viscosity: f64, surface_tension: f64) -> Result<Self, Error> {
        Ok(FluidPair {
            viscosity: check_viscosity(viscosity)?,
            surface_tension: check_surface_tension(surface_tension)?,
        })
    }

    /// Dynamic viscosity η of the defending liquid [Pa·s].
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// Interfacial tension γ [N/m].
    pub fn surface_tension(&self) -> f64 {
        self.surface_tension
    }
}

/// The grains' material: Young's modulus E and interparticle friction coefficient μ_f.
///
/// ```
/// use capillary_core::GrainMaterial;
/// assert!((GrainMaterial::GLASS.youngs_modulus() - 70e9).abs() < 1.0);
/// assert!(GrainMaterial::new(70e9, 0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrainMaterial {
    /// Young's modulus E [Pa].
    youngs_modulus: f64,
    /// Friction coefficient μ_f [-].
    friction_coefficient: f64,
}

impl GrainMaterial {
    /// Glass beads: E = 70 GPa, μ_f = 0.3 (seed L772, after Li et al. 2005).
    pub const GLASS: GrainMaterial =
        GrainMaterial { youngs_modulus: 70e9, friction_coefficient: 0.3 };

    /// A material from `youngs_modulus` E > 0 [Pa] and `friction_coefficient` μ_f > 0 [-].
    ///
    /// ```
    /// let soft = capillary_core::GrainMaterial::new(1e4, 0.5)?;
    /// assert!((soft.friction_coefficient() - 0.5).abs() < 1e-15);
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn new(youngs_modulus: f64, friction_coefficient: f64) -> Result<Self, Error> {
        Ok(GrainMaterial {
            youngs_modulus: check_youngs_modulus(youngs_modulus)?,
            friction_coefficient: check_friction(friction_coefficient)?,
        })
    }

    /// Young's modulus E [Pa].
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// Friction coefficient μ_f [-].
    pub fn friction_coefficient(&self) -> f64 {
        self.friction_coefficient
    }
}

/// What stays fixed across a series of experiments: the cell's inner diameter L (the system
/// length of Eq 48–50), the pore-scale disorder λ, the fluids and the grain material.
///
/// [`GranularSetup::groups`] maps the control parameters (q, w, d, b) to the dimensionless groups,
/// e.g. to place a sweep on the (Ca*, N_f) diagram.
///
/// ```
/// use capillary_core::{GranularSetup, MILLILITRE_PER_MINUTE};
/// let d = 360e-6;
/// let g = GranularSetup::HOLTZMAN_2012.groups(MILLILITRE_PER_MINUTE, 3.0, d, 4.0 * d)?;
/// assert!(g.fracturing_number > 8.6 && g.modified_capillary_number < 0.2);
/// # Ok::<(), capillary_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularSetup {
    /// Inner diameter of the cell, the system length L [m].
    system_length: f64,
    /// Pore-scale disorder λ ∈ (0, 1) [-].
    disorder: f64,
    /// The fluid pair.
    fluids: FluidPair,
    /// The grain material.
    material: GrainMaterial,
}

impl GranularSetup {
    /// The report's bead experiments: L = 0.2 m, λ = 0.75 (seed L772), air and water
    /// ([`FluidPair::AIR_WATER`]), glass ([`GrainMaterial::GLASS`]).
    pub const HOLTZMAN_2012: GranularSetup = GranularSetup {
        system_length: 0.2,
        disorder: 0.75,
        fluids: FluidPair::AIR_WATER,
        material: GrainMaterial::GLASS,
    };

    /// A setup from the cell's inner diameter `system_length` L > 0 [m], the `disorder`
    /// λ ∈ (0, 1) [-], the `fluids` and the grain `material`.
    ///
    /// ```
    /// use capillary_core::{FluidPair, GrainMaterial, GranularSetup};
    /// let s = GranularSetup::new(0.1, 0.5, FluidPair::AIR_WATER, GrainMaterial::GLASS)?;
    /// assert!((s.system_length() - 0.1).abs() < 1e-15);
    /// assert!(GranularSetup::new(0.1, 1.0, FluidPair::AIR_WATER, GrainMaterial::GLASS).is_err());
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn new(
        system_length: f64,
        disorder: f64,
        fluids: FluidPair,
        material: GrainMaterial,
    ) -> Result<Self, Error> {
        Ok(GranularSetup {
            system_length: check_length(system_length)?,
            disorder: check_disorder(disorder)?,
            fluids,
            material,
        })
    }

    /// Inner diameter of the cell, the system length L [m].
    pub fn system_length(&self) -> f64 {
        self.system_length
    }

    /// Pore-scale disorder λ [-].
    pub fn disorder(&self) -> f64 {
        self.disorder
    }

    /// The fluid pair.
    pub fn fluids(&self) -> FluidPair {
        self.fluids
    }

    /// The grain material.
    pub fn material(&self) -> GrainMaterial {
        self.material
    }

    /// The dimensionless groups of an experiment in this setup, from the air `injection_rate`
    /// q > 0 [m³/s], the `confining_weight` w > 0 [N], the `particle_diameter` d ∈ (0, L) [m]
    /// and the `bed_thickness` b ∈ [d, L) [m] (at least one layer, thinner than the cell is
    /// wide): Ca with v = q/(b d), Ca* (Eq 48) with the bead diameter as pore size, N_f (Eq 50)
    /// and the elastic-to-friction ratio (Eq 49).
    ///
    /// ```
    /// use capillary_core::{GranularSetup, MILLILITRE_PER_MINUTE};
    /// let (q, d) = (100.0 * MILLILITRE_PER_MINUTE, 360e-6);
    /// let g = GranularSetup::HOLTZMAN_2012.groups(q, 181.0, d, 4.0 * d)?;
    /// // Eq 48 written out: η q L/(γ b d² χ), χ(0.75) = 0.75/0.4375.
    /// let by_hand = 1e-3 * q * 0.2 / (0.07 * 4.0 * d * d * d * (0.75 / 0.4375));
    /// assert!((g.modified_capillary_number / by_hand - 1.0).abs() < 1e-14);
    /// assert!(GranularSetup::HOLTZMAN_2012.groups(q, 181.0, d, 0.5 * d).is_err());
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn groups(
        &self,
        injection_rate: f64,
        confining_weight: f64,
        particle_diameter: f64,
        bed_thickness: f64,
    ) -> Result<GranularGroups, Error> {
        let l = self.system_length;
        let q = require("injection_rate", injection_rate, "m³/s", Allowed::POSITIVE)?;
        let w = check_weight(confining_weight)?;
        let d = require("particle_diameter", particle_diameter, "m", Allowed::open(0.0, l))?;
        let b = require("bed_thickness", bed_thickness, "m", Allowed::new(d, true, l, false))?;
        let (fluids, material) = (self.fluids, self.material);
        let v = finite_positive("flow velocity q/(b d)", q / (b * d))?;
        let ca = capillary_number(fluids.viscosity, v, fluids.surface_tension)?;
        Ok(GranularGroups {
            flow_velocity: v,
            capillary_number: ca,
            modified_capillary_number: modified_capillary_number(ca, l, d, self.disorder)?,
            fracturing_number: fracturing_number_frictional(
                fluids.surface_tension,
                l,
                material.friction_coefficient,
                w,
                d,
                ca,
            )?,
            elastic_to_friction_ratio: elastic_to_friction_ratio(
                self.disorder,
                material.youngs_modulus,
                l,
                material.friction_coefficient,
                w,
            )?,
        })
    }
}

/// The dimensionless groups of one bead experiment (seed L749–782).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularGroups {
    /// Front velocity v ~ q/(b d) (L749) [m/s].
    pub flow_velocity: f64,
    /// Capillary number Ca = η v/γ (L762) [-].
    pub capillary_number: f64,
    /// Modified capillary number Ca* = η q L/(γ b d² χ(λ)) (Eq 48) [-].
    pub modified_capillary_number: f64,
    /// Fracturing number N_f = γL²(1 + Ca)/(μ_f w d) (Eq 50) [-].
    pub fracturing_number: f64,
    /// Elastic-to-friction resistance ratio Δf_e/Δf_f = λE^{2/3}L^{4/3}/(μ_f w^{2/3}) (Eq 49) [-].
    pub elastic_to_friction_ratio: f64,
}

impl GranularGroups {
    /// Whether pores open by frictional sliding, the premise of Eq 50: the elastic-to-friction
    /// ratio is at least [`FRICTIONAL_SLIDING_MIN_RATIO`].
    pub fn frictional_sliding(&self) -> bool {
        self.elastic_to_friction_ratio >= FRICTIONAL_SLIDING_MIN_RATIO
    }

    /// The regime on Fig 101 with transition zones `band` ≥ 1 wide [-] (see
    /// [`classify_drainage`]).
    ///
    /// ```
    /// use capillary_core::{DrainageRegime, GranularExperiment, MILLILITRE_PER_MINUTE};
    /// let d = 360e-6;
    /// let e = GranularExperiment::glass_beads(0.1 * MILLILITRE_PER_MINUTE, 181.0, d, 4.0 * d)?;
    /// let p = e.dimensionless().predict_with_band(10.0)?;
    /// assert_eq!(p.classification.regime, DrainageRegime::CapillaryFingering);
    /// assert_eq!(p.classification.to_string(), "CF/FR");
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn predict_with_band(&self, band: f64) -> Result<GranularPrediction, Error> {
        let classification =
            classify_drainage(self.modified_capillary_number, self.fracturing_number, band)?;
        Ok(self.prediction(classification))
    }

    fn prediction(&self, classification: DrainageClassification) -> GranularPrediction {
        GranularPrediction {
            groups: *self,
            classification,
            frictional_sliding: self.frictional_sliding(),
        }
    }
}

/// A predicted regime: the groups, the Fig 101 classification and whether Eq 50's premise holds.
///
/// Displays as e.g. `VF at Ca* = 14.9, N_f = 0.150 (Ca = 0.0459, Δf_e/Δf_f = 1.55e5)`, followed
/// by a warning when pores would not open by frictional sliding.
#[derive(Debug, Clone, PartialEq)]
pub struct GranularPrediction {
    /// The groups the prediction is made from.
    pub groups: GranularGroups,
    /// Regime and transition-zone neighbours on Fig 101.
    pub classification: DrainageClassification,
    /// Whether Eq 49's ratio is ≫ 1 (at least [`FRICTIONAL_SLIDING_MIN_RATIO`]), so that Eq 50
    /// and with it the fracturing part of the prediction apply. When false, elastic deformation
    /// also resists pore opening and the deformable N_f (Eq 46) is the better measure.
    pub frictional_sliding: bool,
}

/// `x` with three significant digits, in exponent form outside [1e-3, 1e4).
fn three_digits(x: f64) -> String {
    if x != 0.0 && (1e-3..1e4).contains(&x.abs()) {
        let decimals = (2.0 - x.abs().log10().floor()).max(0.0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

impl fmt::Display for GranularPrediction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = &self.groups;
        write!(
            f,
            "{} at Ca* = {}, N_f = {} (Ca = {}, Δf_e/Δf_f = {})",
            self.classification,
            three_digits(g.modified_capillary_number),
            three_digits(g.fracturing_number),
            three_digits(g.capillary_number),
            three_digits(g.elastic_to_friction_ratio)
        )?;
        if !self.frictional_sliding {
            write!(
                f,
                "; Eq 50 does not apply: elastic-to-friction resistance {} < {} (Eq 49), so grain \
                 deformation, not only frictional sliding, resists pore opening",
                three_digits(g.elastic_to_friction_ratio),
                FRICTIONAL_SLIDING_MIN_RATIO
            )?;
        }
        Ok(())
    }
}

/// One bead experiment (Fig 98): a setup and the control parameters q, w, d, b, with its
/// dimensionless groups, computed and checked once.
///
/// ```
/// use capillary_core::{DrainageRegime, GranularExperiment, MILLILITRE_PER_MINUTE};
/// // Fig 99c: d = 360 µm, w = 3 N, q = 1 mL/min; b = 4d.
/// let d = 360e-6;
/// let e = GranularExperiment::glass_beads(MILLILITRE_PER_MINUTE, 3.0, d, 4.0 * d)?;
/// let p = e.predict();
/// assert_eq!(p.classification.regime, DrainageRegime::Fracturing);
/// assert!(p.frictional_sliding);
/// # Ok::<(), capillary_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularExperiment {
    /// Fluids, material, cell and disorder.
    setup: GranularSetup,
    /// Air injection rate q [m³/s].
    injection_rate: f64,
    /// Confining weight w [N].
    confining_weight: f64,
    /// Mean bead diameter d [m].
    particle_diameter: f64,
    /// Bed thickness b [m].
    bed_thickness: f64,
    /// The groups, from [`GranularSetup::groups`].
    groups: GranularGroups,
}

impl GranularExperiment {
    /// An experiment in `setup` with air `injection_rate` q [m³/s], `confining_weight` w [N],
    /// `particle_diameter` d [m] and `bed_thickness` b [m], checked as in
    /// [`GranularSetup::groups`].
    ///
    /// ```
    /// use capillary_core::{GranularExperiment, GranularSetup};
    /// let err = GranularExperiment::new(GranularSetup::HOLTZMAN_2012, 1e-8, 3.0, 0.3, 0.4)
    ///     .unwrap_err();
    /// assert!(err.to_string().contains("`particle_diameter` = 0.3 m"), "{err}");
    /// ```
    pub fn new(
        setup: GranularSetup,
        injection_rate: f64,
        confining_weight: f64,
        particle_diameter: f64,
        bed_thickness: f64,
    ) -> Result<Self, Error> {
        let groups =
            setup.groups(injection_rate, confining_weight, particle_diameter, bed_thickness)?;
        Ok(GranularExperiment {
            setup,
            injection_rate,
            confining_weight,
            particle_diameter,
            bed_thickness,
            groups,
        })
    }

    /// An experiment with the report's glass beads, cell and fluids
    /// ([`GranularSetup::HOLTZMAN_2012`]).
    ///
    /// ```
    /// let e = capillary_core::GranularExperiment::glass_beads(1e-8, 181.0, 360e-6, 1.44e-3)?;
    /// assert!((e.setup().disorder() - 0.75).abs() < 1e-15);
    /// # Ok::<(), capillary_core::Error>(())
    /// ```
    pub fn glass_beads(
        injection_rate: f64,
        confining_weight: f64,
        particle_diameter: f64,
        bed_thickness: f64,
    ) -> Result<Self, Error> {
        GranularExperiment::new(
            GranularSetup::HOLTZMAN_2012,
            injection_rate,
            confining_weight,
            particle_diameter,
            bed_thickness,
        )
    }

    /// The setup.
    pub fn setup(&self) -> GranularSetup {
        self.setup
    }

    /// Air injection rate q [m³/s].
    pub fn injection_rate(&self) -> f64 {
        self.injection_rate
    }

    /// Confining weight w [N].
    pub fn confining_weight(&self) -> f64 {
        self.confining_weight
    }

    /// Mean bead diameter d [m].
    pub fn particle_diameter(&self) -> f64 {
        self.particle_diameter
    }

    /// Bed thickness b [m].
    pub fn bed_thickness(&self) -> f64 {
        self.bed_thickness
    }

    /// Ca, Ca* (Eq 48), N_f (Eq 50) and the elastic-to-friction ratio (Eq 49).
    pub fn dimensionless(&self) -> GranularGroups {
        self.groups
    }

    /// The regime on Fig 101 with transition zones of the default width [`TRANSITION_BAND`].
    pub fn predict(&self) -> GranularPrediction {
        // The groups are finite and non-negative by construction ([`GranularSetup::groups`]).
        let g = &self.groups;
        let classification =
            classify_checked(g.modified_capillary_number, g.fracturing_number, TRANSITION_BAND);
        g.prediction(classification)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DrainageRegime;

    #[test]
    fn glass_bead_constants_are_the_reports() {
        // Seed L772 and L778.
        let s = GranularSetup::HOLTZMAN_2012;
        assert_eq!((s.system_length(), s.disorder()), (0.2, 0.75), "L = 0.2 m, λ = 0.75 (L772)");
        let (f, m) = (s.fluids(), s.material());
        assert!((f.viscosity() - 1e-3).abs() < 1e-18 && (f.surface_tension() - 0.07).abs() < 1e-17);
        assert!(
            (m.youngs_modulus() - 7e10).abs() < 1e-3
                && (m.friction_coefficient() - 0.3).abs() < 1e-16
        );
        assert!((MILLILITRE_PER_MINUTE - 1.666_666_666_666_666_7e-8).abs() < 1e-23);
        // The consts pass their own constructors' checks.
        assert_eq!(FluidPair::new(f.viscosity(), f.surface_tension()).unwrap(), f);
        assert_eq!(GrainMaterial::new(m.youngs_modulus(), m.friction_coefficient()).unwrap(), m);
        assert_eq!(GranularSetup::new(0.2, 0.75, f, m).unwrap(), s);
    }

    #[test]
    fn groups_by_hand_for_fig99a() {
        // Fig 99a: d = 360 µm, w = 181 N, q = 100 mL/min, b = 4d = 1.44 mm.
        // v = 1.6667e-6/(1.44e-3 · 3.6e-4) = 3.2150 m/s; Ca = 1e-3 · 3.2150/0.07 = 0.045928;
        // Ca* = Ca · (0.2/3.6e-4)/(0.75/0.4375) = 14.884; N_f = 0.143237 · (1 + Ca) = 0.14982
        // (exact rational arithmetic in Python).
        let d = 360e-6;
        let e = GranularExperiment::glass_beads(100.0 * MILLILITRE_PER_MINUTE, 181.0, d, 4.0 * d)
            .unwrap();
        let g = e.dimensionless();
        assert!((g.flow_velocity / 3.215_020_576_131_687_2 - 1.0).abs() < 1e-14, "{g:?}");
        assert!((g.capillary_number / 0.045_928_865_373_309_82 - 1.0).abs() < 1e-14, "{g:?}");
        assert!((g.modified_capillary_number / 14.884_354_519_128_182 - 1.0).abs() < 1e-13);
        assert!((g.fracturing_number / 0.149_815_880_041_194_37 - 1.0).abs() < 1e-13, "{g:?}");
        assert!((g.elastic_to_friction_ratio / 155_212.363_784_051_7 - 1.0).abs() < 1e-13);
        assert!(g.frictional_sliding());
        let text = e.predict().to_string();
        assert_eq!(text, "VF at Ca* = 14.9, N_f = 0.150 (Ca = 0.0459, Δf_e/Δf_f = 1.55e5)");
        assert!(!text.contains("does not apply"), "{text}");
    }

    #[test]
    fn soft_grains_are_flagged() {
        // A hydrogel-like E = 10 kPa under 181 N: ratio = 0.75 (1e4/181)^{2/3} 0.2^{4/3}/0.3
        // = 4.2416, not ≫ 1.
        let soft = GrainMaterial::new(1e4, 0.3).unwrap();
        let setup = GranularSetup::new(0.2, 0.75, FluidPair::AIR_WATER, soft).unwrap();
        let p = GranularExperiment::new(setup, 1e-8, 181.0, 360e-6, 1.44e-3).unwrap().predict();
        assert!(
            (p.groups.elastic_to_friction_ratio / 4.241_579_580_490_35 - 1.0).abs() < 1e-13,
            "{p}"
        );
        assert!(!p.frictional_sliding);
        assert!(p.to_string().contains("Eq 50 does not apply"), "{p}");
        assert_eq!(p.classification.regime, DrainageRegime::CapillaryFingering);
    }

    #[test]
    fn bad_input_names_parameter_value_and_range() {
        let s = GranularSetup::HOLTZMAN_2012;
        let d = 360e-6;
        for (q, w, dd, b, expected) in [
            (0.0, 3.0, d, 4.0 * d, "`injection_rate` = 0 m³/s is out of range; allowed: (0, ∞)"),
            (1e-8, -3.0, d, 4.0 * d, "`confining_weight` = -3 N"),
            (
                1e-8,
                3.0,
                0.2,
                0.2,
                "`particle_diameter` = 0.2 m is out of range; allowed: (0, 0.2) m",
            ),
            (
                1e-8,
                3.0,
                d,
                0.5 * d,
                "`bed_thickness` = 0.00018 m is out of range; allowed: [0.00036, 0.2) m",
            ),
            (1e-8, 3.0, d, f64::NAN, "`bed_thickness` = NaN"),
        ] {
            let e = s.groups(q, w, dd, b).unwrap_err().to_string();
            assert!(e.contains(expected), "{e}");
        }
        let e = GranularSetup::new(-1.0, 0.75, FluidPair::AIR_WATER, GrainMaterial::GLASS);
        assert!(e.unwrap_err().to_string().contains("`system_length`"));
        assert!(FluidPair::new(0.0, 0.07).unwrap_err().to_string().contains("`viscosity`"));
        let e = GrainMaterial::new(f64::INFINITY, 0.3).unwrap_err().to_string();
        assert!(e.contains("`youngs_modulus`"), "{e}");
        // Valid ranges whose velocity overflows are reported, not returned as ∞.
        let e = s.groups(f64::MAX, 3.0, 1e-200, 1e-200).unwrap_err();
        assert!(matches!(e, Error::NotRepresentable { .. }), "{e}");
        let groups =
            GranularExperiment::glass_beads(1e-8, 3.0, d, 4.0 * d).unwrap().dimensionless();
        let e = groups.predict_with_band(0.5).unwrap_err().to_string();
        assert!(e.contains("`band` = 0.5"), "{e}");
        let garbage = GranularGroups { fracturing_number: f64::NAN, ..groups };
        let e = garbage.predict_with_band(3.0).unwrap_err().to_string();
        assert!(e.contains("`fracturing_number` = NaN"), "{e}");
    }
}
