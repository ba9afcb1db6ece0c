//! Shared proptest strategies with named ranges.

use proptest::prelude::*;
use std::ops::Range;

/// Grain radii from clay to coarse sand [m].
pub const GRAIN_RADIUS: Range<f64> = 1e-8..1e-3;
/// Relative gaps d/r_g from near-full overlap to wide gaps [-] (valid: d/r_g > −2).
pub const RELATIVE_GAP: Range<f64> = -1.95..4.0;
/// Relative gaps of the verification range, d/r_g ∈ [−1.5, 2] [-].
pub const RELATIVE_GAP_VERIFIED: Range<f64> = -1.5..2.0;
/// Gas–water and other interfacial tensions [N/m].
pub const SURFACE_TENSION: Range<f64> = 0.01..0.1;
/// Dynamic viscosities of water, brines and oils [Pa·s].
pub const VISCOSITY: Range<f64> = 1e-4..1e-1;

/// Values that no strictly positive physical parameter may take.
pub fn not_positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        -1e3..0.0
    ]
}

/// Values outside (0, 1).
pub fn outside_unit_interval() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(0.0), Just(1.0), -10.0..0.0, 1.0..10.0, Just(f64::INFINITY)]
}

/// `10^e` for e uniform in `exponents`: samples evenly across decades.
pub fn log_uniform(exponents: Range<f64>) -> impl Strategy<Value = f64> {
    exponents.prop_map(|e| 10f64.powf(e))
}

/// Air injection rates, 6e-5 to 6000 mL/min (the bead experiments: 0.1–100 mL/min) [m³/s].
pub fn injection_rate() -> impl Strategy<Value = f64> {
    log_uniform(-12.0..-4.0)
}

/// Confining weights, 10 mN to 10 kN (the bead experiments: 3–181 N) [N].
pub fn confining_weight() -> impl Strategy<Value = f64> {
    log_uniform(-2.0..4.0)
}

/// Bead diameters, 1 µm to 5 mm (the bead experiments: d = 360 µm) [m]. With at most 8 layers
/// and a factor 2 the bed stays thinner than the report's L = 0.2 m cell.
pub fn bead_diameter() -> impl Strategy<Value = f64> {
    log_uniform(-6.0..-2.3)
}

/// Bed thickness in bead diameters, b/d: one to eight layers ("a few", seed L793) [-].
pub const BED_LAYERS: Range<f64> = 1.0..8.0;
