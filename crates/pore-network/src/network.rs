//! The pore/throat graph: pores with coordinates and volume, throats with aperture and length,
//! inlet and outlet pore sets, and a compressed adjacency list.

use crate::Error;
use std::f64::consts::PI;

/// The interfacial tension used when a network file gives none: gas–water, γ = 0.07 N/m (the
/// report's value, L570) [N/m].
pub const DEFAULT_SURFACE_TENSION: f64 = 0.07;

/// The pore and throat arrays a [`Network`] is built from (SI units, 0-based pore indices).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NetworkData {
    /// Pore-centre x coordinates [m].
    pub pore_x: Vec<f64>,
    /// Pore-centre y coordinates [m].
    pub pore_y: Vec<f64>,
    /// Pore volumes [m³].
    pub pore_volume: Vec<f64>,
    /// First pore of each throat.
    pub throat_pore1: Vec<usize>,
    /// Second pore of each throat.
    pub throat_pore2: Vec<usize>,
    /// Throat apertures (radii) r [m].
    pub throat_aperture: Vec<f64>,
    /// Throat lengths, pore centre to pore centre [m].
    pub throat_length: Vec<f64>,
    /// Pores that start gas-filled (the injection set).
    pub inlet: Vec<usize>,
    /// Pores connected to the water outlet (breakthrough happens when gas enters one).
    pub outlet: Vec<usize>,
    /// Gas–water interfacial tension γ [N/m].
    pub surface_tension: f64,
}

/// A validated pore network.
///
/// Throat area A = πr² and permeability k = r²/8 (L676); entry pressure 2γ/r (Eq 40).
///
/// ```
/// use pore_network::{Network, NetworkData};
/// let net = Network::new(NetworkData {
///     pore_x: vec![0.0, 1e-6], pore_y: vec![0.0, 0.0], pore_volume: vec![1e-18, 1e-18],
///     throat_pore1: vec![0], throat_pore2: vec![1], throat_aperture: vec![0.5e-6],
///     throat_length: vec![1e-6], inlet: vec![0], outlet: vec![1], surface_tension: 0.07,
/// })?;
/// assert!((net.entry_pressure(0) - 2.8e5).abs() < 1e-6);
/// # Ok::<(), pore_network::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    data: NetworkData,
    /// CSR offsets into `adjacency`, one per pore plus one.
    offsets: Vec<usize>,
    /// (throat, neighbouring pore) pairs grouped by pore.
    adjacency: Vec<(u32, u32)>,
    is_inlet: Vec<bool>,
    is_outlet: Vec<bool>,
}

fn check_finite(field: &'static str, values: &[f64], positive: bool) -> Result<(), Error> {
    for (i, &v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::at(field, i, format!("{v} is not a finite number")));
        }
        if positive && v <= 0.0 {
            return Err(Error::at(field, i, format!("{v} must be > 0")));
        }
    }
    Ok(())
}

fn check_len(field: &'static str, len: usize, expected: usize, of: &str) -> Result<(), Error> {
    if len == expected {
        Ok(())
    } else {
        Err(Error::field(field, format!("has {len} entries, {of} has {expected}")))
    }
}

fn check_pore_set(field: &'static str, set: &[usize], pores: usize) -> Result<Vec<bool>, Error> {
    let mut member = vec![false; pores];
    for (i, &p) in set.iter().enumerate() {
        if p >= pores {
            return Err(Error::at(field, i, format!("pore {p} does not exist ({pores} pores)")));
        }
        if member[p] {
            return Err(Error::at(field, i, format!("pore {p} is listed twice")));
        }
        member[p] = true;
    }
    Ok(member)
}

