//! Line charts for every command (resonance maps now; sweeps and time histories later), written
//! as PNG and SVG from one description.
//!
//! The font (DejaVu Sans, `assets/DejaVuSans.ttf`) is compiled into the binary and registered
//! with plotters' ab_glyph backend under the family name `sans-serif`, so plots need no fonts on
//! the machine. Axis labels always carry a unit: `Axis::new("input speed", "r/min")` prints
//! `input speed [r/min]`.

use anyhow::{anyhow, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Matplotlib's `tab10` colours: distinguishable, colour-blind tolerable.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One axis: quantity, unit and an optional fixed range (otherwise fitted to the data).
#[derive(Debug, Clone)]
pub struct Axis {
    /// Quantity, e.g. `frequency`.
    pub label: String,
    /// Unit, e.g. `Hz`.
    pub unit: String,
    /// Fixed (min, max); `None` (or an empty or non-finite range) fits the series and reference
    /// lines with 5 % padding.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// An axis fitted to the data.
    pub fn new(label: &str, unit: &str) -> Self {
        Self { label: label.to_string(), unit: unit.to_string(), range: None }
    }

    /// The same axis with a fixed range.
    pub fn with_range(mut self, min: f64, max: f64) -> Self {
        self.range = Some((min, max));
        self
    }

    fn description(&self) -> String {
        format!("{} [{}]", self.label, self.unit)
    }
}

/// A named data series: a line, markers, or both. A series with an empty name is drawn but not
/// listed in the legend (e.g. further harmonics sharing one entry and colour).
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// (x, y) points in axis units.
    pub points: Vec<(f64, f64)>,
    /// Join the points with a line.
    pub line: bool,
    /// Dashed instead of solid line.
    pub dashed: bool,
    /// Dash and gap lengths [px] of a dashed line (9, 5 unless set by [`Series::dashed_as`]).
    pub dash: (u32, u32),
    /// Draw a circle on every point.
    pub markers: bool,
    /// Colour; `None` takes the next palette colour.
    pub color: Option<(u8, u8, u8)>,
}

impl Series {
    /// A solid line.
    pub fn line(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            line: true,
            dashed: false,
            dash: (9, 5),
            markers: false,
            color: None,
        }
    }

    /// Markers only.
    pub fn markers(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self { markers: true, line: false, ..Self::line(name, points) }
    }

    /// The same series dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// The same series dashed with `dash` px dashes and `gap` px gaps (styles that tell lines of
    /// one colour apart).
    pub fn dashed_as(mut self, dash: u32, gap: u32) -> Self {
        self.dashed = true;
        self.dash = (dash.max(1), gap.max(1));
        self
    }

    /// The same series in a fixed colour.
    pub fn colored(mut self, rgb: (u8, u8, u8)) -> Self {
        self.color = Some(rgb);
        self
    }
}

/// A thin dashed grey reference line at a fixed x (vertical) or y (horizontal), with a label.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Position in axis units.
    pub value: f64,
    /// Text written next to the line.
    pub label: String,
}

/// Colour of every series: the palette in order of the named series; an unnamed series (for
/// example the markers drawn over a line) continues the colour of the series before it.
fn series_colors(series: &[Series]) -> Vec<RGBColor> {
    let mut next = 0;
    let mut last = PALETTE[0];
    series
        .iter()
        .map(|s| {
            let auto = if s.name.is_empty() && next > 0 {
                last
            } else {
                next += 1;
                PALETTE[(next - 1) % PALETTE.len()]
            };
            last = s.color.map_or(auto, |(r, g, b)| RGBColor(r, g, b));
            last
        })
        .collect()
}

/// A 2-D line chart.
#[derive(Debug, Clone)]
pub struct LineChart {
    /// Caption.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Data series, drawn in order, listed in the legend column right of the plot.
    pub series: Vec<Series>,
    /// Vertical reference lines (x = value).
    pub vertical: Vec<RefLine>,
    /// Horizontal reference lines (y = value).
    pub horizontal: Vec<RefLine>,
    /// Image size in pixels (the SVG uses the same user units).
    pub size_px: (u32, u32),
}

impl LineChart {
    /// An empty 1200 × 800 chart.
    pub fn new(title: &str, x: Axis, y: Axis) -> Self {
        Self {
            title: title.to_string(),
            x,
            y,
            series: Vec::new(),
            vertical: Vec::new(),
            horizontal: Vec::new(),
            size_px: (1200, 800),
        }
    }

