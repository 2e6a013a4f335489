//! The value of a numeric key (`[design]`, `[motor]`, … `[limits]`): one number (fixed), or a
//! **variable** — a list of values, a lattice `{ start, stop, step }` / `{ start, stop, n }`,
//! a continuous range `{ min, max }` or an integer range `{ min, max, integer = true }`.
//! Every number is checked against the key's allowed range ([`FieldSpec::check`]).

use super::source::{Source, hint, number, type_name};
use crate::error::ConfigError;
use crate::search::variable::{lattice_count, lattice_value, round12};
use meha_core::params::FieldSpec;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Most values one list, lattice or integer range may have (a `step` typo must not allocate
/// gigabytes).
pub const MAX_AXIS_VALUES: u64 = 10_000_000;

/// The values a variable may take.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// Discrete values in index order: a list, or a lattice `{ start, stop, n }` expanded.
    /// A grid enumerates them; a search chooses among them.
    Values(Vec<f64>),
    /// The lattice `{ start, stop, step }`: `start + k·step` for `k = 0, 1, …` up to `stop`,
    /// rounded to 12 significant digits — the rule of [`crate::search::Variable::Lattice`]
    /// ([`lattice_count`], [`lattice_value`]), which a search uses as it is.
    Lattice {
        /// First value.
        start: f64,
        /// Last value allowed (included when on the lattice).
        stop: f64,
        /// Spacing, > 0.
        step: f64,
    },
    /// Any real number in `[min, max]` (`{ min, max }`): only a search can use it.
    Continuous {
        /// Lower bound, inclusive.
        min: f64,
        /// Upper bound, inclusive.
        max: f64,
    },
    /// Every whole number in `[min, max]` (`{ min, max, integer = true }`).
    Integer {
        /// Lower bound, inclusive (a whole number).
        min: f64,
        /// Upper bound, inclusive (a whole number).
        max: f64,
    },
}

impl Domain {
    /// The values in index order, when there are finitely many (every domain but
    /// [`Domain::Continuous`]).
    pub fn values(&self) -> Option<Vec<f64>> {
        match self {
            Domain::Values(v) => Some(v.clone()),
            Domain::Lattice { start, stop, step } => Some(
                (0..lattice_count(*start, *stop, *step) as u64)
                    .map(|k| lattice_value(*start, *step, k))
                    .collect(),
            ),
            Domain::Integer { min, max } => {
                Some((0..=(max - min) as u64).map(|i| min + i as f64).collect())
            }
            Domain::Continuous { .. } => None,
        }
    }

    /// The smallest and largest value.
    pub fn bounds(&self) -> (f64, f64) {
        match self {
            Domain::Values(v) => v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                    (lo.min(x), hi.max(x))
                }),
            Domain::Lattice { start, stop, step } => {
                let last = lattice_count(*start, *stop, *step) as u64 - 1;
                (*start, lattice_value(*start, *step, last))
            }
            Domain::Continuous { min, max } | Domain::Integer { min, max } => (*min, *max),
        }
    }
}

/// A key of a numeric section that takes more than one value.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Config section (`design`).
    pub section: &'static str,
    /// Config key with its unit (`lead_mm`); also the CSV column name.
    pub key: &'static str,
    /// The values it may take, in user units.
    pub domain: Domain,
    /// Line of the key in the file.
    pub line: usize,
}

/// What a numeric key holds.
pub(crate) enum KeyValue {
    /// One number.
    Fixed(f64),
    /// A variable.
    Variable(Domain),
}

/// Reads the values of one numeric key.
pub(crate) struct KeyReader<'s, 'a> {
    pub(crate) src: &'s Source<'a>,
    pub(crate) section: &'static str,
    pub(crate) spec: &'static FieldSpec,
    /// Offset of the key (its line is the line of every message).
    pub(crate) at: usize,
}

impl KeyReader<'_, '_> {
    fn key(&self) -> String {
        format!("[{}] {}", self.section, self.spec.key)
    }

    fn err(&self, shown: Option<String>, message: impl Into<String>) -> ConfigError {
        self.src.err(self.at, self.key(), shown, message)
    }

