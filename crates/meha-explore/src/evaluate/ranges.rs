//! A design's validation with the ranges checked per schema instead of per design (issue 16,
//! round twelve; docs/MODEL.md, "Evaluation and status").
//!
//! [`Spec::validate`] is [`Spec::validate_ranges`] (every numeric field against its range,
//! ≈ 70 fields) and then [`Spec::validate_relations`] (the cross-field rules). A design of a
//! schema is [`Schema::spec_with`] of its values: the base with each variable's key set, so
//! every field that is not a variable holds the same value in every design. Those fields are
//! checked once here; per design only the variables' values are (one [`FieldSpec::allows`]
//! each) and, when all hold, only the relations — [`Spec::validate`]'s result, since then
//! every range holds. Where one does not, the whole [`Spec::validate`] runs, so an invalid
//! design gets the very error it got before (the first in `validate`'s order).

use crate::schema::Schema;
use meha_core::params::FieldSpec;
use meha_core::{ParamError, Spec};

/// The ranges of a schema's designs, checked once ([`Ranges::validate`]).
#[derive(Debug, Clone)]
pub(super) struct Ranges {
    /// Every field that is not a variable is within its range (absent optional fields and an
    /// absent `[aero]` are not checked, as in [`Spec::validate_ranges`]).
    fixed_hold: bool,
    /// Each variable's field (`None`: not a numeric field, never seen; such a design takes
    /// the whole [`Spec::validate`]).
    fields: Vec<Option<&'static FieldSpec>>,
}

