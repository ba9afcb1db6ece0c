//! grain-dem's verification cases: analytic contact benchmarks in the style of Chung & Ooi
//! (2011) (DEM-1 impact and restitution, DEM-2 sliding to rolling, DEM-3 weight on a wall),
//! energy conservation (V14), the stability limit (V13), determinism on 1 and 2 threads (V14),
//! settling of 1,000 grains (DEM-4) and oedometric K0 after isotropic consolidation (DEM-5).

use crate::{
    Assembly, BoxWalls, CompactionPoint, ContactModel, Controls, Error, Grains, LoadLeg, Placement,
    SAFETY_FACTOR, Side, StabilityLimit, StaticCriterion, StepCheck, consolidate_isotropic,
    oedometric_compaction, settle, window_porosity,
};
use rand_pcg::Pcg64;
use rand_pcg::rand_core::{Rng, SeedableRng};
use seep_core::verification::{
    Case, Chart, ChartKind, Mode, Outcome, Series, loglog_slope, median_seconds,
};
use std::f64::consts::PI;
use std::time::Instant;

use crate::settling_problem::{
    DENSITY, MAX_RADIUS as R_MAX, MIN_RADIUS as R_MIN, STIFFNESS, SettlingProblem,
};

/// δt / δt_crit of the long energy-conservation run: the step at which the 1e-4 over
/// 10⁵ steps holds (about the 0.1 × bound of the first version); 0.5 misses it [-].
const ENERGY_FRACTION: f64 = 0.0625;

/// The cases grain-dem contributes to `cargo xtask verify`.
pub fn verification_cases() -> Vec<Case> {
    vec![
        Case { name: "grain-dem/two-disk-impact", spec_id: "DEM-1", in_quick: true, run: impact },
        Case {
            name: "grain-dem/sliding-to-rolling",
            spec_id: "DEM-2",
            in_quick: true,
            run: sliding_to_rolling,
        },
        Case {
            name: "grain-dem/oblique-impact-sliding",
            spec_id: "DEM-1",
            in_quick: true,
            run: oblique_impact,
        },
        Case { name: "grain-dem/weight-on-wall", spec_id: "DEM-3", in_quick: true, run: weight },
        Case {
            name: "grain-dem/local-damping-decay",
            spec_id: "DEM-6",
            in_quick: true,
            run: local_damping,
        },
        Case {
            name: "grain-dem/energy-conservation",
            spec_id: "V14",
            in_quick: true,
            run: energy_conservation,
        },
        Case {
            name: "grain-dem/energy-ledger-closure",
            spec_id: "V14",
            in_quick: true,
            run: ledger_closure,
        },
        Case {
            name: "grain-dem/energy-error-vs-step",
            spec_id: "V14",
            in_quick: false,
            run: energy_error_vs_step,
        },
        Case { name: "grain-dem/stability-limit", spec_id: "V13", in_quick: true, run: stability },
        Case {
            name: "grain-dem/thread-determinism",
            spec_id: "V14",
            in_quick: true,
            run: determinism,
        },
        Case { name: "grain-dem/settling-1000", spec_id: "DEM-4", in_quick: true, run: settling },
        Case { name: "grain-dem/oedometric-k0", spec_id: "DEM-5", in_quick: true, run: k0 },
        Case {
            name: "grain-dem/uniaxial-transient-flow",
            spec_id: "V1",
            in_quick: false,
            run: crate::verify_fluid_cases::uniaxial_transient_flow,
        },
        Case {
            name: "grain-dem/uniaxial-flow-lattice",
            spec_id: "V1",
            in_quick: true,
            run: crate::verify_fluid_cases::uniaxial_flow_lattice,
        },
        Case {
            name: "grain-dem/permeability-vs-grain-size",
            spec_id: "V2",
            in_quick: true,
            run: crate::verify_fluid_cases::permeability_vs_grain_size,
        },
        Case {
            name: "grain-dem/fluid-stability-limit",
            spec_id: "V13",
            in_quick: true,
            run: crate::verify_fluid_cases::fluid_stability,
        },
        Case {
            name: "grain-dem/biot-undrained-compaction",
            spec_id: "V3",
            in_quick: true,
            run: crate::verify_fluid_cases::biot_undrained_compaction,
        },
        Case {
            name: "grain-dem/fluid-mass-balance",
            spec_id: "V14",
            in_quick: true,
            run: crate::verify_fluid_cases::fluid_mass_balance,
        },
    ]
}

fn text(e: Error) -> String {
    e.to_string()
}

/// Result of one head-on impact.
pub(crate) struct Impact {
    /// Contact duration from interpolated zero crossings of the overlap [s].
    pub duration: f64,
    /// Rebound / approach relative speed [-].
    pub restitution: f64,
    /// Analytic duration π/ω_d [s].
    pub duration_exact: f64,
    /// Analytic restitution exp(−γ t_c/2) [-].
    pub restitution_exact: f64,
}

/// Two equal disks meet head-on at ±`speed`; `gamma` the normal dashpot rate; the step is
/// `fraction` × the pair's analytic contact time π√(m_eff/k_n).
pub(crate) fn two_disk_impact(fraction: f64, gamma: f64, speed: f64) -> Result<Impact, Error> {
    let r = R_MIN;
    let gap = 0.2 * r;
    let grains = Grains::new(DENSITY, &[[-r - gap, 0.0], [r + gap, 0.0]], &[r, r])?;
    let m = grains.mass(0);
    let m_eff = 0.5 * m;
    let omega0 = (STIFFNESS / m_eff).sqrt();
    let omega_d = (omega0 * omega0 - 0.25 * gamma * gamma).sqrt();
    let duration_exact = PI / omega_d;
    let model = ContactModel::new(STIFFNESS, STIFFNESS, 0.5)?.with_damping(gamma, 0.0)?;
    let walls = BoxWalls::closed(-1.0, 1.0, -1.0, 1.0)?;
    let mut controls = Controls::new(fraction * duration_exact)?;
    controls.step_check = StepCheck::Unchecked;
    let mut a = Assembly::new(grains, walls, model, 0.0, controls)?;
    let (i, j) = if a.grains().id(0) == 0 { (0, 1) } else { (1, 0) };
    a.grains_mut().set_motion(i, [speed, 0.0], 0.0)?;
    a.grains_mut().set_motion(j, [-speed, 0.0], 0.0)?;
    let overlap = |a: &Assembly| 2.0 * r - (a.grains().position(j)[0] - a.grains().position(i)[0]);
    let (mut start, mut end) = (None, None);
    let mut previous = (a.time(), overlap(&a));
    let budget = (10.0 * (duration_exact + 2.0 * gap / speed) / a.controls().dt) as u64 + 10;
    for _ in 0..budget {
        a.run(1)?;
        let now = (a.time(), overlap(&a));
        let crossing = previous.0 + (now.0 - previous.0) * previous.1 / (previous.1 - now.1);
        if start.is_none() && previous.1 <= 0.0 && now.1 > 0.0 {
            start = Some(crossing);
        } else if start.is_some() && previous.1 > 0.0 && now.1 <= 0.0 {
            end = Some(crossing);
            a.run(1)?;
            break;
        }
        previous = now;
    }
    let (start, end) = start.zip(end).ok_or_else(|| Error::NotConverged {
        procedure: "two-disk impact",
        steps: budget,
        detail: "no rebound".into(),
    })?;
    let rebound = a.grains().velocity(j)[0] - a.grains().velocity(i)[0];
    Ok(Impact {
        duration: end - start,
        restitution: rebound / (2.0 * speed),
        duration_exact,
        restitution_exact: (-0.5 * gamma * duration_exact).exp(),
    })
}

