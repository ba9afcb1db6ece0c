//! capillary-core's verification cases for `cargo xtask verify` (SPEC §4), one per file.

mod entry_pressure_slope;
mod eq15_contact_limit;
mod fig89_groups;
mod holtzman_2012_bead_regimes;
mod throat_geometry_vs_quadrature;

use seep_core::verification::Case;

/// Gas–water interfacial tension used by the report's examples, γ = 0.07 N/m (seed L566) [N/m].
const SURFACE_TENSION: f64 = 0.07;

/// The cases capillary-core contributes to `cargo xtask verify` (all fast, all in `--quick`).
///
/// ```
/// let cases = capillary_core::verification_cases();
/// assert!(cases.iter().any(|c| c.name == "capillary-core/entry-pressure-slope"));
/// ```
pub fn verification_cases() -> Vec<Case> {
    vec![
        Case {
            name: "capillary-core/throat-geometry-vs-quadrature",
            spec_id: "CAP-1",
            in_quick: true,
            run: throat_geometry_vs_quadrature::run,
        },
        Case {
            name: "capillary-core/entry-pressure-slope",
            spec_id: "CAP-2",
            in_quick: true,
            run: entry_pressure_slope::run,
        },
        Case {
            name: "capillary-core/eq15-contact-limit",
            spec_id: "CAP-3",
            in_quick: true,
            run: eq15_contact_limit::run,
        },
        Case {
            name: "capillary-core/fig89-groups",
            spec_id: "CAP-4",
            in_quick: true,
            run: fig89_groups::run,
        },
        Case {
            name: "capillary-core/holtzman-2012-bead-regimes",
            spec_id: "CAP-5",
            in_quick: true,
            run: holtzman_2012_bead_regimes::run,
        },
    ]
}

/// Maps a library error into the case's error text.
fn text(e: crate::Error) -> String {
    e.to_string()
}
