//! The study's plots, drawn with plotters as SVG (inlined in the report)
//! and PNG: learning curves, preferences learned against corrections seen,
//! hint level over the weeks, and the latency histogram.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::StudyError;
use crate::measures::{ArmSummary, Estimate};

/// The plots' typeface (DejaVu Sans Mono, under its licence beside it).
const FONT: &[u8] = include_bytes!("../assets/DejaVuSansMono.ttf");

static FONT_ONCE: Once = Once::new();

fn register_font() {
    FONT_ONCE.call_once(|| {
        // The font is bundled and known to be valid; if it were not, the
        // plots' text would fail to draw and that error would be reported.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One plot: its file name (without extension) and its title.
#[derive(Clone, Copy, Debug)]
pub enum Plot {
    /// Corrections per person per week, per arm, with intervals.
    LearningCurves,
    /// Share of corrected preferences in force after n corrections.
    LearnedVsCorrections,
    /// Mean hint level per week, per arm.
    HintLevel,
    /// Event to action latency.
    Latency,
}

impl Plot {
    /// Every plot.
    pub const ALL: [Plot; 4] = [
        Plot::LearningCurves,
        Plot::LearnedVsCorrections,
        Plot::HintLevel,
        Plot::Latency,
    ];

    /// The file name.
    pub fn name(self) -> &'static str {
        match self {
            Plot::LearningCurves => "learning-curves",
            Plot::LearnedVsCorrections => "learned-vs-corrections",
            Plot::HintLevel => "hint-level",
            Plot::Latency => "latency",
        }
    }
}

/// What the plots draw.
pub struct PlotData<'a> {
    /// Each arm's name and figures.
    pub arms: Vec<(&'a str, &'a ArmSummary)>,
    /// Every event's latency, in microseconds.
    pub latencies_us: &'a [u64],
}

const SIZE: (u32, u32) = (720, 420);

/// Draws `plot` as SVG text and writes it and a PNG into `dir`; returns the SVG.
pub fn draw(plot: Plot, data: &PlotData, dir: &Path) -> Result<String, StudyError> {
    register_font();
    let fail = |e: String| StudyError::Plot {
        name: plot.name().into(),
        message: e,
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        paint(plot, data, &root).map_err(fail)?;
    }
    let svg_path = dir.join(format!("{}.svg", plot.name()));
    std::fs::write(&svg_path, &svg).map_err(crate::error::io(&svg_path))?;
    let png_path = dir.join(format!("{}.png", plot.name()));
    {
        let root = BitMapBackend::new(&png_path, SIZE).into_drawing_area();
        paint(plot, data, &root).map_err(fail)?;
    }
    Ok(svg)
}

fn paint<DB: DrawingBackend>(
    plot: Plot,
    data: &PlotData,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| format!("{x:?}");
    root.fill(&WHITE).map_err(e)?;
    match plot {
        Plot::LearningCurves => curves(
            root,
            "Corrections per person per week (95% CI)",
            "corrections",
            data,
            |s| s.corrections_per_week_ci.clone(),
        )?,
        Plot::HintLevel => curves(
            root,
            "Mean hint level per week (1 supportive .. 5 demonstration)",
            "level",
            data,
            |s| s.hint_level_per_week.clone(),
        )?,
        Plot::LearnedVsCorrections => {
            let top = data
                .arms
                .iter()
                .map(|(_, s)| s.learned_after_corrections.len())
                .max()
                .unwrap_or(1)
                .max(1);
            let mut chart = ChartBuilder::on(root)
                .caption(
                    "Corrected preferences in force after n corrections",
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(48)
                .build_cartesian_2d(0.5f64..top as f64 + 0.5, 0f64..1.05f64)
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc("corrections seen")
                .y_desc("share in force")
                .draw()
                .map_err(e)?;
            for (i, (name, s)) in data.arms.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                let points: Vec<(f64, f64)> = s
                    .learned_after_corrections
                    .iter()
                    .enumerate()
                    .map(|(n, v)| (n as f64 + 1.0, *v))
                    .collect();
                chart
                    .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
                    .map_err(e)?
                    .label(*name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
                chart
                    .draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))
                    .map_err(e)?;
            }
            legend(&mut chart).map_err(e)?;
        }
        Plot::Latency => {
            let mut ms: Vec<f64> = data
                .latencies_us
                .iter()
                .map(|u| *u as f64 / 1000.0)
                .collect();
            ms.sort_by(f64::total_cmp);
            let top = ms
                .get(((ms.len() as f64) * 0.995) as usize)
                .or(ms.last())
                .copied()
                .unwrap_or(1.0)
                .max(0.001);
            const BINS: usize = 40;
            let width = top / BINS as f64;
            let mut counts = [0usize; BINS];
            for v in &ms {
                counts[((v / width) as usize).min(BINS - 1)] += 1;
            }
            let peak = counts.iter().copied().max().unwrap_or(1).max(1);
            let mut chart = ChartBuilder::on(root)
                .caption("Event to action latency", ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..top, 0usize..peak + peak / 10 + 1)
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc("milliseconds (last bin: the slowest 0.5% too)")
                .y_desc("events")
                .draw()
                .map_err(e)?;
            chart
                .draw_series(counts.iter().enumerate().map(|(i, c)| {
                    let x0 = i as f64 * width;
                    Rectangle::new([(x0, 0), (x0 + width * 0.9, *c)], BLUE.mix(0.6).filled())
                }))
                .map_err(e)?;
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

fn curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    y_desc: &str,
    data: &PlotData,
    series: impl Fn(&ArmSummary) -> Vec<Estimate>,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| format!("{x:?}");
    let weeks = data
        .arms
        .iter()
        .map(|(_, s)| s.weeks)
        .max()
        .unwrap_or(1)
        .max(1);
    let top = data
        .arms
        .iter()
        .flat_map(|(_, s)| series(s))
        .map(|est| est.high)
        .fold(0.0f64, f64::max)
        .max(0.1)
        * 1.1;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(0.5f64..weeks as f64 + 0.5, 0f64..top)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("week")
        .y_desc(y_desc)
        .x_labels(weeks)
        .draw()
        .map_err(e)?;
    for (i, (name, s)) in data.arms.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        // Arms side by side, so their intervals do not hide each other.
        let shift = (i as f64 - data.arms.len() as f64 / 2.0) * 0.04;
        let points: Vec<(f64, Estimate)> = series(s)
            .into_iter()
            .enumerate()
            .map(|(w, est)| (w as f64 + 1.0 + shift, est))
            .collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|(x, est)| (*x, est.mean)),
                color.stroke_width(2),
            ))
            .map_err(e)?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        chart
            .draw_series(points.iter().map(|(x, est)| {
                ErrorBar::new_vertical(*x, est.low.max(0.0), est.mean, est.high, color.filled(), 8)
            }))
            .map_err(e)?;
    }
    legend(&mut chart).map_err(e)?;
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}
