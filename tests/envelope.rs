//! The operating envelope end to end: `[conditions]` (each condition's columns are bitwise
//! the plain run with its parameters, the headlines are the worst over the conditions, a
//! constraint holds at every condition), `[uncertainty]` and `robust` (deterministic for any
//! thread count; yield 1 or 0 with zero spread; invalid samples counted with their reason)
//! and the rest-start pressure.

use meha_core::params::Mode;
use meha_core::{Spec, size};
use meha_explore::evaluate::{Candidate, Evaluator, Row, Status};
use meha_explore::output::{Column, columns};
use meha_explore::robust::{self, Overrides};
use meha_explore::{Grid, evaluate_range};
use std::collections::HashMap;
use std::path::Path;

/// Four designs around the prototype: two leads × two levers.
const AXES: &str = "[design]\nlead_mm = [1.0, 2.0]\nlever_mm = [23.33, 27.5]\n";

fn grid(text: &str) -> Grid {
    Grid::parse(text, Path::new("envelope.toml")).unwrap()
}

fn rows(g: &Grid) -> Vec<Row> {
    evaluate_range(g, 0..g.len(), 2).unwrap()
}

/// The columns of `rows` by name.
fn cols(g: &Grid, rows: &[Row]) -> HashMap<String, Column> {
    columns(g.schema(), rows).into_iter().collect()
}

/// The bits of a float column (NaN, an empty cell, as one value).
fn bits(c: &Column) -> Vec<u64> {
    match c {
        Column::Float(v) => v
            .iter()
            .map(|x| if x.is_nan() { u64::MAX } else { x.to_bits() })
            .collect(),
        other => panic!("not a float column: {other:?}"),
    }
}

fn floats(c: &Column) -> &[f64] {
    match c {
        Column::Float(v) => v,
        other => panic!("not a float column: {other:?}"),
    }
}

#[test]
fn a_condition_run_is_bitwise_the_plain_run_with_its_parameters() {
    // Every per-condition column of a design (sizing, metrics worst over the modes, per
    // mode) holds exactly the bits of the same design run with the condition's values
    // written into the file; the status at the envelope is ok only when it is ok at every
    // condition.
    let conditions = [(10.0, 24.0), (10.0, 32.0), (70.0, 24.0), (70.0, 32.0)];
    let env = grid(&format!(
        "{AXES}[conditions]\ntemperature_c = [10, 70]\nsupply_voltage_v = [24, 32]\n"
    ));
    let env_rows = rows(&env);
    let env_cols = cols(&env, &env_rows);
    let names = env.schema().layout().conditions().to_vec();
    assert_eq!(names.len(), 4);
    let mut statuses = vec![Vec::new(); env_rows.len()];
    for ((t, u), cname) in conditions.iter().zip(&names) {
        let plain = grid(&format!(
            "{AXES}[fluid]\ntemperature_c = {t}\n[limits]\nsupply_voltage_v = {u}\n"
        ));
        let plain_rows = rows(&plain);
        let plain_cols = cols(&plain, &plain_rows);
        for n in plain.schema().layout().names() {
            let at = &env_cols[&format!("{cname}_{n}")];
            assert_eq!(bits(at), bits(&plain_cols[n]), "{cname}_{n}");
        }
        for (s, r) in statuses.iter_mut().zip(&plain_rows) {
            s.push(r.status);
        }
    }
    for (r, s) in env_rows.iter().zip(&statuses) {
        let all_ok = s.iter().all(|&x| x == Status::Ok);
        assert_eq!(r.status == Status::Ok, all_ok, "{r:?} vs {s:?}");
    }
    // At least one design of the four is ok at every condition, and one is not (lever
    // 27.5 mm with lead 1 mm needs more than the ballscrew's speed): both branches are
    // exercised.
    assert!(env_rows.iter().any(|r| r.status == Status::Ok));
    assert!(env_rows.iter().any(|r| r.status != Status::Ok));
}

