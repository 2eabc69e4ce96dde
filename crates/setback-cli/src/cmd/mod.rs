//! One module per subcommand; each has `run(args) -> Outcome`.

pub mod check;
pub mod demo;
pub mod examples;
pub mod render;
pub mod round;
pub mod sheet;
pub mod vertex;
