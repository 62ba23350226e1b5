//! SVG figures of simulation results: stacked line-plot panels sharing one look.
//!
//! The API takes plain data ([`Series`] inside [`Panel`]s) and writes one SVG file; it depends on nothing
//! else in the crate. Rendering uses `plotters` with its SVG backend only: text is emitted as SVG `<text>`
//! (font family `sans-serif`), so no font files are needed and the output is byte-for-byte reproducible.
//!
//! Data handling, per series:
//! - A point is drawn only if both its x and y are finite. Non-finite points are dropped and the line is
//!   broken there (no segment bridges a gap), so a diverging run still shows everything that is finite.
//!   A finite point isolated between gaps is drawn as a small dot. A series with no finite point is an
//!   error. If a series is shredded into more than [`MAX_POINTS_PER_SERIES`]` / 2` pieces, its finite
//!   points are joined into one line instead, which keeps the file small.
//! - A series with more than [`MAX_POINTS_PER_SERIES`] finite points is downsampled for the SVG: its
//!   points (in the given order) are cut into equal index buckets and each bucket keeps only its minimum
//!   and maximum y points, in their original order, plus the series' first and last points. Spikes, the
//!   global minimum and the global maximum therefore survive; the result has at most about
//!   [`MAX_POINTS_PER_SERIES`] points.
//! - Axis ranges come from the finite data of all series of the panel, padded by 2 % (x) and 5 % (y) of the
//!   span. Constant data gets a range of ±10 % of its value (±1 around zero).
//!
//! Colours come from a fixed palette of ten (the Tableau 10 colours), in series order within each panel;
//! an eleventh series reuses the first colour. Every panel with at least one non-empty label gets a
//! legend, placed in the plot corner where it hides the least of the curves; a series with an empty label
//! gets no legend entry. Units in axis labels are the caller's business.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Series with more finite points than this are downsampled (min/max per bucket) before drawing.
pub const MAX_POINTS_PER_SERIES: usize = 5000;

/// Smallest accepted figure width in pixels.
pub const MIN_WIDTH: u32 = 200;
/// Smallest accepted panel height in pixels.
pub const MIN_PANEL_HEIGHT: u32 = 120;

/// Height in pixels of the figure title band (only when the title is not empty).
const TITLE_BAND: u32 = 44;
const FONT: &str = "sans-serif";

/// Tableau 10.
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

/// One named curve: x and y of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Series {
    /// Shorthand for the struct literal.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.into(), x, y }
    }
}

/// One panel: title, axis labels, curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

impl Panel {
    /// Shorthand for the struct literal.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), series }
    }
}

/// Writes a figure of stacked panels (one column, shared look) to an SVG file.
///
/// The figure is `width` pixels wide and `height_per_panel * panels.len()` pixels high, plus a title band
/// when `title` is not empty. Errors (I/O, no panel, a panel without series, mismatched x/y lengths, a
/// series without a finite point, a data range too wide for f64, a size below [`MIN_WIDTH`] x
/// [`MIN_PANEL_HEIGHT`]) are returned as a message naming the file and the problem, never a panic. The
/// parent directory must exist. See the module docs for how non-finite and very long data are handled.
pub fn write_svg(path: &Path, title: &str, panels: &[Panel], width: u32, height_per_panel: u32) -> Result<(), String> {
    let fail = |msg: String| format!("plot {}: {msg}", path.display());
    if panels.is_empty() {
        return Err(fail("no panel to draw".into()));
    }
    if width < MIN_WIDTH || height_per_panel < MIN_PANEL_HEIGHT {
        return Err(fail(format!(
            "figure size {width} x {height_per_panel} per panel is below the minimum {MIN_WIDTH} x {MIN_PANEL_HEIGHT}"
        )));
    }
    let title_band = if title.is_empty() { 0 } else { TITLE_BAND };
    let height = u32::try_from(panels.len())
        .ok()
        .and_then(|n| n.checked_mul(height_per_panel))
        .and_then(|h| h.checked_add(title_band))
        .ok_or_else(|| fail("figure height overflows u32".into()))?;

    let prepared = panels
        .iter()
        .enumerate()
        .map(|(i, p)| prepare_panel(p).map_err(|e| fail(format!("panel {i} ({:?}): {e}", p.title))))
        .collect::<Result<Vec<_>, _>>()?;

    let svg = match catch_unwind(AssertUnwindSafe(|| render(title, &prepared, (width, height), title_band))) {
        Ok(Ok(svg)) => svg,
        Ok(Err(e)) => return Err(fail(format!("drawing failed: {e}"))),
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            return Err(fail(format!("plotting library panicked: {msg}")));
        }
    };
    std::fs::write(path, svg).map_err(|e| fail(format!("cannot write file: {e}")))
}

