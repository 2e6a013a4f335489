//! `pareto.csv` read whole (it is small): header and cells, with typed access by column name.

use crate::error::ExploreError;
use std::path::Path;

/// A CSV file's header and rows as text.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Cells, row-major.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Read a CSV file.
    pub fn read(path: &Path) -> Result<Table, ExploreError> {
        let mut rd = csv::Reader::from_path(path)
            .map_err(|e| ExploreError::Refused(format!("{}: cannot read: {e}", path.display())))?;
        let bad = |e: csv::Error| ExploreError::Refused(format!("{}: {e}", path.display()));
        let header = rd
            .headers()
            .map_err(bad)?
            .iter()
            .map(str::to_owned)
            .collect();
        let rows = rd
            .records()
            .map(|r| r.map(|r| r.iter().map(str::to_owned).collect()))
            .collect::<Result<_, _>>()
            .map_err(bad)?;
        Ok(Table { header, rows })
    }

    /// Position of a column.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The number in row `r`, column `name` (`None` when the column is absent or the
    /// cell empty).
    pub fn num(&self, r: usize, name: &str) -> Option<f64> {
        let c = self.col(name)?;
        self.rows
            .get(r)?
            .get(c)?
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
    }

    /// The `index` column.
    pub fn index(&self, r: usize) -> Option<u64> {
        self.rows.get(r)?.first()?.parse().ok()
    }
}
