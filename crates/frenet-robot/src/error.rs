//! The error type of the crate. Messages are lowercase and read after "failed to …".

/// Why a robot model could not be built or changed.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The URDF file could not be read.
    #[error("cannot read URDF file '{path}': {error}")]
    Io {
        path: String,
        // In the message, not a `source()`: the chain printers would repeat it.
        error: std::io::Error,
    },
    /// The URDF text is not valid XML or not a valid URDF document.
    #[error("{origin}: invalid URDF: {message}")]
    Parse { origin: String, message: String },
    /// The URDF is well formed but describes something the loader refuses; `element` names the
    /// offending URDF element, e.g. `joint 'joint_3'` or `link 'forearm_link'`.
    #[error("{origin}: {element}: {message}")]
    Invalid {
        origin: String,
        element: String,
        message: String,
    },
    /// No built-in robot has this name.
    #[error("unknown robot '{name}' (known robots: {known})")]
    UnknownRobot { name: String, known: String },
    /// A parameter given to a model setter is out of range.
    #[error("{what}: {message}")]
    Parameter { what: String, message: String },
}

/// The matrix handed to [`crate::linalg::cholesky_in_place`] is not (numerically) positive
/// definite: the pivot of column `column` was `pivot` ≤ 0 or not finite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("matrix is not positive definite (pivot {pivot:e} in column {column})")]
pub struct NotPositiveDefinite {
    pub column: usize,
    pub pivot: f64,
}
