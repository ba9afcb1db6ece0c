//! The sample-preparation and test procedures of L244–270: gravitational settling to a static
//! state, isotropic consolidation with servo walls, and oedometric (uniaxial-strain) compaction
//! with fixed lateral walls, loading and unloading.

use crate::{Assembly, Error, Side, WallMotion};
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// When a settling bed counts as static.
///
/// The criterion is the peer benchmark's: mean kinetic energy per grain (translational +
/// rotational) below `kinetic_energy_per_grain`, checked every `Controls::check_interval`
/// steps and not before `min_steps`. The mean unbalanced-force ratio (|Σ F| over the mean
/// contact force, averaged over grains) is reported as well.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StaticCriterion {
    /// Threshold on (E_kin + E_rot)/N [J].
    pub kinetic_energy_per_grain: f64,
    /// Steps before the criterion is checked.
    pub min_steps: u64,
    /// Step budget.
    pub max_steps: u64,
}

impl StaticCriterion {
    /// The peer deck's criterion: 1e-7 J per grain, not before 5000 steps.
    pub const PEER: StaticCriterion =
        StaticCriterion { kinetic_energy_per_grain: 1e-7, min_steps: 5000, max_steps: 2_000_000 };
    /// Static under servo walls (isotropic consolidation of r_min = 1 cm grains): 1e-5 J per
    /// grain, ~3e-4 of the elastic energy per grain at 20 kPa. The servo holds the kinetic
    /// energy in a small limit cycle whose level depends on the trajectory's last bits (1.7e-6
    /// to 4.4e-6 J per grain seen), so the 1e-6 J used before could fail for no physical reason.
    pub const CONSOLIDATED: StaticCriterion =
        StaticCriterion { kinetic_energy_per_grain: 1e-5, min_steps: 2000, max_steps: 400_000 };
}

/// The state a procedure ended in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StaticState {
    /// Steps the procedure took.
    pub steps: u64,
    /// Simulated time at the end [s].
    pub time: f64,
    /// (E_kin + E_rot)/N at the end [J].
    pub kinetic_energy_per_grain: f64,
    /// Mean unbalanced-force ratio [-].
    pub unbalanced_force_ratio: f64,
    /// Porosity of the box or bed [-].
    pub porosity: f64,
    /// Mean coordination number 2C/N [-].
    pub coordination_number: f64,
}

fn kinetic_per_grain(a: &Assembly) -> f64 {
    let l = a.ledger();
    (l.kinetic + l.rotational) / a.grains().len() as f64
}

/// Mean over grains of |Σ F| (gravity included) divided by the mean contact normal force.
pub fn unbalanced_force_ratio(a: &Assembly) -> f64 {
    let contacts = a.contacts();
    if contacts.is_empty() {
        return f64::INFINITY;
    }
    let mean_contact =
        contacts.iter().map(|c| c.normal_force.abs()).sum::<f64>() / contacts.len() as f64;
    let g = a.grains();
    let mean_unbalanced = (0..g.len())
        .map(|k| {
            let f = g.force(k);
            (f[0] * f[0] + f[1] * f[1]).sqrt()
        })
        .sum::<f64>()
        / g.len() as f64;
    mean_unbalanced / mean_contact
}

fn static_state(a: &Assembly, steps: u64) -> StaticState {
    StaticState {
        steps,
        time: a.time(),
        kinetic_energy_per_grain: kinetic_per_grain(a),
        unbalanced_force_ratio: unbalanced_force_ratio(a),
        porosity: a.porosity(),
        coordination_number: a.coordination_number(),
    }
}

/// Gravitational settling until the bed is static by `criterion`.
pub fn settle(a: &mut Assembly, criterion: StaticCriterion) -> Result<StaticState, Error> {
    require(
        "kinetic_energy_per_grain",
        criterion.kinetic_energy_per_grain,
        "J",
        Allowed::POSITIVE,
    )?;
    let start = a.step_count();
    let report = a.run_until(criterion.max_steps, |a| {
        a.step_count() - start >= criterion.min_steps
            && kinetic_per_grain(a) < criterion.kinetic_energy_per_grain
    })?;
    let state = static_state(a, report.steps);
    if state.kinetic_energy_per_grain >= criterion.kinetic_energy_per_grain {
        return Err(Error::NotConverged {
            procedure: "settling",
            steps: report.steps,
            detail: format!("kinetic energy per grain {:e} J", state.kinetic_energy_per_grain),
        });
    }
    Ok(state)
}

/// Isotropic consolidation to `target_stress` [Pa]: a top wall is placed on the bed, the top
/// and right walls become servos (left and bottom stay fixed), and the run continues until both
/// servo stresses are within `tolerance` (relative) of the target and the bed is static.
pub fn consolidate_isotropic(
    a: &mut Assembly,
    target_stress: f64,
    tolerance: f64,
    max_speed: f64,
    criterion: StaticCriterion,
) -> Result<StaticState, Error> {
    require("target_stress", target_stress, "Pa", Allowed::POSITIVE)?;
    require("tolerance", tolerance, "-", Allowed::open(0.0, 1.0))?;
    if !a.walls().wall(Side::Top).active {
        let top = a.walls().wall(Side::Bottom).position + a.bed_height();
        a.walls_mut().place(Side::Top, top)?;
    }
    let servo = WallMotion::Servo { target_stress, max_speed };
    a.walls_mut().set_motion(Side::Top, servo)?;
    a.walls_mut().set_motion(Side::Right, servo)?;
    let start = a.step_count();
    let close = |a: &Assembly| {
        [Side::Top, Side::Right]
            .iter()
            .all(|&s| (a.wall_stress(s) / target_stress - 1.0).abs() < tolerance)
    };
    let report = a.run_until(criterion.max_steps, |a| {
        a.step_count() - start >= criterion.min_steps
            && close(a)
            && kinetic_per_grain(a) < criterion.kinetic_energy_per_grain
    })?;
    let state = static_state(a, report.steps);
    if !close(a) || state.kinetic_energy_per_grain >= criterion.kinetic_energy_per_grain {
        return Err(Error::NotConverged {
            procedure: "isotropic consolidation",
            steps: report.steps,
            detail: format!(
                "σ_top = {:.4e} Pa, σ_right = {:.4e} Pa, target {target_stress:e} Pa, \
                 kinetic energy per grain {:e} J",
                a.wall_stress(Side::Top),
                a.wall_stress(Side::Right),
                state.kinetic_energy_per_grain
            ),
        });
    }
    Ok(state)
}

