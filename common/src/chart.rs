//! Line charts for the lessons' measurements (acne against scale, error against cost), drawn
//! with plotters into a PNG.

use std::cell::RefCell;
use std::path::Path;
use std::sync::Once;

use anyhow::{Result, anyhow};
use image::RgbImage;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::image_io::write_png;

/// DejaVu Sans (Bitstream Vera licence, `common/fonts/DejaVuSans-LICENSE.txt`), embedded so
/// charts draw the same text on every machine.
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// One line on a chart.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    /// `(x, y)` points in order of x.
    pub points: Vec<(f64, f64)>,
}

/// How an axis maps values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    Linear,
    /// Powers of ten; points with a value <= 0 on this axis are left out of the line.
    Log,
    /// Powers of ten down to `10^zero_at`, where the axis stops and reads "0": values at or
    /// below it (zero included) are drawn there. For fractions of pixels, pick `zero_at` below
    /// one pixel's fraction, and every measured value keeps its true height, while on a linear
    /// axis 0.01 % and 0 lie on the same line. (A symmetric-log axis without negative values.)
    LogOrZero {
        zero_at: i32,
    },
}

/// Where `v` goes on `axis`, in the drawing's coordinates (`log10` for the log axes); `None`
/// when it cannot be drawn there.
pub fn axis_position(axis: Axis, v: f64) -> Option<f64> {
    match axis {
        Axis::Linear => Some(v),
        Axis::Log if v > 0.0 => Some(v.log10()),
        Axis::Log => None,
        Axis::LogOrZero { .. } if v.is_nan() => None,
        Axis::LogOrZero { zero_at } => Some(v.log10().max(zero_at as f64)),
    }
}

/// The tick label at drawing coordinate `v` of `axis`, on an axis whose drawn range spans
/// `span` drawing units (decades, on the log axes). Ticks are at least a twentieth of the span
/// apart, so the labels carry as many digits as that takes for no two of them to read alike.
pub fn axis_label(axis: Axis, v: f64, span: f64) -> String {
    let finest = (span.abs() / 20.0).max(1e-12);
    let power = |v: f64| {
        // (`<=` would do as well: a tick exactly 1e-9 off a power of ten is never drawn.)
        if (v - v.round()).abs() < 1e-9 {
            return format!("1e{v:.0}");
        }
        // Neighbouring ticks differ by a factor of 10^finest: enough significant digits to
        // tell 1 from 10^finest apart.
        let digits = (-(10f64.powf(finest) - 1.0).log10()).ceil().clamp(1.0, 8.0) as usize;
        format!("{:.*e}", digits, 10f64.powf(v))
    };
    match axis {
        Axis::Linear => {
            let decimals = (-finest.log10()).ceil().clamp(0.0, 12.0) as usize;
            let text = format!("{v:.*}", decimals);
            let text = if text.contains('.') {
                text.trim_end_matches('0').trim_end_matches('.')
            } else {
                &text
            };
            // (-0 reads 0.)
            if text == "-0" {
                "0".to_string()
            } else {
                text.to_string()
            }
        }
        Axis::Log => power(v),
        Axis::LogOrZero { zero_at } if v <= zero_at as f64 + 1e-9 => "0".to_string(),
        Axis::LogOrZero { .. } => power(v),
    }
}

/// A chart: a title, two labelled axes and some lines.
#[derive(Clone, Debug)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_axis: Axis,
    pub y_axis: Axis,
    pub series: Vec<Series>,
}

/// Each chart's size in pixels, side by side in the saved image.
const PANEL: (u32, u32) = (760, 480);

/// The width of the legend strip at the right of each chart.
const LEGEND_WIDTH: u32 = 160;

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Draws `charts` side by side and writes them to `path` as a PNG, atomically.
pub fn save_charts(charts: &[Chart], path: &Path) -> Result<()> {
    save_chart_rows(&[charts.to_vec()], path)
}

/// Draws each row of `rows` side by side, the rows one under the other, and writes them to
/// `path` as a PNG, atomically. Every row must hold as many charts as the others: a grid has
/// no empty panels.
pub fn save_chart_rows(rows: &[Vec<Chart>], path: &Path) -> Result<()> {
    write_png(&draw_chart_rows(rows)?, path)
}

