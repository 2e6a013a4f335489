//! The report's plotly.js figures (`{data, layout}` JSON): the front over the density of
//! `ok` designs, the parallel coordinates, the failure counts, where each limit bites over
//! each axis, and the sensitivity heat maps. Display values are in engineering units
//! ([`crate::units`]) and rounded to a few significant digits ([`sig`]): the file stays
//! small and no plotted point moves visibly.

use super::front::Details;
use super::scan::{FailKind, Scan};
use super::space::Space;
use super::table::Table;
use crate::evaluate::Row;
pub use crate::units::thousands;
use crate::units::{Display, display, sig};
use serde_json::{Value, json};

/// At most this many `ok` designs are drawn as points; more are binned.
pub const SCATTER_MAX: usize = 4000;
/// Bins of the density view (x × y).
pub const BINS: (usize, usize) = (120, 80);
/// Rejected designs drawn per reason, at most (a deterministic stride sample).
pub const REJECTED_PER_REASON: usize = 1000;
/// Reasons drawn as their own trace on the front plot.
pub const REJECTED_REASONS: usize = 6;
/// `ok` designs drawn in the parallel coordinates, at most (stride sample).
pub const PARCOORDS_MAX: usize = 3000;
/// Failures shown over the axes.
pub const BITES_MAX: usize = 6;

/// Significant digits of plotted values.
const DIGITS: i32 = 5;

fn v(x: f64) -> Value {
    let r = sig(x, DIGITS);
    if r.is_finite() { json!(r) } else { Value::Null }
}

/// An axis with readable ticks: plain numbers with thousands separators, never e-notation.
pub fn axis(title: &str) -> Value {
    json!({
        "title": {"text": title},
        "exponentformat": "none",
        "separatethousands": true,
        "automargin": true,
        "zeroline": false,
    })
}

/// Every `ceil(n/max)`-th position of `0..n` (all when `n <= max`).
pub fn stride_sample(n: usize, max: usize) -> (Vec<usize>, usize) {
    let stride = n.div_ceil(max.max(1)).max(1);
    ((0..n).step_by(stride).collect(), stride)
}

/// A `%{customdata[k]}` hover line per `(display, k)`.
fn hover_lines(items: &[(Display, usize)]) -> String {
    items
        .iter()
        .map(|(d, k)| {
            let unit = if d.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", d.unit)
            };
            format!("{} = %{{customdata[{k}]:.4~r}}{unit}", d.label)
        })
        .collect::<Vec<_>>()
        .join("<br>")
}

/// The columns a front point's hover and the front table show: index, axes, objectives,
/// then the key metrics and any later-added columns (bandwidths, tracking margin) the file
/// has.
pub fn front_columns(grid: &Space<'_>, table: &Table) -> Vec<String> {
    let mut cols: Vec<String> = grid.axes().iter().map(|a| a.key.to_owned()).collect();
    for o in grid.objectives() {
        if !cols.contains(&o.name) {
            cols.push(o.name.clone());
        }
    }
    for extra in [
        "power_density_w_per_m3",
        "rms_error_deg",
        "max_error_deg",
        "phase_lag_deg",
        "amplitude_ratio",
        "peak_current_a",
        "peak_voltage_v",
        "peak_pressure_pa",
        "energy_per_period_j",
        "mass_kg",
        "volume_m3",
        "bandwidth_hz",
        "bandwidth_linear_hz",
        "bandwidth_small_signal_hz",
        "bandwidth_large_signal_hz",
        "tracking_margin",
        // A search's: the generation that evaluated the design.
        crate::search_run::csv::GENERATION,
    ] {
        if table.col(extra).is_some() && !cols.iter().any(|c| c == extra) {
            cols.push(extra.to_owned());
        }
    }
    cols.retain(|c| table.col(c).is_some());
    cols
}

