//! The bandwidth searches' rounds ([`search_many`], [`search_many_scouted`]): every round
//! of all searches one batch of lockstep lanes; with [`Scouts`] (the explorer's searches) the
//! crossing is first located by cheap coarse-step runs and the final bracket is made of
//! definition runs only (docs/MODEL.md, "How the search steps": *Scouts*). The rules of one
//! search are [`super::search`]'s.

use super::search::{MAX_ROUNDS, MAX_STEP_UP, Search, SearchJob, SearchResult, secant_beyond};
use super::sine::{SineJob, SineSteps, sine_points_probed};
use super::{BRACKET, CEILING_HZ, FLOOR_FRACTION, ResponsePoint};
use crate::error::SimError;
use crate::scenario::prepare::Probe;
use crate::scenario::run::TRANSIENT_S;

/// Scout runs of a search (issue 16; docs/MODEL.md, "How the search steps"): cheap sine
/// runs — coarser steps than the definition's run, and a shorter cold transient if set —
/// that locate the crossing before any definition run is spent. A scouted search brackets
/// the crossing with scouts (the rules of an unscouted search) until their bracket is within
/// [`Scouts::bracket`], then places two definition runs straddling the scouts' predicted
/// crossing (moved by [`Scouts::shift`]) at ±0.45 % of the final bracket's width; from there
/// on only definition runs count: a scout is never an end of the final bracket and never
/// enters its interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scouts {
    /// Cold transient of a scout run before its scored period (s).
    pub transient_s: f64,
    /// The steps the factors below multiply: [`SCOUT_BASE_STEPS`], the search runs' steps
    /// the scouts were tuned on (not the definition runs' own steps, which are coarser since
    /// round eight).
    pub base: SineSteps,
    /// Factor on the largest window and transient steps of `base` (–, ≥ 1).
    pub coarsen: f64,
    /// Factor on its stability fractions (–, ≥ 1).
    pub safety: f64,
    /// The scouting ends once its bracket is within this (hi/lo, –, ≥ [`BRACKET`]).
    pub bracket: f64,
    /// Where the two definition runs straddle, relative to the scouts' predicted crossing
    /// (ln f, –): minus the scouts' typical bias (0: at their crossing).
    pub shift: f64,
    /// Step factor of the scouts' bracketing after their first point (–, > 1; `None`: the
    /// job's own, [`SearchJob::step`]). Without a typical slope the first outward step.
    pub step: Option<f64>,
}

impl Scouts {
    /// The steps of a scout run.
    fn steps(self) -> SineSteps {
        self.base.coarsened(self.coarsen, self.safety)
    }
}

/// The steps [`Scouts::coarsen`] and [`Scouts::safety`] multiply (issue 16): both search
/// runs' steps of round seven, window and transient 2e-4 s bounded by 0.1 × and 0.15 × the
/// stability limit, on which the scouts' factors were checked (docs/MODEL.md, *Scouts*).
/// Since round eight the definition runs' transients are coarser (3e-4 s at ±4°, 4e-4 s at
/// ±20°, [`super::SMALL_SIGNAL_STEPS`], [`super::LARGE_SIGNAL_STEPS`]) and their ±20° window
/// too; the scouts keep these absolute steps (×3: 6e-4 s at ±4°, ×5: 1e-3 s at ±20°), so
/// that their bias and the share of pairs that close stay as measured.
pub const SCOUT_BASE_STEPS: SineSteps = SineSteps {
    window_s: 2e-4,
    window_safety: 0.1,
    transient_s: 2e-4,
    transient_safety: 0.15,
};

/// Most scouts of one search (–): past them the search goes on unscouted from its first
/// guess. On the tuning cut a search takes 2–8 scouts (3.5–4 on average); one of
/// `examples/grid.toml`'s gear-1 designs, whose ±20° margin crosses zero more than once,
/// went on scouting until [`MAX_ROUNDS`].
pub const MAX_SCOUTS: usize = 10;

