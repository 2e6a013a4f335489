//! What the page shows for one front design when it is clicked: its variables, objectives
//! and metrics, a sizing summary, the metrics per mode, the limits its neighbours run into,
//! and its tracking traces — as JSON the page's script renders.

use super::Model;
use crate::outputs::{METRICS, SIZING_OUTPUTS};
use crate::units::{display, sig};
use serde_json::{Value, json};

fn n(x: Option<f64>, factor: f64) -> Value {
    x.map(|x| sig(x * factor, 5))
        .filter(|x| x.is_finite())
        .map_or(Value::Null, |x| json!(x))
}

fn row_of(model: &Model<'_>, r: usize, names: &[&str]) -> Vec<Value> {
    names
        .iter()
        .filter(|c| model.front.col(c).is_some())
        .map(|c| {
            let d = display(c);
            json!([d.label, n(model.front.num(r, c), d.factor), d.unit])
        })
        .collect()
}

fn trace_json(t: &super::front::ModeTrace) -> Value {
    let s = |v: &[f64], f: f64| v.iter().map(|x| sig(x * f, 4)).collect::<Vec<f64>>();
    json!({
        "mode": t.mode,
        "error": t.error,
        "t": s(&t.t_s, 1.0),
        "cmd": s(&t.command_deg, 1.0),
        "defl": s(&t.deflection_deg, 1.0),
        "cur": s(&t.current_a, 1.0),
        "pa": s(&t.p_a_pa, 1e-6),
        "pb": s(&t.p_b_pa, 1e-6),
        "pacc": s(&t.p_acc_pa, 1e-6),
    })
}

/// One entry per `pareto.csv` row, in file order.
pub fn front_json(model: &Model<'_>) -> Vec<Value> {
    let grid = model.grid;
    let axes: Vec<&str> = grid.axes().iter().map(|a| a.key).collect();
    let mut outputs: Vec<&str> = grid.objectives().iter().map(|o| o.name.as_str()).collect();
    for extra in [
        "rms_error_deg",
        "max_error_deg",
        "amplitude_ratio",
        "phase_lag_deg",
        "peak_current_a",
        "peak_voltage_v",
        "saturated_fraction",
        "peak_pressure_pa",
        "min_pressure_pa",
        "energy_per_period_j",
        "bandwidth_linear_hz",
        "bandwidth_small_signal_hz",
        "bandwidth_large_signal_hz",
        "tracking_margin",
    ] {
        if !outputs.contains(&extra) {
            outputs.push(extra);
        }
    }
    let sizing: Vec<&str> = SIZING_OUTPUTS.iter().map(|(n, _)| *n).collect();
    let modes = grid.modes();
    (0..model.front.rows.len())
        .map(|r| {
            let k = model.detail_rows.iter().position(|&x| x == r);
            let d = k.map(|k| &model.details[k]);
            let mode_rows: Vec<Value> = METRICS
                .iter()
                .map(|(m, _, _)| {
                    let disp = display(m);
                    let mut row = vec![json!(disp.title())];
                    for mode in modes {
                        row.push(n(
                            model.front.num(r, &format!("{}_{m}", mode.column())),
                            disp.factor,
                        ));
                    }
                    Value::Array(row)
                })
                .collect();
            let mut head = vec![json!("metric")];
            head.extend(modes.iter().map(|m| json!(m.name())));
            json!({
                "index": model.front.index(r),
                "vars": row_of(model, r, &axes),
                "outputs": row_of(model, r, &outputs),
                "sizing": row_of(model, r, &sizing),
                "modes": {"head": head, "rows": mode_rows},
                "blocked": d.map(|d| d.blocked.clone()),
                "traces": d.map(|d| d.traces.iter().map(trace_json).collect::<Vec<_>>()),
                "bode": Value::Null,
            })
        })
        .collect()
}
