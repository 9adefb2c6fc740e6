//! Rendering: [`Figure`]s of [`Panel`]s of [`Curve`]s drawn with plotters into bytes,
//! PNG ([`render_png`]) and SVG ([`render_svg`]) from one drawing routine. Nothing here
//! touches the file system.
//!
//! Text uses the system's sans-serif font (plotters' `ttf` feature, fontconfig). When no
//! font can be loaded the drawing fails with [`Error::Figure`]; the callers turn that into
//! a warning, never into a failed run.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

/// One curve of a panel.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Abscissae (usually time, s).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Colour index into [`PALETTE`].
    pub color: usize,
    /// Draw as markers (measured data) instead of a line.
    pub markers: bool,
    /// Draw the line dashed (so that it stays visible over a solid line it coincides
    /// with, e.g. the left wing over the right).
    pub dashed: bool,
}

impl Curve {
    /// A line curve.
    pub fn line(label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> Self {
        Self {
            label: label.to_string(),
            x,
            y,
            color,
            markers: false,
            dashed: false,
        }
    }

    /// A dashed line curve, drawn over solid ones.
    pub fn dashed(label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> Self {
        Self {
            dashed: true,
            ..Self::line(label, x, y, color)
        }
    }

    /// A marker curve (measured data).
    pub fn markers(label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> Self {
        Self {
            markers: true,
            ..Self::line(label, x, y, color)
        }
    }
}

/// One subplot.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Abscissa label with unit.
    pub x_label: String,
    /// Ordinate label with unit.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Shaded abscissa intervals (the downstrokes).
    pub shaded: Vec<(f64, f64)>,
}

/// A figure: panels on a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Grid (rows, columns).
    pub grid: (usize, usize),
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Size in pixels of the PNG (the SVG uses the same units).
    pub size: (u32, u32),
}

/// Blue (simulation), red (measured), green, purple, orange, grey.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 90, 200),
    RGBColor(210, 40, 40),
    RGBColor(30, 150, 60),
    RGBColor(140, 60, 170),
    RGBColor(230, 130, 20),
    RGBColor(90, 90, 90),
];

pub(super) fn range(curves: &[Curve], pick: impl Fn(&Curve) -> &Vec<f64>) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in curves {
        for &v in pick(c).iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        let pad = 0.5 * (1e-3 + lo.abs() * 0.1);
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

pub(super) fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Figure {
        path: path.to_path_buf(),
        message: format!("{e:?}").replace('\n', " "),
    }
}

/// The name of each F_I (NED) axis as people read it in a flight: forward, lateral,
/// vertical (positive down).
pub const DIRECTION: [&str; 3] = ["forward", "lateral", "vertical (down +)"];

/// The ordinate label of component `k` of `quantity` in `unit`, naming the quantity:
/// `axis_label(0, "velocity", "m/s")` is `forward velocity (m/s)`. A quantity with a
/// formula after its name (`force m a - m g e3`) is named by its first word.
pub fn axis_label(k: usize, quantity: &str, unit: &str) -> String {
    let name = if quantity.starts_with("force") {
        "force"
    } else {
        quantity
    };
    format!("{} {name} ({unit})", DIRECTION[k.min(2)])
}

/// The abscissa label of time plots.
pub const TIME: &str = "time (s)";

/// A tick label for `v` on an axis spanning `span`: the decimals the tick spacing (about
/// a tenth of the span) needs, no trailing zeros, and never `-0`.
pub fn tick_label(v: f64, span: f64) -> String {
    let step = if span.is_finite() && span > 0.0 {
        span / 10.0
    } else {
        1.0
    };
    // One decimal more than the spacing's order, trailing zeros trimmed: ticks at
    // 0.25-steps keep their second decimal, ticks at 0.2-steps do not grow one.
    let decimals = (1.0 - step.log10().floor()).clamp(0.0, 12.0) as usize;
    let mut text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.truncate(text.trim_end_matches('0').trim_end_matches('.').len());
    }
    // A value that rounds to zero is written `0`, whatever its sign.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        text
    }
}