    /// Adds a series.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }

    /// Adds a vertical reference line at x = `value`.
    pub fn vline(&mut self, value: f64, label: &str) {
        self.vertical.push(RefLine { value, label: label.to_string() });
    }

    /// Adds a horizontal reference line at y = `value`.
    pub fn hline(&mut self, value: f64, label: &str) {
        self.horizontal.push(RefLine { value, label: label.to_string() });
    }

    /// Writes `<stem>.png` and `<stem>.svg`; returns both paths.
    pub fn write(&self, stem: &Path) -> Result<[PathBuf; 2]> {
        ensure_font()?;
        let png = stem.with_extension("png");
        let svg = stem.with_extension("svg");
        draw(BitMapBackend::new(&png, self.size_px).into_drawing_area(), self)
            .with_context(|| format!("drawing {}", png.display()))?;
        draw(SVGBackend::new(&svg, self.size_px).into_drawing_area(), self)
            .with_context(|| format!("drawing {}", svg.display()))?;
        Ok([png, svg])
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(self.vertical.iter().map(|r| r.value));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(self.horizontal.iter().map(|r| r.value));
        let valid = |r: &(f64, f64)| r.0.is_finite() && r.1.is_finite() && r.0 < r.1;
        (
            self.x.range.filter(valid).unwrap_or_else(|| fit(xs)),
            self.y.range.filter(valid).unwrap_or_else(|| fit(ys)),
        )
    }
}

/// (min, max) of finite values with 5 % padding; (0, 1) when there are none.
fn fit(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded plot font could not be loaded"))
    }
}

/// Legend column width [px] for the longest series name (≈ 0.55 em per glyph at 15 px).
fn legend_width(chart: &LineChart) -> u32 {
    let longest = chart.series.iter().map(|s| s.name.chars().count()).max().unwrap_or(0);
    if longest == 0 {
        0
    } else {
        (longest as u32 * 9 + 60).clamp(120, 360)
    }
}

/// Tick labels with as many decimals as the tick spacing (≈ span / 10) needs, none for ≥ 1.
fn tick_decimals((lo, hi): (f64, f64)) -> usize {
    let step = (hi - lo).abs() / 10.0;
    if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        0
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &LineChart) -> Result<()> {
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{err}");
    root.fill(&WHITE).map_err(e)?;
    let body = root.margin(14, 0, 0, 0).titled(&chart.title, (FONT, 26)).map_err(e)?;
    let width = body.dim_in_pixel().0;
    let (plot, legend) = body.split_horizontally(width.saturating_sub(legend_width(chart)));
    let ((x0, x1), (y0, y1)) = chart.ranges();
    let (dx, dy) = (tick_decimals((x0, x1)), tick_decimals((y0, y1)));
    let x_fmt = move |v: &f64| format!("{v:.dx$}");
    let y_fmt = move |v: &f64| format!("{v:.dy$}");
    let mut ctx = ChartBuilder::on(&plot)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    ctx.configure_mesh()
        .x_desc(chart.x.description())
        .y_desc(chart.y.description())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(e)?;
    draw_reference_lines(&mut ctx, chart, (x0, x1), (y0, y1)).map_err(e)?;
    let colors = series_colors(&chart.series);
    for (s, &rgb) in chart.series.iter().zip(&colors) {
        draw_series(&mut ctx, s, rgb).map_err(e)?;
    }
    draw_legend(&legend, chart, &colors).map_err(e)?;
    root.present().map_err(e)
}

type Ctx<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_series<DB: DrawingBackend>(
    ctx: &mut Ctx<'_, DB>,
    s: &Series,
    rgb: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style = rgb.stroke_width(2);
    if s.line && s.dashed {
        ctx.draw_series(DashedLineSeries::new(s.points.iter().copied(), s.dash.0, s.dash.1, style))?;
    } else if s.line {
        ctx.draw_series(LineSeries::new(s.points.iter().copied(), style))?;
    }
    if s.markers {
        ctx.draw_series(s.points.iter().map(|&p| Circle::new(p, 5, rgb.filled())))?;
    }
    Ok(())
}

