//! `Grid`: a parsed grid file (or dict) and the in-memory evaluation of any index range of
//! it, as numpy columns with the CSV's names. `meha.explore` and `meha.distributed` build on
//! it (the Pareto front and the summary are assembled in Python from these columns).

use crate::convert::{grid_dict_to_toml, json_to_py, summary_to_py, type_name};
use crate::errors::{Error, detach};
use meha_explore::output::{Column, Summary, columns, header};
use meha_explore::{Grid, evaluate_range};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::path::PathBuf;
use std::time::Instant;

/// Designs evaluated between two checks for Ctrl-C (and progress reports): eight of the
/// explorer's chunks.
const STEP: u64 = 8 * meha_explore::run::CHUNK;

/// A design grid: the base design, the axes (Cartesian product, one linear index per
/// design), the modes, objectives and constraints of a grid file.
///
/// `Grid(source)` reads a grid file (`str` / `os.PathLike`) or takes a dict with the file's
/// structure (`{"design": {"lever_mm": {"start": 20, "stop": 30, "n": 11}}}`);
/// `Grid(text=..., path=...)` parses TOML text (`path` only names it in messages and gives
/// the default grid name). Raises `ConfigError` (naming file, line, key and value) or
/// `DesignError`. Picklable (by its text), so it can be sent to Dask workers.
#[pyclass(name = "Grid", module = "meha._meha", frozen)]
pub struct PyGrid {
    grid: Grid,
    text: String,
    path: PathBuf,
}

impl PyGrid {
    fn parse(text: String, path: PathBuf) -> Result<Self, Error> {
        let grid = Grid::parse(&text, &path)?;
        Ok(Self { grid, text, path })
    }

    /// The wrapped grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
}

