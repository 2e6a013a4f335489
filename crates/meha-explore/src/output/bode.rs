//! The Bode plot of `meha-explore response --svg`: gain (dB) over phase (deg) on a shared
//! logarithmic frequency axis, the linear model as a line, the nonlinear runs as markers
//! joined by a line, the −3 dB and −45° levels of the bandwidth criterion, the requirement's
//! frequency (dashed) and the three bandwidths (dotted) marked (plotters, SVG backend). A
//! nonlinear point more than 40 dB down is drawn in the gain panel only.

use plotters::prelude::*;

/// One curve: (frequency Hz, gain dB, phase deg).
pub type Curve = Vec<(f64, f64, f64)>;

/// Everything the plot shows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BodeData {
    /// Title (design and mode).
    pub title: String,
    /// The linear model, densely sampled.
    pub linear: Curve,
    /// The nonlinear runs (empty with `--linear-only`).
    pub nonlinear: Curve,
    /// Legend text of the nonlinear runs (their amplitude).
    pub nonlinear_label: String,
    /// The requirement's frequency (Hz).
    pub requirement_hz: f64,
    /// Bandwidths to mark: (label, Hz).
    pub bandwidths: Vec<(String, f64)>,
}

/// Colours of the bandwidth markers (linear, small-signal, large-signal).
const BANDWIDTH_COLORS: [RGBColor; 3] = [
    RGBColor(23, 190, 207),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

/// A log-axis tick label without e-notation: 0.5, 1, 2, 5, 10, 20, 50, 100.
fn log_tick(v: f64) -> String {
    if v >= 1.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

/// The 1-2-5 frequencies within [lo, hi] (Hz).
fn decade_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut d = 10f64.powf(lo.log10().floor());
    while d <= hi * 1.0001 {
        for m in [1.0, 2.0, 5.0] {
            let f = d * m;
            if f >= lo * 0.9999 && f <= hi * 1.0001 {
                v.push(f);
            }
        }
        d *= 10.0;
    }
    v
}

/// Round `x` outwards to a multiple of `step`.
fn floor_to(x: f64, step: f64) -> f64 {
    (x / step).floor() * step
}

fn ceil_to(x: f64, step: f64) -> f64 {
    (x / step).ceil() * step
}

/// Render the SVG text (`None` when there is nothing to draw).
#[allow(clippy::too_many_lines)]
pub fn render(data: &BodeData) -> Option<String> {
    let all = || data.linear.iter().chain(&data.nonlinear);
    let finite = |p: &&(f64, f64, f64)| p.0 > 0.0 && p.1.is_finite() && p.2.is_finite();
    if !all().any(|p| finite(&p)) {
        return None;
    }
    let (mut f0, mut f1) = (f64::INFINITY, 0.0_f64);
    let (mut g0, mut g1) = (-3.0_f64, 0.0_f64);
    let (mut p0, mut p1) = (-45.0_f64, 0.0_f64);
    for p in all().filter(finite) {
        f0 = f0.min(p.0);
        f1 = f1.max(p.0);
        g0 = g0.min(p.1);
        g1 = g1.max(p.1);
        p0 = p0.min(p.2);
        p1 = p1.max(p.2);
    }
    if f1 <= f0 {
        f1 = f0 * 10.0;
    }
    // Gain: at most 60 dB below 0 (deeper is off the useful plot), 5 dB steps of the grid.
    let (g0, g1) = (floor_to(g0.max(-60.0), 10.0), ceil_to(g1 + 1.0, 5.0));
    let (p0, p1) = (
        floor_to(p0.max(-360.0), 45.0),
        ceil_to(p1 + 1.0, 45.0).max(0.0),
    );
    let fticks = decade_ticks(f0, f1);
    // Light lines at 1…9 × each decade.
    let mut flight = Vec::new();
    let mut d = 10f64.powf(f0.log10().floor());
    while d <= f1 {
        for m in 1..10 {
            let f = d * f64::from(m);
            if f >= f0 && f <= f1 && !fticks.iter().any(|t| (t / f - 1.0).abs() < 1e-9) {
                flight.push(f);
            }
        }
        d *= 10.0;
    }
    let grey = RGBColor(120, 120, 120);
    let lin_color = RGBColor(31, 119, 180);
    let nl_color = RGBColor(214, 39, 40);
    let req_color = RGBColor(44, 160, 44);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 820)).into_drawing_area();
        root.fill(&WHITE).ok()?;
        let (title, body) = root.split_vertically(40);
        title
            .draw(&Text::new(
                data.title.clone(),
                (20, 10),
                ("sans-serif", 22).into_font(),
            ))
            .ok()?;
        let (top, bottom) = body.split_vertically(390);
        for (panel, is_gain) in [(&top, true), (&bottom, false)] {
            // The phase panel is drawn in units of 45° so that its ticks fall on multiples of
            // 45° (labelled in degrees).
            let unit = if is_gain { 1.0 } else { 45.0 };
            let (lo, hi) = if is_gain {
                (g0, g1)
            } else {
                (p0 / unit, p1 / unit)
            };
            // Gain labels every 5 or 10 dB, phase labels every 45°.
            let y_step = if is_gain {
                if hi - lo > 40.0 { 10.0 } else { 5.0 }
            } else {
                1.0
            };
            let yticks: Vec<f64> = (0..=((hi - lo) / y_step).round() as usize)
                .map(|i| lo + y_step * i as f64)
                .collect();
            let mut chart = ChartBuilder::on(panel)
                .margin_left(15)
                .margin_right(25)
                .margin_top(10)
                .margin_bottom(5)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(
                    (f0..f1)
                        .log_scale()
                        .with_key_points(fticks.clone())
                        .with_light_points(flight.clone()),
                    lo..hi,
                )
                .ok()?;
            chart
                .configure_mesh()
                .x_desc("frequency (Hz)")
                .y_desc(if is_gain { "gain (dB)" } else { "phase (deg)" })
                .x_label_formatter(&|v| log_tick(*v))
                .y_labels(yticks.len())
                .y_max_light_lines(0)
                .y_label_formatter(&|v| format!("{:.0}", v * unit))
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 16))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(215, 215, 215))
                .draw()
                .ok()?;
            // The criterion's level and the requirement's frequency.
            let level = if is_gain {
                -20.0 * 2f64.sqrt().log10()
            } else {
                -1.0
            };
            chart
                .draw_series(LineSeries::new(
                    [(f0, level), (f1, level)],
                    ShapeStyle::from(&grey).stroke_width(1),
                ))
                .ok()?
                .label(if is_gain {
                    "−3 dB (bandwidth criterion)"
                } else {
                    "−45° (bandwidth criterion)"
                })
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], grey.stroke_width(1))
                });
            if data.requirement_hz >= f0 && data.requirement_hz <= f1 {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(data.requirement_hz, lo), (data.requirement_hz, hi)],
                        6,
                        4,
                        req_color.stroke_width(2),
                    ))
                    .ok()?
                    .label(format!("requirement {} Hz", log_tick(data.requirement_hz)))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], req_color.stroke_width(2))
                    });
            }
            let value = |p: &(f64, f64, f64)| if is_gain { p.1 } else { p.2 / unit };
            chart
                .draw_series(LineSeries::new(
                    data.linear
                        .iter()
                        .filter(finite)
                        .map(|p| (p.0, value(p).clamp(lo, hi))),
                    lin_color.stroke_width(2),
                ))
                .ok()?
                .label("linear model")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], lin_color.stroke_width(2))
                });
            // A nonlinear point more than 40 dB down has no meaningful phase (the output is a
            // few hundredths of a degree of saturated ripple): it is left out of the phase
            // panel (the table keeps it).
            let shown = |p: &&(f64, f64, f64)| finite(p) && (is_gain || p.1 > -40.0);
            if !data.nonlinear.is_empty() {
                chart
                    .draw_series(LineSeries::new(
                        data.nonlinear
                            .iter()
                            .filter(shown)
                            .map(|p| (p.0, value(p).clamp(lo, hi))),
                        nl_color.stroke_width(1),
                    ))
                    .ok()?;
                chart
                    .draw_series(
                        data.nonlinear.iter().filter(shown).map(|p| {
                            Circle::new((p.0, value(p).clamp(lo, hi)), 4, nl_color.filled())
                        }),
                    )
                    .ok()?
                    .label(data.nonlinear_label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 12, y), 4, nl_color.filled()));
            }
            // The bandwidths as thin dotted verticals in both panels (legend in the top one).
            for (i, (label, f)) in data.bandwidths.iter().enumerate() {
                if !(*f >= f0 && *f <= f1) {
                    continue;
                }
                let c = BANDWIDTH_COLORS[i % BANDWIDTH_COLORS.len()];
                let series = chart
                    .draw_series(DashedLineSeries::new(
                        [(*f, lo), (*f, hi)],
                        2,
                        3,
                        c.stroke_width(2),
                    ))
                    .ok()?;
                if is_gain {
                    series
                        .label(format!("{label} {f:.2} Hz"))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))
                        });
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerLeft)
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(grey)
                .draw()
                .ok()?;
        }
        root.present().ok()?;
    }
    Some(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_numbers_on_the_1_2_5_series() {
        assert_eq!(
            decade_ticks(0.5, 50.0),
            vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]
        );
        assert_eq!(log_tick(0.5), "0.5");
        assert_eq!(log_tick(20.0), "20");
        assert_eq!(log_tick(0.25), "0.25");
    }

    #[test]
    fn renders_both_panels_and_the_legend() {
        let lin: Curve = (0..50)
            .map(|i| {
                let f = 0.5 * 1.1f64.powi(i);
                let w = f / 10.0;
                (f, -10.0 * (1.0 + w * w).log10(), -w.atan().to_degrees())
            })
            .collect();
        let svg = render(&BodeData {
            title: "test".into(),
            nonlinear: lin.iter().step_by(5).copied().collect(),
            linear: lin,
            nonlinear_label: "nonlinear ±20°".into(),
            requirement_hz: 3.0,
            bandwidths: vec![("linear".into(), 10.0)],
        })
        .unwrap();
        for want in [
            "gain (dB)",
            "phase (deg)",
            "−3 dB",
            "−45°",
            "requirement 3 Hz",
            "linear model",
            "nonlinear ±20°",
        ] {
            assert!(svg.contains(want), "{want}");
        }
        assert!(
            !svg.contains("e-1") && !svg.contains("e1<"),
            "no e-notation ticks"
        );
    }
}