/// The picture [`save_chart_rows`] writes: rows of charts side by side, each panel the same
/// size.
pub fn draw_chart_rows(rows: &[Vec<Chart>]) -> Result<RgbImage> {
    register_font();
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0).max(1);
    if rows.iter().any(|row| row.len() != columns) {
        let lengths: Vec<usize> = rows.iter().map(Vec::len).collect();
        return Err(anyhow!(
            "a grid of charts with empty panels (rows of {lengths:?} charts)"
        ));
    }

    let (width, height) = (PANEL.0 * columns as u32, PANEL.1 * rows.len().max(1) as u32);
    let mut pixels = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        let panels = root.split_evenly((rows.len().max(1), columns));
        for (row, charts) in rows.iter().enumerate() {
            for (chart, panel) in charts.iter().zip(&panels[row * columns..]) {
                draw(chart, panel)
                    .map_err(|err| anyhow!("cannot draw chart {:?}: {err}", chart.title))?;
            }
        }
        root.present()
            .map_err(|err| anyhow!("cannot draw charts: {err}"))?;
    }
    RgbImage::from_raw(width, height, pixels)
        .ok_or_else(|| anyhow!("chart buffer has the wrong size"))
}

/// The first series of `chart` drawn wholly under an earlier one (every point of it at a
/// point of the earlier one, so that it cannot be seen), and that earlier one, by name. A
/// lesson's charts are tested to have none; where measured data puts one there all the same,
/// its legend says what it lies under.
pub fn hidden_series(chart: &Chart) -> Option<(&str, &str)> {
    (0..chart.series.len()).find_map(|i| {
        let under = hidden_under(chart, i)?;
        Some((chart.series[i].name.as_str(), under))
    })
}

