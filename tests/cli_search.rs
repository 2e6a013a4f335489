//! `meha-explore SEARCH.toml` end to end: a search's files, Ctrl-C and SIGTERM checkpointing
//! at a generation boundary and `--resume` continuing to the same bytes, `--shard` refused,
//! and each variable kind's bad values reaching the user as `file:line: [section] key =
//! value: what is wrong (allowed range)` with exit 2 and nothing written.

use meha_tests::cli::summary_sans_run;
use std::path::Path;
use std::process::Output;

fn mx(args: &[&str], cwd: &Path) -> Output {
    meha_tests::run_meha_explore(args, cwd)
}

/// 96 evaluations in one mode: a few seconds in a debug build, ≥ 10 ms in release.
const SEARCH: &str = "[grid]\nname = \"cli-search\"\n[search]\nmethod = \"nsga2\"\n\
    population = 8\ngenerations = 12\nseed = 4\n[simulation]\nmodes = [\"active-active\"]\n\
    [design]\nlead_mm = { min = 1.0, max = 3.0 }\ngear_ratio = { min = 1.5, max = 3.0 }\n\
    lever_mm = { start = 20, stop = 30, step = 2.5 }\n";

/// The files of a search compared between two runs (`--no-report`: its report has its own
/// test).
const SEARCH_FILES: [&str; 4] = ["designs.csv", "pareto.csv", "pareto.svg", "convergence.svg"];

#[test]
fn a_search_writes_its_files_and_refuses_shards() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("s.toml"), SEARCH).unwrap();
    let r = mx(&["s.toml", "--threads", "2"], tmp.path());
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    // The default directory is meha-out/<name>/, as for a grid.
    let out = tmp.path().join("meha-out/cli-search");
    for f in [
        "designs.csv",
        "pareto.csv",
        "summary.json",
        "pareto.svg",
        "convergence.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing; stdout {stdout}");
    }
    assert!(stdout.contains("96 designs"), "{stdout}");
    assert!(stdout.contains("12 generations of 8"), "{stdout}");
    assert!(stdout.contains("hypervolume"), "{stdout}");
    let svg = std::fs::read_to_string(out.join("convergence.svg")).unwrap();
    assert!(svg.contains("hypervolume"));
    // A search writes report.html too (its content: tests/report_search.rs).
    assert!(out.join("report.html").is_file(), "stdout {stdout}");
    assert!(stdout.contains("report.html"), "{stdout}");
    let r = mx(&["s.toml", "--shard", "1/4", "--out", "shard"], tmp.path());
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("a search cannot be sharded"), "{err}");
    assert!(!tmp.path().join("shard").exists());
}

/// Ctrl-C and SIGTERM: the run stops at a generation boundary with its checkpoint, exit 130,
/// `"complete": false`; `--resume` finishes it, byte-identical to an uninterrupted run
/// (`--no-report`: the files compared are the search's; its report has its own test).
///
/// Deterministic as the grid's test ([`meha_tests::cli::interrupt_at_first_summary`]): the signal is handled
/// before the 12 generations are done on any machine. If the run had ended anyway, the test
/// fails instead of passing.
#[cfg(unix)]
#[test]
fn ctrl_c_and_sigterm_checkpoint_at_a_generation_and_resume_to_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("s.toml"), SEARCH).unwrap();
    let r = mx(
        &[
            "s.toml",
            "--out",
            "whole",
            "-q",
            "--threads",
            "2",
            "--no-report",
        ],
        tmp.path(),
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for sig in ["-INT", "-TERM"] {
        let name = format!("stopped{sig}");
        let out = tmp.path().join(&name);
        let status = meha_tests::cli::interrupt_at_first_summary(
            &[
                "s.toml",
                "--out",
                &name,
                "-q",
                "--threads",
                "1",
                "--no-report",
            ],
            tmp.path(),
            &out,
            sig,
        );
        assert_eq!(status.code(), Some(130), "{sig}");
        let s = summary_sans_run(&out);
        assert_eq!(s["complete"], false);
        let done = s["search"]["evaluations"].as_u64().unwrap();
        assert!(done < 96, "{sig}: {done} evaluations");
        assert_eq!(done % 8, 0, "stopped inside a generation: {done}");
        let text = std::fs::read_to_string(out.join("designs.csv")).unwrap();
        assert_eq!(text.lines().count() as u64, done + 1);
        assert!(out.join(".checkpoint.json").is_file());
        let r = mx(
            &["s.toml", "--out", &name, "-q", "--resume", "--no-report"],
            tmp.path(),
        );
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        meha_tests::cli::assert_same_run(&tmp.path().join("whole"), &out, &SEARCH_FILES);
    }
}

/// Every variable kind's bad value: exit 2, nothing written, and the message names the file
/// and line, the key, the value as written and what is allowed.
#[test]
fn each_variable_kinds_errors_reach_the_user() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: &[(&str, &[&str])] = &[
        // continuous
        (
            "lead_mm = { min = 0.01, max = 3 }",
            &["bad.toml:5: [design] lead_mm = 0.01", "[0.05, 50]"],
        ),
        (
            "lead_mm = { min = 3, max = 1 }",
            &[
                "bad.toml:5: [design] lead_mm = { min = 3, max = 1 }",
                "reversed range",
            ],
        ),
        (
            "lead_mm = { min = 1 }",
            &[
                "bad.toml:5: [design] lead_mm = { min = 1 }",
                "both `min` and `max`",
            ],
        ),
        // integer
        (
            "motor_gear_teeth = { min = 10, max = 500, integer = true }",
            &[
                "bad.toml:5: [design] motor_gear_teeth = 500",
                "[6, 200] whole number",
            ],
        ),
        (
            "motor_gear_teeth = { min = 10.5, max = 14, integer = true }",
            &[
                "bad.toml:5: [design] motor_gear_teeth = 10.5",
                "whole number",
            ],
        ),
        (
            "motor_gear_teeth = { min = 10, max = 14 }",
            &["bad.toml:5: [design] motor_gear_teeth", "integer = true"],
        ),
        // choice (a list)
        (
            "lead_mm = [0.5, 100]",
            &["bad.toml:5: [design] lead_mm = 100", "[0.05, 50]"],
        ),
        (
            "lead_mm = [1, 2, 1]",
            &[
                "bad.toml:5: [design] lead_mm = [1, 2, 1]",
                "must not repeat a value",
            ],
        ),
        // lattice
        (
            "gear_ratio = { start = 1, stop = 90, step = 10 }",
            &["bad.toml:5: [design] gear_ratio = 90", "[0.05, 20]"],
        ),
        (
            "gear_ratio = { start = 1, stop = 2, step = 0 }",
            &[
                "bad.toml:5: [design] gear_ratio = { start = 1, stop = 2, step = 0 }",
                "step must be > 0",
            ],
        ),
        (
            "lead_mm = { min = 1, max = 2, step = 1 }",
            &["bad.toml:5: [design] lead_mm", "mixes a lattice"],
        ),
    ];
    for (line, wants) in cases {
        let text = format!("[search]\nmethod = \"nsga2\"\npopulation = 8\n[design]\n{line}\n");
        std::fs::write(tmp.path().join("bad.toml"), &text).unwrap();
        let r = mx(&["bad.toml", "--out", "out"], tmp.path());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{line}: {err}");
        for w in *wants {
            assert!(err.contains(w), "{line}: {err:?} lacks {w:?}");
        }
        assert!(!tmp.path().join("out").exists(), "{line}: output written");
    }
}
