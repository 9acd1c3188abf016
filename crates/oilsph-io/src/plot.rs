//! Line and scatter plots as PNG images, drawn with `plotters` on its bitmap backend.
//!
//! A [`PlotSpec`] is a title, two axis labels and a list of [`Series`], each drawn as a line
//! or as markers; [`write_png`] draws it on a white 960 × 640 canvas with a legend and writes
//! the PNG atomically. Axis ranges are taken from the data (non-finite points are left out).
//!
//! Text is rendered with the DejaVu Sans font embedded in the binary (`assets/DejaVuSans.ttf`,
//! Bitstream Vera licence with public-domain DejaVu changes, see `assets/LICENSE-DejaVu.txt`),
//! through plotters' `ab_glyph` font backend, so plots come out the same on a machine without
//! any system font.

use crate::atomic::write_atomic;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// The embedded font (DejaVu Sans 2.37).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Font family name the plots ask for.
pub(crate) const FAMILY: &str = "sans-serif";
/// Canvas size (pixels).
pub const SIZE: (u32, u32) = (960, 640);

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A polyline through the points in the order given.
    Line,
    /// A circle at every point.
    Markers,
    /// A polyline with a filled circle at every point (few points, each one a result: a
    /// study's sweep).
    LineMarkers,
}

/// One curve or point set.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Line or markers.
    pub style: Style,
}

impl Series {
    /// A line through `points`.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Line,
        }
    }

    /// A line through `points` with a marker at each.
    pub fn line_markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::LineMarkers,
        }
    }

    /// Markers at `points`.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Markers,
        }
    }
}

/// A plot: title, axis labels and series.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSpec {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis (with its unit).
    pub x_label: String,
    /// Label of the vertical axis (with its unit).
    pub y_label: String,
    /// What to draw, in drawing order; colours follow the order.
    pub series: Vec<Series>,
}

