//! The result of one design: its [`Status`] and its [`Row`] — values, reasons, sizing,
//! metrics per slot, objectives — and the value of any output of the layout in it.

use crate::layout::metric_worst;
use crate::outputs::{METRICS, OutputRef};
use meha_core::scenario::Metrics;

/// The status of one design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Status {
    /// Feasible, simulated, every constraint met: a candidate for the front.
    Ok,
    /// A sizing limit is violated (not simulated).
    Infeasible,
    /// A `[[constraint]]` (or the default bandwidth criterion) fails.
    Rejected,
    /// The simulation failed.
    Diverged,
    /// Invalid combination, non-finite value, missing objective, or a caught panic.
    Error,
}

impl Status {
    /// Every status, in summary order.
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::Infeasible,
        Status::Rejected,
        Status::Diverged,
        Status::Error,
    ];

    /// The CSV / JSON name.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Infeasible => "infeasible",
            Status::Rejected => "rejected",
            Status::Diverged => "diverged",
            Status::Error => "error",
        }
    }
}

/// The result of one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Index of the design ([`Candidate::index`](super::Candidate::index)).
    pub index: u64,
    /// The design's value per variable ([`Candidate::values`](super::Candidate::values)).
    pub values: Vec<f64>,
    /// Status.
    pub status: Status,
    /// Why the status is not `ok`: violated limits, failed constraints, errors.
    pub reasons: Vec<String>,
    /// Values of [`SIZING_OUTPUTS`](crate::outputs::SIZING_OUTPUTS), in order (`None` when
    /// the design could not be sized);
    /// with operating conditions the worst over them
    /// ([`sizing_worst`](crate::layout::sizing_worst); a value that is not finite at one
    /// condition is not finite here). Non-finite values only occur in
    /// infeasible rows and are written as empty cells.
    pub sizing: Option<Vec<f64>>,
    /// With operating conditions: the values of
    /// [`SIZING_OUTPUTS`](crate::outputs::SIZING_OUTPUTS) at each condition
    /// (empty without conditions, or when the design could not be sized).
    pub sizing_at: Vec<Vec<f64>>,
    /// Metrics per slot — per simulated mode, or with operating conditions per condition
    /// and mode, condition-major ([`Layout`](crate::layout::Layout)); `None` when not
    /// simulated.
    pub metrics: Vec<Option<Metrics>>,
    /// With `[simulation] rest_start`: the rest-start pressure per slot (Pa; `None` when not
    /// simulated); empty otherwise.
    pub rest_peak_pa: Vec<Option<f64>>,
    /// Objective values in the schema's objective order (only for `ok` rows).
    pub objectives: Option<Vec<f64>>,
}

impl Row {
    /// Metric `i` of a layout (a [`METRICS`] index, or the rest-start pressure after them)
    /// in slot `k`.
    pub fn metric(&self, k: usize, i: usize) -> Option<f64> {
        match METRICS.get(i) {
            Some((_, get, _)) => self.metrics.get(k)?.as_ref().and_then(get),
            None => self.rest_peak_pa.get(k).copied().flatten(),
        }
    }

    /// Whether any metric or rest-start pressure is held. When not, [`Row::output`] is `None`
    /// for every output but the sizing ones ([`OutputRef::is_sizing`]): each reads
    /// [`Row::metric`] of some slot, or of none (an empty worst).
    pub fn simulated(&self) -> bool {
        self.metrics.iter().any(Option::is_some) || self.rest_peak_pa.iter().any(Option::is_some)
    }

    /// Value of an output (`None` when not computed or not applicable).
    pub fn output(&self, r: OutputRef) -> Option<f64> {
        // The worst of metric `i` over the slots `first + j·step`, j < count (`None` when
        // one is missing).
        let among = |first: usize, step: usize, count: usize, i: usize| {
            let worst = metric_worst(i);
            let mut acc: Option<f64> = None;
            for j in 0..count {
                let v = self.metric(first + j * step, i)?;
                acc = Some(acc.map_or(v, |a| worst.pick(a, v)));
            }
            acc
        };
        match r {
            OutputRef::Sizing(i) => self.sizing.as_ref().map(|s| s[i]),
            OutputRef::SizingAt(c, i) => self.sizing_at.get(c).map(|s| s[i]),
            OutputRef::Mode(k, i) => self.metric(k, i),
            OutputRef::Worst(i) => among(0, 1, self.metrics.len(), i),
            OutputRef::Among {
                first,
                step,
                count,
                metric,
            } => among(first, step, count, metric),
        }
    }
}
