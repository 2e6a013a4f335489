//! A search's history section: the hypervolume and the front size after each generation
//! (`summary.json`'s `search.history`), and the evaluated designs in objective space
//! coloured by their generation (`designs.csv`'s `generation`; the front's from
//! `pareto.csv`) — how the population moved towards the front.

use super::Model;
use super::figures::{axis, stride_sample, thousands};
use super::html::escape;
use crate::output::search_summary::SearchInfo;
use crate::units::{cell, display, sig};
use serde_json::{Value, json};

/// Evaluated `ok` designs drawn, at most (an even stride sample, said on the plot).
pub const DESIGNS_MAX: usize = 6000;

fn v(x: f64) -> Value {
    let r = sig(x, 5);
    if r.is_finite() { json!(r) } else { Value::Null }
}

/// Hypervolume and front size per generation.
pub fn progress(info: &SearchInfo) -> Option<Value> {
    if info.history.is_empty() {
        return None;
    }
    let g: Vec<u64> = info.history.iter().map(|h| h.generation).collect();
    let evals: Vec<u64> = info.history.iter().map(|h| h.evaluations).collect();
    let hv: Vec<Value> = info
        .history
        .iter()
        .map(|h| h.hypervolume.map_or(Value::Null, |x| json!(sig(x, 5))))
        .collect();
    let front: Vec<u64> = info.history.iter().map(|h| h.front_size).collect();
    let feasible: Vec<u64> = info
        .history
        .iter()
        .map(|h| h.feasible_in_population)
        .collect();
    let mut ya = axis("hypervolume (normalised, –)");
    ya["rangemode"] = json!("tozero");
    let mut y2 = axis("designs");
    y2["overlaying"] = json!("y");
    y2["side"] = json!("right");
    y2["rangemode"] = json!("tozero");
    y2["showgrid"] = json!(false);
    Some(json!({
        "data": [
            {"type": "scatter", "mode": "lines+markers", "name": "hypervolume", "x": g, "y": hv,
             "customdata": evals, "line": {"color": "#d62728", "width": 2},
             "hovertemplate": "generation %{x} (%{customdata:,} evaluations)<br>hypervolume %{y:.4f}<extra></extra>"},
            {"type": "scatter", "mode": "lines", "name": "front size", "x": g, "y": front,
             "yaxis": "y2", "line": {"color": "#1f77b4", "shape": "hv"},
             "hovertemplate": "generation %{x}: %{y} designs on the front<extra></extra>"},
            {"type": "scatter", "mode": "lines", "name": "feasible in the population", "x": g,
             "y": feasible, "yaxis": "y2", "line": {"color": "#7f7f7f", "dash": "dot", "shape": "hv"},
             "hovertemplate": "generation %{x}: %{y} feasible in the population<extra></extra>"},
        ],
        "layout": {
            "title": {"text": format!("Search history: {} generations of {}, {} evaluations", info.generations, info.population, thousands(info.evaluations))},
            "xaxis": axis("generation"), "yaxis": ya, "yaxis2": y2,
            "height": 420, "hovermode": "closest",
            "legend": {"orientation": "h", "y": -0.25},
        },
    }))
}

