//! Integration tests of capillary-core: properties of the entry pressures and throat geometry,
//! the quadrature check, hand-computed dimensionless groups, the bead-experiment regimes
//! (Holtzman et al. 2012), bad input, and the verify cases.

mod bad_input;
mod dimensionless_hand_checks;
mod entry_pressure_props;
mod granular_regime_props;
mod holtzman_2012_bead_regimes;
mod strategies;
mod throat_geometry_props;
mod verification;
