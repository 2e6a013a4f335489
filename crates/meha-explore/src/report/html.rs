//! The page: sections in reading order, the data as one JSON script element, plotly.js and
//! the page's own script inline. Sections whose data is absent are left out.

use super::{Model, bounds, details, figures, history};
use crate::units::{cell, display};
use serde_json::{Map, Value, json};
use std::fmt::Write as _;
use std::sync::OnceLock;

/// The page's script.
const SCRIPT: &str = include_str!("report.js");
/// The page's style sheet.
const STYLE: &str = include_str!("report.css");

/// plotly.js as the `plotly` crate embeds it (only plotly.js: the crate's offline sources
/// also carry MathJax, which the report does not use).
pub fn plotly_js() -> &'static str {
    static JS: OnceLock<String> = OnceLock::new();
    JS.get_or_init(|| {
        let all = plotly::Plot::offline_js_sources();
        let start = all.find("<script").unwrap_or(0);
        let end = all[start..]
            .find("</script>")
            .map_or(all.len(), |e| start + e + "</script>".len());
        all[start..end].to_owned()
    })
}

/// Text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn front_table(model: &Model<'_>) -> String {
    let t = model.front;
    let cols = figures::front_columns(model.grid, t);
    let mut h =
        String::from("<div class='scroll'><table id='front-table'><thead><tr><th>design</th>");
    for c in &cols {
        let _ = write!(
            h,
            "<th title='{}'>{}</th>",
            escape(c),
            escape(&display(c).title())
        );
    }
    h.push_str("</tr></thead><tbody>");
    for r in 0..t.rows.len() {
        let idx = t.index(r).map_or(String::new(), |i| i.to_string());
        let _ = write!(h, "<tr data-r='{r}'><td data-v='{idx}'>{idx}</td>");
        for c in &cols {
            let d = display(c);
            let (v, shown) = t.num(r, c).map_or((String::new(), "–".to_owned()), |x| {
                let x = x * d.factor;
                (format!("{x:?}"), cell(x, super::TABLE_DIGITS))
            });
            let _ = write!(h, "<td class='num' data-v='{v}'>{shown}</td>");
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table></div>");
    h
}

fn provenance(model: &Model<'_>) -> String {
    let s = model.summary;
    let c = s.counts;
    let run = &s.run;
    let mut rows: Vec<(String, String)> = vec![
        (
            "grid".into(),
            format!("{} — {}", s.grid.name, model.grid.description()),
        ),
        ("grid file".into(), s.grid.file.clone()),
        ("grid file sha256".into(), s.grid.sha256.clone()),
        ("meha version".into(), s.meha_version.clone()),
        (
            "designs".into(),
            match &s.search {
                Some(x) => format!(
                    "a budget of {} evaluations; {} evaluated in {} generations of {} \
                     (numbered by evaluation){}",
                    s.grid.designs,
                    c.total(),
                    x.generations,
                    x.population,
                    if s.complete {
                        ""
                    } else {
                        " — the run is incomplete"
                    }
                ),
                None => format!(
                    "{} in the grid; {} evaluated (index {}..{}){}",
                    s.grid.designs,
                    c.total(),
                    s.range.0,
                    s.range.1,
                    if s.complete {
                        ""
                    } else {
                        " — the run is incomplete"
                    }
                ),
            },
        ),
        (
            "by status".into(),
            format!(
                "{} ok, {} infeasible, {} rejected, {} diverged, {} error",
                c.ok, c.infeasible, c.rejected, c.diverged, c.error
            ),
        ),
        (
            "simulated designs".into(),
            format!(
                "{} (× {} modes: {})",
                s.simulated,
                s.modes.len(),
                s.modes.join(", ")
            ),
        ),
        ("Pareto front".into(), format!("{} designs", s.pareto_size)),
        (
            "objectives".into(),
            s.objectives
                .iter()
                .map(|o| format!("{} {}", o.direction, o.name))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        (
            "constraints".into(),
            s.constraints
                .iter()
                .map(|k| {
                    let lo = k.min.map(|v| format!("{v} ≤ ")).unwrap_or_default();
                    let hi = k.max.map(|v| format!(" ≤ {v}")).unwrap_or_default();
                    format!("{lo}{}{hi}", k.output)
                })
                .collect::<Vec<_>>()
                .join("; "),
        ),
        (
            "wall time".into(),
            format!(
                "{:.1} s on {} ({:.0} designs/s, {:.0} simulations/s)",
                run.wall_time_s,
                run.threads.map_or_else(
                    || format!("{} merged shards", run.merged_shards),
                    |t| format!("{t} threads")
                ),
                run.designs_per_s,
                run.simulations_per_s
            ),
        ),
        (
            "front analysis".into(),
            format!(
                "{} of {} front designs (traces and Bode plots in every mode, ±1 % \
                 neighbours) in {:.2} s, of which the Bode plots {:.3} s",
                model.details.len(),
                model.front.rows.len(),
                model.front_analysis_s,
                model.bode_s
            ),
        ),
    ];
    rows.push(("files".into(), s.files.join(", ")));
    let mut h = String::from("<table class='prov'>");
    for (k, v) in rows {
        let _ = write!(h, "<tr><td>{}</td><td>{}</td></tr>", escape(&k), escape(&v));
    }
    h.push_str("</table>");
    h
}

/// The whole page.
pub fn page(model: &Model<'_>) -> String {
    let grid = model.grid;
    let s = model.summary;
    let mut figs = Map::new();
    let mut put = |id: &str, f: Option<Value>| {
        if let Some(f) = f {
            figs.insert(id.to_owned(), f);
        }
    };
    put(
        "front-plot",
        figures::front(
            grid,
            model.front,
            model.scan,
            model.prototype,
            super::no_designs_csv(model.summary, model.grid),
        ),
    );
    put(
        "parcoords-plot",
        figures::parcoords(grid, model.front, model.scan),
    );
    if let Some(sc) = model.scan {
        put("failures-plot", figures::failures(sc));
        put("bites-plot", figures::bites(grid, sc));
    }
    put(
        "sensitivity-plot",
        figures::sensitivity(grid, model.details),
    );
    if let Some(info) = &s.search {
        put("history-plot", history::progress(info));
        put("generations-plot", history::designs(model));
    }
    let has = |id: &str| figs.contains_key(id);
    let (has_front, has_par, has_fail, has_bites, has_sens) = (
        has("front-plot"),
        has("parcoords-plot"),
        has("failures-plot"),
        has("bites-plot"),
        has("sensitivity-plot"),
    );
    let first_mode = grid.modes().first().map_or("", |m| m.name());
    let data = json!({
        "figures": figs,
        "front": details::front_json(model),
        "detail_count": model.details.len(),
        "transient_s": meha_core::scenario::run::TRANSIENT_S,
        "scenario": format!(
            "±{}° at {} Hz closed loop (first mode: {first_mode})",
            cell(grid.base().requirement.amplitude_deg, 4),
            cell(grid.base().requirement.frequency_hz, 4)
        ),
    });
    // `</` must not close the script element early.
    let data = serde_json::to_string(&data)
        .unwrap_or_else(|_| "{}".into())
        .replace("</", "<\\/");
    let c = s.counts;
    let mut h = String::with_capacity(plotly_js().len() + data.len() + 200_000);
    let _ = write!(
        h,
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>meha report: {name}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <h1>meha exploration: {name}</h1>\n<p class='lede'>{desc} — {total} designs: \
         {ok} ok, {inf} infeasible, {rej} rejected, {div} diverged, {err} error; Pareto front \
         of {front} designs ({objs}).</p>\n",
        name = escape(&s.grid.name),
        desc = escape(grid.description()),
        total = figures::thousands(c.total()),
        ok = figures::thousands(c.ok),
        inf = figures::thousands(c.infeasible),
        rej = figures::thousands(c.rejected),
        div = figures::thousands(c.diverged),
        err = figures::thousands(c.error),
        front = model.front.rows.len(),
        objs = escape(
            &s.objectives
                .iter()
                .map(|o| format!("{} {}", o.direction, display(&o.name).label))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    if !s.complete {
        h.push_str("<p class='warn'>This run is incomplete (interrupted): the figures show the designs evaluated so far.</p>\n");
    }
    let warnings = bounds::warnings(model);
    if !warnings.is_empty() {
        let _ = write!(
            h,
            "<div class='warn' id='bound-warnings'><b>The front touches {} bound{} of the searched space</b> (better designs may lie beyond a bound unless a limit stops the front there):<ul>",
            warnings.len(),
            if warnings.len() == 1 { "" } else { "s" }
        );
        for w in &warnings {
            let _ = write!(h, "<li class='bound'>{}</li>", escape(w));
        }
        h.push_str("</ul></div>\n");
    }
    if has_front {
        h.push_str("<h2 id='front'>Pareto front</h2>\n<p class='note'>Hover a point for its variables and metrics; click a front point (or a table row) for its sizing, traces and sensitivities. Click legend entries to show rejected designs by reason.</p>\n<div id='front-plot'></div>\n");
    }
    if let Some(section) = history::section(model) {
        h.push_str(&section);
    }
    let _ = write!(
        h,
        "<h2 id='table'>Front designs</h2>\n<p class='note'>{} designs, sorted by {}; click a column to sort, a row to see the design.</p>\n{}\n",
        model.front.rows.len(),
        escape(
            &s.objectives
                .first()
                .map_or(String::new(), |o| display(&o.name).label)
        ),
        front_table(model)
    );
    h.push_str("<h2 id='details-section'>Selected front design</h2>\n<div id='details'><p class='note'>No front design.</p></div>\n<div id='trace-plot'></div>\n<div id='bode-plot' style='display:none'></div>\n<p class='note' id='bode-note' style='display:none'>Bode plot: the linearised closed loop δ/δ_cmd in each mode with the gains of its tracking run (as <code>meha-explore response --linear-only</code>); markers: the row's three bandwidths (linear, small-signal ±4°, large-signal ± the requirement's amplitude); dashed: −3 dB, −45° (the bandwidth criterion) and the requirement's frequency.</p>\n");
    if has_sens {
        h.push_str("<h2 id='sensitivity'>Sensitivity</h2>\n<p class='note'>E = (∂f/∂x)·x/f: the % change of each objective per % change of each variable at each front design, by central differences of ±1 % evaluated like every grid design (one-sided where a neighbour fails a limit; blank where undefined). A star marks a one-sided value or one where the two sides disagree (a jump or kink between the neighbours, e.g. a regime change): hover a cell for why.</p>\n<div id='sensitivity-plot'></div>\n");
    }
    if has_par {
        h.push_str(
            "<h2 id='parallel'>Parallel coordinates</h2>\n<div id='parcoords-plot'></div>\n",
        );
    }
    if let Some(e) = super::envelope::conditions(model) {
        h.push_str(&e);
    }
    if let Some(r) = super::envelope::robust(model, model.robust) {
        h.push_str(&r);
    }
    if has_fail || has_bites {
        h.push_str("<h2 id='failures'>Why designs fail</h2>\n");
        if warnings.is_empty() {
            h.push_str("<p class='note'>The front touches no bound of the searched space.</p>\n");
        }
        if has_fail {
            h.push_str("<div id='failures-plot'></div>\n");
        }
        if has_bites {
            h.push_str("<div id='bites-plot'></div>\n");
        }
    } else if model.scan.is_none() {
        let _ = writeln!(
            h,
            "<h2 id='failures'>Why designs fail</h2>\n<p class='note'>{}: no failure analysis.</p>",
            super::no_designs_csv(model.summary, model.grid)
        );
    }
    let _ = write!(
        h,
        "<h2 id='provenance'>Provenance</h2>\n{}\n<p class='note'>Self-contained: plotly.js is embedded; the page makes no network request.</p>\n",
        provenance(model)
    );
    let _ = write!(
        h,
        "<script type=\"application/json\" id=\"meha-data\">{data}</script>\n{}\n<script>\n{SCRIPT}</script>\n</body>\n</html>\n",
        plotly_js()
    );
    h
}
