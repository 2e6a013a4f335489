//! A design at each of its runs — the operating conditions of `[conditions]`, or the design
//! as it is: the spec of each run (a condition's settings, a Monte Carlo sample's changes),
//! the sizing headline over the runs, and the reasons a design fails at some of them.

use crate::layout::{Layout, sizing_worst};
use crate::perturb::Perturbation;
use crate::schema::Schema;
use meha_core::Spec;

/// The spec of every run of `spec` (already perturbed and validated: every range holds): one
/// per condition of `schema`, each with the condition's settings and, for the keys it sets,
/// the perturbation applied again to the condition's values; or `spec` itself without
/// conditions. A run that is not a valid design is a reason, prefixed by its condition.
pub(crate) fn specs(
    schema: &Schema,
    spec: Spec,
    perturbation: Option<&Perturbation>,
) -> Result<Vec<Spec>, Vec<String>> {
    let Some(conds) = schema.conditions() else {
        return Ok(vec![spec]);
    };
    let layout = schema.layout();
    let mut specs = Vec::with_capacity(conds.list.len());
    let mut reasons = Vec::new();
    for (c, named) in conds.list.iter().enumerate() {
        let mut s = spec.clone();
        for set in &named.condition.settings {
            s.set(set.section, set.field.key, set.value);
        }
        if let Some(p) = perturbation {
            // The condition replaced its keys' values: perturb those again.
            p.apply(&mut s, |sec, key| {
                named
                    .condition
                    .settings
                    .iter()
                    .any(|x| x.section == sec && x.field.key == key)
            });
        }
        // `spec`'s ranges hold (validated): with only range-checked settings on it and no
        // `[aero]` created by one, so do `s`'s, and the relations alone are `validate`'s
        // result (issue 16, round twelve).
        let ranges_hold =
            perturbation.is_none()
                && named.condition.settings.iter().all(|x| {
                    x.field.allows(x.value) && (x.section != "aero" || spec.aero.is_some())
                });
        if let Err(source) = s.validate_knowing_ranges(ranges_hold) {
            reasons.push(format!("{}invalid design: {source}", layout.run_prefix(c)));
        }
        specs.push(s);
    }
    if reasons.is_empty() {
        Ok(specs)
    } else {
        Err(reasons)
    }
}

/// The headline of sizing values over the runs (`values[run][output]`): each output's worst
/// value ([`sizing_worst`]); a value not finite at one run is not finite over them.
pub(crate) fn headline(values: &[Vec<f64>], outputs: usize) -> Vec<f64> {
    (0..outputs)
        .map(|i| {
            let mut column = values.iter().map(|v| v[i]);
            match column.clone().find(|v| !v.is_finite()) {
                Some(bad) => bad,
                None => column.next().map_or(f64::NAN, |v0| {
                    column.fold(v0, |a, v| sizing_worst(i).pick(a, v))
                }),
            }
        })
        .collect()
}

/// One list of reasons from each run's (`texts[run]`): a reason given at every run (a
/// geometry, a rating) once and as it is, the others prefixed by their condition.
pub(crate) fn reasons(texts: &[Vec<String>], layout: &Layout) -> Vec<String> {
    let common = |t: &String| texts.iter().all(|ts| ts.contains(t));
    let mut out: Vec<String> = texts
        .first()
        .map(|ts| ts.iter().filter(|t| common(t)).cloned().collect())
        .unwrap_or_default();
    for (c, ts) in texts.iter().enumerate() {
        let prefix = layout.run_prefix(c);
        out.extend(
            ts.iter()
                .filter(|t| !common(t))
                .map(|t| format!("{prefix}{t}")),
        );
    }
    out
}
