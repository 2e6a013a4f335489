//! `report.html` of a search run and the Bode plots of the front designs: a search writes
//! its report (history section, the front from its values), `meha-explore report` rebuilds
//! the same data for any thread count, and every analysed front design carries a Bode plot
//! per mode whose marked bandwidths are its row's and whose range brackets them.

use meha_tests::{report_data, run_meha_explore};
use serde_json::Value;
use std::path::Path;

/// 40 evaluations in one mode with the nonlinear bandwidths (default on): the three
/// bandwidths of every ok row are defined.
const SEARCH: &str = "[grid]\nname = \"report-search\"\n[search]\nmethod = \"nsga2\"\n\
    population = 8\ngenerations = 5\nseed = 4\n[simulation]\nmodes = [\"active-active\"]\n\
    [design]\nlead_mm = { min = 1.0, max = 3.0 }\ngear_ratio = { min = 1.5, max = 3.0 }\n\
    lever_mm = { start = 20, stop = 30, step = 2.5 }\n";

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "meha-explore failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rd = csv::Reader::from_path(p).unwrap();
    let header = rd.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = rd
        .records()
        .map(|r| r.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

/// Relative agreement to the page's rounding (5 significant digits: 1e-4 relative covers it).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-4 * a.abs().max(b.abs()).max(1e-12)
}

#[test]
fn a_search_writes_its_report_with_history_and_bode_plots() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("s.toml"), SEARCH).unwrap();
    ok(&run_meha_explore(
        &["s.toml", "--out", "out", "-q", "--threads", "2"],
        tmp.path(),
    ));
    let out = tmp.path().join("out");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.len() < 15_000_000);
    assert!(html.contains("id='history'"), "no history section");
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        s["files"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "report.html")
    );
    let run = &s["run"];
    let (report_s, front_s, bode_s) = (
        run["report_s"].as_f64().unwrap(),
        run["front_analysis_s"].as_f64().unwrap(),
        run["bode_s"].as_f64().unwrap(),
    );
    assert!(
        bode_s > 0.0 && bode_s <= front_s && front_s <= report_s,
        "{run}"
    );

    let raw = report_data(&out).unwrap();
    let data: Value = serde_json::from_str(&raw).unwrap();
    // History: per generation, the summary's hypervolume and front size.
    let history = s["search"]["history"].as_array().unwrap();
    assert_eq!(history.len(), 5);
    let h = &data["figures"]["history-plot"]["data"];
    let hv = nums(&h[0]["y"]);
    let size = &h[1]["y"];
    for (g, rec) in history.iter().enumerate() {
        assert_eq!(h[0]["x"][g].as_u64(), rec["generation"].as_u64());
        assert!(close(hv[g], rec["hypervolume"].as_f64().unwrap()), "{g}");
        assert_eq!(size[g].as_u64(), rec["front_size"].as_u64());
    }
    // The designs by generation: every ok row of designs.csv, coloured by its generation.
    let (dh, drows) = read_csv(&out.join("designs.csv"));
    let dcol = |n: &str| dh.iter().position(|h| h == n).unwrap();
    let ok_rows: Vec<&Vec<String>> = drows.iter().filter(|r| r[dcol("status")] == "ok").collect();
    assert!(!ok_rows.is_empty());
    let gens = &data["figures"]["generations-plot"]["data"];
    let evaluated = gens
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["uid"] == "evaluated")
        .unwrap();
    let colour = evaluated["marker"]["color"].as_array().unwrap();
    assert_eq!(colour.len(), ok_rows.len());
    for (c, r) in colour.iter().zip(&ok_rows) {
        assert_eq!(c.as_u64(), r[dcol("generation")].parse::<u64>().ok());
    }

    // The front: pareto.csv's rows, their variables from the rows (a search has no index
    // to decode).
    let (ph, prows) = read_csv(&out.join("pareto.csv"));
    let pcol = |n: &str| ph.iter().position(|h| h == n).unwrap();
    assert!(!prows.is_empty());
    let front = data["front"].as_array().unwrap();
    assert_eq!(front.len(), prows.len());
    for (d, row) in front.iter().zip(&prows) {
        assert_eq!(d["index"].as_u64().unwrap().to_string(), row[0]);
        for v in d["vars"].as_array().unwrap() {
            let key = match v[0].as_str().unwrap() {
                "lead" => "lead_mm",
                "gear ratio" => "gear_ratio",
                "lever" => "lever_mm",
                other => panic!("unexpected variable {other}"),
            };
            let want: f64 = row[pcol(key)].parse().unwrap();
            assert!(close(v[1].as_f64().unwrap(), want), "{key}");
        }
        // Every front design is analysed (front < 60): traces, and a Bode plot whose marks
        // are the row's three bandwidths, inside the plotted range (a decade around them).
        assert!(d["traces"].as_array().is_some_and(|t| t.len() == 1));
        let b = &d["bode"];
        let f = nums(&b["f"]);
        let m = &b["modes"][0];
        assert_eq!(m["mode"], "active-active");
        assert!(m["error"].is_null(), "{}", m["error"]);
        assert_eq!(nums(&m["gain_db"]).len(), f.len());
        assert_eq!(nums(&m["phase_deg"]).len(), f.len());
        let marks = m["bandwidths"].as_array().unwrap();
        assert_eq!(marks.len(), 3);
        for (mk, c) in marks.iter().zip([
            "active_active_bandwidth_linear_hz",
            "active_active_bandwidth_small_signal_hz",
            "active_active_bandwidth_large_signal_hz",
        ]) {
            assert_eq!(mk["column"], c);
            let want: f64 = row[pcol(c)].parse().unwrap();
            let got = mk["hz"].as_f64().unwrap();
            assert!(close(got, want), "{c}: {got} vs {want}");
            assert!(
                f[0] <= got && got <= f[f.len() - 1],
                "{c} outside the range"
            );
        }
    }
    // Where limits bite: a continuous variable in 20 bins, the lattice at its 5 values.
    if let Some(b) = data["figures"].get("bites-plot") {
        let traces = b["data"].as_array().unwrap();
        let lens: Vec<usize> = traces
            .iter()
            .map(|t| t["x"].as_array().unwrap().len())
            .collect();
        assert!(lens.contains(&20) && lens.contains(&5), "{lens:?}");
    }

    // `meha-explore report` on the search's directory rebuilds the same data.
    std::fs::remove_file(out.join("report.html")).unwrap();
    ok(&run_meha_explore(
        &["report", "out", "--threads", "1", "-q"],
        tmp.path(),
    ));
    assert!(report_data(&out).unwrap() == raw);
}