/// The scouts of the small-signal (±4°) searches (issue 16; docs/MODEL.md, "How the search
/// steps"): steps 3× [`SCOUT_BASE_STEPS`] (window and transient 6e-4 s; tuned as 5× the
/// 1.33e-4 / 1e-4 s steps before, re-checked on the 2e-4 s ones) bounded by 3× its
/// stability fractions (window ≤ 0.3 ×, transient ≤ 0.45 × the limit), scouting to a 3 %
/// bracket. Since round nine a cold transient of 0.12 s (the definition's 0.2 s before), the
/// pair straddling the scouts' crossing moved down by their bias, 0.2 % (`shift`): with the
/// shorter transient the scouts put the crossing high (bandwidth / scouts' crossing − 1:
/// median −0.15 %, p10 −0.71 %, p90 +0.16 % on the tuning cut; at 0.2 s +0.01 / −0.34 /
/// +0.19 %). On the whole tuning cut (8 876 searches) 4 355 → 3 854 plant steps per search
/// (−11.5 %; unscouted 5 587), the pair closing 84 % (89 % before); on the bench's spread
/// 5 238 → 4 807 (−8.2 %). A 0.15 s transient (shift −0.17 %): 3 977 / 4 837; 0.1 s
/// (−0.2 %): 3 928, its pair closing 72 %. And the scouts' first step from the guess the
/// size of their bracket, ×1.03 (`step`; the definition's [`super::GUESS_STEP`] ×1.1
/// before): a guess within 3 % below or above the crossing is bracketed by the second
/// scout; 3 854 → 3 652 on the cut (−5.2 %; 3.38 scouts per search against 3.88), 4 807 →
/// 4 741 on the spread (×1.02: 3 746 / 4 845, ×1.05: 3 851, ×1.15: 4 058).
pub const SMALL_SIGNAL_SCOUTS: Scouts = Scouts {
    transient_s: 0.12,
    base: SCOUT_BASE_STEPS,
    coarsen: 3.0,
    safety: 3.0,
    bracket: 1.03,
    shift: -0.002,
    step: Some(1.03),
};

/// The scouts of the large-signal (±20°) searches (issue 16; docs/MODEL.md, "How the search
/// steps"): the definition's 0.2 s transient (a 0.1 or 0.15 s one misses the settling
/// ±20° runs' crossing: its pair closes ≤ 15 % of the searches; in round nine 0.15 s
/// shifted by −1 % 5 151 plant steps per search, 0.17 s by −0.4 % 4 917, against 4 582),
/// no shift (±0.2 %: 4 638 / 4 698), steps 5×
/// [`SCOUT_BASE_STEPS`] (window and transient 1e-3 s; tuned as 8× the 2e-4 / 1e-4 s steps
/// before, re-checked on the 2e-4 / 2e-4 s ones) bounded by 3× its stability fractions, scouting to a 6 %
/// bracket. On the tuning cut −40.7 % plant steps per ±20° search (13 465 → 7 985; on the
/// 2e-4 s steps −34.0 %, 8 895 → 5 874 on every 5th of the cut).
pub const LARGE_SIGNAL_SCOUTS: Scouts = Scouts {
    transient_s: 0.2,
    base: SCOUT_BASE_STEPS,
    coarsen: 5.0,
    safety: 3.0,
    bracket: 1.06,
    shift: 0.0,
    step: None,
};

/// The scouts of a bandwidth search at ±`amplitude_deg`: [`LARGE_SIGNAL_SCOUTS`] at ±20°,
/// [`SMALL_SIGNAL_SCOUTS`] at ±4°, none at any other amplitude (its runs are at the
/// tracking run's step, [`super::search_steps`]).
pub fn search_scouts(amplitude_deg: f64) -> Option<Scouts> {
    if (amplitude_deg - 20.0).abs() < 1e-9 {
        Some(LARGE_SIGNAL_SCOUTS)
    } else if (amplitude_deg - super::SMALL_SIGNAL_AMPLITUDE_DEG).abs() < 1e-9 {
        Some(SMALL_SIGNAL_SCOUTS)
    } else {
        None
    }
}

