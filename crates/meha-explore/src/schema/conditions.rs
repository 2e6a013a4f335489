//! `[conditions]`: the operating conditions every design is judged at.
//!
//! ```toml
//! [conditions]
//! temperature_c = [-40, 25, 70]      # any parameter key: a list, a lattice or one number
//! supply_voltage_v = [24, 28, 32]
//! combine = "product"                # default: every combination (9 here); "listed": the
//!                                    # i-th value of every key is condition i
//! names = ["cold_24v", …]            # optional: one per condition (column prefixes)
//! ```
//!
//! A key is named bare when one numeric section has it, else with its section
//! (`motor.inertia_kg_m2`). A condition is nothing but parameters ([`Condition`]): it replaces
//! the design's value of its keys, and the design is sized and simulated at every condition
//! (see [`crate::evaluate`](mod@crate::evaluate) and docs/MODEL.md "Operating conditions").
//! The product's order is the canonical key order with the last key varying fastest, as a
//! grid's index.

use super::parameter::parameters;
use super::source::{Source, hint};
use super::variables::{Domain, KeyReader, KeyValue};
use crate::error::ConfigError;
use meha_core::params::{Condition, FieldSpec};
use toml::de::{DeTable, DeValue};

/// Most conditions one file may have (each adds a block of columns to every row).
pub const MAX_CONDITIONS: usize = 256;

/// How the values of the keys of `[conditions]` make conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Every combination of the keys' values (the default).
    Product,
    /// Condition `i` takes the `i`-th value of every key (all keys list as many values).
    Listed,
}

impl Combine {
    /// The name in the file.
    pub const fn name(self) -> &'static str {
        match self {
            Combine::Product => "product",
            Combine::Listed => "listed",
        }
    }
}

/// One key of `[conditions]` and its values, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionKey {
    /// Config section (`fluid`).
    pub section: &'static str,
    /// The field (key and allowed range).
    pub field: &'static FieldSpec,
    /// The values, in the key's unit.
    pub values: Vec<f64>,
    /// Line of the key.
    pub line: usize,
}

/// One operating condition: its name (the prefix of its columns, e.g. `cold` in
/// `cold_rms_error_deg`) and its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedCondition {
    /// Column prefix: `names[i]`, else built from the settings
    /// (`temperature_c_m40_supply_voltage_v_24`: `m` for a minus, `p` for a decimal point).
    pub name: String,
    /// The settings, in canonical key order.
    pub condition: Condition,
}

/// The `[conditions]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct Conditions {
    /// How the keys combine.
    pub combine: Combine,
    /// The keys, in canonical order.
    pub keys: Vec<ConditionKey>,
    /// Every condition, in order.
    pub list: Vec<NamedCondition>,
    /// Line of the section header (for messages about the whole section).
    pub line: usize,
    /// Line of `names` (0 when the names are built).
    pub names_line: usize,
}

/// A value as a name fragment: `-40` → `m40`, `0.5` → `0p5`, `1e-20` → `1em20`.
pub fn value_label(v: f64) -> String {
    let s = if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    };
    s.replace('-', "m").replace('.', "p").replace('+', "")
}

