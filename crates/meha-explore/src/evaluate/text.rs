//! The text of a reason: a value in 6 significant digits ([`Short`]), and no NaN or inf in
//! any message ([`finite_text`]).

use std::fmt;

/// Replace the words `NaN`, `inf`, `-inf` in a message (e.g. a simulation error's value)
/// by `non-finite`: no output file ever holds a NaN or inf.
pub fn finite_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let w = word.trim_start_matches(['-', '+']);
        if w.eq_ignore_ascii_case("nan") || w.eq_ignore_ascii_case("inf") {
            out.push_str("non-finite");
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in s.chars() {
        if c.is_alphanumeric() || c == '-' || c == '+' || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// A value in a reason: 6 significant digits, `undefined` when not finite.
pub fn short(v: f64) -> String {
    Short(v).to_string()
}

/// [`short`] as a `Display` that writes into the reason's own text: `v` rounded to 6
/// significant digits (`{v:.5e}`, exact decimal rounding) and written as `{}` writes the `f64`
/// nearest to that decimal, i.e. the decimal itself (a decimal of at most 6 digits is the
/// shortest text of its nearest `f64`: any shorter one is ≥ 1e-6 away, far beyond half an
/// ulp), in plain notation without trailing zeros. So the digits are respelled here instead
/// of parsed and formatted again (round nine: two strings and ≈ 900 instructions per value; a
/// grid's infeasible designs write two values per violated limit). Outside 1e-300…1e300
/// (where the argument's margin shrinks) the value is parsed and formatted as before.
///
/// Since issue 16's round eleven the six digits come from the shortest round-trip digits D
/// of `v` (zmij, ≈ 120 instructions) instead of `{v:.5e}` (≈ 1 000), wherever rounding D
/// to 6 digits is rounding `v` itself (`six_from_shortest`); elsewhere from `{v:.5e}`.
pub struct Short(pub f64);

impl Short {
    /// Append the text to `out`: what `Display` writes, without the formatting machinery (a
    /// reason built by `push_str` instead of `format!`: ≈ 1 400 instructions fewer a reason).
    pub fn push_to(&self, out: &mut String) {
        self.spell(&mut |s| out.push_str(s));
    }

    /// The text, piece by piece, into `put` (`Display` and [`Short::push_to`] alike).
    fn spell(&self, put: &mut impl FnMut(&str)) {
        let v = self.0;
        if !v.is_finite() {
            return put("undefined");
        }
        // A whole number below 2^53 of at most 6 significant digits (a reason's limits:
        // 4000, 680, 30000000) is its own 6-digit rounding, and `{}` writes it without a
        // fraction: its integer's digits (issue 16, round twelve).
        if v.fract() == 0.0 && v.abs() < 9_007_199_254_740_992.0 && v != 0.0 {
            let mut buf = itoa::Buffer::new();
            let text = buf.format(v as i64);
            let digits = text.trim_start_matches('-').trim_end_matches('0').len();
            if digits <= 6 {
                return put(text);
            }
        }
        let six = if (1e-300..1e300).contains(&v.abs()) {
            six_from_shortest(v).or_else(|| six_exactly(v))
        } else {
            None
        };
        let Some((digits, exp)) = six else {
            let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
            return put(&r.to_string());
        };
        let len = digits.iter().rposition(|&d| d != b'0').map_or(1, |i| i + 1);
        // ASCII digits.
        let digits = std::str::from_utf8(&digits[..len]).unwrap_or("0");
        // `{}` of -0.0 is `-0`, but a nonzero value never rounds to zero here.
        if v < 0.0 {
            put("-");
        }
        if exp >= 0 {
            let int = exp as usize + 1;
            if len <= int {
                put(digits);
                (len..int).for_each(|_| put("0"));
            } else {
                put(&digits[..int]);
                put(".");
                put(&digits[int..]);
            }
        } else {
            put("0.");
            (0..(-exp - 1)).for_each(|_| put("0"));
            put(digits);
        }
    }
}

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut result = Ok(());
        self.spell(&mut |s| {
            if result.is_ok() {
                result = f.write_str(s);
            }
        });
        result
    }
}