impl Ranges {
    /// The checks of `schema`'s designs.
    pub(super) fn new(schema: &Schema) -> Ranges {
        let variables = schema.variables();
        let sections = Spec::numeric_sections();
        let field_of = |section: &str, key: &str| -> Option<&'static FieldSpec> {
            let (_, fields) = sections.iter().find(|(s, _)| *s == section)?;
            fields.iter().find(|f| f.key == key)
        };
        // The non-variable fields are the base's values in every design; which sections are
        // present does not depend on the values either (setting an `[aero]` key creates
        // `[aero]` whatever the value).
        let any = schema.spec_with(&vec![0.0; variables.len()]);
        let is_variable = |section: &str, key: &str| {
            variables
                .iter()
                .any(|v| v.section == section && v.key == key)
        };
        let fixed_hold = sections.iter().all(|(section, fields)| {
            (*section == "aero" && any.aero.is_none())
                || fields.iter().all(|f| {
                    is_variable(section, f.key)
                        || any.get(section, f.key).is_none_or(|v| f.allows(v))
                })
        });
        Ranges {
            fixed_hold,
            fields: variables
                .iter()
                .map(|v| field_of(v.section, v.key))
                .collect(),
        }
    }

    /// [`Spec::validate`] of `spec` = [`Schema::spec_with`]`(values)` of the schema these
    /// ranges were made for (unperturbed): the same result, the relations alone where every
    /// range is known to hold.
    pub(super) fn validate(&self, spec: &Spec, values: &[f64]) -> Result<(), ParamError> {
        let hold = self.fixed_hold
            && values.len() == self.fields.len()
            && self
                .fields
                .iter()
                .zip(values)
                .all(|(f, &v)| f.is_some_and(|f| f.allows(v)));
        spec.validate_knowing_ranges(hold)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::{Candidate, Evaluator, Status};
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use std::path::Path;

    /// A grid whose variables reach a cross-field rule (kinetic against static friction:
    /// 118 N kinetic against these static forces), a whole-number key, an optional key,
    /// a choice and an `[aero]` key (which creates the section).
    const GRID: &str = "[design]\nlead_mm = [1, 2]\ninput_static_friction_n = [142, 100]\n\
        motor_gear_teeth = [12, 14]\nfriction_model = [\"fixed\", \"seals\"]\n\
        [fluid]\ntemperature_c = [20, 40]\n[aero]\nmach = [0.3, 0.4]\n";

    /// The ranges' result is `Spec::validate`'s, error text included, on designs whose
    /// values are drawn from each key's range, just outside it, non-whole, NaN and ±inf
    /// (every variable, at random; 20 000 designs): a check the ranges skipped or one they
    /// added would differ on some. The counts make sure both paths and both outcomes ran.
    #[test]
    fn the_ranges_give_validates_result() {
        let schema = Schema::parse(GRID, Path::new("r.toml")).unwrap();
        let ranges = Ranges::new(&schema);
        assert!(ranges.fixed_hold);
        let fields: Vec<&FieldSpec> = ranges.fields.iter().map(|f| f.unwrap()).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let (mut fast, mut errors, mut relations) = (0, 0, 0);
        for _ in 0..20_000 {
            let values: Vec<f64> = fields
                .iter()
                .map(|f| {
                    let (lo, hi) = (f.lo, f.hi.min(f.lo + 1e3));
                    let inside = lo + (hi - lo) * unit();
                    match (unit() * 12.0) as u32 {
                        0 => lo - 1.0,
                        1 => f.hi + 1.0,
                        2 => f64::NAN,
                        3 => f64::INFINITY,
                        4 => inside.floor() + 0.5,
                        5 => lo,
                        _ if f.integer => inside.floor(),
                        _ => inside,
                    }
                })
                .collect();
            let spec = schema.spec_with(&values);
            let want = spec.validate().map_err(|e| e.to_string());
            let got = ranges.validate(&spec, &values).map_err(|e| e.to_string());
            assert_eq!(got, want, "{values:?}");
            let all_hold = fields.iter().zip(&values).all(|(f, &v)| f.allows(v));
            fast += usize::from(all_hold);
            errors += usize::from(want.is_err());
            relations += usize::from(all_hold && want.is_err());
        }
        assert!(
            fast > 500 && errors > 5_000 && relations > 100,
            "{fast} {errors} {relations}"
        );
    }

    /// Through the evaluator: a design with a value outside its key's range (a search's or
    /// a caller's candidate; a grid's own values are checked when the file is read) and a
    /// design that breaks a cross-field rule are `error` rows with `validate`'s text, the
    /// key, the value and the range or the rule; the grid's other designs are not.
    #[test]
    fn invalid_designs_keep_their_reasons() {
        let schema = Schema::parse(GRID, Path::new("r.toml")).unwrap();
        let ev = Evaluator::new(&schema);
        // The values in the schema's (canonical) variable order.
        let design = |changed: (&str, f64)| -> Vec<f64> {
            let ok = [
                ("lead_mm", 1.0),
                ("input_static_friction_n", 142.0),
                ("motor_gear_teeth", 14.0),
                ("friction_model", 0.0),
                ("temperature_c", 20.0),
                ("mach", 0.3),
            ];
            schema
                .variables()
                .iter()
                .map(|v| {
                    let (_, x) = ok.iter().find(|(k, _)| *k == v.key).unwrap();
                    if v.key == changed.0 { changed.1 } else { *x }
                })
                .collect()
        };
        let rows = ev.evaluate_batch(
            [
                design(("", 0.0)),
                design(("lead_mm", -1.0)),
                design(("input_static_friction_n", 100.0)),
            ]
            .into_iter()
            .enumerate()
            .map(|(i, values)| Candidate {
                index: i as u64,
                values,
            })
            .collect(),
        );
        assert_ne!(rows[0].status, Status::Error, "{:?}", rows[0]);
        assert!(rows[0].reasons.iter().all(|r| !r.contains("invalid")));
        assert_eq!(rows[1].status, Status::Error);
        assert_eq!(
            rows[1].reasons,
            ["invalid design: [design] lead_mm = -1: outside the allowed range [0.05, 50]"]
        );
        assert_eq!(rows[2].status, Status::Error);
        assert_eq!(
            rows[2].reasons,
            [
                "invalid design: [design] input_kinetic_friction_n = 118: kinetic friction \
                 must not exceed static friction input_static_friction_n = 100"
            ]
        );
    }
}
