//! One module per subcommand.
pub mod model;
pub mod path;
pub mod run;
