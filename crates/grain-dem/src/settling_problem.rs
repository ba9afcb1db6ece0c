//! The settling benchmark problem shared with the peer (`../shared/peers/dem`, L244–250): disks
//! with radii uniform in [1, 5/3] cm, k_n = k_s = 1e7 N/m, μ̄ = 0.5, dashpots 2000/1000 s⁻¹,
//! placed at solid fraction 0.4 in a box whose settled bed is about half as tall as it is wide.

use crate::{Assembly, BoxWalls, ContactModel, Controls, Error, Grains, Placement};
use std::f64::consts::PI;
use std::fmt::Write;

/// Solid density of the benchmark grains [kg/m³].
pub const DENSITY: f64 = 2650.0;
/// Smallest radius r_min [m].
pub const MIN_RADIUS: f64 = 0.01;
/// Largest radius, 5/3 r_min (L246) [m].
pub const MAX_RADIUS: f64 = MIN_RADIUS * 5.0 / 3.0;
/// Normal and shear stiffness k_n = k_s [N/m].
pub const STIFFNESS: f64 = 1e7;
/// Gravity [m/s²].
pub const GRAVITY: f64 = 9.81;

/// One instance of the settling benchmark: `count` grains placed from `seed`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettlingProblem {
    /// Number of grains.
    pub count: usize,
    /// Seed of the placement.
    pub seed: u64,
}

impl SettlingProblem {
    /// τ = √(m_min / k_n), the time unit the peer deck's step is given in [s].
    pub fn tau() -> f64 {
        (DENSITY * PI * MIN_RADIUS * MIN_RADIUS / STIFFNESS).sqrt()
    }

    /// The contact model: k_n = k_s = 1e7 N/m, μ̄ = 0.5, γ_n = 2000 s⁻¹, γ_t = 1000 s⁻¹.
    pub fn model() -> Result<ContactModel, Error> {
        ContactModel::new(STIFFNESS, STIFFNESS, 0.5)?.with_damping(2000.0, 1000.0)
    }

    /// Box width and initial fill height: the expected solid area at solid fraction 0.4, and a
    /// settled bed (solid fraction ≈ 0.83) half as tall as the box is wide [m].
    pub fn box_size(&self) -> [f64; 2] {
        let mean_r2 =
            (MIN_RADIUS * MIN_RADIUS + MIN_RADIUS * MAX_RADIUS + MAX_RADIUS * MAX_RADIUS) / 3.0;
        let solid = self.count as f64 * PI * mean_r2;
        let width = (2.0 * solid / 0.83).sqrt();
        [width, solid / (0.4 * width)]
    }

    /// The random non-overlapping placement in [0, width] × [0, height].
    pub fn placement(&self) -> Placement {
        let [width, height] = self.box_size();
        Placement {
            count: self.count,
            min_radius: MIN_RADIUS,
            max_radius: MAX_RADIUS,
            region: [0.0, width, 0.0, height],
            seed: self.seed,
        }
    }

    /// The assembly ready to settle under gravity in an open-top box, at δt = `dt_over_tau` τ.
    pub fn assembly(&self, dt_over_tau: f64) -> Result<Assembly, Error> {
        let (positions, radii) = self.placement().place()?;
        Self::assembly_of(&positions, &radii, self.box_size()[0], dt_over_tau)
    }

    /// The benchmark assembly for given grains (e.g. read from the peer's `init_N*.csv`).
    pub fn assembly_of(
        positions: &[[f64; 2]],
        radii: &[f64],
        width: f64,
        dt_over_tau: f64,
    ) -> Result<Assembly, Error> {
        let grains = Grains::new(DENSITY, positions, radii)?;
        let walls = BoxWalls::open_top(0.0, width, 0.0)?;
        let mut controls = Controls::new(dt_over_tau * Self::tau())?;
        controls.check_interval = 500;
        Assembly::new(grains, walls, Self::model()?, GRAVITY, controls)
    }

