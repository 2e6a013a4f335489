//! The text of a file being read: TOML syntax errors, line numbers, the value as written,
//! and [`Table`], a reader of one table that checks its keys (with "did you mean") and reads
//! typed values with their lines. Every message of the file format is built here, in the one
//! form `file:line: [section] key = value: what is wrong (what is allowed)`.

use crate::error::ConfigError;
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// A key and its value, with their spans.
pub(crate) type Entry<'t, 'i> = (&'t Spanned<Cow<'i, str>>, &'t Spanned<DeValue<'i>>);

/// Nearest valid name for "did you mean": meha-core's edit-distance rule, else a valid name
/// that extends the given one (`designs` → `designs_csv`).
pub fn suggest<'a>(key: &str, valid: impl IntoIterator<Item = &'a str> + Clone) -> Option<&'a str> {
    meha_core::params::suggest(key, valid.clone()).or_else(|| {
        (key.len() >= 3)
            .then(|| valid.into_iter().find(|v| v.starts_with(key)))
            .flatten()
    })
}

/// `; did you mean `x`?` or nothing.
pub(crate) fn hint<'a>(key: &str, valid: impl IntoIterator<Item = &'a str> + Clone) -> String {
    suggest(key, valid).map_or_else(String::new, |s| format!("; did you mean `{s}`?"))
}

/// The entries of a table in file order.
pub(crate) fn entries<'t, 'i>(t: &'t DeTable<'i>) -> Vec<Entry<'t, 'i>> {
    let mut v: Vec<_> = t.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

/// "a string", "a list", … for "expected …, found …".
pub(crate) fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "a list",
        DeValue::Table(_) => "a table",
    }
}

/// The number of a TOML integer or float (`None` for other types).
pub(crate) fn number(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => {
            let s = i.as_str().replace('_', "");
            i64::from_str_radix(&s, i.radix())
                .ok()
                .map(|x| x as f64)
                .or_else(|| s.parse::<f64>().ok())
        }
        DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
        _ => None,
    }
}

/// A TOML integer, exactly (`None` for other types and for integers beyond `i64`).
fn integer(v: &DeValue<'_>) -> Option<i64> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).ok(),
        _ => None,
    }
}

/// A file's path and text, and the byte offsets at which its lines start.
pub(crate) struct Source<'a> {
    pub(crate) path: &'a Path,
    pub(crate) text: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> Source<'a> {
    pub(crate) fn new(path: &'a Path, text: &'a str) -> Source<'a> {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Source {
            path,
            text,
            line_starts,
        }
    }

    /// The 1-based line of a byte offset.
    pub(crate) fn line(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&s| s <= offset)
    }

    /// The byte offset at which 1-based `line` starts (for messages about a line).
    pub(crate) fn line_start(&self, line: usize) -> usize {
        self.line_starts
            .get(line.saturating_sub(1))
            .copied()
            .unwrap_or(0)
    }

    /// The text of a span as written (one line, at most 120 characters).
    pub(crate) fn shown(&self, span: Range<usize>) -> String {
        self.text
            .get(span)
            .unwrap_or("")
            .trim()
            .replace('\n', " ")
            .chars()
            .take(120)
            .collect()
    }

    /// An error at the line of `offset`.
    pub(crate) fn err(
        &self,
        offset: usize,
        key: impl Into<String>,
        value: Option<String>,
        message: impl Into<String>,
    ) -> ConfigError {
        ConfigError::Invalid {
            path: self.path.to_owned(),
            line: self.line(offset),
            key: key.into(),
            value,
            message: message.into(),
        }
    }

    /// An unknown key of `label` (`[design]`, `[[constraint]]`): the nearest valid key and
    /// the valid ones.
    pub(crate) fn unknown_key<'k>(
        &self,
        offset: usize,
        label: &str,
        key: &str,
        valid: impl IntoIterator<Item = &'k str> + Clone,
    ) -> ConfigError {
        let hint = hint(key, valid.clone());
        let list: Vec<&str> = valid.into_iter().collect();
        let list = if list.len() > 12 {
            format!("{} keys, see docs/MODEL.md", list.len())
        } else {
            list.join(", ")
        };
        self.err(
            offset,
            format!("{label} {key}"),
            None,
            format!("unknown key{hint} (valid: {list})"),
        )
    }

    /// Parse the TOML document; a syntax error is `file:line:` like every other error, and a
    /// duplicate key names the key and its section.
    pub(crate) fn parse(&self) -> Result<Spanned<DeTable<'a>>, ConfigError> {
        DeTable::parse(self.text).map_err(|e| {
            let span = e.span();
            let line = span.as_ref().map_or(0, |s| self.line(s.start));
            let key = span
                .filter(|_| e.message().contains("duplicate"))
                .map(|s| self.duplicate_key(s));
            ConfigError::Syntax {
                path: self.path.to_owned(),
                line,
                key,
                message: e.message().to_owned(),
            }
        })
    }

    /// `[section] key` (or `[section]` for a table given twice) of a duplicate-key error at
    /// `span`: the key as written on its line, and the last table header above it.
    fn duplicate_key(&self, span: Range<usize>) -> String {
        let line = self.line(span.start);
        let text_of = |l: usize| {
            let start = self.line_starts[l - 1];
            let end = self.line_starts.get(l).copied().unwrap_or(self.text.len());
            self.text.get(start..end).unwrap_or("").trim()
        };
        let here = text_of(line);
        if here.starts_with('[') {
            return here.split('#').next().unwrap_or(here).trim().to_owned();
        }
        let key = here.split('=').next().unwrap_or("").trim();
        let section = (1..line)
            .rev()
            .map(text_of)
            .find(|l| l.starts_with('['))
            .map(|l| l.split('#').next().unwrap_or(l).trim().to_owned());
        match section {
            Some(s) => format!("{s} {key}"),
            None => key.to_owned(),
        }
    }

    /// A reader of `table`, labelled `label` in messages (`[grid]`, `[[constraint]]`), whose
    /// keys must be among `allowed`.
    pub(crate) fn table<'s, 't, 'i>(
        &'s self,
        label: &str,
        table: &'t DeTable<'i>,
        allowed: &[&str],
    ) -> Result<Table<'s, 'a, 't, 'i>, ConfigError> {
        let entries = entries(table);
        for (k, _) in &entries {
            if !allowed.contains(&k.get_ref().as_ref()) {
                return Err(self.unknown_key(
                    k.span().start,
                    label,
                    k.get_ref(),
                    allowed.iter().copied(),
                ));
            }
        }
        Ok(Table {
            src: self,
            label: label.to_owned(),
            entries,
        })
    }
}