#[test]
fn headlines_are_the_worst_over_the_conditions() {
    let env = grid(&format!(
        "{AXES}[conditions]\nnames = [\"cold\", \"hot\"]\ntemperature_c = [-20, 70]\n"
    ));
    let r = rows(&env);
    let c = cols(&env, &r);
    let at = |n: &str, i: usize| {
        (
            floats(&c[&format!("cold_{n}")])[i],
            floats(&c[&format!("hot_{n}")])[i],
        )
    };
    for i in 0..r.len() {
        // Largest-is-worst outputs take the larger value, smallest-is-worst the smaller.
        for (n, largest) in [
            ("channel_drop_pa", true),
            ("compliance_rad", true),
            ("accumulator_pressure_pa", false),
            ("power_density_w_per_m3", false),
            ("rms_error_deg", true),
            ("amplitude_ratio", false),
            ("active_damped_phase_lag_deg", true),
            ("active_active_min_pressure_pa", false),
            // Issue 11's outputs: the lowest bandwidth, margin and gain is the worst.
            ("bandwidth_linear_hz", false),
            ("bandwidth_small_signal_hz", false),
            ("active_damped_bandwidth_large_signal_hz", false),
            ("tracking_margin", false),
            ("kp_position_per_s", false),
        ] {
            let (cold, hot) = at(n, i);
            let want = if largest {
                cold.max(hot)
            } else {
                cold.min(hot)
            };
            let got = floats(&c[n])[i];
            assert_eq!(got.to_bits(), want.to_bits(), "{n} of design {i}");
        }
        // The cold oil's viscous drop is the larger one: the headline names it.
        let (cold, hot) = at("channel_drop_pa", i);
        assert!(cold > hot);
    }
}

#[test]
fn below_the_pour_point_the_row_is_infeasible_with_the_condition_named() {
    // The prototype at −40 °C: 13 K below Hyspin AWS 32's −27 °C pour point. The row says
    // so, names the condition, is not simulated anywhere, and still has every condition's
    // sizing.
    let g = grid("[conditions]\nnames = [\"cold\", \"room\"]\ntemperature_c = [-40, 25]\n");
    let r = rows(&g);
    assert_eq!(r[0].status, Status::Infeasible);
    assert_eq!(
        r[0].reasons,
        ["cold: temperature_minus_pour_point_c = -13 (must be >= 0)"]
    );
    assert!(r[0].metrics.iter().all(Option::is_none));
    let mut line = Vec::new();
    meha_explore::output::csv::write_row(g.schema(), &r[0], &mut line);
    let line = String::from_utf8(line).unwrap();
    assert!(
        line.contains(",infeasible,cold: temperature_minus_pour_point_c = -13 (must be >= 0),"),
        "{line}"
    );
    let c = cols(&g, &r);
    assert!(floats(&c["cold_channel_drop_pa"])[0] > 100.0 * floats(&c["room_channel_drop_pa"])[0]);
    assert!(floats(&c["cold_rms_error_deg"])[0].is_nan());
    // A violation that is the same at every condition (a geometry) is one reason, without
    // a condition; the cold one keeps its prefix.
    let g = grid(
        "[design]\nshaft_mm = 6\n[conditions]\nnames = [\"cold\", \"room\"]\n\
         temperature_c = [-40, 25]\n",
    );
    let r = &rows(&g)[0];
    let plain = &rows(&grid("[design]\nshaft_mm = 6\n"))[0];
    let mut want = plain.reasons.clone();
    want.push("cold: temperature_minus_pour_point_c = -13 (must be >= 0)".into());
    assert_eq!(r.reasons, want);
    assert!(plain.reasons.iter().any(|x| x.starts_with("shaft_mm = 6")));
}

