//! Warnings when the front touches a bound of the searched space: an axis whose smallest or
//! largest value holds front designs may hide better designs beyond it — unless a limit
//! stops the front there, which the neighbours of the front designs tell.

use super::Model;
use crate::units::{cell, display};
use std::fmt::Write as _;

/// One warning per (axis, end) that front designs sit on: first those where a 1 % step
/// beyond is feasible (widen the axis), then those a limit stops, each in axis order.
pub fn warnings(model: &Model<'_>) -> Vec<String> {
    let front = model.front;
    let n = front.rows.len();
    let mut out: Vec<(bool, String)> = Vec::new();
    if n == 0 {
        return Vec::new();
    }
    for axis in model.grid.axes() {
        if axis.values.len() < 2 {
            continue;
        }
        let lo = axis.values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = axis
            .values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let d = display(axis.key);
        for (end, bound, side, word) in [
            ("lowest", lo, "−1 %", "below"),
            ("highest", hi, "+1 %", "above"),
        ] {
            let at = (0..n)
                .filter(|&r| {
                    front
                        .num(r, axis.key)
                        .is_some_and(|v| (v - bound).abs() <= 1e-9 * bound.abs().max(1.0))
                })
                .count();
            if at == 0 {
                continue;
            }
            // What a 1 % step beyond the bound runs into, over the analysed designs there.
            let prefix = format!("{} {side}: ", axis.key);
            let mut limits: Vec<String> = Vec::new();
            let mut analysed = 0;
            let mut blocked = 0;
            for (k, &r) in model.detail_rows.iter().enumerate() {
                if !front
                    .num(r, axis.key)
                    .is_some_and(|v| (v - bound).abs() <= 1e-9 * bound.abs().max(1.0))
                {
                    continue;
                }
                analysed += 1;
                let mine: Vec<&String> = model.details[k]
                    .blocked
                    .iter()
                    .filter(|b| b.starts_with(&prefix))
                    .collect();
                if !mine.is_empty() {
                    blocked += 1;
                }
                for b in mine {
                    let why = b[prefix.len()..].to_owned();
                    let q = super::scan::limit_key(&why);
                    if !limits.contains(&q) {
                        limits.push(q);
                    }
                }
            }
            let unit = if d.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", d.unit)
            };
            let mut w = format!(
                "{at} of {n} front designs have {} = {}{unit}, the {end} value searched \
                 ({}–{}{unit}).",
                d.label,
                cell(bound, 6),
                cell(lo, 6),
                cell(hi, 6)
            );
            if blocked > 0 {
                let _ = write!(
                    w,
                    " A 1 % step {word} it fails a limit in {blocked} of the {analysed} analysed \
                     there ({}): the limit, not the grid, stops the front.",
                    limits.join(", ")
                );
            } else if analysed > 0 {
                let _ = write!(
                    w,
                    " A 1 % step {word} it is feasible for all {analysed} analysed: widen this axis."
                );
            }
            out.push((blocked > 0, w));
        }
    }
    out.sort_by_key(|(blocked, _)| *blocked);
    out.into_iter().map(|(_, w)| w).collect()
}
