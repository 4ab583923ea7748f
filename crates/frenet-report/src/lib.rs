//! Figures for runs and comparisons: stacked time-series panels (the analogues of the paper's
//! Figs. 7–11) and the path in 3D (Fig. 6); for sweeps, scatters, heatmaps and histograms.
//! Each is written as SVG, PNG or both ([`FigureFormats`]).
//!
//! The crate knows nothing about robots or scenarios: callers hand it named series.

pub mod envelope;
pub mod figure;
pub mod figure_files;
pub mod font;
pub mod path3d;
mod pixel_map;
pub mod svg_writer;
pub mod sweep_plots;
pub mod text_cache;
pub mod ticks;

pub use figure::{Band, Figure, LineStyle, Marker, Panel, PixelArea, Series, overlay_style};
pub use figure_files::FigureFormats;
pub use path3d::{Path3d, Path3dSeries};
pub use sweep_plots::{Heatmap, Histogram, Scatter, ScatterGroup};

/// A figure could not be written.
#[derive(Debug, thiserror::Error)]
#[error("failed to write plot {file}: {message}")]
pub struct PlotError {
    pub file: String,
    pub message: String,
}
