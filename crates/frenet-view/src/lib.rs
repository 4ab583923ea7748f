//! The 3D replay of runs in the browser (docs/view.md): [`render_html`] writes one
//! self-contained page — the project's own Canvas-2D JavaScript and stylesheet, and the runs'
//! data as one JSON block — that opens from `file://` with no network.
//!
//! The page draws what it computes: the arm's pose at every frame comes from the page's own
//! forward kinematics over the model's joint placements ([`frenet_robot::Model::body_placement`])
//! and the recorded q, so a wrong placement or a wrong q shows; the recorded guidance point p
//! and the path point r are embedded beside it as the traced and the desired path.

mod data;
mod page;
mod visuals;

pub use data::{FrameRows, ViewOptions, frame_rows, view_data};
pub use page::render_html;

use frenet_robot::Model;

/// One run (or robot log) to replay: named columns as in timeseries.csv (`t`, `q1..qn`,
/// `p_x..`, `r_x..`, `s`, and any signals), the model that moved it and, when known, its path.
pub struct ViewRun<'a> {
    /// The legend label.
    pub label: String,
    /// The controller's model (its joint count must equal the columns' q1..qn).
    pub model: &'a Model,
    /// The URDF text of the model, for its box / cylinder / sphere `<visual>` elements.
    pub urdf: Option<String>,
    /// Column names and values, equal lengths.
    pub names: &'a [String],
    pub cols: &'a [std::sync::Arc<[f64]>],
    /// The desired path: its Serret–Frenet frame (T, N, B) is drawn at s(t) and the whole
    /// curve r(s) beside the recorded r.
    pub path: Option<&'a frenet_path::Path>,
    /// The bands the law claims, by column (summary.json `metrics.bands`: ±2λ/K_d on
    /// `e_q_dot<i>`, λ on `E_norm`), drawn dashed in the plots.
    pub bands: Vec<(String, f64)>,
}

/// Why a page could not be made (bad input: the message names the run and the column).
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    #[error("{run}: {message}")]
    Input { run: String, message: String },
}
