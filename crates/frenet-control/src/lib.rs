//! The paper's cascaded controller.
