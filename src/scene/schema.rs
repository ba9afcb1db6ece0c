//! The scene schema (serde): every key is documented here and in `docs/scenes.md`.
//!
//! Every section and most keys are optional: a scene states only what its physics needs, and a
//! key a chosen model needs but the scene lacks is an error naming that key ([`need`]).
//! Quantities seep-core has a unit type for are strings with units (`"3 MPa"`); the few it has
//! none for (gradients, fluxes, rates, stiffnesses) are plain numbers in the SI unit their
//! documentation gives.

use seep_core::{
    Density, EosKind, Length, Permeability, Pressure, SurfaceTension, Temperature,
    TemperatureDifference, Time, Viscosity,
};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

use super::{Model, SceneError};

/// One physical situation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, used for output file names.
    pub name: String,
    /// Seed of every random choice (disorder, placement, synthetic records) [-].
    #[serde(default)]
    pub seed: u64,
    /// Force a model instead of letting the selector choose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
    /// Lake venting: how gas leaves an open conduit; default instantaneous.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conduit_flow: Option<ConduitFlow>,
    /// The sediment.
    #[serde(default)]
    pub sediment: Sediment,
    /// The fluids (absent in a dry scene).
    #[serde(default)]
    pub fluids: Fluids,
    /// The in-situ state.
    #[serde(default)]
    pub state: State,
    /// Size and resolution of the modelled domain.
    #[serde(default)]
    pub domain: Domain,
    /// Hydrate kinetics of the continuum venting model (Eq 61).
    #[serde(default)]
    pub hydrate: Hydrate,
    /// What drives the scene.
    pub forcing: Forcing,
}

/// How gas leaves an open lake conduit (Scandella et al. 2011, L813, L843).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConduitFlow {
    /// The open column empties at once (the report's simplification).
    Instantaneous,
    /// Darcy flow through the open conduit, with `sediment.conduit_permeability` and
    /// `fluids.gas_viscosity`.
    Darcy,
}

/// The sediment.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sediment {
    /// Mean grain radius r_g [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grain_radius: Option<Length>,
    /// Grain DEM: r_max/r_min of radii uniform in [r_min, r_max] around the mean r_g; default
    /// 5/3 (L246) [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_ratio: Option<f64>,
    /// Grain DEM: solid density ρ_s; default 2650 kg/m³ [kg/m³].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grain_density: Option<Density>,
    /// Grain DEM: normal contact stiffness k_n (Eq 1) [N/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_stiffness: Option<f64>,
    /// Grain DEM: shear contact stiffness k_s (Eq 1); default k_n [N/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_stiffness: Option<f64>,
    /// Grain DEM: contact friction coefficient μ̄; default 0.5 [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Bulk modulus of the grains K_s (Eq 10, undrained compaction); default rigid [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grain_bulk_modulus: Option<Pressure>,
    /// Pore-scale disorder λ in (0, 1): throat apertures uniform in [1 − λ, 1 + λ] r̄ [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disorder: Option<f64>,
    /// Ratio of horizontal to vertical effective stress K0 [-]; default 0.53 for gas injection
    /// (the report's DEM at 3 MPa, L367) and 0.75 for the hydrate ridge (Eq 64, L1003).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_stress_ratio: Option<f64>,
    /// Porosity φ [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub porosity: Option<f64>,
    /// Bulk density ρ_b of the water-saturated sediment [kg/m³].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bulk_density: Option<Density>,
    /// Tensile strength: σ_T of the hydrate ridge; for the lake, T at the base of the column
    /// (T grows linearly from zero at the floor, Eq 52) [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength: Option<Pressure>,
    /// Compressive strength: σ_C of the hydrate ridge; for the lake, C at the base of the column
    /// [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compressive_strength: Option<Pressure>,
    /// Lake: set T' = C' so that the ebullition number N_e = h (T' + C')/ΔP_h (Eq 53) has this
    /// value, instead of giving the strengths [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ebullition_number: Option<f64>,
    /// Permeability of an open conduit k_conduit [m²].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conduit_permeability: Option<Permeability>,
    /// Hydrate ridge: gas saturation a conduit needs to connect (also the initial S_g) [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conduit_gas_saturation: Option<f64>,
    /// Hydrate ridge: smallest gas saturation S_g^min [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minimum_gas_saturation: Option<f64>,
}

/// The fluids.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluids {
    /// Gas–water interfacial tension γ [N/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_tension: Option<SurfaceTension>,
    /// Water viscosity μ [Pa·s]; default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub water_viscosity: Option<Viscosity>,
    /// Gas viscosity μ_g [Pa·s] (conduit flow).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gas_viscosity: Option<Viscosity>,
    /// The gas EOS; default Duan 1992.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eos: Option<EosKind>,
    /// Water bulk modulus K_f (Eq 11); default 1e7 Pa, the report's undrained test (L340) [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub water_bulk_modulus: Option<Pressure>,
}

impl Fluids {
    /// Whether the scene names any fluid property (a dry scene names none).
    pub fn is_empty(&self) -> bool {
        *self == Fluids::default()
    }
}

/// The in-situ state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Vertical effective stress σ'_v [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_effective_stress: Option<Pressure>,
    /// Temperature (at the sediment surface for the venting models) [K].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<Temperature>,
    /// Pore-water pressure [Pa] (needed for hydrate scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pore_pressure: Option<Pressure>,
    /// Water depth above the sediment [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub water_depth: Option<Length>,
    /// Geothermal gradient below the floor [K/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geothermal_gradient: Option<f64>,
}

