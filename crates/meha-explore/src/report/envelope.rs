//! The report's envelope sections: with `[conditions]`, the conditions and each front
//! design's objectives at every one of them (the front's values are the worst, marked); with
//! a Monte Carlo (`robust.csv` and the `robust` object of `summary.json`), its settings and
//! the yield and objective percentiles of every design sampled.

use super::html::escape;
use super::{Model, TABLE_DIGITS, table::Table};
use crate::units::{cell, display};
use std::fmt::Write as _;

/// The conditions and the front's objectives at each (`None` without `[conditions]`).
pub fn conditions(model: &Model<'_>) -> Option<String> {
    let conds = &model.summary.conditions;
    if conds.is_empty() {
        return None;
    }
    let mut h = format!(
        "<h2 id='envelope'>Operating envelope</h2>\n<p class='note'>Every design is sized and \
         simulated at each of {} conditions; a design is ok only when it is ok at every one. \
         The front's objectives are the worst over the conditions (<b>bold</b>: the condition \
         that sets it, where the conditions differ). designs.csv and pareto.csv hold every \
         output per condition (<code>&lt;condition&gt;_rms_error_deg</code>, …). The traces \
         and sensitivities above are of the design without conditions.</p>\n<table class='kv'><tr><th>condition</th>\
         <th>settings</th></tr>",
        conds.len()
    );
    for c in conds {
        let set: Vec<String> = c
            .settings
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td></tr>",
            escape(&c.name),
            escape(&set.join(", "))
        );
    }
    h.push_str("</table>\n");
    let t = model.front;
    // Columns headed by the settings' values (the names are long), the name in the tooltip.
    let keys: Vec<&str> = conds[0]
        .settings
        .iter()
        .map(|(k, _)| k.rsplit('.').next().unwrap_or(k))
        .collect();
    for o in &model.summary.objectives {
        let d = display(&o.name);
        let values: Vec<Vec<Option<f64>>> = (0..t.rows.len())
            .map(|r| {
                conds
                    .iter()
                    .map(|c| t.num(r, &format!("{}_{}", c.name, o.name)))
                    .collect()
            })
            .collect();
        // A row whose value is the same (bit for bit) at every condition has no condition
        // that sets its worst; an objective with only such rows (power density, which no
        // condition changes) is said once, not tabled.
        let uniform = |row: &[Option<f64>]| {
            row.iter()
                .all(|v| matches!((v, row[0]), (Some(a), Some(b)) if a.to_bits() == b.to_bits()))
        };
        if !values.is_empty() && values.iter().all(|row| uniform(row)) {
            let _ = writeln!(
                h,
                "<p class='note'>{} is the same at every condition for every front design: \
                 the front table's values.</p>",
                escape(&d.title())
            );
            continue;
        }
        let _ = write!(
            h,
            "<h4>{} of the front designs at each condition ({})</h4>\n<div class='scroll'>\
             <table class='envelope'><thead><tr><th>design</th>",
            escape(&d.title()),
            escape(&keys.join(" / "))
        );
        for c in conds {
            let values: Vec<String> = c.settings.iter().map(|(_, v)| format!("{v}")).collect();
            let _ = write!(
                h,
                "<th title='{}'>{}</th>",
                escape(&c.name),
                escape(&values.join(" / "))
            );
        }
        h.push_str("</tr></thead><tbody>");
        for (r, row) in values.iter().enumerate() {
            let head = t.num(r, &o.name);
            let idx = t.index(r).map_or(String::new(), |i| i.to_string());
            let _ = write!(h, "<tr><td>{idx}</td>");
            let same = uniform(row);
            for &v in row {
                let shown = v.map_or_else(|| "–".to_owned(), |x| cell(x * d.factor, TABLE_DIGITS));
                let worst =
                    !same && matches!((v, head), (Some(a), Some(b)) if a.to_bits() == b.to_bits());
                if worst {
                    let _ = write!(h, "<td class='num'><b>{shown}</b></td>");
                } else {
                    let _ = write!(h, "<td class='num'>{shown}</td>");
                }
            }
            h.push_str("</tr>");
        }
        h.push_str("</tbody></table></div>\n");
    }
    Some(h)
}

/// The Monte Carlo of `robust.csv` (`None` when the run has none).
pub fn robust(model: &Model<'_>, rows: Option<&Table>) -> Option<String> {
    let s = model.summary.robust.as_ref()?;
    let t = rows?;
    let pct = |y: Option<f64>| y.map_or_else(|| "–".to_owned(), |y| cell(100.0 * y, 4) + " %");
    let mut h = format!(
        "<h2 id='robust'>Robustness (Monte Carlo)</h2>\n<p class='note'>{} design(s) (from {}) \
         × {} samples, seed {}: yield {} … {} (median {}); {} pass every sample. A \
         sample perturbs the parameters below and is judged like a grid design (every \
         condition and mode, every constraint); yield = the fraction of samples that pass. \
         Percentiles are over the samples with every objective (sized and simulated).</p>\n\
         <table class='kv'><tr><th>parameter</th><th>distribution</th></tr>",
        s.designs,
        escape(&s.designs_from),
        s.samples,
        s.seed,
        pct(s.yield_min),
        pct(s.yield_max),
        pct(s.yield_median),
        s.designs_all_ok
    );
    for p in &s.parameters {
        let rel = if p.relative { " (relative)" } else { "" };
        let shape = match (p.sigma, p.min, p.max) {
            (Some(sigma), _, _) => format!("normal, σ = {sigma}{rel}"),
            (None, Some(lo), Some(hi)) => format!("uniform on [{lo}, {hi}]{rel}"),
            _ => p.distribution.clone(),
        };
        let shared = p
            .shared
            .as_ref()
            .map_or_else(String::new, |n| format!("; shared draw “{n}”"));
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td></tr>",
            escape(&p.key),
            escape(&format!("{shape}{shared}"))
        );
    }
    h.push_str("</table>\n<div class='scroll'><table id='robust-table'><thead><tr><th>design</th><th>yield</th>");
    let objectives = &model.summary.objectives;
    for o in objectives {
        let _ = write!(
            h,
            "<th>{} p5 / p50 / p95</th>",
            escape(&display(&o.name).title())
        );
    }
    h.push_str("<th>failures (samples)</th></tr></thead><tbody>");
    let text = |r: usize, name: &str| {
        t.col(name)
            .and_then(|c| t.rows.get(r)?.get(c).cloned())
            .unwrap_or_default()
    };
    for r in 0..t.rows.len() {
        let idx = t.index(r).map_or(String::new(), |i| i.to_string());
        let _ = write!(
            h,
            "<tr><td>{idx}</td><td class='num'>{}</td>",
            pct(t.num(r, "yield"))
        );
        for o in objectives {
            let d = display(&o.name);
            let q: Vec<String> = ["p5", "p50", "p95"]
                .iter()
                .map(|p| {
                    t.num(r, &format!("{}_{p}", o.name))
                        .map_or_else(|| "–".to_owned(), |x| cell(x * d.factor, TABLE_DIGITS))
                })
                .collect();
            let _ = write!(h, "<td class='num'>{}</td>", q.join(" / "));
        }
        let _ = write!(h, "<td>{}</td></tr>", escape(&text(r, "failures")));
    }
    h.push_str("</tbody></table></div>\n");
    Some(h)
}
