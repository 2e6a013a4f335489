//! # meha-py: `import meha`
//!
//! The native part (`meha._meha`) of the Python package `meha`: parameter classes, sizing,
//! simulation, frequency response, exploration and the Pareto filter, each a thin layer over meha-core and
//! meha-explore. Arguments are converted while holding the GIL; the work runs with the GIL
//! released ([`errors::detach`]) and long calls check for Ctrl-C between chunks. The
//! pure-Python package (`python/meha/`) re-exports everything and adds the result classes and
//! Dask support.

pub mod convert;
pub mod errors;
pub mod explore;
pub mod hypervolume;
pub mod optimize;
pub mod params;
pub mod pareto;
pub mod response;
pub mod simulate;
pub mod sizing;
pub mod spec;
pub mod units;

/// Native core of meha (import `meha`, not this module).
#[pyo3::pymodule(name = "_meha")]
mod meha_native {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::errors::{_panic_for_tests, ConfigError, DesignError, MehaError, SimulationError};
    #[pymodule_export]
    use crate::explore::PyGrid;
    #[pymodule_export]
    use crate::hypervolume::hypervolume;
    #[pymodule_export]
    use crate::optimize::optimize_run;
    #[pymodule_export]
    use crate::params::{PyAero, PyDesign, PyFluid, PyLimits, PyLoad, PyMotor, PyRequirement};
    #[pymodule_export]
    use crate::pareto::{pareto_front, pareto_order};
    #[pymodule_export]
    use crate::response::frequency_response_run;
    #[pymodule_export]
    use crate::simulate::simulate_run;
    #[pymodule_export]
    use crate::sizing::{size, size_many};
    #[pymodule_export]
    use crate::units::display_unit;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