/// The front in objective space over the density of the `ok` designs.
/// `no_designs`: what the note says without `scan` ([`super::no_designs_csv`]).
pub fn front(
    grid: &Space<'_>,
    table: &Table,
    scan: Option<&Scan>,
    prototype: Option<&Row>,
    no_designs: &str,
) -> Option<Value> {
    let objectives = grid.objectives();
    if objectives.len() < 2 {
        return None;
    }
    let (xn, yn) = (&objectives[0].name, &objectives[1].name);
    let (dx, dy) = (display(xn), display(yn));
    let mut data = Vec::new();
    let mut notes = Vec::new();
    if let Some(s) = scan {
        let m = objectives.len();
        let n = s.ok_index.len();
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| (s.ok_objectives[i * m], s.ok_objectives[i * m + 1]))
            .collect();
        if n <= SCATTER_MAX {
            data.push(json!({
                "type": "scatter", "mode": "markers", "name": format!("ok designs (all {n})"),
                "x": pts.iter().map(|p| v(p.0 * dx.factor)).collect::<Vec<_>>(),
                "y": pts.iter().map(|p| v(p.1 * dy.factor)).collect::<Vec<_>>(),
                "marker": {"color": "rgba(120,120,120,0.45)", "size": 5},
                // Plotly's closest-point hover favours small markers: an ok design a pixel
                // from a front point would take the front point's hover. The cloud is
                // context; the front points (and the parallel coordinates) carry the hover.
                "hoverinfo": "skip",
            }));
            notes.push(format!("all {} ok designs drawn", thousands(n as u64)));
        } else {
            let fin = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for p in pts.iter().filter(fin) {
                x0 = x0.min(p.0);
                x1 = x1.max(p.0);
                y0 = y0.min(p.1);
                y1 = y1.max(p.1);
            }
            let (nx, ny) = BINS;
            let wx = ((x1 - x0) / nx as f64).max(f64::MIN_POSITIVE);
            let wy = ((y1 - y0) / ny as f64).max(f64::MIN_POSITIVE);
            let mut z = vec![vec![0u64; nx]; ny];
            for p in pts.iter().filter(fin) {
                let i = (((p.0 - x0) / wx) as usize).min(nx - 1);
                let j = (((p.1 - y0) / wy) as usize).min(ny - 1);
                z[j][i] += 1;
            }
            let zj: Vec<Vec<Value>> = z
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|&c| if c == 0 { Value::Null } else { json!(c) })
                        .collect()
                })
                .collect();
            data.push(json!({
                "type": "heatmap", "name": "ok designs (density)",
                "x": (0..nx).map(|i| v((x0 + (i as f64 + 0.5) * wx) * dx.factor)).collect::<Vec<_>>(),
                "y": (0..ny).map(|j| v((y0 + (j as f64 + 0.5) * wy) * dy.factor)).collect::<Vec<_>>(),
                "z": zj,
                "colorscale": [[0, "#ececec"], [0.05, "#cfcfcf"], [0.3, "#8a8a8a"], [1, "#262626"]],
                "colorbar": {"title": {"text": "ok designs<br>per bin"}, "thickness": 12, "len": 0.6},
                "hovertemplate": format!("%{{z}} ok designs<br>{} ≈ %{{x:.4~r}} {}<br>{} ≈ %{{y:.4~r}} {}<extra>density</extra>", dx.label, dx.unit, dy.label, dy.unit),
                "showlegend": true,
            }));
            notes.push(format!(
                "{} ok designs binned {nx} × {ny} (grey density)",
                thousands(n as u64)
            ));
        }
        // Rejected designs by their first reason, on demand (legend click).
        let mut shown = 0;
        for (pos, f) in s.failures.iter().enumerate() {
            if f.kind != FailKind::Constraint || shown == REJECTED_REASONS {
                continue;
            }
            let mine: Vec<&(u64, usize, f64, f64)> =
                s.rejected.iter().filter(|r| r.1 == pos).collect();
            if mine.is_empty() {
                continue;
            }
            shown += 1;
            let (take, _) = stride_sample(mine.len(), REJECTED_PER_REASON);
            let pick: Vec<&&(u64, usize, f64, f64)> = take.iter().map(|&k| &mine[k]).collect();
            data.push(json!({
                "type": "scatter", "mode": "markers", "visible": "legendonly",
                "name": format!("rejected: {} ({} of {})", f.label(), pick.len(), mine.len()),
                "x": pick.iter().map(|r| v(r.2 * dx.factor)).collect::<Vec<_>>(),
                "y": pick.iter().map(|r| v(r.3 * dy.factor)).collect::<Vec<_>>(),
                "customdata": pick.iter().map(|r| r.0).collect::<Vec<_>>(),
                "marker": {"size": 4, "symbol": "x"},
                "hovertemplate": format!("design %{{customdata}}<br>rejected: {}<extra></extra>", f.label()),
            }));
        }
        let infeasible: u64 = s
            .failures
            .iter()
            .filter(|f| f.kind == FailKind::Limit)
            .map(|f| f.designs)
            .max()
            .unwrap_or(0);
        if infeasible > 0 {
            notes.push("infeasible designs are not simulated: see “Why designs fail”".into());
        }
    } else {
        notes.push(format!("{no_designs}: the front alone"));
    }
    // The front.
    let cols = front_columns(grid, table);
    let custom: Vec<Vec<Value>> = (0..table.rows.len())
        .map(|r| {
            let mut c = vec![json!(table.index(r))];
            c.extend(cols.iter().map(|n| {
                table
                    .num(r, n)
                    .map_or(Value::Null, |x| v(x * display(n).factor))
            }));
            c
        })
        .collect();
    let items: Vec<(Display, usize)> = cols
        .iter()
        .enumerate()
        .map(|(k, n)| (display(n), k + 1))
        .collect();
    let xs: Vec<Value> = (0..table.rows.len())
        .map(|r| table.num(r, xn).map_or(Value::Null, |x| v(x * dx.factor)))
        .collect();
    let ys: Vec<Value> = (0..table.rows.len())
        .map(|r| table.num(r, yn).map_or(Value::Null, |y| v(y * dy.factor)))
        .collect();
    data.push(json!({
        "type": "scatter", "mode": "lines+markers", "uid": "front",
        "name": format!("Pareto front ({} designs)", table.rows.len()),
        "x": xs, "y": ys, "customdata": custom,
        "line": {"color": "#d62728", "width": 1.5},
        "marker": {"color": "#d62728", "size": 10, "line": {"color": "white", "width": 1}},
        "hovertemplate": format!("<b>front design %{{customdata[0]}}</b><br>{}<extra>click for details</extra>", hover_lines(&items)),
    }));
    if let Some(p) = prototype {
        let r = |n: &str| grid.schema().layout().resolve(n).and_then(|o| p.output(o));
        if let (Some(x), Some(y)) = (r(xn), r(yn)) {
            let why = if p.reasons.is_empty() {
                String::new()
            } else {
                format!("<br>{}", p.reasons.join("<br>"))
            };
            data.push(json!({
                "type": "scatter", "mode": "markers", "uid": "prototype",
                "name": format!("thesis prototype ({})", p.status.name()),
                "x": [v(x * dx.factor)], "y": [v(y * dy.factor)],
                "marker": {"symbol": "star", "size": 18, "color": "#ffbf00", "line": {"color": "black", "width": 1}},
                "hovertemplate": format!("thesis prototype: {}{why}<br>{} = %{{x:.4~r}} {}<br>{} = %{{y:.4~r}} {}<extra></extra>", p.status.name(), dx.label, dx.unit, dy.label, dy.unit),
            }));
        }
    }
    let dirs = |o: &crate::schema::Objective| match o.direction {
        crate::schema::Direction::Max => "→ better",
        crate::schema::Direction::Min => "← better",
    };
    let ydir = match objectives[1].direction {
        crate::schema::Direction::Max => "↑ better",
        crate::schema::Direction::Min => "↓ better",
    };
    let mut xa = axis(&format!("{} — {}", dx.title(), dirs(&objectives[0])));
    let mut ya = axis(&format!("{} — {ydir}", dy.title()));
    xa["hoverformat"] = json!(".4~r");
    ya["hoverformat"] = json!(".4~r");
    Some(json!({
        "data": data,
        "layout": {
            "title": {"text": format!("Pareto front: {} vs {}", dy.label, dx.label)},
            "xaxis": xa, "yaxis": ya,
            "hovermode": "closest", "height": 620,
            "legend": {"orientation": "h", "y": -0.18},
            "margin": {"t": 60},
            "annotations": [{
                "xref": "paper", "yref": "paper", "x": 0, "y": 1.0, "yanchor": "bottom",
                "xanchor": "left", "showarrow": false, "font": {"size": 11, "color": "#555"},
                "text": notes.join("; "),
            }],
        },
    }))
}