/// A plot that could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// No series has a finite point.
    #[error("{}: plot `{title}` has no finite point to draw", path.display())]
    NoData {
        /// Target file.
        path: PathBuf,
        /// Plot title.
        title: String,
    },
    /// Drawing failed.
    #[error("{}: drawing failed: {message}", path.display())]
    Draw {
        /// Target file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// PNG encoding failed.
    #[error("{}: PNG encoding failed: {message}", path.display())]
    Encode {
        /// Target file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// Writing the file failed.
    #[error("{}: cannot write the PNG file: {error}", path.display())]
    Io {
        /// Target file.
        path: PathBuf,
        /// Cause.
        error: std::io::Error,
    },
}

/// Colours of the series, in order (colour-blind friendly, Okabe–Ito).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is a fixed, valid TrueType file; a failure here is a build defect and
        // would show as a drawing error below.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// The range of the finite values in `it`, padded by 5% (or by a unit step when all are
/// equal).
fn padded_range(it: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in it.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    Some((lo - pad, hi + pad))
}

/// Decimals for tick labels of a padded axis range: enough for ticks about a tenth of the
/// range apart (trailing zeros are trimmed by [`tick`]).
fn decimals((lo, hi): (f64, f64)) -> usize {
    let step = (hi - lo) / 10.0;
    if step.is_nan() || step <= 0.0 || step.is_infinite() {
        return 2;
    }
    (-step.log10()).ceil().clamp(0.0, 8.0) as usize
}

/// A tick label with at most `d` decimals (trailing zeros trimmed) on an axis `span` long;
/// round-off next to zero is zero; very large or very small magnitudes in scientific
/// notation.
fn tick(v: f64, d: usize, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span {
        return "0".into();
    }
    if !(1e-4..1e6).contains(&a) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.d$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// The corner for the legend: the one whose box (40% of the width, 30% of the height of the
/// axis ranges) holds the fewest points, upper corners first on ties. Lines count with 16
/// points along each segment, so that a long straight segment is seen where it passes.
fn legend_corner(spec: &PlotSpec, xr: (f64, f64), yr: (f64, f64)) -> SeriesLabelPosition {
    let (w, h) = (xr.1 - xr.0, yr.1 - yr.0);
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for s in &spec.series {
        match s.style {
            Style::Markers => pts.extend(s.points.iter().copied()),
            Style::Line | Style::LineMarkers => {
                pts.extend(s.points.first().copied());
                for seg in s.points.windows(2) {
                    let (a, b) = (seg[0], seg[1]);
                    pts.extend((1..=16).map(|k| {
                        let f = k as f64 / 16.0;
                        (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
                    }));
                }
            }
        }
    }
    let count = |right: bool, upper: bool| {
        pts.iter()
            .filter(|&&(x, y)| {
                let (fx, fy) = ((x - xr.0) / w, (y - yr.0) / h);
                (if right { fx > 0.6 } else { fx < 0.4 })
                    && (if upper { fy > 0.7 } else { fy < 0.3 })
            })
            .count()
    };
    let corners = [
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperLeft);
    for (pos, right, upper) in corners {
        let n = count(right, upper);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// Draws `spec` and writes it to `path` as a PNG (RGB, 8 bits) atomically.
pub fn write_png(path: &Path, spec: &PlotSpec) -> Result<(), PlotError> {
    let bytes = render_png(path, spec)?;
    write_atomic(path, &bytes).map_err(|error| PlotError::Io {
        path: path.to_path_buf(),
        error,
    })
}

/// Draws `spec` into PNG bytes (`path` only names the plot in errors).
pub fn render_png(path: &Path, spec: &PlotSpec) -> Result<Vec<u8>, PlotError> {
    register_font();
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let all = || {
        spec.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(finite)
    };
    let (Some(xr), Some(yr)) = (
        padded_range(all().map(|p| p.0)),
        padded_range(all().map(|p| p.1)),
    ) else {
        return Err(PlotError::NoData {
            path: path.to_path_buf(),
            title: spec.title.clone(),
        });
    };
    let (w, h) = SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let draw_err = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(&e))?;
        // The title across the top; the y label left-aligned above the plot area, written
        // horizontally so that long labels stay readable.
        let (top, body) = root.split_vertically(72);
        top.draw(&Text::new(
            spec.title.clone(),
            (w as i32 / 2, 10),
            (FAMILY, 26)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| draw_err(&e))?;
        top.draw(&Text::new(
            spec.y_label.clone(),
            (16, 46),
            (FAMILY, 19).into_font().color(&BLACK),
        ))
        .map_err(|e| draw_err(&e))?;
        let (xd, yd) = (decimals(xr), decimals(yr));
        let x_fmt = move |v: &f64| tick(*v, xd, xr.1 - xr.0);
        let y_fmt = move |v: &f64| tick(*v, yd, yr.1 - yr.0);
        let mut chart = ChartBuilder::on(&body)
            .margin(16)
            .margin_top(4)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| draw_err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&spec.x_label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FAMILY, 16))
            .axis_desc_style((FAMILY, 19))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(205, 205, 205))
            .draw()
            .map_err(|e| draw_err(&e))?;
        for (k, s) in spec.series.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(finite).collect();
            match s.style {
                Style::Line => {
                    let style = colour.stroke_width(2);
                    chart
                        .draw_series(LineSeries::new(pts, style))
                        .map_err(|e| draw_err(&e))?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                        });
                }
                Style::LineMarkers => {
                    let style = colour.stroke_width(2);
                    chart
                        .draw_series(LineSeries::new(pts.iter().copied(), style))
                        .map_err(|e| draw_err(&e))?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (24, 0)], colour.stroke_width(2))
                                + Circle::new((12, 0), 4, colour.filled())
                        });
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(move |p| Circle::new(p, 5, colour.filled())),
                        )
                        .map_err(|e| draw_err(&e))?;
                }
                Style::Markers => {
                    // Smaller markers for dense scatters.
                    let size = if pts.len() > 400 { 2 } else { 4 };
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(move |p| Circle::new(p, size, colour.stroke_width(2))),
                        )
                        .map_err(|e| draw_err(&e))?
                        .label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 12, y), 4, colour.stroke_width(2)));
                }
            }
        }
        if spec.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(legend_corner(spec, xr, yr))
                .label_font((FAMILY, 16))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(|e| draw_err(&e))?;
        }
        root.present().map_err(|e| draw_err(&e))?;
    }
    let mut out = Vec::new();
    {
        let enc_err = |e: png::EncodingError| PlotError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(enc_err)?;
        writer.write_image_data(&buf).map_err(enc_err)?;
        writer.finish().map_err(enc_err)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> PlotSpec {
        PlotSpec {
            title: "Test plot".into(),
            x_label: "t (s)".into(),
            y_label: "y (m)".into(),
            series: vec![
                Series::line(
                    "line",
                    (0..20).map(|i| (i as f64, (i as f64).sin())).collect(),
                ),
                Series::markers("markers", vec![(1.0, 0.5), (5.0, -0.5), (f64::NAN, 1.0)]),
            ],
        }
    }

    #[test]
    fn renders_a_png_with_text() {
        let bytes = render_png(Path::new("x.png"), &spec()).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // Decode and check that the title area holds dark (text) pixels.
        let dec = png::Decoder::new(std::io::Cursor::new(&bytes));
        let mut reader = dec.read_info().unwrap();
        let mut img = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut img).unwrap();
        assert_eq!((info.width, info.height), SIZE);
        let dark_in_title = (0..40usize)
            .flat_map(|y| (0..SIZE.0 as usize).map(move |x| (x, y)))
            .filter(|&(x, y)| img[(y * SIZE.0 as usize + x) * 3] < 100)
            .count();
        assert!(
            dark_in_title > 50,
            "no title text drawn ({dark_in_title} dark pixels)"
        );
    }

    #[test]
    fn no_finite_data_is_an_error() {
        let mut s = spec();
        for ser in &mut s.series {
            ser.points = vec![(f64::NAN, 0.0)];
        }
        assert!(matches!(
            render_png(Path::new("x.png"), &s),
            Err(PlotError::NoData { .. })
        ));
    }

    #[test]
    fn constant_data_gets_a_range() {
        let s = PlotSpec {
            title: "flat".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series::line("c", vec![(0.0, 2.0), (1.0, 2.0)])],
        };
        assert!(render_png(Path::new("x.png"), &s).is_ok());
        assert_eq!(padded_range([0.0, 0.0].into_iter()), Some((-1.0, 1.0)));
    }

    #[test]
    fn the_legend_avoids_the_data() {
        let falling = PlotSpec {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![Series::line(
                "c",
                (0..=10).map(|i| (i as f64, 1.0 - 0.1 * i as f64)).collect(),
            )],
        };
        assert!(matches!(
            legend_corner(&falling, (0.0, 10.0), (0.0, 1.0)),
            SeriesLabelPosition::UpperRight
        ));
        let rising = PlotSpec {
            series: vec![Series::line(
                "c",
                (0..=10).map(|i| (i as f64, 0.1 * i as f64)).collect(),
            )],
            ..falling
        };
        assert!(matches!(
            legend_corner(&rising, (0.0, 10.0), (0.0, 1.0)),
            SeriesLabelPosition::UpperLeft
        ));
        // Two-point lines across the top: the legend goes below.
        let bands = PlotSpec {
            series: vec![
                Series::line("top", vec![(0.0, 0.95), (10.0, 0.95)]),
                Series::markers("mid", vec![(5.0, 0.5)]),
            ],
            ..rising
        };
        assert!(matches!(
            legend_corner(&bands, (0.0, 10.0), (0.0, 1.0)),
            SeriesLabelPosition::LowerRight
        ));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick(-0.0001, 2, 1.0), "0");
        assert_eq!(tick(-2.2e-16, 2, 1.0), "0");
        assert_eq!(tick(1.25, 2, 1.0), "1.25");
        assert_eq!(tick(1.5, 2, 1.0), "1.5");
        assert_eq!(tick(2000.0, 0, 5000.0), "2000");
        assert_eq!(tick(2.5e-7, 2, 1e-6), "2.50e-7");
        assert_eq!(decimals((0.0, 1.0)), 1);
        assert_eq!(decimals((0.497, 0.5032)), 4);
        assert_eq!(decimals((0.0, 1000.0)), 0);
    }

    /// Decoded RGB pixels of `spec`.
    fn pixels(spec: &PlotSpec) -> Vec<u8> {
        let bytes = render_png(Path::new("x.png"), spec).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let mut img = vec![0; reader.output_buffer_size()];
        reader.next_frame(&mut img).unwrap();
        img
    }

    #[test]
    fn line_markers_mark_every_point() {
        // Three points on one straight line: the markers add colour beside the line at each
        // of them, so the plot has more of the series' colour than the plain line.
        let pts = vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)];
        let plot = |series| PlotSpec {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![series],
        };
        let blue = |img: &[u8]| {
            img.chunks(3)
                .filter(|c| c[0] < 60 && (100..130).contains(&c[1]) && c[2] > 150)
                .count()
        };
        let line = blue(&pixels(&plot(Series::line("", pts.clone()))));
        let marked = blue(&pixels(&plot(Series::line_markers("", pts))));
        // Three filled circles of radius 5 px add about 3 × 60 pixels off the line.
        assert!(marked > line + 100, "{marked} against {line}");
    }

    #[test]
    fn writes_the_file() {
        let dir = std::env::temp_dir().join(format!("oilsph-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.png");
        write_png(&p, &spec()).unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