fn impact(mode: Mode) -> Result<Outcome, String> {
    let fractions: &[f64] = if mode == Mode::Quick {
        &[0.2, 0.1, 0.05, 0.02, 0.01]
    } else {
        &[0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002]
    };
    let gamma = 2000.0;
    let (mut elastic, mut damped, mut timing) = (vec![], vec![], vec![]);
    let mut worst_at_1pc: f64 = 0.0;
    for &f in fractions {
        let e = two_disk_impact(f, 0.0, 0.5).map_err(text)?;
        let d = two_disk_impact(f, gamma, 0.5).map_err(text)?;
        let seconds = median_seconds(3, || {
            let _ = two_disk_impact(f, gamma, 0.5);
        });
        let err_e = (e.duration / e.duration_exact - 1.0).abs().max((e.restitution - 1.0).abs());
        let err_d = (d.duration / d.duration_exact - 1.0)
            .abs()
            .max((d.restitution / d.restitution_exact - 1.0).abs());
        elastic.push([f, err_e]);
        damped.push([f, err_d]);
        timing.push([seconds, err_d]);
        if (f - 0.01).abs() < 1e-12 {
            worst_at_1pc = err_e.max(err_d);
        }
    }
    let slope_e = loglog_slope(&elastic).unwrap_or(f64::NAN);
    let slope_d = loglog_slope(&damped).unwrap_or(f64::NAN);
    let d = two_disk_impact(0.01, gamma, 0.5).map_err(text)?;
    Ok(Outcome::new(
        "worst relative error of contact duration and restitution at δt = t_c/100 [-]",
        0.0,
        worst_at_1pc,
        worst_at_1pc,
        gamma * 0.01 * two_disk_impact(0.01, gamma, 0.5).map_err(text)?.duration_exact,
    )
    .with_detail(format!(
        "Head-on impact of two disks r = 1 cm, ρ = 2650 kg/m³, k_n = 1e7 N/m at ±0.5 m/s. \
         Undamped: t_c = π√(m*/k_n), e = 1. Damped (γ_n = {gamma} 1/s): t_c = π/ω_d = {:.6e} s, \
         e = exp(−γ t_c/2) = {:.6}; measured t_c = {:.6e} s, e = {:.6}. Error order in δt: \
         {slope_e:.2} undamped, {slope_d:.2} damped (velocity Verlet with the dashpot at the \
         half-step velocity is first order in e: the dashpot lags by δt/2, a leading relative \
         error ≈ γ_n δt/2). Tolerance γ_n δt at δt = t_c/100 (twice that leading term; 1.3 %).",
        d.duration_exact, d.restitution_exact, d.duration, d.restitution
    ))
    .with_chart(Chart {
        id: "error-vs-dt".into(),
        title: "Two-disk impact: error against δt".into(),
        x_label: "δt / t_c [-]".into(),
        y_label: "relative error [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("undamped", elastic), Series::new("damped γ_n = 2000/s", damped)],
    })
    .with_chart(Chart {
        id: "speed-accuracy".into(),
        title: "Two-disk damped impact: error against wall time".into(),
        x_label: "wall time [s]".into(),
        y_label: "relative error [-]".into(),
        kind: ChartKind::SpeedAccuracy,
        series: vec![Series::new("velocity Verlet", timing)],
    }))
}

/// A disk launched along the floor at `v0` without spin; returns (time at which it rolls,
/// speed then, analytic time v0/(3μg), analytic speed 2v0/3).
pub(crate) fn slide_then_roll(v0: f64, friction: f64) -> Result<[f64; 4], Error> {
    let r = R_MIN;
    let grains = Grains::new(DENSITY, &[[0.0, r]], &[r])?;
    let model = ContactModel::new(STIFFNESS, STIFFNESS, friction)?.with_damping(2000.0, 1000.0)?;
    let walls = BoxWalls::open_top(-10.0, 10.0, 0.0)?;
    let dt = 0.1 * SettlingProblem::tau();
    let mut a = Assembly::new(grains, walls, model, 9.81, Controls::new(dt)?)?;
    // Let the disk come to rest on the floor, then launch it.
    a.run(2000)?;
    a.grains_mut().set_motion(0, [v0, 0.0], 0.0)?;
    let t0 = a.time();
    let t_exact = v0 / (3.0 * friction * 9.81);
    let mut rolled = None;
    while a.time() - t0 < 2.0 * t_exact {
        a.run(1)?;
        let slip = a.grains().velocity(0)[0] - a.grains().spin(0) * -r;
        if rolled.is_none() && slip.abs() < 1e-3 * v0 {
            rolled = Some(a.time() - t0);
        }
    }
    let t_roll = rolled.ok_or_else(|| Error::NotConverged {
        procedure: "sliding disk",
        steps: a.step_count(),
        detail: "never rolled".into(),
    })?;
    Ok([t_roll, a.grains().velocity(0)[0], t_exact, 2.0 * v0 / 3.0])
}

