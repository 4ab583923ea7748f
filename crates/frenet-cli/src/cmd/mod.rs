//! One module per subcommand.
pub mod bench;
pub mod compare;
pub mod live;
pub mod model;
pub mod path;
pub mod run;
pub mod sweep;
pub mod view;
