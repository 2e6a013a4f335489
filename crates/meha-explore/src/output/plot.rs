//! `pareto.svg`: the front over the density of `ok` designs, first objective on x, second
//! on y, in engineering units ([`crate::units`]: kW/m³, °, MPa …), the prototype marked
//! (plotters, SVG backend). Readable on its own: titled axes with units, plain tick labels,
//! the front drawn last in a strong colour, the cloud binned into at most [`BINS`] shaded
//! cells (so the file stays under 300 kB whatever the grid size).

use crate::units::display;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Cells of the density view (x × y).
pub const BINS: (usize, usize) = (60, 40);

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

/// A tick label in plain decimals with as many decimals as the tick spacing needs (`step`
/// is the axis span / 10): `70`, `2.5`, `0.035`, `150,000` — never e-notation.
fn tick(v: f64, step: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_owned();
    }
    let decimals = if step > 0.0 && step.is_finite() {
        (-(step.log10().floor()) as i32 + 1).clamp(0, 12) as usize
    } else {
        3
    };
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    // Thousands separators on the integer part.
    let (sign, rest) = s.strip_prefix('-').map_or(("", s.as_str()), |r| ("-", r));
    let (int, frac) = rest
        .split_once('.')
        .map_or((rest, None), |(i, f)| (i, Some(f)));
    let g = int
        .parse::<u64>()
        .map_or_else(|_| int.to_owned(), crate::units::thousands);
    match frac {
        Some(f) => format!("{sign}{g}.{f}"),
        None => format!("{sign}{g}"),
    }
}

/// Render the SVG text (`None` when there is nothing to draw).
pub fn render(data: &PlotData) -> Option<String> {
    let (dx, dy) = (display(&data.x_name), display(&data.y_name));
    let scale = |(x, y): (f64, f64)| (x * dx.factor, y * dy.factor);
    let cloud: Vec<(f64, f64)> = data
        .cloud
        .iter()
        .map(|&(_, x, y)| scale((x, y)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let front: Vec<(f64, f64)> = data
        .front
        .iter()
        .copied()
        .map(scale)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let prototype = data
        .prototype
        .map(scale)
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in cloud.iter().chain(&front).chain(prototype.iter()) {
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
    // Bin the cloud: one shaded cell per occupied bin, darker for more designs.
    let (nx, ny) = BINS;
    let (wx, wy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
    let mut bins = vec![0u32; nx * ny];
    for &(x, y) in &cloud {
        let i = (((x - x0) / wx) as usize).min(nx - 1);
        let j = (((y - y0) / wy) as usize).min(ny - 1);
        bins[j * nx + i] += 1;
    }
    let most = bins.iter().copied().max().unwrap_or(0).max(1);
    let title = |d: &crate::units::Display, dir: &str| format!("{} {dir}", d.title());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 650)).into_drawing_area();
        root.fill(&WHITE).ok()?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Pareto front: {} vs {}", dy.label, dx.label),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(85)
            .build_cartesian_2d(x0..x1, y0..y1)
            .ok()?;
        chart
            .configure_mesh()
            .x_desc(title(&dx, ""))
            .y_desc(title(&dy, ""))
            .axis_desc_style(("sans-serif", 16))
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, (x1 - x0) / 10.0))
            .y_label_formatter(&|v| tick(*v, (y1 - y0) / 10.0))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .ok()?;
        let shade = |c: u32| {
            // Log shading: a lone design is light grey, the densest bin dark grey.
            let t = (f64::from(c).ln_1p() / f64::from(most).ln_1p()).clamp(0.0, 1.0);
            let g = (225.0 - 150.0 * t) as u8;
            RGBColor(g, g, g).filled()
        };
        let label = format!(
            "ok designs ({} sampled, binned {nx} × {ny}; darker = more)",
            cloud.len()
        );
        chart
            .draw_series(
                bins.iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0)
                    .map(|(k, &c)| {
                        let (i, j) = ((k % nx) as f64, (k / nx) as f64);
                        Rectangle::new(
                            [
                                (x0 + i * wx, y0 + j * wy),
                                (x0 + (i + 1.0) * wx, y0 + (j + 1.0) * wy),
                            ],
                            shade(c),
                        )
                    }),
            )
            .ok()?
            .label(label)
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 10, y + 5)],
                    RGBColor(150, 150, 150).filled(),
                )
            });
        let red = RGBColor(214, 39, 40);
        chart
            .draw_series(LineSeries::new(front.iter().copied(), red.stroke_width(3)))
            .ok()?
            .label(format!("Pareto front ({} designs)", front.len()))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(3)));
        chart
            .draw_series(front.iter().map(|&p| Circle::new(p, 5, red.filled())))
            .ok()?;
        if let Some(p) = prototype {
            let gold = RGBColor(255, 191, 0);
            // A black triangle under a smaller gold one: a gold marker with a dark edge.
            chart
                .draw_series(std::iter::once(TriangleMarker::new(p, 11, BLACK.filled())))
                .ok()?;
            chart
                .draw_series(std::iter::once(TriangleMarker::new(p, 8, gold.filled())))
                .ok()?
                .label("thesis prototype")
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, gold.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .ok()?;
        root.present().ok()?;
    }
    Some(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_decimals() {
        assert_eq!(tick(70_000.0, 10_000.0), "70,000");
        assert_eq!(tick(150.0, 10.0), "150");
        assert_eq!(tick(2.5, 0.5), "2.5");
        assert_eq!(tick(0.035, 0.005), "0.035");
        assert_eq!(tick(-1.25, 0.25), "-1.25");
    }

    /// The worst case for size: every bin occupied (a cloud spread uniformly), a long front.
    /// The file must stay under the 300 kB, in kW/m³ and degrees, no e-notation.
    #[test]
    fn worst_case_svg_is_small_and_readable() {
        let mut cloud = Vec::new();
        for i in 0..20_000u64 {
            let (a, b) = ((i % 200) as f64 / 200.0, (i / 200) as f64 / 100.0);
            cloud.push((i, 50_000.0 + 120_000.0 * a, 2.0 + 6.0 * b));
        }
        let front: Vec<(f64, f64)> = (0..300)
            .map(|k| (50_000.0 + 400.0 * f64::from(k), 2.0 + 0.01 * f64::from(k)))
            .collect();
        let svg = render(&PlotData {
            x_name: "power_density_w_per_m3".into(),
            y_name: "rms_error_deg".into(),
            cloud,
            front,
            prototype: Some((70_000.0, 2.7)),
        })
        .unwrap();
        assert!(svg.len() < 300_000, "{} bytes", svg.len());
        assert!(svg.contains("power density (kW/m³)"), "x title");
        assert!(svg.contains("RMS error (°)"), "y title");
        assert!(svg.contains("thesis prototype"));
        // No e-notation tick (a digit, `e`, a sign or digit) anywhere in the text elements.
        let texts: Vec<&str> = svg.split("<text").skip(1).collect();
        for t in texts {
            let body = t.split('>').nth(1).unwrap_or("");
            let body = body.split('<').next().unwrap_or("");
            let b = body.as_bytes();
            for w in b.windows(3) {
                assert!(
                    !(w[0].is_ascii_digit()
                        && w[1] == b'e'
                        && (w[2].is_ascii_digit() || w[2] == b'-' || w[2] == b'+')),
                    "e-notation in {body:?}"
                );
            }
        }
    }
}
