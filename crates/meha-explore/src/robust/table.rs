//! `robust.csv`: one row per design of a Monte Carlo run.
//!
//! Columns: `index`, every variable's key (user units), `samples`, `yield` (the fraction of
//! samples with status `ok`), the samples by status (`ok`, `infeasible`, `rejected`,
//! `diverged`, `error`), `scored` (samples with every objective), per objective
//! `<objective>_p5`, `_p50`, `_p95` (empty without scored samples), and `failures`: each
//! failure reason without its value, with the number of samples giving it
//! (`[31] cold_active_damped_phase_lag_deg (must be <= 45); [4] …`, most frequent first).
//! Numbers in Rust's shortest round-trip form, as in designs.csv.

use super::RobustRow;
use crate::output::Column;
use crate::schema::Schema;

/// The header names, in column order.
pub fn header(schema: &Schema) -> Vec<String> {
    let mut h = vec!["index".to_owned()];
    h.extend(schema.variables().iter().map(|v| v.key.to_owned()));
    for s in [
        "samples",
        "yield",
        "ok",
        "infeasible",
        "rejected",
        "diverged",
        "error",
        "scored",
    ] {
        h.push(s.to_owned());
    }
    for o in schema.objectives() {
        for p in ["p5", "p50", "p95"] {
            h.push(format!("{}_{p}", o.name));
        }
    }
    h.push("failures".into());
    h
}

/// The failures of a row as one cell.
fn failures(r: &RobustRow) -> String {
    r.failures
        .iter()
        .map(|(k, n)| format!("[{n}] {k}"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The columns of `rows` with [`header`]'s names (NaN for an empty cell), for numpy.
pub fn columns(schema: &Schema, rows: &[RobustRow]) -> Vec<(String, Column)> {
    let names = header(schema);
    let mut cols = vec![Column::Index(rows.iter().map(|r| r.index).collect())];
    let float = |f: &dyn Fn(&RobustRow) -> Option<f64>| {
        Column::Float(rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect())
    };
    for a in 0..schema.variables().len() {
        cols.push(float(&|r| r.values.get(a).copied()));
    }
    let count = |f: fn(&RobustRow) -> u64| Column::Index(rows.iter().map(f).collect());
    cols.push(count(|r| r.samples));
    cols.push(float(&|r| Some(r.yield_fraction())));
    cols.push(count(|r| r.counts.ok));
    cols.push(count(|r| r.counts.infeasible));
    cols.push(count(|r| r.counts.rejected));
    cols.push(count(|r| r.counts.diverged));
    cols.push(count(|r| r.counts.error));
    cols.push(count(|r| r.scored));
    for j in 0..schema.objectives().len() {
        for p in 0..3 {
            cols.push(float(&|r| {
                r.percentiles.get(j).copied().flatten().map(|q| q[p])
            }));
        }
    }
    cols.push(Column::Text(rows.iter().map(failures).collect()));
    names.into_iter().zip(cols).collect()
}

/// The whole file.
pub fn write(schema: &Schema, rows: &[RobustRow]) -> Vec<u8> {
    let cols = columns(schema, rows);
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(cols.iter().map(|(n, _)| n.as_str()));
    for i in 0..rows.len() {
        let cells: Vec<String> = cols
            .iter()
            .map(|(_, c)| match c {
                Column::Index(v) => v[i].to_string(),
                Column::Float(v) if v[i].is_finite() => format!("{:?}", v[i] + 0.0),
                Column::Float(_) => String::new(),
                Column::Text(v) => v[i].clone(),
            })
            .collect();
        let _ = w.write_record(&cells);
    }
    w.into_inner().unwrap_or_default()
}