fn sliding_to_rolling(_: Mode) -> Result<Outcome, String> {
    let mut points = vec![];
    let mut worst: f64 = 0.0;
    let mut rows = vec![];
    for mu in [0.1, 0.3, 0.5] {
        let [t, v, t_exact, v_exact] = slide_then_roll(1.0, mu).map_err(text)?;
        let err = (t / t_exact - 1.0).abs().max((v / v_exact - 1.0).abs());
        worst = worst.max(err);
        points.push([mu, t / t_exact]);
        rows.push(format!("μ = {mu}: t_roll = {t:.5} s (analytic {t_exact:.5}), v = {v:.5} m/s"));
    }
    Ok(Outcome::new(
        "worst relative error of rolling time v0/(3μg) and speed 2v0/3 [-]",
        0.0,
        worst,
        worst,
        1e-2,
    )
    .with_detail(format!(
        "A disk (r = 1 cm) launched at 1 m/s without spin on a floor with Coulomb friction \
         slides, decelerating at μg while friction spins it up, and rolls from t = v0/(3μg) at \
         v = 2v0/3 (Chung & Ooi 2011 style). Rolling is detected when |v + ωr| < 1e-3 v0. The \
         1 % tolerance covers the shear spring's elastic transient (its period √(m/k_s)·2π/√3 \
         is 0.2 % of t_roll at μ = 0.5). {}",
        rows.join("; ")
    ))
    .with_chart(Chart {
        id: "rolling-time".into(),
        title: "Sliding to rolling: measured / analytic rolling time".into(),
        x_label: "friction μ [-]".into(),
        y_label: "t_roll / (v0/(3μg)) [-]".into(),
        kind: ChartKind::Lines,
        series: vec![Series::new("grain-dem", points)],
    }))
}

/// A disk hits the floor at normal speed `vn` and tangential speed `vt` without spin, no gravity,
/// no damping; returns (tangential velocity after, spin × r after).
pub(crate) fn oblique_bounce(vn: f64, vt: f64, friction: f64) -> Result<[f64; 2], Error> {
    let r = R_MIN;
    let grains = Grains::new(DENSITY, &[[0.0, 1.01 * r]], &[r])?;
    let model = ContactModel::new(STIFFNESS, STIFFNESS, friction)?;
    let walls = BoxWalls::open_top(-10.0, 10.0, 0.0)?;
    let mut a =
        Assembly::new(grains, walls, model, 0.0, Controls::new(0.01 * SettlingProblem::tau())?)?;
    a.grains_mut().set_motion(0, [vt, -vn], 0.0)?;
    let mut touched = false;
    for _ in 0..1_000_000 {
        a.run(1)?;
        let in_contact = a.walls().contact_count(Side::Bottom) > 0;
        touched |= in_contact;
        if touched && !in_contact {
            return Ok([a.grains().velocity(0)[0], a.grains().spin(0) * r]);
        }
    }
    Err(Error::NotConverged {
        procedure: "oblique impact",
        steps: 1_000_000,
        detail: "no rebound".into(),
    })
}

fn oblique_impact(_: Mode) -> Result<Outcome, String> {
    let (vn, mu) = (0.2, 0.3);
    let mut worst: f64 = 0.0;
    let (mut measured, mut exact) = (vec![], vec![]);
    for ratio in [2.0, 3.0, 5.0, 8.0] {
        let vt = ratio * vn;
        let [vt_after, roll] = oblique_bounce(vn, vt, mu).map_err(text)?;
        // Gross sliding through the whole contact (elastic, e = 1): the tangential impulse is
        // μ times the normal impulse 2 m v_n; the spin gains twice that per unit mass (m r²/I = 2).
        let vt_exact = vt - 2.0 * mu * vn;
        let roll_exact = -2.0 * 2.0 * mu * vn;
        let err = ((vt_after - vt_exact).abs() + (roll - roll_exact).abs()) / vt;
        worst = worst.max(err);
        measured.push([ratio, vt_after / vt]);
        exact.push([ratio, vt_exact / vt]);
    }
    Ok(Outcome::new(
        "worst |Δv_t| + |Δ(ωr)| against the sliding-impact impulse, relative to v_t [-]",
        0.0,
        worst,
        worst,
        1e-5,
    )
    .with_detail(format!(
        "A disk (r = 1 cm) hits a frictional floor (μ = {mu}, k_s = k_n, no damping, δt = \
         0.01 τ) at v_n = {vn} m/s and v_t/v_n = 2, 3, 5, 8, all above the gross-sliding threshold \
         v_t/v_n > 3μ(1 + e) = 1.8 (e = 1), so F^s = μF^n through the whole contact and the \
         rebound is v_t' = v_t − μ(1 + e)v_n, ω'r = −2μ(1 + e)v_n (Chung & Ooi 2011, test 4 style). \
         Tolerance 1e-5: the shear spring's elastic start-up before it reaches the slip limit (measured ≈ 1e-6)."
    ))
    .with_chart(Chart {
        id: "tangential-rebound".into(),
        title: "Oblique impact: tangential rebound against incidence".into(),
        x_label: "v_t / v_n at impact [-]".into(),
        y_label: "v_t' / v_t [-]".into(),
        kind: ChartKind::Lines,
        series: vec![Series::new("grain-dem", measured), Series::new("sliding impulse", exact)],
    }))
}

fn weight(_: Mode) -> Result<Outcome, String> {
    let grains = Grains::new(DENSITY, &[[0.0, 1.05 * R_MIN]], &[R_MIN]).map_err(text)?;
    let walls = BoxWalls::open_top(-1.0, 1.0, 0.0).map_err(text)?;
    let mut a = Assembly::new(
        grains,
        walls,
        SettlingProblem::model().map_err(text)?,
        9.81,
        Controls::new(0.1 * SettlingProblem::tau()).map_err(text)?,
    )
    .map_err(text)?;
    a.run(20_000).map_err(text)?;
    let w = a.grains().mass(0) * 9.81;
    let f = a.walls().normal_force(Side::Bottom);
    let err = (f / w - 1.0).abs();
    Ok(Outcome::new("bottom-wall force / weight − 1 [-]", w, f, err, 1e-9).with_detail(format!(
        "A disk dropped from 0.5 mm comes to rest on the floor; the wall force {f:.9} N against \
         m g = {w:.9} N after 20,000 steps (dashpots γ_n = 2000/s). The tolerance 1e-9 is the \
         residual of the damped rebound after 0.87 s."
    )))
}

