//! `designs.csv` and `pareto.csv`: one row per design, units in every header.
//!
//! Columns: `index`, every variable's key (user units, as in the file), `status`, `reasons`
//! (`; `-separated), then every output of the schema's [`Layout`](crate::layout::Layout) in
//! its order: the [`SIZING_OUTPUTS`](crate::outputs::SIZING_OUTPUTS) quantities (SI), every
//! metric scored on the worst mode (`rms_error_deg`, …), every metric per mode
//! (`active_damped_rms_error_deg`, …) and, with `[conditions]`, every output per condition
//! (`cold_channel_drop_pa`, `cold_rms_error_deg`, `cold_active_damped_rms_error_deg`, …).
//! An objective's column is the column of its output name. Numbers are written in Rust's
//! shortest round-trip form (`{:?}`), so a value read back is bitwise the value computed;
//! a value that does not exist (not simulated, not applicable, not finite) is an empty cell.

use crate::evaluate::Row;
use crate::outputs::OutputRef;
use crate::schema::Schema;
use std::io::Write;

/// The header names, in column order.
pub fn header(schema: &Schema) -> Vec<String> {
    let mut h = vec!["index".to_owned()];
    h.extend(schema.variables().iter().map(|v| v.key.to_owned()));
    h.push("status".into());
    h.push("reasons".into());
    h.extend(schema.layout().names().iter().cloned());
    h
}

/// The header line, newline-terminated.
pub fn header_line(schema: &Schema) -> Vec<u8> {
    let mut s = header(schema).join(",");
    s.push('\n');
    s.into_bytes()
}

fn num(out: &mut Vec<u8>, v: Option<f64>) {
    out.push(b',');
    if let Some(v) = v.filter(|v| v.is_finite()) {
        debug_form(out, v + 0.0);
    }
}

/// The number of binary fractional digits of a finite `v`: `k` where `v` = N/2^k with N odd
/// (0 for an integer, 0.0 included), read off the exponent and the mantissa's trailing zeros.
/// The same test as `(v · 2^j).fract() != 0` ⇔ `k > j` (the scaling by a power of two being
/// exact), without `fract`'s call to `trunc` on x86-64 (≈ 20 instructions, ≈ 35 000 calls
/// in a 472-design shard).
fn fraction_bits(v: f64) -> u32 {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, biased - 1075)
    };
    if m == 0 {
        return 0;
    }
    (-(e + m.trailing_zeros() as i32)).max(0) as u32
}

