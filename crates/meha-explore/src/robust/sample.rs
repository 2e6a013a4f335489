//! The samples of `[uncertainty]`: sample `s` is a [`Perturbation`] drawn from its own
//! ChaCha8 stream `(seed, s)` — counter-based, so a sample does not depend on how many were
//! drawn before it, on the design it perturbs, on threads or on the order of evaluation.
//!
//! Within a sample, one number is drawn per **draw** (a parameter's own, or a `shared` name)
//! in the order the draws first appear among the parameters (canonical key order): a uniform
//! `u ∈ [0, 1)` from the stream's raw 64-bit words (53 bits), a standard normal by
//! Box–Muller from two of them, `z = √(−2 ln(1 − u₁)) cos(2π u₂)`. A parameter's change is
//! `σz` (normal) or `min + (max − min)u` (uniform), applied as `x + d` or `x(1 + d)`.
//! Every design is perturbed by the same samples (common random numbers): differences of
//! yield between designs are differences of the designs, not of their draws.

use crate::perturb::{Change, Perturbation};
use crate::schema::{Distribution, Uncertainty};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Uniform in `[0, 1)` from 53 random bits.
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Sample `s` of `u` (seed `seed`).
pub fn sample(u: &Uncertainty, seed: u64, s: u64) -> Perturbation {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(s);
    // One number per draw, in order of first appearance.
    let mut draws: Vec<(String, f64)> = Vec::new();
    let changes = u
        .parameters
        .iter()
        .map(|p| {
            let name = p.draw();
            let x = if let Some(&(_, x)) = draws.iter().find(|(n, _)| *n == name) {
                x
            } else {
                let x = match p.distribution {
                    Distribution::Normal { .. } => {
                        let (u1, u2) = (uniform(&mut rng), uniform(&mut rng));
                        (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
                    }
                    Distribution::Uniform { .. } => uniform(&mut rng),
                };
                draws.push((name, x));
                x
            };
            let delta = match p.distribution {
                Distribution::Normal { sigma } => sigma * x,
                Distribution::Uniform { min, max } => min + (max - min) * x,
            };
            Change {
                section: p.section,
                key: p.field.key,
                delta,
                relative: p.relative,
            }
        })
        .collect();
    Perturbation { changes }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::Schema;
    use std::path::Path;

    fn uncertainty(text: &str) -> Uncertainty {
        Schema::parse(text, Path::new("u.toml"))
            .unwrap()
            .uncertainty()
            .unwrap()
            .clone()
    }

    #[test]
    fn samples_are_reproducible_shared_and_distributed_as_declared() {
        let u = uncertainty(
            "[uncertainty]\ninput_static_friction_n = { normal = 0.2, relative = true, \
             shared = \"f\" }\ninput_kinetic_friction_n = { normal = 0.2, relative = true, \
             shared = \"f\" }\nresistance_ohm = { uniform = [-1, 3] }\n",
        );
        assert_eq!(sample(&u, 5, 17), sample(&u, 5, 17));
        assert_ne!(sample(&u, 5, 17), sample(&u, 5, 18));
        assert_ne!(sample(&u, 5, 17), sample(&u, 6, 17));
        let n = 20_000;
        let (mut sum, mut sq) = (0.0, 0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut below = 0;
        for s in 0..n {
            let p = sample(&u, 5, s);
            let [st, ki, r] = &p.changes[..] else {
                panic!()
            };
            // One shared draw: both friction changes are the same number.
            assert_eq!(st.delta.to_bits(), ki.delta.to_bits());
            sum += st.delta;
            sq += st.delta * st.delta;
            lo = lo.min(r.delta);
            hi = hi.max(r.delta);
            below += usize::from(r.delta < 0.0);
        }
        let nf = n as f64;
        let (mean, sd) = (sum / nf, (sq / nf - (sum / nf).powi(2)).sqrt());
        // Mean 0 and σ 0.2: the standard errors are 0.2/√n = 0.0014 and ≈ 0.2/√(2n) =
        // 0.001; 5 standard errors of slack.
        assert!(mean.abs() < 0.007, "{mean}");
        assert!((sd - 0.2).abs() < 0.005, "{sd}");
        // Uniform on [-1, 3]: inside, nearly reaching both ends, a quarter below zero
        // (binomial σ = √(n·0.25·0.75) = 61 draws; 5σ of slack).
        assert!(
            lo >= -1.0 && hi < 3.0 && lo < -0.99 && hi > 2.99,
            "{lo} {hi}"
        );
        assert!((below as f64 - nf / 4.0).abs() < 306.0, "{below}");
    }
}