/// Whether `name` may prefix column names: a lowercase letter, then lowercase letters,
/// digits and `_`, at most 64 characters.
fn valid_name(name: &str) -> bool {
    name.len() <= 64
        && name.starts_with(|c: char| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// `[conditions]`.
pub(crate) fn conditions(
    src: &Source<'_>,
    table: &DeTable<'_>,
    at: usize,
) -> Result<Conditions, ConfigError> {
    const SETTINGS: [&str; 2] = ["combine", "names"];
    let mut combine = Combine::Product;
    let mut names: Option<(Vec<String>, usize)> = None;
    for (k, v) in super::source::entries(table) {
        let key = k.get_ref().as_ref();
        let kat = k.span().start;
        let shown = Some(src.shown(v.span()));
        match key {
            "combine" => {
                combine = match v.get_ref() {
                    DeValue::String(s) if s.as_ref() == "product" => Combine::Product,
                    DeValue::String(s) if s.as_ref() == "listed" => Combine::Listed,
                    DeValue::String(s) => {
                        return Err(src.err(
                            kat,
                            "[conditions] combine",
                            shown,
                            format!(
                                "unknown way to combine{} (\"product\": every combination, \
                                 \"listed\": the i-th value of every key)",
                                hint(s, ["product", "listed"])
                            ),
                        ));
                    }
                    _ => {
                        return Err(src.err(
                            kat,
                            "[conditions] combine",
                            shown,
                            "expected \"product\" or \"listed\"",
                        ));
                    }
                };
            }
            "names" => {
                let DeValue::Array(items) = v.get_ref() else {
                    return Err(src.err(
                        kat,
                        "[conditions] names",
                        shown,
                        "expected a list of names, one per condition",
                    ));
                };
                let mut list = Vec::with_capacity(items.len());
                for item in items {
                    let DeValue::String(s) = item.get_ref() else {
                        return Err(src.err(
                            item.span().start,
                            "[conditions] names",
                            Some(src.shown(item.span())),
                            "every name must be a string",
                        ));
                    };
                    if !valid_name(s) {
                        return Err(src.err(
                            item.span().start,
                            "[conditions] names",
                            Some(src.shown(item.span())),
                            "a name prefixes column names: a lowercase letter, then lowercase \
                             letters, digits and `_`, at most 64 characters",
                        ));
                    }
                    if list.iter().any(|n: &String| n == s.as_ref()) {
                        return Err(src.err(
                            item.span().start,
                            "[conditions] names",
                            Some(src.shown(item.span())),
                            "a name is given twice",
                        ));
                    }
                    list.push(s.to_string());
                }
                names = Some((list, src.line(kat)));
            }
            _ => {}
        }
    }
    let mut keys = Vec::new();
    for p in parameters(src, "[conditions]", table, &SETTINGS)? {
        let (k, v) = p.entry;
        let kat = k.span().start;
        if matches!(v.get_ref(), DeValue::Array(a) if a.is_empty()) {
            return Err(src.err(
                kat,
                format!("[conditions] {}", p.field.key),
                Some("[]".into()),
                format!(
                    "a condition key needs at least one value (allowed {})",
                    p.field.range_text()
                ),
            ));
        }
        let reader = KeyReader {
            src,
            section: p.section,
            spec: p.field,
            at: kat,
        };
        let values = match reader.read(v)? {
            KeyValue::Fixed(x) => vec![x],
            KeyValue::Variable(Domain::Values(x)) => x,
            // A lattice is enumerated by its own rule (the schema keeps it unexpanded for a
            // search); one longer than the condition cap is refused below without expanding.
            KeyValue::Variable(d @ Domain::Lattice { start, stop, step }) => {
                if crate::search::variable::lattice_count(start, stop, step) > MAX_CONDITIONS as f64
                {
                    return Err(src.err(
                        kat,
                        format!("[conditions] {}", p.field.key),
                        Some(format!(
                            "{{ start = {start}, stop = {stop}, step = {step} }}"
                        )),
                        format!("more than {MAX_CONDITIONS} conditions"),
                    ));
                }
                d.values().unwrap_or_default()
            }
            KeyValue::Variable(d) => {
                let (min, max) = d.bounds();
                return Err(src.err(
                    kat,
                    format!("[conditions] {}", p.field.key),
                    Some(format!("{{ min = {min}, max = {max} }}")),
                    "a condition key takes a number, a list or a lattice { start, stop, step } \
                     (conditions are enumerated, not searched)",
                ));
            }
        };
        keys.push(ConditionKey {
            section: p.section,
            field: p.field,
            values,
            line: src.line(kat),
        });
    }
    if keys.is_empty() {
        return Err(src.err(
            at,
            "[conditions]",
            None,
            "no condition key: list parameter values, e.g. temperature_c = [-40, 25, 70]",
        ));
    }
    let count = match combine {
        Combine::Product => keys.iter().try_fold(1usize, |n, k| {
            n.checked_mul(k.values.len())
                .filter(|&n| n <= MAX_CONDITIONS)
        }),
        Combine::Listed => {
            let n = keys[0].values.len();
            if let Some(k) = keys.iter().find(|k| k.values.len() != n) {
                return Err(src.err(
                    src.line_start(k.line),
                    format!("[conditions] {}", k.field.key),
                    None,
                    format!(
                        "combine = \"listed\" needs as many values for every key: {} has {}, \
                         {} has {n}",
                        k.field.key,
                        k.values.len(),
                        keys[0].field.key
                    ),
                ));
            }
            Some(n).filter(|&n| n <= MAX_CONDITIONS)
        }
    };
    let Some(count) = count else {
        return Err(src.err(
            at,
            "[conditions]",
            None,
            format!("more than {MAX_CONDITIONS} conditions"),
        ));
    };
    let mut list = Vec::with_capacity(count);
    for i in 0..count {
        // Row-major over the keys (the last fastest), or the i-th value of each.
        let mut rest = i;
        let mut picks = vec![0usize; keys.len()];
        for (j, k) in keys.iter().enumerate().rev() {
            picks[j] = match combine {
                Combine::Product => {
                    let p = rest % k.values.len();
                    rest /= k.values.len();
                    p
                }
                Combine::Listed => i,
            };
        }
        let mut c = Condition::new();
        let mut label = Vec::with_capacity(keys.len());
        for (k, &p) in keys.iter().zip(&picks) {
            let x = k.values[p];
            c = c.with(k.section, k.field.key, x).map_err(|e| {
                src.err(
                    src.line_start(k.line),
                    format!("[conditions] {}", k.field.key),
                    Some(format!("{x}")),
                    e.to_string(),
                )
            })?;
            label.push(format!("{}_{}", k.field.key, value_label(x)));
        }
        list.push(NamedCondition {
            name: label.join("_"),
            condition: c,
        });
    }
    let mut names_line = 0;
    if let Some((names, line)) = names {
        if names.len() != list.len() {
            return Err(src.err(
                src.line_start(line),
                "[conditions] names",
                None,
                format!(
                    "{} names for {} conditions (one name per condition, in order)",
                    names.len(),
                    list.len()
                ),
            ));
        }
        for (c, n) in list.iter_mut().zip(names) {
            c.name = n;
        }
        names_line = line;
    }
    Ok(Conditions {
        combine,
        keys,
        list,
        line: src.line(at),
        names_line,
    })
}

#[cfg(test)]
mod tests {
    use crate::schema::{Combine, Schema};
    use std::path::Path;

    fn parse(text: &str) -> Result<Schema, crate::ConfigError> {
        Schema::parse(text, Path::new("c.toml"))
    }

    fn msg(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn product_and_listed_conditions_in_canonical_order() {
        // File order of the keys does not matter: [fluid] comes before [limits], and the
        // last key varies fastest, as a grid's index.
        let s = parse("[conditions]\nsupply_voltage_v = [24, 32]\ntemperature_c = [-20, 70]\n")
            .unwrap();
        let c = s.conditions().unwrap();
        assert_eq!(c.combine, Combine::Product);
        let names: Vec<&str> = c.list.iter().map(|n| n.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "temperature_c_m20_supply_voltage_v_24",
                "temperature_c_m20_supply_voltage_v_32",
                "temperature_c_70_supply_voltage_v_24",
                "temperature_c_70_supply_voltage_v_32"
            ]
        );
        let s = parse(
            "[conditions]\ncombine = \"listed\"\nnames = [\"cold\", \"hot\"]\n\
             temperature_c = [-20, 70]\nmotor.resistance_ohm = [11.0, 14.5]\n",
        )
        .unwrap();
        let c = s.conditions().unwrap();
        assert_eq!(c.list.len(), 2);
        assert_eq!(c.list[1].name, "hot");
        let hot: Vec<(&str, f64)> = c.list[1]
            .condition
            .settings
            .iter()
            .map(|x| (x.field.key, x.value))
            .collect();
        // [motor] before [fluid] in canonical order.
        assert_eq!(hot, [("resistance_ohm", 14.5), ("temperature_c", 70.0)]);
        assert!(
            s.layout()
                .resolve("hot_active_damped_rms_error_deg")
                .is_some()
        );
        assert!(s.layout().resolve("cold_channel_drop_pa").is_some());
        // A lattice and a single number are values too.
        let s =
            parse("[conditions]\ntemperature_c = { start = 0, stop = 60, step = 30 }\n").unwrap();
        let temps: Vec<f64> = s
            .conditions()
            .unwrap()
            .list
            .iter()
            .map(|c| c.condition.settings[0].value)
            .collect();
        assert_eq!(temps, [0.0, 30.0, 60.0]);
    }

    #[test]
    fn bad_conditions_name_file_line_key_value_and_range() {
        let cases: &[(&str, &[&str])] = &[
            (
                "[conditions]\ntemperature_c = { start = 0, stop = 100, step = 0.1 }\n",
                &[
                    "c.toml:2",
                    "temperature_c",
                    "step = 0.1",
                    "more than 256 conditions",
                ],
            ),
            (
                "[conditions]\ntemperature_c = [-300]\n",
                &["c.toml:2", "temperature_c", "-300", "(-273.15, 200]"],
            ),
            (
                "[conditions]\ntemperature_c = []\n",
                &[
                    "c.toml:2",
                    "temperature_c = []",
                    "at least one value",
                    "(-273.15, 200]",
                ],
            ),
            (
                "[conditions]\ntemprature_c = [20]\n",
                &["c.toml:2", "unknown key", "did you mean `temperature_c`"],
            ),
            (
                "[conditions]\ninertia_kg_m2 = [0.01]\n",
                &["c.toml:2", "motor.inertia_kg_m2 or load.inertia_kg_m2"],
            ),
            (
                "[conditions]\nmotor.resistanc_ohm = [12]\n",
                &["c.toml:2", "did you mean `resistance_ohm`"],
            ),
            (
                "[conditions]\ncombine = \"zip\"\ntemperature_c = [20]\n",
                &["c.toml:2", "combine = \"zip\"", "\"product\"", "\"listed\""],
            ),
            (
                "[conditions]\ncombine = \"listed\"\ntemperature_c = [20, 30]\n\
                 supply_voltage_v = [24]\n",
                &[
                    "as many values",
                    "supply_voltage_v has 1",
                    "temperature_c has 2",
                ],
            ),
            (
                "[conditions]\nnames = [\"a\"]\ntemperature_c = [20, 30]\n",
                &["c.toml:2", "1 names for 2 conditions"],
            ),
            (
                "[conditions]\nnames = [\"Cold\"]\ntemperature_c = [20]\n",
                &["c.toml:2", "lowercase"],
            ),
            (
                "[conditions]\nnames = [\"active_active\"]\ntemperature_c = [20]\n",
                &["made twice"],
            ),
            (
                "[conditions]\ntemperature_c = { min = 0, max = 50 }\n",
                &["c.toml:2", "enumerated, not searched"],
            ),
            ("[conditions]\n", &["c.toml:1", "no condition key"]),
            (
                "[fluid]\ntemperature_c = [0, 20]\n[conditions]\ntemperature_c = [30]\n",
                &["c.toml:4", "also a variable (line 2)"],
            ),
            (
                "[conditions]\ntemperature_min_c = [30]\n",
                &["c.toml:2", "invalid design", "temperature_nominal_c"],
            ),
            (
                "[conditions]\ntemperature_c = [20]\ntemperature_c = [30]\n",
                &["c.toml:3", "duplicate"],
            ),
        ];
        for (text, wants) in cases {
            let m = msg(text);
            for w in *wants {
                assert!(m.contains(w), "{text:?}: {m:?} lacks {w:?}");
            }
        }
        // Objectives and constraints may name the per-condition outputs, and only those.
        assert!(
            msg(
                "[conditions]\nnames = [\"cold\"]\ntemperature_c = [0]\n[objectives]\n\
             hot_rms_error_deg = \"min\"\n"
            )
            .contains("unknown output")
        );
        assert!(
            msg("[objectives]\nrest_peak_pressure_pa = \"min\"\n").contains("rest_start = true")
        );
        parse(
            "[simulation]\nrest_start = true\n[conditions]\nnames = [\"cold\"]\n\
             temperature_c = [0]\n[[constraint]]\noutput = \"cold_rest_peak_pressure_pa\"\n\
             max = 3e7\n",
        )
        .unwrap();
    }
}