/// Append `v` (finite) exactly as `{:?}` writes it, ≈ 3× faster where it can: writing the
/// ≈ 100 numbers of a simulated design's row was ≈ 10 % of a bandwidth-off grid.
///
/// `{:?}`, ryu and zmij all write the shortest digits that read back as `v`, the closest to
/// `v` of them (zmij is tested digit for digit against ryu by its authors; since issue 16's
/// round eleven zmij writes these cells: ≈ 120 instructions a number against ryu's ≈ 300),
/// and for 1e-4 ≤ |v| < 1e16 all as plain decimals (`0.00012`, `3.5`, `1234567890123456.0`;
/// outside it `{:?}` switches to exponents, `1e-5`, which zmij spells differently). They
/// part only where two such candidates are equally close (83476241954778.125: `{:?}` writes
/// `…78.13`, ryu `…78.12`). That needs `v`'s
/// exact decimal expansion to be one digit longer than the shortest, so at most 18
/// significant digits; `v` = N/2^k with N odd has exactly k fractional decimal digits, at least
/// k − 3 of them significant when |v| ≥ 1e-4, so it needs k ≤ 21. Values with at most 22
/// fractional bits (v·2²² an integer: grid values such as 2.25, counts, 0) therefore go through
/// `{:?}` itself, every other one through zmij (unit test `debug_form_is_debug`).
///
/// Three more classes skip `fmt` (≈ 750 instructions a number; they were ≈ 10 % of a grid's
/// cells: integers, grid values, the sizing's small flows and inertias):
/// - integers below 1e15 (most fractional-bit values: 0, counts, limits): `{:?}` writes the
///   integer and `.0`, so itoa does.
/// - 0 < |v| < 1e-4 with more than 26 fractional bits: there, `v` = N/2^k has at least
///   k − ⌊k log₁₀2⌋ ≥ 19 significant digits in its exact expansion for k ≥ 27, so no tie
///   (which needs at most 18). Below 1e-5 zmij writes `{:?}`'s exponent form (`1.5e-6`,
///   `1e-7`, `5e-324`); in [1e-5, 1e-4) it writes `0.0000ddd`, which is respelled `d.dde-5`.
fn debug_form(out: &mut Vec<u8>, v: f64) {
    let a = v.abs();
    let k = fraction_bits(v);
    if (1e-4..1e16).contains(&a) {
        if k > 22 {
            out.extend_from_slice(zmij::Buffer::new().format_finite(v).as_bytes());
            return;
        }
        if a < 1e15 && k == 0 {
            out.extend_from_slice(itoa::Buffer::new().format(v as i64).as_bytes());
            out.extend_from_slice(b".0");
            return;
        }
        if k > 0 && short_fraction(out, v, k) {
            return;
        }
    } else if a > 0.0 && a < 1e-4 && k > 26 {
        let mut buf = zmij::Buffer::new();
        let s = buf.format_finite(v).as_bytes();
        if s.contains(&b'e') {
            out.extend_from_slice(s);
        } else {
            // `[-]0.0000ddd` → `[-]d.dde-5`.
            let (sign, digits) = match s.split_first() {
                Some((b'-', rest)) => (&s[..1], &rest[6..]),
                _ => (&s[..0], &s[6..]),
            };
            out.extend_from_slice(sign);
            out.push(digits[0]);
            if digits.len() > 1 {
                out.push(b'.');
                out.extend_from_slice(&digits[1..]);
            }
            out.extend_from_slice(b"e-5");
        }
        return;
    } else if a == 0.0 {
        out.extend_from_slice(if v.is_sign_negative() {
            b"-0.0"
        } else {
            b"0.0"
        });
        return;
    }
    let _ = write!(out, "{v:?}");
}

/// Append finite `v` with `k` (1 ≤ k ≤ 22) fractional bits and 1e-4 ≤ |v| < 1e16 as `{:?}`
/// writes it, where its exact decimal expansion has at most 15 significant digits (grid
/// values such as 2.25 or 5.5, most of a grid's cells in the `{:?}` class: issue 16, round
/// twelve); `false` (nothing written) otherwise.
///
/// |v| = N/2^k with N odd (N < 2^53) is exactly P/10^k with P = N·5^k, whose last digit is
/// not 0 (P is odd). Every decimal of at most 15 significant digits is the only one of at
/// most 15 digits that reads back as its nearest `f64` (15 = `f64::DIGITS`), so with P
/// below 10^15 no shorter text reads back as `v`: P's digits are the shortest, and, exact,
/// the closest — what `{:?}` writes, in plain form in this range (unit test
/// `debug_form_is_debug`, whose short binary fractions take this path).
fn short_fraction(out: &mut Vec<u8>, v: f64, k: u32) -> bool {
    /// 5^k for k ≤ 22 (5^22 < 2^52).
    const FIVE: [u64; 23] = {
        let mut t = [1u64; 23];
        let mut i = 1;
        while i < 23 {
            t[i] = t[i - 1] * 5;
            i += 1;
        }
        t
    };
    const LIMIT: u128 = 1_000_000_000_000_000; // 10^15
    let Some(&five) = FIVE.get(k as usize) else {
        return false;
    };
    let bits = v.to_bits();
    let biased = (bits >> 52) & 0x7ff;
    // Normal here (|v| ≥ 1e-4): the implicit bit, then N = the mantissa without its
    // trailing zeros.
    let m = (bits & ((1 << 52) - 1)) | 1 << 52;
    let n = m >> m.trailing_zeros();
    let p = u128::from(n) * u128::from(five);
    if biased == 0 || p >= LIMIT {
        return false;
    }
    let p = p as u64;
    let (int, frac) = if k < 16 {
        let scale = 10u64.pow(k);
        (p / scale, p % scale)
    } else {
        (0, p)
    };
    if v < 0.0 {
        out.push(b'-');
    }
    out.extend_from_slice(itoa::Buffer::new().format(int).as_bytes());
    out.push(b'.');
    let mut buf = itoa::Buffer::new();
    let digits = buf.format(frac).as_bytes();
    out.extend(std::iter::repeat_n(b'0', k as usize - digits.len()));
    out.extend_from_slice(digits);
    true
}

