//! Constrained non-dominated sorting, crowding distance and the crowded comparison of
//! NSGA-II (Deb et al. 2002, sec. III and VI).
//!
//! **Constraint domination** (Deb 2000; Deb et al. 2002, sec. VI): design `a`
//! constrained-dominates `b` when
//! 1. `a` is feasible (violation 0) and `b` is not; or
//! 2. both are infeasible and `a` has the smaller total violation; or
//! 3. both are feasible and `a` dominates `b` in the objectives (no worse in every one,
//!    better in one).
//!
//! The ranks this relation gives are computed directly: the feasible designs are peeled into
//! Pareto fronts (ranks `0, 1, …`, by [`pareto::front`], exact for any
//! number of objectives, duplicates share a front), then the infeasible ones follow, one rank
//! per distinct violation value in increasing order — infeasible designs never compare by
//! objectives, and a failed design (no objectives) is ranked like any other infeasible one.
//!
//! **Crowding distance** of a feasible front: per objective, the members sorted by value
//! (ties by position, so the result is deterministic), the two ends get `+∞` and each inner
//! member adds the gap between its neighbours divided by the front's range in that objective
//! (an objective with zero range adds nothing). Members of an infeasible rank get 0: they
//! are told apart by violation, not by position in objective space.

use crate::pareto;
use std::cmp::Ordering;

/// Rank and crowding distance of one design within a set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Standing {
    /// 0 is the best (the feasible Pareto front, or the least violation if nothing is
    /// feasible).
    pub(crate) rank: u32,
    /// Crowding distance within its rank (`+∞` at the ends of a feasible front).
    pub(crate) crowding: f64,
}

/// What ranking needs to know of one design.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Score<'a> {
    /// Objective values (raw, in the problem's directions); `None` for a failed design.
    pub(crate) objectives: Option<&'a [f64]>,
    /// Total constraint violation, 0 when feasible.
    pub(crate) violation: f64,
}

impl Score<'_> {
    fn feasible(&self) -> bool {
        self.violation <= 0.0 && self.objectives.is_some()
    }
}

