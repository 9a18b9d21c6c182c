//! One file per subcommand, each a `run(args)`.

pub mod cell;
pub mod grasps;
