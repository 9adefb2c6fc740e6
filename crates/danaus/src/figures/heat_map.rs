//! The sweep heat map: a 2-D grid of values over two parameters, rendered to bytes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{draw_err, encode_png, tick_label};
use crate::error::{Error, Result};

/// A 2-D grid of values for [`render_heat_map_png`]: `values[i * ny + j]` at
/// `(x_i, y_j)`, `x` the first sweep parameter (slowest), `y` the second.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// Abscissa (first parameter) label.
    pub x_label: String,
    /// Ordinate (second parameter) label.
    pub y_label: String,
    /// `(min, max)` of the abscissa grid.
    pub x_range: (f64, f64),
    /// `(min, max)` of the ordinate grid.
    pub y_range: (f64, f64),
    /// Grid values along x.
    pub nx: usize,
    /// Grid values along y.
    pub ny: usize,
    /// `nx * ny` values, y fastest.
    pub values: Vec<f64>,
}

fn heat_color(u: f64) -> RGBColor {
    // Blue -> white -> red.
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let lerp = |a: f64, b: f64, w: f64| (a + (b - a) * w).round() as u8;
    if u < 0.5 {
        let w = u / 0.5;
        RGBColor(
            lerp(40.0, 255.0, w),
            lerp(70.0, 255.0, w),
            lerp(200.0, 255.0, w),
        )
    } else {
        let w = (u - 0.5) / 0.5;
        RGBColor(
            lerp(255.0, 210.0, w),
            lerp(255.0, 40.0, w),
            lerp(255.0, 40.0, w),
        )
    }
}

/// A readable axis label from a sweep name: `abdomen_phase_deg` -> `abdomen phase (deg)`,
/// `frequency_hz` -> `frequency (Hz)`, `phi.amplitude_scale` -> `phi amplitude scale
/// (x nominal)`; the sweep's outputs get their units (`forward_speed` -> `forward speed
/// (m/s)`, `power_total` -> `power total (W)`). Names it does not know are returned with
/// `_` and `.` as spaces.
pub fn readable_label(name: &str) -> String {
    let words = |s: &str| s.replace(['_', '.'], " ");
    for (suffix, unit) in [("_deg", "deg"), ("_hz", "Hz"), ("_rad", "rad")] {
        if let Some(q) = name.strip_suffix(suffix) {
            return format!("{} ({unit})", words(q));
        }
    }
    if name.ends_with("_scale") {
        return format!("{} (x nominal)", words(name));
    }
    if name.contains("speed") || name.contains("rate") {
        return format!("{} (m/s)", words(name));
    }
    if name.starts_with("power") {
        return format!("{} (W)", words(name));
    }
    words(name)
}

/// Width in pixels of the colour bar beside the map.
const COLOUR_BAR: u32 = 150;