#[test]
fn a_constraint_on_a_headline_holds_at_every_condition_each_failure_its_reason() {
    // The prototype at −20 °C lags more than at 70 °C; a bound between the two rejects it
    // with the cold condition's modes named, not the hot one's. A sizing bound likewise.
    let base = grid("[conditions]\nnames = [\"cold\", \"hot\"]\ntemperature_c = [-20, 70]\n");
    let r = &rows(&base)[0];
    let lay = base.schema().layout();
    let lag = |n: &str| r.output(lay.resolve(n).unwrap()).unwrap();
    let bound = 0.5 * (lag("cold_phase_lag_deg") + lag("hot_phase_lag_deg"));
    assert!(lag("cold_active_damped_phase_lag_deg") > bound);
    assert!(lag("hot_phase_lag_deg") < bound);
    let g = grid(&format!(
        "[conditions]\nnames = [\"cold\", \"hot\"]\ntemperature_c = [-20, 70]\n\
         [[constraint]]\noutput = \"phase_lag_deg\"\nmax = {bound}\n"
    ));
    let r = &rows(&g)[0];
    assert_eq!(r.status, Status::Rejected);
    assert!(
        r.reasons.iter().all(|x| x.starts_with("cold_")),
        "{:?}",
        r.reasons
    );
    assert!(
        r.reasons
            .iter()
            .any(|x| x.starts_with("cold_active_damped_phase_lag_deg = "))
    );
    let drop = 0.5
        * (base
            .schema()
            .layout()
            .resolve("cold_channel_drop_pa")
            .and_then(|o| rows(&base)[0].output(o))
            .unwrap()
            + base
                .schema()
                .layout()
                .resolve("hot_channel_drop_pa")
                .and_then(|o| rows(&base)[0].output(o))
                .unwrap());
    let g = grid(&format!(
        "[conditions]\nnames = [\"cold\", \"hot\"]\ntemperature_c = [-20, 70]\n\
         [[constraint]]\noutput = \"channel_drop_pa\"\nmax = {drop}\n"
    ));
    let r = &rows(&g)[0];
    assert_eq!(r.status, Status::Rejected);
    assert_eq!(r.reasons.len(), 1);
    assert!(
        r.reasons[0].starts_with("cold_channel_drop_pa = "),
        "{:?}",
        r.reasons
    );
    // Rejected on a sizing bound: not simulated.
    assert!(r.metrics.iter().all(Option::is_none));
}

/// The robust rows of `designs` of `g` with `threads`.
fn robust_rows(g: &Grid, designs: &[Candidate], threads: usize) -> robust::Robust {
    let u = robust::settings(g.schema(), Overrides::default()).unwrap();
    robust::evaluate(g.schema(), designs, &u, threads, "test").unwrap()
}

/// The Monte Carlo tests judge tracking, not bandwidths: the nonlinear bandwidth searches
/// (issue 11) would multiply their cost for nothing they check.
const NO_BANDWIDTH: &str = "[simulation]\nbandwidth = false\n";

const UNCERTAIN: &str = "[uncertainty]\nsamples = 24\nseed = 11\n\
    input_static_friction_n = { normal = 0.3, relative = true }\n\
    input_kinetic_friction_n = { normal = 0.3, relative = true }\n\
    resistance_ohm = { uniform = [-0.1, 0.1], relative = true }\n\
    bulk_modulus_pa = { normal = 1e8 }\n";

#[test]
fn monte_carlo_is_the_same_for_any_thread_count() {
    let g = grid(&format!(
        "{AXES}{NO_BANDWIDTH}[conditions]\nnames = [\"cold\", \"hot\"]\n\
         temperature_c = [-20, 70]\n{UNCERTAIN}"
    ));
    let designs: Vec<Candidate> = (0..g.len()).map(|i| Candidate::of_grid(&g, i)).collect();
    let one = robust_rows(&g, &designs, 1);
    for threads in [2, 3] {
        let other = robust_rows(&g, &designs, threads);
        assert_eq!(one.rows, other.rows, "{threads} threads");
        let (mut a, mut b) = (one.summary.clone(), other.summary.clone());
        a.run = meha_explore::output::robust::RobustRunInfo::default();
        b.run = meha_explore::output::robust::RobustRunInfo::default();
        assert_eq!(a, b);
    }
    // The counts add up, and the friction draws did break kinetic <= static sometimes:
    // those samples are counted as errors with their reason, not dropped.
    let mut invalid = 0;
    for r in &one.rows {
        let c = r.counts;
        assert_eq!(
            c.ok + c.infeasible + c.rejected + c.diverged + c.error,
            r.samples
        );
        invalid += r
            .failures
            .iter()
            .filter(|(k, _)| k == "invalid design: [design] input_kinetic_friction_n")
            .map(|(_, n)| n)
            .sum::<u64>();
    }
    assert!(invalid > 0, "{:?}", one.rows);
    // Percentiles are ordered.
    for r in &one.rows {
        for [p5, p50, p95] in r.percentiles.iter().flatten() {
            assert!(p5 <= p50 && p50 <= p95);
        }
    }
}