/// One sine run of a search, in the order simulated ([`search_many_traced`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRun {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// A scout run (false: a definition run, crest start, 0.2 s cold transient).
    pub scout: bool,
    /// Its plant steps (–).
    pub steps: usize,
    /// Its point (a diverged run fails the criterion: zero gain, 180° lag); `None` when it
    /// ended the search with an error.
    pub point: Option<ResponsePoint>,
}

/// Where a scouted search stands.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Bracketing with scouts.
    Scouting,
    /// The two definition runs straddling the scouts' crossing are simulated.
    Pair,
    /// Definition runs only (the rules of an unscouted search).
    Definition,
}

/// One search of [`search_many_traced`]: the definition runs' search, the scouts' while
/// scouting.
struct Entry {
    def: Search,
    scout: Option<Search>,
    phase: Phase,
    /// ln of [`Scouts::bracket`].
    scout_bracket: f64,
    /// [`Scouts::shift`].
    shift: f64,
    /// The first guess (Hz, between floor and ceiling).
    guess: f64,
    /// The definition runs of the pair (phase [`Phase::Pair`]).
    pair: Vec<ResponsePoint>,
    /// The scouts' slope of the margin against ln f across their last bracket (negative;
    /// `None` without one).
    scout_slope: Option<f64>,
    trace: Vec<SearchRun>,
}

impl Entry {
    /// The runs to simulate next (frequency, scout?); none when the search is done.
    fn propose(&mut self, tmp: &mut Vec<f64>, out: &mut Vec<(f64, bool)>) {
        if self.def.done.is_some() {
            return;
        }
        let (floor, ceiling) = (self.def.floor, self.def.ceiling);
        match self.phase {
            Phase::Scouting => {
                let sc = self
                    .scout
                    .as_mut()
                    .expect("a scouting search has its scouts");
                let near = match (sc.lo, sc.hi) {
                    (Some(lo), Some(hi))
                        if (hi.frequency_hz / lo.frequency_hz).ln() <= self.scout_bracket =>
                    {
                        Some(sc.predict(lo, hi).0)
                    }
                    _ => None,
                };
                if let (Some(lo), Some(hi)) = (sc.lo, sc.hi) {
                    let (a, b) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
                    let (ma, mb) = (
                        lo.margin().clamp(-10.0, 10.0),
                        hi.margin().clamp(-10.0, 10.0),
                    );
                    let slope = (mb - ma) / (b - a);
                    self.scout_slope = (slope.is_finite() && slope < 0.0).then_some(slope);
                }
                let near = if let Some(x) = near {
                    Ok(x)
                } else if self.def.scouts >= MAX_SCOUTS {
                    // Scouts that do not close in on one crossing (a margin with several):
                    // the unscouted search decides.
                    Err(())
                } else {
                    tmp.clear();
                    sc.propose(tmp);
                    match sc.done.take() {
                        None => {
                            out.extend(tmp.iter().map(|&f| (f, true)));
                            return;
                        }
                        // The scouts meet the criterion at the ceiling or fail it at the
                        // floor: the unscouted search decides (from the guess, as if there
                        // had been no scouts; on grid.toml's gear-1, 9–10 mm-piston designs
                        // the ±20° criterion holds near 1–2 Hz but the scouts fail there).
                        Some(Ok(r)) if r.bandwidth_hz >= ceiling || r.bandwidth_hz <= 0.0 => {
                            Err(())
                        }
                        Some(Ok(r)) => Ok(r.bandwidth_hz.ln()),
                        Some(Err(e)) => {
                            self.def.done = Some(Err(e));
                            return;
                        }
                    }
                };
                self.scout = None;
                if let Ok(x) = near {
                    self.phase = Phase::Pair;
                    let half = 0.45 * BRACKET.ln();
                    let n = out.len();
                    let x = x + self.shift;
                    for y in [x - half, x + half] {
                        let f = y.exp().clamp(floor, ceiling);
                        if out[n..].iter().all(|&(g, _)| g.to_bits() != f.to_bits()) {
                            out.push((f, false));
                        }
                    }
                } else {
                    self.phase = Phase::Definition;
                    let known = self.def.lo.or(self.def.hi);
                    if known
                        .is_some_and(|p| (self.guess / p.frequency_hz).ln().abs() <= BRACKET.ln())
                    {
                        self.propose_definition(tmp, out);
                    } else {
                        out.push((self.guess, false));
                    }
                }
            }
            Phase::Pair => {
                self.phase = Phase::Definition;
                if let Some(f) = self.beyond_pair() {
                    out.push((f.clamp(floor, ceiling), false));
                } else {
                    self.propose_definition(tmp, out);
                }
            }
            Phase::Definition => self.propose_definition(tmp, out),
        }
    }