/// Rank and crowding of every design of `scores` (see the module docs).
pub(crate) fn standings(scores: &[Score<'_>], maximize: &[bool]) -> Vec<Standing> {
    let m = maximize.len();
    let mut out = vec![
        Standing {
            rank: 0,
            crowding: 0.0,
        };
        scores.len()
    ];
    // Feasible: peel Pareto fronts.
    let mut remaining: Vec<usize> = (0..scores.len())
        .filter(|&i| scores[i].feasible())
        .collect();
    let mut rank = 0u32;
    while !remaining.is_empty() {
        let points: Vec<f64> = remaining
            .iter()
            .flat_map(|&i| scores[i].objectives.unwrap_or(&[]).iter().copied())
            .collect();
        debug_assert_eq!(points.len(), remaining.len() * m);
        let on_front = pareto::front(&points, maximize);
        let front: Vec<usize> = on_front.iter().map(|&k| remaining[k]).collect();
        let crowd = crowding(&front, scores, m);
        for (&i, c) in front.iter().zip(crowd) {
            out[i] = Standing { rank, crowding: c };
        }
        let mut keep = vec![true; remaining.len()];
        for &k in &on_front {
            keep[k] = false;
        }
        remaining = remaining
            .iter()
            .zip(keep)
            .filter_map(|(&i, k)| k.then_some(i))
            .collect();
        rank += 1;
    }
    // Infeasible: one rank per distinct violation, increasing.
    let mut infeasible: Vec<usize> = (0..scores.len())
        .filter(|&i| !scores[i].feasible())
        .collect();
    infeasible.sort_by(|&a, &b| {
        scores[a]
            .violation
            .total_cmp(&scores[b].violation)
            .then(a.cmp(&b))
    });
    let mut last: Option<f64> = None;
    for &i in &infeasible {
        let v = scores[i].violation;
        if let Some(l) = last
            && l.total_cmp(&v) != Ordering::Equal
        {
            rank += 1;
        }
        last = Some(v);
        out[i] = Standing {
            rank,
            crowding: 0.0,
        };
    }
    out
}

/// Crowding distances of the members `front` (indices into `scores`), in that order.
fn crowding(front: &[usize], scores: &[Score<'_>], m: usize) -> Vec<f64> {
    let n = front.len();
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let value = |k: usize, j: usize| scores[front[k]].objectives.map_or(0.0, |o| o[j]);
    let mut d = vec![0.0; n];
    let mut order: Vec<usize> = (0..n).collect();
    for j in 0..m {
        order.sort_by(|&a, &b| value(a, j).total_cmp(&value(b, j)).then(a.cmp(&b)));
        let lo = value(order[0], j);
        let hi = value(order[n - 1], j);
        let range = hi - lo;
        if range <= 0.0 {
            continue;
        }
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        for w in order.windows(3) {
            d[w[1]] += (value(w[2], j) - value(w[0], j)) / range;
        }
    }
    d
}

/// Pareto dominance of feasible objective vectors in the problem's directions: `Less` when
/// `a` dominates `b` (no worse in every objective, better in one), `Greater` when `b`
/// dominates `a`, `Equal` otherwise (equal, or each better somewhere).
pub(crate) fn dominance(a: &[f64], b: &[f64], maximize: &[bool]) -> Ordering {
    let (mut a_better, mut b_better) = (false, false);
    for ((&x, &y), &max) in a.iter().zip(b).zip(maximize) {
        let (x, y) = if max { (-x, -y) } else { (x, y) };
        a_better |= x < y;
        b_better |= y < x;
    }
    match (a_better, b_better) {
        (true, false) => Ordering::Less,
        (false, true) => Ordering::Greater,
        _ => Ordering::Equal,
    }
}

/// The crowded comparison `≺n`: lower rank wins, then larger crowding; `Equal` when both tie.
pub(crate) fn crowded_cmp(a: &Standing, b: &Standing) -> Ordering {
    a.rank
        .cmp(&b.rank)
        .then_with(|| b.crowding.total_cmp(&a.crowding))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(o: &[f64], v: f64) -> Score<'_> {
        Score {
            objectives: Some(o),
            violation: v,
        }
    }

    #[test]
    fn constraint_domination_orders_feasible_then_violation() {
        let a = [1.0, 1.0];
        let b = [2.0, 2.0];
        let c = [0.0, 0.0]; // best objectives, but infeasible
        let scores = [
            score(&a, 0.0),
            score(&b, 0.0),
            score(&c, 0.5),
            Score {
                objectives: None,
                violation: 0.2,
            },
            score(&c, 0.5),
        ];
        let s = standings(&scores, &[false, false]);
        let ranks: Vec<u32> = s.iter().map(|s| s.rank).collect();
        // a dominates b; then the failed design (0.2) before the two at 0.5, which tie.
        assert_eq!(ranks, vec![0, 1, 3, 2, 3]);
    }

    #[test]
    fn maximised_objectives_flip_domination() {
        let a = [1.0, 5.0];
        let b = [1.0, 4.0];
        let s = standings(&[score(&a, 0.0), score(&b, 0.0)], &[false, true]);
        assert_eq!((s[0].rank, s[1].rank), (0, 1));
    }

    #[test]
    fn crowding_of_a_line() {
        // Four points on f2 = 3 − f1, spaced 1 apart: the ends get ∞; in each objective an
        // inner point's neighbours are 2 apart in a range of 3, so it has 2 · 2/3 = 4/3.
        let p: Vec<[f64; 2]> = (0..4).map(|i| [f64::from(i), 3.0 - f64::from(i)]).collect();
        let scores: Vec<Score<'_>> = p.iter().map(|x| score(x, 0.0)).collect();
        let s = standings(&scores, &[false, false]);
        assert!(s.iter().all(|s| s.rank == 0));
        assert!(s[0].crowding.is_infinite() && s[3].crowding.is_infinite());
        for k in [1, 2] {
            assert!((s[k].crowding - 4.0 / 3.0).abs() < 1e-12, "{:?}", s[k]);
        }
    }
}
