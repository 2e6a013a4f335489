//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002) as an ask/tell state machine: one
//! generation is one batch of designs, evaluated by the caller however it likes (in lanes, on
//! a thread pool, in any order), and told back in the batch's order.
//!
//! A generation, given the population `P` (size `N`) ranked by constraint domination and
//! crowding ([`ranking`]):
//! 1. **Selection**: binary tournaments as in Deb's reference code (constraint domination
//!    between the two contestants, then the larger crowding distance, then a fair coin;
//!    [`Tournament::Dominance`]), or by the crowded comparison of the paper's text (lower
//!    rank wins, then larger crowding distance, then a coin; [`Tournament::Rank`]). The
//!    contestants are consecutive pairs of random permutations of `P` (as in Deb's code),
//!    so every member enters two tournaments per permutation pair.
//! 2. **Variation**: each pair of winners is crossed by SBX with probability
//!    `crossover_probability`, else copied; each child is mutated polynomially, gene by gene
//!    with probability `mutation_probability` ([`operators`]).
//! 3. **Duplicates**: a child whose genes equal a member of `P` or an earlier child of the
//!    batch is changed in one free gene (a discrete gene to another level, a continuous one
//!    by a mutation), up to 16 times; it is kept as it is after that (a space with fewer
//!    designs than the population). Evaluations are not spent twice on one design.
//! 4. **Evaluation** by the caller: [`Nsga2::ask`] gives the batch, [`Nsga2::tell`] takes one
//!    [`Outcome`] per design. A failed design (it could not be sized, was rejected, diverged)
//!    is an infeasible outcome with its violation: it stays in the ranking and only loses
//!    to better ones, by Deb's rules.
//! 5. **Survival**: `P ∪ Q` is ranked; whole ranks fill the next `P` in order; the rank that
//!    does not fit whole gives its members of largest crowding distance (ties in random
//!    order).
//!
//! The first population is a Latin hypercube ([`sampling`]) of `N` designs.
//!
//! **Budget**: [`Budget::Generations`]`(G)` asks `G` batches of `N`, the initial one
//! included (pymoo's `n_gen`; `G·N` evaluations). [`Budget::Evaluations`]`(E)` asks batches
//! of `N` until `E` designs were told, the last batch cut to what is left.
//!
//! **Determinism**: all randomness of generation `g` comes from the ChaCha8 streams of
//! `(seed, g)` ([`random`](super::random)); nothing depends on threads, on the order the
//! caller evaluates a batch in, or on the process. The state ([`Nsga2`] is `Serialize` /
//! `Deserialize`, floats as IEEE bits) holds everything else, so a run serialised at any
//! point — between `tell` and `ask`, or with a batch asked but not told — and resumed
//! continues bit for bit as if never stopped.

use super::bits;
use super::error::SearchError;
use super::operators::{self, GeneBounds};
use super::outcome::Outcome;
use super::random::{Purpose, Stream};
use super::ranking::{self, Score, Standing};
use super::sampling;
use super::settings::{Budget, Settings, Tournament};
use super::variable::Problem;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::cmp::Ordering;
use std::collections::HashSet;

/// One evaluated design of the population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Member {
    evaluation: u64,
    generation: u64,
    #[serde(with = "bits::vec")]
    genes: Vec<f64>,
    #[serde(skip)]
    values: Vec<f64>,
    outcome: Outcome,
    rank: u32,
    #[serde(with = "bits::scalar")]
    crowding: f64,
}

impl Member {
    /// Position of this design in the order of evaluation over the whole run (0-based: the
    /// batch of generation `g` holds evaluations `first_evaluation..first_evaluation + len`).
    pub fn evaluation(&self) -> u64 {
        self.evaluation
    }

    /// The generation whose batch it came in.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The variable values of the design.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// What its evaluation gave.
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }

    /// Its rank by constraint domination (0 is the best).
    pub fn rank(&self) -> u32 {
        self.rank
    }

    /// Its crowding distance in its rank (`+∞` at the ends of a feasible front).
    pub fn crowding(&self) -> f64 {
        self.crowding
    }

    fn standing(&self) -> Standing {
        Standing {
            rank: self.rank,
            crowding: self.crowding,
        }
    }
}

/// The designs of one generation, to evaluate and tell back in this order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Batch {
    generation: u64,
    first_evaluation: u64,
    #[serde(with = "bits::rows")]
    genes: Vec<Vec<f64>>,
    #[serde(skip)]
    values: Vec<Vec<f64>>,
}

