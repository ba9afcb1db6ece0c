//! The types every crate uses to contribute cases to `cargo xtask verify` (SPEC §4).
//!
//! A crate exposes `verification_cases() -> Vec<Case>`; the xtask runs them, times them, and
//! writes the report, `summary.json` and SVG charts. A case compares one measured quantity with
//! its reference and passes when `error <= tolerance`; it may attach charts.

use serde::Serialize;
use std::time::Instant;

/// How much work a case may do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Reduced sizes for CI (the whole quick set runs in a few minutes on 2 cores).
    Quick,
    /// The sizes the SPEC asks for.
    Full,
}

/// One verification case.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// Unique name, `crate/what`, e.g. `seep-core/eos-duan-vs-setzmann-wagner`.
    pub name: &'static str,
    /// SPEC §4 id (`V1`…`V14`) or a crate-level id such as `C1`.
    pub spec_id: &'static str,
    /// Whether the case belongs to the `--quick` set.
    pub in_quick: bool,
    /// Runs the case.
    pub run: fn(Mode) -> Result<Outcome, String>,
}

/// What a case measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// What is compared, with its unit, e.g. `worst relative density error [-]`.
    pub quantity: String,
    /// The reference value.
    pub reference: f64,
    /// The measured value.
    pub measured: f64,
    /// The error measure the tolerance applies to (stated in `quantity` or `detail`).
    pub error: f64,
    /// The largest error that passes.
    pub tolerance: f64,
    /// Further figures, one sentence or a short list.
    pub detail: String,
    /// Charts to draw.
    pub charts: Vec<Chart>,
}

impl Outcome {
    /// An outcome without detail or charts.
    pub fn new(
        quantity: impl Into<String>,
        reference: f64,
        measured: f64,
        error: f64,
        tolerance: f64,
    ) -> Self {
        Outcome {
            quantity: quantity.into(),
            reference,
            measured,
            error,
            tolerance,
            detail: String::new(),
            charts: Vec::new(),
        }
    }
    /// Adds a detail text.
    pub fn with_detail(mut self, detail: impl Into<String>) -> Self {
        self.detail = detail.into();
        self
    }
    /// Adds a chart.
    pub fn with_chart(mut self, chart: Chart) -> Self {
        self.charts.push(chart);
        self
    }
    /// Whether the error is finite and within tolerance.
    pub fn passed(&self) -> bool {
        self.error.is_finite() && self.error <= self.tolerance
    }
}

/// How a chart is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChartKind {
    /// Error (y, log) against wall time (x, log), one curve per method.
    SpeedAccuracy,
    /// Log-log axes with a least-squares slope fitted to each series and shown in the legend.
    LogLog,
    /// Linear axes.
    Lines,
}

/// One named curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<[f64; 2]>,
}

impl Series {
    /// A series from points.
    pub fn new(label: impl Into<String>, points: Vec<[f64; 2]>) -> Self {
        Series { label: label.into(), points }
    }
}

/// A chart attached to an outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chart {
    /// File stem of the SVG, unique within the case (e.g. `speed-accuracy`).
    pub id: String,
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Axes and decorations.
    pub kind: ChartKind,
    /// The curves.
    pub series: Vec<Series>,
}

/// Least-squares slope of log10 y against log10 x; `None` with fewer than two positive points.
///
/// ```
/// let pts = [[1.0, 1.0], [10.0, 0.1], [100.0, 0.01]];
/// assert!((seep_core::verification::loglog_slope(&pts).unwrap() + 1.0).abs() < 1e-12);
/// ```
pub fn loglog_slope(points: &[[f64; 2]]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p[0] > 0.0 && p[1] > 0.0)
        .map(|p| (p[0].log10(), p[1].log10()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let mx = logs.iter().map(|p| p.0).sum::<f64>() / n;
    let my = logs.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Median wall time [s] of `repeats` calls of `f` (at least one call).
pub fn median_seconds(repeats: usize, mut f: impl FnMut()) -> f64 {
    let times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    median(times)
}

/// The median of `values` (the upper one of an even count; NaN when empty).
///
/// ```
/// assert_eq!(seep_core::verification::median(vec![3.0, 1.0, 2.0, 9.0]), 3.0);
/// assert!(seep_core::verification::median(vec![]).is_nan());
/// ```
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(f64::NAN)
}

/// Runs every quick case of `cases` in [`Mode::Quick`] and describes each one that errs or fails;
/// empty when all pass. Each crate's unit tests call it, so the quick set also runs under
/// `cargo test` (STYLE §6).
pub fn failing_quick_cases(cases: &[Case]) -> Vec<String> {
    cases
        .iter()
        .filter(|c| c.in_quick)
        .filter_map(|case| match (case.run)(Mode::Quick) {
            Ok(outcome) if outcome.passed() => None,
            Ok(outcome) => Some(format!(
                "{}: {} = {} (error {} > tolerance {}): {}",
                case.name,
                outcome.quantity,
                outcome.measured,
                outcome.error,
                outcome.tolerance,
                outcome.detail
            )),
            Err(message) => Some(format!("{}: error: {message}", case.name)),
        })
        .collect()
}
