//! A search's `designs.csv` and `pareto.csv`: the columns of a grid's
//! ([`crate::output::csv`]) with `generation` after `index` (the index is the evaluation
//! number, 0-based over the run; generation 0 is the initial population).

use crate::evaluate::Row;
use crate::output::csv as grid_csv;
use crate::output::csv::Column;
use crate::schema::Schema;
use std::io::Write as _;

/// The name of the generation column.
pub const GENERATION: &str = "generation";

/// The header names, in column order.
pub fn header(schema: &Schema) -> Vec<String> {
    let mut h = grid_csv::header(schema);
    h.insert(1, GENERATION.to_owned());
    h
}

/// The header line, newline-terminated.
pub fn header_line(schema: &Schema) -> Vec<u8> {
    let mut s = header(schema).join(",");
    s.push('\n');
    s.into_bytes()
}

/// Append the row of a design of `generation` (newline-terminated) to `out`.
pub fn write_row(schema: &Schema, generation: u64, row: &Row, out: &mut Vec<u8>) {
    let start = out.len();
    grid_csv::write_row(schema, row, out);
    // The grid's row begins with the index, which has no comma in it.
    let at = out[start..]
        .iter()
        .position(|&b| b == b',')
        .map_or(out.len(), |p| start + p + 1);
    let mut g = Vec::with_capacity(21);
    let _ = write!(g, "{generation},");
    out.splice(at..at, g);
}

/// The columns of `rows` (design `i` of generation `generations[i]`) by name and in the
/// CSV's order, as [`crate::output::columns`] gives a grid's; made in parallel on the current
/// rayon pool ([`grid_csv::columns_parallel`]).
pub fn columns(schema: &Schema, rows: &[Row], generations: &[u64]) -> Vec<(String, Column)> {
    let mut cols = grid_csv::columns_parallel(schema, rows);
    cols.insert(
        1,
        (GENERATION.to_owned(), Column::Index(generations.to_vec())),
    );
    cols
}