/// A disk resting on the floor under gravity, pushed `A₀ = δ_eq/2` below its equilibrium
/// overlap and released, with local damping `alpha` and `steps_per_period` steps per period
/// 2π√(m/k_n): the ratios A₁/A₀ and A₂/A₀ of the next two excursions from equilibrium.
pub(crate) fn local_damping_decay(alpha: f64, steps_per_period: f64) -> Result<[f64; 2], Error> {
    let model = ContactModel::new(STIFFNESS, STIFFNESS, 0.5)?.with_local_damping(alpha)?;
    let probe = Grains::new(DENSITY, &[[0.0, R_MIN]], &[R_MIN])?;
    let m = probe.mass(0);
    let equilibrium = m * 9.81 / STIFFNESS;
    let start = 0.5 * equilibrium;
    let grains = Grains::new(DENSITY, &[[0.0, R_MIN - equilibrium - start]], &[R_MIN])?;
    let walls = BoxWalls::open_top(-1.0, 1.0, 0.0)?;
    let period = 2.0 * PI * (m / STIFFNESS).sqrt();
    let mut a =
        Assembly::new(grains, walls, model, 9.81, Controls::new(period / steps_per_period)?)?;
    let excursion = |a: &Assembly| a.grains().position(0)[1] - (R_MIN - equilibrium);
    // An extreme lies where v_y changes sign: the larger |y − y_eq| of the two steps around it.
    let (mut extremes, mut last_x, mut last_v) = (vec![], start, 0.0_f64);
    while extremes.len() < 2 {
        a.run(1)?;
        let (v, x) = (a.grains().velocity(0)[1], excursion(&a).abs());
        if last_v != 0.0 && v.signum() != last_v.signum() {
            extremes.push(x.max(last_x));
        }
        (last_x, last_v) = (x, v);
        if a.step_count() as f64 > 10.0 * steps_per_period {
            return Err(Error::InvalidInput("the disk did not oscillate".into()));
        }
    }
    Ok([extremes[0] / start, extremes[1] / start])
}

fn local_damping(mode: Mode) -> Result<Outcome, String> {
    let alpha: f64 = 0.3;
    let exact = ((1.0 - alpha) / (1.0 + alpha)).sqrt();
    let resolutions: &[f64] =
        if mode == Mode::Quick { &[250.0, 500.0, 1000.0] } else { &[250.0, 500.0, 1000.0, 4000.0] };
    let mut errors = vec![];
    let mut last = [0.0; 2];
    for &n in resolutions {
        last = local_damping_decay(alpha, n).map_err(text)?;
        let err = (last[0] / exact - 1.0).abs().max((last[1] / (exact * exact) - 1.0).abs());
        errors.push([1.0 / n, err]);
    }
    let slope = loglog_slope(&errors).unwrap_or(f64::NAN);
    let finest = errors.last().map_or(f64::NAN, |e| e[1]);
    let n = resolutions[resolutions.len() - 1];
    Ok(Outcome::new(
        format!("A₁/A₀ and A₂/A₀ against √((1−α)/(1+α)) and its square, α = {alpha} [-]"),
        exact,
        last[0],
        finest,
        1e-4,
    )
    .with_detail(format!(
        "A disk on the floor under gravity (k_n = 1e7 N/m, no dashpots), pushed half its \
         equilibrium overlap m g/k_n further in and released, with PFC local damping α = {alpha}. \
         While it accelerates towards equilibrium it feels (1 − α) of its unbalanced force, \
         while it decelerates (1 + α), so energy conservation in each quarter period gives \
         A₁/A₀ = √((1−α)/(1+α)) = {exact:.6} per half period. Measured at {n} steps per period: \
         A₁/A₀ = {:.6}, A₂/A₀ = {:.6} (exact {:.6}); worst relative error {finest:.2e}; \
         errors at {:?} steps per period: {}, order {slope:.2} in δt. The damping force \
         switches sign only where v = 0 or F = 0, where it is small or the motion slow, so the \
         scheme keeps its second order. Tolerance 1e-4: the second-order error \
         (ω δt)² = {:.1e} at 1,000 steps per period, with a margin.",
        last[0],
        last[1],
        exact * exact,
        resolutions,
        errors.iter().map(|e| format!("{:.2e}", e[1])).collect::<Vec<_>>().join(", "),
        (2.0 * PI / 1000.0_f64).powi(2),
    ))
    .with_chart(Chart {
        id: "local-damping-order".into(),
        title: "Local damping: decay-ratio error against the step".into(),
        x_label: "δt / period [-]".into(),
        y_label: "relative error [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("velocity Verlet + local damping", errors)],
    }))
}

/// |imbalance| / throughput of the energy ledger after settling 300 benchmark grains (dashpots
/// and friction) to static at δt = `dt_over_tau` τ, and the losses (damping, friction) [-, J, J].
pub(crate) fn settling_ledger(dt_over_tau: f64, friction: f64) -> Result<[f64; 3], Error> {
    let mut a = SettlingProblem { count: 300, seed: 5 }.assembly(dt_over_tau)?;
    a.set_model(ContactModel::new(STIFFNESS, STIFFNESS, friction)?.with_damping(2000.0, 1000.0)?);
    settle(&mut a, StaticCriterion::PEER)?;
    let l = a.ledger();
    Ok([l.imbalance().abs() / l.throughput(), l.damping_loss, l.friction_loss])
}