/// The 6 significant digits of nonzero, finite `v` rounded exactly (what `{v:.5e}` writes)
/// and the decimal exponent of the first, read off the shortest round-trip digits D of `v`
/// (zmij's: the fewest digits that read back as `v`, the closest to `v` of those); `None`
/// where that is not sure: D of 7 digits ending in 5.
///
/// Rounding D to 6 digits rounds `v` whenever no rounding boundary B (a 7-digit decimal
/// ending in 5) lies between `v` and D, both included. Every number between them reads back
/// as `v` (D does, and the numbers that do form an interval around `v`). So with D of 8 or
/// more digits, such a B would be a shorter text of `v` than D; with 7 digits not ending in 5,
/// one as short and closer to `v` than D (or D itself); with at most 6 digits, D is on the
/// 6-digit grid and `v` within half an ulp (≈ 1e-16 relative) of it, far inside the grid's
/// half spacing (≥ 5e-7 relative). Only a D of 7 digits ending in 5 can itself be B:
/// `v` just below or above it rounds down or up, which D does not tell.
fn six_from_shortest(v: f64) -> Option<([u8; 6], i32)> {
    let mut buf = zmij::Buffer::new();
    let s = buf.format_finite(v.abs()).as_bytes();
    // `ddd.ddd`, `0.000ddd` or `d.ddde±XX`.
    let (mantissa, e10) = match s.iter().position(|&b| b == b'e') {
        Some(i) => (
            &s[..i],
            std::str::from_utf8(&s[i + 1..]).ok()?.parse().ok()?,
        ),
        None => (s, 0_i32),
    };
    let point = mantissa
        .iter()
        .position(|&b| b == b'.')
        .unwrap_or(mantissa.len());
    let mut all = [0u8; 32];
    let mut n = 0;
    for &b in mantissa.iter().filter(|&&b| b != b'.') {
        *all.get_mut(n)? = b;
        n += 1;
    }
    let lead = all[..n].iter().position(|&b| b != b'0')?;
    let end = all[..n].iter().rposition(|&b| b != b'0')? + 1;
    let sig = &all[lead..end];
    let mut exp = point as i32 - 1 - lead as i32 + e10;
    if sig.len() == 7 && sig[6] == b'5' {
        return None;
    }
    let mut six = [b'0'; 6];
    let kept = sig.len().min(6);
    six[..kept].copy_from_slice(&sig[..kept]);
    if sig.len() > 6 && sig[6] >= b'5' {
        // Round up: …x9 → …(x+1)0; 999999 → 100000 one decade up.
        let mut i = 5;
        loop {
            if six[i] == b'9' {
                six[i] = b'0';
                if i == 0 {
                    six[0] = b'1';
                    exp += 1;
                    break;
                }
                i -= 1;
            } else {
                six[i] += 1;
                break;
            }
        }
    }
    Some((six, exp))
}

/// The 6 significant digits of nonzero, finite `v` and the exponent of the first, from
/// `{v:.5e}` (exact decimal rounding).
fn six_exactly(v: f64) -> Option<([u8; 6], i32)> {
    use std::io::Write as _;
    let mut buf = [0u8; 32];
    let mut c = std::io::Cursor::new(&mut buf[..]);
    write!(c, "{:.5e}", v.abs()).ok()?;
    let n = c.position() as usize;
    // `d.dddddeX`: six digits and the exponent.
    let text = &buf[..n];
    let e = text.iter().position(|&b| b == b'e')?;
    let exp: i32 = std::str::from_utf8(&text[e + 1..]).ok()?.parse().ok()?;
    let mut digits = [0u8; 6];
    digits[0] = text[0];
    digits[1..].copy_from_slice(&text[2..7]);
    Some((digits, exp))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Short` writes what the old two-string form wrote (`{v:.5e}` parsed, then `{}`), on
    /// random bit patterns, every decade from 1e-12 to 1e12, integers, values at the
    /// 6-digit rounding's edges (…5 exactly and one ulp either side, 999 999.5) and zeros.
    #[test]
    fn short_is_the_rounded_value_written_plainly() {
        use rand_chacha::rand_core::{RngCore, SeedableRng};
        let old = |v: f64| -> String {
            if v.is_finite() {
                let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
                format!("{r}")
            } else {
                "undefined".to_owned()
            }
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let mut values = vec![
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            1200.0,
            2367.5,
            42_362_700.0,
            999_999.5,
            9.999995,
            -9.999_995e-3,
            1e-300,
            1e300,
            f64::MAX,
            5e-324,
        ];
        for _ in 0..100_000 {
            values.push(f64::from_bits(rng.next_u64()));
            let decade = (rng.next_u64() % 25) as i32 - 12;
            let m = 1.0 + (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 9.0;
            let v = m * 10f64.powi(decade);
            values.push(if rng.next_u64() % 2 == 0 { v } else { -v });
            let i = (rng.next_u64() >> (10 + rng.next_u64() % 54)) as f64;
            values.push(i);
            // A 7-digit decimal ending in 5: the rounding's tie, and its neighbours.
            let t = ((rng.next_u64() % 9_000_000 + 1_000_000) / 10 * 10 + 5) as f64
                * 10f64.powi(decade - 6);
            values.extend([t, t.next_up(), t.next_down()]);
        }
        // Short decimals of 1 to 9 digits (their shortest text is mostly themselves): every
        // branch of `six_from_shortest`, the 7-digit ones ending in 5 included.
        for _ in 0..100_000 {
            let digits = 1 + (rng.next_u64() % 9) as u32;
            let m = rng.next_u64() % 10u64.pow(digits);
            let e = (rng.next_u64() % 41) as i32 - 20;
            let v: f64 = format!("{m}e{e}").parse().unwrap();
            values.push(if rng.next_u64() % 2 == 0 { v } else { -v });
        }
        for v in values {
            let want = old(v);
            assert_eq!(Short(v).to_string(), want, "{:#x}", v.to_bits());
            let mut pushed = "x = ".to_owned();
            Short(v).push_to(&mut pushed);
            assert_eq!(pushed, format!("x = {want}"), "{:#x}", v.to_bits());
        }
    }
}
