//! The explorer's output is a function of the grid file alone: byte-identical for any thread
//! count, and 4 shards merged are byte-identical to one run (`summary.json` aside from its
//! `run` timing object).

use meha_explore::Grid;
use meha_tests::workspace_root;
use std::path::Path;

fn mx(args: &[&str], cwd: &Path) {
    meha_tests::cli::run_ok(args, cwd);
}

fn small() -> String {
    workspace_root()
        .join("examples/small.toml")
        .display()
        .to_string()
}

/// The files of a grid run compared, with `summary.json` (but its timings) and the report's
/// data: the same for any thread count, for a merge of shards (`merge::merge` of the library
/// writes no report) and for an interrupted run resumed.
fn assert_same_run(a: &Path, b: &Path) {
    meha_tests::cli::assert_same_run(a, b, &["designs.csv", "pareto.csv", "pareto.svg"]);
}

#[test]
fn any_thread_count_writes_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let g = small();
    for t in ["1", "2", "3"] {
        mx(
            &[&g, "--out", &format!("t{t}"), "--threads", t, "-q"],
            tmp.path(),
        );
    }
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t2"));
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t3"));
}

#[test]
fn four_shards_merged_equal_one_run() {
    let tmp = tempfile::tempdir().unwrap();
    let g = small();
    mx(&[&g, "--out", "single", "-q"], tmp.path());
    // Out of order on purpose, and with different thread counts.
    for (k, t) in [(3, "1"), (1, "2"), (4, "2"), (2, "1")] {
        mx(
            &[
                &g,
                "--shard",
                &format!("{k}/4"),
                "--out",
                &format!("s{k}"),
                "--threads",
                t,
                "-q",
            ],
            tmp.path(),
        );
    }
    mx(
        &["merge", "s2", "s4", "s1", "s3", "--out", "merged", "-q"],
        tmp.path(),
    );
    assert_same_run(&tmp.path().join("single"), &tmp.path().join("merged"));
    assert!(!tmp.path().join("merged/shard.json").exists());
}

#[test]
fn in_memory_rows_do_not_depend_on_threads() {
    let grid = Grid::from_path(&workspace_root().join("examples/small.toml")).unwrap();
    let one = meha_explore::evaluate_range(&grid, 0..grid.len(), 1).unwrap();
    let two = meha_explore::evaluate_range(&grid, 0..grid.len(), 2).unwrap();
    assert_eq!(one.len() as u64, grid.len());
    // Bitwise: compare the formatted CSV rows (shortest round-trip floats).
    let fmt = |rows: &[meha_explore::Row]| {
        let mut b = Vec::new();
        for r in rows {
            meha_explore::output::csv::write_row(grid.schema(), r, &mut b);
        }
        b
    };
    assert!(fmt(&one) == fmt(&two));
    for i in [0, 17, grid.len() - 1] {
        assert_eq!(one[i as usize], meha_explore::evaluate(&grid, i).unwrap());
    }
    let part = meha_explore::evaluate_range(&grid, 100..300, 2).unwrap();
    assert_eq!(part[..], one[100..300]);
    assert!(meha_explore::evaluate_range(&grid, 0..grid.len() + 1, 1).is_err());
}

/// A batch of arbitrary designs — what a search's generation is — goes through the grid's
/// path: each row is bitwise the row of the same values evaluated alone or inside the grid,
/// whatever else the batch holds and in whatever order.
#[test]
fn a_batch_of_arbitrary_designs_gives_the_grid_rows() {
    use meha_explore::evaluate::{Candidate, Evaluator};
    let grid = Grid::from_path(&workspace_root().join("examples/small.toml")).unwrap();
    let rows = meha_explore::evaluate_range(&grid, 0..grid.len(), 2).unwrap();
    let ev = Evaluator::new(grid.schema());
    // Every 7th design, backwards, renumbered; plus one off the lattice.
    let mut picks: Vec<u64> = (0..grid.len()).step_by(7).collect();
    picks.reverse();
    let mut batch: Vec<Candidate> = picks
        .iter()
        .enumerate()
        .map(|(k, &i)| Candidate {
            index: k as u64,
            values: grid.values_at(i).unwrap(),
        })
        .collect();
    let mut off = grid.values_at(picks[3]).unwrap();
    off[5] = 24.1; // lever_mm, between the lattice's 23.33 and 26
    batch.push(Candidate {
        index: 999_999,
        values: off.clone(),
    });
    batch.push(Candidate {
        index: 1_000_000,
        values: vec![1.0],
    });
    let out = ev.evaluate_batch(batch);
    assert_eq!(out.len(), picks.len() + 2);
    let fmt = |r: &meha_explore::Row| {
        let mut b = Vec::new();
        meha_explore::output::csv::write_row(grid.schema(), r, &mut b);
        String::from_utf8(b).unwrap()
    };
    for (k, &i) in picks.iter().enumerate() {
        let mut want = rows[i as usize].clone();
        want.index = k as u64;
        assert_eq!(fmt(&out[k]), fmt(&want), "design {i}");
    }
    let alone = ev.evaluate(Candidate {
        index: 999_999,
        values: off,
    });
    assert_eq!(fmt(&out[picks.len()]), fmt(&alone));
    let wrong = &out[picks.len() + 1];
    assert_eq!(wrong.status, meha_explore::Status::Error);
    assert!(
        wrong.reasons[0].contains("1 values for 6 variables"),
        "{wrong:?}"
    );
}