    /// Reads a packing in the peer's `init_N*.csv` form: a `# W=<width>` header line, then
    /// `id,x,y,r` rows (other `#` lines and an `id` header skipped).
    pub fn read_packing(text: &str) -> Result<Packing, Error> {
        let mut width = None;
        let (mut positions, mut radii) = (Vec::new(), Vec::new());
        for (k, line) in text.lines().enumerate() {
            let bad = |what: &str| Error::InvalidInput(format!("packing line {}: {what}", k + 1));
            if let Some(rest) = line.strip_prefix("# W=") {
                let w = rest.split_whitespace().next().ok_or_else(|| bad("no width after W="))?;
                width = Some(w.parse::<f64>().map_err(|e| bad(&format!("width {w:?}: {e}")))?);
            } else if !line.starts_with('#') && !line.starts_with("id") && !line.trim().is_empty() {
                let f = line
                    .split(',')
                    .map(|s| s.trim().parse::<f64>())
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| bad(&format!("{e}")))?;
                let [_, x, y, r] = f[..] else { return Err(bad("expected id,x,y,r")) };
                positions.push([x, y]);
                radii.push(r);
            }
        }
        let width = width.ok_or_else(|| Error::InvalidInput("packing: no `# W=` line".into()))?;
        Ok(Packing { positions, radii, width })
    }

    /// A dense bed made of `copies` side-by-side copies of a settled bed of `width` (as the
    /// peer's `tile.py`): positions, radii and the new width [m].
    pub fn tiled(
        positions: &[[f64; 2]],
        radii: &[f64],
        width: f64,
        copies: usize,
    ) -> (Vec<[f64; 2]>, Vec<f64>, f64) {
        let x = (0..copies)
            .flat_map(|k| positions.iter().map(move |p| [p[0] + k as f64 * width, p[1]]))
            .collect();
        (x, radii.repeat(copies), copies as f64 * width)
    }

    /// The grains as a LAMMPS `atom_style sphere` data file for the peer deck
    /// (`in.settle.lmp`, which sets the density itself), in the box [0, width] × [0, height].
    pub fn lammps_data(positions: &[[f64; 2]], radii: &[f64], width: f64, height: f64) -> String {
        let mut s = format!(
            "2d settling benchmark N={} (seep grain-dem)\n\n{} atoms\n1 atom types\n\n\
             0 {width:.17e} xlo xhi\n0 {height:.17e} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n",
            positions.len(),
            positions.len(),
        );
        for (k, (x, r)) in positions.iter().zip(radii).enumerate() {
            let _ =
                writeln!(s, "{} 1 {:.17e} {DENSITY} {:.17e} {:.17e} 0", k + 1, 2.0 * r, x[0], x[1]);
        }
        s
    }
}

/// Grains read by [`SettlingProblem::read_packing`].
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    /// Grain centres [m].
    pub positions: Vec<[f64; 2]>,
    /// Grain radii [m].
    pub radii: Vec<f64>,
    /// Width of the box [m].
    pub width: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peer_packing_is_read_and_bad_lines_are_errors() {
        let Packing { positions: x, radii: r, width: w } = SettlingProblem::read_packing(
            "# W=0.5 m\nid,x,y,r\n1,0.1,0.2,0.01\n2, 0.3 ,0.2,0.012\n",
        )
        .unwrap();
        assert_eq!((x.len(), r.len()), (2, 2));
        assert!(w == 0.5 && x[1] == [0.3, 0.2] && r[1] == 0.012);
        for bad in
            ["1,0.1,0.2,0.01\n", "# W=0.5\n1,0.1,0.2\n", "# W=x\n", "# W=0.5\n1,a,0.2,0.01\n"]
        {
            assert!(
                matches!(SettlingProblem::read_packing(bad), Err(Error::InvalidInput(_))),
                "{bad}"
            );
        }
    }

    #[test]
    fn box_is_sized_for_the_expected_solid_area() {
        let p = SettlingProblem { count: 2000, seed: 1 };
        let [w, h] = p.box_size();
        let mean_r2 = (MIN_RADIUS.powi(2) + MIN_RADIUS * MAX_RADIUS + MAX_RADIUS.powi(2)) / 3.0;
        let solid = 2000.0 * PI * mean_r2;
        assert!((0.4 * w * h / solid - 1.0).abs() < 1e-12);
        // The settled bed (solid fraction 0.83) is half as tall as the box is wide.
        assert!((solid / (0.83 * w) / w - 0.5).abs() < 1e-12);
        // Random sequential addition rejects large disks more often: a little less solid.
        let (_, r) = p.placement().place().unwrap();
        let placed: f64 = r.iter().map(|r| PI * r * r).sum();
        assert!((0.35..0.4).contains(&(placed / (w * h))), "{}", placed / (w * h));
    }

    #[test]
    fn lammps_data_lists_every_grain_with_its_diameter() {
        let p = SettlingProblem { count: 3, seed: 2 };
        let (x, r) = p.placement().place().unwrap();
        let data = SettlingProblem::lammps_data(&x, &r, 1.0, 1.0);
        assert!(data.contains("3 atoms"));
        let atoms: Vec<&str> =
            data.lines().skip_while(|l| !l.starts_with("Atoms")).skip(2).collect();
        assert_eq!(atoms.len(), 3);
        let diameter: f64 = atoms[1].split_whitespace().nth(2).unwrap().parse().unwrap();
        assert!((diameter - 2.0 * r[1]).abs() <= 1e-15 * diameter);
    }

    #[test]
    fn tiled_copies_sit_side_by_side() {
        let (x, r, w) = SettlingProblem::tiled(&[[0.1, 0.2], [0.3, 0.4]], &[0.01, 0.02], 0.5, 3);
        assert_eq!(x.len(), 6);
        assert_eq!(r, vec![0.01, 0.02, 0.01, 0.02, 0.01, 0.02]);
        assert!((w - 1.5).abs() < 1e-15 && (x[5][0] - 1.3).abs() < 1e-15 && x[5][1] == 0.4);
    }
}
