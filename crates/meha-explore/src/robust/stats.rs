//! The statistics of robust.csv: percentiles of a sample and the grouping of failure
//! reasons.

/// The `p`-quantile (`p` in [0, 1]) of `sorted` (ascending, finite, non-empty) by linear
/// interpolation between order statistics — the "type 7" definition of Hyndman & Fan
/// (1996), numpy's and R's default: `h = (n − 1)p`, `x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋ + 1] − x[⌊h⌋])`.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let i = h.floor() as usize;
    let frac = h - h.floor();
    match sorted.get(i + 1) {
        Some(&next) if frac > 0.0 => sorted[i] + frac * (next - sorted[i]),
        _ => sorted[i],
    }
}

/// What a reason is about, without its value: `cold_active_damped_phase_lag_deg = 52.1
/// (must be <= 45)` → `cold_active_damped_phase_lag_deg (must be <= 45)`; `invalid design:
/// [design] input_kinetic_friction_n = 130.2: kinetic …` → `invalid design: [design]
/// input_kinetic_friction_n`; a reason without ` = ` up to its first `:` after a word.
pub fn reason_key(reason: &str) -> String {
    if let Some((name, rest)) = reason.split_once(" = ") {
        match rest.find(" (must be ") {
            Some(i) => format!("{name}{}", &rest[i..]),
            None => name.to_owned(),
        }
    } else {
        reason
            .split_once(": ")
            .map_or_else(|| reason.to_owned(), |(a, _)| a.to_owned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_numpy_and_keys_drop_values() {
        // numpy.percentile([1, 2, 3, 4, 10], [5, 50, 95]) = [1.2, 3.0, 8.8].
        let x = [1.0, 2.0, 3.0, 4.0, 10.0];
        for (p, want) in [(0.05, 1.2), (0.5, 3.0), (0.95, 8.8)] {
            assert!((quantile(&x, p) - want).abs() < 1e-12, "{p}");
        }
        assert_eq!(quantile(&[7.0], 0.95).to_bits(), 7.0f64.to_bits());
        assert_eq!(
            reason_key("cold_active_damped_phase_lag_deg = 52.1 (must be <= 45)"),
            "cold_active_damped_phase_lag_deg (must be <= 45)"
        );
        assert_eq!(
            reason_key(
                "invalid design: [design] input_kinetic_friction_n = 130.2: kinetic friction \
                 must not exceed static friction input_static_friction_n = 128"
            ),
            "invalid design: [design] input_kinetic_friction_n"
        );
        assert_eq!(
            reason_key("active-damped: simulation diverged at t = 0.1 s"),
            "active-damped: simulation diverged at t"
        );
    }
}
