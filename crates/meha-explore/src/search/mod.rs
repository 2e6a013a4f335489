//! Search beyond grids: NSGA-II over continuous, integer and discrete variables, and the
//! exact hypervolume its progress is measured by.
//!
//! A pure module: no I/O, no file format. The explorer builds a [`Problem`] from its schema,
//! asks [`Nsga2`] for a generation's designs, evaluates them as one batch through its own
//! evaluate path, and tells the outcomes back:
//!
//! ```
//! use meha_explore::search::{Budget, Nsga2, Outcome, Problem, Settings, Variable};
//!
//! // Minimise (x², (x − 2)²) over x ∈ [−5, 5] (Schaffer's problem), and a choice y.
//! let problem = Problem::new(
//!     vec![
//!         Variable::Continuous { min: -5.0, max: 5.0 },
//!         Variable::Choice { values: vec![0.5, 1.0, 2.0] },
//!     ],
//!     vec![false, false],
//! )?;
//! let mut search = Nsga2::new(problem, Settings::new(20, Budget::Generations(10), 1))?;
//! while let Some(batch) = search.ask() {
//!     let outcomes: Vec<Outcome> = batch
//!         .designs()
//!         .iter()
//!         .map(|d| Outcome::feasible(vec![d[0] * d[0] * d[1], (d[0] - 2.0).powi(2)]))
//!         .collect();
//!     search.tell(&outcomes)?;
//! }
//! assert_eq!(search.evaluations(), 200);
//! assert!(search.front().all(|m| m.values()[1] == 0.5)); // the smallest factor wins
//! # Ok::<(), meha_explore::search::SearchError>(())
//! ```
//!
//! * [`variable`]: the four kinds of variable ([`Variable`]) and the [`Problem`].
//! * [`nsga2`]: the algorithm as an ask/tell state machine ([`Nsga2`], [`Batch`],
//!   [`Member`], [`Progress`]), serialisable for checkpoints.
//! * [`settings`]: [`Settings`] and [`Budget`]; [`outcome`]: what is told of a design
//!   ([`Outcome`]).
//! * [`operators`]: SBX and polynomial mutation, and their integer-aware use.
//! * [`sampling`]: the Latin hypercube start ([`Initial`]).
//! * [`ranking`]: constraint domination, non-dominated sorting, crowding distance.
//! * [`hypervolume`](mod@hypervolume): exact hypervolume in any number of objectives (2-D sweep, 3-D HV3D)
//!   and the normalisation convention ([`Hypervolume`]).
//! * [`random`]: the seeded ChaCha8 streams.
//!
//! ## Why a module of ours
//!
//! Checked first, on crates.io and docs.rs (the versions named):
//! * **moors** 0.2 (moo-rs): NSGA-II with a batch fitness closure over an `ndarray`
//!   population and constraints as closures, but no checkpoint (no serde state, the
//!   generator inside), genes as one `f64` matrix (integer and choice variables need
//!   operators of one's own), `faer`/`ndarray` as dependencies, and `StdRng`, which `rand`
//!   documents as not reproducible across versions.
//! * **nsga_rs** 1.4 (formerly optirustic): mixed variables, constraints, JSON resume of the
//!   population history and hypervolume, but evaluation is one individual per call through
//!   its own rayon loop (not a batch the explorer's lanes can take), resume seeds a new run
//!   with a saved population and a fresh generator (not a bit-identical continuation), and
//!   its hypervolume is an LGPL C library
//!   built by a `-sys` crate; it also pulls in gnuplot, chrono and nalgebra 0.33.
//! * **heuropt** 0.11: NSGA-II with `Evaluation { objectives, constraint_violation }` and a
//!   seed, but per-decision evaluation (`Problem::evaluate(&decision)`), no ask/tell, no
//!   serialisable run state, and `StdRng`.
//! * The smaller `nsga` 0.1 and `optimization-algorithms` crates: continuous only, no
//!   constraints or no checkpoint.
//!
//! None evaluates a population as one batch the caller controls *and* resumes bit for bit,
//! which the explorer needs (its generations run through the lanes, and Ctrl-C must
//! checkpoint at a generation boundary). For hypervolume the exact crates found are the LGPL
//! C wrappers `hv-fonseca-et-al-2006-sys` and `hv-wfg-sys` (GPL): a C build and a licence
//! that does not fit MIT/Apache-2.0; the 2-D sweep and HV3D here are a few dozen lines each.
//! What we do use: `rand_chacha` for the random streams.

pub(crate) mod bits;
pub mod error;
pub mod hypervolume;
pub mod nsga2;
pub mod operators;
pub mod outcome;
pub mod random;
pub mod ranking;
pub mod sampling;
pub mod settings;
pub mod variable;

pub use error::SearchError;
pub use hypervolume::{Hypervolume, hypervolume};
pub use nsga2::{Batch, Member, Nsga2, Progress};
pub use outcome::Outcome;
pub use sampling::Initial;
pub use settings::{Budget, Settings, Tournament};
pub use variable::{Problem, Variable};