/// The evaluated `ok` designs in objective space, coloured by generation, the front on top.
pub fn designs(model: &Model<'_>) -> Option<Value> {
    let info = model.summary.search.as_ref()?;
    let objectives = model.grid.objectives();
    if objectives.len() < 2 {
        return None;
    }
    let (xn, yn) = (&objectives[0].name, &objectives[1].name);
    let (dx, dy) = (display(xn), display(yn));
    let last = info.generations.saturating_sub(1).max(1);
    let colour = |title: bool| {
        let mut m = json!({"colorscale": "Viridis", "cmin": 0, "cmax": last});
        if title {
            m["colorbar"] = json!({"title": {"text": "generation"}, "thickness": 12, "len": 0.7});
        }
        m
    };
    let mut data = Vec::new();
    let mut note = String::new();
    if let Some(s) = model.scan {
        let m = objectives.len();
        let n = s.ok_index.len();
        let (take, stride) = stride_sample(n, DESIGNS_MAX);
        let mut marker = colour(true);
        marker["color"] = json!(
            take.iter()
                .map(|&k| s.ok_generation.get(k).copied().unwrap_or(0))
                .collect::<Vec<_>>()
        );
        marker["size"] = json!(5);
        marker["opacity"] = json!(0.7);
        data.push(json!({
            "type": "scatter", "mode": "markers", "uid": "evaluated",
            "name": format!("ok designs ({} of {})", thousands(take.len() as u64), thousands(n as u64)),
            "x": take.iter().map(|&k| v(s.ok_objectives[k * m] * dx.factor)).collect::<Vec<_>>(),
            "y": take.iter().map(|&k| v(s.ok_objectives[k * m + 1] * dy.factor)).collect::<Vec<_>>(),
            "customdata": take.iter().map(|&k| json!([s.ok_index[k], s.ok_generation.get(k).copied().unwrap_or(0)])).collect::<Vec<_>>(),
            "marker": marker,
            "hovertemplate": format!("evaluation %{{customdata[0]}}, generation %{{customdata[1]}}<br>{} = %{{x:.4~r}} {}<br>{} = %{{y:.4~r}} {}<extra></extra>", dx.label, dx.unit, dy.label, dy.unit),
        }));
        note = if stride > 1 {
            format!(
                "every {stride}th of the {} ok designs evaluated",
                thousands(n as u64)
            )
        } else {
            format!("all {} ok designs evaluated", thousands(n as u64))
        };
    }
    let t = model.front;
    let mut marker = colour(model.scan.is_none());
    marker["color"] = json!(
        (0..t.rows.len())
            .map(|r| t.num(r, crate::search_run::csv::GENERATION).unwrap_or(0.0))
            .collect::<Vec<_>>()
    );
    marker["size"] = json!(10);
    marker["line"] = json!({"color": "#d62728", "width": 2});
    data.push(json!({
        "type": "scatter", "mode": "markers", "uid": "front-generations",
        "name": format!("Pareto front ({} designs), by the generation that found each", t.rows.len()),
        "x": (0..t.rows.len()).map(|r| t.num(r, xn).map_or(Value::Null, |x| v(x * dx.factor))).collect::<Vec<_>>(),
        "y": (0..t.rows.len()).map(|r| t.num(r, yn).map_or(Value::Null, |y| v(y * dy.factor))).collect::<Vec<_>>(),
        "customdata": (0..t.rows.len()).map(|r| json!([t.index(r), t.num(r, crate::search_run::csv::GENERATION)])).collect::<Vec<_>>(),
        "marker": marker,
        "hovertemplate": format!("front design %{{customdata[0]}}, generation %{{customdata[1]}}<br>{} = %{{x:.4~r}} {}<br>{} = %{{y:.4~r}} {}<extra></extra>", dx.label, dx.unit, dy.label, dy.unit),
    }));
    if note.is_empty() {
        note = "designs.csv was not written: the front alone".into();
    }
    Some(json!({
        "data": data,
        "layout": {
            "title": {"text": format!("Evaluated designs by generation ({note}; red rings: the front)")},
            "xaxis": axis(&dx.title()), "yaxis": axis(&dy.title()),
            "height": 560, "hovermode": "closest",
            "legend": {"orientation": "h", "y": -0.18},
        },
    }))
}

/// The section's HTML (`None` for a grid).
pub fn section(model: &Model<'_>) -> Option<String> {
    let info = model.summary.search.as_ref()?;
    let hv = &info.hypervolume;
    let value = hv
        .value
        .map_or_else(|| "undefined".to_owned(), |x| cell(x, 4));
    Some(format!(
        "<h2 id='history'>Search history</h2>\n<p class='note'>{method}, population {pop}, \
         seed {seed}: {gens} generations, {evals} evaluations. Hypervolume of the front of all \
         evaluations so far after each generation, {value} at the end ({norm}); the front \
         size is that of pareto.csv had the run stopped there.</p>\n\
         <div id='history-plot'></div>\n<div id='generations-plot'></div>\n",
        method = escape(&info.method),
        pop = info.population,
        seed = info.seed,
        gens = info.generations,
        evals = thousands(info.evaluations),
        norm = escape(&hv.normalisation),
    ))
}
