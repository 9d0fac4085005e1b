//! Every parameter of the ant colony planners in one place: the defaults (SPEC §2–§3, tuned as
//! docs/planners.md says), validation with messages that name the problem, the switches that turn
//! DIACO into classic ACO one piece at a time, the named algorithms (presets and ablations) and
//! `NAME=VALUE` editing for the command line and the GUI.

mod error;
mod naming;
mod parameters;
mod switches;

pub use error::ParamError;
pub use naming::{configuration_name, switches_name};
pub use parameters::{
    CLASSIC_REAL_PARAMETERS, HeuristicKind, MAX_ANT_WALKS, MAX_ANTS, MAX_ITERATIONS,
    OUR_REAL_PARAMETERS, Parameters, REAL_PARAMETERS, RealParameter,
};
pub use switches::{ALGORITHM_NAMES, Switch, Switches, algorithm_switches, plus_switches};