impl Network {
    /// Validates `data` and builds the adjacency. Errors name the field and the index.
    pub fn new(data: NetworkData) -> Result<Self, Error> {
        let n = data.pore_x.len();
        if n == 0 {
            return Err(Error::field("pores.x", "the network has no pores"));
        }
        // Pores and throats are u32 in the adjacency, and its 2M entries are u32-indexed.
        if n > u32::MAX as usize {
            return Err(Error::field("pores.x", format!("{n} pores, at most {}", u32::MAX)));
        }
        let m = data.throat_pore1.len();
        if m > (u32::MAX / 2) as usize {
            return Err(Error::field(
                "throats.pore1",
                format!("{m} throats, at most {}", u32::MAX / 2),
            ));
        }
        check_len("pores.y", data.pore_y.len(), n, "pores.x")?;
        check_len("pores.volume", data.pore_volume.len(), n, "pores.x")?;
        check_len("throats.pore2", data.throat_pore2.len(), m, "throats.pore1")?;
        check_len("throats.aperture", data.throat_aperture.len(), m, "throats.pore1")?;
        check_len("throats.length", data.throat_length.len(), m, "throats.pore1")?;
        check_finite("pores.x", &data.pore_x, false)?;
        check_finite("pores.y", &data.pore_y, false)?;
        check_finite("pores.volume", &data.pore_volume, true)?;
        check_finite("throats.aperture", &data.throat_aperture, true)?;
        check_finite("throats.length", &data.throat_length, true)?;
        let gamma = data.surface_tension;
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(Error::field("gamma", format!("{gamma} N/m must be finite and > 0")));
        }
        for (field, ends) in
            [("throats.pore1", &data.throat_pore1), ("throats.pore2", &data.throat_pore2)]
        {
            if let Some((i, &p)) = ends.iter().enumerate().find(|(_, p)| **p >= n) {
                return Err(Error::at(field, i, format!("pore {p} does not exist ({n} pores)")));
            }
        }
        if let Some(i) = (0..m).find(|&i| data.throat_pore1[i] == data.throat_pore2[i]) {
            return Err(Error::at("throats.pore2", i, "a throat joins a pore to itself"));
        }
        for (t, &r) in data.throat_aperture.iter().enumerate() {
            let pe = 2.0 * gamma / r;
            if !pe.is_finite() {
                return Err(Error::at(
                    "throats.aperture",
                    t,
                    format!("{r} m gives entry pressure {pe}"),
                ));
            }
        }
        if data.inlet.is_empty() {
            return Err(Error::field("inlet", "the inlet set is empty"));
        }
        let is_inlet = check_pore_set("inlet", &data.inlet, n)?;
        let is_outlet = check_pore_set("outlet", &data.outlet, n)?;
        let mut degree = vec![0usize; n + 1];
        for t in 0..m {
            degree[data.throat_pore1[t] + 1] += 1;
            degree[data.throat_pore2[t] + 1] += 1;
        }
        for p in 0..n {
            degree[p + 1] += degree[p];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut adjacency = vec![(0u32, 0u32); 2 * m];
        for t in 0..m {
            let (a, b) = (data.throat_pore1[t], data.throat_pore2[t]);
            adjacency[fill[a]] = (t as u32, b as u32);
            fill[a] += 1;
            adjacency[fill[b]] = (t as u32, a as u32);
            fill[b] += 1;
        }
        Ok(Network { data, offsets, adjacency, is_inlet, is_outlet })
    }

