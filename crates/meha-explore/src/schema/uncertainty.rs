//! `[uncertainty]`: the spread of parameters a manufactured actuator has, for the Monte Carlo
//! of `meha-explore robust` ([`crate::robust`]).
//!
//! ```toml
//! [uncertainty]
//! samples = 200                  # default 100, [1, 1000000]
//! seed = 1                       # default 0
//! input_static_friction_n = { normal = 0.3, relative = true, shared = "friction" }
//! input_kinetic_friction_n = { normal = 0.3, relative = true, shared = "friction" }
//! resistance_ohm = { uniform = [-0.05, 0.05], relative = true }
//! bulk_modulus_pa = { normal = 2e8 }
//! ```
//!
//! Every distribution is a perturbation of the design's own value x (so a key may be a
//! variable of the grid): `normal = σ` draws x + σz (absolute, σ in the key's unit) or
//! x(1 + σz) with `relative = true`, z standard normal; `uniform = [a, b]` draws x + u or
//! x(1 + u), u uniform in [a, b]. Parameters with the same `shared` name use one draw per
//! sample (perfectly correlated: e.g. static and kinetic friction scaled together keep
//! kinetic ≤ static). Keys are named as in `[conditions]` (bare, or `section.key`).

use super::parameter::parameters;
use super::source::{Source, hint, number, type_name};
use crate::error::ConfigError;
use meha_core::params::FieldSpec;
use toml::de::{DeTable, DeValue};

/// Default number of samples per design.
pub const DEFAULT_SAMPLES: u64 = 100;
/// Largest number of samples per design.
pub const MAX_SAMPLES: u64 = 1_000_000;

/// The distribution of one parameter's perturbation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with mean 0 and standard deviation `sigma` (≥ 0).
    Normal {
        /// σ, in the key's unit (absolute) or as a fraction (relative).
        sigma: f64,
    },
    /// Uniform in `[min, max]`.
    Uniform {
        /// Lower bound (in the key's unit, or a fraction when relative; above −1 then).
        min: f64,
        /// Upper bound (≥ `min`).
        max: f64,
    },
}

impl Distribution {
    /// `"normal"` or `"uniform"`.
    pub const fn name(self) -> &'static str {
        match self {
            Distribution::Normal { .. } => "normal",
            Distribution::Uniform { .. } => "uniform",
        }
    }
}

/// One uncertain parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertain {
    /// Config section (`design`).
    pub section: &'static str,
    /// The field (key and allowed range).
    pub field: &'static FieldSpec,
    /// Its perturbation.
    pub distribution: Distribution,
    /// Relative (x(1 + d)) rather than absolute (x + d).
    pub relative: bool,
    /// Name of the draw it shares with other parameters (`None`: its own draw).
    pub shared: Option<String>,
    /// Line of the key.
    pub line: usize,
}

impl Uncertain {
    /// `section.key`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.section, self.field.key)
    }

    /// The name of its draw: the `shared` name, else `section.key`.
    pub fn draw(&self) -> String {
        self.shared.clone().unwrap_or_else(|| self.name())
    }
}

/// The `[uncertainty]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// Samples per design.
    pub samples: u64,
    /// Seed of the samples' random numbers.
    pub seed: u64,
    /// The uncertain parameters, in canonical key order (may be empty: every sample is the
    /// nominal design).
    pub parameters: Vec<Uncertain>,
    /// Line of the section header.
    pub line: usize,
}