#[test]
fn a_sample_is_the_plain_design_with_its_values_written_in() {
    // Samples go through the same evaluator: the row of a perturbed design is bitwise the
    // row of a file holding the perturbed values.
    let g = grid(&format!("{AXES}{NO_BANDWIDTH}{UNCERTAIN}"));
    let u = g.schema().uncertainty().unwrap();
    let ev = Evaluator::new(g.schema());
    let design = Candidate::of_grid(&g, 0);
    let (mut valid, mut invalid, mut simulated) = (0, 0, 0);
    for s in 0..u.samples {
        let p = robust::sample::sample(u, u.seed, s);
        let sampled = &ev.evaluate_perturbed(vec![(design.clone(), &p)])[0];
        let mut spec = g.schema().spec_with(&design.values);
        p.apply(&mut spec, |_, _| true);
        if let Err(e) = spec.validate() {
            // A sample that breaks a rule is a row with the rule's message, not a drop.
            assert_eq!(sampled.status, Status::Error);
            assert_eq!(sampled.reasons, [format!("invalid design: {e}")]);
            invalid += 1;
            continue;
        }
        let plain = grid(&format!(
            "{AXES}input_static_friction_n = {:?}\ninput_kinetic_friction_n = {:?}\n\
             {NO_BANDWIDTH}[motor]\nresistance_ohm = {:?}\n[fluid]\nbulk_modulus_pa = {:?}\n",
            spec.design.input_static_friction_n,
            spec.design.input_kinetic_friction_n,
            spec.motor.resistance_ohm,
            spec.fluid.bulk_modulus_pa
        ));
        let plain_row = Evaluator::new(plain.schema()).evaluate(Candidate::of_grid(&plain, 0));
        assert_eq!(sampled, &plain_row, "sample {s}");
        valid += 1;
        simulated += usize::from(sampled.metrics.iter().all(Option::is_some));
    }
    assert!(
        simulated > 0 && invalid > 0,
        "{valid} valid ({simulated} simulated), {invalid} invalid"
    );
}

#[test]
fn zero_spread_gives_yield_one_or_zero_and_no_spread() {
    // σ = 0 and a zero-width uniform: every sample is the nominal design, so the yield is
    // 1 for a design that is ok and 0 for one that is not, and the percentiles are the
    // nominal objectives to the bit.
    let zero = "[uncertainty]\nsamples = 5\ninput_static_friction_n = { normal = 0, relative = true }\n\
                resistance_ohm = { uniform = [0, 0] }\n";
    let g = grid(&format!("[design]\nshaft_mm = [3.0, 6.0]\n{zero}"));
    let nominal = rows(&g);
    assert_eq!(nominal[0].status, Status::Ok, "{:?}", nominal[0]);
    assert_eq!(nominal[1].status, Status::Infeasible);
    let designs: Vec<Candidate> = (0..2).map(|i| Candidate::of_grid(&g, i)).collect();
    let r = robust_rows(&g, &designs, 2);
    assert_eq!(r.rows[0].yield_fraction().to_bits(), 1.0f64.to_bits());
    assert_eq!(r.rows[1].yield_fraction().to_bits(), 0.0f64.to_bits());
    assert_eq!(r.rows[1].counts.infeasible, 5);
    assert!(
        r.rows[1]
            .failures
            .iter()
            .any(|(k, n)| k == "shaft_mm (must be <= 6)" && *n == 5),
        "{:?}",
        r.rows[1]
    );
    let obj = nominal[0].objectives.as_ref().unwrap();
    for (q, &o) in r.rows[0].percentiles.iter().zip(obj) {
        let q = q.unwrap();
        assert!(q.iter().all(|x| x.to_bits() == o.to_bits()), "{q:?} vs {o}");
    }
    // No parameters at all: the same.
    let g = grid("[uncertainty]\nsamples = 3\n");
    let r = robust_rows(&g, &[Candidate::of_grid(&g, 0)], 1);
    let ok = rows(&g)[0].status == Status::Ok;
    let want: f64 = if ok { 1.0 } else { 0.0 };
    assert_eq!(r.rows[0].yield_fraction().to_bits(), want.to_bits());
    assert_eq!(r.summary.yield_min, r.summary.yield_max);
}