impl<'a> Source<'a> {
    /// A reader of the entries of `table` named in `keys` (the section's own settings, in a
    /// section whose other keys are parameters read elsewhere); no key is checked here.
    pub(crate) fn settings<'s, 't, 'i>(
        &'s self,
        label: &str,
        table: &'t DeTable<'i>,
        keys: &[&str],
    ) -> Table<'s, 'a, 't, 'i> {
        Table {
            src: self,
            label: label.to_owned(),
            entries: entries(table)
                .into_iter()
                .filter(|(k, _)| keys.contains(&k.get_ref().as_ref()))
                .collect(),
        }
    }
}

/// One table of the file, its keys checked: typed values by key, `None` when absent.
pub(crate) struct Table<'s, 'a, 't, 'i> {
    pub(crate) src: &'s Source<'a>,
    label: String,
    entries: Vec<Entry<'t, 'i>>,
}

impl<'t, 'i> Table<'_, '_, 't, 'i> {
    /// The entry of `key`.
    pub(crate) fn get(&self, key: &str) -> Option<Entry<'t, 'i>> {
        self.entries
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == key)
            .copied()
    }

    /// `[section] key` as shown in messages.
    pub(crate) fn key(&self, key: &str) -> String {
        format!("{} {key}", self.label)
    }

    /// An error about `key` (at its line, with its value as written).
    pub(crate) fn err(&self, key: &str, message: impl Into<String>) -> ConfigError {
        match self.get(key) {
            Some((k, v)) => self.src.err(
                k.span().start,
                self.key(key),
                Some(self.src.shown(v.span())),
                message,
            ),
            None => self.src.err(0, self.key(key), None, message),
        }
    }

    fn wrong_type(&self, key: &str, v: &DeValue<'_>, expected: &str) -> ConfigError {
        self.err(key, format!("expected {expected}, found {}", type_name(v)))
    }

    /// A string value.
    pub(crate) fn string(&self, key: &str) -> Result<Option<String>, ConfigError> {
        let Some((_, v)) = self.get(key) else {
            return Ok(None);
        };
        match v.get_ref() {
            DeValue::String(s) => Ok(Some(s.to_string())),
            other => Err(self.wrong_type(key, other, "a string")),
        }
    }

    /// `true` or `false`.
    pub(crate) fn boolean(&self, key: &str) -> Result<Option<bool>, ConfigError> {
        let Some((_, v)) = self.get(key) else {
            return Ok(None);
        };
        match v.get_ref() {
            DeValue::Boolean(b) => Ok(Some(*b)),
            other => Err(self.wrong_type(key, other, "true or false")),
        }
    }

    /// A finite number (`what` names the expected value in the message).
    pub(crate) fn finite(&self, key: &str, what: &str) -> Result<Option<f64>, ConfigError> {
        let Some((_, v)) = self.get(key) else {
            return Ok(None);
        };
        let Some(x) = number(v.get_ref()) else {
            return Err(self.wrong_type(key, v.get_ref(), what));
        };
        if !x.is_finite() {
            return Err(self.err(key, "must be a finite number"));
        }
        Ok(Some(x))
    }

    /// A whole number in `lo..=hi`, exactly (no detour through `f64`).
    pub(crate) fn whole(&self, key: &str, lo: i64, hi: i64) -> Result<Option<i64>, ConfigError> {
        let Some((_, v)) = self.get(key) else {
            return Ok(None);
        };
        let range = || format!("a whole number in [{lo}, {hi}]");
        match integer(v.get_ref()) {
            Some(x) if (lo..=hi).contains(&x) => Ok(Some(x)),
            Some(_) => Err(self.err(key, format!("outside the allowed range: {}", range()))),
            None => Err(self.wrong_type(key, v.get_ref(), &range())),
        }
    }
}