/// Append one row (newline-terminated) to `out`.
pub fn write_row(schema: &Schema, row: &Row, out: &mut Vec<u8>) {
    out.extend_from_slice(itoa::Buffer::new().format(row.index).as_bytes());
    for i in 0..schema.variables().len() {
        num(out, row.values.get(i).copied());
    }
    out.push(b',');
    out.extend_from_slice(row.status.name().as_bytes());
    out.push(b',');
    reasons_cell(out, &row.reasons);
    // A design not simulated (most of a grid) has only its sizing outputs: every other cell
    // is empty without asking for it.
    let simulated = row.simulated();
    for &r in schema.layout().refs() {
        if simulated || r.is_sizing() {
            num(out, row.output(r));
        } else {
            out.push(b',');
        }
    }
    out.push(b'\n');
}

/// The `reasons` cell: the reasons joined by `; `, quoted (a `"` doubled, a line break a
/// space) when one holds a comma, a quote or a line break — written in place, without the
/// joined and replaced strings.
fn reasons_cell(out: &mut Vec<u8>, reasons: &[String]) {
    let quoted = reasons.iter().any(|r| r.contains([',', '"', '\n', '\r']));
    if quoted {
        out.push(b'"');
    }
    for (i, r) in reasons.iter().enumerate() {
        if i > 0 {
            out.extend_from_slice(b"; ");
        }
        if quoted {
            // ASCII bytes never occur inside a UTF-8 sequence: byte for byte is char for char.
            for &b in r.as_bytes() {
                match b {
                    b'"' => out.extend_from_slice(b"\"\""),
                    b'\n' | b'\r' => out.push(b' '),
                    _ => out.push(b),
                }
            }
        } else {
            out.extend_from_slice(r.as_bytes());
        }
    }
    if quoted {
        out.push(b'"');
    }
}

/// One column of [`columns`].
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Unsigned integers (`index`).
    Index(Vec<u64>),
    /// Numbers; NaN where the CSV cell is empty (numpy's missing value, never in a file).
    Float(Vec<f64>),
    /// Text (`status`, `reasons`).
    Text(Vec<String>),
}

/// The CSV's columns for `rows`, by name and in the CSV's order: what the Python layer turns
/// into numpy arrays / a DataFrame with exactly the CSV's column names.
pub fn columns(schema: &Schema, rows: &[Row]) -> Vec<(String, Column)> {
    let specs = specs(schema);
    let cols: Vec<Column> = specs.iter().map(|&c| column(c, rows)).collect();
    header(schema).into_iter().zip(cols).collect()
}

/// Rows per piece of [`columns_parallel`]: a piece's rows stay in the cache while each of
/// its columns is read out of them.
pub const COLUMN_PIECE: usize = 512;

/// [`columns`], made in parallel on the current rayon pool (inside `pool.install`): the rows
/// cut into pieces of [`COLUMN_PIECE`], each piece's columns made on one thread, then each
/// column joined from its pieces in order (the same values wherever they were made).
pub fn columns_parallel(schema: &Schema, rows: &[Row]) -> Vec<(String, Column)> {
    columns_in_pieces(schema, rows, COLUMN_PIECE)
}

