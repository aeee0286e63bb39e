//! Plot data as a plain figure (titled series of points), exported as CSV, PNG and SVG.
//!
//! The explorer draws the same [`Figure`] on screen with egui_plot, so an export always shows the data
//! that was on screen. PNG and SVG are drawn with plotters, with a font from egui's bundled fonts so
//! that no system font is needed.

use super::atomic::{WriteError, write_atomic};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// How a series is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum SeriesKind {
    Line,
    Dashed,
    Points,
    /// A filled band between `points` (lower edge) and these upper y values at the same x.
    Band {
        upper: Vec<f64>,
    },
    /// A vertical line across the plot at each point's x (y is ignored).
    VLine,
    /// A text label at the first point; not data, so not in the legend or the CSV.
    Label {
        text: String,
    },
    /// A heatmap: a cell of size `cell` (x, y) centred on each point, coloured by its value on
    /// [`heat_color`] over `range`; NaN values (missing points) are left blank.
    Heat {
        values: Vec<f64>,
        cell: [f64; 2],
        range: [f64; 2],
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<[f64; 2]>,
    /// sRGB colour.
    pub color: [u8; 3],
    pub kind: SeriesKind,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Draw y growing downwards (depth plots: deeper is lower on the page).
    pub invert_y: bool,
}

impl SeriesKind {
    /// Lines and labels that annotate the data rather than being data.
    pub fn is_annotation(&self) -> bool {
        matches!(self, SeriesKind::VLine | SeriesKind::Label { .. })
    }
}

/// The export formats of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    Png,
    Svg,
    Csv,
}

impl FigureFormat {
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(FigureFormat::Png),
            "svg" => Some(FigureFormat::Svg),
            "csv" => Some(FigureFormat::Csv),
            _ => None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("cannot tell the export format of {0}: use .png, .svg or .csv")]
    UnknownFormat(String),
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    #[error("the figure has no finite data to draw")]
    Empty,
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Pixel size of PNG exports (and the SVG canvas).
pub const EXPORT_SIZE: (u32, u32) = (1200, 800);

impl Figure {
    /// Writes the figure to `path` in the format its extension names, atomically.
    pub fn export(&self, path: &Path) -> Result<FigureFormat, FigureError> {
        let format =
            FigureFormat::from_path(path).ok_or_else(|| FigureError::UnknownFormat(path.display().to_string()))?;
        let bytes = match format {
            FigureFormat::Csv => self.to_csv().into_bytes(),
            FigureFormat::Svg => self.to_svg()?.into_bytes(),
            FigureFormat::Png => self.to_png()?,
        };
        write_atomic(path, |w| w.write_all(&bytes))?;
        Ok(format)
    }

    /// Long-format CSV: one row per point, `series,x,y,y_upper` (y_upper only for bands, y empty for
    /// vertical lines); labels are not data and are left out.
    /// Heatmaps give their cell values in the fourth column, named `value` then.
    pub fn to_csv(&self) -> String {
        let fourth = if self.series.iter().any(|s| matches!(s.kind, SeriesKind::Heat { .. })) {
            "value"
        } else {
            "y_upper"
        };
        let mut out = format!(
            "series,{},{},{fourth}\n",
            csv_field(&self.x_label),
            csv_field(&self.y_label)
        );
        for s in &self.series {
            for (i, [x, y]) in s.points.iter().enumerate() {
                let (y, upper) = match &s.kind {
                    SeriesKind::Label { .. } => continue,
                    SeriesKind::VLine => (String::new(), String::new()),
                    SeriesKind::Band { upper } => {
                        (y.to_string(), upper.get(i).map_or(String::new(), |u| u.to_string()))
                    }
                    SeriesKind::Heat { values, .. } => {
                        (y.to_string(), values.get(i).map_or(String::new(), |v| v.to_string()))
                    }
                    _ => (y.to_string(), String::new()),
                };
                out.push_str(&format!("{},{x},{y},{upper}\n", csv_field(&s.name)));
            }
        }
        out
    }

