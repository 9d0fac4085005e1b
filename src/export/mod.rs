//! Writers for what users take out of DIACO Studio: paths, gaits (and, later, simulation logs
//! and statistics). Every writer goes through [`crate::fsutil::write_atomic`].

pub mod gait;
pub mod path;
pub mod sim;
