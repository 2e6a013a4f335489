//! A perturbation of a design: changes of some of its parameters, x → x + d (absolute) or
//! x(1 + d) (relative) — one Monte Carlo sample of `[uncertainty]` ([`crate::robust`]). The
//! evaluator applies it to the design before it is sized and, for a key that an operating
//! condition sets, to the condition's value ([`crate::evaluate`](mod@crate::evaluate)).

use meha_core::Spec;

/// One changed parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// Config section (`design`).
    pub section: &'static str,
    /// Config key (`input_static_friction_n`).
    pub key: &'static str,
    /// The change d.
    pub delta: f64,
    /// x(1 + d) rather than x + d.
    pub relative: bool,
}

/// Changes of a design's parameters, applied in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Perturbation {
    /// The changes.
    pub changes: Vec<Change>,
}

impl Perturbation {
    /// Apply every change whose key `keep(section, key)` accepts to `spec` (a key without a
    /// value — an absent optional key — is left absent). The values are not range-checked
    /// here: the evaluator validates the design, and a sample outside a key's range or
    /// breaking a cross-field rule is a row with its reason.
    pub fn apply(&self, spec: &mut Spec, keep: impl Fn(&str, &str) -> bool) {
        for c in &self.changes {
            if !keep(c.section, c.key) {
                continue;
            }
            if let Some(x) = spec.get(c.section, c.key) {
                let v = if c.relative {
                    x * (1.0 + c.delta)
                } else {
                    x + c.delta
                };
                spec.set(c.section, c.key, v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_changes_leave_every_bit_and_others_act_as_written() {
        // A zero spread must give the nominal design exactly: x + 0 and x (1 + 0) are x
        // for every finite x (and −0.0 + 0.0 = +0.0 only where the key's value is −0.0,
        // which no default is).
        let proto = Spec::prototype();
        let mut s = proto.clone();
        let zero = Perturbation {
            changes: vec![
                Change {
                    section: "design",
                    key: "lead_mm",
                    delta: 0.0,
                    relative: true,
                },
                Change {
                    section: "motor",
                    key: "resistance_ohm",
                    delta: 0.0,
                    relative: false,
                },
            ],
        };
        zero.apply(&mut s, |_, _| true);
        assert_eq!(s, proto);
        let p = Perturbation {
            changes: vec![
                Change {
                    section: "design",
                    key: "lead_mm",
                    delta: 0.5,
                    relative: true,
                },
                Change {
                    section: "motor",
                    key: "resistance_ohm",
                    delta: 1.0,
                    relative: false,
                },
                Change {
                    section: "fluid",
                    key: "temperature_c",
                    delta: 5.0,
                    relative: false,
                },
            ],
        };
        p.apply(&mut s, |sec, _| sec != "motor");
        assert_eq!(s.design.lead_mm.to_bits(), 1.5f64.to_bits());
        assert_eq!(s.motor, proto.motor);
        assert_eq!(s.fluid.temperature_c, None);
    }
}
