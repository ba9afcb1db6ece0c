//! Convergence and stability studies of the finite-volume toolkit against analytic solutions:
//! diffusion against Eq 22, linear advection of a smooth (sine) and a step profile.

use crate::{
    Boundaries, Error, Grid, LimitPolicy, Reconstruction, Side, StepControls, TimeIntegrator,
    Transport,
};
use seep_core::consolidation_pressure;
use seep_core::verification::loglog_slope;
use std::time::Instant;

/// Dimensionless start time of the diffusion study: the run starts from Eq 22 at τ₀ (the
/// step initial condition of Eq 20 is not smooth, and V4 asks for the order on smooth data) [-].
pub const DIFFUSION_START: f64 = 0.01;
/// Dimensionless end time of the diffusion study [-].
pub const DIFFUSION_END: f64 = 0.1;

/// One run of a convergence study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyPoint {
    /// Cells [-].
    pub cells: usize,
    /// Step used [s].
    pub dt: f64,
    /// Error norm against the reference [-].
    pub error: f64,
    /// Wall time of the run [s].
    pub seconds: f64,
}

/// The least-squares order d ln(error)/d ln(x) over the points `(x, error)`, x a cell size or
/// time step (NaN with fewer than two positive points).
pub fn observed_order(points: &[(f64, f64)]) -> f64 {
    let points: Vec<[f64; 2]> = points.iter().map(|&(x, e)| [x, e]).collect();
    loglog_slope(&points).unwrap_or(f64::NAN)
}

fn diffusion_problem(cells: usize) -> Result<(Transport, Vec<f64>), Error> {
    let grid = Grid::new(0.0, 1.0, cells)?;
    let sides = Boundaries::Sides { left: Side::Dirichlet(0.0), right: Side::Dirichlet(1.0) };
    let transport = Transport::uniform(grid, 0.0, 1.0, sides)?;
    let initial =
        grid.centres().iter().map(|&x| consolidation_pressure(x, DIFFUSION_START)).collect();
    Ok((transport, initial))
}

fn max_error(
    grid: &Grid,
    u: &[f64],
    exact: impl Fn(f64) -> Result<f64, Error>,
) -> Result<f64, Error> {
    let mut worst = 0.0_f64;
    for (i, value) in u.iter().enumerate() {
        worst = worst.max((value - exact(grid.centre(i))?).abs());
    }
    Ok(worst)
}

/// Diffusion (D = 1 on [0, 1], Eq 19–21 in dimensionless form) from τ₀ to τ₁ on `cells` cells
/// at `fraction` × the stability limit; max-norm error against Eq 22 at the cell centres.
pub fn diffusion_run(
    cells: usize,
    reconstruction: Reconstruction,
    integrator: TimeIntegrator,
    fraction: f64,
) -> Result<StudyPoint, Error> {
    let (transport, mut u) = diffusion_problem(cells)?;
    let controls = StepControls { fraction, ..StepControls::new(reconstruction, integrator) };
    let start = Instant::now();
    let report = transport.advance(&mut u, DIFFUSION_END - DIFFUSION_START, &controls)?;
    let seconds = start.elapsed().as_secs_f64();
    let error = max_error(transport.grid(), &u, |x| Ok(consolidation_pressure(x, DIFFUSION_END)))?;
    Ok(StudyPoint { cells, dt: report.dt, error, seconds })
}

/// Diffusion on a fixed grid with fixed steps `dt`; max-norm error against the same grid run
/// with SSP-RK2 at `dt_reference` (isolates the time error from the space error).
pub fn diffusion_time_error(
    cells: usize,
    integrator: TimeIntegrator,
    dt: f64,
    dt_reference: f64,
) -> Result<StudyPoint, Error> {
    let (transport, initial) = diffusion_problem(cells)?;
    let reconstruction = Reconstruction::FirstOrder;
    let duration = DIFFUSION_END - DIFFUSION_START;
    let mut reference = initial.clone();
    let controls = StepControls {
        dt: Some(dt_reference),
        ..StepControls::new(reconstruction, TimeIntegrator::SspRk2)
    };
    transport.advance(&mut reference, duration, &controls)?;
    let mut u = initial;
    let controls = StepControls {
        dt: Some(dt),
        fraction: 1.0,
        ..StepControls::new(reconstruction, integrator)
    };
    let start = Instant::now();
    transport.advance(&mut u, duration, &controls)?;
    let seconds = start.elapsed().as_secs_f64();
    let error = u.iter().zip(&reference).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(StudyPoint { cells, dt, error, seconds })
}