/// [`columns_parallel`] with pieces of `piece` rows.
fn columns_in_pieces(schema: &Schema, rows: &[Row], piece: usize) -> Vec<(String, Column)> {
    use rayon::prelude::*;
    let specs = specs(schema);
    let parts: Vec<Vec<Column>> = rows
        .par_chunks(piece.max(1))
        .map(|piece| specs.iter().map(|&c| column(c, piece)).collect())
        .collect();
    let mut by_column: Vec<Vec<Column>> = specs.iter().map(|_| Vec::new()).collect();
    for part in parts {
        for (pieces, piece) in by_column.iter_mut().zip(part) {
            pieces.push(piece);
        }
    }
    let cols: Vec<Column> = specs
        .par_iter()
        .zip(by_column)
        .map(|(&spec, pieces)| join(spec, rows.len(), pieces))
        .collect();
    header(schema).into_iter().zip(cols).collect()
}

/// The pieces of one column (of kind `spec`, `len` rows in all) joined in order.
fn join(spec: Spec, len: usize, pieces: Vec<Column>) -> Column {
    let mut out = match spec {
        Spec::Index => Column::Index(Vec::with_capacity(len)),
        Spec::Status | Spec::Reasons => Column::Text(Vec::with_capacity(len)),
        Spec::Value(_) | Spec::Output(_) => Column::Float(Vec::with_capacity(len)),
    };
    for piece in pieces {
        match (&mut out, piece) {
            (Column::Index(o), Column::Index(p)) => o.extend_from_slice(&p),
            (Column::Float(o), Column::Float(p)) => o.extend_from_slice(&p),
            (Column::Text(o), Column::Text(p)) => o.extend(p),
            _ => unreachable!("every piece of a column has the column's kind"),
        }
    }
    out
}

/// What one column of [`columns`] holds.
#[derive(Debug, Clone, Copy)]
enum Spec {
    Index,
    Value(usize),
    Status,
    Reasons,
    Output(OutputRef),
}

/// The columns' contents in the order of [`header`].
fn specs(schema: &Schema) -> Vec<Spec> {
    let mut specs = vec![Spec::Index];
    specs.extend((0..schema.variables().len()).map(Spec::Value));
    specs.push(Spec::Status);
    specs.push(Spec::Reasons);
    specs.extend(schema.layout().refs().iter().map(|&o| Spec::Output(o)));
    specs
}

