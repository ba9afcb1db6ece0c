//! Properties of the bead-experiment groups: every bad input is an `Err` naming the parameter
//! and no input panics; N_f falls strictly with the weight w and the bead diameter d (Eq 50);
//! Ca* rises strictly with the injection rate q (Eq 48).

use crate::strategies::*;
use capillary_core::*;
use proptest::prelude::*;

const L: f64 = 0.2;

fn groups(q: f64, w: f64, d: f64, b: f64) -> Result<GranularGroups, Error> {
    GranularSetup::HOLTZMAN_2012.groups(q, w, d, b)
}

fn names<T: std::fmt::Debug>(
    result: Result<T, Error>,
    parameter: &str,
) -> Result<(), TestCaseError> {
    let message = result.expect_err("bad input must be an error").to_string();
    prop_assert!(message.contains(&format!("`{parameter}`")), "{message}");
    Ok(())
}

/// Any f64, the special values often.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::num::f64::ANY,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        -1.0..1.0,
    ]
}

proptest! {
    #[test]
    fn any_input_is_ok_or_err_without_panicking(
        q in any_value(), w in any_value(), d in any_value(), b in any_value(),
        length in any_value(), disorder in any_value(), e in any_value(), mu in any_value(),
    ) {
        let valid = q > 0.0 && q.is_finite() && w > 0.0 && w.is_finite() && d > 0.0 && d < L
            && b >= d && b < L;
        match groups(q, w, d, b) {
            Ok(g) => {
                prop_assert!(valid, "accepted q = {q}, w = {w}, d = {d}, b = {b}");
                for x in [g.flow_velocity, g.capillary_number, g.modified_capillary_number,
                          g.fracturing_number, g.elastic_to_friction_ratio] {
                    prop_assert!(x.is_finite() && x >= 0.0, "{g:?}");
                }
                prop_assert!(g.fracturing_number > 0.0);
                let p = GranularExperiment::glass_beads(q, w, d, b).unwrap().predict();
                prop_assert_eq!(p.groups, g);
            }
            Err(Error::Parameter(_)) => prop_assert!(!valid),
            Err(other) => prop_assert!(valid, "{other}"),
        }
        let setup = GrainMaterial::new(e, mu).and_then(|m| {
            GranularSetup::new(length, disorder, FluidPair::AIR_WATER, m)
        });
        if let Ok(s) = setup {
            let _ = GranularExperiment::new(s, q, w, d, b).map(|x| x.predict().to_string());
        }
        let _ = FluidPair::new(q, w);
        let _ = classify_drainage(q, w, d);
    }

    #[test]
    fn bad_controls_name_the_parameter(bad in not_positive(), d in bead_diameter()) {
        let b = 4.0 * d;
        names(groups(bad, 3.0, d, b), "injection_rate")?;
        names(groups(1e-8, bad, d, b), "confining_weight")?;
        names(groups(1e-8, 3.0, bad, b), "particle_diameter")?;
        names(groups(1e-8, 3.0, d, bad), "bed_thickness")?;
        // Thinner than one bead, beads as large as the cell.
        names(groups(1e-8, 3.0, d, d * (1.0 - 1e-9)), "bed_thickness")?;
        names(groups(1e-8, 3.0, L, L), "particle_diameter")?;
        names(GranularExperiment::glass_beads(1e-8, 3.0, d, L), "bed_thickness")?;
    }

    #[test]
    fn bad_setup_names_the_parameter(bad in not_positive(), out in outside_unit_interval()) {
        let (air_water, glass) = (FluidPair::AIR_WATER, GrainMaterial::GLASS);
        names(GranularSetup::new(bad, 0.75, air_water, glass), "system_length")?;
        names(GranularSetup::new(0.2, out, air_water, glass), "disorder")?;
        names(FluidPair::new(bad, 0.07), "viscosity")?;
        names(FluidPair::new(1e-3, bad), "surface_tension")?;
        names(GrainMaterial::new(bad, 0.3), "youngs_modulus")?;
        names(GrainMaterial::new(70e9, bad), "friction_coefficient")?;
        names(classify_drainage(bad.min(-1e-300), 1.0, 3.0), "modified_capillary_number")?;
    }

    #[test]
    fn nf_falls_strictly_with_weight(
        q in injection_rate(), w in confining_weight(), d in bead_diameter(),
        layers in BED_LAYERS, f in log_uniform(-6.0..0.0),
    ) {
        let b = layers * d;
        let light = groups(q, w, d, b).unwrap().fracturing_number;
        let heavy = groups(q, w * (1.0 + f), d, b).unwrap().fracturing_number;
        prop_assert!(heavy < light, "w = {w}: N_f {light} → {heavy} at (1 + {f}) w");
    }

    #[test]
    fn nf_falls_strictly_with_bead_diameter(
        q in injection_rate(), w in confining_weight(), d in bead_diameter(),
        layers in BED_LAYERS, f in log_uniform(-6.0..0.0),
    ) {
        // The same bed for both sizes, at least one layer of the larger beads.
        let coarse_d = d * (1.0 + f);
        let b = layers * coarse_d;
        let fine = groups(q, w, d, b).unwrap().fracturing_number;
        let coarse = groups(q, w, coarse_d, b).unwrap().fracturing_number;
        prop_assert!(coarse < fine, "d = {d}: N_f {fine} → {coarse} at (1 + {f}) d");
        // And for beds that scale with the beads (b = layers · d).
        let scaled = groups(q, w, coarse_d, layers * coarse_d).unwrap().fracturing_number;
        let base = groups(q, w, d, layers * d).unwrap().fracturing_number;
        prop_assert!(scaled < base);
    }

    #[test]
    fn ca_star_rises_strictly_with_injection_rate(
        q in injection_rate(), w in confining_weight(), d in bead_diameter(),
        layers in BED_LAYERS, f in log_uniform(-6.0..0.0),
    ) {
        let b = layers * d;
        let slow = groups(q, w, d, b).unwrap();
        let fast = groups(q * (1.0 + f), w, d, b).unwrap();
        prop_assert!(fast.modified_capillary_number > slow.modified_capillary_number);
        // Ca* ∝ q exactly (Eq 48), to rounding.
        let ratio = fast.modified_capillary_number / slow.modified_capillary_number;
        prop_assert!((ratio / (1.0 + f) - 1.0).abs() < 1e-14, "{ratio}");
    }
}