#[test]
fn the_rest_start_pressure_is_the_whole_rest_run_and_above_the_crest_cycle() {
    // `[simulation] rest_start` adds the peak of a start from rest: the column is what
    // rest_start::rest_peak_pressure computes (bitwise), and for the prototype it lies
    // above the crest-started cycle in every mode — the start-up draws one side below the
    // accumulator pressure and the check valves pump the circuit up (docs/MODEL.md,
    // "History of the pressures"; measured 12.8 vs 6.6 MPa single, 10.5 vs 3.8 active-active).
    let g = grid(
        "[simulation]\nrest_start = true\nmodes = [\"single\", \"active-active\", \"active-damped\"]\n",
    );
    let r = &rows(&g)[0];
    let lay = g.schema().layout();
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    for (m, mode) in Mode::ALL.iter().enumerate() {
        let rest = r
            .output(
                lay.resolve(&format!("{}_rest_peak_pressure_pa", mode.column()))
                    .unwrap(),
            )
            .unwrap();
        let crest = r
            .output(
                lay.resolve(&format!("{}_peak_pressure_pa", mode.column()))
                    .unwrap(),
            )
            .unwrap();
        let direct = meha_explore::rest_start::rest_peak_pressure(&spec, &sz, *mode).unwrap();
        assert_eq!(rest.to_bits(), direct.to_bits(), "{mode:?}");
        assert_eq!(r.rest_peak_pa[m], Some(rest));
        // At least 20 % above the crest cycle: the pumped-up start is not a rounding effect.
        assert!(rest > 1.2 * crest, "{mode:?}: rest {rest} vs crest {crest}");
        // And still below the seal rating the feasibility check uses.
        assert!(rest < spec.limits.seal_pressure_mpa * 1e6);
    }
    let headline = r
        .output(lay.resolve("rest_peak_pressure_pa").unwrap())
        .unwrap();
    assert_eq!(
        headline.to_bits(),
        r.rest_peak_pa
            .iter()
            .flatten()
            .fold(0.0f64, |a, &b| a.max(b))
            .to_bits()
    );
}

