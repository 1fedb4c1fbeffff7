//! Plots of traces (PNG and SVG) with the bundled DejaVu Sans font: the paper's Fig. 5 and Fig. 3,
//! and a small multi-panel line-chart [`Figure`] other commands reuse.

mod compare;
mod draw;
mod drive;
pub mod flight;
pub mod lockin;
mod paper_figures;
pub mod ratchet;
pub mod sweep;

pub use self::compare::{compare_overlay_png, engaged_share_per_cycle, OverlayStyle};
pub use self::drive::{control_figure, drive_figure, hover_figure, resonance_figure};
pub use self::paper_figures::{fig3_back_emf, fig5_dynamics};

use plotters::prelude::*;
use std::path::PathBuf;
use std::sync::Once;

use self::draw::draw;
use crate::output::OutputError;

/// Why a plot could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// plotters failed to draw.
    #[error("drawing {what}: {message}")]
    Draw {
        /// Which plot.
        what: String,
        /// plotters' message.
        message: String,
    },
    /// Writing the file failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl crate::InputError for PlotError {
    fn is_input_error(&self) -> bool {
        match self {
            Self::Draw { .. } => false,
            Self::Output(e) => e.is_input_error(),
        }
    }
}

impl PlotError {
    /// A drawing error of plot `what`.
    pub(crate) fn draw(what: &str, e: impl std::fmt::Debug) -> Self {
        Self::Draw {
            what: what.to_string(),
            message: format!("{e:?}"),
        }
    }
}

/// Encodes an RGB plot buffer as PNG.
pub(crate) fn png_of_rgb(width: u32, height: u32, rgb: Vec<u8>) -> Result<Vec<u8>, PlotError> {
    let img = image::RgbImage::from_raw(width, height, rgb)
        .ok_or_else(|| PlotError::draw("a plot", "buffer size mismatch"))?;
    crate::output::png::encode_rgb(&img).map_err(|source| {
        OutputError::Encode {
            what: "a plot".into(),
            source,
        }
        .into()
    })
}

/// Registers the bundled font as plotters' `sans-serif` (once per process).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // The font is embedded at compile time and known good: failure is a build defect.
            plotters::style::register_font("sans-serif", style, crate::font::DEJAVU_SANS)
                .unwrap_or_else(|_| panic!("bundled font assets/fonts/DejaVuSans.ttf is invalid"));
        }
    });
}

/// One line of a panel.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// (x, y) points, x increasing.
    pub points: Vec<(f64, f64)>,
    /// Draw a dot at every point too (a sweep's samples, so a peak between two samples does not
    /// hide).
    pub markers: bool,
}

/// One chart of a figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Fixed x range, else from the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range, else from the data (with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Points drawn as dots (not joined), e.g. sweep results.
    pub scatter: Vec<Series>,
    /// Points drawn as hollow rings (e.g. sweep points that fail a `--where` constraint).
    pub hollow: Vec<Series>,
    /// One point marked with a large ring and a label (e.g. a sweep's `--best` point).
    pub highlight: Option<Highlight>,
}

/// A point marked on a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Highlight {
    /// Where, in the panel's coordinates.
    pub at: (f64, f64),
    /// What it is.
    pub label: String,
}

/// A grid of panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// A smaller line under the title: what produced the data ([`crate::trace::Provenance`]).
    pub caption: String,
    /// Panel rows.
    pub rows: usize,
    /// Panel columns.
    pub cols: usize,
    /// Panels, row-major.
    pub panels: Vec<Panel>,
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
}