/// Parallel coordinates of the variables and objectives: a sample of the `ok` designs in
/// grey, the front on top in red.
pub fn parcoords(grid: &Space<'_>, table: &Table, scan: Option<&Scan>) -> Option<Value> {
    let axes = grid.axes();
    if axes.is_empty() {
        return None;
    }
    let objectives = grid.objectives();
    let m = objectives.len();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); axes.len() + m];
    let mut color = Vec::new();
    let mut note = String::new();
    if let Some(s) = scan {
        let (take, stride) = stride_sample(s.ok_index.len(), PARCOORDS_MAX);
        let na = axes.len();
        for &k in &take {
            let vals = grid
                .values(
                    s.ok_index[k],
                    s.ok_values.get(k * na..(k + 1) * na).map(<[f64]>::to_vec),
                )
                .unwrap_or_default();
            for (a, x) in vals.iter().enumerate() {
                columns[a].push(*x);
            }
            for o in 0..m {
                columns[axes.len() + o].push(s.ok_objectives[k * m + o]);
            }
            color.push(0);
        }
        note = if stride > 1 {
            format!(
                "{} of {} ok designs (every {stride}th) in grey, ",
                thousands(take.len() as u64),
                thousands(s.ok_index.len() as u64)
            )
        } else {
            format!("all {} ok designs in grey, ", thousands(take.len() as u64))
        };
    }
    for r in 0..table.rows.len() {
        for (a, axis) in axes.iter().enumerate() {
            columns[a].push(table.num(r, axis.key).unwrap_or(f64::NAN));
        }
        for (o, obj) in objectives.iter().enumerate() {
            columns[axes.len() + o].push(table.num(r, &obj.name).unwrap_or(f64::NAN));
        }
        color.push(1);
    }
    let names: Vec<&str> = axes
        .iter()
        .map(|a| a.key)
        .chain(objectives.iter().map(|o| o.name.as_str()))
        .collect();
    let dims: Vec<Value> = names
        .iter()
        .zip(&columns)
        .map(|(n, c)| {
            let d = display(n);
            json!({
                "label": d.title(),
                "values": c.iter().map(|x| v(x * d.factor)).collect::<Vec<_>>(),
                "tickformat": ",.4~r",
            })
        })
        .collect();
    Some(json!({
        "data": [{
            "type": "parcoords",
            "dimensions": dims,
            "line": {"color": color, "colorscale": [[0, "#c8c8c8"], [1, "#d62728"]], "cmin": 0, "cmax": 1},
            "labelangle": -15,
        }],
        "layout": {
            "title": {"text": format!("Variables and objectives: {note}the {} front designs in red (drag along an axis to filter)", table.rows.len())},
            "height": 520, "margin": {"l": 80, "r": 80, "t": 110},
        },
    }))
}