    /// A finite number, or an error naming `key` (the key, or `key.sub`).
    fn finite(
        &self,
        at: usize,
        key: &str,
        v: &Spanned<DeValue<'_>>,
        what: &str,
    ) -> Result<f64, ConfigError> {
        let shown = Some(self.src.shown(v.span()));
        let Some(x) = number(v.get_ref()) else {
            return Err(self.src.err(
                at,
                key,
                shown,
                format!("expected {what}, found {}", type_name(v.get_ref())),
            ));
        };
        if !x.is_finite() {
            return Err(self.src.err(at, key, shown, "must be a finite number"));
        }
        Ok(x)
    }

    /// A number of this key, checked against its allowed range.
    fn field_value(&self, at: usize, v: &Spanned<DeValue<'_>>) -> Result<f64, ConfigError> {
        let key = self.key();
        let x = self.finite(at, &key, v, "a number")?;
        self.spec.check(self.section, x).map_err(|e| {
            let msg = match e {
                meha_core::ParamError::NotInteger { range, .. } => {
                    format!("must be a whole number (allowed {range})")
                }
                meha_core::ParamError::NotFinite { range, .. } => {
                    format!("must be a finite number (allowed {range})")
                }
                meha_core::ParamError::OutOfRange { range, .. } => {
                    format!("outside the allowed range {range}")
                }
                other => other.to_string(),
            };
            self.src
                .err(at, key.clone(), Some(self.src.shown(v.span())), msg)
        })?;
        Ok(x + 0.0)
    }

    /// A model choice (`friction_model = "fixed"`): its index, or an error listing the names.
    fn choice_value(&self, at: usize, v: &Spanned<DeValue<'_>>) -> Result<f64, ConfigError> {
        let allowed = self.spec.range_text();
        let shown = Some(self.src.shown(v.span()));
        let DeValue::String(name) = v.get_ref() else {
            return Err(self
                .src
                .err(at, self.key(), shown, format!("expected a name, {allowed}")));
        };
        self.spec.choice_index(name).ok_or_else(|| {
            let hint = meha_core::params::suggest(name, self.spec.choices.iter().copied())
                .map_or_else(String::new, |s| format!("; did you mean \"{s}\"?"));
            self.src.err(
                at,
                self.key(),
                shown,
                format!("unknown choice{hint} (allowed {allowed})"),
            )
        })
    }

    /// A model choice's value: a name, or a list of names (a variable over the choices).
    fn choices(&self, v: &Spanned<DeValue<'_>>) -> Result<KeyValue, ConfigError> {
        let DeValue::Array(items) = v.get_ref() else {
            return Ok(KeyValue::Fixed(self.choice_value(self.at, v)?));
        };
        if items.is_empty() {
            return Err(self.err(Some("[]".into()), "an axis needs at least one value"));
        }
        let mut out = Vec::with_capacity(items.len());
        for item in items {
            let x = self.choice_value(item.span().start, item)?;
            if out.contains(&x) {
                return Err(self.err(
                    Some(self.src.shown(v.span())),
                    "a variable must not repeat a value (it would evaluate the same design twice)",
                ));
            }
            out.push(x);
        }
        Ok(KeyValue::Variable(Domain::Values(out)))
    }

    /// The value of the key: a number, a list, a lattice or a range (a model choice: a name
    /// or a list of names).
    pub(crate) fn read(&self, v: &Spanned<DeValue<'_>>) -> Result<KeyValue, ConfigError> {
        if !self.spec.choices.is_empty() {
            return self.choices(v);
        }
        let shown = Some(self.src.shown(v.span()));
        match v.get_ref() {
            DeValue::Integer(_) | DeValue::Float(_) => {
                Ok(KeyValue::Fixed(self.field_value(self.at, v)?))
            }
            DeValue::Array(items) => {
                let values = self.list(items)?;
                self.distinct(&values, shown)?;
                Ok(KeyValue::Variable(Domain::Values(values)))
            }
            DeValue::Table(t) => self.table(t, shown),
            other => Err(self.err(
                shown,
                format!(
                    "expected a number, a list of numbers, {{ start, stop, step }}, \
                     {{ start, stop, n }} or {{ min, max }}, found {}",
                    type_name(other)
                ),
            )),
        }
    }

