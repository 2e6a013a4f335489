//! Constraint domination (Deb's rules): feasible beats infeasible, the smaller violation wins
//! between infeasible designs, and failed designs take part in selection by their violation
//! rather than being dropped.

use super::problems::{constr, constr_front, constr_problem};
use meha_explore::search::{
    Batch, Budget, Hypervolume, Member, Nsga2, Outcome, Problem, Settings, Variable,
};

fn constr_batch(b: &Batch) -> Vec<Outcome> {
    b.designs()
        .iter()
        .map(|d| {
            let (f, violation) = constr(d);
            Outcome::Evaluated {
                objectives: f.to_vec(),
                violation,
            }
        })
        .collect()
}

/// CONSTR's hypervolume convention: ideal (7/18, 1) and nadir (1, 9) are the ends of the
/// true front (f2(7/18) = 9, f2(1) = 1).
fn constr_convention() -> Hypervolume {
    Hypervolume::new(vec![false, false], vec![7.0 / 18.0, 1.0], vec![1.0, 9.0]).expect("valid")
}

/// The hypervolume of `n` points evenly spaced in f1 on the analytic CONSTR front.
fn dense_constr_hypervolume(n: usize) -> f64 {
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let f1 = 7.0 / 18.0 + (1.0 - 7.0 / 18.0) * i as f64 / (n - 1) as f64;
            [f1, constr_front(f1)]
        })
        .collect();
    constr_convention().of(&pts).expect("finite")
}

#[test]
fn constr_true_front_hypervolume_converges() {
    // 10⁴ and 10⁵ points agree to 1e-4 of the value, so 10⁵ points stand for the
    // continuous front (the staircase error falls as 1/n).
    let (a, b) = (
        dense_constr_hypervolume(10_000),
        dense_constr_hypervolume(100_000),
    );
    assert!(a <= b && (b - a) / b < 1e-4, "{a} {b}");
}

#[test]
fn constr_front_is_feasible_and_on_the_true_front() {
    // Deb et al. (2002) Table V budget order: population 100, 100 generations.
    let mut s = Nsga2::new(
        constr_problem(),
        Settings::new(100, Budget::Generations(100), 3),
    )
    .expect("valid");
    s.run(constr_batch).expect("run");
    let front: Vec<_> = s.front().collect();
    assert_eq!(
        front.len(),
        100,
        "the whole population ends feasible and non-dominated"
    );
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for m in &front {
        assert!(m.outcome().is_feasible());
        let f = m.outcome().objectives().expect("evaluated");
        // No feasible point can be better than the true front (1e-9: rounding).
        let best = constr_front(f[0]);
        assert!(
            f[1] >= best * (1.0 - 1e-9),
            "{f:?} beats the true front {best}"
        );
        lo = lo.min(f[0]);
        hi = hi.max(f[0]);
    }
    // Both parts of the front are covered: f1 from near 7/18 = 0.389 to near 1.
    assert!(lo < 0.40 && hi > 0.99, "front spans f1 {lo}..{hi}");
    let pts: Vec<f64> = front
        .iter()
        .flat_map(|m| m.outcome().objectives().unwrap_or(&[]).to_vec())
        .collect();
    // The true front's hypervolume from a dense sampling (10⁵ points); measured 99.3 %
    // (seed 3). 98 % is the bar for a converged, spread front of 100 points.
    let ratio = constr_convention().of(&pts).expect("finite") / dense_constr_hypervolume(100_000);
    eprintln!(
        "CONSTR: final front at {:.2} % of the true hypervolume",
        ratio * 100.0
    );
    assert!(
        ratio >= 0.98,
        "CONSTR front at {ratio} of the true hypervolume"
    );
}

/// A problem whose feasible region is the corner of the unit 4-cube where every x > 0.95
/// (6·10⁻⁶ of its volume: random sampling would need ~160,000 designs to find it): outside,
/// the design "fails" with no objectives and a violation = the distance it lacks.
fn corner(d: &[f64]) -> Outcome {
    let violation: f64 = d.iter().map(|x| (0.95 - x).max(0.0)).sum();
    if violation > 0.0 {
        Outcome::Failed { violation }
    } else {
        Outcome::feasible(vec![d[0], 2.0 - d[1]])
    }
}

