//! The machinery shared by every parameter struct: a declared allowed range per field, and
//! access by config key (what the grid explorer uses to set an axis value).

use crate::error::ParamError;

/// Static description of one numeric parameter: its config key, default and allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSpec {
    /// Config key, with the unit in its name (`lead_mm`).
    pub key: &'static str,
    /// Default (the thesis prototype's value); NaN for an optional field, which is absent by
    /// default.
    pub default: f64,
    /// Lower bound of the allowed range.
    pub lo: f64,
    /// Whether the lower bound is excluded (`value > lo`) rather than included (`value >= lo`).
    pub lo_open: bool,
    /// Upper bound (inclusive) of the allowed range.
    pub hi: f64,
    /// Whether the value must be a whole number (teeth, piston counts).
    pub integer: bool,
    /// Whether the field may be absent (`Option<f64>`, e.g. `[fluid] temperature_c`): absent
    /// means the model does without it (see the field's documentation).
    pub optional: bool,
    /// A model choice: the names of the values 0, 1, … (empty for a number). The value is
    /// stored as its index, so a choice is an axis like any number; configs and Python write
    /// the name (`friction_model = "fixed"`).
    pub choices: &'static [&'static str],
}

impl FieldSpec {
    /// The allowed range as text, e.g. `[0.05, 50]`.
    pub fn range_text(&self) -> String {
        if !self.choices.is_empty() {
            let names: Vec<String> = self.choices.iter().map(|c| format!("\"{c}\"")).collect();
            return format!("one of {}", names.join(", "));
        }
        let open = if self.lo_open { "(" } else { "[" };
        let int = if self.integer { " whole number" } else { "" };
        format!("{open}{}, {}]{int}", self.lo, self.hi)
    }

    /// The index of choice `name` (`None`: not a choice field, or no such name).
    pub fn choice_index(&self, name: &str) -> Option<f64> {
        self.choices
            .iter()
            .position(|c| *c == name)
            .map(|i| i as f64)
    }

    /// The name of choice value `value` (`None`: not a choice field, or not a valid index).
    pub fn choice_name(&self, value: f64) -> Option<&'static str> {
        if value.fract() != 0.0 || value < 0.0 {
            return None;
        }
        self.choices.get(value as usize).copied()
    }

    /// Whether `value` is allowed (the hot-path test; [`Self::check`] builds the error).
    #[inline]
    pub fn allows(&self, value: f64) -> bool {
        let above = if self.lo_open {
            value > self.lo
        } else {
            value >= self.lo
        };
        // NaN fails `above`; +inf fails `<= hi` (hi is finite).
        above && value <= self.hi && (!self.integer || value.fract() == 0.0)
    }

    /// Check one value against this field's range.
    pub fn check(&self, section: &'static str, value: f64) -> Result<(), ParamError> {
        if self.allows(value) {
            return Ok(());
        }
        let range = || self.range_text();
        if !value.is_finite() {
            return Err(ParamError::NotFinite {
                section,
                key: self.key,
                value,
                range: range(),
            });
        }
        let below = if self.lo_open {
            value <= self.lo
        } else {
            value < self.lo
        };
        if below || value > self.hi {
            return Err(ParamError::OutOfRange {
                section,
                key: self.key,
                value,
                range: range(),
            });
        }
        if self.integer && value.fract() != 0.0 {
            return Err(ParamError::NotInteger {
                section,
                key: self.key,
                value,
                range: range(),
            });
        }
        Ok(())
    }
}

/// Nearest valid key to a misspelt one (for "did you mean" hints); `None` when nothing is close.
pub fn suggest<'a>(key: &str, valid: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(&str, usize)> = None;
    for v in valid {
        let d = strsim::levenshtein(key, v);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((v, d));
        }
    }
    best.filter(|&(v, d)| d <= (v.len().max(key.len()) / 3).max(2))
        .map(|(v, _)| v)
}

