//! Every parameter of the ant colony planners in one place: the defaults (SPEC §2–§3, tuned as
//! docs/planners.md says), their descriptor table (ranges, help texts, drag steps) and the
//! validation that reads it, the switches that turn DIACO into classic ACO one piece at a time,
//! the named algorithms (presets and ablations) and `NAME=VALUE` editing for the command line
//! and the GUI.

mod error;
mod naming;
mod parameters;
mod switches;
mod table;

pub use error::ParamError;
pub use naming::{configuration_name, switches_name};
pub use parameters::{HeuristicKind, MAX_ANT_WALKS, MAX_ANTS, MAX_ITERATIONS, Parameters};
pub use switches::{
    ALGORITHM_NAMES, Origin, Switch, Switches, algorithm_switches, diaco_plus_help, names_in_words,
    plus_switches, switch_list_help,
};
pub use table::{
    ACO_HEURISTIC, ALLOW_CORNER_CUTTING, ANTS, CLASSIC_PARAMETERS, COLONY_CONSTANTS, ITERATIONS,
    MOVES, PLANNER_PARAMETERS,
};