/// Counts per violated limit or failed constraint.
pub fn failures(scan: &Scan) -> Option<Value> {
    if scan.failures.is_empty() {
        return None;
    }
    let top: Vec<_> = scan.failures.iter().take(20).collect();
    let mut data = Vec::new();
    for kind in [
        FailKind::Limit,
        FailKind::Constraint,
        FailKind::Diverged,
        FailKind::Error,
    ] {
        let mine: Vec<_> = top.iter().filter(|f| f.kind == kind).collect();
        if mine.is_empty() {
            continue;
        }
        data.push(json!({
            "type": "bar", "orientation": "h", "name": kind.name(),
            "y": mine.iter().map(|f| f.label()).collect::<Vec<_>>(),
            "x": mine.iter().map(|f| f.designs).collect::<Vec<_>>(),
            "hovertemplate": "%{y}: %{x:,} designs<extra>%{fullData.name}</extra>",
        }));
    }
    let order: Vec<String> = top.iter().map(|f| f.label()).collect();
    Some(json!({
        "data": data,
        "layout": {
            "title": {"text": format!("Designs per violated limit or failed constraint (of {} read; a design may violate several)", thousands(scan.rows))},
            "xaxis": axis("designs"),
            "yaxis": {"categoryorder": "array", "categoryarray": order, "autorange": "reversed", "automargin": true},
            "barmode": "overlay",
            "height": 160 + 26 * top.len(),
            "legend": {"orientation": "h", "y": -0.2},
        },
    }))
}

