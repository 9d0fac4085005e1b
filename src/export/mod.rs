//! Writers for what users take out of DIACO Studio: paths, convergence curves, gaits,
//! simulation logs, the benchmark plot and the walk as an MCAP recording of ROS 2 messages. Every writer goes through [`crate::fsutil::write_atomic`]; the gait and
//! simulation CSVs can be read back (for `diaco render`).

pub mod bench_plot;
pub mod convergence;
pub mod gait;
pub mod path;
pub mod recording;
pub mod ros2;
pub mod sim;
pub mod statistics;
pub(crate) mod table;