impl Batch {
    /// The generation (0 is the initial population).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The evaluation number of the first design (designs are numbered over the run).
    pub fn first_evaluation(&self) -> u64 {
        self.first_evaluation
    }

    /// The variable values of each design, in the problem's variable order.
    pub fn designs(&self) -> &[Vec<f64>] {
        &self.values
    }

    /// Designs in the batch.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the batch is empty (never, for a batch from [`Nsga2::ask`]).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// What [`Nsga2::tell`] reports of the generation it completed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// The generation just completed (0 is the initial population).
    pub generation: u64,
    /// Evaluations told so far.
    pub evaluations: u64,
    /// Feasible members of the population.
    pub feasible: usize,
    /// Members of the population on its feasible Pareto front (rank 0 and feasible).
    pub front: usize,
}

/// Everything a search is, as it is serialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct State {
    problem: Problem,
    settings: Settings,
    /// Batches told so far (= the generation of the next batch).
    generation: u64,
    evaluations: u64,
    population: Vec<Member>,
    pending: Option<Batch>,
}

/// An NSGA-II search (see the module docs). Serialise it to checkpoint a run; a deserialised
/// search is checked like a new one.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2 {
    state: State,
    bounds: Vec<GeneBounds>,
}

impl Serialize for Nsga2 {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.state.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Nsga2 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Nsga2, D::Error> {
        let state = State::deserialize(d)?;
        Nsga2::from_state(state).map_err(serde::de::Error::custom)
    }
}

/// A child may be changed this many times to differ from every design it would repeat.
const DUPLICATE_TRIES: usize = 16;

impl Nsga2 {
    /// A search of `problem` with `settings`, before its first batch.
    pub fn new(problem: Problem, settings: Settings) -> Result<Nsga2, SearchError> {
        Nsga2::from_state(State {
            problem,
            settings,
            generation: 0,
            evaluations: 0,
            population: Vec::new(),
            pending: None,
        })
    }

    fn from_state(mut state: State) -> Result<Nsga2, SearchError> {
        state.problem.check()?;
        state.settings.check()?;
        let m = state.problem.objectives();
        for (i, member) in state.population.iter_mut().enumerate() {
            if !state.problem.genes_valid(&member.genes) {
                return Err(SearchError::State {
                    what: "population member",
                    index: i,
                });
            }
            member.outcome.check(i, m)?;
            member.values = state.problem.decode(&member.genes);
        }
        if let Some(batch) = &mut state.pending {
            if let Some(i) = (0..batch.genes.len().max(1)).find(|&i| {
                batch
                    .genes
                    .get(i)
                    .is_none_or(|g| !state.problem.genes_valid(g))
            }) {
                return Err(SearchError::State {
                    what: "pending design",
                    index: i,
                });
            }
            batch.values = batch
                .genes
                .iter()
                .map(|g| state.problem.decode(g))
                .collect();
        }
        let bounds = GeneBounds::of(state.problem.variables());
        Ok(Nsga2 { state, bounds })
    }

    /// The problem searched.
    pub fn problem(&self) -> &Problem {
        &self.state.problem
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.state.settings
    }

    /// Generations completed (batches told).
    pub fn generation(&self) -> u64 {
        self.state.generation
    }

    /// Evaluations told so far.
    pub fn evaluations(&self) -> u64 {
        self.state.evaluations
    }

    /// The current population, best ranks first (empty before the first `tell`).
    pub fn population(&self) -> &[Member] {
        &self.state.population
    }

    /// The population's feasible Pareto front (rank 0, feasible).
    pub fn front(&self) -> impl Iterator<Item = &Member> {
        self.state
            .population
            .iter()
            .filter(|m| m.rank == 0 && m.outcome.is_feasible())
    }

    /// The batch asked and not yet told, if any.
    pub fn pending(&self) -> Option<&Batch> {
        self.state.pending.as_ref()
    }

    /// Whether the budget is spent (nothing asked and nothing more to ask).
    pub fn is_done(&self) -> bool {
        self.state.pending.is_none() && self.next_batch_size().is_none()
    }

    fn next_batch_size(&self) -> Option<usize> {
        let n = self.state.settings.population;
        match self.state.settings.budget {
            Budget::Generations(g) => (self.state.generation < g).then_some(n),
            Budget::Evaluations(e) => {
                let left = e.saturating_sub(self.state.evaluations);
                (left > 0).then(|| n.min(usize::try_from(left).unwrap_or(usize::MAX)))
            }
        }
    }

