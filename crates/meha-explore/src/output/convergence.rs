//! `convergence.svg`: a search's progress over its evaluations — the hypervolume of the
//! front of all evaluations so far (top, in the run's convention, with the first generation
//! that reaches 99 % of the final value marked) and the size of that front (bottom).

use super::search_summary::SearchInfo;
use plotters::prelude::*;

/// The evaluations at the end of the first generation whose hypervolume reaches `fraction`
/// of the final one (`None` when the hypervolume is undefined).
pub fn evaluations_to_reach(info: &SearchInfo, fraction: f64) -> Option<u64> {
    let last = info.hypervolume.value?;
    info.history
        .iter()
        .find(|g| g.hypervolume.is_some_and(|h| h >= fraction * last))
        .map(|g| g.evaluations)
}

/// Render the SVG text (`None` before the first generation).
pub fn render(info: &SearchInfo) -> Option<String> {
    let last = info.history.last()?;
    let x1 = last.evaluations.max(1) as f64;
    let hv: Vec<(f64, f64)> = info
        .history
        .iter()
        .filter_map(|g| Some((g.evaluations as f64, g.hypervolume?)))
        .collect();
    let front: Vec<(f64, f64)> = info
        .history
        .iter()
        .map(|g| (g.evaluations as f64, g.front_size as f64))
        .collect();
    let y_hv = hv.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-9) * 1.05;
    let y_front = front.iter().map(|p| p.1).fold(1.0, f64::max) * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 650)).into_drawing_area();
        root.fill(&WHITE).ok()?;
        let grey = RGBColor(90, 90, 90);
        root.draw(&Text::new(
            format!(
                "Convergence: hypervolume of the front of all evaluations ({} seed {}, \
                 population {})",
                info.method, info.seed, info.population
            ),
            (20, 10),
            ("sans-serif", 18).into_font(),
        ))
        .ok()?;
        root.draw(&Text::new(
            format!(
                "objectives normalised by the final front's ideal (0) and nadir (1), \
                 reference point {:?}",
                info.hypervolume.reference
            ),
            (20, 34),
            ("sans-serif", 13).into_font().color(&grey),
        ))
        .ok()?;
        let (top, bottom) = root.split_vertically(440);
        let mut chart = ChartBuilder::on(&top)
            .margin(15)
            .margin_top(55)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x1, 0.0..y_hv)
            .ok()?;
        chart
            .configure_mesh()
            .y_desc("hypervolume (normalised)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.3}"))
            .draw()
            .ok()?;
        chart
            .draw_series(LineSeries::new(hv.iter().copied(), BLUE.stroke_width(2)))
            .ok()?
            .label("hypervolume after each generation")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        chart
            .draw_series(hv.iter().map(|&p| Circle::new(p, 2, BLUE.filled())))
            .ok()?;
        if let (Some(v), Some(at)) = (info.hypervolume.value, evaluations_to_reach(info, 0.99)) {
            let style = RGBColor(200, 80, 0).stroke_width(1);
            chart
                .draw_series(LineSeries::new([(0.0, 0.99 * v), (x1, 0.99 * v)], style))
                .ok()?
                .label(format!(
                    "99 % of the final value: reached at {at} evaluations"
                ))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            chart
                .draw_series(LineSeries::new(
                    [(at as f64, 0.0), (at as f64, 0.99 * v)],
                    style,
                ))
                .ok()?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .ok()?;
        let mut chart = ChartBuilder::on(&bottom)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x1, 0.0..y_front)
            .ok()?;
        chart
            .configure_mesh()
            .x_desc("evaluations")
            .y_desc("designs on the front")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .ok()?;
        chart
            .draw_series(LineSeries::new(
                front.iter().copied(),
                RGBColor(60, 140, 60).stroke_width(2),
            ))
            .ok()?;
        root.present().ok()?;
    }
    Some(svg)
}