/// `[uncertainty]`.
pub(crate) fn uncertainty(
    src: &Source<'_>,
    table: &DeTable<'_>,
    at: usize,
) -> Result<Uncertainty, ConfigError> {
    const SETTINGS: [&str; 2] = ["samples", "seed"];
    let settings = src.settings("[uncertainty]", table, &SETTINGS);
    let samples = settings
        .whole("samples", 1, MAX_SAMPLES as i64)?
        .map_or(DEFAULT_SAMPLES, |x| x as u64);
    let seed = settings.whole("seed", 0, i64::MAX)?.map_or(0, |x| x as u64);
    let mut list = Vec::new();
    for p in parameters(src, "[uncertainty]", table, &SETTINGS)? {
        let (k, v) = p.entry;
        let kat = k.span().start;
        let key = format!("[uncertainty] {}", p.field.key);
        let shown = Some(src.shown(v.span()));
        let usage = "expected { normal = σ } or { uniform = [min, max] } (optional relative = \
                     true, shared = \"name\")";
        let DeValue::Table(d) = v.get_ref() else {
            return Err(src.err(
                kat,
                key,
                shown,
                format!("{usage}, found {}", type_name(v.get_ref())),
            ));
        };
        let (mut normal, mut uniform, mut relative, mut shared) = (None, None, false, None);
        for (dk, dv) in super::source::entries(d) {
            let name = dk.get_ref().as_ref();
            let dat = dk.span().start;
            let sub = format!("{key}.{name}");
            let dshown = Some(src.shown(dv.span()));
            match name {
                "normal" => {
                    let sigma = number(dv.get_ref()).filter(|x| x.is_finite());
                    match sigma {
                        Some(s) if s >= 0.0 => normal = Some(s + 0.0),
                        Some(_) => {
                            return Err(src.err(
                                dat,
                                sub,
                                dshown,
                                "σ must be >= 0 (allowed [0, ∞), in the key's unit, or a \
                                 fraction with relative = true)",
                            ));
                        }
                        None => {
                            return Err(src.err(
                                dat,
                                sub,
                                dshown,
                                "σ must be a finite number >= 0",
                            ));
                        }
                    }
                }
                "uniform" => {
                    let bounds = match dv.get_ref() {
                        DeValue::Array(a) if a.len() == 2 => {
                            let lo = number(a[0].get_ref()).filter(|x| x.is_finite());
                            let hi = number(a[1].get_ref()).filter(|x| x.is_finite());
                            lo.zip(hi)
                        }
                        _ => None,
                    };
                    let Some((lo, hi)) = bounds else {
                        return Err(src.err(
                            dat,
                            sub,
                            dshown,
                            "expected [min, max], two finite numbers",
                        ));
                    };
                    if lo > hi {
                        return Err(src.err(
                            dat,
                            sub,
                            dshown,
                            format!("min {lo} is above max {hi} (allowed min <= max)"),
                        ));
                    }
                    uniform = Some((lo + 0.0, hi + 0.0));
                }
                "relative" => match dv.get_ref() {
                    DeValue::Boolean(b) => relative = *b,
                    other => {
                        return Err(src.err(
                            dat,
                            sub,
                            dshown,
                            format!("expected true or false, found {}", type_name(other)),
                        ));
                    }
                },
                "shared" => match dv.get_ref() {
                    DeValue::String(s) if !s.is_empty() => shared = Some(s.to_string()),
                    _ => {
                        return Err(src.err(
                            dat,
                            sub,
                            dshown,
                            "expected the name of a shared draw (a non-empty string)",
                        ));
                    }
                },
                other => {
                    return Err(src.err(
                        dat,
                        sub,
                        None,
                        format!(
                            "unknown key{} ({usage})",
                            hint(other, ["normal", "uniform", "relative", "shared"])
                        ),
                    ));
                }
            }
        }
        let distribution = match (normal, uniform) {
            (Some(sigma), None) => Distribution::Normal { sigma },
            (None, Some((min, max))) => {
                if relative && min <= -1.0 {
                    return Err(src.err(
                        kat,
                        key,
                        shown,
                        format!(
                            "a relative uniform draw multiplies by 1 + u: min {min} must be \
                             above -1 (allowed (-1, max])"
                        ),
                    ));
                }
                Distribution::Uniform { min, max }
            }
            (Some(_), Some(_)) => {
                return Err(src.err(kat, key, shown, "give `normal` or `uniform`, not both"));
            }
            (None, None) => return Err(src.err(kat, key, shown, usage)),
        };
        list.push(Uncertain {
            section: p.section,
            field: p.field,
            distribution,
            relative,
            shared,
            line: src.line(kat),
        });
    }
    // One draw per shared name: its parameters must draw alike (all normal or all uniform).
    for (i, p) in list.iter().enumerate() {
        let Some(name) = &p.shared else { continue };
        if let Some(q) = list[..i].iter().find(|q| q.shared.as_ref() == Some(name))
            && q.distribution.name() != p.distribution.name()
        {
            return Err(src.err(
                src.line_start(p.line),
                format!("[uncertainty] {}", p.field.key),
                Some(format!("shared = \"{name}\"")),
                format!(
                    "a shared draw is one {} number per sample: {} is {}, {} is {}",
                    q.distribution.name(),
                    q.field.key,
                    q.distribution.name(),
                    p.field.key,
                    p.distribution.name()
                ),
            ));
        }
    }
    Ok(Uncertainty {
        samples,
        seed,
        parameters: list,
        line: src.line(at),
    })
}