    /// The designs of the next generation, or `None` when the budget is spent. Asking again
    /// before [`tell`](Nsga2::tell) gives the same batch.
    pub fn ask(&mut self) -> Option<&Batch> {
        if self.state.pending.is_none() {
            let size = self.next_batch_size()?;
            let s = &self.state.settings;
            let mut rng = Stream::new(s.seed, self.state.generation, Purpose::Ask);
            let genes = if self.state.population.is_empty() {
                self.initial(size, &mut rng)
            } else {
                self.offspring(size, &mut rng)
            };
            let values = genes.iter().map(|g| self.state.problem.decode(g)).collect();
            self.state.pending = Some(Batch {
                generation: self.state.generation,
                first_evaluation: self.state.evaluations,
                genes,
                values,
            });
        }
        self.state.pending.as_ref()
    }

    /// Whether [`Nsga2::tell`] takes `outcomes` (the error it would give, without changing
    /// anything): a batch is pending, one outcome per design, each with the problem's
    /// number of finite objectives and a finite, non-negative violation.
    pub fn check(&self, outcomes: &[Outcome]) -> Result<(), SearchError> {
        let batch = self
            .state
            .pending
            .as_ref()
            .ok_or(SearchError::NoPendingBatch)?;
        if outcomes.len() != batch.len() {
            return Err(SearchError::BatchLength {
                expected: batch.len(),
                got: outcomes.len(),
            });
        }
        let m = self.state.problem.objectives();
        for (i, o) in outcomes.iter().enumerate() {
            o.check(i, m)?;
        }
        Ok(())
    }

    /// The outcomes of the pending batch, one per design in the batch's order. On an error
    /// nothing changes (the batch stays pending).
    pub fn tell(&mut self, outcomes: &[Outcome]) -> Result<Progress, SearchError> {
        self.check(outcomes)?;
        let Some(batch) = self.state.pending.take() else {
            return Err(SearchError::NoPendingBatch);
        };
        let told = batch.len() as u64;
        let mut pool = std::mem::take(&mut self.state.population);
        pool.extend(
            batch
                .genes
                .into_iter()
                .zip(batch.values)
                .zip(outcomes)
                .enumerate()
                .map(|(i, ((genes, values), outcome))| Member {
                    evaluation: batch.first_evaluation + i as u64,
                    generation: batch.generation,
                    genes,
                    values,
                    outcome: outcome.clone(),
                    rank: 0,
                    crowding: 0.0,
                }),
        );
        let s = &self.state.settings;
        let mut rng = Stream::new(s.seed, self.state.generation, Purpose::Survival);
        self.state.population =
            survive(pool, s.population, self.state.problem.maximize(), &mut rng);
        let progress = Progress {
            generation: self.state.generation,
            evaluations: self.state.evaluations + told,
            feasible: self
                .state
                .population
                .iter()
                .filter(|m| m.outcome.is_feasible())
                .count(),
            front: self.front().count(),
        };
        self.state.generation += 1;
        self.state.evaluations += told;
        Ok(progress)
    }

    /// One generation through `evaluate` (which gets the batch and returns its outcomes in
    /// order); `None` when the budget is spent.
    pub fn step<F>(&mut self, evaluate: F) -> Result<Option<Progress>, SearchError>
    where
        F: FnOnce(&Batch) -> Vec<Outcome>,
    {
        let Some(batch) = self.ask() else {
            return Ok(None);
        };
        let outcomes = evaluate(batch);
        self.tell(&outcomes).map(Some)
    }

    /// Generations through `evaluate` until the budget is spent.
    pub fn run<F>(&mut self, mut evaluate: F) -> Result<(), SearchError>
    where
        F: FnMut(&Batch) -> Vec<Outcome>,
    {
        while self.step(&mut evaluate)?.is_some() {}
        Ok(())
    }

    fn initial(&self, size: usize, rng: &mut Stream) -> Vec<Vec<f64>> {
        let s = &self.state.settings;
        let mut seen = HashSet::new();
        sampling::sample(s.initial, size, &self.bounds, rng)
            .into_iter()
            .map(|mut g| {
                self.distinct(&mut g, &mut seen, rng);
                g
            })
            .collect()
    }