    /// No value twice (a list as written, a lattice after rounding to 12 digits).
    fn distinct(&self, values: &[f64], shown: Option<String>) -> Result<(), ConfigError> {
        let mut seen: Vec<u64> = values.iter().map(|x| x.to_bits()).collect();
        seen.sort_unstable();
        if seen.windows(2).any(|w| w[0] == w[1]) {
            return Err(self.err(
                shown,
                "a variable must not repeat a value (it would evaluate the same design twice)",
            ));
        }
        Ok(())
    }

    fn list(&self, items: &[Spanned<DeValue<'_>>]) -> Result<Vec<f64>, ConfigError> {
        if items.is_empty() {
            return Err(self.err(Some("[]".into()), "an axis needs at least one value"));
        }
        if items.len() as u64 > MAX_AXIS_VALUES {
            return Err(self.err(None, format!("more than {MAX_AXIS_VALUES} values")));
        }
        items
            .iter()
            .map(|item| {
                if number(item.get_ref()).is_none() {
                    return Err(self.src.err(
                        item.span().start,
                        self.key(),
                        Some(self.src.shown(item.span())),
                        format!(
                            "every value of a list must be a number, found {}",
                            type_name(item.get_ref())
                        ),
                    ));
                }
                self.field_value(item.span().start, item)
            })
            .collect()
    }

    /// `{ start, stop, step }`, `{ start, stop, n }`, `{ min, max }` or
    /// `{ min, max, integer = true }`.
    fn table(&self, t: &DeTable<'_>, shown: Option<String>) -> Result<KeyValue, ConfigError> {
        const KEYS: [&str; 7] = ["start", "stop", "step", "n", "min", "max", "integer"];
        let key = self.key();
        let (mut start, mut stop, mut step, mut n) = (None, None, None, None);
        let (mut min, mut max, mut integer) = (None, None, None);
        for (k, val) in super::source::entries(t) {
            let kn = k.get_ref().as_ref();
            let kat = k.span().start;
            let sub = format!("{key}.{kn}");
            match kn {
                "start" => start = Some(self.field_value(kat, val)?),
                "stop" => stop = Some(self.field_value(kat, val)?),
                "min" => min = Some(self.field_value(kat, val)?),
                "max" => max = Some(self.field_value(kat, val)?),
                "step" => step = Some(self.finite(kat, &sub, val, "a number")?),
                "n" => {
                    let x = self.finite(kat, &sub, val, "a whole number")?;
                    if x < 1.0 || x.fract() != 0.0 || x > MAX_AXIS_VALUES as f64 {
                        return Err(self.src.err(
                            kat,
                            sub,
                            Some(self.src.shown(val.span())),
                            format!("n must be a whole number in [1, {MAX_AXIS_VALUES}]"),
                        ));
                    }
                    n = Some(x as u64);
                }
                "integer" => match val.get_ref() {
                    DeValue::Boolean(b) => integer = Some(*b),
                    other => {
                        return Err(self.src.err(
                            kat,
                            sub,
                            Some(self.src.shown(val.span())),
                            format!("expected true or false, found {}", type_name(other)),
                        ));
                    }
                },
                other => {
                    return Err(self.src.err(
                        kat,
                        format!("{key}.{other}"),
                        None,
                        format!(
                            "unknown range key{} (a lattice is {{ start, stop, step }} or \
                             {{ start, stop, n }}; a range to search is {{ min, max }} or \
                             {{ min, max, integer = true }})",
                            hint(other, KEYS)
                        ),
                    ));
                }
            }
        }
        let lattice = start.is_some() || stop.is_some() || step.is_some() || n.is_some();
        let range = min.is_some() || max.is_some() || integer.is_some();
        match (lattice, range) {
            (true, true) => Err(self.err(
                shown,
                "mixes a lattice (start, stop, step / n) with a range to search (min, max, \
                 integer): give one of them",
            )),
            (false, false) => Err(self.err(
                shown,
                "an empty table: give { start, stop, step }, { start, stop, n } or { min, max }",
            )),
            (true, false) => Ok(KeyValue::Variable(
                self.lattice(start, stop, step, n, shown)?,
            )),
            (false, true) => self.range(min, max, integer.unwrap_or(false), shown),
        }
    }

    fn lattice(
        &self,
        start: Option<f64>,
        stop: Option<f64>,
        step: Option<f64>,
        n: Option<u64>,
        shown: Option<String>,
    ) -> Result<Domain, ConfigError> {
        let (Some(start), Some(stop)) = (start, stop) else {
            return Err(self.err(
                shown,
                "a range needs both `start` and `stop` (and `step` or `n`)",
            ));
        };
        if stop < start {
            return Err(self.err(
                shown,
                format!("reversed range: stop {stop} is below start {start}"),
            ));
        }
        let (domain, values) = match (step, n) {
            (Some(_), Some(_)) => {
                return Err(self.err(shown, "give either `step` or `n`, not both"));
            }
            (None, None) => return Err(self.err(shown, "a range needs `step` or `n`")),
            (Some(step), None) => {
                if step <= 0.0 {
                    return Err(self.err(shown, format!("step must be > 0 (got {step})")));
                }
                if lattice_count(start, stop, step) > MAX_AXIS_VALUES as f64 {
                    return Err(self.err(
                        shown,
                        format!(
                            "more than {MAX_AXIS_VALUES} values on one axis (is the step too \
                             small?)"
                        ),
                    ));
                }
                let domain = Domain::Lattice { start, stop, step };
                let values = domain.values().unwrap_or_default();
                (domain, values)
            }
            (None, Some(1)) if stop > start => {
                return Err(self.err(shown, "n = 1 cannot span start..stop (use a single number)"));
            }
            (None, Some(1)) => (Domain::Values(vec![start]), vec![start]),
            (None, Some(_)) if stop <= start => {
                return Err(self.err(
                    shown,
                    format!(
                        "empty range: start = stop = {start} with n = {}",
                        n.unwrap_or(0)
                    ),
                ));
            }
            (None, Some(n)) => {
                let values: Vec<f64> = (0..n)
                    .map(|i| {
                        if i == n - 1 {
                            stop
                        } else {
                            round12(start + (stop - start) * i as f64 / (n - 1) as f64)
                        }
                    })
                    .collect();
                (Domain::Values(values.clone()), values)
            }
        };
        for &x in &values {
            self.spec
                .check(self.section, x)
                .map_err(|e| self.err(shown.clone(), format!("value {x} of the range: {e}")))?;
        }
        self.distinct(&values, shown)?;
        Ok(domain)
    }

    fn range(
        &self,
        min: Option<f64>,
        max: Option<f64>,
        integer: bool,
        shown: Option<String>,
    ) -> Result<KeyValue, ConfigError> {
        let (Some(min), Some(max)) = (min, max) else {
            return Err(self.err(shown, "a range to search needs both `min` and `max`"));
        };
        if max < min {
            return Err(self.err(
                shown,
                format!("reversed range: max {max} is below min {min}"),
            ));
        }
        // max >= min here: not above is equal.
        if max <= min {
            return Err(self.err(
                shown,
                format!("empty range: min = max = {min} (use a single number)"),
            ));
        }
        if !integer {
            if self.spec.integer {
                return Err(self.err(
                    shown,
                    format!(
                        "`{}` takes whole numbers: write {{ min = {min}, max = {max}, \
                         integer = true }}",
                        self.spec.key
                    ),
                ));
            }
            return Ok(KeyValue::Variable(Domain::Continuous { min, max }));
        }
        if min.fract() != 0.0 || max.fract() != 0.0 {
            return Err(self.err(
                shown,
                format!("an integer range needs whole-number bounds (got min {min}, max {max})"),
            ));
        }
        if max - min >= MAX_AXIS_VALUES as f64 {
            return Err(self.err(
                shown,
                format!("more than {MAX_AXIS_VALUES} values in one integer range"),
            ));
        }
        Ok(KeyValue::Variable(Domain::Integer { min, max }))
    }
}