fn mx(args: &[&str], cwd: &Path) -> std::process::Output {
    std::process::Command::new(meha_tests::meha_explore_bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run meha-explore")
}

#[test]
fn robust_on_the_command_line_is_the_same_for_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("env.toml");
    std::fs::write(
        &file,
        format!(
            "{AXES}{NO_BANDWIDTH}[conditions]\nnames = [\"cold\", \"hot\"]\n\
             temperature_c = [10, 70]\n{UNCERTAIN}"
        ),
    )
    .unwrap();
    for t in ["1", "2"] {
        let r = mx(
            &["env.toml", "--out", t, "--threads", t, "--robust", "-q"],
            tmp.path(),
        );
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    }
    let read = |d: &str, f: &str| std::fs::read(tmp.path().join(d).join(f)).unwrap();
    assert_eq!(read("1", "robust.csv"), read("2", "robust.csv"));
    let robust = |d: &str| {
        let v: serde_json::Value = serde_json::from_slice(&read(d, "summary.json")).unwrap();
        let mut r = v["robust"].clone();
        r.as_object_mut().unwrap().remove("run");
        (r, v["files"].clone())
    };
    assert_eq!(robust("1"), robust("2"));
    let (r, files) = robust("1");
    assert_eq!(r["samples"], 24);
    // The front is not empty: the comparison is of real rows.
    assert!(r["designs"].as_u64().unwrap() > 0, "{r}");
    assert!(files.as_array().unwrap().iter().any(|f| f == "robust.csv"));
    // The report has the envelope's sections: the conditions and the Monte Carlo.
    let page = String::from_utf8(read("1", "report.html")).unwrap();
    assert!(page.contains("<h2 id='envelope'>Operating envelope</h2>"));
    assert!(page.contains("<h2 id='robust'>Robustness (Monte Carlo)</h2>"));
    assert!(page.contains("<td><code>cold</code></td><td>fluid.temperature_c = 10</td>"));
    // Again on given designs, another sample count: one row per design.
    let r = mx(
        &["robust", "1", "--index", "0,2", "--samples", "3", "-q"],
        tmp.path(),
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = String::from_utf8(read("1", "robust.csv")).unwrap();
    assert_eq!(text.lines().count(), 3, "{text}");
    assert!(
        text.lines().nth(1).unwrap().starts_with("0,1.0,23.33,3,"),
        "{text}"
    );
    // Bad input: exit 2 with the reason, nothing written.
    let r = mx(&["robust", "nowhere"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("no summary.json"));
    std::fs::write(tmp.path().join("plain.toml"), AXES).unwrap();
    let r = mx(&["plain.toml", "--out", "p", "--robust"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("needs an [uncertainty] section"));
    assert!(!tmp.path().join("p").exists());
    let r = mx(&["robust", "1", "--samples", "0"], tmp.path());
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--samples 0"));
}

#[test]
fn a_search_with_conditions_judges_every_design_at_every_condition() {
    // Issue 13: conditions apply to search files too. Every evaluation of an NSGA-II run
    // has every condition's columns, each the bits (shortest round-trip text, so the same
    // text is the same f64) of the plain run of that design with the condition's
    // parameters; the summary lists the conditions.
    let text = format!(
        "[grid]\nname = \"s\"\n[search]\nmethod = \"nsga2\"\npopulation = 6\ngenerations = 2\n\
         seed = 5\n[design]\nlead_mm = {{ min = 1.0, max = 2.5 }}\n\
         lever_mm = {{ min = 23.0, max = 28.0 }}\n{NO_BANDWIDTH}\
         [conditions]\nnames = [\"cold\", \"hot\"]\ntemperature_c = [10, 70]\n\
         [uncertainty]\nsamples = 2\nresistance_ohm = {{ uniform = [-0.07, 0.07], relative = true }}\n"
    );
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("s.toml");
    std::fs::write(&file, &text).unwrap();
    let s = meha_explore::Schema::from_path(&file).unwrap();
    let dir = tmp.path().join("out");
    let mut o = meha_explore::RunOptions::new(&dir);
    o.threads = 2;
    meha_explore::search_run::disk::run(&s, &o).unwrap();
    let mut r = csv::Reader::from_path(dir.join("designs.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    let evals: Vec<Vec<String>> = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_owned).collect())
        .collect();
    assert_eq!(evals.len(), 12);
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    assert_eq!(header[1], "generation");
    let mut compared = 0;
    for row in &evals {
        let (lead, lever) = (&row[col("lead_mm")], &row[col("lever_mm")]);
        for (name, t) in [("cold", 10), ("hot", 70)] {
            let plain = grid(&format!(
                "[design]\nlead_mm = {lead}\nlever_mm = {lever}\n{NO_BANDWIDTH}\
                 [fluid]\ntemperature_c = {t}\n"
            ));
            let pr = &rows(&plain)[0];
            let mut line = Vec::new();
            meha_explore::output::csv::write_row(plain.schema(), pr, &mut line);
            let line = String::from_utf8(line).unwrap();
            let cells: Vec<&str> = line.trim_end().split(',').collect();
            let ph = meha_explore::output::header(plain.schema());
            // Only the output columns: the status and reasons of the row are the
            // envelope's.
            for n in plain.schema().layout().names() {
                let k = ph.iter().position(|h| h == n).unwrap();
                assert_eq!(row[col(&format!("{name}_{n}"))], cells[k], "{name}_{n}");
            }
            compared += usize::from(pr.status == Status::Ok);
        }
    }
    // Real simulated rows were compared, not only empty cells.
    assert!(compared > 0);
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(j["conditions"][1]["name"], "hot");
    assert_eq!(
        j["conditions"][1]["settings"],
        serde_json::json!([["fluid.temperature_c", 70.0]])
    );
    // The Monte Carlo of the search's front, from its directory: one row per front design,
    // its values those of pareto.csv, every sample counted.
    let opts = robust::dir::DirOptions {
        grid: None,
        designs: robust::dir::Designs::Pareto,
        overrides: Overrides::default(),
        threads: 2,
    };
    let mc = robust::dir::run_dir(&dir, &opts).unwrap();
    let mut p = csv::Reader::from_path(dir.join("pareto.csv")).unwrap();
    let ph: Vec<String> = p.headers().unwrap().iter().map(str::to_owned).collect();
    let front: Vec<Vec<String>> = p
        .records()
        .map(|x| x.unwrap().iter().map(str::to_owned).collect())
        .collect();
    assert!(!front.is_empty());
    assert_eq!(mc.rows.len(), front.len());
    let lead = ph.iter().position(|h| h == "lead_mm").unwrap();
    for (r, f) in mc.rows.iter().zip(&front) {
        assert_eq!(format!("{:?}", r.values[0]), f[lead]);
        let c = r.counts;
        assert_eq!(c.ok + c.infeasible + c.rejected + c.diverged + c.error, 2);
    }
}