/// Colours used across the plots.
pub mod colors {
    use plotters::style::RGBColor;
    /// Blue.
    pub const BLUE: RGBColor = RGBColor(31, 119, 180);
    /// Orange.
    pub const ORANGE: RGBColor = RGBColor(255, 127, 14);
    /// Green.
    pub const GREEN: RGBColor = RGBColor(44, 160, 44);
    /// Red.
    pub const RED: RGBColor = RGBColor(214, 39, 40);
    /// Purple.
    pub const PURPLE: RGBColor = RGBColor(148, 103, 189);
    /// Grey.
    pub const GREY: RGBColor = RGBColor(110, 110, 110);
    /// Ten distinct line colours (Tableau 10).
    pub const PALETTE: [RGBColor; 10] = [
        BLUE,
        ORANGE,
        GREEN,
        RED,
        PURPLE,
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        GREY,
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
}

/// Breaks a caption into lines that fit `width` pixels at 13 px (≈ 7 px a character), at its
/// `; ` separators where it can.
#[must_use]
pub fn wrap_caption(caption: &str, width: u32) -> Vec<String> {
    let max = (width as usize / 7).max(20);
    let mut lines: Vec<String> = Vec::new();
    for part in caption.split("; ").filter(|p| !p.is_empty()) {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 2 + part.chars().count() <= max => {
                l.push_str("; ");
                l.push_str(part);
            }
            _ => lines.push(part.to_string()),
        }
    }
    // A single part longer than a line: cut it at spaces.
    lines
        .into_iter()
        .flat_map(|l| {
            let mut out = vec![String::new()];
            for word in l.split(' ') {
                let cur = out.last_mut().expect("never empty");
                if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > max {
                    out.push(word.to_string());
                } else {
                    if !cur.is_empty() {
                        cur.push(' ');
                    }
                    cur.push_str(word);
                }
            }
            out
        })
        .collect()
}

/// `n` colours that are all different: the ten of [`colors::PALETTE`] first, then hues spread
/// round the colour wheel at two lightnesses, so no two lines of a legend share one.
#[must_use]
pub fn distinct_colors(n: usize) -> Vec<RGBColor> {
    (0..n)
        .map(|i| {
            if n <= colors::PALETTE.len() {
                return colors::PALETTE[i];
            }
            let hue = i as f64 / n as f64;
            let light = if i % 2 == 0 { 0.42 } else { 0.58 };
            hsl(hue, 0.75, light)
        })
        .collect()
}

/// An HSL colour (hue 0–1, saturation, lightness) as RGB.
fn hsl(h: f64, s: f64, l: f64) -> RGBColor {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h * 6.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m).clamp(0.0, 1.0) * 255.0).round() as u8;
    RGBColor(byte(r), byte(g), byte(b))
}

/// Reduces a dense series to at most `2·buckets` points keeping each bucket's min and max, so
/// ripple envelopes survive decimation.
#[must_use]
pub fn envelope(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * buckets || buckets == 0 {
        return points.to_vec();
    }
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (chunk[0], chunk[0]);
        for &p in chunk {
            if p.1 < lo.1 {
                lo = p;
            }
            if p.1 > hi.1 {
                hi = p;
            }
        }
        if lo.0 <= hi.0 {
            out.push(lo);
            out.push(hi);
        } else {
            out.push(hi);
            out.push(lo);
        }
    }
    out
}

impl Figure {
    /// Renders the figure to PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        register_font();
        let mut buf = vec![0u8; (self.width * self.height * 3) as usize];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (self.width, self.height)).into_drawing_area();
            draw(self, root)?;
        }
        png_of_rgb(self.width, self.height, buf)
    }

    /// Renders the figure to its RGB pixels, row by row (what [`Self::to_png`] encodes).
    pub fn to_rgb(&self) -> Result<Vec<u8>, PlotError> {
        register_font();
        let mut buf = vec![0u8; (self.width * self.height * 3) as usize];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (self.width, self.height)).into_drawing_area();
            draw(self, root)?;
        }
        Ok(buf)
    }

    /// Renders the figure to SVG text.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        register_font();
        let mut s = String::new();
        {
            let root =
                SVGBackend::with_string(&mut s, (self.width, self.height)).into_drawing_area();
            draw(self, root)?;
        }
        Ok(s)
    }

    /// Writes `stem.png` and `stem.svg` into a set of files; returns the paths they will have.
    pub fn write_into(
        &self,
        set: &mut crate::output::FileSet,
        stem: &str,
    ) -> Result<Vec<PathBuf>, PlotError> {
        Ok(vec![
            set.write_bytes(&format!("{stem}.png"), &self.to_png()?)?,
            set.write_bytes(&format!("{stem}.svg"), self.to_svg()?.as_bytes())?,
        ])
    }
}