    /// SVG text of the figure.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, EXPORT_SIZE).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(|e| FigureError::Draw(e.to_string()))?;
        }
        Ok(svg)
    }

    /// PNG bytes of the figure.
    pub fn to_png(&self) -> Result<Vec<u8>, FigureError> {
        let (w, h) = EXPORT_SIZE;
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, EXPORT_SIZE).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(|e| FigureError::Draw(e.to_string()))?;
        }
        encode_png_rgb(&rgb, w, h).map_err(|e| FigureError::Draw(e.to_string()))
    }

    fn bounds(&self) -> Option<([f64; 2], [f64; 2])> {
        let mut xs = [f64::INFINITY, f64::NEG_INFINITY];
        let mut ys = xs;
        let mut take = |x: f64, y: f64| {
            if x.is_finite() && y.is_finite() {
                xs = [xs[0].min(x), xs[1].max(x)];
                ys = [ys[0].min(y), ys[1].max(y)];
            }
        };
        // Lines and labels are placed within the data's bounds; they do not set them.
        for s in self.series.iter().filter(|s| !s.kind.is_annotation()) {
            for &[x, y] in &s.points {
                take(x, y);
            }
            if let SeriesKind::Band { upper } = &s.kind {
                for (&[x, _], &u) in s.points.iter().zip(upper) {
                    take(x, u);
                }
            }
            // Cells reach half a cell beyond their centres.
            if let SeriesKind::Heat { cell, .. } = &s.kind {
                for &[x, y] in &s.points {
                    take(x - 0.5 * cell[0], y - 0.5 * cell[1]);
                    take(x + 0.5 * cell[0], y + 0.5 * cell[1]);
                }
            }
        }
        if !xs[0].is_finite() {
            return None;
        }
        let pad = |r: [f64; 2]| {
            let span = (r[1] - r[0]).abs().max(1e-12 * r[1].abs().max(1.0));
            [r[0] - 0.03 * span, r[1] + 0.03 * span]
        };
        Some((pad(xs), pad(ys)))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        register_font();
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| FigureError::Draw(e.to_string());
        let (xr, yr) = self.bounds().ok_or(FigureError::Empty)?;
        root.fill(&WHITE).map_err(err)?;
        let y_range = if self.invert_y { yr[1]..yr[0] } else { yr[0]..yr[1] };
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 28))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(xr[0]..xr[1], y_range)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(err)?;
        for s in &self.series {
            let color = RGBColor(s.color[0], s.color[1], s.color[2]);
            let points: Vec<(f64, f64)> = s.points.iter().map(|&[x, y]| (x, y)).collect();
            let legend = match &s.kind {
                SeriesKind::Label { text } => {
                    let style = (FONT, 18).into_font().color(&BLACK);
                    chart
                        .draw_series(points.first().map(|&p| Text::new(text.clone(), p, style.clone())))
                        .map_err(err)?;
                    continue;
                }
                SeriesKind::VLine => {
                    let lines = points
                        .iter()
                        .map(|&(x, _)| PathElement::new([(x, yr[0]), (x, yr[1])], color.stroke_width(2)));
                    chart.draw_series(lines).map_err(err)?
                }
                SeriesKind::Line => chart
                    .draw_series(LineSeries::new(points, color.stroke_width(2)))
                    .map_err(err)?,
                SeriesKind::Dashed => chart
                    .draw_series(DashedLineSeries::new(points, 8, 5, color.stroke_width(2)))
                    .map_err(err)?,
                SeriesKind::Points => chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(err)?,
                SeriesKind::Heat { values, cell, range } => {
                    let [hx, hy] = [0.5 * cell[0], 0.5 * cell[1]];
                    let cells = points
                        .iter()
                        .zip(values)
                        .filter(|(_, v)| v.is_finite())
                        .map(|(&(x, y), &v)| {
                            let [r, g, b] = heat_color(v, *range);
                            Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], RGBColor(r, g, b).filled())
                        });
                    chart.draw_series(cells).map_err(err)?
                }
                SeriesKind::Band { upper } => {
                    // The band as a polygon: along the lower edge, back along the upper one.
                    let mut outline = points.clone();
                    outline.extend(points.iter().zip(upper).rev().map(|(&(x, _), &u)| (x, u)));
                    chart
                        .draw_series(std::iter::once(Polygon::new(outline, color.mix(0.35).filled())))
                        .map_err(err)?
                }
            };
            legend
                .label(s.name.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        Ok(())
    }
}