/// Diffusion on `cells` cells with a fixed step of `multiple` × the stability limit for 200
/// steps; returns max u (bounded runs stay ≤ 1).
pub fn diffusion_fixed_multiple(
    cells: usize,
    reconstruction: Reconstruction,
    integrator: TimeIntegrator,
    multiple: f64,
    policy: LimitPolicy,
) -> Result<f64, Error> {
    let (transport, mut u) = diffusion_problem(cells)?;
    let dt = multiple * transport.stability_limit(reconstruction);
    let controls = StepControls {
        dt: Some(dt),
        fraction: 1.0,
        policy,
        ..StepControls::new(reconstruction, integrator)
    };
    transport.advance(&mut u, 200.0 * dt, &controls)?;
    Ok(u.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// The advected profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// sin(2πx): smooth.
    Sine,
    /// 1 on (0.25, 0.75), 0 elsewhere (cell averages exact).
    Step,
}

fn profile_average(profile: Profile, left: f64, right: f64) -> f64 {
    let width = right - left;
    match profile {
        Profile::Sine => {
            let k = 2.0 * std::f64::consts::PI;
            ((k * left).cos() - (k * right).cos()) / (k * width)
        }
        Profile::Step => ((right.min(0.75) - left.max(0.25)).max(0.0)) / width,
    }
}

/// Result of one advection run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdvectionPoint {
    /// Error and cost.
    pub point: StudyPoint,
    /// min u after the run [-].
    pub min: f64,
    /// max u after the run [-].
    pub max: f64,
}

/// Linear advection (a = 1, periodic [0, 1]) over one period; L1 error of cell averages.
pub fn advection_run(
    profile: Profile,
    cells: usize,
    reconstruction: Reconstruction,
    integrator: TimeIntegrator,
    fraction: f64,
    policy: LimitPolicy,
) -> Result<AdvectionPoint, Error> {
    let grid = Grid::new(0.0, 1.0, cells)?;
    let transport = Transport::uniform(grid, 1.0, 0.0, Boundaries::Periodic)?;
    let average = |i: usize| profile_average(profile, grid.face(i), grid.face(i + 1));
    let mut u: Vec<f64> = (0..cells).map(average).collect();
    let limit = transport.stability_limit(reconstruction);
    let controls = StepControls {
        dt: Some(fraction * limit),
        fraction: 1.0,
        policy,
        ..StepControls::new(reconstruction, integrator)
    };
    let start = Instant::now();
    let report = transport.advance(&mut u, 1.0, &controls)?;
    let seconds = start.elapsed().as_secs_f64();
    let dx = grid.spacing();
    let error: f64 = u.iter().enumerate().map(|(i, v)| (v - average(i)).abs() * dx).sum();
    let min = u.iter().copied().fold(f64::INFINITY, f64::min);
    let max = u.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(AdvectionPoint { point: StudyPoint { cells, dt: report.dt, error, seconds }, min, max })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Limiter;

    const MUSCL: Reconstruction = Reconstruction::Muscl(Limiter::VanLeer);

    #[test]
    fn diffusion_is_second_order_in_space() {
        let points: Vec<(f64, f64)> = [16, 32, 64]
            .iter()
            .map(|&n| {
                let p = diffusion_run(n, MUSCL, TimeIntegrator::SspRk2, 0.45).unwrap();
                (1.0 / n as f64, p.error)
            })
            .collect();
        assert!(observed_order(&points) > 1.9, "{points:?}");
    }

    #[test]
    fn forward_euler_is_first_order_in_time() {
        let n = 20;
        let limit = 0.5 / (n * n) as f64;
        let points: Vec<(f64, f64)> = [0.8, 0.4, 0.2, 0.1]
            .iter()
            .map(|&f| {
                let p =
                    diffusion_time_error(n, TimeIntegrator::ForwardEuler, f * limit, limit / 200.0)
                        .unwrap();
                (f, p.error)
            })
            .collect();
        let order = observed_order(&points);
        assert!((0.9..1.2).contains(&order), "{points:?}");
    }

    #[test]
    fn step_stays_bounded_and_upwind_is_first_order() {
        for reconstruction in [Reconstruction::FirstOrder, MUSCL] {
            let run = advection_run(
                Profile::Step,
                100,
                reconstruction,
                TimeIntegrator::SspRk2,
                0.9,
                LimitPolicy::Enforce,
            )
            .unwrap();
            assert!(run.min > -1e-12 && run.max < 1.0 + 1e-12, "{run:?}");
        }
        let points: Vec<(f64, f64)> = [50, 100, 200]
            .iter()
            .map(|&n| {
                let r = advection_run(
                    Profile::Sine,
                    n,
                    Reconstruction::FirstOrder,
                    TimeIntegrator::ForwardEuler,
                    0.5,
                    LimitPolicy::Enforce,
                )
                .unwrap();
                (1.0 / n as f64, r.point.error)
            })
            .collect();
        assert!(observed_order(&points) > 0.9, "{points:?}");
    }
}