/// The column `spec` of `rows`.
fn column(spec: Spec, rows: &[Row]) -> Column {
    match spec {
        Spec::Index => Column::Index(rows.iter().map(|r| r.index).collect()),
        Spec::Value(a) => Column::Float(
            rows.iter()
                .map(|r| r.values.get(a).copied().unwrap_or(f64::NAN))
                .collect(),
        ),
        Spec::Status => Column::Text(rows.iter().map(|r| r.status.name().to_owned()).collect()),
        Spec::Reasons => Column::Text(rows.iter().map(|r| r.reasons.join("; ")).collect()),
        Spec::Output(o) => Column::Float(
            rows.iter()
                .map(|r| r.output(o).filter(|v| v.is_finite()).unwrap_or(f64::NAN))
                .collect(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::Status;
    use crate::grid::Grid;
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use std::path::Path;

    /// `debug_form` writes byte for byte what `{:?}` writes (the CSV's documented form) on
    /// random bit patterns (every exponent), random values in every decade from 1e-8 to 1e18,
    /// short binary fractions N/2^k (k ≤ 40: the ties, and the fractional-bit rule's edge),
    /// integers to ±1e16, values below 1e-4 of 14–40 fractional bits (the 26-bit rule's edge),
    /// the edges of the range handed to zmij and the tie found when it was written.
    #[test]
    fn debug_form_is_debug() {
        let mut rng = ChaCha8Rng::seed_from_u64(16);
        let mut values = vec![
            0.0,
            1e-4,
            1e16,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            5e-324,
            1.0,
            0.1,
            1.0 / 3.0,
            1234567890123456.0,
            9_007_199_254_740_993.0,
            f64::from_bits(0x42d2_faf4_efed_f688), // 83476241954778.125 exactly: a tie
        ];
        for e in [1e-5_f64, 1e-4, 1e15, 1e16] {
            values.extend([e.next_down(), e.next_up(), -e.next_down(), -e]);
        }
        for _ in 0..100_000 {
            let v = f64::from_bits(rng.next_u64());
            values.push(v);
            let decade = (rng.next_u64() % 27) as i32 - 8;
            let m = 1.0 + (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 9.0;
            values.push(m * 10f64.powi(decade));
            // Short binary fractions N/2^k, where the ties live (k ≤ 22 takes `{:?}`).
            let k = (rng.next_u64() % 41) as i32;
            let n = (rng.next_u64() >> (11 + rng.next_u64() % 40)) as f64;
            values.push(n * 2f64.powi(-k));
            // Integers to ±1e16, and small values N/2^k below 1e-4 with k up to 40 (the
            // itoa and the small-value classes, and the 26-bit rule's edge).
            let i = (rng.next_u64() >> (10 + rng.next_u64() % 54)) as f64;
            values.push(if rng.next_u64() % 2 == 0 { i } else { -i });
            let k = 14 + (rng.next_u64() % 27) as i32;
            let n = (rng.next_u64() >> (64 - (k - 13).min(53))) as f64;
            values.push(n * 2f64.powi(-k));
            values.push(-(n + 1.0) * 2f64.powi(-k - 1));
            // Exact expansions of 15 and 16 digits, N·5^k near 10^15 (`short_fraction`'s
            // edge), N odd, k ≤ 22.
            let k = 1 + (rng.next_u64() % 22) as i32;
            let spread = 0.8 + 0.4 * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let n = ((1e15 / 5f64.powi(k) * spread) as u64 | 1) as f64;
            values.extend([n * 2f64.powi(-k), -n * 2f64.powi(-k)]);
        }
        let mut out = Vec::new();
        for v in values.into_iter().filter(|v| v.is_finite()) {
            out.clear();
            debug_form(&mut out, v);
            assert_eq!(
                String::from_utf8_lossy(&out),
                format!("{v:?}"),
                "{:#x}",
                v.to_bits()
            );
        }
    }

    #[test]
    fn columns_match_the_csv_cell_for_cell() {
        let g = Grid::parse(
            "[design]\nlead_mm = [0.5, 1.0]\nshaft_mm = [3.0, 6.0]\n",
            Path::new("c.toml"),
        )
        .unwrap();
        let rows = crate::run::evaluate_range(&g, 0..g.len(), 1).unwrap();
        let s = g.schema();
        let cols = columns(s, &rows);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        // Pieces of 1 and 3 rows (the last one partial), and one piece of all.
        for piece in [1, 3, COLUMN_PIECE] {
            assert_eq!(
                format!("{:?}", pool.install(|| columns_in_pieces(s, &rows, piece))),
                format!("{cols:?}"),
                "pieces of {piece}: the columns bit for bit (Debug: shortest round trip)"
            );
        }
        let names: Vec<String> = cols.iter().map(|(n, _)| n.clone()).collect();
        assert_eq!(names, header(s));
        let mut text = header_line(s);
        for r in &rows {
            write_row(s, r, &mut text);
        }
        let mut rd = ::csv::Reader::from_reader(text.as_slice());
        for (i, rec) in rd.records().enumerate() {
            let rec = rec.unwrap();
            for (j, (_, col)) in cols.iter().enumerate() {
                let cell = &rec[j];
                match col {
                    Column::Index(v) => assert_eq!(v[i].to_string(), cell),
                    Column::Text(v) => assert_eq!(v[i], cell),
                    Column::Float(v) if cell.is_empty() => assert!(v[i].is_nan()),
                    Column::Float(v) => {
                        assert_eq!(v[i].to_bits(), cell.parse::<f64>().unwrap().to_bits());
                    }
                }
            }
        }
    }

    /// Cells with edge cases — zeros of both signs, subnormals, the ends of the plain range,
    /// exponents of one to three digits, integers, a tie, non-finite and missing values,
    /// reasons with commas, quotes, line breaks and non-ASCII text, an empty list, fewer
    /// values than variables — written byte for byte as before issue 16's round eleven: the
    /// expected texts were printed by that build's `num` and `write_row` (546d58e).
    #[test]
    fn edge_cases_are_written_as_before() {
        let cells: [(u64, &str); 28] = [
            (0x8000_0000_0000_0000, ",0.0"),
            (0x0000_0000_0000_0000, ",0.0"),
            (0x0000_0000_0000_0001, ",5e-324"),
            (0x8010_0000_0000_0000, ",-2.2250738585072014e-308"),
            (0x01a5_6e1f_c2f8_f359, ",1e-300"),
            (0x3eb9_2a73_7110_e454, ",1.5e-6"),
            (0xbe7a_d7f2_9abc_af48, ",-1e-7"),
            (0x3ee9_e3ab_e16f_c70d, ",1.2345e-5"),
            (0xbf19_e409_3410_a958, ",-9.87654321e-5"),
            (0x3ee4_f8b5_88e3_68f1, ",1e-5"),
            (0x3f1a_36e2_eb1c_432d, ",0.0001"),
            (0x3fb9_9999_9999_999a, ",0.1"),
            (0x3fd5_5555_5555_5555, ",0.3333333333333333"),
            (0xc002_0000_0000_0000, ",-2.25"),
            (0x4008_0000_0000_0000, ",3.0"),
            (0xc045_0000_0000_0000, ",-42.0"),
            (0x430c_6bf5_2634_0000, ",1000000000000000.0"),
            (0x4341_c379_37e0_8000, ",1e16"),
            (0xffef_ffff_ffff_ffff, ",-1.7976931348623157e308"),
            (0x42d2_faf4_efed_f688, ",83476241954778.13"),
            (0x4311_8b54_f22a_eb00, ",1234567890123456.0"),
            (0x3e10_0000_0000_0000, ",9.313225746154785e-10"),
            (0x40fe_240c_9fbe_76c9, ",123456.789"),
            (0xc480_f0cf_064d_d592, ",-1e22"),
            (0x44df_e185_ca57_c517, ",6.02214076e23"),
            (0x7ff8_0000_0000_0000, ","),
            (0x7ff0_0000_0000_0000, ","),
            (0xfff0_0000_0000_0000, ","),
        ];
        for (bits, want) in cells {
            let mut out = Vec::new();
            num(&mut out, Some(f64::from_bits(bits)));
            assert_eq!(String::from_utf8(out).unwrap(), want, "{bits:#x}");
        }
        let mut out = Vec::new();
        num(&mut out, None);
        assert_eq!(out, b",");

        let g = Grid::parse(
            "[design]\nlead_mm = [0.5, 1.0]\nshaft_mm = [3.0, 6.0]\n",
            Path::new("c.toml"),
        )
        .unwrap();
        let s = g.schema();
        let mut row = crate::run::evaluate_range(&g, 0..1, 1).unwrap().remove(0);
        row.sizing = None;
        row.sizing_at = Vec::new();
        row.metrics.iter_mut().for_each(|m| *m = None);
        row.objectives = None;
        // Every output cell empty: the row ends in one comma per output.
        let tail = ",".repeat(s.layout().refs().len()) + "\n";
        for (index, values, status, reasons, want) in [
            (
                u64::MAX,
                vec![-0.0, 1e-7],
                Status::Rejected,
                vec![
                    "plain",
                    "with, comma",
                    "a \"quote\"",
                    "line\nbreak\r\n",
                    "ünïcode ✓",
                ],
                "18446744073709551615,0.0,1e-7,rejected,\"plain; with, comma; a \"\"quote\"\"; \
                 line break  ; ünïcode ✓\"",
            ),
            (
                0,
                vec![2.5],
                Status::Infeasible,
                vec!["a = 1 (must be <= 0.5)", "b"],
                "0,2.5,,infeasible,a = 1 (must be <= 0.5); b",
            ),
            (7, vec![], Status::Ok, vec![], "7,,,ok,"),
            (
                8,
                vec![1.0, 2.0],
                Status::Error,
                vec!["\"", ""],
                "8,1.0,2.0,error,\"\"\"; \"",
            ),
        ] {
            row.index = index;
            row.values = values;
            row.status = status;
            row.reasons = reasons.into_iter().map(str::to_owned).collect();
            let mut out = Vec::new();
            write_row(s, &row, &mut out);
            assert_eq!(String::from_utf8(out).unwrap(), format!("{want}{tail}"));
        }
    }
}