/// Colour of `value` on a perceptually ordered map (dark blue → teal → yellow, after viridis) over
/// `range`; values outside the range take its end colours.
pub fn heat_color(value: f64, range: [f64; 2]) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let span = range[1] - range[0];
    let t = if span > 0.0 {
        ((value - range[0]) / span).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8;
    [mix(0), mix(1), mix(2)]
}

const FONT: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bundled font is known-good; a failure here would only mean text-less plots.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Encodes 8-bit RGB pixels as PNG.
pub fn encode_png_rgb(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, png::EncodingError> {
    encode_png(rgb, width, height, png::ColorType::Rgb)
}

/// Encodes 8-bit RGBA pixels as PNG.
pub fn encode_png_rgba(rgba: &[u8], width: u32, height: u32) -> Result<Vec<u8>, png::EncodingError> {
    encode_png(rgba, width, height, png::ColorType::Rgba)
}

fn encode_png(data: &[u8], width: u32, height: u32, color: png::ColorType) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(color);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(data)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> Figure {
        Figure {
            title: "Test".into(),
            x_label: "beta".into(),
            y_label: "gamma".into(),
            series: vec![
                Series {
                    name: "band".into(),
                    points: vec![[1.0, 0.0], [2.0, 0.6], [3.0, 1.2]],
                    color: [200, 160, 0],
                    kind: SeriesKind::Band {
                        upper: vec![0.0, 1.0, 1.5],
                    },
                },
                Series {
                    name: "point, here".into(),
                    points: vec![[2.0, 0.8]],
                    color: [200, 0, 0],
                    kind: SeriesKind::Points,
                },
            ],
            invert_y: false,
        }
    }

    #[test]
    fn png_decodes_with_the_export_size_and_has_ink() {
        let bytes = figure().to_png().unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), EXPORT_SIZE);
        // The band is drawn at 35 % opacity on white: yellowish pixels with red well above blue.
        let coloured = buf.chunks(3).filter(|p| p[0] as i32 - p[2] as i32 > 50).count();
        assert!(coloured > 1000, "the band was not drawn ({coloured} pixels)");
    }

    #[test]
    fn svg_has_text_and_shapes() {
        let svg = figure().to_svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("<polygon") && svg.contains("gamma"));
    }

    #[test]
    fn csv_lists_every_point_and_quotes_names() {
        let csv = figure().to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "series,beta,gamma,y_upper");
        assert_eq!(lines.len(), 1 + 4);
        assert_eq!(lines[2], "band,2,0.6,1");
        assert_eq!(lines[4], "\"point, here\",2,0.8,");
    }

    #[test]
    fn empty_figure_is_an_error_not_a_panic() {
        let f = Figure {
            series: vec![],
            ..figure()
        };
        assert!(matches!(f.to_png(), Err(FigureError::Empty)));
    }

    #[test]
    fn export_writes_each_format() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["f.png", "f.svg", "f.csv"] {
            let path = dir.path().join(name);
            figure().export(&path).unwrap();
            assert!(std::fs::metadata(&path).unwrap().len() > 20, "{name}");
        }
        assert!(matches!(
            figure().export(&dir.path().join("f.gif")),
            Err(FigureError::UnknownFormat(_))
        ));
    }
}