#[doc(hidden)]
#[macro_export]
macro_rules! __lo_open {
    (gt) => {
        true
    };
    (ge) => {
        false
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __is_int {
    (real) => {
        false
    };
    (int) => {
        true
    };
    (choice) => {
        true
    };
}

/// Declare a plain-data parameter struct of `f64` fields with serde, defaults (the thesis
/// prototype), allowed ranges and access by key. Each field is written
/// `/// doc (unit, default)` `name: default, (gt|ge lo, hi, real|int);`, or for a model
/// choice stored as its index `name: default, (ge 0.0, n − 1, choice ["a", "b", …]);`. An
/// optional trailing block `optional { /// doc  name: (gt|ge lo, hi, real|int); }` declares
/// `Option<f64>` fields, absent by default (absent keys are not serialised).
#[macro_export]
macro_rules! param_struct {
    (
        $(#[$meta:meta])*
        $name:ident, section = $section:literal {
            $( $(#[doc = $doc:expr])* $field:ident : $default:expr, ($lk:ident $lo:expr, $hi:expr, $kind:ident $([$($choice:literal),* $(,)?])?) ; )*
        }
        $( optional {
            $( $(#[doc = $odoc:expr])* $ofield:ident : ($olk:ident $olo:expr, $ohi:expr, $okind:ident) ; )*
        } )?
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: f64, )*
            $( $(
                $(#[doc = $odoc])*
                #[serde(skip_serializing_if = "Option::is_none")]
                pub $ofield: Option<f64>,
            )* )?
        }

        impl $name {
            /// Config section name of this struct.
            pub const SECTION: &'static str = $section;

            /// Every field: key, default and allowed range (the optional fields last).
            pub const FIELDS: &'static [$crate::params::FieldSpec] = &[
                $( $crate::params::FieldSpec {
                    key: stringify!($field),
                    default: $default,
                    lo: $lo,
                    lo_open: $crate::__lo_open!($lk),
                    hi: $hi,
                    integer: $crate::__is_int!($kind),
                    optional: false,
                    choices: &[$($($choice),*)?],
                }, )*
                $( $( $crate::params::FieldSpec {
                    key: stringify!($ofield),
                    default: f64::NAN,
                    lo: $olo,
                    lo_open: $crate::__lo_open!($olk),
                    hi: $ohi,
                    integer: $crate::__is_int!($okind),
                    optional: true,
                    choices: &[],
                }, )* )?
            ];

            /// The thesis prototype's values (see `docs/MODEL.md`); optional fields absent.
            pub const fn prototype() -> Self {
                Self { $( $field: $default, )* $( $( $ofield: None, )* )? }
            }

            /// Value of a field by its config key (`None` for an unknown key or an absent
            /// optional field).
            pub fn get(&self, key: &str) -> Option<f64> {
                match key {
                    $( stringify!($field) => Some(self.$field), )*
                    $( $( stringify!($ofield) => self.$ofield, )* )?
                    _ => None,
                }
            }

            /// Set a field by its config key; `false` if there is no such key (the value is
            /// not range-checked here: call [`Self::validate`]).
            pub fn set(&mut self, key: &str, value: f64) -> bool {
                match key {
                    $( stringify!($field) => { self.$field = value; true } )*
                    $( $( stringify!($ofield) => { self.$ofield = Some(value); true } )* )?
                    _ => false,
                }
            }

            /// Make an optional field absent again; `false` if `key` is not an optional field.
            pub fn clear(&mut self, key: &str) -> bool {
                match key {
                    $( $( stringify!($ofield) => { self.$ofield = None; true } )* )?
                    _ => false,
                }
            }

            /// Check every field against its allowed range; the first violation is returned
            /// with the section, key, value and range.
            pub fn validate(&self) -> Result<(), $crate::error::ParamError> {
                // FIELDS and these arrays list the fields in the same (declaration) order.
                let values = [$( self.$field, )*];
                let specs = Self::FIELDS.iter().filter(|f| !f.optional);
                for (spec, v) in specs.zip(values) {
                    spec.check(Self::SECTION, v)?;
                }
                let optional: &[Option<f64>] = &[$( $( self.$ofield, )* )?];
                let specs = Self::FIELDS.iter().filter(|f| f.optional);
                for (spec, v) in specs.zip(optional) {
                    if let Some(v) = *v {
                        spec.check(Self::SECTION, v)?;
                    }
                }
                Ok(())
            }
        }

        impl Default for $name {
            fn default() -> Self {
                Self::prototype()
            }
        }
    };
}