/// Size and resolution of the domain.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Thickness of the modelled sediment column (lake: the gas generation depth h; ridge: H)
    /// [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<Length>,
    /// Cells over the column (1D models) [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells: Option<usize>,
    /// Number of grains (grain DEM) [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grains: Option<usize>,
}

/// Hydrate kinetics of the continuum venting model (Eq 61).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hydrate {
    /// K_h of Eq 61 [kg/(m³·Pa·s)].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_constant: Option<f64>,
    /// Activation energy E of Eq 61 [J/mol].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub activation_energy: Option<f64>,
}

/// What drives the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Forcing {
    /// Gas pushed into the sediment from below.
    GasInjection {
        /// Capillary number Ca = μv/γ of the injection; absent or 0 means quasi-static [-].
        #[serde(default)]
        capillary_number: Option<f64>,
        /// Size of the invaded domain L [m] (for Ca* = Ca (L/a)/χ(λ)).
        #[serde(default)]
        domain_size: Option<Length>,
    },
    /// Hydrate in a pore heated by a temperature step.
    Heating {
        /// The temperature step ΔT [K].
        temperature_step: TemperatureDifference,
        /// Pore size a [m]; default: the grain radius.
        #[serde(default)]
        pore_size: Option<Length>,
        /// Fraction of the pore filled by hydrate [-]; default 0.5.
        #[serde(default)]
        hydrate_fraction: Option<f64>,
        /// Fraction of the pore filled by gas [-]; default 0.1.
        #[serde(default)]
        gas_fraction: Option<f64>,
        /// How long to simulate [s].
        duration: Time,
        /// Multiple of the published Kim–Bishnoi rate constant [-]; default 1.
        #[serde(default)]
        rate_factor: Option<f64>,
    },
    /// Gas generated in shallow mud under a varying hydrostatic load (a lake): a load record
    /// from a CSV file, or a synthetic normally distributed record.
    HydrostaticLoad {
        /// CSV with `time [unit]` and `pressure [unit]` columns (relative to the scene file);
        /// when absent, the synthetic record below.
        #[serde(default)]
        csv: Option<PathBuf>,
        /// Synthetic record: standard deviation of the load; default 1 kPa (L855) [Pa].
        #[serde(default)]
        standard_deviation: Option<Pressure>,
        /// Synthetic record: sampling interval; default 1 h [s].
        #[serde(default)]
        interval: Option<Time>,
        /// Synthetic record: correlation time of the AR(1) process; default 12 h [s].
        #[serde(default)]
        correlation_time: Option<Time>,
        /// Synthetic record: length [s].
        #[serde(default)]
        duration: Option<Time>,
        /// Methane generation rate per bulk volume G; default 2e-8 [mol/(m³·s)].
        #[serde(default)]
        generation_rate: Option<f64>,
    },
    /// Semi-diurnal tides over a deep column fed by gas from below (Hydrate Ridge, Eq 63).
    Tides {
        /// Tidal amplitude z_tide; default 1 m [m].
        #[serde(default)]
        amplitude: Option<Length>,
        /// Tidal period t_tide; default 12 h [s].
        #[serde(default)]
        period: Option<Time>,
        /// Gas mass flux into the base F_source; default 1e-4 [kg/(m²·s)].
        #[serde(default)]
        source_flux: Option<f64>,
        /// How long to simulate; default 10 days (Fig 107) [s].
        #[serde(default)]
        duration: Option<Time>,
    },
    /// A dry grain pack settled under gravity, consolidated isotropically and compacted
    /// oedometrically (lateral walls fixed), recording K0 = σ_h/σ_v (L244–270).
    OedometricCompaction {
        /// Isotropic consolidation stress before the oedometric test; default 20 kPa (L256)
        /// [Pa].
        #[serde(default)]
        consolidation_stress: Option<Pressure>,
        /// Vertical strain at the end of the first loading [-].
        strain: f64,
        /// Unload to the consolidation stress and reload to 1.5 × `strain` (hysteresis);
        /// default true. Dry only.
        #[serde(default)]
        unload: Option<bool>,
        /// `"dry"` (default) or `"undrained"`: after consolidation (drained, p = 0) the sample
        /// is sealed with a pore fluid and compacted, beside the same compaction dry, and the
        /// Biot coefficient is fitted (L336–343).
        #[serde(default)]
        drainage: Option<Drainage>,
        /// Contact-bond strength σ̄_c = τ̄_c, bonds made at the consolidated state; default none
        /// [Pa].
        #[serde(default)]
        bond_strength: Option<Pressure>,
    },
}

/// Whether the pore fluid can leave a compacted sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Drainage {
    /// No pore fluid (the skeleton alone).
    Dry,
    /// Sealed: the pore fluid is compressed with the sample.
    Undrained,
}

/// `value`, or an error saying that the scene needs `key` for `purpose`.
pub fn need<T>(value: Option<T>, key: &str, purpose: &str) -> Result<T, SceneError> {
    value.ok_or_else(|| SceneError::Invalid {
        message: format!("`{key}` is needed {purpose}, and the scene does not give it"),
    })
}