    /// The definition runs' search's next frequencies ([`Search::propose`]), as definition
    /// runs.
    fn propose_definition(&mut self, tmp: &mut Vec<f64>, out: &mut Vec<(f64, bool)>) {
        tmp.clear();
        self.def.propose(tmp);
        out.extend(tmp.iter().map(|&f| (f, false)));
    }

    /// When the pair lies on one side of the crossing (the scouts' prediction off by more
    /// than 0.45 %), one definition run 0.45 % beyond the crossing the pair's secant
    /// predicts from its inner point (at most ×[`MAX_STEP_UP`] up, ×2 down; without a
    /// secant one [`Search::step`]), inside the definition runs' bracket if there is one;
    /// `None` when the pair brackets the crossing or does not set the end the step leaves.
    fn beyond_pair(&self) -> Option<f64> {
        let [p, q] = self.pair[..] else { return None };
        let (p0, p1) = if p.frequency_hz < q.frequency_hz {
            (p, q)
        } else {
            (q, p)
        };
        let up = p0.meets_criterion() && p1.meets_criterion();
        let down = !p0.meets_criterion() && !p1.meets_criterion();
        let (near, far) = if up { (p1, p0) } else { (p0, p1) };
        let at_end = if up {
            self.def.lo == Some(near) && self.def.hi.is_none()
        } else {
            down && self.def.hi == Some(near)
        };
        if !at_end || near.frequency_hz >= self.def.ceiling || near.frequency_hz <= self.def.floor {
            return None;
        }
        let beyond = 0.45 * BRACKET.ln();
        let hi_step = if up { MAX_STEP_UP.ln() } else { 2f64.ln() };
        // The scouts' slope over their bracket (a few %) rather than the pair's secant
        // (0.9 %, where the period-to-period jitter of the lag is a tenth of its rise).
        let newton = self
            .scout_slope
            .map(|k| -near.margin().clamp(-10.0, 10.0) / k * if up { 1.0 } else { -1.0 })
            .filter(|dx| dx.is_finite() && *dx > 0.0);
        let d = newton
            .or_else(|| secant_beyond(far, near, up))
            .map_or(self.def.step.ln(), |dx| {
                (dx + beyond).clamp(beyond, hi_step)
            });
        let x = near.frequency_hz.ln();
        let mut y = if up { x + d } else { x - d };
        if let Some(lo) = self.def.lo.filter(|_| down) {
            let a = lo.frequency_hz.ln();
            y = y.max(a + 0.1 * (x - a));
        }
        Some(y.exp())
    }
}

