//! Throat properties of a run whose apertures change (the deformable lattice): area, entry
//! pressure and conductances recomputed from the current apertures with the network's own
//! formulas (A = πr², k = r²/8, 2γ/r; `Network`).

use crate::Network;

/// The throat properties the run uses, from the current apertures: area A = πr², entry
/// pressure 2γ/r, conductance Ak/μ (k = r²/8) and its water–water value Ak/(μ length).
pub(crate) struct Throats {
    /// A = πr² [m²].
    pub(crate) area: Vec<f64>,
    /// 2γ/r [Pa].
    pub(crate) entry: Vec<f64>,
    /// Ak/μ [m⁴/(Pa·s)].
    pub(crate) conductance: Vec<f64>,
    /// Ak/(μ length) [m³/(Pa·s)].
    pub(crate) water_conductance: Vec<f64>,
}

impl Throats {
    /// The properties of `apertures` [m] on `network` for water of `viscosity` [Pa·s].
    pub(crate) fn new(network: &Network, apertures: &[f64], viscosity: f64) -> Self {
        let mut throats = Throats {
            area: Vec::new(),
            entry: Vec::new(),
            conductance: Vec::new(),
            water_conductance: Vec::new(),
        };
        throats.update(network, apertures, viscosity);
        throats
    }
    /// Recomputes every property from `apertures` [m].
    pub(crate) fn update(&mut self, network: &Network, apertures: &[f64], viscosity: f64) {
        let gamma = network.surface_tension();
        self.area = apertures.iter().map(|r| std::f64::consts::PI * r * r).collect();
        self.entry = apertures.iter().map(|r| 2.0 * gamma / r).collect();
        // The same expressions as `Network::area` · `Network::permeability` / μ (same bits).
        self.conductance =
            apertures.iter().zip(&self.area).map(|(r, a)| a * (r * r / 8.0) / viscosity).collect();
        self.water_conductance =
            self.conductance.iter().enumerate().map(|(t, g)| g / network.length(t)).collect();
    }
}

/// The flow apertures of a deformed lattice: each throat's `network` aperture times the
/// relative change of the lattice's aperture since `start`, r = r_net · r_lattice / r_start. So
/// a network whose flow apertures differ from the lattice's (the partially drained boundary:
/// k and A ÷ 10³) keeps that difference while its grains move [m].
pub(crate) fn flow_apertures(network: &Network, start: &[f64], lattice: &[f64]) -> Vec<f64> {
    (0..network.throat_count()).map(|t| network.aperture(t) * (lattice[t] / start[t])).collect()
}

/// Σ G over pore `i`'s water neighbours.
pub(crate) fn water_sum_of(
    network: &Network,
    water_conductance: &[f64],
    i: usize,
    gas: &[bool],
) -> f64 {
    network.neighbours(i).filter(|&(_, j)| !gas[j]).map(|(t, _)| water_conductance[t]).sum()
}
