//! `pareto.svg`: the front over a cloud of `ok` designs, first objective on x, second on y,
//! the prototype marked (plotters, SVG backend).

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Everything the plot shows (also what a shard stores for `merge`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlotData {
    /// Axis titles (output names with their units).
    pub x_name: String,
    /// Y axis title.
    pub y_name: String,
    /// A deterministic sample of the `ok` designs: `(index, x, y)`.
    pub cloud: Vec<(u64, f64, f64)>,
    /// The front, sorted by x.
    pub front: Vec<(f64, f64)>,
    /// The prototype's `(x, y)`, when it is on the grid and both values exist.
    pub prototype: Option<(f64, f64)>,
}

/// A tick label: plain decimals when the axis' largest magnitude `hi` is in [0.01, 1e5),
/// else scientific (one style per axis).
fn tick(v: f64, hi: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (0.01..1e5).contains(&hi) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.2e}")
    }
}

/// Render the SVG text (`None` when there is nothing to draw).
pub fn render(data: &PlotData) -> Option<String> {
    let pts = || {
        data.cloud
            .iter()
            .map(|&(_, x, y)| (x, y))
            .chain(data.front.iter().copied())
            .chain(data.prototype)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return None;
    }
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            (b - a) * 0.05
        } else {
            a.abs().max(1.0) * 0.05
        };
        (a - d, b + d)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0, y1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 650)).into_drawing_area();
        root.fill(&WHITE).ok()?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Pareto front: {} vs {}", data.y_name, data.x_name),
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .ok()?;
        chart
            .configure_mesh()
            .x_desc(data.x_name.as_str())
            .y_desc(data.y_name.as_str())
            .x_label_formatter(&|v| tick(*v, x0.abs().max(x1.abs())))
            .y_label_formatter(&|v| tick(*v, y0.abs().max(y1.abs())))
            .draw()
            .ok()?;
        chart
            .draw_series(
                data.cloud
                    .iter()
                    .map(|&(_, x, y)| Circle::new((x, y), 1, RGBColor(150, 150, 150).filled())),
            )
            .ok()?
            .label("ok designs (sample)")
            .legend(|(x, y)| Circle::new((x, y), 3, RGBColor(150, 150, 150).filled()));
        chart
            .draw_series(LineSeries::new(
                data.front.iter().copied(),
                BLUE.stroke_width(2),
            ))
            .ok()?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        chart
            .draw_series(data.front.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))
            .ok()?;
        if let Some(p) = data.prototype {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(p, 8, RED.filled())))
                .ok()?
                .label("thesis prototype")
                .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, RED.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .ok()?;
        root.present().ok()?;
    }
    Some(svg)
}
