//! Encoding a figure as PNG or SVG in memory, and writing files atomically.

use std::io::Write;
use std::path::{Path, PathBuf};

use image::ImageEncoder as _;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, PlotError, RunData};

/// Output format, chosen by the file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Raster, 8-bit RGB.
    Png,
    /// Vector; text stays text.
    Svg,
}

impl Format {
    /// The format for `path`'s extension (`.png` or `.svg`, any case).
    pub fn of_path(path: &Path) -> Result<Self, PlotError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(PlotError::Format {
                path: path.to_path_buf(),
            }),
        }
    }

    /// File extension without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// Something drawn on a plotters drawing area, whatever the backend.
pub trait Drawing {
    /// Size of the picture \[px\].
    fn size(&self) -> (u32, u32);
    /// Draws onto `root`.
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static;
}

/// A figure of a run, as a [`Drawing`].
struct RunFigure<'a>(Figure, &'a RunData);

impl Drawing for RunFigure<'_> {
    fn size(&self) -> (u32, u32) {
        self.0.size()
    }

    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.0.draw(root, self.1)
    }
}

/// Renders `figure` to the bytes of a PNG or SVG file.
pub fn encode(figure: Figure, run: &RunData, format: Format) -> Result<Vec<u8>, PlotError> {
    render(&RunFigure(figure, run), format)
}

/// Renders `drawing` to the bytes of a PNG (8-bit RGB) or SVG file.
pub fn render(drawing: &impl Drawing, format: Format) -> Result<Vec<u8>, PlotError> {
    super::style::register_fonts()?;
    let (w, h) = drawing.size();
    match format {
        Format::Png => {
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                drawing.draw_on(&root)?;
                root.present()?;
            }
            let mut png = Vec::new();
            image::codecs::png::PngEncoder::new(&mut png)
                .write_image(&rgb, w, h, image::ColorType::Rgb8)
                .map_err(|e| PlotError::Draw(format!("PNG encoding: {e}")))?;
            Ok(png)
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                drawing.draw_on(&root)?;
                root.present()?;
            }
            Ok(svg.into_bytes())
        }
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// failure never leaves a half-written figure behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let write_err = |source| PlotError::Write {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(write_err(e));
    }
    Ok(())
}
