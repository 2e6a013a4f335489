//! End-to-end tests of the `meha-explore` binary on `examples/small.toml`: the files, their
//! headers and units, the prototype's row against `meha-explore size`, the front against the
//! cloud, and one error with exit code 2 per class of bad input (nothing written).

use meha_tests::workspace_root;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::Output;

fn mx(args: &[&str], cwd: &Path) -> Output {
    meha_tests::run_meha_explore(args, cwd)
}

fn small() -> String {
    workspace_root()
        .join("examples/small.toml")
        .display()
        .to_string()
}

struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Table {
        let mut r = csv::Reader::from_path(path).expect("open csv");
        let header = r.headers().unwrap().iter().map(str::to_owned).collect();
        let rows = r
            .records()
            .map(|x| x.unwrap().iter().map(str::to_owned).collect())
            .collect();
        Table { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    fn num(&self, row: &[String], name: &str) -> f64 {
        row[self.col(name)].parse().unwrap()
    }
}

fn run_small(dir: &Path, extra: &[&str]) -> PathBuf {
    let out = dir.join("out");
    let o = out.display().to_string();
    let mut args = vec![small(), "--out".into(), o, "-q".into()];
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = mx(&args, dir);
    assert!(
        r.status.success(),
        "meha-explore failed: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    out
}

/// Unit suffixes a numeric column may end with; the few dimensionless columns are listed.
const UNITS: &[&str] = &[
    "_mm",
    "_m",
    "_m2",
    "_m3",
    "_kg",
    "_w",
    "_nm",
    "_pa",
    "_hz",
    "_s",
    "_n",
    "_a",
    "_v",
    "_j",
    "_deg",
    "_rad",
    "_w_per_m3",
    "_m3_per_s",
    "_m_per_s",
    "_rad_per_s",
    "_kg_m2",
    "_per_s",
    "_v_s_per_rad",
    "_v_per_rad",
];
const DIMENSIONLESS: &[&str] = &[
    "index",
    "status",
    "reasons",
    "gear_ratio",
    "reduction_ratio_nominal",
    "reduction_ratio_min",
    "amplitude_ratio",
    "saturated_fraction",
    "tracking_margin",
];

#[test]
fn small_grid_end_to_end() {
    let tmp = tempfile::tempdir().unwrap();
    let out = run_small(tmp.path(), &["--threads", "2"]);
    for f in ["designs.csv", "pareto.csv", "summary.json", "pareto.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let designs = Table::read(&out.join("designs.csv"));
    let pareto = Table::read(&out.join("pareto.csv"));
    assert_eq!(designs.header, pareto.header);

    // Units in every header.
    for h in &designs.header {
        let base = ["active_active_", "active_damped_", "single_"]
            .iter()
            .find_map(|p| h.strip_prefix(p))
            .unwrap_or(h);
        assert!(
            DIMENSIONLESS.contains(&base) || UNITS.iter().any(|u| base.ends_with(u)),
            "column {h} has no unit"
        );
    }
    for axis in meha_tests::DESIGN_AXES {
        designs.col(axis);
    }

    // One row per design, in index order; no NaN or inf anywhere.
    assert_eq!(designs.rows.len(), 1024);
    for (i, r) in designs.rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        for c in r {
            let l = c.to_ascii_lowercase();
            assert!(
                !(l == "nan" || l.ends_with("inf") || l.contains("nan")),
                "row {i}: {c}"
            );
        }
    }
    for f in ["summary.json", "pareto.svg", "pareto.csv"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            !text.contains("NaN") && !text.contains("inf,"),
            "{f} has a NaN/inf"
        );
    }

    // Counts add up and match the CSV.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["complete"], true);
    let status = designs.col("status");
    let mut sum = 0;
    for k in ["ok", "infeasible", "rejected", "diverged", "error"] {
        let n = s["counts"][k].as_u64().unwrap();
        let in_csv = designs.rows.iter().filter(|r| r[status] == k).count() as u64;
        assert_eq!(n, in_csv, "count of {k}");
        sum += n;
    }
    assert_eq!(sum, 1024);
    assert!(s["counts"]["ok"].as_u64().unwrap() > 0);
    assert_eq!(s["pareto_size"].as_u64().unwrap(), pareto.rows.len() as u64);
    // Every non-ok row has a reason; ok rows have none.
    let reasons = designs.col("reasons");
    for r in &designs.rows {
        assert_eq!(r[status] == "ok", r[reasons].is_empty(), "{r:?}");
    }

    // The front: ok rows, sorted by the first objective, mutually non-dominated, and every
    // ok design is on it or dominated by a front design.
    let key = |t: &Table, r: &[String]| -> (f64, f64) {
        (
            -t.num(r, "power_density_w_per_m3"),
            t.num(r, "rms_error_deg"),
        )
    };
    let dom = |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
    let front: Vec<(f64, f64)> = pareto.rows.iter().map(|r| key(&pareto, r)).collect();
    assert!(!front.is_empty());
    for w in pareto.rows.windows(2) {
        assert!(
            pareto.num(&w[0], "power_density_w_per_m3")
                <= pareto.num(&w[1], "power_density_w_per_m3")
        );
    }
    for (i, a) in front.iter().enumerate() {
        assert_eq!(pareto.rows[i][pareto.col("status")], "ok");
        assert!(
            !front.iter().any(|b| dom(*b, *a)),
            "front point {a:?} dominated"
        );
    }
    let on_front: HashSet<&str> = pareto.rows.iter().map(|r| r[0].as_str()).collect();
    for r in designs.rows.iter().filter(|r| r[status] == "ok") {
        let p = key(&designs, r);
        assert!(
            on_front.contains(r[0].as_str()) || front.iter().any(|f| dom(*f, p)),
            "ok design {} is neither on nor behind the front",
            r[0]
        );
        // ...and a design behind no front point must be on it.
        if !front.iter().any(|f| dom(*f, p)) {
            assert!(
                on_front.contains(r[0].as_str()),
                "design {} missing from the front",
                r[0]
            );
        }
    }

    // The prototype's row carries exactly the values of `meha-explore size --json`.
    let proto = s["prototype_index"]
        .as_u64()
        .expect("prototype on the small grid") as usize;
    let row = &designs.rows[proto];
    assert_eq!(designs.num(row, "lead_mm").to_bits(), 1.0f64.to_bits());
    assert_eq!(designs.num(row, "lever_mm").to_bits(), 23.33f64.to_bits());
    let size = mx(
        &[
            "size",
            &workspace_root()
                .join("examples/prototype.toml")
                .display()
                .to_string(),
            "--json",
        ],
        tmp.path(),
    );
    assert!(size.status.success());
    let json: serde_json::Value = serde_json::from_slice(&size.stdout).unwrap();
    let mut compared = 0;
    for name in meha_explore::outputs::SIZING_OUTPUTS
        .iter()
        .map(|(n, _)| *n)
    {
        let want = json[name]
            .as_f64()
            .unwrap_or_else(|| panic!("size --json lacks {name}"));
        let got = designs.num(row, name);
        // Both sides print the shortest round-trip form of the same f64; serde_json's
        // default float parser may be off by an ulp, hence 1e-15 relative.
        approx::assert_relative_eq!(got, want, max_relative = 1e-15);
        compared += 1;
    }
    assert!(compared > 20);
}

#[test]
fn pareto_only_refuses_other_runs_and_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = run_small(tmp.path(), &["--pareto-only"]);
    assert!(!out.join("designs.csv").exists());
    assert!(out.join("pareto.csv").exists());
    // The same grid again: allowed (same run).
    run_small(tmp.path(), &["--pareto-only"]);
    // Another grid into the same directory: refused, exit 2, nothing touched.
    let other = tmp.path().join("other.toml");
    std::fs::write(&other, "[design]\nlead_mm = [1.0, 2.0]\n").unwrap();
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let args = ["other.toml", "--out", "out", "-q"];
    let r = mx(&args, tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("holds a different run"));
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);
    let r = mx(&["other.toml", "--out", "out", "-q", "--force"], tmp.path());
    assert!(r.status.success());
    // Nothing to resume in a complete run: exit 2, files untouched.
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let r = mx(
        &["other.toml", "--out", "out", "-q", "--resume"],
        tmp.path(),
    );
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("nothing to resume"));
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);
    let s = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(s.contains("\"designs\": 2"), "{s}");
}

