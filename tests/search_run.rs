//! Searches run by the explorer (`[search] method = "nsga2"`), through the library: the same
//! bytes for any thread count, resume at any generation boundary to the same bytes (also
//! after a torn row), the columns of the search's files, the front of all evaluations, every
//! value asked a member of its variable's set, and constraint domination on real designs (the
//! violation classes and their order, and a search steered to feasibility by them).
//!
//! Small populations (8–12) and few generations: each run is a few hundred simulations.

use meha_explore::evaluate::{Candidate, Evaluator, Row, Simulator, Status};
use meha_explore::pareto;
use meha_explore::run::RunOptions;
use meha_explore::schema::Schema;
use meha_explore::search_run::violation::{self, Measure};
use meha_explore::search_run::{SearchRun, disk, problem::Overrides};
use std::path::Path;

/// Every variable kind; the bandwidth criterion and a current limit.
const SEARCH: &str = "[grid]\nname = \"s\"\n[search]\nmethod = \"nsga2\"\npopulation = 10\n\
    generations = 4\nseed = 3\n[design]\nlead_mm = { min = 1.0, max = 3.0 }\n\
    gear_ratio = { start = 1.5, stop = 3.0, step = 0.25 }\noutput_piston_mm = [7.0, 5.0, 6.0]\n\
    motor_gear_teeth = { min = 10, max = 14, integer = true }\n\
    [[constraint]]\noutput = \"peak_current_a\"\nmax = 3.0\n";

fn schema(text: &str) -> Schema {
    Schema::parse(text, Path::new("s.toml")).unwrap()
}

fn opts(dir: &Path, threads: usize) -> RunOptions {
    let mut o = RunOptions::new(dir);
    o.threads = threads;
    // These runs compare the search's files; its report is tested in tests/report_search.rs.
    o.report = false;
    o
}

fn read(dir: &Path, f: &str) -> Vec<u8> {
    std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", dir.display()))
}

/// summary.json without its `run` timing object.
fn summary_sans_run(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&read(dir, "summary.json")).unwrap();
    v.as_object_mut().unwrap().remove("run");
    v
}

fn assert_same_run(a: &Path, b: &Path) {
    for f in ["designs.csv", "pareto.csv", "pareto.svg", "convergence.svg"] {
        assert!(
            read(a, f) == read(b, f),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_sans_run(a), summary_sans_run(b));
}

struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Table {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header = r.headers().unwrap().iter().map(str::to_owned).collect();
        let rows = r
            .records()
            .map(|x| x.unwrap().iter().map(str::to_owned).collect())
            .collect();
        Table { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap()
    }
}

#[test]
fn any_thread_count_writes_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let s = schema(SEARCH);
    for t in [1, 2, 4] {
        disk::run(&s, &opts(&tmp.path().join(format!("t{t}")), t)).unwrap();
    }
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t2"));
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t4"));
    // In memory (meha.optimize's path) the rows are the file's, bit for bit.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let mut run = SearchRun::new(&s, Overrides::default(), true).unwrap();
    let mut text = meha_explore::search_run::csv::header_line(&s);
    while let Some(g) = run.step(&pool).unwrap() {
        for l in g.lines.unwrap() {
            text.extend(l);
        }
    }
    assert!(text == read(&tmp.path().join("t1"), "designs.csv"));
}