    fn offspring(&self, size: usize, rng: &mut Stream) -> Vec<Vec<f64>> {
        let s = &self.state.settings;
        let pop = &self.state.population;
        let pairs = size.div_ceil(2);
        // Contestants: consecutive pairs of concatenated random permutations.
        let mut contestants = Vec::with_capacity(4 * pairs + pop.len());
        while contestants.len() < 4 * pairs {
            contestants.extend(rng.permutation(pop.len()));
        }
        let parents: Vec<usize> = contestants[..4 * pairs]
            .chunks_exact(2)
            .map(|c| {
                let (a, b) = (c[0], c[1]);
                let order = match s.tournament {
                    Tournament::Dominance => {
                        tournament(&pop[a], &pop[b], self.state.problem.maximize())
                    }
                    Tournament::Rank => {
                        ranking::crowded_cmp(&pop[a].standing(), &pop[b].standing())
                    }
                };
                match order {
                    Ordering::Less => a,
                    Ordering::Greater => b,
                    Ordering::Equal => {
                        if rng.chance(0.5) {
                            a
                        } else {
                            b
                        }
                    }
                }
            })
            .collect();
        let pm = s
            .mutation_probability
            .unwrap_or(1.0 / self.bounds.len() as f64);
        let mut seen: HashSet<Vec<u64>> = pop.iter().map(|m| key(&m.genes)).collect();
        let mut out = Vec::with_capacity(size);
        for pair in parents.chunks_exact(2) {
            let (a, b) = (&pop[pair[0]].genes, &pop[pair[1]].genes);
            let (c1, c2) = if rng.chance(s.crossover_probability) {
                operators::sbx(a, b, &self.bounds, s.crossover_eta, rng)
            } else {
                (a.clone(), b.clone())
            };
            for mut child in [c1, c2] {
                if out.len() == size {
                    break;
                }
                operators::mutate(&mut child, &self.bounds, s.mutation_eta, pm, rng);
                self.distinct(&mut child, &mut seen, rng);
                out.push(child);
            }
        }
        out
    }

    /// Changes `genes` until it is not in `seen` (at most [`DUPLICATE_TRIES`] times), then
    /// records it.
    fn distinct(&self, genes: &mut [f64], seen: &mut HashSet<Vec<u64>>, rng: &mut Stream) {
        let eta = self.state.settings.mutation_eta;
        for _ in 0..DUPLICATE_TRIES {
            if !seen.contains(&key(genes)) {
                break;
            }
            operators::perturb(genes, &self.bounds, eta, rng);
        }
        seen.insert(key(genes));
    }
}

/// Deb's binary tournament (the NSGA-II reference code's `tournament`, also pymoo's
/// `comp_by_dom_and_crowding`): `Less` when `a` wins. Constraint domination between the
/// two — feasible beats infeasible, the smaller violation wins between infeasible ones,
/// Pareto dominance between feasible ones — then the larger crowding distance; `Equal`
/// (a coin) when neither decides.
fn tournament(a: &Member, b: &Member, maximize: &[bool]) -> Ordering {
    let by_domination = match (a.outcome.objectives(), b.outcome.objectives()) {
        (Some(x), Some(y)) if a.outcome.is_feasible() && b.outcome.is_feasible() => {
            ranking::dominance(x, y, maximize)
        }
        _ => match (a.outcome.is_feasible(), b.outcome.is_feasible()) {
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            _ => a.outcome.violation().total_cmp(&b.outcome.violation()),
        },
    };
    by_domination.then_with(|| b.crowding.total_cmp(&a.crowding))
}

/// Bitwise identity of a design (−0.0 folded into 0.0).
fn key(genes: &[f64]) -> Vec<u64> {
    genes.iter().map(|&g| (g + 0.0).to_bits()).collect()
}