fn render_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &HeatMap,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = draw_err(path);
    if map.nx < 2 || map.ny < 2 || map.values.len() != map.nx * map.ny {
        return Err(Error::Figure {
            path: path.to_path_buf(),
            message: format!(
                "a heat map needs nx, ny >= 2 and nx * ny values, got {} x {} and {}",
                map.nx,
                map.ny,
                map.values.len()
            ),
        });
    }
    let finite = map.values.iter().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, |a, &b| a.min(b));
    let hi = finite.fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (ax0, ax1) = map.x_range;
    let (ay0, ay1) = map.y_range;
    let dx = (ax1 - ax0) / (map.nx - 1) as f64;
    let dy = (ay1 - ay0) / (map.ny - 1) as f64;
    let (dx, dy) = (
        if dx > 0.0 { dx } else { 1.0 },
        if dy > 0.0 { dy } else { 1.0 },
    );
    // The axes span the parameters' own ranges: the cells at the edges are half cells.
    let (x0, x1) = (ax0, if ax1 > ax0 { ax1 } else { ax0 + 1.0 });
    let (y0, y1) = (ay0, if ay1 > ay0 { ay1 } else { ay0 + 1.0 });
    root.fill(&WHITE).map_err(&err)?;
    let root = root
        .titled(&map.title, ("sans-serif", 20).into_font())
        .map_err(&err)?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w.saturating_sub(COLOUR_BAR));
    let (xs, ys) = (x1 - x0, y1 - y0);
    let x_fmt = move |v: &f64| tick_label(*v, xs);
    let y_fmt = move |v: &f64| tick_label(*v, ys);
    let mut chart = ChartBuilder::on(&main)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(readable_label(&map.x_label))
        .y_desc(readable_label(&map.y_label))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .disable_mesh()
        .draw()
        .map_err(&err)?;
    chart
        .draw_series((0..map.nx).flat_map(|i| {
            (0..map.ny).map(move |j| {
                let v = map.values[i * map.ny + j];
                let cx = ax0 + dx * i as f64;
                let cy = ay0 + dy * j as f64;
                Rectangle::new(
                    [
                        ((cx - dx / 2.0).max(x0), (cy - dy / 2.0).max(y0)),
                        ((cx + dx / 2.0).min(x1), (cy + dy / 2.0).min(y1)),
                    ],
                    heat_color((v - lo) / span).filled(),
                )
            })
        }))
        .map_err(&err)?;
    // The colour bar: the value scale of the map, with its name and unit.
    let (v0, v1) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let vs = v1 - v0;
    let v_fmt = move |v: &f64| tick_label(*v, vs);
    let value_name = readable_label(map.title.strip_prefix("sweep: ").unwrap_or(&map.title));
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(12)
        .margin_bottom(56)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, v0..v1)
        .map_err(&err)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(value_name)
        .y_label_formatter(&v_fmt)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(&err)?;
    let steps = 200;
    scale
        .draw_series((0..steps).map(|k| {
            let a = v0 + vs * k as f64 / steps as f64;
            let b = v0 + vs * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                heat_color(((a + b) / 2.0 - lo) / span).filled(),
            )
        }))
        .map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// Size in pixels of a heat map.
pub const HEAT_MAP_SIZE: (u32, u32) = (900, 760);

/// Renders a heat map as PNG bytes.
///
/// # Errors
/// [`Error::Figure`] when the grid is inconsistent or drawing fails.
pub fn render_heat_map_png(map: &HeatMap, name: &Path) -> Result<Vec<u8>> {
    let size = HEAT_MAP_SIZE;
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        render_heat_map(&root, map, name)?;
    }
    encode_png(&rgb, size, name)
}

/// Renders a heat map as SVG text.
///
/// # Errors
/// [`Error::Figure`] when the grid is inconsistent or drawing fails.
pub fn render_heat_map_svg(map: &HeatMap, name: &Path) -> Result<String> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, HEAT_MAP_SIZE).into_drawing_area();
        render_heat_map(&root, map, name)?;
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_names_become_labels_with_units() {
        assert_eq!(readable_label("abdomen_phase_deg"), "abdomen phase (deg)");
        assert_eq!(readable_label("frequency_hz"), "frequency (Hz)");
        assert_eq!(
            readable_label("phi.amplitude_scale"),
            "phi amplitude scale (x nominal)"
        );
        assert_eq!(readable_label("forward_speed"), "forward speed (m/s)");
        assert_eq!(readable_label("power_total"), "power total (W)");
        assert_eq!(readable_label("x"), "x");
    }

    #[test]
    fn an_inconsistent_grid_is_an_error_naming_the_figure() {
        let map = HeatMap {
            title: "t".into(),
            x_label: "a".into(),
            y_label: "b".into(),
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            nx: 2,
            ny: 2,
            values: vec![1.0; 3],
        };
        let e = render_heat_map_svg(&map, Path::new("sweep_x.svg")).unwrap_err();
        assert!(e.to_string().contains("sweep_x.svg"), "{e}");
    }
}