    /// The arrays the network was built from.
    pub fn data(&self) -> &NetworkData {
        &self.data
    }
    /// Number of pores.
    pub fn pore_count(&self) -> usize {
        self.data.pore_x.len()
    }
    /// Number of throats.
    pub fn throat_count(&self) -> usize {
        self.data.throat_pore1.len()
    }
    /// Gas–water interfacial tension γ [N/m].
    pub fn surface_tension(&self) -> f64 {
        self.data.surface_tension
    }
    /// (throat, neighbouring pore) pairs of `pore`, in throat order of insertion.
    pub fn neighbours(&self, pore: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.adjacency[self.offsets[pore]..self.offsets[pore + 1]]
            .iter()
            .map(|&(t, q)| (t as usize, q as usize))
    }
    /// The (throat, neighbouring pore) pairs of `pore` as stored (u32), for hot loops.
    pub(crate) fn adjacency(&self, pore: usize) -> &[(u32, u32)] {
        &self.adjacency[self.offsets[pore]..self.offsets[pore + 1]]
    }
    /// The two pores of `throat`.
    pub fn throat_pores(&self, throat: usize) -> (usize, usize) {
        (self.data.throat_pore1[throat], self.data.throat_pore2[throat])
    }
    /// Aperture r of `throat` [m].
    pub fn aperture(&self, throat: usize) -> f64 {
        self.data.throat_aperture[throat]
    }
    /// Length of `throat` [m].
    pub fn length(&self, throat: usize) -> f64 {
        self.data.throat_length[throat]
    }
    /// Volume of `pore` [m³].
    pub fn volume(&self, pore: usize) -> f64 {
        self.data.pore_volume[pore]
    }
    /// Throat area A = πr² [m²] (L676).
    pub fn area(&self, throat: usize) -> f64 {
        let r = self.aperture(throat);
        PI * r * r
    }
    /// Throat permeability k = r²/8 [m²] (L676, Poiseuille).
    pub fn permeability(&self, throat: usize) -> f64 {
        let r = self.aperture(throat);
        r * r / 8.0
    }
    /// Eq 40: capillary entry pressure of `throat`, `(2.0 * gamma) / aperture` [Pa].
    pub fn entry_pressure(&self, throat: usize) -> f64 {
        (2.0 * self.data.surface_tension) / self.aperture(throat)
    }
    /// Whether `pore` is in the inlet set.
    pub fn is_inlet(&self, pore: usize) -> bool {
        self.is_inlet[pore]
    }
    /// Whether `pore` is in the outlet set.
    pub fn is_outlet(&self, pore: usize) -> bool {
        self.is_outlet[pore]
    }
    /// A copy with every aperture multiplied by `factor` (a test of rank-order invariance).
    pub fn with_apertures_scaled(&self, factor: f64) -> Result<Self, Error> {
        let mut data = self.data.clone();
        data.throat_aperture.iter_mut().for_each(|r| *r *= factor);
        Network::new(data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_pores() -> NetworkData {
        NetworkData {
            pore_x: vec![0.0, 1.0],
            pore_y: vec![0.0, 0.0],
            pore_volume: vec![1.0, 1.0],
            throat_pore1: vec![0],
            throat_pore2: vec![1],
            throat_aperture: vec![0.1],
            throat_length: vec![1.0],
            inlet: vec![0],
            outlet: vec![1],
            surface_tension: 0.07,
        }
    }

    #[test]
    fn area_and_permeability_follow_the_aperture() {
        let net = Network::new(two_pores()).unwrap();
        assert!((net.area(0) - PI * 0.01).abs() < 1e-15);
        assert!((net.permeability(0) - 0.01 / 8.0).abs() < 1e-15);
        assert_eq!(net.neighbours(0).collect::<Vec<_>>(), vec![(0, 1)]);
    }

    #[test]
    fn bad_fields_are_named_with_their_index() {
        let mut d = two_pores();
        d.throat_pore2[0] = 7;
        let e = Network::new(d).unwrap_err().to_string();
        assert!(e.contains("`throats.pore2`[0]"), "{e}");
        let mut d = two_pores();
        d.throat_aperture[0] = -1.0;
        assert!(Network::new(d).unwrap_err().to_string().contains("`throats.aperture`[0]"));
        let mut d = two_pores();
        d.inlet.clear();
        assert!(Network::new(d).unwrap_err().to_string().contains("`inlet`"));
        let mut d = two_pores();
        d.pore_y[1] = f64::NAN;
        assert!(Network::new(d).unwrap_err().to_string().contains("`pores.y`[1]"));
    }
}
