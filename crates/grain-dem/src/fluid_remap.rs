//! Rebuilding the fluid network when the grains have rearranged (a triangle turned over): a new
//! triangulation of the grains as they are, each new domain taking the pressure of the old
//! domain its centre lies in, then one uniform shift of the free pressures so that the fluid
//! content Σ (V_p + D p), D = V_p/K_f + ∂V_p/∂p, is what it was (Eq 11's mass balance across
//! the rebuild).

use crate::disk_triangle_area::triangle_area;
use crate::{Error, PoreFluid, PoreNetwork};

/// What a rebuild did to the fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Remap {
    /// Domains before and after.
    pub domains: [usize; 2],
    /// The uniform pressure shift that kept the fluid content [Pa].
    pub pressure_shift: f64,
    /// Σ V_p after − before at the moment of the rebuild (the tessellation's difference, taken
    /// up by the shift) [m³].
    pub volume_change: f64,
}

/// The index of the domain of `network` whose triangles contain `point`, or the one with the
/// nearest centre.
fn containing_domain(network: &PoreNetwork, positions: &[[f64; 2]], point: [f64; 2]) -> usize {
    let mut nearest = (f64::INFINITY, 0);
    for (d, dom) in network.domains().iter().enumerate() {
        for t in &dom.triangles {
            let v = t.map(|g| positions[g]);
            let inside = (0..3).all(|k| triangle_area(v[k], v[(k + 1) % 3], point) >= 0.0);
            if inside {
                return d;
            }
        }
        let c = dom.centre;
        let dist = (c[0] - point[0]).hypot(c[1] - point[1]);
        if dist < nearest.0 {
            nearest = (dist, d);
        }
    }
    nearest.1
}

impl PoreFluid {
    /// A new network of the grains at `positions` with reference radii `radii` [m] and the
    /// walls at `walls` (as [`PoreNetwork::set_walls`]), with the same fluid, boundary
    /// conditions and grain compressibility; pressures carried over as the module says. Extra
    /// held domains ([`PoreFluid::hold`]) are not carried over.
    pub fn rebuilt(
        &self,
        positions: &[[f64; 2]],
        radii: &[f64],
        walls: [Option<f64>; 4],
    ) -> Result<(PoreFluid, Remap), Error> {
        let old = self.network();
        let mut network = PoreNetwork::new(positions, radii, old.fluid(), old.merging())?;
        network.set_walls(walls);
        network.update_geometry(positions, radii)?;
        let pressure: Vec<f64> = network
            .domains()
            .iter()
            .map(|d| self.pressures()[containing_domain(old, positions, d.centre)])
            .collect();
        let mut fluid = PoreFluid::new(network, self.boundary(), 0.0)?;
        fluid.set_grain_compressibility(self.solid_bulk_modulus(), positions, radii)?;
        fluid.set_pressures(&pressure)?;
        let content = |f: &PoreFluid| -> (f64, f64, f64) {
            let op = f.operator();
            let (mut volume, mut stored, mut free) = (0.0, 0.0, 0.0);
            for (k, d) in f.network().domains().iter().enumerate() {
                volume += d.volume;
                stored += op.storage[k] * f.pressures()[k];
                if !op.held[k] {
                    free += op.storage[k];
                }
            }
            (volume, stored, free)
        };
        let (v_old, s_old, _) = content(self);
        let (v_new, s_new, free) = content(&fluid);
        let shift = if free > 0.0 { (v_old + s_old - v_new - s_new) / free } else { 0.0 };
        let op = fluid.operator();
        let shifted: Vec<f64> = fluid
            .pressures()
            .iter()
            .zip(&op.held)
            .map(|(&p, &held)| if held { p } else { p + shift })
            .collect();
        fluid.set_pressures(&shifted)?;
        let domains = [old.domains().len(), fluid.network().domains().len()];
        Ok((fluid, Remap { domains, pressure_shift: shift, volume_change: v_new - v_old }))
    }
}
