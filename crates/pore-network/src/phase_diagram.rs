//! The phase diagrams of drainage: Ca*–λ in a rigid medium (Fig 90) and Ca*–N_f in a deformable
//! one (Fig 91, points with a fracturing number): one viscous-drainage run per point, each from
//! its own seed, in parallel with rayon, runnable in shards, and resumable:
//! [`run_phase_diagram_in`] writes each point's CSV row to its own file as it finishes and, on
//! resume, reads back the rows already written instead of running their points again.

use crate::{
    Confinement, DEFAULT_COHESION, DrainageControls, DrainageHooks, DrainageParameters, Error,
    Injection, InvasionOptions, LatticeMechanics, MechanicsParameters, PatternFeatures,
    PressureScheme, Regime, SquareLattice, StopAt, classify_deformable, drain, drain_deforming,
    fracture_share, invade, pattern_features, write_atomically,
};
use rayon::prelude::*;
use seep_core::{Allowed, require};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One point of the diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhasePoint {
    /// Modified capillary number Ca* = Ca (L/a)/χ(λ) (Eq 48, L594) [-].
    pub modified_capillary_number: f64,
    /// Disorder λ [-].
    pub disorder: f64,
    /// Lattice seed.
    pub seed: u64,
    /// Fracturing number N_f (Eq 46) of a deformable lattice, or `None` for a rigid one. The
    /// grains have E* = [`PHASE_DIAGRAM_MODULUS`] in a rigid box; the prestrain comes from
    /// Eq 46, ε0 = (γ/(λ a E* N_f))² (an error outside (0, 1)) [-].
    pub fracturing_number: Option<f64>,
}

/// The constrained modulus E* of the deformable points [Pa]: stiff enough that the start-up
/// pressure of point injection at Ca* ≈ 10 (≈ 66 MPa) does not crush the grains
/// (`docs/pore-network.md`), so N_f is set through the prestrain.
pub const PHASE_DIAGRAM_MODULUS: f64 = 1e9;

/// The outcome at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseResult {
    /// The point.
    pub point: PhasePoint,
    /// The capillary number Ca = μv/γ used [-].
    pub capillary_number: f64,
    /// Features of the drainage pattern at breakthrough.
    pub features: PatternFeatures,
    /// Trapped fraction of IP with trapping on the same lattice (the CF reference) [-].
    pub ip_trapped_fraction: f64,
    /// The regime.
    pub regime: Regime,
    /// Prestrain ε0 of the deformable lattice (NaN for a rigid point) [-].
    pub prestrain: f64,
    /// Share of the invasions through throats opened by more than λ ([`fracture_share`]; 0 on
    /// a rigid lattice) [-].
    pub fracture_share: f64,
    /// Springs in tension at breakthrough (0 on a rigid lattice).
    pub open_springs: usize,
    /// Wall time of the drainage run [s].
    pub seconds: f64,
}

/// The points of a grid `ca_stars` × `disorders` × `seeds` seeds each; point k has seed
/// `base_seed + k` (its own lattice).
pub fn phase_grid(
    ca_stars: &[f64],
    disorders: &[f64],
    seeds: usize,
    base_seed: u64,
) -> Vec<PhasePoint> {
    let outer = disorders.iter().map(|&disorder| (disorder, None));
    grid(outer, ca_stars, seeds, base_seed)
}

/// The points of a Ca*–N_f grid at disorder `disorder` (Fig 91), `seeds` seeds each; point k
/// has seed `base_seed + k`.
pub fn fracture_grid(
    ca_stars: &[f64],
    fracturing_numbers: &[f64],
    disorder: f64,
    seeds: usize,
    base_seed: u64,
) -> Vec<PhasePoint> {
    let outer = fracturing_numbers.iter().map(|&n_f| (disorder, Some(n_f)));
    grid(outer, ca_stars, seeds, base_seed)
}

/// `outer` (λ, N_f) × `ca_stars` × `seeds`, in that nesting; point k has seed `base_seed + k`.
fn grid(
    outer: impl Iterator<Item = (f64, Option<f64>)>,
    ca_stars: &[f64],
    seeds: usize,
    base_seed: u64,
) -> Vec<PhasePoint> {
    let mut points = Vec::new();
    for (disorder, fracturing_number) in outer {
        for &ca in ca_stars {
            for _ in 0..seeds {
                let seed = base_seed + points.len() as u64;
                points.push(PhasePoint {
                    modified_capillary_number: ca,
                    disorder,
                    seed,
                    fracturing_number,
                });
            }
        }
    }
    points
}

