//! The plumbing of every plot: a [`Figure`] drawn on plotters' bitmap backend (encoded as PNG
//! with `png`) or its SVG backend, chosen by the file's extension, with text laid out by
//! `ab_glyph` from the DejaVu Sans bytes of the `dejavu` crate (no system font library; DejaVu
//! Sans has the paper's symbols ∘ × ⋆ ⊗).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::Pos;
use std::path::Path;
use std::sync::OnceLock;
use tetherplan::error::{Error, Result};

/// The font family every plot uses (registered from the `dejavu` crate).
pub(crate) const FONT: &str = "sans-serif";

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Draws the figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB>;
}

pub(crate) type Drawn<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws `figure` at `size` pixels and writes it to `path` as PNG or SVG.
pub(crate) fn write_figure(figure: &impl Figure, size: (u32, u32), path: &Path) -> Result<()> {
    let failed = |what: String| Error::io(path, std::io::Error::other(what));
    register_font().map_err(|e| failed(e.clone()))?;
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match extension.as_deref() {
        Some("png") => {
            let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                draw_on(figure, &root).map_err(failed)?;
            }
            encode_png(&rgb, size).map_err(failed)?
        }
        Some("svg") => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                draw_on(figure, &root).map_err(failed)?;
            }
            svg.into_bytes()
        }
        _ => {
            return Err(Error::io(
                path,
                std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "a plot file must end in .png or .svg",
                ),
            ))
        }
    };
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

fn draw_on<DB: DrawingBackend>(
    figure: &impl Figure,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    figure.draw(root).map_err(|e| format!("drawing: {e}"))?;
    root.present().map_err(|e| format!("drawing: {e}"))
}

/// Registers DejaVu Sans as [`FONT`] once per process.
fn register_font() -> std::result::Result<(), &'static String> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the bundled DejaVu Sans font could not be read".to_string())
        })
        .as_ref()
        .map(|_| ())
}

fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> std::result::Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| format!("PNG encoding: {e}"))?;
    writer
        .write_image_data(rgb)
        .map_err(|e| format!("PNG encoding: {e}"))?;
    writer.finish().map_err(|e| format!("PNG encoding: {e}"))?;
    Ok(bytes)
}

/// Text of `size` pixels in [`FONT`], anchored at `pos`.
pub(crate) fn styled(size: impl Into<f64>, pos: Pos) -> TextStyle<'static> {
    TextStyle::from((FONT, size.into()).into_font()).pos(pos)
}