/// Where each of the most frequent limits bites: the share of designs at each value of each
/// axis that violate it.
pub fn bites(grid: &Space<'_>, scan: &Scan) -> Option<Value> {
    let axes = grid.axes();
    if axes.is_empty() || scan.failures.is_empty() {
        return None;
    }
    let cols = axes.len().min(3);
    let rows = axes.len().div_ceil(cols);
    let mut data = Vec::new();
    let mut layout = json!({
        "title": {"text": "Where each limit bites: share of the designs at each axis value that violate it"},
        "grid": {"rows": rows, "columns": cols, "pattern": "independent"},
        "height": 300 * rows + 140,
        // Below the axis titles of the last row (one row: the plot is half as tall).
        "legend": {"orientation": "h", "y": -0.24 / rows as f64},
        "hovermode": "closest",
    });
    for (a, axis_def) in axes.iter().enumerate() {
        let d = display(axis_def.key);
        let binned = if grid.binned(a) {
            format!(" (in {} bins)", axis_def.values.len())
        } else {
            String::new()
        };
        let n = if a == 0 {
            String::new()
        } else {
            (a + 1).to_string()
        };
        for (fi, f) in scan.failures.iter().take(BITES_MAX).enumerate() {
            let y: Vec<Value> = f.per_axis[a]
                .iter()
                .zip(&scan.per_axis[a])
                .map(|(&c, &t)| {
                    if t == 0 {
                        Value::Null
                    } else {
                        v(100.0 * c as f64 / t as f64)
                    }
                })
                .collect();
            data.push(json!({
                "type": "scatter", "mode": "lines+markers", "name": f.label(),
                "legendgroup": f.key, "showlegend": a == 0,
                "x": axis_def.values.iter().map(|x| v(x * d.factor)).collect::<Vec<_>>(),
                "y": y, "xaxis": format!("x{n}"), "yaxis": format!("y{n}"),
                "marker": {"size": 5}, "line": {"color": PALETTE[fi % PALETTE.len()]},
                "hovertemplate": format!("{} = %{{x}} {}{binned}<br>%{{y:.3~r}} % violate {}<extra></extra>", d.label, d.unit, f.label()),
            }));
        }
        layout[format!("xaxis{n}")] = axis(&format!("{}{binned}", d.title()));
        let mut ya = axis("% of designs");
        ya["range"] = json!([0, 105]);
        layout[format!("yaxis{n}")] = ya;
    }
    Some(json!({"data": data, "layout": layout}))
}