/// The legend in its own column right of the plot, one row per named series (series with an
/// empty name share the entry of an earlier one and are not listed).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    colors: &[RGBColor],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let text = (FONT, 15).into_font().color(&BLACK);
    let mut y = 40;
    for (s, &rgb) in chart.series.iter().zip(colors).filter(|(s, _)| !s.name.is_empty()) {
        let style = rgb.stroke_width(2);
        if s.line && s.dashed && s.dash == (9, 5) {
            area.draw(&PathElement::new(vec![(4, y), (13, y)], style))?;
            area.draw(&PathElement::new(vec![(18, y), (28, y)], style))?;
        } else if s.line && s.dashed {
            // the series' own pattern over the 28 px of the sample
            let (dash, gap) = (s.dash.0 as i32, s.dash.1 as i32);
            let mut x = 4;
            while x < 32 {
                area.draw(&PathElement::new(vec![(x, y), ((x + dash).min(32), y)], style))?;
                x += dash + gap;
            }
        } else if s.line {
            area.draw(&PathElement::new(vec![(4, y), (28, y)], style))?;
        }
        if s.markers {
            area.draw(&Circle::new((16, y), 5, rgb.filled()))?;
        }
        area.draw(&Text::new(s.name.clone(), (36, y - 9), text.clone()))?;
        y += 24;
    }
    Ok(())
}

/// Dashed grey lines; vertical labels beside the line at 80 % of the height, horizontal labels
/// above the line at its left end.
fn draw_reference_lines<DB: DrawingBackend>(
    ctx: &mut Ctx<'_, DB>,
    chart: &LineChart,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let grey = RGBColor(110, 110, 110).stroke_width(1);
    let text = (FONT, 14).into_font().color(&RGBColor(60, 60, 60));
    let bottom_left = text.clone().pos(Pos::new(HPos::Left, VPos::Bottom));
    for r in chart.vertical.iter().filter(|r| r.value >= x0 && r.value <= x1) {
        ctx.draw_series(DashedLineSeries::new([(r.value, y0), (r.value, y1)], 6, 4, grey))?;
        let at = (r.value + 0.005 * (x1 - x0), y0 + 0.8 * (y1 - y0));
        ctx.draw_series(std::iter::once(Text::new(r.label.clone(), at, bottom_left.clone())))?;
    }
    for r in chart.horizontal.iter().filter(|r| r.value >= y0 && r.value <= y1) {
        ctx.draw_series(DashedLineSeries::new([(x0, r.value), (x1, r.value)], 6, 4, grey))?;
        let at = (x0 + 0.005 * (x1 - x0), r.value + 0.004 * (y1 - y0));
        ctx.draw_series(std::iter::once(Text::new(r.label.clone(), at, bottom_left.clone())))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_use_as_many_decimals_as_the_spacing_needs() {
        assert_eq!(tick_decimals((0.0, 7000.0)), 0);
        assert_eq!(tick_decimals((0.0, 0.5)), 2);
        assert_eq!(tick_decimals((1.0, 1.0)), 0);
    }

    #[test]
    fn fitted_ranges_pad_the_data_and_survive_degenerate_input() {
        assert_eq!(fit([0.0, 10.0].into_iter()), (-0.5, 10.5));
        assert_eq!(fit(std::iter::empty()), (0.0, 1.0));
        assert_eq!(fit([2.0, f64::NAN].into_iter()), (1.0, 3.0));
    }

    #[test]
    fn a_chart_is_written_as_png_and_svg_with_the_embedded_font() {
        let tmp = tempfile::Builder::new().prefix("epicyclic-plot-test-").tempdir().expect("temp dir");
        let dir = tmp.path();
        let mut chart =
            LineChart::new("test", Axis::new("time", "s"), Axis::new("force", "kN").with_range(0.0, 0.0));
        chart.push(Series::line("a", vec![(0.0, 1.0), (1.0, 2.0)]));
        chart.push(Series::line("", vec![(0.0, 2.0), (1.0, 1.0)]).dashed().colored((10, 20, 30)));
        chart.push(Series::markers("b", vec![(0.5, 1.5)]));
        chart.vline(0.25, "start");
        chart.hline(1.5, "mean");
        let [png, svg] = chart.write(&dir.join("chart")).expect("drawn");
        let png_bytes = std::fs::read(&png).expect("png written");
        assert_eq!(&png_bytes[1..4], b"PNG");
        let svg_text = std::fs::read_to_string(&svg).expect("svg written");
        for text in ["time [s]", "force [kN]", "start", "mean", "test"] {
            assert!(svg_text.contains(text), "{text} missing from the SVG");
        }
    }
}