fn column_to_py(py: Python<'_>, col: Column) -> Bound<'_, PyAny> {
    match col {
        Column::Index(v) => v
            .into_iter()
            .map(|i| i as i64)
            .collect::<Vec<i64>>()
            .into_pyarray(py)
            .into_any(),
        Column::Float(v) => v.into_pyarray(py).into_any(),
        Column::Text(v) => {
            let objs: Vec<Py<PyAny>> = v
                .into_iter()
                .map(|s| PyString::new(py, &s).into_any().unbind())
                .collect();
            PyArray1::from_vec(py, objs).into_any()
        }
    }
}

/// The TOML text and path of a file given as a path (`str` / `os.PathLike`), a dict with the
/// file's structure, a `meha.Grid` (its text), or `text=` (named by `path=`); `what` names the
/// caller in messages.
pub fn source_text(
    what: &str,
    source: Option<&Bound<'_, PyAny>>,
    text: Option<String>,
    path: Option<PathBuf>,
) -> Result<(String, PathBuf), Error> {
    match (source.filter(|s| !s.is_none()), text) {
        (Some(_), Some(_)) => Err(PyTypeError::new_err(format!(
            "{what}: give either a source (path or dict) or text=, not both"
        ))
        .into()),
        (None, Some(text)) => Ok((text, path.unwrap_or_else(|| PathBuf::from("<text>")))),
        (None, None) => {
            Err(PyTypeError::new_err(format!("{what}: give a file path, a dict, or text=")).into())
        }
        (Some(src), None) => {
            if let Ok(g) = src.cast::<PyGrid>() {
                let g = g.get();
                return Ok((g.text.clone(), g.path.clone()));
            }
            if let Ok(d) = src.cast::<PyDict>() {
                let text = grid_dict_to_toml(d)?;
                return Ok((text, path.unwrap_or_else(|| PathBuf::from("<dict>"))));
            }
            if src.is_instance_of::<PyString>() || src.hasattr("__fspath__")? {
                let file: PathBuf = src.extract()?;
                let text = std::fs::read_to_string(&file).map_err(|source| {
                    meha_explore::ConfigError::Io {
                        path: file.clone(),
                        source,
                    }
                })?;
                return Ok((text, path.unwrap_or(file)));
            }
            Err(PyTypeError::new_err(format!(
                "{what}: source must be a path, a dict or a meha.Grid, not {}",
                type_name(src)
            ))
            .into())
        }
    }
}

/// A numpy array of one column.
pub fn column_array(py: Python<'_>, col: Column) -> Bound<'_, PyAny> {
    column_to_py(py, col)
}

#[pymethods]
impl PyGrid {
    #[new]
    #[pyo3(signature = (source=None, *, text=None, path=None))]
    fn py_new(
        source: Option<&Bound<'_, PyAny>>,
        text: Option<String>,
        path: Option<PathBuf>,
    ) -> Result<Self, Error> {
        let (text, path) = source_text("Grid", source, text, path)?;
        Self::parse(text, path)
    }

    /// Number of designs (the product of the axis lengths).
    fn __len__(&self) -> usize {
        self.grid.len() as usize
    }

    /// Grid name (`[grid] name`, default the file stem).
    #[getter]
    fn name(&self) -> &str {
        self.grid.name()
    }

    /// The file it was read from (or `<dict>`, `<text>`).
    #[getter]
    fn path(&self) -> String {
        self.path.display().to_string()
    }

    /// The grid's TOML text (for a dict: as generated).
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// SHA-256 of the grid text.
    #[getter]
    fn sha256(&self) -> &str {
        self.grid.sha256()
    }

    /// Axes in index order: `[("section.key", values), …]`; the last axis varies fastest.
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items: Vec<(String, Bound<'py, PyArray1<f64>>)> = self
            .grid
            .axes()
            .iter()
            .map(|a| {
                (
                    format!("{}.{}", a.section, a.key),
                    a.values.clone().into_pyarray(py),
                )
            })
            .collect();
        PyList::new(py, items)
    }

    /// Objectives in order: `[(output name, "min" | "max"), …]`.
    #[getter]
    fn objectives(&self) -> Vec<(String, &'static str)> {
        self.grid
            .objectives()
            .iter()
            .map(|o| (o.name.clone(), o.direction.name()))
            .collect()
    }

    /// Simulated modes (`"active-active"`, …).
    #[getter]
    fn modes(&self) -> Vec<&'static str> {
        self.grid.modes().iter().map(|m| m.name()).collect()
    }

    /// Column names of `designs.csv` / `pareto.csv`, in order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        header(self.grid.schema())
    }

    /// Index of the thesis prototype in the grid, if it is on it.
    #[getter]
    fn prototype_index(&self) -> Option<u64> {
        self.grid.prototype_index()
    }

    /// The skeleton of `summary.json` for a whole run of this grid (counts, front size and
    /// timing still zero).
    fn summary<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>, Error> {
        summary_to_py(py, &Summary::new(&self.grid, None, (0, self.grid.len())))
    }

    /// Evaluate designs `start..stop` (default: all): sizing, feasibility, simulation in
    /// every mode, constraints and objectives, exactly as the CLI does. Returns the rows as
    /// `{column: numpy array}` with the CSV's column names (index order; NaN where the CSV
    /// cell is empty; `status` and `reasons` are object arrays of str) and the number of
    /// designs that were simulated.
    ///
    /// `threads`: worker threads (default one per core; the result does not depend on it).
    /// The GIL is released while designs are evaluated; Ctrl-C is honoured between chunks of
    /// 8192 designs. `progress=True` reports on `sys.stderr`.
    #[pyo3(signature = (start=0, stop=None, *, threads=None, progress=false))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        start: u64,
        stop: Option<u64>,
        threads: Option<usize>,
        progress: bool,
    ) -> Result<(Bound<'py, PyDict>, u64), Error> {
        let len = self.grid.len();
        let stop = stop.unwrap_or(len);
        if start > stop || stop > len {
            return Err(PyValueError::new_err(format!(
                "Grid.evaluate: range {start}..{stop} is not inside 0..{len}"
            ))
            .into());
        }
        let threads = threads.unwrap_or(0);
        let total = stop - start;
        let mut rows = Vec::with_capacity(usize::try_from(total).unwrap_or(0));
        let t0 = Instant::now();
        let stderr = if progress {
            Some(py.import("sys")?.getattr("stderr")?)
        } else {
            None
        };
        let mut s = start;
        while s < stop {
            let e = (s + STEP).min(stop);
            let grid = &self.grid;
            let part = detach(py, move || evaluate_range(grid, s..e, threads))??;
            rows.extend(part);
            py.check_signals()?;
            if let Some(err) = &stderr {
                let done = e - start;
                let rate = done as f64 / t0.elapsed().as_secs_f64().max(1e-9);
                let end = if e == stop { "\n" } else { "" };
                err.call_method1(
                    "write",
                    (format!(
                        "\rmeha: {done}/{total} designs, {rate:.0} designs/s{end}"
                    ),),
                )?;
                err.call_method0("flush")?;
            }
            s = e;
        }
        let simulated = rows
            .iter()
            .filter(|r| r.metrics.iter().any(Option::is_some))
            .count() as u64;
        let grid = &self.grid;
        let cols = detach(py, || columns(grid.schema(), &rows))?;
        let out = PyDict::new(py);
        for (name, col) in cols {
            out.set_item(name, column_to_py(py, col))?;
        }
        Ok((out, simulated))
    }

    /// The Monte Carlo of the grid's `[uncertainty]` over `designs` (one row of values per
    /// design, in the order of the grid's variables; `index`: their indices, default the
    /// row numbers) or, without `designs`, over the grid's designs at `index`, as
    /// `meha-explore robust` computes it: returns `robust.csv`'s columns as
    /// `{column: numpy array}` and the `robust` object of `summary.json`. `samples` /
    /// `seed` replace the section's. Deterministic for a seed whatever `threads`. Raises
    /// `ConfigError` without an `[uncertainty]` section or for a row of the wrong length,
    /// `DesignError` for an index outside the grid.
    #[pyo3(signature = (designs=None, *, index=None, samples=None, seed=None, threads=None))]
    fn robustness<'py>(
        &self,
        py: Python<'py>,
        designs: Option<Vec<Vec<f64>>>,
        index: Option<Vec<u64>>,
        samples: Option<u64>,
        seed: Option<u64>,
        threads: Option<usize>,
    ) -> Result<(Bound<'py, PyDict>, Bound<'py, PyAny>), Error> {
        let schema = self.grid.schema();
        if schema.uncertainty().is_none() {
            return Err(Error::Invalid(format!(
                "{}: no [uncertainty] section: add one with the uncertain parameters, \
                 `samples` and `seed` (docs/MODEL.md, \"Uncertainty\")",
                self.path.display()
            )));
        }
        let n = schema.variables().len();
        let mut candidates = Vec::new();
        match designs {
            None => {
                for i in index.unwrap_or_default() {
                    candidates.push(meha_explore::Candidate {
                        index: i,
                        values: self.grid.values_at(i)?,
                    });
                }
            }
            Some(designs) => {
                if let Some(ix) = &index
                    && ix.len() != designs.len()
                {
                    return Err(PyValueError::new_err(format!(
                        "robustness: {} indices for {} designs",
                        ix.len(),
                        designs.len()
                    ))
                    .into());
                }
                for (i, values) in designs.into_iter().enumerate() {
                    if values.len() != n {
                        return Err(Error::Invalid(format!(
                            "robustness: design {i} has {} values for the grid's {n} \
                             variables ({})",
                            values.len(),
                            schema
                                .variables()
                                .iter()
                                .map(|v| v.key)
                                .collect::<Vec<_>>()
                                .join(", ")
                        )));
                    }
                    candidates.push(meha_explore::Candidate {
                        index: index.as_ref().map_or(i as u64, |ix| ix[i]),
                        values,
                    });
                }
            }
        }
        let overrides = meha_explore::robust::Overrides { samples, seed };
        let u = meha_explore::robust::settings(schema, overrides)?;
        let threads = threads.unwrap_or(0);
        let r = detach(py, || {
            meha_explore::robust::evaluate(schema, &candidates, &u, threads, "python")
        })??;
        let out = PyDict::new(py);
        for (name, col) in meha_explore::robust::table::columns(schema, &r.rows) {
            out.set_item(name, column_to_py(py, col))?;
        }
        let json = serde_json::to_value(&r.summary)
            .map_err(|e| Error::Panic(format!("robust summary JSON: {e}")))?;
        Ok((out, json_to_py(py, &json)?))
    }

    fn __repr__(&self) -> String {
        format!(
            "Grid(name={:?}, path={:?}, designs={})",
            self.grid.name(),
            self.path.display().to_string(),
            self.grid.len()
        )
    }

    /// Pickling rebuilds the grid from its text.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let kw = PyDict::new(py);
        kw.set_item("text", &self.text)?;
        kw.set_item("path", self.path.as_path())?;
        Ok((PyTuple::empty(py), kw))
    }
}