/// One recorded point of an oedometric test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CompactionPoint {
    /// Vertical strain ε_v = (H₀ − H)/H₀, compression positive [-].
    pub strain: f64,
    /// Vertical stress σ_v on the top wall [Pa].
    pub vertical_stress: f64,
    /// Horizontal stress σ_h, mean of the left and right walls [Pa].
    pub horizontal_stress: f64,
    /// K0 = σ_h/σ_v [-].
    pub k0: f64,
    /// Porosity [-].
    pub porosity: f64,
}

/// One leg of a load path: move the top wall at `speed` (positive compresses) [m/s] until the
/// vertical strain reaches `strain` (when loading) or the vertical stress falls to
/// `stress_floor` [Pa] (when unloading).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadLeg {
    /// Top-wall speed, positive into the sample [m/s].
    pub speed: f64,
    /// Strain at which a loading leg ends [-].
    pub strain: f64,
    /// Vertical stress at which an unloading leg ends [Pa].
    pub stress_floor: f64,
}

fn compaction_point(a: &Assembly, h0: f64) -> CompactionPoint {
    let sv = a.wall_stress(Side::Top);
    let sh = 0.5 * (a.wall_stress(Side::Left) + a.wall_stress(Side::Right));
    CompactionPoint {
        strain: (h0 - a.box_height()) / h0,
        vertical_stress: sv,
        horizontal_stress: sh,
        k0: sh / sv,
        porosity: a.porosity(),
    }
}

/// Oedometric compaction: lateral walls fixed, the top wall strain-controlled along `legs`;
/// records a point every `record_every` steps. The box must have a top wall (run
/// [`consolidate_isotropic`] first).
pub fn oedometric_compaction(
    a: &mut Assembly,
    legs: &[LoadLeg],
    record_every: u64,
) -> Result<Vec<CompactionPoint>, Error> {
    if !a.walls().wall(Side::Top).active {
        return Err(Error::InvalidInput("oedometric compaction needs a top wall".into()));
    }
    require("record_every", record_every as f64, "-", Allowed::POSITIVE)?;
    for side in [Side::Left, Side::Right, Side::Bottom] {
        a.walls_mut().set_motion(side, WallMotion::Fixed)?;
    }
    let h0 = a.box_height();
    let mut points = vec![compaction_point(a, h0)];
    for leg in legs {
        require("leg.speed", leg.speed, "m/s", Allowed::FINITE)?;
        a.walls_mut().set_motion(Side::Top, WallMotion::Velocity(leg.speed))?;
        let budget = if leg.speed > 0.0 {
            ((leg.strain * h0 - (h0 - a.box_height())) / (leg.speed * a.controls().dt)).max(0.0)
        } else {
            f64::INFINITY
        };
        let max_steps = if budget.is_finite() { budget.ceil() as u64 } else { 100_000_000 };
        let mut taken = 0;
        while taken < max_steps {
            let chunk = record_every.min(max_steps - taken);
            a.run(chunk)?;
            taken += chunk;
            let p = compaction_point(a, h0);
            points.push(p);
            if leg.speed < 0.0 && p.vertical_stress <= leg.stress_floor {
                break;
            }
        }
    }
    a.walls_mut().set_motion(Side::Top, WallMotion::Fixed)?;
    Ok(points)
}

/// Porosity inside the window [x0, x1] × [y0, y1] [m]: disks wholly inside count π r², disks cut
/// by the window's edges by a 400-point chord quadrature (as the peer's `analyze.py`).
pub fn window_porosity(a: &Assembly, window: [f64; 4]) -> f64 {
    let [x0, x1, y0, y1] = window;
    let g = a.grains();
    let mut solid = 0.0;
    for k in 0..g.len() {
        let ([x, y], r) = (g.position(k), g.radius(k));
        if x - r >= x0 && x + r <= x1 && y - r >= y0 && y + r <= y1 {
            solid += std::f64::consts::PI * r * r;
        } else if x + r > x0 && x - r < x1 && y + r > y0 && y - r < y1 {
            let (lo, hi) = ((x - r).max(x0), (x + r).min(x1));
            let m = 400;
            let h = (hi - lo) / m as f64;
            for s in 0..m {
                let xs = lo + (s as f64 + 0.5) * h;
                let half = (r * r - (xs - x).powi(2)).max(0.0).sqrt();
                let chord = ((y + half).min(y1) - (y - half).max(y0)).max(0.0);
                solid += chord * h;
            }
        }
    }
    1.0 - solid / ((x1 - x0) * (y1 - y0))
}