/// Stop after 1, 2 and 3 generations (the `Interrupted` error of Ctrl-C, checkpoint at that
/// boundary), resume, and get the uninterrupted run's bytes; once more with a checkpoint
/// after every generation and a torn row appended, as a killed process leaves it.
#[test]
fn resume_at_any_generation_gives_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let s = schema(SEARCH);
    let whole = tmp.path().join("whole");
    disk::run(&s, &opts(&whole, 2)).unwrap();
    for stop in 1..=3 {
        let dir = tmp.path().join(format!("stop{stop}"));
        let mut o = opts(&dir, 2);
        o.stop_after_batches = Some(stop);
        let e = disk::run(&s, &o).unwrap_err();
        assert!(
            matches!(e, meha_explore::ExploreError::Interrupted { done, total: 40 } if done == 10 * stop),
            "{e}"
        );
        let partial = summary_sans_run(&dir);
        assert_eq!(partial["complete"], false);
        assert_eq!(partial["search"]["generations"], stop);
        let lines = String::from_utf8(read(&dir, "designs.csv")).unwrap();
        assert_eq!(lines.lines().count() as u64, 10 * stop + 1);
        assert!(dir.join(".checkpoint.json").exists());
        let mut o = opts(&dir, 1);
        o.resume = true;
        disk::run(&s, &o).unwrap();
        assert_same_run(&whole, &dir);
        assert!(!dir.join(".checkpoint.json").exists());
    }
    // A checkpoint after every generation (batch_designs = 1); the process "killed" after
    // writing part of a row beyond its last checkpoint.
    let dir = tmp.path().join("torn");
    let mut o = opts(&dir, 2);
    o.batch_designs = 1;
    o.stop_after_batches = Some(2);
    assert!(disk::run(&s, &o).is_err());
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(dir.join("designs.csv"))
        .unwrap();
    std::io::Write::write_all(&mut f, b"20,2,1.5,2.25,6.0,12.0,ok,,1234").unwrap();
    drop(f);
    let mut o = opts(&dir, 2);
    o.resume = true;
    disk::run(&s, &o).unwrap();
    assert_same_run(&whole, &dir);
    // A complete run has nothing to resume; a shard is refused.
    let e = disk::run(&s, &o).unwrap_err().to_string();
    assert!(e.contains("complete (nothing to resume)"), "{e}");
    let mut o = opts(&tmp.path().join("shard"), 1);
    o.shard = Some((1, 2));
    let e = disk::run(&s, &o).unwrap_err().to_string();
    assert!(e.contains("a search cannot be sharded"), "{e}");
    assert!(!tmp.path().join("shard").exists());
}

#[test]
fn files_have_the_grid_columns_with_generation_and_the_front_of_all_evaluations() {
    let tmp = tempfile::tempdir().unwrap();
    let s = schema(SEARCH);
    let dir = tmp.path().join("out");
    let summary = disk::run(&s, &opts(&dir, 2)).unwrap();
    let d = Table::read(&dir.join("designs.csv"));
    let mut want = meha_explore::output::header(&s);
    want.insert(1, "generation".into());
    assert_eq!(d.header, want);
    assert_eq!(
        &d.header[..6],
        [
            "index",
            "generation",
            "lead_mm",
            "gear_ratio",
            "motor_gear_teeth",
            "output_piston_mm"
        ]
    );
    assert_eq!(d.rows.len(), 40);
    // Evaluation numbers in order, 10 per generation.
    for (i, r) in d.rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[1], (i / 10).to_string());
    }
    // Every value asked is a member of its variable's set.
    let lattice: Vec<String> = (0..7)
        .map(|k| format!("{:?}", 1.5 + 0.25 * f64::from(k)))
        .collect();
    for r in &d.rows {
        let lead: f64 = r[2].parse().unwrap();
        assert!((1.0..=3.0).contains(&lead), "{lead}");
        assert!(lattice.contains(&r[3]), "{}", r[3]);
        assert!(["5.0", "6.0", "7.0"].contains(&r[5].as_str()), "{}", r[5]);
        let teeth: f64 = r[4].parse().unwrap();
        assert!(
            teeth.fract() == 0.0 && (10.0..=14.0).contains(&teeth),
            "{teeth}"
        );
    }
    // pareto.csv: same columns; exactly the front of the ok rows of designs.csv, in
    // csv_order.
    let p = Table::read(&dir.join("pareto.csv"));
    assert_eq!(p.header, d.header);
    let (st, pd, rms) = (
        d.col("status"),
        d.col("power_density_w_per_m3"),
        d.col("rms_error_deg"),
    );
    let ok: Vec<&Vec<String>> = d.rows.iter().filter(|r| r[st] == "ok").collect();
    assert!(ok.len() >= 5, "{} ok designs", ok.len());
    let points: Vec<f64> = ok
        .iter()
        .flat_map(|r| [r[pd].parse::<f64>().unwrap(), r[rms].parse().unwrap()])
        .collect();
    let index: Vec<u64> = ok.iter().map(|r| r[0].parse().unwrap()).collect();
    let order = pareto::csv_order(&points, &[true, false], &index);
    let want: Vec<&Vec<String>> = order.iter().map(|&i| ok[i]).collect();
    assert_eq!(p.rows.iter().collect::<Vec<_>>(), want);
    assert_eq!(summary.pareto_size, p.rows.len() as u64);
    // summary.json: the counts add up; the history ends at the budget; its last
    // hypervolume is the run's, in the stated convention.
    let j = summary_sans_run(&dir);
    let c = &j["counts"];
    let total: u64 = ["ok", "infeasible", "rejected", "diverged", "error"]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum();
    assert_eq!(total, 40);
    let h = j["search"]["history"].as_array().unwrap();
    assert_eq!(h.len(), 4);
    assert_eq!(h[3]["evaluations"], 40);
    assert_eq!(h[3]["front_size"], p.rows.len());
    assert_eq!(h[3]["hypervolume"], j["search"]["hypervolume"]["value"]);
    assert_eq!(
        j["search"]["hypervolume"]["reference"],
        serde_json::json!([1.1, 1.1])
    );
    // The hypervolume of the front of all evaluations never falls (a front only improves).
    let hv: Vec<f64> = h.iter().filter_map(|g| g["hypervolume"].as_f64()).collect();
    assert!(hv.windows(2).all(|w| w[0] <= w[1]), "{hv:?}");
    let kinds: Vec<&str> = j["search"]["variables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["continuous", "lattice", "integer", "choice"]);
}