/// Where `series` is drawn on `chart`, in drawing coordinates: the points its axes can show.
fn drawn_points(chart: &Chart, series: &Series) -> Vec<(f64, f64)> {
    series
        .points
        .iter()
        .filter_map(|&(x, y)| {
            Some((
                axis_position(chart.x_axis, x)?,
                axis_position(chart.y_axis, y)?,
            ))
        })
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// The name of the earlier series that series `i` of `chart` lies wholly under, if any.
fn hidden_under(chart: &Chart, i: usize) -> Option<&str> {
    let drawn = |series: &Series| drawn_points(chart, series);
    let same = |a: (f64, f64), b: (f64, f64)| {
        // Apart by rounding only: relatively far from zero, absolutely near it.
        let close = |p: f64, q: f64| (p - q).abs() <= 1e-9 * (1.0 + p.abs().max(q.abs()));
        close(a.0, b.0) && close(a.1, b.1)
    };
    let points = drawn(&chart.series[i]);
    if points.is_empty() {
        return None;
    }
    chart.series[..i].iter().find_map(|earlier| {
        let under = drawn(earlier);
        points
            .iter()
            .all(|&p| under.iter().any(|&q| same(p, q)))
            .then_some(earlier.name.as_str())
    })
}

/// Writes `text` on `image` with its top left corner at `(x, y)`: white, 16 pixels high, on a
/// half-transparent black box, so that it reads over any picture (the labels of `--compare`).
pub fn label(image: &mut RgbImage, text: &str, x: u32, y: u32) {
    label_sized(image, text, x, y, 16);
}

/// [`label`] in letters of `px` pixels (the font's size); returns the box's width and height
/// (nothing drawn for empty text: 0, 0).
pub fn label_sized(image: &mut RgbImage, text: &str, x: u32, y: u32, px: u32) -> (u32, u32) {
    if text.is_empty() {
        return (0, 0);
    }
    register_font();
    let (width, height) = image.dimensions();
    let area = BitMapBackend::with_buffer(image, (width, height)).into_drawing_area();
    let font = ("sans-serif", px as f64).into_font();
    let style = font.color(&WHITE);
    // A label that cannot be drawn is left out: the picture is still right without it.
    let (w, h) = area.estimate_text_size(text, &style).unwrap_or((0, 0));
    let pad = label_padding(px);
    let (x, y) = (x as i32, y as i32);
    let corner = (x + (w + 2 * pad) as i32, y + (h + 2 * pad) as i32);
    let _ = area.draw(&Rectangle::new([(x, y), corner], BLACK.mix(0.55).filled()));
    let _ = area.draw(&Text::new(
        text.to_string(),
        (x + pad as i32, y + pad as i32 + 1),
        style,
    ));
    let _ = area.present();
    (w + 2 * pad, h + 2 * pad)
}

/// `text` in white letters of `px` pixels with its top left corner at `(x, y)`, no box (the
/// window's strip and panels, which are dark already).
pub fn plain_text(image: &mut RgbImage, text: &str, x: u32, y: u32, px: u32) {
    if text.is_empty() {
        return;
    }
    register_font();
    let (width, height) = image.dimensions();
    let area = BitMapBackend::with_buffer(image, (width, height)).into_drawing_area();
    let style = ("sans-serif", px as f64).into_font().color(&WHITE);
    let _ = area.draw(&Text::new(text.to_string(), (x as i32, y as i32), style));
    let _ = area.present();
}

/// The margin round a label's text, inside its box: 4 pixels at 16, in proportion above.
fn label_padding(px: u32) -> u32 {
    (px / 4).max(4)
}

/// The width and height of the box plotters gives `text` in letters of `px` pixels, as
/// [`label_sized`] places it (without the box's margin): quick, for fitting words to a line.
pub fn text_box(text: &str, px: u32) -> (u32, u32) {
    register_font();
    ("sans-serif", px as f64)
        .into_font()
        .box_size(text)
        .unwrap_or((0, 0))
}

/// The size of the box [`label`] draws for `text`, at its top left corner: (width, height).
pub fn label_size(text: &str) -> (u32, u32) {
    if text.is_empty() {
        return (0, 0);
    }
    register_font();
    let (w, h) = ("sans-serif", 16)
        .into_font()
        .box_size(text)
        .unwrap_or((0, 0));
    (w + 8, h + 8)
}

/// The pixels that `text`, written `px` high from `(0, 0)`, lights: the left and top of their
/// bounding box (the glyphs reach above the point text is drawn from) and its width and height.
/// Measured by drawing it, as no font metric says where the rasterised glyphs land.
fn ink(text: &str, px: f32) -> Option<(i32, i32, u32, u32)> {
    register_font();
    let (w, h) = ("sans-serif", f64::from(px))
        .into_font()
        .box_size(text)
        .ok()?;
    let margin = px.ceil() as u32 + 2;
    let mut scratch = RgbImage::new(w + 2 * margin, h + 2 * margin);
    draw_text(&mut scratch, text, margin as i32, margin as i32, px);
    let lit: Vec<(u32, u32)> = scratch
        .enumerate_pixels()
        .filter(|(_, _, p)| p.0 != [0, 0, 0])
        .map(|(x, y, _)| (x, y))
        .collect();
    let (left, right) = (
        lit.iter().map(|p| p.0).min()?,
        lit.iter().map(|p| p.0).max()?,
    );
    let (top, bottom) = (
        lit.iter().map(|p| p.1).min()?,
        lit.iter().map(|p| p.1).max()?,
    );
    let offset = |at: u32| at as i32 - margin as i32;
    Some((
        offset(left),
        offset(top),
        right + 1 - left,
        bottom + 1 - top,
    ))
}

/// The width and height of the pixels `text` lights written `px` pixels high by
/// [`write_text`]; (0, 0) for text that lights none.
pub fn text_size(text: &str, px: f32) -> (u32, u32) {
    ink(text, px).map_or((0, 0), |(_, _, w, h)| (w, h))
}

/// Writes `text` on `image` in white, `px` pixels high, its lit pixels' top left corner at
/// `(x, y)` (so that it takes exactly [`text_size`] from there), with no box under it (for
/// text on a box already drawn). What falls outside the image is cut off.
pub fn write_text(image: &mut RgbImage, text: &str, x: i32, y: i32, px: f32) {
    if let Some((left, top, _, _)) = ink(text, px) {
        draw_text(image, text, x - left, y - top, px);
    }
}

/// Draws `text` white, `px` high, from plotters' anchor `(x, y)`.
fn draw_text(image: &mut RgbImage, text: &str, x: i32, y: i32, px: f32) {
    let (width, height) = image.dimensions();
    let area = BitMapBackend::with_buffer(image, (width, height)).into_drawing_area();
    let style = ("sans-serif", f64::from(px)).into_font().color(&WHITE);
    // Text that cannot be drawn is left out: the picture is still right without it.
    let _ = area.draw(&Text::new(text.to_string(), (x, y), style));
    let _ = area.present();
}

fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // The embedded font is known good; a failure here would show as missing text only.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// The tick labels `chart` is drawn with, x axis and y axis, in order of their values, one per
/// tick: what a reader sees along each axis.
pub fn tick_labels(chart: &Chart) -> Result<(Vec<String>, Vec<String>)> {
    register_font();
    let mut pixels = vec![255u8; (PANEL.0 * PANEL.1 * 3) as usize];
    let root = BitMapBackend::with_buffer(&mut pixels, PANEL).into_drawing_area();
    let labels = draw(chart, &root).map_err(|err| anyhow!("cannot draw chart: {err}"))?;
    Ok(labels)
}

/// The labels drawn along one axis, by the value they stand at (plotters may ask more than
/// once for the same tick).
fn by_value(labels: RefCell<Vec<(f64, String)>>) -> Vec<String> {
    let mut labels = labels.into_inner();
    labels.sort_by(|a, b| a.0.total_cmp(&b.0));
    labels.dedup_by(|a, b| a.0 == b.0);
    labels.into_iter().map(|(_, label)| label).collect()
}

/// The tick-label formatter of an axis whose drawn range spans `span`, keeping each label it
/// makes, with its value, in `labels`.
fn recording_labels(
    axis: Axis,
    span: f64,
    labels: &RefCell<Vec<(f64, String)>>,
) -> impl Fn(&f64) -> String + '_ {
    move |v: &f64| {
        let text = axis_label(axis, *v, span);
        labels.borrow_mut().push((*v, text.clone()));
        text
    }
}