fn ledger_closure(mode: Mode) -> Result<Outcome, String> {
    let steps: &[f64] =
        if mode == Mode::Quick { &[0.15, 0.075] } else { &[0.15, 0.075, 0.0375, 0.01875] };
    let (mut with_friction, mut frictionless) = (vec![], vec![]);
    let mut losses = [0.0; 2];
    for &s in steps {
        let l = settling_ledger(s, 0.5).map_err(text)?;
        if s == 0.15 {
            losses = [l[1], l[2]];
        }
        with_friction.push([s, l[0]]);
        frictionless.push([s, settling_ledger(s, 0.0).map_err(text)?[0]]);
    }
    let at = |v: &[[f64; 2]]| v.iter().find(|p| p[0] == 0.15).map_or(f64::NAN, |p| p[1]);
    let (measured, dry) = (at(&with_friction), at(&frictionless));
    let order = loglog_slope(&with_friction).unwrap_or(f64::NAN);
    let order_dry = loglog_slope(&frictionless).unwrap_or(f64::NAN);
    Ok(Outcome::new(
        "|stored − initial − wall work + dissipated| / throughput after settling, δt = 0.15 τ [-]",
        0.0,
        measured,
        measured,
        1e-2,
    )
    .with_detail(format!(
        "300 benchmark grains (dashpots γ_n = 2000/s, γ_t = 1000/s, μ̄ = 0.5) settled from their \
         packing to static; the ledger's imbalance against the energy that flowed through it. \
         At 0.15 τ: {measured:.2e} with friction (damping {:.1} J, friction {:.1} J dissipated), \
         {dry:.2e} without (μ̄ = 0). The dashpots' and local damping's losses are taken from the \
         kicks (exact for the kinetic energy, −½δt·F_d·(v_before + v_after) per half kick), so \
         without friction what remains is velocity Verlet's own energy error (order {order_dry:.2} \
         in δt). Sliding work is counted with the tangential velocity averaged over the half \
         steps before and after the force (the second half at the next evaluation); with \
         friction the fitted order is {order:.2}, the imbalance of each settling at δt/τ = {}. \
         Before these two changes the same settling left 2.3 % (all dissipation counted at the \
         half-step velocity, first order). Tolerance 1 %: the instability check stops runs at \
         10 %, and a stable run at the peer's step must close well inside it.",
        losses[0],
        losses[1],
        with_friction
            .iter()
            .map(|p| format!("{}: {:.2e}", p[0], p[1]))
            .collect::<Vec<_>>()
            .join(", "),
    ))
    .with_chart(Chart {
        id: "ledger-vs-dt".into(),
        title: "Energy-ledger imbalance after settling against δt".into(),
        x_label: "δt / τ [-]".into(),
        y_label: "|imbalance| / throughput [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![
            Series::new("dashpots + friction", with_friction),
            Series::new("dashpots, μ̄ = 0", frictionless),
        ],
    }))
}

/// Energy errors of a conservative run.
#[derive(Debug, Clone)]
pub(crate) struct EnergyDrift {
    /// Largest |E − E₀| / E₀ over the run (E with the floor as datum of the potential) [-].
    pub max_over_total: f64,
    /// Largest |E − E₀| / E_kin,0 [-].
    pub max_over_kinetic: f64,
    /// |mean E over the last 10 % − mean over the first 10 %| / E₀: the secular drift [-].
    pub drift_over_total: f64,
    /// (steps, largest |E − E₀| / E₀ so far) at 200 samples through the run.
    pub running_max: Vec<[f64; 2]>,
}

/// The energy-conservation model: k_n = k_s, no damping, no friction.
fn conservative_model() -> Result<ContactModel, Error> {
    ContactModel::new(STIFFNESS, STIFFNESS, 0.0)
}

/// A closed box of `n` grains with random velocities, gravity, no damping and no friction, run
/// for `time` [s] at step `dt` [s].
pub(crate) fn energy_drift(n: usize, dt: f64, time: f64, seed: u64) -> Result<EnergyDrift, Error> {
    let width = (n as f64 * PI * R_MAX * R_MAX / 0.5).sqrt();
    let (pos, rad) = Placement {
        count: n,
        min_radius: R_MIN,
        max_radius: R_MAX,
        region: [0.0, width, 0.0, width],
        seed,
    }
    .place()?;
    let grains = Grains::new(DENSITY, &pos, &rad)?;
    let walls = BoxWalls::closed(0.0, width, 0.0, width)?;
    let mut a = Assembly::new(grains, walls, conservative_model()?, 9.81, Controls::new(dt)?)?;
    let mut rng = Pcg64::seed_from_u64(seed + 1);
    for k in 0..n {
        let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        let v = [2.0 * u(), 2.0 * u()];
        a.grains_mut().set_motion(k, v, 0.0)?;
    }
    a.run(0)?;
    let e0 = a.ledger().mechanical();
    let k0 = a.ledger().kinetic;
    let steps = (time / dt).round() as u64;
    let sample = (steps / 200).max(1);
    let mut energies = vec![e0];
    let mut running_max = vec![];
    let (mut done, mut worst_so_far) = (0, 0.0_f64);
    while done < steps {
        let chunk = sample.min(steps - done);
        a.run(chunk)?;
        done += chunk;
        let e = a.ledger().mechanical();
        energies.push(e);
        worst_so_far = worst_so_far.max((e - e0).abs() / e0);
        running_max.push([done as f64, worst_so_far]);
    }
    let worst = energies.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
    let tenth = (energies.len() / 10).max(1);
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let drift = (mean(&energies[energies.len() - tenth..]) - mean(&energies[..tenth])).abs();
    Ok(EnergyDrift {
        max_over_total: worst / e0,
        max_over_kinetic: worst / k0,
        drift_over_total: drift / e0,
        running_max,
    })
}

/// Mean over `seeds` placements of the largest |E − E₀| / E₀ over `time` at step `dt`, and the
/// mean running maximum at the fractions 1/50, 1/5 and 1 of the run.
fn ensemble_drift(n: usize, dt: f64, time: f64, seeds: u64) -> Result<(f64, [f64; 3]), Error> {
    let (mut total, mut growth) = (0.0, [0.0; 3]);
    for seed in 3..3 + seeds {
        let e = energy_drift(n, dt, time, seed)?;
        total += e.max_over_total;
        let last = e.running_max.len();
        for (g, at) in growth.iter_mut().zip([last / 50, last / 5, last]) {
            *g += e.running_max[at.max(1) - 1][1];
        }
    }
    let seeds = seeds as f64;
    Ok((total / seeds, growth.map(|g| g / seeds)))
}

/// δt_crit of the conservative model on the settled bed (the densest network of these grains).
fn conservative_limit() -> Result<StabilityLimit, String> {
    settled_bed_limit(300, conservative_model().map_err(text)?).map_err(text)
}