/// Convenience: PSO convergence (best fitness per iteration, optionally mean fitness), the paper's Fig. 2.
///
/// `best[k]` (and `mean[k]`) is plotted at iteration `k + 1`; `mean` must have the same length as `best`.
/// The figure is 800 x 400 pixels, titled "PSO convergence", with the y axis labelled `fitness_label`.
/// Errors as for [`write_svg`].
pub fn convergence_svg(path: &Path, best: &[f64], mean: Option<&[f64]>, fitness_label: &str) -> Result<(), String> {
    if best.is_empty() {
        return Err(format!("plot {}: no iteration to plot (best fitness is empty)", path.display()));
    }
    if let Some(m) = mean
        && m.len() != best.len()
    {
        return Err(format!(
            "plot {}: mean fitness has {} iterations but best fitness has {}",
            path.display(),
            m.len(),
            best.len()
        ));
    }
    let iterations: Vec<f64> = (1..=best.len()).map(|k| k as f64).collect();
    let mut series = vec![Series::new("best", iterations.clone(), best.to_vec())];
    if let Some(m) = mean {
        series.push(Series::new("mean", iterations, m.to_vec()));
    }
    let panel = Panel::new("Fitness per iteration", "iteration", fitness_label, series);
    write_svg(path, "PSO convergence", &[panel], 800, 400)
}

/// A series ready to draw: finite, downsampled polylines.
struct PreparedSeries {
    label: String,
    segments: Vec<Vec<(f64, f64)>>,
}

struct PreparedPanel {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<PreparedSeries>,
    x_range: (f64, f64),
    y_range: (f64, f64),
}

fn prepare_panel(panel: &Panel) -> Result<PreparedPanel, String> {
    if panel.series.is_empty() {
        return Err("no series to draw".into());
    }
    let mut series = Vec::with_capacity(panel.series.len());
    for (j, s) in panel.series.iter().enumerate() {
        let segments = prepare_series(s).map_err(|e| format!("series {j} ({:?}): {e}", s.label))?;
        series.push(PreparedSeries { label: s.label.clone(), segments });
    }
    let points = || series.iter().flat_map(|s| s.segments.iter().flatten());
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in points() {
        x_lo = x_lo.min(x);
        x_hi = x_hi.max(x);
        y_lo = y_lo.min(y);
        y_hi = y_hi.max(y);
    }
    let x_range = padded(x_lo, x_hi, 0.02).ok_or("x data range is too wide to plot")?;
    let y_range = padded(y_lo, y_hi, 0.05).ok_or("y data range is too wide to plot")?;
    Ok(PreparedPanel {
        title: panel.title.clone(),
        x_label: panel.x_label.clone(),
        y_label: panel.y_label.clone(),
        series,
        x_range,
        y_range,
    })
}

/// Splits a series into runs of finite points and downsamples them (see the module docs).
fn prepare_series(s: &Series) -> Result<Vec<Vec<(f64, f64)>>, String> {
    if s.x.len() != s.y.len() {
        return Err(format!("x has {} points but y has {}", s.x.len(), s.y.len()));
    }
    let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            segments.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    let total: usize = segments.iter().map(Vec::len).sum();
    if total == 0 {
        return Err(format!("no finite point among its {} points", s.x.len()));
    }
    if segments.len() > MAX_POINTS_PER_SERIES / 2 {
        segments = vec![segments.concat()];
    }
    if total > MAX_POINTS_PER_SERIES {
        for seg in &mut segments {
            let budget = (MAX_POINTS_PER_SERIES * seg.len() / total).max(4);
            *seg = downsample_min_max(seg, budget);
        }
    }
    Ok(segments)
}

/// Keeps at most about `max_points` of `points`: the first and last, and per index bucket the points with
/// the smallest and largest y, in their original order.
fn downsample_min_max(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= max_points.max(4) {
        return points.to_vec();
    }
    let buckets = (max_points.max(4) - 2) / 2;
    let mut out = Vec::with_capacity(2 * buckets + 2);
    let mut last_kept = None;
    let mut keep = |i: usize, out: &mut Vec<(f64, f64)>| {
        if last_kept != Some(i) {
            out.push(points[i]);
            last_kept = Some(i);
        }
    };
    keep(0, &mut out);
    for b in 0..buckets {
        let (start, end) = (b * n / buckets, (b + 1) * n / buckets);
        if start >= end {
            continue;
        }
        let (mut i_min, mut i_max) = (start, start);
        for i in start..end {
            if points[i].1 < points[i_min].1 {
                i_min = i;
            }
            if points[i].1 > points[i_max].1 {
                i_max = i;
            }
        }
        keep(i_min.min(i_max), &mut out);
        keep(i_min.max(i_max), &mut out);
    }
    keep(n - 1, &mut out);
    out
}