/// SI units that take a prefix in the ordinate label (`(N m)` -> `(mN m)`).
pub const PREFIXABLE: [&str; 7] = ["N", "N m", "W", "J", "m", "m/s", "m/s^2"];

/// The factor and label that show small quantities in scaled SI units: for a label ending
/// in `(<unit>)` with `unit` in [`PREFIXABLE`] and data of magnitude `max_abs` below 0.1
/// (0.8 m stays 0.8 m), the prefix m, u (micro) or n that brings the largest value to
/// `[1, 1000)`. Other labels
/// (degrees, mixed units) are left as they are with factor 1.
pub fn si_scale(max_abs: f64, label: &str) -> (f64, String) {
    let unchanged = (1.0, label.to_string());
    let Some(open) = label.rfind('(') else {
        return unchanged;
    };
    let Some(unit) = label[open + 1..].strip_suffix(')') else {
        return unchanged;
    };
    let in_range = max_abs.is_finite() && max_abs > 0.0 && max_abs < 0.1;
    if !(PREFIXABLE.contains(&unit) && in_range) {
        return unchanged;
    }
    let (factor, prefix) = if max_abs >= 1e-3 {
        (1e3, "m")
    } else if max_abs >= 1e-6 {
        (1e6, "\u{b5}")
    } else {
        (1e9, "n")
    };
    (factor, format!("{}({prefix}{unit})", &label[..open]))
}

fn render<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = draw_err(path);
    root.fill(&WHITE).map_err(&err)?;
    let root = root
        .titled(&fig.title, ("sans-serif", 22).into_font())
        .map_err(&err)?;
    let areas = root.split_evenly(fig.grid);
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        let (x0, x1) = range(&panel.curves, |c| &c.x);
        let (y0, y1) = range(&panel.curves, |c| &c.y);
        let (scale, y_label) = si_scale(y0.abs().max(y1.abs()), &panel.y_label);
        let (y0, y1) = (y0 * scale, y1 * scale);
        let pad = 0.06 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let (x_span, y_span) = (x1 - x0, y1 - y0);
        let x_fmt = move |v: &f64| tick_label(*v, x_span);
        let y_fmt = move |v: &f64| tick_label(*v, y_span);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16).into_font())
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(y_label.as_str())
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&err)?;
        chart
            .draw_series(panel.shaded.iter().map(|&(a, b)| {
                Rectangle::new(
                    [(a.max(x0), y0), (b.min(x1), y1)],
                    RGBAColor(120, 120, 120, 0.18).filled(),
                )
            }))
            .map_err(&err)?;
        let mut any_label = false;
        for c in &panel.curves {
            let color = PALETTE[c.color % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                c.x.iter()
                    .zip(&c.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y * scale))
                    .collect();
            if c.markers {
                let s = chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
                    .map_err(&err)?;
                if !c.label.is_empty() {
                    s.label(c.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
                }
            } else if c.dashed {
                let s = chart
                    .draw_series(DashedLineSeries::new(pts, 7, 5, color.stroke_width(2)))
                    .map_err(&err)?;
                if !c.label.is_empty() {
                    s.label(c.label.as_str()).legend(move |(x, y)| {
                        // Two dashes, as the line is drawn.
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (8, 0)], color.stroke_width(2))
                            + PathElement::new(vec![(13, 0), (21, 0)], color.stroke_width(2))
                    });
                }
            } else {
                let s = chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .map_err(&err)?;
                if !c.label.is_empty() {
                    s.label(c.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            any_label |= !c.label.is_empty();
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(&err)?;
        }
    }
    root.present().map_err(&err)?;
    Ok(())
}

/// Encodes an RGB buffer of `size` as PNG bytes.
pub(super) fn encode_png(rgb: &[u8], size: (u32, u32), name: &Path) -> Result<Vec<u8>> {
    let err = draw_err(name);
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Fast deflate: at the default level the encoding was about a tenth of the main job's
    // process time (profiled); the files get larger, the pixels stay the same.
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(&err)?;
    writer.write_image_data(rgb).map_err(&err)?;
    writer.finish().map_err(&err)?;
    Ok(bytes)
}