fn energy_conservation(mode: Mode) -> Result<Outcome, String> {
    let (n, steps) = if mode == Mode::Quick { (150, 20_000) } else { (400, 100_000) };
    let fraction = ENERGY_FRACTION;
    let limit = conservative_limit()?;
    let critical = limit.critical;
    let dt = fraction * critical;
    let start = Instant::now();
    let long = energy_drift(n, dt, steps as f64 * dt, 3).map_err(text)?;
    let seconds = start.elapsed().as_secs_f64();
    let short = 2_000.0 * 0.5 * critical;
    let mut order = vec![];
    for f in [0.5, 0.25, 0.125] {
        order.push([f, energy_drift(n, f * critical, short, 3).map_err(text)?.max_over_kinetic]);
    }
    let slope = loglog_slope(&order).unwrap_or(f64::NAN);
    Ok(Outcome::new(
        format!("max |E − E₀| / E₀ over {steps} steps at {fraction} δt_crit [-]"),
        0.0,
        long.max_over_total,
        long.max_over_total,
        1e-4,
    )
    .with_detail(format!(
        "{n} grains (r ∈ [1, 5/3] cm) with random velocities ±1 m/s bouncing in a closed box \
         under gravity, k_n = k_s = 1e7 N/m, no damping, no friction. δt_crit = {critical:.4e} s \
         = {:.4} τ is the network limit of a settled 300-grain bed of these grains with this \
         model (the densest network they form); δt = {fraction} δt_crit = {:.4} τ; {steps} \
         steps in {seconds:.2} s. E = kinetic + rotational + elastic + m g y (floor as datum). \
         Largest deviation {:.2e} of E₀ ({:.2e} of the initial kinetic energy); secular drift \
         (last 10 % against first 10 % of the run) {:.2e} of E₀. Error order in δt over \
         {short:.3} s: {slope:.2}; at 0.5 δt_crit the largest deviation is {:.2e} of E_kin,0 \
         over that time, and the issue's 1e-4 over 10⁵ steps is missed there (see \
         grain-dem/energy-error-vs-step). Tolerance 1e-4 from the issue.",
        critical / SettlingProblem::tau(),
        dt / SettlingProblem::tau(),
        long.max_over_total,
        long.max_over_kinetic,
        long.drift_over_total,
        order[0][1]
    ))
    .with_chart(Chart {
        id: "energy-order".into(),
        title: "Energy error against time step (no damping, no friction)".into(),
        x_label: "δt / δt_crit [-]".into(),
        y_label: "max |E − E₀| / E_kin,0 [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("velocity Verlet", order)],
    }))
}

/// The energy error of velocity Verlet against the step, over 10⁵ steps and over a fixed time.
fn energy_error_vs_step(mode: Mode) -> Result<Outcome, String> {
    let (n, steps, seeds) = if mode == Mode::Quick { (150, 20_000, 2) } else { (400, 100_000, 4) };
    let limit = conservative_limit()?;
    let critical = limit.critical;
    let fractions = [0.5, 0.25, 0.125, 0.0625];
    // Over the 10⁵ steps (seed 3): the largest deviation at each step size.
    let mut per_steps = vec![];
    for f in fractions {
        let dt = f * critical;
        per_steps
            .push([f, energy_drift(n, dt, steps as f64 * dt, 3).map_err(text)?.max_over_total]);
    }
    let meets = per_steps.iter().filter(|p| p[1] < 1e-4).map(|p| p[0]).fold(0.0, f64::max);
    // Over a fixed simulated time (2,000 steps at 0.5 δt_crit), mean of `seeds` placements:
    // error against δt (order) and against wall time (speed–accuracy).
    let time = 2_000.0 * 0.5 * critical;
    let (mut order, mut cost) = (vec![], vec![]);
    for f in fractions {
        let start = Instant::now();
        let (error, _) = ensemble_drift(n, f * critical, time, seeds).map_err(text)?;
        cost.push([start.elapsed().as_secs_f64() / seeds as f64, error]);
        order.push([f, error]);
    }
    let slope = loglog_slope(&order).unwrap_or(f64::NAN);
    let local: Vec<String> = order
        .windows(2)
        .map(|w| {
            let p = (w[0][1] / w[1][1]).ln() / (w[0][0] / w[1][0]).ln();
            format!("{:.4}–{:.3}: {p:.2}", w[1][0], w[0][0])
        })
        .collect();
    let listed: Vec<String> =
        per_steps.iter().map(|p| format!("{} δt_crit: {:.2e}", p[0], p[1])).collect();
    Ok(Outcome::new(
        "order of the energy error in δt over a fixed time (no damping, no friction) [-]",
        2.0,
        slope,
        2.0 - slope,
        0.5,
    )
    .with_detail(format!(
        "The conservative box of grain-dem/energy-conservation ({n} grains, no damping, no \
         friction; δt_crit = {:.4} τ, the settled bed's network limit). Largest |E − E₀|/E₀ over \
         {steps} steps (seed 3): {}; the issue's 1e-4 holds up to {meets} δt_crit and is missed \
         at 0.5 δt_crit. Over a fixed time ({time:.3} s, mean of {seeds} placements) the error \
         falls with δt at order {slope:.2} (local {}). Velocity Verlet is second order; the \
         criterion is order ≥ 1.5 (tolerance 0.5 below 2), which separates it from the order 1 \
         that errors at contact onsets inside a step would give if they dominated (the force \
         is continuous but its derivative jumps at contact; Tuley et al. 2010 and Danby et al. \
         2013 show such jumps cap the order of higher-order schemes). The error grows with the \
         run (contacts switch on and off, so there is no shadow energy across collisions), so \
         long undamped runs need a small step: the speed–accuracy chart gives the cost of each \
         step size for the same simulated time.",
        critical / SettlingProblem::tau(),
        listed.join(", "),
        local.join(", "),
    ))
    .with_chart(Chart {
        id: "energy-vs-dt".into(),
        title: "Energy error over a fixed time against δt (no damping, no friction)".into(),
        x_label: "δt / δt_crit [-]".into(),
        y_label: "mean max |E − E₀| / E₀ [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("velocity Verlet", order)],
    })
    .with_chart(Chart {
        id: "energy-speed-accuracy".into(),
        title: "Energy error against cost for the same simulated time".into(),
        x_label: "wall time per run [s]".into(),
        y_label: "mean max |E − E₀| / E₀ [-]".into(),
        kind: ChartKind::SpeedAccuracy,
        series: vec![Series::new("velocity Verlet, δt/δt_crit = 0.5 … 0.0625", cost)],
    })
    .with_chart(Chart {
        id: "energy-over-steps".into(),
        title: format!("Energy error over {steps} steps against δt"),
        x_label: "δt / δt_crit [-]".into(),
        y_label: "max |E − E₀| / E₀ [-]".into(),
        kind: ChartKind::LogLog,
        series: vec![Series::new("velocity Verlet", per_steps)],
    }))
}

