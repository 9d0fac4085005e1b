//! Writers for what users take out of DIACO Studio: paths (and, later, gaits, simulation logs
//! and statistics). Every writer goes through [`crate::fsutil::write_atomic`].

pub mod path;
