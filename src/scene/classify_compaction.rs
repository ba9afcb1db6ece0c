//! The selector's rule for a compaction scene: an oedometric load on a grain pack is carried
//! by grain contacts, so the model is grain-dem — dry, with no pore network and no fluid
//! coupling built, unless the scene asks for an undrained test, which adds the pore network.

use super::classify::{Classification, Group, Model, Regime};
use super::compaction_scene::compaction_setup;
use super::{Drainage, Scene, SceneError};

/// Classifies an `oedometric-compaction` scene.
pub fn classify_compaction(scene: &Scene) -> Result<Classification, SceneError> {
    let c = compaction_setup(scene)?;
    let overlap = c.consolidation_stress * 2.0 * c.min_radius * grain_dem::OUT_OF_PLANE_WIDTH
        / c.normal_stiffness
        / c.min_radius;
    let groups = vec![
        Group { symbol: "N", value: c.grains as f64, unit: "-", meaning: "number of grains" },
        Group {
            symbol: "σ_c 2r w/(k_n r)",
            value: overlap,
            unit: "-",
            meaning: "contact overlap over radius at the consolidation stress: ≪ 1 for stiff grains",
        },
        Group {
            symbol: "τ",
            value: c.tau(),
            unit: "s",
            meaning: "√(m_min/k_n), the contact time unit; δt = 0.15 τ, below the computed limit (Eq 6–7, V13)",
        },
    ];
    let mut reasons = vec![format!(
        "an oedometric load (σ_c = {:.3e} Pa, ε_v to {}) on a grain pack is carried by grain contacts, and K0 comes out of their friction and rearrangement (L244–270): grain-dem",
        c.consolidation_stress, c.strain
    )];
    if c.drainage == Drainage::Undrained {
        reasons.push(format!(
            "undrained: after the drained consolidation the sample is sealed; a pore network is built on the grains (Eq 8–11, K_f = {:.3e} Pa, grains {}), its pressure forces act on the grains, and the same compaction is run dry to fit the Biot coefficient b of σ' = σ − b p (Eq 27, L336–343)",
            c.fluid.bulk_modulus,
            if c.grain_bulk_modulus.is_finite() {
                format!("compressible, K_s = {:.3e} Pa (Eq 10)", c.grain_bulk_modulus)
            } else {
                "rigid".to_string()
            }
        ));
    } else {
        reasons.push(
            "dry scene: only grains and walls are built — no pore network, no fluid coupling (SPEC §1)"
                .to_string(),
        );
    }
    if c.drainage == Drainage::Dry && !scene.fluids.is_empty() {
        reasons.push(
            "the scene's [fluids] are not used: a drained test measures the skeleton alone (σ' = σ − p with p fixed)".into(),
        );
    }
    if overlap > 0.05 {
        reasons.push(format!(
            "warning: contact overlap {overlap:.3} of the radius at σ_c — the linear contact law is stretched; stiffer grains or a smaller stress keep it ≪ 1"
        ));
    }
    Ok(Classification { groups, regime: Regime::Compaction, model: Model::GrainDem, reasons })
}