/// Renders `fig` as PNG bytes (`name` names it in errors).
///
/// # Errors
/// [`Error::Figure`] when drawing fails (e.g. no usable font).
pub fn render_png(fig: &Figure, name: &Path) -> Result<Vec<u8>> {
    let mut rgb = vec![0u8; fig.size.0 as usize * fig.size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, fig.size).into_drawing_area();
        render(&root, fig, name)?;
    }
    encode_png(&rgb, fig.size, name)
}

/// Renders `fig` as SVG text (`name` names it in errors).
///
/// # Errors
/// [`Error::Figure`] when drawing fails (e.g. no usable font).
pub fn render_svg(fig: &Figure, name: &Path) -> Result<String> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, fig.size).into_drawing_area();
        render(&root, fig, name)?;
    }
    Ok(text)
}

/// The intervals of `t` where `flag` holds (for shading the downstrokes).
pub fn intervals(t: &[f64], flag: &[bool]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, (&tk, &f)) in t.iter().zip(flag).enumerate() {
        match (f, start) {
            (true, None) => start = Some(tk),
            (false, Some(s)) => {
                out.push((s, t[k - 1].max(s)));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&last)) = (start, t.last()) {
        out.push((s, last));
    }
    out
}

/// A panel helper.
pub fn panel(
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: Vec<Curve>,
    shaded: &[(f64, f64)],
) -> Panel {
    Panel {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        curves,
        shaded: shaded.to_vec(),
    }
}

/// Puts five panels `[phi, theta, psi, thorax, abdomen]` into a 3x2 grid row by row:
/// `[phi, thorax; theta, abdomen; psi, -]`.
pub(super) fn reorder_columns(mut p: Vec<Panel>) -> Vec<Panel> {
    if p.len() != 5 {
        return p;
    }
    let abdomen = p.pop().unwrap_or_default();
    let thorax = p.pop().unwrap_or_default();
    let psi = p.pop().unwrap_or_default();
    let theta = p.pop().unwrap_or_default();
    let phi = p.pop().unwrap_or_default();
    vec![phi, thorax, theta, abdomen, psi]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_negative_zero_and_enough_decimals() {
        assert_eq!(tick_label(-0.0, 1.0), "0");
        assert_eq!(tick_label(-1e-17, 0.5), "0");
        assert_eq!(tick_label(-0.00001, 0.02), "0");
        assert_eq!(tick_label(0.25, 1.0), "0.25");
        assert_eq!(tick_label(-0.002, 0.02), "-0.002");
        assert_eq!(tick_label(120.0, 400.0), "120");
    }

    #[test]
    fn small_si_quantities_get_a_prefix_and_others_do_not() {
        assert_eq!(
            si_scale(1.5e-4, "moment (N m)"),
            (1e6, "moment (\u{b5}N m)".into())
        );
        assert_eq!(si_scale(0.015, "force (N)"), (1e3, "force (mN)".into()));
        assert_eq!(si_scale(3e-8, "power (W)"), (1e9, "power (nW)".into()));
        assert_eq!(si_scale(2.0, "force (N)"), (1.0, "force (N)".into()));
        assert_eq!(si_scale(0.79, "position (m)"), (1.0, "position (m)".into()));
        assert_eq!(si_scale(1e-3, "angle (deg)"), (1.0, "angle (deg)".into()));
        assert_eq!(si_scale(0.0, "force (N)"), (1.0, "force (N)".into()));
    }

    #[test]
    fn intervals_of_flags() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let f = [true, true, false, false, true, true];
        assert_eq!(intervals(&t, &f), vec![(0.0, 1.0), (4.0, 5.0)]);
        assert!(intervals(&t, &[false; 6]).is_empty());
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        let c = Curve::line("", vec![0.0, 1.0], vec![2.0, 2.0], 0);
        let (lo, hi) = range(&[c], |c| &c.y);
        assert!(lo < 2.0 && hi > 2.0);
    }
}