/// The data range widened by `frac` of its span on each side; constant data gets ±10 % of its value
/// (±1 around zero). `None` if the range is not representable.
fn padded(lo: f64, hi: f64, frac: f64) -> Option<(f64, f64)> {
    let span = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    let (a, b) = if span <= magnitude * 1e-12 {
        let mid = 0.5 * (lo + hi);
        let half = if magnitude == 0.0 { 1.0 } else { 0.1 * magnitude };
        (mid - half, mid + half)
    } else {
        (lo - frac * span, hi + frac * span)
    };
    (a.is_finite() && b.is_finite() && (b - a).is_finite()).then_some((a, b))
}

/// A tick label for a value on an axis whose ticks are at least `step` apart: as few decimals as the
/// step needs, scientific notation for very large or very small magnitudes.
fn tick_label(v: f64, step: f64, magnitude: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&magnitude) {
        let digits = ((magnitude / step).log10().ceil().max(0.0) as usize).min(4);
        let s = format!("{v:.digits$e}");
        return match s.split_once('e') {
            Some((mantissa, exp)) if mantissa.contains('.') => {
                format!("{}e{exp}", mantissa.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        };
    }
    let decimals = ((1.0 - step.log10().floor()).max(0.0) as usize).min(8);
    let s = format!("{v:.decimals$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

/// The plot corner where a legend box of `legend_frac` (width, height; fractions of the plot area) covers
/// the least of the drawn lines, sampled along each segment (ties: upper right first).
fn legend_corner(panel: &PreparedPanel, legend_frac: (f64, f64)) -> SeriesLabelPosition {
    const SAMPLES_PER_SEGMENT: usize = 8;
    let (x0, x1) = panel.x_range;
    let (y0, y1) = panel.y_range;
    let (xw, yw) = (legend_frac.0.clamp(0.05, 1.0) * (x1 - x0), legend_frac.1.clamp(0.05, 1.0) * (y1 - y0));
    let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
    let mut count = |x: f64, y: f64| {
        let (right, left, upper, lower) = (x >= x1 - xw, x <= x0 + xw, y >= y1 - yw, y <= y0 + yw);
        counts[0] += usize::from(upper && right);
        counts[1] += usize::from(upper && left);
        counts[2] += usize::from(lower && right);
        counts[3] += usize::from(lower && left);
    };
    for seg in panel.series.iter().flat_map(|s| &s.segments) {
        if let [(x, y)] = seg.as_slice() {
            count(*x, *y);
        }
        for w in seg.windows(2) {
            let ((xa, ya), (xb, yb)) = (w[0], w[1]);
            for k in 0..SAMPLES_PER_SEGMENT {
                let f = k as f64 / SAMPLES_PER_SEGMENT as f64;
                count(xa + f * (xb - xa), ya + f * (yb - ya));
            }
        }
        if let Some(&(x, y)) = seg.last() {
            count(x, y);
        }
    }
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ][best]
        .clone()
}

const X_TICKS: usize = 10;
const Y_TICKS: usize = 6;

fn render(title: &str, panels: &[PreparedPanel], size: (u32, u32), title_band: u32) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = if title_band > 0 {
            let (top, body) = root.split_vertically(title_band);
            let style =
                (FONT, 22).into_font().style(FontStyle::Bold).color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
            top.draw(&Text::new(title, ((size.0 / 2) as i32, (title_band / 2) as i32), style))
                .map_err(|e| e.to_string())?;
            body
        } else {
            root.clone()
        };
        let areas = body.split_evenly((panels.len(), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &PreparedPanel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (x0, x1) = panel.x_range;
    let (y0, y1) = panel.y_range;

    let mut builder = ChartBuilder::on(area);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, (FONT, 17));
    }
    builder.margin_top(6).margin_bottom(4).margin_left(8).margin_right(24);
    builder.x_label_area_size(48).y_label_area_size(84);
    let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;

    let x_step = (x1 - x0) / X_TICKS as f64;
    let y_step = (y1 - y0) / Y_TICKS as f64;
    let x_mag = x0.abs().max(x1.abs());
    let y_mag = y0.abs().max(y1.abs());
    let x_fmt = move |v: &f64| tick_label(*v, x_step, x_mag);
    let y_fmt = move |v: &f64| tick_label(*v, y_step, y_mag);
    chart
        .configure_mesh()
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .axis_style(BLACK.mix(0.7))
        .draw()
        .map_err(err)?;

    let mut any_label = false;
    for (k, s) in panel.series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let line = color.stroke_width(2);
        for (n, seg) in s.segments.iter().enumerate() {
            let anno = if seg.len() == 1 {
                chart.draw_series(std::iter::once(Circle::new(seg[0], 3, color.filled()))).map_err(err)?
            } else {
                chart.draw_series(LineSeries::new(seg.iter().copied(), line)).map_err(err)?
            };
            if n == 0 && !s.label.is_empty() {
                any_label = true;
                anno.label(s.label.as_str()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], line));
            }
        }
    }
    if any_label {
        // Estimated legend box in pixels (13 px labels, about 7 px per character), plus a little room.
        let (w, h) = chart.plotting_area().dim_in_pixel();
        let labelled: Vec<&PreparedSeries> = panel.series.iter().filter(|s| !s.label.is_empty()).collect();
        let chars = labelled.iter().map(|s| s.label.chars().count()).max().unwrap_or(0);
        let legend_px = (60.0 + 7.0 * chars as f64, 24.0 + 19.0 * labelled.len() as f64);
        let legend_frac = (legend_px.0 / f64::from(w.max(1)), legend_px.1 / f64::from(h.max(1)));
        chart
            .configure_series_labels()
            .position(legend_corner(panel, legend_frac))
            .margin(8)
            .label_font((FONT, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn temp_svg(name: &str) -> PathBuf {
        static N: AtomicUsize = AtomicUsize::new(0);
        let k = N.fetch_add(1, Ordering::Relaxed);
        std::env::temp_dir().join(format!("helmsman-plot-{}-{k}-{name}.svg", std::process::id()))
    }

    fn sine(label: &str, n: usize, phase: f64) -> Series {
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let y = x.iter().map(|t| (t * 0.2 + phase).sin() * 10.0).collect();
        Series::new(label, x, y)
    }

    #[test]
    fn writes_svg_with_titles_and_labels() {
        let path = temp_svg("basic");
        let panels = vec![
            Panel::new(
                "Heading tracking",
                "time (s)",
                "heading (deg)",
                vec![sine("desired heading", 1000, 0.0), sine("actual heading", 1000, 0.3)],
            ),
            Panel::new("Rudder", "time (s)", "rudder angle (deg)", vec![sine("rudder command", 1000, 1.0)]),
        ];
        write_svg(&path, "Course keeping & test", &panels, 900, 300).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        for text in [
            "Course keeping &amp; test",
            "Heading tracking",
            "Rudder",
            "time (s)",
            "heading (deg)",
            "rudder angle (deg)",
            "desired heading",
            "actual heading",
            "rudder command",
        ] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        // Distinct colours for the two series of the first panel.
        assert!(svg.contains("#1F77B4") && svg.contains("#FF7F0E"), "palette colours missing");
    }

    #[test]
    fn convergence_figure() {
        let path = temp_svg("pso");
        let best = [0.5, 0.3, 0.1, 0.05, 0.0117, 0.0117];
        let mean = [0.9, 0.7, 0.4, 0.2, 0.05, 0.02];
        convergence_svg(&path, &best, Some(&mean), "RMSE").unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert!(svg.starts_with("<svg"));
        for text in ["PSO convergence", "iteration", "RMSE", "best", "mean"] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        let err = convergence_svg(&path, &best, Some(&mean[..3]), "RMSE").unwrap_err();
        assert!(err.contains("mean fitness has 3"), "{err}");
        assert!(convergence_svg(&path, &[], None, "RMSE").is_err());
        assert!(!path.exists());
    }

    #[test]
    fn mismatched_lengths_is_an_error_naming_file_and_series() {
        let path = temp_svg("mismatch");
        let panel = Panel::new("p", "x", "y", vec![Series::new("bad", vec![0.0, 1.0, 2.0], vec![0.0, 1.0])]);
        let err = write_svg(&path, "t", &[panel], 600, 300).unwrap_err();
        assert!(err.contains(&path.display().to_string()), "{err}");
        assert!(err.contains("\"bad\"") && err.contains("x has 3 points but y has 2"), "{err}");
        assert!(!path.exists());
    }

    #[test]
    fn all_nan_series_is_an_error() {
        let path = temp_svg("nan");
        let panel = Panel::new(
            "p",
            "x",
            "y",
            vec![
                sine("fine", 10, 0.0),
                Series::new("nan", vec![0.0, 1.0, 2.0], vec![f64::NAN, f64::INFINITY, f64::NAN]),
            ],
        );
        let err = write_svg(&path, "t", &[panel], 600, 300).unwrap_err();
        assert!(err.contains("no finite point") && err.contains("\"nan\""), "{err}");
        assert!(!path.exists());
    }

    #[test]
    fn other_input_errors() {
        let path = temp_svg("errors");
        assert!(write_svg(&path, "t", &[], 600, 300).unwrap_err().contains("no panel"));
        let empty = Panel::new("p", "x", "y", vec![]);
        assert!(write_svg(&path, "t", &[empty], 600, 300).unwrap_err().contains("no series"));
        let ok = Panel::new("p", "x", "y", vec![sine("s", 10, 0.0)]);
        assert!(write_svg(&path, "t", std::slice::from_ref(&ok), 10, 300).unwrap_err().contains("minimum"));
        let huge = Panel::new("p", "x", "y", vec![Series::new("s", vec![0.0, 1.0], vec![-f64::MAX, f64::MAX])]);
        assert!(write_svg(&path, "t", &[huge], 600, 300).unwrap_err().contains("too wide"));
        let missing = std::env::temp_dir().join("helmsman-no-such-dir-for-plot").join("x.svg");
        let err = write_svg(&missing, "t", &[ok], 600, 300).unwrap_err();
        assert!(err.contains("cannot write") && err.contains("x.svg"), "{err}");
        assert!(!path.exists());
    }

    #[test]
    fn non_finite_points_are_dropped_and_constant_data_plots() {
        let path = temp_svg("diverging");
        let mut y: Vec<f64> = (0..100).map(|i| (i as f64 * 0.1).exp()).collect();
        y[50] = f64::NAN;
        y.extend([f64::INFINITY, f64::NAN]);
        let x = (0..y.len()).map(|i| i as f64).collect();
        let panels = [
            Panel::new("diverging", "t", "y", vec![Series::new("run", x, y)]),
            Panel::new("constant", "t", "y", vec![Series::new("zero", vec![0.0, 1.0], vec![0.0, 0.0])]),
            Panel::new("single", "t", "y", vec![Series::new("", vec![3.0], vec![7.0])]),
        ];
        write_svg(&path, "", &panels, 600, 200).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert!(svg.starts_with("<svg") && svg.contains("diverging") && svg.contains("single"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));

        let s = Series::new("s", vec![0.0, 1.0, 2.0, 3.0, 4.0], vec![1.0, f64::NAN, 2.0, 3.0, f64::NAN]);
        assert_eq!(prepare_series(&s).unwrap(), vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
    }

    #[test]
    fn downsampling_keeps_global_min_and_max_of_spiky_series() {
        let n = 200_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 3.0).sin()).collect();
        y[12_345] = 50.0; // one-sample spikes
        y[150_001] = -80.0;
        let s = Series::new("spiky", x.clone(), y.clone());
        let segments = prepare_series(&s).unwrap();
        assert_eq!(segments.len(), 1);
        let pts = &segments[0];
        assert!(pts.len() <= MAX_POINTS_PER_SERIES + 2, "{} points", pts.len());
        assert!(pts.len() > MAX_POINTS_PER_SERIES / 2);
        assert!(pts.contains(&(x[12_345], 50.0)) && pts.contains(&(x[150_001], -80.0)));
        assert_eq!(pts.first(), Some(&(x[0], y[0])));
        assert_eq!(pts.last(), Some(&(x[n - 1], y[n - 1])));
        assert!(pts.windows(2).all(|w| w[0].0 < w[1].0), "order kept");

        let path = temp_svg("long");
        write_svg(&path, "long", &[Panel::new("p", "t", "y", vec![s])], 800, 300).unwrap();
        let size = std::fs::metadata(&path).unwrap().len();
        std::fs::remove_file(&path).ok();
        assert!(size < 200_000, "svg is {size} bytes");
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.30000000000000004, 0.1, 1.0), "0.3");
        assert_eq!(tick_label(2.0, 0.5, 10.0), "2");
        assert_eq!(tick_label(1e-17, 0.1, 1.0), "0");
        assert_eq!(tick_label(0.25, 0.05, 1.0), "0.25");
        assert_eq!(tick_label(150.0, 20.0, 200.0), "150");
        assert_eq!(tick_label(120000.0, 20000.0, 200000.0), "1.2e5");
        assert_eq!(tick_label(0.0002, 0.0001, 0.0005), "2e-4");
    }
}