#[test]
fn default_output_directory_is_meha_out_grid_name() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("tiny.toml"),
        "[design]\nlead_mm = [1.0, 2.0]\n",
    )
    .unwrap();
    let r = mx(&["tiny.toml"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(tmp.path().join("meha-out/tiny/summary.json").exists());
    let text = String::from_utf8_lossy(&r.stdout);
    assert!(text.contains("2 designs"), "{text}");
}

/// Each class of bad input: its message, exit code 2, and no output directory created.
#[test]
fn bad_input_is_exit_2_with_its_message_and_nothing_written() {
    let cases: &[(&str, &[&str], &[&str])] = &[
        (
            "[design]\nlead_m = 1\n",
            &[],
            &["bad.toml:2", "lead_m", "did you mean `lead_mm`"],
        ),
        (
            "[desgn]\nlead_mm = 1\n",
            &[],
            &["bad.toml:1", "unknown section", "[design]"],
        ),
        (
            "[design]\nlead_mm = true\n",
            &[],
            &["bad.toml:2", "lead_mm = true", "a boolean"],
        ),
        (
            "[design]\nlead_mm = 0\n",
            &[],
            &["lead_mm = 0", "[0.05, 50]"],
        ),
        (
            "[design]\nshaft_mm = -1\n",
            &[],
            &["shaft_mm = -1", "[0, 100]"],
        ),
        (
            "[design]\nlead_mm = [1, 60]\n",
            &[],
            &["lead_mm = 60", "[0.05, 50]"],
        ),
        ("[design]\nlead_mm = []\n", &[], &["at least one value"]),
        (
            "[design]\nlead_mm = { start = 2, stop = 1, step = 0.5 }\n",
            &[],
            &["reversed range"],
        ),
        (
            "[design]\nlead_mm = { start = 1, stop = 2, step = 0 }\n",
            &[],
            &["step must be > 0"],
        ),
        (
            "[design]\nlead_mm = { start = 1, stop = 1, n = 4 }\n",
            &[],
            &["empty range"],
        ),
        (
            "[design]\nlead_mm = nan\n",
            &[],
            &["lead_mm = nan", "finite"],
        ),
        ("[design]\nlever_mm = -inf\n", &[], &["finite"]),
        ("[design]\nlead_mm = 1\n[design\n", &[], &["syntax"]),
        (
            "[objectives]\npower_density = \"max\"\n",
            &[],
            &["unknown output", "power_density_w_per_m3"],
        ),
        (
            "[objectives]\nmass_kg = \"down\"\n",
            &[],
            &["\"max\" or \"min\""],
        ),
        (
            "[[constraint]]\noutput = \"mass_kg\"\nmin = 3\nmax = 1\n",
            &[],
            &["min is above max"],
        ),
        (
            "[simulation]\nmodes = [\"active-passive\"]\n",
            &[],
            &["unknown mode"],
        ),
        ("[design]\nidler_count = 2.5\n", &[], &["whole number"]),
        (
            "[design]\nlead_mm = { start = 0.5, stop = 3, step = 0.001 }\nlever_mm = { start = 20, stop = 30, step = 0.001 }\n",
            &[],
            &["more than the cap", "--yes"],
        ),
        (
            "[design]\nlead_mm = [1, 2]\n",
            &["--shard", "3/2"],
            &["K/N"],
        ),
        (
            "[design]\nlead_mm = [1, 2]\n",
            &["--max-designs", "1"],
            &["cap of 1"],
        ),
    ];
    for (text, extra, wants) in cases {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("bad.toml"), text).unwrap();
        let mut args = vec!["bad.toml", "--out", "out"];
        args.extend_from_slice(extra);
        let r = mx(&args, tmp.path());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{text:?}: {err}");
        for w in *wants {
            assert!(err.contains(w), "{text:?}: {err:?} lacks {w:?}");
        }
        assert!(!tmp.path().join("out").exists(), "{text:?}: output written");
    }
    // A missing grid file.
    let tmp = tempfile::tempdir().unwrap();
    let r = mx(&["missing.toml", "--out", "out"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing.toml: cannot read"));
    assert!(!tmp.path().join("out").exists());
    // A design file with an axis given to `size`.
    std::fs::write(tmp.path().join("axis.toml"), "[design]\nlead_mm = [1, 2]\n").unwrap();
    let r = mx(&["size", "axis.toml"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("single values"));
    // An output path that cannot be a directory.
    std::fs::write(tmp.path().join("g.toml"), "").unwrap();
    std::fs::write(tmp.path().join("file"), "x").unwrap();
    let r = mx(&["g.toml", "--out", "file/sub"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("cannot create output directory"));
}

#[test]
fn size_still_reads_design_files() {
    let tmp = tempfile::tempdir().unwrap();
    let proto = workspace_root().join("examples/prototype.toml");
    let r = mx(&["size", &proto.display().to_string()], tmp.path());
    assert!(r.status.success());
    assert!(String::from_utf8_lossy(&r.stdout).contains("power density"));
}

/// Ctrl-C: the chunks in flight finish, the files hold whole rows, the summary says
/// incomplete, exit 130; `--resume` then finishes the same run.
///
/// Deterministic ([`meha_tests::cli::interrupt_at_first_summary`]): SIGINT is handled before
/// any chunk has run, on any machine (the grid's 27 chunks take ≥ 0.1 s even in release,
/// against the 1 ms poll). If the run had ended anyway, the test fails instead of passing.
#[cfg(unix)]
#[test]
fn ctrl_c_flushes_marks_incomplete_and_resume_finishes() {
    let tmp = tempfile::tempdir().unwrap();
    // 6,864 designs: seconds in a debug build (without the bandwidth searches, which would
    // make it minutes).
    std::fs::write(
        tmp.path().join("g.toml"),
        "[design]\nlead_mm = { start = 0.5, stop = 3, step = 0.25 }\n\
         gear_ratio = { start = 1, stop = 4, step = 0.25 }\noutput_piston_mm = [5, 6, 7, 8]\n\
         shaft_mm = [2.5, 3, 3.5]\nlever_mm = [20, 23.33, 26, 30]\n\
         [simulation]\nbandwidth = false\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let status = meha_tests::cli::interrupt_at_first_summary(
        &["g.toml", "--out", "out", "-q", "--threads", "1"],
        tmp.path(),
        &out,
        "-INT",
    );
    let summary = || -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    assert_eq!(status.code(), Some(130));
    let s = summary();
    assert_eq!(s["complete"], false);
    let text = std::fs::read_to_string(out.join("designs.csv")).unwrap();
    assert!(text.ends_with('\n'));
    let done: u64 = ["ok", "infeasible", "rejected", "diverged", "error"]
        .iter()
        .map(|k| s["counts"][k].as_u64().unwrap())
        .sum();
    assert_eq!(text.lines().count() as u64, done + 1);
    assert!(done < 6864);
    let r = mx(&["g.toml", "--out", "out", "-q", "--resume"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let s = summary();
    assert_eq!(s["complete"], true);
    let designs = Table::read(&out.join("designs.csv"));
    assert_eq!(designs.rows.len(), 6864);
    for (i, r) in designs.rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
    }
}

/// `meha-explore response`: the three bandwidths, the gains and margins, the Bode table as
/// CSV and the SVG plot; every nonlinear point is the `simulate --scenario sine` run with the
/// same gains (the lanes give the scalar bits, `tests/lanes.rs`; here to 1e-12 because
/// serde_json's float parser may move the gains read back from the JSON by an ulp).
#[test]
fn response_reports_bandwidths_table_csv_svg_and_json() {
    let tmp = tempfile::tempdir().unwrap();
    let proto = workspace_root()
        .join("examples/prototype.toml")
        .display()
        .to_string();
    let r = mx(
        &[
            "response",
            &proto,
            "--points",
            "4",
            "--from-hz",
            "1",
            "--to-hz",
            "20",
            "--mode",
            "active-damped",
            "--json",
            "--csv",
            "bode.csv",
            "--svg",
            "bode.svg",
        ],
        tmp.path(),
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let j: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let lin = j["bandwidth_linear_hz"].as_f64().unwrap();
    let small = j["bandwidth_small_signal_hz"].as_f64().unwrap();
    let large = j["bandwidth_large_signal_hz"].as_f64().unwrap();
    assert!(
        large > 3.0 && large < small && small < lin && lin < 100.0,
        "{j}"
    );
    assert!((j["tracking_margin"].as_f64().unwrap() - large / 3.0).abs() < 1e-12);
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    assert_eq!(points[0]["frequency_hz"].as_f64(), Some(1.0));
    assert_eq!(points[3]["frequency_hz"].as_f64(), Some(20.0));
    let g = &j["gains"];
    let gains = format!(
        "{},{},{}",
        g["kp_position_per_s"], g["kp_speed_v_s_per_rad"], g["ki_speed_v_per_rad"]
    );
    for p in points {
        let f = p["frequency_hz"].as_f64().unwrap().to_string();
        let s = mx(
            &[
                "simulate",
                &proto,
                "--scenario",
                "sine",
                "--frequency-hz",
                &f,
                "--mode",
                "active-damped",
                "--gains",
                &gains,
                "--json",
            ],
            tmp.path(),
        );
        assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
        let m: serde_json::Value = serde_json::from_slice(&s.stdout).unwrap();
        let (a, b) = (
            m["amplitude_ratio"].as_f64().unwrap(),
            p["nonlinear"]["amplitude_ratio"].as_f64().unwrap(),
        );
        assert!((a / b - 1.0).abs() < 1e-12, "{f} Hz: {a} vs {b}");
        // simulate reports the gains it used: the ones given.
        let (k, want) = (
            m["kp_position_per_s"].as_f64().unwrap(),
            g["kp_position_per_s"].as_f64().unwrap(),
        );
        assert!((k / want - 1.0).abs() < 1e-15, "{k} vs {want}");
    }
    let csv = Table::read(&tmp.path().join("bode.csv"));
    assert_eq!(csv.header, meha_explore_response_header());
    assert_eq!(csv.rows.len(), 4);
    let svg = std::fs::read_to_string(tmp.path().join("bode.svg")).unwrap();
    for want in [
        "gain (dB)",
        "phase (deg)",
        "requirement 3 Hz",
        "linear model",
    ] {
        assert!(svg.contains(want), "{want}");
    }

    // The linear model only: no nonlinear bandwidths, points, or runs.
    let r = mx(
        &[
            "response",
            &proto,
            "--linear-only",
            "--mode",
            "active-damped",
            "--json",
        ],
        tmp.path(),
    );
    assert!(r.status.success());
    let j: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert!(j["bandwidth_small_signal_hz"].is_null() && j["bandwidth_large_signal_hz"].is_null());
    assert!(j["points"][0]["nonlinear"].is_null());
    assert_eq!(j["bandwidth_linear_hz"].as_f64(), Some(lin));

    // Bad input: exit 2 with the flag and the allowed range.
    let r = mx(&["response", &proto, "--from-hz", "0"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("from_hz = 0"));
    let r = mx(&["response", &proto, "--amplitude-deg", "-3"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("amplitude_deg"));
}

/// The header of `response --csv`.
fn meha_explore_response_header() -> Vec<String> {
    [
        "frequency_hz",
        "linear_amplitude_ratio",
        "linear_gain_db",
        "linear_phase_deg",
        "nonlinear_amplitude_ratio",
        "nonlinear_gain_db",
        "nonlinear_phase_deg",
    ]
    .map(str::to_owned)
    .to_vec()
}

/// The bandwidths as objective and constraint (issue 11): `bandwidth_large_signal_hz =
/// "max"` and `tracking_margin >= 1.5` in every mode. Rejected rows name the mode that
/// failed; ok rows meet the margin; designs.csv carries the bandwidths, the margin and the
/// gains per mode; the front is non-dominated in (power density, large-signal bandwidth).
#[test]
fn bandwidth_objective_and_tracking_margin_constraint() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("bw.toml"),
        "[design]\nlever_mm = [20.0, 23.33, 30.0]\n[load]\ninertia_kg_m2 = [0.015, 0.06]\n\
         [objectives]\npower_density_w_per_m3 = \"max\"\nbandwidth_large_signal_hz = \"max\"\n\
         [[constraint]]\noutput = \"tracking_margin\"\nmin = 1.5\n",
    )
    .unwrap();
    let r = mx(&["bw.toml", "--out", "out", "-q"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let d = Table::read(&tmp.path().join("out/designs.csv"));
    for mode in ["active_active_", "active_damped_"] {
        for c in [
            "bandwidth_linear_hz",
            "bandwidth_small_signal_hz",
            "bandwidth_large_signal_hz",
            "tracking_margin",
            "kp_position_per_s",
            "kp_speed_v_s_per_rad",
            "ki_speed_v_per_rad",
        ] {
            d.col(&format!("{mode}{c}"));
        }
    }
    let status = d.col("status");
    let (mut ok, mut rejected) = (0, 0);
    for row in &d.rows {
        match row[status].as_str() {
            "ok" => {
                ok += 1;
                assert!(d.num(row, "tracking_margin") >= 1.5);
                let worst = d
                    .num(row, "active_active_bandwidth_large_signal_hz")
                    .min(d.num(row, "active_damped_bandwidth_large_signal_hz"));
                assert_eq!(
                    d.num(row, "bandwidth_large_signal_hz").to_bits(),
                    worst.to_bits()
                );
            }
            "rejected" => {
                rejected += 1;
                let reasons = &row[d.col("reasons")];
                assert!(
                    reasons.contains("_tracking_margin = ")
                        || reasons.contains("phase_lag")
                        || reasons.contains("amplitude_ratio"),
                    "{reasons}"
                );
            }
            _ => {}
        }
    }
    assert!(ok > 0 && rejected > 0, "ok {ok}, rejected {rejected}");
    let p = Table::read(&tmp.path().join("out/pareto.csv"));
    let key = |t: &Table, r: &[String]| {
        (
            t.num(r, "power_density_w_per_m3"),
            t.num(r, "bandwidth_large_signal_hz"),
        )
    };
    for a in &p.rows {
        for b in &p.rows {
            let (x, y) = (key(&p, a), key(&p, b));
            assert!(
                !(y.0 >= x.0 && y.1 >= x.1 && (y.0 > x.0 || y.1 > x.1)),
                "{x:?} dominated by {y:?}"
            );
        }
    }
}

/// Issue 12's ties: designs that differ only in lead and gear ratio (same pistons, lever and
/// envelope, motor at its no-load speed) have bitwise the same power density, so the front
/// keeps only the one that tracks best — no near-duplicates a few ulps apart.
#[test]
fn equal_physics_gives_equal_objectives_and_one_front_row() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("ties.toml"),
        "[grid]\nbandwidth_criterion = false\n[design]\nlead_mm = [1.5, 2.0, 2.5]\n\
         gear_ratio = [2.5, 2.75, 3.0]\n",
    )
    .unwrap();
    let r = mx(&["ties.toml", "--out", "out", "-q"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let d = Table::read(&tmp.path().join("out/designs.csv"));
    let (st, w) = (d.col("status"), d.col("width_m"));
    let ok: Vec<&Vec<String>> = d.rows.iter().filter(|r| r[st] == "ok").collect();
    assert!(ok.len() >= 4, "{} ok designs", ok.len());
    // Rows of equal width (the only envelope term the gear ratio moves) are ties, exactly.
    let mut by_width: std::collections::HashMap<&str, HashSet<&str>> =
        std::collections::HashMap::default();
    for r in &ok {
        by_width
            .entry(&r[w])
            .or_default()
            .insert(&r[d.col("power_density_w_per_m3")]);
    }
    assert!(
        by_width.values().all(|pd| pd.len() == 1),
        "power densities per width: {by_width:?}"
    );
    let groups_with_ties = by_width.len() < ok.len();
    assert!(
        groups_with_ties,
        "the grid must hold tied designs to test the rule"
    );
    // The front: no two rows within 1e-12 relative in power density.
    let p = Table::read(&tmp.path().join("out/pareto.csv"));
    let mut pd: Vec<f64> = p
        .rows
        .iter()
        .map(|r| p.num(r, "power_density_w_per_m3"))
        .collect();
    pd.sort_by(f64::total_cmp);
    for w in pd.windows(2) {
        assert!(w[1] - w[0] > 1e-12 * w[1], "near-tie on the front: {w:?}");
    }
}

/// A second run into a directory another run holds is refused (exit 2, its files left
/// alone) while the lock is held, and runs once it is released.
#[test]
fn a_second_run_into_a_locked_directory_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("g.toml"),
        "[design]\nlead_mm = [1.0, 2.0]\n",
    )
    .unwrap();
    let r = mx(&["g.toml", "--out", "out", "-q"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let before = std::fs::read(tmp.path().join("out/designs.csv")).unwrap();
    // This process plays the first run: it holds the directory's lock.
    let lock = meha_explore::run::lock_dir(&tmp.path().join("out")).unwrap();
    for args in [
        &["g.toml", "--out", "out", "-q"][..],
        &["g.toml", "--out", "out", "-q", "--force"][..],
    ] {
        let r = mx(args, tmp.path());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        assert!(err.contains("is in use by another meha run"), "{err}");
    }
    assert_eq!(
        std::fs::read(tmp.path().join("out/designs.csv")).unwrap(),
        before
    );
    drop(lock);
    let r = mx(&["g.toml", "--out", "out", "-q"], tmp.path());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

/// `[search]`: a continuous variable in a grid and bad search settings are refused with
/// exit 2 and nothing written; errors name file:line, key, value and what is allowed
/// (`tests/cli_search.rs` runs searches).
#[test]
fn search_files_are_validated() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: &[(&str, &[&str])] = &[
        (
            "[design]\nlead_mm = { min = 0.5, max = 3 }\n",
            &[
                "bad.toml:2: [design] lead_mm = { min = 0.5, max = 3 }",
                "nsga2",
            ],
        ),
        (
            "[search]\nmethod = \"nsga2\"\npopulation = 1\n[design]\nlead_mm = [1, 2]\n",
            &["bad.toml:3: [search] population = 1", "[4, 1000000]"],
        ),
        (
            "[design]\nlead_mm = 1\nlead_mm = 2\n",
            &["bad.toml:3: [design] lead_mm: TOML syntax error: duplicate key"],
        ),
    ];
    for (text, wants) in cases {
        std::fs::write(tmp.path().join("bad.toml"), text).unwrap();
        let r = mx(&["bad.toml", "--out", "out"], tmp.path());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{text:?}: {err}");
        for w in *wants {
            assert!(err.contains(w), "{text:?}: {err:?} lacks {w:?}");
        }
        assert!(!tmp.path().join("out").exists(), "{text:?}: output written");
    }
}