/// NSGA-II survival of `pool` down to `n` members (see the module docs), best ranks first.
fn survive(pool: Vec<Member>, n: usize, maximize: &[bool], rng: &mut Stream) -> Vec<Member> {
    let scores: Vec<Score<'_>> = pool
        .iter()
        .map(|m| Score {
            objectives: m.outcome.objectives(),
            violation: m.outcome.violation(),
        })
        .collect();
    let standings = ranking::standings(&scores, maximize);
    let mut order: Vec<usize> = (0..pool.len()).collect();
    order.sort_by_key(|&i| (standings[i].rank, i));
    let mut chosen: Vec<usize> = Vec::with_capacity(n);
    let mut start = 0;
    while start < order.len() && chosen.len() < n {
        let rank = standings[order[start]].rank;
        let end = start
            + order[start..]
                .iter()
                .take_while(|&&i| standings[i].rank == rank)
                .count();
        let front = &order[start..end];
        if chosen.len() + front.len() <= n {
            chosen.extend_from_slice(front);
        } else {
            // The rank that does not fit: largest crowding first, ties in random order.
            let mut last = front.to_vec();
            rng.shuffle(&mut last);
            last.sort_by(|&a, &b| standings[b].crowding.total_cmp(&standings[a].crowding));
            chosen.extend_from_slice(&last[..n - chosen.len()]);
        }
        start = end;
    }
    let mut place = vec![None; standings.len()];
    for (k, &i) in chosen.iter().enumerate() {
        place[i] = Some(k);
    }
    let mut survivors: Vec<(usize, Member)> = pool
        .into_iter()
        .enumerate()
        .filter_map(|(i, mut m)| {
            m.rank = standings[i].rank;
            m.crowding = standings[i].crowding;
            place[i].map(|k| (k, m))
        })
        .collect();
    survivors.sort_unstable_by_key(|&(k, _)| k);
    survivors.into_iter().map(|(_, m)| m).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::sampling::Initial;
    use crate::search::variable::Variable;

    fn problem() -> Problem {
        Problem::new(
            vec![Variable::Continuous { min: 0.0, max: 1.0 }; 2],
            vec![false, false],
        )
        .expect("valid")
    }

    #[test]
    fn bad_settings_are_errors_naming_the_setting() {
        let base = Settings::new(10, Budget::Generations(5), 1);
        let cases: Vec<(Settings, &str)> = vec![
            (
                Settings {
                    population: 1,
                    ..base.clone()
                },
                "population 1 is below 2",
            ),
            (
                Settings {
                    budget: Budget::Evaluations(9),
                    ..base.clone()
                },
                "budget of 9 evaluations is below the population of 10",
            ),
            (
                Settings {
                    budget: Budget::Generations(0),
                    ..base.clone()
                },
                "budget of 0 evaluations",
            ),
            (
                Settings {
                    crossover_probability: 1.5,
                    ..base.clone()
                },
                "`crossover_probability` = 1.5 is outside [0, 1]",
            ),
            (
                Settings {
                    mutation_probability: Some(-0.1),
                    ..base.clone()
                },
                "`mutation_probability` = -0.1",
            ),
            (
                Settings {
                    crossover_eta: f64::INFINITY,
                    ..base.clone()
                },
                "`crossover_eta` = inf",
            ),
            (
                Settings {
                    mutation_eta: -1.0,
                    ..base.clone()
                },
                "`mutation_eta` = -1",
            ),
        ];
        for (settings, text) in cases {
            let e = Nsga2::new(problem(), settings).expect_err("refused");
            assert!(e.to_string().contains(text), "{e} (expected {text})");
        }
    }

    fn member(outcome: Outcome, rank: u32, crowding: f64) -> Member {
        Member {
            evaluation: 0,
            generation: 0,
            genes: vec![0.5, 0.5],
            values: vec![0.5, 0.5],
            outcome,
            rank,
            crowding,
        }
    }

    #[test]
    fn tournament_is_constraint_domination_then_crowding() {
        let max = [false, true]; // minimise f1, maximise f2
        let f =
            |a: f64, b: f64, rank, crowding| member(Outcome::feasible(vec![a, b]), rank, crowding);
        // Neither dominates (a better in f1, b in f2): the larger crowding wins, whatever
        // the ranks (the crowded comparison would take the lower rank).
        let a = f(1.0, 1.0, 3, 2.0);
        let b = f(2.0, 2.0, 0, 0.5);
        assert_eq!(tournament(&a, &b, &max), Ordering::Less);
        assert_eq!(
            ranking::crowded_cmp(&a.standing(), &b.standing()),
            Ordering::Greater
        );
        // Dominance decides before crowding, in the problem's directions.
        let c = f(1.0, 2.0, 0, 0.0);
        assert_eq!(tournament(&c, &b, &max), Ordering::Less);
        assert_eq!(tournament(&b, &c, &max), Ordering::Greater);
        // Equal objectives and crowding: a coin (Equal).
        assert_eq!(tournament(&b, &b.clone(), &max), Ordering::Equal);
        // Feasible beats infeasible, however good the infeasible one's objectives; the
        // smaller violation wins between infeasible ones, with or without objectives.
        let bad = member(
            Outcome::Evaluated {
                objectives: vec![0.0, 9.0],
                violation: 0.5,
            },
            9,
            f64::INFINITY,
        );
        let failed = member(Outcome::Failed { violation: 0.2 }, 8, 0.0);
        assert_eq!(tournament(&b, &bad, &max), Ordering::Less);
        assert_eq!(tournament(&failed, &bad, &max), Ordering::Less);
        assert_eq!(tournament(&bad, &failed, &max), Ordering::Greater);
        assert_eq!(tournament(&failed, &failed.clone(), &max), Ordering::Equal);
    }

    #[test]
    fn a_checkpoint_from_before_the_tournament_setting_resumes_with_the_rank_tournament() {
        let s = Nsga2::new(problem(), Settings::new(6, Budget::Generations(3), 4)).expect("ok");
        assert_eq!(s.settings().tournament, Tournament::Dominance);
        let mut json: serde_json::Value = serde_json::to_value(&s).expect("serialise");
        let removed = json["settings"]
            .as_object_mut()
            .and_then(|o| o.remove("tournament"));
        assert_eq!(removed, Some(serde_json::json!("dominance")));
        let old: Nsga2 = serde_json::from_value(json).expect("deserialise");
        assert_eq!(old.settings().tournament, Tournament::Rank);
    }

    #[test]
    fn ask_is_idempotent_until_tell() {
        let mut s = Nsga2::new(problem(), Settings::new(6, Budget::Generations(3), 4)).expect("ok");
        let a = s.ask().cloned().expect("batch");
        assert_eq!(s.ask(), Some(&a));
        assert_eq!((a.generation(), a.first_evaluation(), a.len()), (0, 0, 6));
        let o: Vec<Outcome> = a
            .designs()
            .iter()
            .map(|d| Outcome::feasible(vec![d[0], 1.0 - d[0]]))
            .collect();
        let p = s.tell(&o).expect("tell");
        assert_eq!(
            (p.generation, p.evaluations, p.feasible, p.front),
            (0, 6, 6, 6)
        );
        let b = s.ask().cloned().expect("batch");
        assert_eq!((b.generation(), b.first_evaluation()), (1, 6));
        assert_ne!(a, b);
    }

    /// `check` gives the error `tell` gives, and neither changes the search: the batch
    /// stays pending (what lets a search run absorb a generation while it is told).
    #[test]
    fn check_refuses_what_tell_refuses_and_changes_nothing() {
        let mut s = Nsga2::new(problem(), Settings::new(4, Budget::Generations(2), 3)).expect("ok");
        assert!(matches!(s.check(&[]), Err(SearchError::NoPendingBatch)));
        let a = s.ask().cloned().expect("batch");
        let good: Vec<Outcome> = a
            .designs()
            .iter()
            .map(|d| Outcome::feasible(vec![d[0], 1.0 - d[0]]))
            .collect();
        let mut nan = good.clone();
        nan[2] = Outcome::feasible(vec![f64::NAN, 0.0]);
        let before = serde_json::to_string(&s).expect("state");
        for bad in [&good[..3], &nan[..]] {
            let checked = s.check(bad).expect_err("refused");
            let told = s.tell(bad).expect_err("refused");
            assert_eq!(checked.to_string(), told.to_string());
            assert_eq!(serde_json::to_string(&s).expect("state"), before);
        }
        assert!(matches!(
            s.check(&nan),
            Err(SearchError::NonFiniteObjective { design: 2, .. })
        ));
        s.check(&good).expect("accepted");
        assert_eq!(serde_json::to_string(&s).expect("state"), before);
        s.tell(&good).expect("told");
    }

    #[test]
    fn latin_hypercube_start_is_stratified_and_random_is_not() {
        // 50 designs: the Latin hypercube puts one in each 1/50 stratum of x0; 50 random
        // draws fill all 50 strata with probability 50!/50⁵⁰ ≈ 3e-21.
        let strata = |initial| {
            let mut settings = Settings::new(50, Budget::Generations(1), 8);
            settings.initial = initial;
            let mut s = Nsga2::new(problem(), settings).expect("ok");
            let b = s.ask().expect("batch");
            assert!(
                b.designs()
                    .iter()
                    .flatten()
                    .all(|x| (0.0..=1.0).contains(x))
            );
            let mut k: Vec<usize> = b.designs().iter().map(|d| (d[0] * 50.0) as usize).collect();
            k.sort_unstable();
            k.dedup();
            k.len()
        };
        assert_eq!(strata(Initial::LatinHypercube), 50);
        assert!(strata(Initial::Random) < 50);
    }
}