/// The violation classes on real designs, in Deb's order: simulated and rejected by a
/// metric < rejected by a sizing output < infeasible < diverged < error; within a class the
/// design farther from its bound has the larger violation.
#[test]
fn violation_classes_order_real_designs() {
    let s = schema(
        "[search]\nmethod = \"nsga2\"\n[design]\nshaft_mm = [3.0, 6.0, 7.0]\n\
         [[constraint]]\noutput = \"rms_error_deg\"\nmax = 2.0\n",
    );
    let ev = Evaluator::new(&s);
    let m = Measure::new(&s);
    let row = |shaft: f64| {
        ev.evaluate(Candidate {
            index: 0,
            values: vec![shaft],
        })
    };
    // The prototype: feasible, simulated, its rms above 2.0 (thesis ≈ 2.7°): class 0.
    let rejected_metric = row(3.0);
    assert_eq!(rejected_metric.status, Status::Rejected);
    assert!(rejected_metric.metrics.iter().all(Option::is_some));
    let v0 = m.violation(&rejected_metric);
    assert!(v0 > 0.0 && v0 < 1.0, "{v0}");
    // s = Σ over the modes of (rms/2 − 1)⁺, from the row's own values (the bandwidth
    // criterion holds for the prototype: no other term).
    let s0: f64 = rejected_metric
        .metrics
        .iter()
        .map(|mm| (mm.as_ref().unwrap().rms_error_deg / 2.0 - 1.0).max(0.0))
        .sum();
    assert!(s0 > 0.0);
    assert!((v0 - s0 / (1.0 + s0)).abs() < 1e-15, "{v0} vs {s0}");
    // Infeasible (a 6 and a 7 mm shaft in a 6 mm piston): class 2, the larger shaft farther.
    let inf6 = row(6.0);
    let inf7 = row(7.0);
    assert_eq!(
        (inf6.status, inf7.status),
        (Status::Infeasible, Status::Infeasible)
    );
    let (v6, v7) = (m.violation(&inf6), m.violation(&inf7));
    assert!(
        v6 > violation::INFEASIBLE && v6 < violation::INFEASIBLE + 1.0,
        "{v6}"
    );
    assert!(v7 > v6, "{v7} <= {v6}");
    // A constraint on a sizing output alone (the prototype is far heavier than 10 g):
    // rejected before simulating, class 1.
    let s2 = schema(
        "[search]\nmethod = \"nsga2\"\n[design]\nlever_mm = [23.33, 24.0]\n\
         [[constraint]]\noutput = \"mass_kg\"\nmax = 0.01\n",
    );
    let ev2 = Evaluator::new(&s2);
    let m2 = Measure::new(&s2);
    let heavy = ev2.evaluate(Candidate {
        index: 0,
        values: vec![23.33],
    });
    assert_eq!(heavy.status, Status::Rejected);
    assert!(heavy.metrics.iter().all(Option::is_none));
    let v1 = m2.violation(&heavy);
    assert!(
        v1 > violation::REJECTED_SIZED && v1 < violation::INFEASIBLE,
        "{v1}"
    );
    let diverge: Simulator = |_, _, _| {
        Err(meha_core::SimError::Diverged {
            t: 0.1,
            state: "pressure",
            value: f64::INFINITY,
        })
    };
    let panics: Simulator = |_, _, _| panic!("injected");
    let diverged = Evaluator::new(&s)
        .with_simulator(diverge)
        .evaluate(Candidate {
            index: 0,
            values: vec![3.0],
        });
    let failed = Evaluator::new(&s)
        .with_simulator(panics)
        .evaluate(Candidate {
            index: 0,
            values: vec![3.0],
        });
    assert_eq!(
        (diverged.status, failed.status),
        (Status::Diverged, Status::Error)
    );
    let order = [v0, v1, v6, v7, m.violation(&diverged), m.violation(&failed)];
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
    assert!(m.outcome(&rejected_metric).violation() > 0.0);
    assert!(m.outcome(&rejected_metric).objectives().is_none());
}