#[cfg(test)]
mod tests {
    use crate::schema::{Distribution, Schema};
    use std::path::Path;

    fn parse(text: &str) -> Result<Schema, crate::ConfigError> {
        Schema::parse(text, Path::new("u.toml"))
    }

    #[test]
    fn parameters_distributions_and_defaults() {
        let s = parse(
            "[uncertainty]\nseed = 7\nresistance_ohm = { uniform = [-0.05, 0.05], relative = \
             true }\ninput_static_friction_n = { normal = 0.2, relative = true, shared = \"f\" }\n\
             input_kinetic_friction_n = { normal = 0.2, relative = true, shared = \"f\" }\n\
             load.inertia_kg_m2 = { normal = 0.001 }\n",
        )
        .unwrap();
        let u = s.uncertainty().unwrap();
        assert_eq!((u.samples, u.seed), (super::DEFAULT_SAMPLES, 7));
        let names: Vec<String> = u.parameters.iter().map(super::Uncertain::name).collect();
        assert_eq!(
            names,
            [
                "design.input_static_friction_n",
                "design.input_kinetic_friction_n",
                "motor.resistance_ohm",
                "load.inertia_kg_m2"
            ]
        );
        assert_eq!(u.parameters[0].draw(), "f");
        assert_eq!(
            u.parameters[2].distribution,
            Distribution::Uniform {
                min: -0.05,
                max: 0.05
            }
        );
        assert!(
            parse("[uncertainty]\n")
                .unwrap()
                .uncertainty()
                .unwrap()
                .parameters
                .is_empty()
        );
        // A key absent by default has a value once a condition sets it.
        parse(
            "[conditions]\ntemperature_c = [20]\n[uncertainty]\ntemperature_c = { normal = 2 }\n",
        )
        .unwrap();
    }

    #[test]
    fn bad_uncertainty_names_file_line_key_value_and_range() {
        let cases: &[(&str, &[&str])] = &[
            (
                "[uncertainty]\nresistance_ohm = { normal = -0.1 }\n",
                &[
                    "u.toml:2",
                    "resistance_ohm.normal = -0.1",
                    "σ must be >= 0",
                    "[0, ∞)",
                ],
            ),
            (
                "[uncertainty]\nresistance_ohm = { uniform = [0.1, -0.1] }\n",
                &[
                    "u.toml:2",
                    "uniform = [0.1, -0.1]",
                    "min 0.1 is above max -0.1",
                ],
            ),
            (
                "[uncertainty]\nresistence_ohm = { normal = 0.1 }\n",
                &["u.toml:2", "unknown key", "did you mean `resistance_ohm`"],
            ),
            (
                "[uncertainty]\nresistance_ohm = { normel = 0.1 }\n",
                &["u.toml:2", "did you mean `normal`"],
            ),
            (
                "[uncertainty]\nresistance_ohm = 0.1\n",
                &["u.toml:2", "{ normal = σ }", "found a float"],
            ),
            (
                "[uncertainty]\nresistance_ohm = { normal = 0.1, uniform = [0, 1] }\n",
                &["not both"],
            ),
            (
                "[uncertainty]\nresistance_ohm = { uniform = [-1.5, 0.1], relative = true }\n",
                &["u.toml:2", "above -1"],
            ),
            (
                "[uncertainty]\nsamples = 0\n",
                &["u.toml:2", "samples = 0", "[1, 1000000]"],
            ),
            (
                "[uncertainty]\ntemperature_c = { normal = 2 }\n",
                &["u.toml:2", "no value to perturb"],
            ),
            (
                "[uncertainty]\ninput_static_friction_n = { normal = 0.1, shared = \"f\" }\n\
                 input_kinetic_friction_n = { uniform = [0, 1], shared = \"f\" }\n",
                &["u.toml:3", "shared draw"],
            ),
        ];
        for (text, wants) in cases {
            let m = parse(text).unwrap_err().to_string();
            for w in *wants {
                assert!(m.contains(w), "{text:?}: {m:?} lacks {w:?}");
            }
        }
    }
}