/// Run the bandwidth searches of `jobs`, results in job order. Each round gathers the next
/// one or two frequencies of every unfinished search and simulates them together with
/// [`crate::scenario::simulate_many`] (lanes across jobs and frequencies); a search is done when its
/// bracket [lo (meets), hi (fails)] is within [`BRACKET`], or when it meets the criterion at
/// [`CEILING_HZ`] or fails it at the floor ([`FLOOR_FRACTION`] × the requirement's
/// frequency). A run that diverges fails the criterion at its frequency; any other
/// simulation error (an explicit step above the stability limit, an invalid setting) ends
/// that search with the error.
///
/// The search assumes one crossing near the guess: stepping out from the guess, it stops
/// at the first frequency pair that brackets one. Each job's sine runs are at its
/// [`SearchJob::steps`]; every run is the definition's (no scouts: [`search_many_scouted`]).
pub fn search_many(jobs: &[SearchJob<'_>]) -> Vec<Result<SearchResult, SimError>> {
    search_many_scouted(jobs, |_| None)
}

/// [`search_many`], a search at ±A scouted by `scouts(A)` ([`Scouts`]; only a job with
/// steps of its own, [`SearchJob::steps`], and no explicit `[simulation] dt_s`):
/// [`SearchResult::runs`] and [`SearchResult::steps`] count the scouts too.
pub fn search_many_scouted(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<Result<SearchResult, SimError>> {
    search_many_traced(jobs, scouts)
        .into_iter()
        .map(|(r, _)| r)
        .collect()
}

/// [`search_many_scouted`], with every search's runs in the order simulated.
pub fn search_many_traced(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<(Result<SearchResult, SimError>, Vec<SearchRun>)> {
    search_many_traced_probed(jobs, scouts, vec![None; jobs.len()])
}

/// [`search_many_scouted`] with `probes[i]`, where given, the probe plant and stability
/// limit of an earlier run of search `i`'s design, mode, gains and range (the tracking run's,
/// for the large-signal search: `response::tracking_with_bandwidths`; issue 16, round ten):
/// reused by the search's runs where it matches them (`Sim::with_probe` compares gains,
/// partner and range bits; with the same range only, its plant alone is reused — a design's
/// other mode, issue 16 round eleven; else it builds its own). The same bits
/// as without: the probe is a pure function of what is compared.
pub(super) fn search_many_probed(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
    probes: Vec<Option<Probe>>,
) -> Vec<Result<SearchResult, SimError>> {
    search_many_traced_probed(jobs, scouts, probes)
        .into_iter()
        .map(|(r, _)| r)
        .collect()
}

/// [`search_many_traced`] with each search's probe where known ([`search_many_probed`]).
fn search_many_traced_probed(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
    mut probes: Vec<Option<Probe>>,
) -> Vec<(Result<SearchResult, SimError>, Vec<SearchRun>)> {
    assert_eq!(jobs.len(), probes.len(), "one probe slot per search");
    let new_search = |j: &SearchJob<'_>| {
        Search::new(
            FLOOR_FRACTION * j.spec.requirement.frequency_hz,
            j.step.max(1.0 + 1e-3),
            j.slope,
        )
    };
    // Scouts need steps of their own: with an explicit `[simulation] dt_s` (used throughout)
    // a scout would cost a definition run.
    let scouted = |j: &SearchJob<'_>| {
        scouts(j.amplitude_deg).filter(|_| j.steps.is_some() && j.spec.simulation.dt_s.is_none())
    };
    let mut searches: Vec<Entry> = jobs
        .iter()
        .map(|j| Entry {
            def: new_search(j),
            scout: scouted(j).map(|s| {
                let mut sc = new_search(j);
                if let Some(step) = s.step {
                    sc.step = step.max(1.0 + 1e-3);
                }
                sc
            }),
            phase: if scouted(j).is_some() {
                Phase::Scouting
            } else {
                Phase::Definition
            },
            scout_bracket: scouted(j).map_or(0.0, |s| s.bracket.max(BRACKET).ln()),
            shift: scouted(j).map_or(0.0, |s| s.shift),
            guess: j
                .guess_hz
                .clamp(FLOOR_FRACTION * j.spec.requirement.frequency_hz, CEILING_HZ),
            pair: Vec::new(),
            scout_slope: None,
            trace: Vec::new(),
        })
        .collect();
    // The first point: the known one, else the guess (a scout when scouting).
    let mut pending: Vec<(usize, f64, bool)> = Vec::new();
    // Searches whose first proposal is already pending (not proposed again in round one).
    let mut started = vec![false; jobs.len()];
    for (i, (j, e)) in jobs.iter().zip(&mut searches).enumerate() {
        let guess = j.guess_hz.clamp(e.def.floor, e.def.ceiling);
        let scout = e.scout.is_some();
        match j.known {
            // Known point and guess together: often a bracket after the first round.
            Some(p) if (guess / p.frequency_hz).ln().abs() > BRACKET.ln() => {
                e.def.add(p);
                if let Some(s) = &mut e.scout {
                    s.add(p);
                }
                pending.push((i, guess, scout));
                started[i] = true;
            }
            Some(p) => {
                e.def.add(p);
                if let Some(s) = &mut e.scout {
                    s.add(p);
                }
            }
            None => {
                pending.push((i, guess, scout));
                started[i] = true;
            }
        }
    }
    // Each search's probe plant and step limit, given or built by its first run and reused
    // by the others (they differ only in frequency, transient and steps: `Sim::with_probe`,
    // the same bits).
    let (mut tmp, mut next) = (Vec::new(), Vec::new());
    for _round in 0..MAX_ROUNDS {
        for (i, e) in searches.iter_mut().enumerate() {
            if std::mem::take(&mut started[i]) {
                continue; // its first run is pending
            }
            next.clear();
            e.propose(&mut tmp, &mut next);
            pending.extend(next.iter().map(|&(f, scout)| (i, f, scout)));
        }
        if pending.is_empty() {
            break;
        }
        let batch: Vec<SineJob<'_>> = pending
            .iter()
            .map(|&(i, f, scout)| {
                let j = &jobs[i];
                let s = scouted(j).filter(|_| scout);
                SineJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: j.amplitude_deg,
                    frequency_hz: f,
                    transient_s: s.map_or(TRANSIENT_S, |s| s.transient_s),
                    start: None,
                    steps: match s {
                        Some(s) => Some(s.steps()),
                        None => j.steps,
                    },
                }
            })
            .collect();
        // Of each run only its point (issue 16, round ten: the lanes accumulate the phasors
        // alone, the point's bits). Each run reads its search's probe where it is (round
        // twelve: not collected by value per run); a search keeps the probe it has, but for
        // the one a run returns with the exact stability limit its steps computed where the
        // kept one has none (i16-limit, round twelve: once per search), for its next runs
        // (`sine::prepare_probed`).
        let slots: Vec<usize> = pending.iter().map(|&(i, _, _)| i).collect();
        let (results, counts) = sine_points_probed(&batch, &mut probes, &slots);
        for ((&(i, f, scout), r), n) in pending.iter().zip(results).zip(counts) {
            let e = &mut searches[i];
            if e.def.done.is_some() {
                continue;
            }
            e.def.runs += 1;
            e.def.steps += n;
            e.def.scouts += usize::from(scout);
            let point = match r {
                Ok(p) => p,
                // A sine that diverges (lever out of range, pressure, speed) does not meet
                // the criterion at that frequency.
                Err(SimError::Diverged { .. }) => ResponsePoint {
                    frequency_hz: f,
                    amplitude_ratio: 0.0,
                    phase_lag_deg: 180.0,
                },
                Err(err) => {
                    e.trace.push(SearchRun {
                        frequency_hz: f,
                        scout,
                        steps: n,
                        point: None,
                    });
                    e.def.done = Some(Err(err));
                    continue;
                }
            };
            e.trace.push(SearchRun {
                frequency_hz: f,
                scout,
                steps: n,
                point: Some(point),
            });
            if scout {
                if let Some(s) = &mut e.scout {
                    s.add(point);
                }
            } else {
                e.def.add(point);
                if e.phase == Phase::Pair {
                    e.pair.push(point);
                }
            }
        }
        pending.clear();
    }
    searches
        .into_iter()
        .map(|e| {
            let mut s = e.def;
            if s.done.is_none() {
                // Not closed within MAX_ROUNDS (never seen): the best estimate so far.
                let f = match (s.lo, s.hi) {
                    (Some(lo), Some(hi)) => (lo.frequency_hz * hi.frequency_hz).sqrt(),
                    (Some(lo), None) => lo.frequency_hz,
                    _ => 0.0,
                };
                s.finish(f);
            }
            (s.done.expect("every search ends"), e.trace)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::response::search::tests::point;

    /// A definition search with `points` (floor 0.75 Hz, no slope).
    fn search(points: &[ResponsePoint]) -> Search {
        crate::scenario::response::search::tests::search(points, None)
    }

    /// A pair that misses the crossing (both meet, or both fail): one definition run 0.45 %
    /// beyond the crossing the scouts' slope predicts from the pair's inner point (Newton
    /// with the slope across the scouts' bracket, not the pair's own secant); none when the
    /// pair brackets the crossing. Tolerance 1e-12 relative (a few roundings).
    #[test]
    fn a_missed_pair_steps_past_the_crossing_at_the_scouts_slope() {
        let beyond = 0.45 * BRACKET.ln();
        let entry = |pair: [ResponsePoint; 2], slope: f64| {
            let def = search(&pair);
            Entry {
                def,
                scout: None,
                phase: Phase::Pair,
                scout_bracket: 1.03f64.ln(),
                shift: 0.0,
                guess: 10.0,
                pair: pair.to_vec(),
                scout_slope: Some(slope),
                trace: Vec::new(),
            }
        };
        // Both meet (margins 0.3 and 0.2; the lag binds): Newton from the upper at slope −20.
        let e = entry([point(10.0, 3.0, 0.3), point(10.09, 3.0, 0.2)], -20.0);
        let want = 10.09 * (0.2 / 20.0 + beyond).exp();
        assert!((e.beyond_pair().unwrap() / want - 1.0).abs() < 1e-12);
        // Both fail (margins −0.1 and −0.3): from the lower one, downwards.
        let e = entry([point(10.0, 3.0, -0.1), point(10.09, 3.0, -0.3)], -20.0);
        let want = 10.0 * (-(0.1 / 20.0 + beyond)).exp();
        assert!((e.beyond_pair().unwrap() / want - 1.0).abs() < 1e-12);
        // A bracketing pair needs no step.
        let e = entry([point(10.0, 3.0, 0.1), point(10.09, 3.0, -0.1)], -20.0);
        assert!(e.beyond_pair().is_none());
    }

    /// Once the scouts' bracket is within [`Scouts::bracket`], the search leaves scouting
    /// with two definition runs at the scouts' predicted crossing moved by [`Scouts::shift`],
    /// ±0.45 % of the final bracket's width (round nine: the shorter scouts' bias corrected);
    /// with no shift, at the crossing itself. Tolerance 1e-12 relative (a few roundings).
    #[test]
    fn the_pair_straddles_the_scouts_crossing_moved_by_their_shift() {
        // Scouts at 10 and 10.25 Hz (2.5 %, within the 3 % bracket), margins 0.2 and −0.3.
        let scouts = search(&[point(10.0, 3.0, 0.2), point(10.25, 3.0, -0.3)]);
        let x = scouts.predict(scouts.lo.unwrap(), scouts.hi.unwrap()).0;
        let half = 0.45 * BRACKET.ln();
        for shift in [0.0, SMALL_SIGNAL_SCOUTS.shift] {
            let mut e = Entry {
                def: search(&[]),
                scout: Some(scouts.clone()),
                phase: Phase::Scouting,
                scout_bracket: 1.03f64.ln(),
                shift,
                guess: 10.0,
                pair: Vec::new(),
                scout_slope: None,
                trace: Vec::new(),
            };
            let mut out = Vec::new();
            e.propose(&mut Vec::new(), &mut out);
            assert_eq!(e.phase, Phase::Pair);
            assert_eq!(out.len(), 2, "{out:?}");
            for ((f, scout), want) in out.iter().zip([x + shift - half, x + shift + half]) {
                assert!(!scout);
                assert!(
                    (f / want.exp() - 1.0).abs() < 1e-12,
                    "{f} vs {}",
                    want.exp()
                );
            }
        }
    }
}