/// A settling box of `n` benchmark grains (the peer deck's parameters and initial density).
pub(crate) fn settling_box(n: usize, seed: u64, dt_over_tau: f64) -> Result<Assembly, Error> {
    SettlingProblem { count: n, seed }.assembly(dt_over_tau)
}

/// The stability limit of a settled bed of `n` benchmark grains with `model` (the densest
/// network a settling run goes through): settled at 0.15 τ with the checked step.
pub(crate) fn settled_bed_limit(n: usize, model: ContactModel) -> Result<StabilityLimit, Error> {
    let mut a = settling_box(n, 11, 0.15)?;
    settle(&mut a, StaticCriterion::PEER)?;
    a.set_model(model);
    Ok(a.stability_limit())
}

/// Settles a box of `n` grains from its placement at step `dt` without the step check;
/// Ok(()) when it stays bounded over `steps` steps.
pub(crate) fn settle_at_step(n: usize, dt: f64, steps: u64) -> Result<(), Error> {
    let mut a = settling_box(n, 11, 0.01)?;
    let mut c = *a.controls();
    c.dt = dt;
    c.step_check = StepCheck::Unchecked;
    c.check_interval = 100;
    a.set_controls(c)?;
    a.run(steps).map(|_| ())
}

/// Describes the outcome of a run at a multiple of δt_crit.
fn outcome_text(result: &Result<(), Error>, steps: u64) -> String {
    match result {
        Ok(()) => format!("bounded over {steps} steps"),
        Err(e) => e.to_string(),
    }
}

fn stability(mode: Mode) -> Result<Outcome, String> {
    let (n, steps, iterations) =
        if mode == Mode::Quick { (300, 20_000, 6) } else { (1000, 40_000, 8) };
    let start = Instant::now();
    let limit = settled_bed_limit(n, SettlingProblem::model().map_err(text)?).map_err(text)?;
    let settle_seconds = start.elapsed().as_secs_f64();
    let critical = limit.critical;
    let network = limit.network.ok_or("the settled bed has no contacts")?;
    let mut rows = vec![];
    let mut wrong = 0;
    for (multiple, should_fail) in [(0.9, false), (2.0, true), (5.0, true)] {
        let result = settle_at_step(n, multiple * critical, steps);
        let failed = matches!(result, Err(Error::Instability { .. }));
        if failed != should_fail {
            wrong += 1;
        }
        rows.push(format!("{multiple}× δt_crit: {}", outcome_text(&result, steps)));
    }
    // Where settling actually becomes unstable: bisection on δt / δt_net (δt_net the network
    // limit without the safety factor, the prediction).
    let (mut lo, mut hi) = (0.9 * critical / network, 2.0 * critical / network);
    let bisect_start = Instant::now();
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if settle_at_step(n, mid * network, steps).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let run_seconds = bisect_start.elapsed().as_secs_f64() / iterations as f64;
    let tau = SettlingProblem::tau();
    let refused = {
        let mut b = settling_box(n, 11, 0.15).map_err(text)?;
        settle(&mut b, StaticCriterion::PEER).map_err(text)?;
        let below = b.run(10).is_ok();
        b.set_time_step(1.01 * b.stability_limit().critical).map_err(text)?;
        below && matches!(b.run(1), Err(Error::TimeStepAboveLimit { .. }))
    };
    if !refused {
        wrong += 1;
    }
    let found = 0.5 * (lo + hi);
    Ok(Outcome::new(
        "wrong outcomes of {0.9× bounded, 2× and 5× stopped, 1.01× refused} [-]",
        0.0,
        wrong as f64,
        wrong as f64,
        0.0,
    )
    .with_detail(format!(
        "{n} grains settling (k_n = k_s = 1e7 N/m, μ = 0.5, γ_n = 2000/s, γ_t = 1000/s). \
         Predicted from the settled bed's contact network ({} contacts; Lanczos on \
         M^-½ K M^-½ and M^-½ C M^-½ with translation and rotation, normal and tangential \
         springs and dashpots, walls fixed): ω_max² = {:.4e} 1/s², λ_C = {:.4e} 1/s (ζ = {:.3}), \
         δt_net = 2/(√(λ_K + λ_C²/4) + λ_C/2) = {network:.4e} s = {:.4} τ; δt_crit = \
         {SAFETY_FACTOR} δt_net = {critical:.4e} s = {:.4} τ (the arrangement-independent bound \
         is {:.4} τ, {:.2}× lower; τ = √(m_min/k_n) = {tau:.4e} s). Runs from the placement: {}. \
         Found by bisection ({iterations} halvings, {steps} steps each): bounded at {lo:.4}, \
         stopped at {hi:.4} × δt_net, i.e. found / predicted = {found:.3} ({:.4}–{:.4} τ). \
         A settled bed at δt_crit runs, and 1.01 δt_crit is refused: {refused}. Wall time: \
         settling to the static bed {settle_seconds:.2} s, one probe run {run_seconds:.2} s.",
        limit.network_contacts,
        limit.network_stiffness_eigenvalue,
        limit.network_damping_eigenvalue,
        limit.network_damping_eigenvalue / (2.0 * limit.network_stiffness_eigenvalue.sqrt()),
        network / tau,
        critical / tau,
        limit.bound / tau,
        critical / limit.bound,
        rows.join("; "),
        lo * network / tau,
        hi * network / tau,
    )))
}

fn determinism(_: Mode) -> Result<Outcome, String> {
    let run = |threads: usize| -> Result<u64, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| e.to_string())?;
        pool.install(|| {
            let mut a = settling_box(6000, 5, 0.15).map_err(text)?;
            a.run(300).map_err(text)?;
            Ok(a.state_hash())
        })
    };
    let (one, two) = (run(1)?, run(2)?);
    let differ = if one == two { 0.0 } else { 1.0 };
    Ok(Outcome::new("final-state hashes differ (1 vs 2 threads) [-]", 0.0, differ, differ, 0.0)
        .with_detail(format!(
            "6,000 grains (above the parallel threshold) settling 300 steps; FNV-1a hash of every \
             position, velocity, angle and spin bit: 1 thread {one:016x}, 2 threads {two:016x}."
        )))
}

