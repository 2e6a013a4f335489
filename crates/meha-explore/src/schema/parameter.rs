//! Parameter keys named outside their own section — in `[conditions]` and `[uncertainty]`:
//! a bare key (`temperature_c`) when exactly one numeric section has it, or the section and
//! the key (`motor.inertia_kg_m2 = …`, which TOML reads as a `motor` table; `[conditions.motor]`
//! is the same). Every entry comes back with its section, its field and its canonical order
//! (section order, then field order), so that reordering lines changes nothing.

use super::source::{Entry, Source, entries, hint};
use crate::error::ConfigError;
use meha_core::Spec;
use meha_core::params::FieldSpec;
use toml::de::DeValue;

/// One parameter entry of a section that names parameters.
pub(crate) struct ParamEntry<'t, 'i> {
    /// Config section of the parameter (`fluid`).
    pub(crate) section: &'static str,
    /// Its field: key and allowed range.
    pub(crate) field: &'static FieldSpec,
    /// (section index, field index): the canonical order.
    pub(crate) order: (usize, usize),
    /// The key and its value, as in the file.
    pub(crate) entry: Entry<'t, 'i>,
    /// `section.key`, as it is shown in messages and summaries.
    pub(crate) name: String,
}

/// Every numeric key, for "did you mean".
fn all_keys() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = Spec::numeric_sections()
        .iter()
        .flat_map(|(_, fields)| fields.iter().map(|f| f.key))
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Resolve the entries of `table` (the section `label`, e.g. `[conditions]`) that are not
/// among `settings` into parameters; `settings` (the section's own keys) are skipped. A key
/// that is no parameter, is in two sections, or is given twice is an error at its line.
pub(crate) fn parameters<'t, 'i>(
    src: &Source<'_>,
    label: &str,
    table: &'t toml::de::DeTable<'i>,
    settings: &[&str],
) -> Result<Vec<ParamEntry<'t, 'i>>, ConfigError> {
    let sections = Spec::numeric_sections();
    let mut out: Vec<ParamEntry<'t, 'i>> = Vec::new();
    for entry in entries(table) {
        let (k, v) = entry;
        let name = k.get_ref().as_ref();
        if settings.contains(&name) {
            continue;
        }
        let at = k.span().start;
        if let Some(si) = sections.iter().position(|(s, _)| *s == name) {
            // `motor.inertia_kg_m2 = …` / `[conditions.motor]`: a table of that section's keys.
            let (section, fields) = sections[si];
            let DeValue::Table(sub) = v.get_ref() else {
                return Err(src.err(
                    at,
                    format!("{label} {name}"),
                    Some(src.shown(v.span())),
                    format!(
                        "`{name}` is a section: name its keys, e.g. {name}.{} = …",
                        fields[0].key
                    ),
                ));
            };
            for e in entries(sub) {
                let key = e.0.get_ref().as_ref();
                let Some(fi) = fields.iter().position(|f| f.key == key) else {
                    return Err(src.err(
                        e.0.span().start,
                        format!("{label} {section}.{key}"),
                        None,
                        format!(
                            "unknown key of [{section}]{}",
                            hint(key, fields.iter().map(|f| f.key))
                        ),
                    ));
                };
                out.push(ParamEntry {
                    section,
                    field: &fields[fi],
                    order: (si, fi),
                    entry: e,
                    name: format!("{section}.{key}"),
                });
            }
            continue;
        }
        let found: Vec<(usize, usize)> = sections
            .iter()
            .enumerate()
            .filter_map(|(si, (_, fields))| {
                fields.iter().position(|f| f.key == name).map(|fi| (si, fi))
            })
            .collect();
        match found[..] {
            [] => {
                let keys = all_keys();
                let mut valid: Vec<&str> = settings.to_vec();
                valid.extend(keys.iter().copied());
                return Err(src.err(
                    at,
                    format!("{label} {name}"),
                    None,
                    format!(
                        "unknown key{} (a parameter key of [design], [motor], [fluid], \
                         [load], [aero], [requirement] or [limits], or one of: {})",
                        hint(name, valid.iter().copied()),
                        settings.join(", ")
                    ),
                ));
            }
            [(si, fi)] => {
                let (section, fields) = sections[si];
                out.push(ParamEntry {
                    section,
                    field: &fields[fi],
                    order: (si, fi),
                    entry,
                    name: format!("{section}.{name}"),
                });
            }
            _ => {
                let both: Vec<String> = found
                    .iter()
                    .map(|&(si, _)| format!("{}.{name}", sections[si].0))
                    .collect();
                return Err(src.err(
                    at,
                    format!("{label} {name}"),
                    None,
                    format!(
                        "`{name}` is a key of more than one section: write {}",
                        both.join(" or ")
                    ),
                ));
            }
        }
    }
    out.sort_by_key(|p| p.order);
    if let Some(w) = out.windows(2).find(|w| w[0].order == w[1].order) {
        return Err(src.err(
            w[1].entry.0.span().start,
            format!("{label} {}", w[1].name),
            None,
            "the parameter is given twice (as a bare key and with its section)",
        ));
    }
    Ok(out)
}