fn corner_search(seed: u64) -> Nsga2 {
    let problem = Problem::new(
        vec![Variable::Continuous { min: 0.0, max: 1.0 }; 4],
        vec![false, false],
    )
    .expect("valid");
    Nsga2::new(problem, Settings::new(20, Budget::Generations(30), seed)).expect("valid")
}

#[test]
fn failed_designs_steer_the_search_into_a_small_feasible_region() {
    let mut s = corner_search(11);
    let mut first_feasible = None;
    while let Some(batch) = s.ask() {
        let o: Vec<Outcome> = batch.designs().iter().map(|d| corner(d)).collect();
        let p = s.tell(&o).expect("tell");
        // The population always keeps N members, infeasible ones included until enough
        // feasible designs exist.
        assert_eq!(s.population().len(), 20);
        if p.feasible > 0 && first_feasible.is_none() {
            first_feasible = Some(p.generation);
        }
    }
    // Only the violation guides the search until it finds the corner; it must, within
    // 20 generations (400 designs), and end with a wholly feasible population.
    eprintln!("corner: first feasible design at generation {first_feasible:?}");
    assert!(first_feasible.is_some_and(|g| g < 20), "{first_feasible:?}");
    assert!(s.population().iter().all(|m| m.outcome().is_feasible()));
}

#[test]
fn survival_keeps_every_feasible_design_then_the_least_violation() {
    // While the population is not all feasible, survival must keep every feasible design
    // evaluated so far and fill up with the least violation: after each generation no
    // feasible design is outside while an infeasible one is inside, and no infeasible design
    // outside has a smaller violation than one inside.
    let mut s = corner_search(5);
    let mut told: Vec<Outcome> = Vec::new();
    let mut checked = 0;
    while let Some(batch) = s.ask() {
        let o: Vec<Outcome> = batch.designs().iter().map(|d| corner(d)).collect();
        told.extend(o.iter().cloned());
        s.tell(&o).expect("tell");
        let inside: Vec<u64> = s.population().iter().map(Member::evaluation).collect();
        let worst_inside = s
            .population()
            .iter()
            .filter(|m| !m.outcome().is_feasible())
            .map(|m| m.outcome().violation())
            .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))));
        let Some(worst_inside) = worst_inside else {
            continue;
        };
        checked += 1;
        for (e, o) in told.iter().enumerate() {
            if inside.contains(&(e as u64)) {
                continue;
            }
            assert!(
                !o.is_feasible(),
                "feasible design {e} dropped while infeasible ones are kept"
            );
            assert!(
                o.violation() >= worst_inside,
                "design {e} (violation {}) dropped for one of violation {worst_inside}",
                o.violation()
            );
        }
    }
    assert!(
        checked >= 2,
        "the test saw infeasible populations {checked} times"
    );
}

#[test]
fn bad_outcomes_are_errors_and_leave_the_batch_pending() {
    let mut s = corner_search(1);
    let n = s.ask().expect("a batch").len();
    let cases = [
        (
            vec![Outcome::Failed { violation: 0.0 }; n],
            "constraint violation 0 must be finite and > 0",
        ),
        (
            vec![
                Outcome::Evaluated {
                    objectives: vec![1.0, f64::NAN],
                    violation: 0.0
                };
                n
            ],
            "objective 1 is NaN",
        ),
        (
            vec![Outcome::feasible(vec![1.0]); n],
            "1 objective values given",
        ),
        (
            vec![
                Outcome::Evaluated {
                    objectives: vec![1.0, 1.0],
                    violation: -1.0
                };
                n
            ],
            "must be finite and >= 0",
        ),
        (vec![Outcome::feasible(vec![1.0, 1.0]); n - 1], "19 results"),
    ];
    for (outcomes, text) in cases {
        let e = s.tell(&outcomes).expect_err("bad outcomes");
        assert!(e.to_string().contains(text), "{e}");
        assert!(s.pending().is_some());
        assert_eq!(s.evaluations(), 0);
    }
    s.tell(&vec![Outcome::feasible(vec![1.0, 1.0]); n])
        .expect("good outcomes");
    assert!(s.tell(&[]).is_err(), "nothing pending");
}