fn settling(_: Mode) -> Result<Outcome, String> {
    let start = Instant::now();
    let mut a = settling_box(1000, 12345, 0.15).map_err(text)?;
    let state = settle(&mut a, StaticCriterion::PEER).map_err(text)?;
    let seconds = start.elapsed().as_secs_f64();
    let w = a.walls().width();
    let h = a.bed_height();
    let window = window_porosity(&a, [0.1 * w, 0.9 * w, 0.1 * h, 0.8 * h]);
    let reference = 0.18;
    Ok(Outcome::new(
        "window porosity of the settled bed [-]",
        reference,
        window,
        (window - reference).abs(),
        0.03,
    )
    .with_detail(format!(
        "1,000 grains, radii uniform in [1, 5/3] cm, placed at solid fraction 0.4 (seeded \
             Pcg64), settled under gravity with the peer deck's parameters at δt = 0.15 τ until \
             (E_kin + E_rot)/N < 1e-7 J: static after {} steps ({seconds:.2} s, {:.3e} \
             particle-steps/s). Window porosity {window:.4} (x ∈ [0.1, 0.9] W, y ∈ [0.1, 0.8] H) \
             against LAMMPS' ≈ 0.18 on its own random packing; bulk porosity {:.4}; coordination \
             number {:.3}; unbalanced-force ratio {:.2e}. Tolerance 0.03: the spread between \
             random packings of 1,000 grains.",
        state.steps,
        1000.0 * state.steps as f64 / seconds,
        state.porosity,
        state.coordination_number,
        state.unbalanced_force_ratio
    )))
}

/// Settling, isotropic consolidation to 20 kPa without gravity, then oedometric loading to
/// `strain`, unloading to 20 kPa and reloading; returns the recorded points.
pub fn k0_test(n: usize, strain: f64) -> Result<Vec<CompactionPoint>, Error> {
    let mut a = settling_box(n, 12345, 0.15)?;
    settle(&mut a, StaticCriterion::PEER)?;
    a.set_gravity(0.0)?;
    // Frictionless walls, as in an oedometer with lubricated walls: no shear on the walls.
    a.set_model(SettlingProblem::model()?.with_wall_friction(0.0)?);
    let criterion = StaticCriterion::CONSOLIDATED;
    consolidate_isotropic(&mut a, 20e3, 0.01, 0.05, criterion)?;
    let speed = 0.02;
    let legs = [
        LoadLeg { speed, strain, stress_floor: 0.0 },
        LoadLeg { speed: -speed, strain: 0.0, stress_floor: 20e3 },
        LoadLeg { speed, strain: 1.5 * strain, stress_floor: 0.0 },
    ];
    oedometric_compaction(&mut a, &legs, 200)
}

fn k0(mode: Mode) -> Result<Outcome, String> {
    let (n, strain) = if mode == Mode::Quick { (400, 0.01) } else { (1000, 0.02) };
    let points = k0_test(n, strain).map_err(text)?;
    let first = points[0];
    let peak =
        points.iter().take_while(|p| p.strain <= strain + 1e-9).last().copied().unwrap_or(first);
    let reference = 0.6;
    // K0 must start at 1 (isotropic state) and fall; the error is the distance of the end value
    // from the report's 0.6, infinite when the start is not within 0.02 of 1.
    let starts_isotropic = (first.k0 - 1.0).abs() <= 0.02;
    let err = if starts_isotropic { (peak.k0 - reference).abs() } else { f64::INFINITY };
    let unloaded = points
        .iter()
        .skip_while(|p| p.strain < strain - 1e-9)
        .min_by(|a, b| a.vertical_stress.total_cmp(&b.vertical_stress))
        .copied()
        .unwrap_or(peak);
    let curve_sv: Vec<[f64; 2]> =
        points.iter().map(|p| [p.strain, p.vertical_stress / 1e3]).collect();
    let curve_k0: Vec<[f64; 2]> = points.iter().map(|p| [p.vertical_stress / 1e3, p.k0]).collect();
    Ok(Outcome::new("K0 at the end of first loading [-]", reference, peak.k0, err, 0.15)
        .with_detail(format!(
            "{n} grains settled, gravity off, isotropically consolidated to 20 kPa with servo \
             walls (K0 = {:.3} at the start; frictionless walls), then oedometric compaction with fixed lateral walls \
             at 2 cm/s to ε_v = {strain}: σ_v = {:.1} kPa, σ_h = {:.1} kPa, K0 = {:.3}; unloaded \
             to {:.1} kPa at ε_v = {:.4} (permanent strain: hysteresis, chart) and reloaded to \
             1.5 ε_v. k_s = k_n = 1e7 N/m, μ̄ = 0.5, \
             no bonds (L256). The report's DEM falls to ≈ 0.6 and Hydrate Ridge data to ≈ 0.5 \
             (L266); tolerance 0.15 spans both with the sample-to-sample spread.",
            first.k0,
            peak.vertical_stress / 1e3,
            peak.horizontal_stress / 1e3,
            peak.k0,
            unloaded.vertical_stress / 1e3,
            unloaded.strain
        ))
        .with_chart(Chart {
            id: "stress-strain".into(),
            title: "Oedometric loading, unloading, reloading".into(),
            x_label: "vertical strain ε_v [-]".into(),
            y_label: "σ_v [kPa]".into(),
            kind: ChartKind::Lines,
            series: vec![Series::new("grain-dem", curve_sv)],
        })
        .with_chart(Chart {
            id: "k0".into(),
            title: "K0 = σ_h/σ_v against vertical stress".into(),
            x_label: "σ_v [kPa]".into(),
            y_label: "K0 [-]".into(),
            kind: ChartKind::Lines,
            series: vec![Series::new("grain-dem", curve_k0)],
        }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quick cases run under `cargo test` too (STYLE §6).
    #[test]
    fn every_case_passes_in_quick_mode() {
        let failures = seep_core::verification::failing_quick_cases(&verification_cases());
        assert!(failures.is_empty(), "{failures:#?}");
    }
}