fn options(dir: &Path) -> meha_explore::RunOptions {
    let mut o = meha_explore::RunOptions::new(dir);
    o.batch_designs = 256; // 4 batches on the small grid
    o.threads = 2;
    o
}

#[test]
fn interrupted_then_resumed_equals_one_run() {
    let grid = Grid::from_path(&workspace_root().join("examples/small.toml")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    meha_explore::run(&grid, &options(&whole)).unwrap();
    for stop in [0u64, 1, 3] {
        let dir = tmp.path().join(format!("stop{stop}"));
        let mut o = options(&dir);
        o.stop_after_batches = Some(stop);
        let err = meha_explore::run(&grid, &o).unwrap_err();
        assert!(
            matches!(err, meha_explore::ExploreError::Interrupted { done, .. } if done == stop * 256),
            "{err}"
        );
        let s = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        assert!(s.contains("\"complete\": false"));
        // A killed process may leave half a batch after the checkpoint: resume drops it.
        if stop == 1 {
            use std::io::Write as _;
            let mut f = std::fs::OpenOptions::new()
                .append(true)
                .open(dir.join("designs.csv"))
                .unwrap();
            f.write_all(b"300,1.0,2.0,trunc").unwrap();
        }
        let mut o = options(&dir);
        o.resume = true;
        o.threads = 1;
        meha_explore::run(&grid, &o).unwrap();
        assert_same_run(&whole, &dir);
        assert!(!dir.join(".checkpoint.json").exists());
        // Nothing left to resume.
        let err = meha_explore::run(&grid, &o).unwrap_err();
        assert!(err.to_string().contains("nothing to resume"), "{err}");
    }
}

#[test]
fn three_objectives_and_constraints_shard_and_merge_via_the_library() {
    let text = "[grid]\nname = \"three\"\n[design]\nlead_mm = [1.0, 1.5, 2.0]\n\
                gear_ratio = { start = 1.5, stop = 3.0, n = 4 }\n\
                output_piston_mm = [5.0, 6.0, 7.0]\nlever_mm = [20.0, 23.33, 26.0]\n\
                [objectives]\nmass_kg = \"min\"\nstall_torque_nm = \"max\"\n\
                active_damped_phase_lag_deg = \"min\"\n\
                [[constraint]]\noutput = \"peak_current_a\"\nmax = 3.0\n";
    let grid = Grid::from_toml_str(text, "three.toml").unwrap();
    assert_eq!(grid.len(), 108);
    let tmp = tempfile::tempdir().unwrap();
    let single = tmp.path().join("single");
    let s = meha_explore::run(&grid, &options(&single)).unwrap();
    assert_eq!(s.counts.total(), 108);
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let d = tmp.path().join(format!("s{k}"));
        let mut o = options(&d);
        o.shard = Some((k, 3));
        meha_explore::run(&grid, &o).unwrap();
        dirs.push(d);
    }
    let merged = tmp.path().join("merged");
    // The merge's report re-reads the grid file: here it exists only as text.
    let file = tmp.path().join("three.toml");
    std::fs::write(&file, text).unwrap();
    let report = meha_explore::report::ReportOptions {
        grid: Some(file),
        threads: 2,
    };
    let m = meha_explore::merge::merge_with(&dirs, &merged, false, Some(&report)).unwrap();
    assert_eq!(m.counts, s.counts);
    assert_same_run(&single, &merged);
    // A missing shard is refused.
    let err = meha_explore::merge::merge(&dirs[..2], &tmp.path().join("m2"), false).unwrap_err();
    assert!(err.to_string().contains("shards must be"), "{err}");
}

/// The bandwidth searches (issue 11) are part of the output: a small grid with them on
/// writes the same bytes for 1, 2 and 3 threads.
#[test]
fn bandwidth_searches_are_thread_count_independent() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("bw.toml"),
        "[design]\nlead_mm = [1.0, 1.5, 2.0]\nlever_mm = [20.0, 23.33, 30.0]\n",
    )
    .unwrap();
    for t in ["1", "2", "3"] {
        mx(
            &["bw.toml", "--out", &format!("t{t}"), "--threads", t, "-q"],
            tmp.path(),
        );
    }
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t2"));
    assert_same_run(&tmp.path().join("t1"), &tmp.path().join("t3"));
    let csv = std::fs::read_to_string(tmp.path().join("t1/designs.csv")).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .contains("active_damped_bandwidth_large_signal_hz")
    );
}