/// Draws `chart` on `area` and gives back its tick labels, as [`tick_labels`] does.
fn draw<DB: DrawingBackend>(
    chart: &Chart,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(Vec<String>, Vec<String>), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    let lines: Vec<(String, Vec<(f64, f64)>)> = chart
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let points = drawn_points(chart, s);
            let name = match hidden_under(chart, i) {
                Some(under) => format!("{} (under {under})", s.name),
                None => s.name.clone(),
            };
            (name, points)
        })
        .collect();
    let all = lines.iter().flat_map(|(_, p)| p.iter().copied());
    let (mut x_min, mut x_max, mut y_min, mut y_max) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in all {
        x_min = x_min.min(x);
        x_max = x_max.max(x);
        y_min = y_min.min(y);
        y_max = y_max.max(y);
    }
    if x_min > x_max {
        (x_min, x_max, y_min, y_max) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |lo: f64, hi: f64| {
        let span = if hi > lo { hi - lo } else { 1.0 };
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let (x_lo, x_hi) = pad(x_min, x_max);
    let (y_lo, y_hi) = pad(y_min, y_max);

    area.fill(&WHITE)?;
    // The legend gets a strip of its own on the right, so it never hides data and the axes
    // need no headroom for it (which, on a log axis, would stretch a fraction axis past 1).
    let (width, _) = area.dim_in_pixel();
    let (plot_area, legend_area) = area.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
    let mut ctx = ChartBuilder::on(&plot_area)
        .caption(&chart.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let (x_labels, y_labels) = (RefCell::new(Vec::new()), RefCell::new(Vec::new()));
    let x_format = recording_labels(chart.x_axis, x_hi - x_lo, &x_labels);
    let y_format = recording_labels(chart.y_axis, y_hi - y_lo, &y_labels);
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()?;
    for (i, (name, points)) in lines.into_iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        ctx.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?;
        ctx.draw_series(
            points
                .into_iter()
                .map(|p| Circle::new(p, 3, color.filled())),
        )?;
        // One legend line per series, from the top of the strip.
        let y = 48 + 20 * i as i32;
        legend_area.draw(&PathElement::new(
            vec![(4, y), (24, y)],
            color.stroke_width(2),
        ))?;
        legend_area.draw(&Circle::new((14, y), 3, color.filled()))?;
        legend_area.draw(&Text::new(
            name,
            (30, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    drop((ctx, x_format, y_format));
    Ok((by_value(x_labels), by_value(y_labels)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `label_size` is the box `label` darkens, and `write_text` lights pixels exactly in the
    /// `text_size` it gives from where it is told, at any size and whatever the letters.
    #[test]
    fn text_is_measured_as_it_is_drawn() {
        let text = "|A - B|: 12.5 %";
        let mut image = RgbImage::from_pixel(300, 60, image::Rgb([255, 255, 255]));
        label(&mut image, text, 10, 7);
        let darkened: Vec<(u32, u32)> = image
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0[0] < 200)
            .map(|(x, y, _)| (x, y))
            .collect();
        let right = darkened.iter().map(|p| p.0).max().unwrap();
        let bottom = darkened.iter().map(|p| p.1).max().unwrap();
        assert_eq!((right + 1 - 10, bottom + 1 - 7), label_size(text));
        assert_eq!(label_size(""), (0, 0));

        for (text, px) in [
            (text, 24.0),
            (text, 10.0),
            ("0", 16.0),
            ("abc", 16.0),
            ("|", 40.0),
        ] {
            let mut black = RgbImage::new(300, 80);
            write_text(&mut black, text, 20, 10, px);
            let lit: Vec<(u32, u32)> = black
                .enumerate_pixels()
                .filter(|(_, _, p)| p.0 != [0, 0, 0])
                .map(|(x, y, _)| (x, y))
                .collect();
            let (xs, ys) = (lit.iter().map(|p| p.0), lit.iter().map(|p| p.1));
            let (w, h) = text_size(text, px);
            let bounds = (xs.clone().min(), xs.max(), ys.clone().min(), ys.max());
            let expected = (Some(20), Some(20 + w - 1), Some(10), Some(10 + h - 1));
            assert_eq!(bounds, expected, "{text:?} at {px} px");
        }
        assert!(
            text_size("abc", 24.0).0 > text_size("abc", 12.0).0,
            "larger is wider"
        );
        assert_eq!(text_size("", 16.0), (0, 0));
    }

    #[test]
    fn log_or_zero_keeps_small_values_and_puts_zero_on_its_floor() {
        let axis = Axis::LogOrZero { zero_at: -6 };
        assert_eq!(axis_position(axis, 1.0e-4), Some(-4.0));
        assert_eq!(axis_position(axis, 1.0), Some(0.0));
        assert_eq!(axis_position(axis, 0.0), Some(-6.0));
        assert_eq!(axis_position(axis, 1.0e-9), Some(-6.0), "below the floor");
        assert_eq!(axis_position(axis, f64::NAN), None);
        assert_eq!(axis_position(Axis::Log, 0.0), None);
        assert_eq!(axis_position(Axis::Log, 100.0), Some(2.0));
        assert_eq!(axis_position(Axis::Linear, -3.5), Some(-3.5));
    }

    #[test]
    fn labels_read_as_numbers_and_the_floor_reads_zero() {
        let axis = Axis::LogOrZero { zero_at: -6 };
        assert_eq!(axis_label(axis, -6.0, 6.0), "0");
        assert_eq!(axis_label(axis, -4.0, 6.0), "1e-4");
        assert_eq!(axis_label(axis, -3.5, 6.0), "3.2e-4");
        assert_eq!(axis_label(Axis::Log, 2.0, 6.0), "1e2");
        assert_eq!(axis_label(Axis::Linear, 0.25, 1.0), "0.25");
        assert_eq!(axis_label(Axis::Linear, 2.0, 1.0), "2");
        assert_eq!(axis_label(Axis::Linear, 20.0, 100.0), "20");
        assert_eq!(axis_label(Axis::Linear, -0.0001, 1.0), "0");
        // A narrow range gets the digits that tell its ticks apart.
        assert_eq!(axis_label(Axis::Linear, 0.06152, 0.0004), "0.06152");
        assert_eq!(axis_label(Axis::Log, 0.01, 0.05), "1.023e0");
    }

    /// Ticks as plotters puts them, 1, 2 or 5 times a power of ten apart and at least a
    /// twentieth of the span, read as distinct labels over spans from 10⁻⁶ to 10⁴, on every
    /// kind of axis (the speed charts' narrow time axes once repeated their labels).
    #[test]
    fn no_two_ticks_of_an_axis_read_alike() {
        for axis in [Axis::Linear, Axis::Log, Axis::LogOrZero { zero_at: -9 }] {
            for k in -60..40 {
                let span = 10f64.powf(k as f64 / 10.0);
                let magnitude = 10f64.powf((span / 20.0).log10().floor());
                let step = [1.0, 2.0, 5.0, 10.0]
                    .map(|m| m * magnitude)
                    .into_iter()
                    .find(|&s| s >= span / 20.0)
                    .unwrap();
                for start in [-3.0, 0.0, 0.0615, 7.3, 123.4] {
                    let first = (start / step).ceil() * step;
                    let labels: Vec<String> = (0..)
                        .map(|i| first + i as f64 * step)
                        .take_while(|&v| v <= start + span)
                        .map(|v| axis_label(axis, v, span))
                        .collect();
                    for pair in labels.windows(2) {
                        assert_ne!(pair[0], pair[1], "{axis:?}, span {span}: {labels:?}");
                    }
                }
            }
        }
    }

    fn chart_of(series: Vec<Series>) -> Chart {
        Chart {
            title: "t".to_string(),
            x_label: "x".to_string(),
            y_label: "y".to_string(),
            x_axis: Axis::Linear,
            y_axis: Axis::Linear,
            series,
        }
    }

    fn line(name: &str, points: &[(f64, f64)]) -> Series {
        Series {
            name: name.to_string(),
            points: points.to_vec(),
        }
    }

    /// A line drawn exactly over an earlier one, or over part of it, is found, whatever the order
    /// of its points; one that only meets another, or reaches past it, is not.
    #[test]
    fn a_series_under_another_is_found() {
        let a = line("a", &[(0.0, 0.0), (1.0, 1.0), (2.0, 4.0)]);
        let b = line("b", &[(2.0, 4.0), (0.0, 0.0), (1.0, 1.0)]);
        assert_eq!(
            hidden_series(&chart_of(vec![a.clone(), b])),
            Some(("b", "a"))
        );
        let part = line("part", &[(1.0, 1.0), (2.0, 4.0)]);
        assert_eq!(
            hidden_series(&chart_of(vec![a.clone(), part])),
            Some(("part", "a"))
        );
        let crossing = line("crossing", &[(0.0, 0.0), (1.0, 2.0)]);
        assert_eq!(hidden_series(&chart_of(vec![a.clone(), crossing])), None);
        // Points apart by rounding only are the same point, near zero and far from it.
        let far = line("far", &[(1.0e6, 1.0), (0.0, 0.0)]);
        let rounded = line("rounded", &[(1.0e6 + 1.0e-4, 1.0), (1.0e-12, 0.0)]);
        assert_eq!(
            hidden_series(&chart_of(vec![far, rounded])),
            Some(("rounded", "far"))
        );
        let wider = line("wider", &[(0.0, 0.0), (1.0, 1.0), (2.0, 4.0), (3.0, 9.0)]);
        assert_eq!(hidden_series(&chart_of(vec![a.clone(), wider])), None);
        // Drawn all the same, its legend saying where it is.
        assert!(draw_chart_rows(&[vec![chart_of(vec![a.clone(), a])]]).is_ok());
    }

    /// Drawn, a chart over a narrow range far from zero (the speed chart's seconds, 0.0615 to
    /// 0.064) and one over a fraction of a decade still label every tick apart.
    #[test]
    fn drawn_ticks_read_apart_on_narrow_axes() {
        let narrow = Chart {
            x_axis: Axis::Linear,
            y_axis: Axis::Log,
            ..chart_of(vec![line("a", &[(0.0615, 1.0e-3), (0.064, 1.2e-3)])])
        };
        let (x, y) = tick_labels(&narrow).unwrap();
        for labels in [&x, &y] {
            assert!(labels.len() >= 3, "{labels:?}");
            for pair in labels.windows(2) {
                assert_ne!(pair[0], pair[1], "{labels:?}");
            }
        }
        assert!(x.iter().any(|l| l.starts_with("0.06")), "{x:?}");
    }

    /// What is drawn is the data: each series' colour is in the picture, where its line runs.
    #[test]
    fn the_lines_are_drawn_in_their_colours() {
        let chart = chart_of(vec![
            line("a", &[(0.0, 0.0), (1.0, 1.0)]),
            line("b", &[(0.0, 1.0), (1.0, 0.0)]),
        ]);
        let image = draw_chart_rows(&[vec![chart]]).unwrap();
        for color in &COLORS[..2] {
            let count = image
                .pixels()
                .filter(|p| p.0 == [color.0, color.1, color.2])
                .count();
            assert!(count > 500, "{color:?}: {count} pixels");
        }
        assert!(
            !image
                .pixels()
                .any(|p| p.0 == [COLORS[2].0, COLORS[2].1, COLORS[2].2])
        );
    }

    /// A label darkens a box at its corner and writes white in it, and touches nothing else;
    /// an empty one touches nothing.
    #[test]
    fn a_label_is_white_on_a_dark_box_at_its_corner() {
        // A background no blend of the label's black and white can make.
        let grey = image::Rgb([200, 40, 120]);
        let mut image = RgbImage::from_pixel(200, 60, grey);
        label(&mut image, "", 10, 10);
        assert!(image.pixels().all(|p| *p == grey));
        label(&mut image, "A: on", 10, 10);
        let inside = |x: u32, y: u32| (10..60).contains(&x) && (10..32).contains(&y);
        let (mut dark, mut white) = (0, 0);
        for (x, y, p) in image.enumerate_pixels() {
            if !((8..80).contains(&x) && (8..40).contains(&y)) {
                assert_eq!(*p, grey, "({x}, {y}) outside the label");
            } else if inside(x, y) {
                dark += usize::from(p.0[0] < 120);
                white += usize::from(p.0[1] > 240);
            }
        }
        assert!(dark > 200 && white > 10, "dark {dark}, white {white}");
        // The box holds the text with a margin all round: two pixels from any white one, the
        // picture is still covered.
        for (x, y, p) in image.enumerate_pixels() {
            if p.0[1] > 240 {
                for (dx, dy) in [(-2, 0), (2, 0), (0, -2), (0, 2)] {
                    let (nx, ny) = ((x as i32 + dx) as u32, (y as i32 + dy) as u32);
                    assert_ne!(
                        *image.get_pixel(nx, ny),
                        grey,
                        "({nx}, {ny}) beside the text"
                    );
                }
            }
        }
    }

    #[test]
    fn a_grid_with_an_empty_panel_is_refused() {
        let a = line("a", &[(0.0, 0.0), (1.0, 1.0)]);
        let rows = [
            vec![chart_of(vec![a.clone()]), chart_of(vec![a.clone()])],
            vec![chart_of(vec![a])],
        ];
        let err = draw_chart_rows(&rows).unwrap_err();
        assert!(err.to_string().contains("empty panels"), "{err}");
    }

    #[test]
    fn chart_rows_are_drawn_one_under_the_other() {
        let chart = |name: &str| Chart {
            title: name.to_string(),
            x_label: "x".to_string(),
            y_label: "y".to_string(),
            x_axis: Axis::Linear,
            y_axis: Axis::LogOrZero { zero_at: -3 },
            series: vec![Series {
                name: "s".to_string(),
                points: vec![(0.0, 0.0), (1.0, 0.5)],
            }],
        };
        let dir = std::env::temp_dir().join(format!("workbook-chart-{}", std::process::id()));
        let path = dir.join("rows.png");
        save_chart_rows(
            &[vec![chart("a"), chart("b")], vec![chart("c"), chart("d")]],
            &path,
        )
        .unwrap();
        let image = image::open(&path).unwrap();
        assert_eq!((image.width(), image.height()), (2 * PANEL.0, 2 * PANEL.1));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