/// Eq 46 inverted: the prestrain ε0 = (γ/(λ a E* N_f))² of a deformable point [-].
fn prestrain(lattice: &SquareLattice, n_f: f64) -> Result<f64, Error> {
    let n_f = require("fracturing_number", n_f, "-", Allowed::POSITIVE)?;
    let root = lattice.surface_tension
        / (lattice.disorder * lattice.pore_size * PHASE_DIAGRAM_MODULUS * n_f);
    Ok(require("prestrain", root * root, "-", Allowed::open(0.0, 1.0))?)
}

/// Eq 48 inverted: the capillary number Ca = Ca* χ(λ)/L of a point on an L×L lattice (the
/// report's L/a = number of pores per side, Fig 89) [-].
fn capillary_number(size: usize, point: PhasePoint) -> Result<f64, Error> {
    let chi = capillary_core::disorder_factor(point.disorder)?;
    Ok(point.modified_capillary_number * chi / size as f64)
}

/// Runs one point on an L×L centre-injected lattice with the report's a = 0.1 µm, γ = 0.07 N/m,
/// μ = 1 mPa·s; Ca = Ca* χ(λ)/L.
pub fn run_phase_point(size: usize, point: PhasePoint) -> Result<PhaseResult, Error> {
    let start = std::time::Instant::now();
    let lattice = SquareLattice::report(size, point.disorder, Injection::Centre);
    let network = lattice.build(point.seed)?;
    let ca = capillary_number(size, point)?;
    let params = DrainageParameters::from_capillary_number(
        ca,
        size,
        lattice.pore_size,
        lattice.surface_tension,
        1e-3,
        0.0,
    )?;
    let controls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1.0 },
        ..DrainageControls::EXPLICIT
    };
    let (run, prestrain, share, open_springs) = match point.fracturing_number {
        None => (drain(&network, params, controls)?, f64::NAN, 0.0, 0),
        Some(n_f) => {
            let prestrain = prestrain(&lattice, n_f)?;
            let mut mechanics = LatticeMechanics::new(
                &lattice,
                &network,
                MechanicsParameters {
                    constrained_modulus: PHASE_DIAGRAM_MODULUS,
                    prestrain,
                    cohesion: DEFAULT_COHESION,
                    confinement: Confinement::RigidBox,
                },
            )?;
            let run = drain_deforming(
                &network,
                params,
                controls,
                DrainageHooks::default(),
                Some(&mut mechanics),
            )?;
            let share = fracture_share(
                &network,
                run.events.iter().map(|e| (e.throat, e.aperture)),
                point.disorder,
            )?;
            (run, prestrain, share, mechanics.open_count())
        }
    };
    let features = pattern_features(&network, &run.gas, size)?;
    let ip = invade(&network, InvasionOptions { trapping: true, stop: StopAt::Breakthrough })?;
    let ip_gas: Vec<bool> = (0..network.pore_count()).map(|p| ip.is_invaded(p)).collect();
    let ip_trapped = pattern_features(&network, &ip_gas, size)?.trapped_fraction;
    Ok(PhaseResult {
        point,
        capillary_number: ca,
        regime: classify_deformable(&features, ip_trapped, share),
        features,
        ip_trapped_fraction: ip_trapped,
        prestrain,
        fracture_share: share,
        open_springs,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Runs shard `shard` of `shards` (points k with k mod shards = shard) in parallel; the results
/// are in point order and do not depend on the thread count.
pub fn run_phase_diagram(
    size: usize,
    points: &[PhasePoint],
    shard: usize,
    shards: usize,
) -> Result<Vec<PhaseResult>, Error> {
    shard_points(points.len(), shard, shards)?
        .into_par_iter()
        .map(|k| run_phase_point(size, points[k]))
        .collect()
}

/// The indices of shard `shard` of `shards` among `count` points: k with k mod shards = shard.
fn shard_points(count: usize, shard: usize, shards: usize) -> Result<Vec<usize>, Error> {
    if shards == 0 || shard >= shards {
        return Err(Error::field("shard", format!("shard {shard} of {shards} does not exist")));
    }
    Ok((shard..count).step_by(shards).collect())
}

/// The header of the phase-diagram CSV ([`PhaseResult::csv_row`]).
pub const PHASE_CSV_HEADER: &str = "point,disorder,modified_capillary_number,capillary_number,seed,fracturing_number,regime,trapped_fraction,ip_trapped_fraction,box_dimension,sandbox_dimension,invaded_fraction,front_roughness,prestrain,fracture_share,open_springs,seconds";

/// The first six columns of point `k`'s row: what identifies the point (Ca carries L; N_f is
/// NaN for a rigid point).
fn row_key(k: usize, point: PhasePoint, capillary_number: f64) -> String {
    format!(
        "{k},{:?},{:?},{:?},{},{:?}",
        point.disorder,
        point.modified_capillary_number,
        capillary_number,
        point.seed,
        point.fracturing_number.unwrap_or(f64::NAN)
    )
}

impl PhaseResult {
    /// The result as one CSV row of [`PHASE_CSV_HEADER`] for point index `k`, floats written
    /// so that they read back to the same bits (no newline).
    pub fn csv_row(&self, k: usize) -> String {
        let mut row = row_key(k, self.point, self.capillary_number);
        let f = &self.features;
        let _ = write!(
            row,
            ",{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{:?}",
            self.regime,
            f.trapped_fraction,
            self.ip_trapped_fraction,
            f.box_dimension.dimension,
            f.sandbox_dimension.as_ref().map_or(f64::NAN, |d| d.dimension),
            f.invaded_fraction,
            f.front_roughness,
            self.prestrain,
            self.fracture_share,
            self.open_springs,
            self.seconds
        );
        row
    }
}

/// Runs shard `shard` of `shards` as [`run_phase_diagram`] does, writing point k's CSV row to
/// `dir/point-k.csv` as soon as it finishes (temporary file and rename, so a killed run leaves
/// only whole rows). With `resume`, a point whose file exists is read back instead of run,
/// after checking that the row is this point's (index, λ, Ca*, Ca — which carries L — and
/// seed) and has the header's column count. `progress(done, total)` is called as each point of
/// the shard is settled — from rayon's worker threads, possibly at once, so `done` may arrive
/// out of order. Returns the shard's CSV (header and rows in point order): a resumed run
/// returns the same bytes as the interrupted one would have, apart from the wall times of the
/// points it ran again (the last column; two runs never agree there).
pub fn run_phase_diagram_in(
    dir: &Path,
    size: usize,
    points: &[PhasePoint],
    (shard, shards): (usize, usize),
    resume: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<String, Error> {
    let mine = shard_points(points.len(), shard, shards)?;
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::File { path: dir.display().to_string(), reason: e.to_string() })?;
    let done = AtomicUsize::new(0);
    let rows: Vec<String> = mine
        .par_iter()
        .map(|&k| {
            let point = points[k];
            let path = dir.join(format!("point-{k}.csv"));
            let key = row_key(k, point, capillary_number(size, point)?);
            let row = if resume && path.exists() {
                let text = std::fs::read_to_string(&path).map_err(|e| Error::File {
                    path: path.display().to_string(),
                    reason: e.to_string(),
                })?;
                let row = text.trim_end().to_string();
                let columns = PHASE_CSV_HEADER.split(',').count();
                if row.contains('\n')
                    || row.split(',').count() != columns
                    || row.strip_prefix(key.as_str()).is_none_or(|rest| !rest.starts_with(','))
                {
                    return Err(Error::File {
                        path: path.display().to_string(),
                        reason: format!(
                            "holds another point's row (expected one line of {columns} columns \
                             starting with `{key},`): it was written by another grid or size, \
                             or damaged; remove it or use another directory"
                        ),
                    });
                }
                row
            } else {
                let row = run_phase_point(size, point)?.csv_row(k);
                write_atomically(&path, format!("{row}\n").as_bytes())?;
                row
            };
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, mine.len());
            Ok(row)
        })
        .collect::<Result<_, Error>>()?;
    let mut csv = format!("{PHASE_CSV_HEADER}\n");
    for row in rows {
        csv.push_str(&row);
        csv.push('\n');
    }
    Ok(csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_points_same_bits_on_one_and_two_threads_and_shards_partition() {
        let points = phase_grid(&[0.1, 10.0], &[0.3], 2, 7);
        let run = |threads: usize, shard: usize, shards: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| run_phase_diagram(13, &points, shard, shards).unwrap())
        };
        let key = |r: &PhaseResult| {
            (
                r.point.seed,
                r.features.trapped_fraction.to_bits(),
                r.features.box_dimension.dimension.to_bits(),
            )
        };
        let one: Vec<_> = run(1, 0, 1).iter().map(key).collect();
        let two: Vec<_> = run(2, 0, 1).iter().map(key).collect();
        assert_eq!(one, two);
        let mut sharded: Vec<_> = run(2, 0, 2).iter().chain(run(2, 1, 2).iter()).map(key).collect();
        sharded.sort_unstable();
        let mut all = one.clone();
        all.sort_unstable();
        assert_eq!(sharded, all);
        assert!(run_phase_diagram(13, &points, 2, 2).is_err());
    }

    #[test]
    fn a_deformable_point_gets_its_prestrain_from_eq46_and_writes_the_fr_columns() {
        // N_f = 0.05 at λ = 0.3, a = 0.1 µm, E* = 1 GPa: ε0 = (0.07/(0.3·1e-7·1e9·0.05))².
        let points = fracture_grid(&[10.0], &[0.05], 0.3, 1, 3);
        let r = run_phase_point(17, points[0]).unwrap();
        let expected = (0.07f64 / (0.3 * 1e-7 * PHASE_DIAGRAM_MODULUS * 0.05)).powi(2);
        assert!((r.prestrain / expected - 1.0).abs() < 1e-12, "{}", r.prestrain);
        assert!(r.open_springs > 0 && r.fracture_share > 0.0);
        let row = r.csv_row(0);
        assert_eq!(row.split(',').count(), PHASE_CSV_HEADER.split(',').count());
        assert!(row.starts_with("0,0.3,10.0,") && row.contains(",0.05,"), "{row}");
        // A rigid point: no prestrain, no FR share.
        let rigid = run_phase_point(17, phase_grid(&[10.0], &[0.3], 1, 3)[0]).unwrap();
        assert!(rigid.prestrain.is_nan() && rigid.fracture_share == 0.0);
        assert_ne!(rigid.regime, Regime::Fracturing);
        // N_f so small that ε0 ≥ 1 is an error naming the prestrain.
        let stiff = fracture_grid(&[10.0], &[1e-4], 0.3, 1, 3);
        let e = run_phase_point(17, stiff[0]).unwrap_err().to_string();
        assert!(e.contains("prestrain"), "{e}");
    }

    /// Drops a row's last column (the wall time, the one column a rerun changes).
    fn without_seconds(csv: &str) -> Vec<String> {
        csv.lines().map(|l| l.rsplit_once(',').map_or(l, |(head, _)| head).to_string()).collect()
    }

    #[test]
    fn a_resumed_sweep_reads_back_the_rows_written_and_runs_only_the_missing_points() {
        let points = phase_grid(&[0.1, 10.0], &[0.3], 2, 7);
        let dir = std::env::temp_dir().join(format!("pore-network-phase-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let quiet = |_: usize, _: usize| {};
        let first = run_phase_diagram_in(&dir, 13, &points, (0, 1), false, &quiet).unwrap();
        assert_eq!(first.lines().next(), Some(PHASE_CSV_HEADER));
        assert_eq!(first.lines().count(), points.len() + 1);
        // A killed run: point 2's row was never written. Point 1's file is marked (its wall
        // time set to 12345) to show that it is read back, not run again.
        std::fs::remove_file(dir.join("point-2.csv")).unwrap();
        let marked = format!(
            "{},12345.0\n",
            std::fs::read_to_string(dir.join("point-1.csv"))
                .unwrap()
                .trim_end()
                .rsplit_once(',')
                .unwrap()
                .0
        );
        std::fs::write(dir.join("point-1.csv"), &marked).unwrap();
        let calls = AtomicUsize::new(0);
        let counted = |done: usize, total: usize| {
            assert!(done <= total && total == points.len());
            calls.fetch_add(1, Ordering::Relaxed);
        };
        let resumed = run_phase_diagram_in(&dir, 13, &points, (0, 1), true, &counted).unwrap();
        assert_eq!(calls.load(Ordering::Relaxed), points.len());
        assert_eq!(without_seconds(&resumed), without_seconds(&first));
        let rows: Vec<&str> = resumed.lines().collect();
        assert_eq!(rows[2], marked.trim_end());
        assert_eq!(rows[1], first.lines().nth(1).unwrap());
        assert!(dir.join("point-2.csv").exists());
        // Rows of another size (Ca = Ca* χ/L differs) are refused, naming the file.
        let other = run_phase_diagram_in(&dir, 15, &points, (0, 1), true, &quiet).unwrap_err();
        let other = other.to_string();
        assert!(other.contains("point-") && other.contains("another point's row"), "{other}");
        assert!(run_phase_diagram_in(&dir, 13, &points, (1, 1), true, &quiet).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