/// Line colours (plotly's default cycle).
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// One heat map per objective: the elasticity of the objective to each variable, per
/// analysed front design.
pub fn sensitivity(grid: &Space<'_>, details: &[Details]) -> Option<Value> {
    if details.is_empty() || grid.axes().is_empty() {
        return None;
    }
    let objectives = grid.objectives();
    let xlabels: Vec<String> = grid.axes().iter().map(|a| display(a.key).label).collect();
    let ylabels: Vec<String> = details.iter().map(|d| format!("#{}", d.index)).collect();
    let mut data = Vec::new();
    let mut layout = json!({
        "title": {"text": format!("Local elasticity (% change of the objective per % change of the variable; central differences, ±{} %)", super::front::STEP * 100.0)},
        "grid": {"rows": 1, "columns": objectives.len(), "pattern": "independent"},
        "coloraxis": {"colorscale": [[0, "#b2182b"], [0.25, "#ef8a62"], [0.5, "#f7f7f7"], [0.75, "#67a9cf"], [1, "#2166ac"]], "cmid": 0, "colorbar": {"title": {"text": "elasticity"}}},
        "height": 200 + 22 * details.len().min(40),
        "margin": {"b": 110},
    });
    for (o, obj) in objectives.iter().enumerate() {
        let n = if o == 0 {
            String::new()
        } else {
            (o + 1).to_string()
        };
        let z: Vec<Vec<Value>> = details
            .iter()
            .map(|d| {
                d.elasticity[o]
                    .iter()
                    .map(|e| e.value.map_or(Value::Null, |x| json!(sig(x, 3))))
                    .collect()
            })
            .collect();
        let notes: Vec<Vec<String>> = details
            .iter()
            .map(|d| d.elasticity[o].iter().map(|e| e.note.clone()).collect())
            .collect();
        // The cell text: the value, starred when it is not a smooth central difference.
        let text: Vec<Vec<String>> = details
            .iter()
            .map(|d| {
                d.elasticity[o]
                    .iter()
                    .map(|e| match e.value {
                        Some(v) if e.note == "central" => format!("{v:.2}"),
                        Some(v) => format!("{v:.2}*"),
                        None => String::new(),
                    })
                    .collect()
            })
            .collect();
        data.push(json!({
            "type": "heatmap", "coloraxis": "coloraxis",
            "x": xlabels, "y": ylabels, "z": z, "text": text, "customdata": notes,
            "texttemplate": "%{text}",
            "xaxis": format!("x{n}"), "yaxis": format!("y{n}"),
            "hovertemplate": format!("design %{{y}}: elasticity of {} to %{{x}} = %{{z}}<br>%{{customdata}}<extra></extra>", display(&obj.name).label),
        }));
        let mut xa = json!({"title": {"text": format!("{} ({}) to …", display(&obj.name).label, obj.direction.name())}, "automargin": true});
        xa["tickangle"] = json!(-30);
        layout[format!("xaxis{n}")] = xa;
        layout[format!("yaxis{n}")] =
            json!({"type": "category", "automargin": true, "autorange": "reversed"});
    }
    Some(json!({"data": data, "layout": layout}))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_samples_are_bounded_and_deterministic() {
        let (s, k) = stride_sample(10, 4);
        assert_eq!((s, k), (vec![0, 3, 6, 9], 3));
        let (s, _) = stride_sample(276_220, PARCOORDS_MAX);
        assert!(s.len() <= PARCOORDS_MAX && s.len() > PARCOORDS_MAX / 2);
        assert_eq!(stride_sample(3, 10).0, vec![0, 1, 2]);
        assert_eq!(thousands(1505790), "1,505,790");
        assert_eq!(thousands(999), "999");
    }
}