/// A search whose first population is mostly infeasible (a narrow feasible band of output
/// piston against shaft) is steered by the violations: by the last generation the whole
/// population is feasible, and its front is made of `ok` designs only.
#[test]
fn failed_designs_steer_the_search_to_feasibility() {
    let s = schema(
        "[search]\nmethod = \"nsga2\"\npopulation = 12\ngenerations = 6\nseed = 2\n\
         [design]\nshaft_mm = { min = 2.0, max = 12.0 }\noutput_piston_mm = { min = 4.0, max = 10.0 }\n",
    );
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    disk::run(&s, &opts(&dir, 2)).unwrap();
    let j = summary_sans_run(&dir);
    let h = j["search"]["history"].as_array().unwrap();
    let first = h[0]["feasible_in_population"].as_u64().unwrap();
    let last = h[5]["feasible_in_population"].as_u64().unwrap();
    assert!(
        first < 12,
        "the start must hold failures to test the rule ({first} ok)"
    );
    assert_eq!(last, 12, "{h:?}");
    let p = Table::read(&dir.join("pareto.csv"));
    assert!(!p.rows.is_empty());
    assert!(p.rows.iter().all(|r| r[p.col("status")] == "ok"));
}

/// `Evaluator::evaluate_on` (the search's split: designs prepared in parallel, the batch's
/// simulations cut into pieces of whole lane groups) gives the rows of `evaluate_batch` (one
/// batch, one thread) bit for bit, in order, for any thread count: a mixed batch of 37
/// designs — infeasible ones (a shaft too big for its piston), rejected ones (over the
/// current limit) and `ok` ones, so that the pieces cut through designs and the last one
/// is partial.
#[test]
fn the_balanced_split_gives_the_rows_of_one_batch_bitwise() {
    let s = schema(
        "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 0.5, max = 3.0 }\n\
         shaft_mm = { min = 2.0, max = 7.0 }\n\
         [[constraint]]\noutput = \"peak_current_a\"\nmax = 3.0\n",
    );
    let ev = Evaluator::new(&s);
    let designs: Vec<Candidate> = (0..37u32)
        .map(|i| Candidate {
            index: u64::from(i),
            values: vec![
                0.5 + 2.5 * f64::from(i % 7) / 6.0,
                2.0 + 5.0 * f64::from(i % 5) / 4.0,
            ],
        })
        .collect();
    let one = ev.evaluate_batch(designs.clone());
    let statuses: std::collections::BTreeSet<Status> = one.iter().map(|r| r.status).collect();
    assert!(
        statuses.contains(&Status::Ok) && statuses.contains(&Status::Infeasible),
        "{statuses:?}"
    );
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let split = ev.evaluate_on(&pool, designs.clone());
        // Row equality with the floats compared by their bits (Debug prints the shortest
        // round-trip form, distinct for distinct bits).
        assert_eq!(
            format!("{split:?}"),
            format!("{one:?}"),
            "{threads} threads"
        );
        // Inside the caller's install, each row handed on in the last pass: the same rows,
        // in order.
        let here = pool.install(|| ev.evaluate_here(designs.clone(), |r| (r.index, r)));
        assert!(here.iter().map(|(i, _)| *i).eq(0..37), "{threads} threads");
        let here: Vec<Row> = here.into_iter().map(|(_, r)| r).collect();
        assert_eq!(
            format!("{here:?}"),
            format!("{one:?}"),
            "evaluate_here, {threads} threads"
        );
    }
}
