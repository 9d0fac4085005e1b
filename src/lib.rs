//! DIACO Studio: grid maps, the A* / ACO / DIACO path planners, the quadruped gait and its
//! simulation, with a desktop app and a command line on top.
//!
//! Data flows one way: **map → planner → path → gait plan → simulation → walk → rendering/export**.
//! Each module below knows only the stages before it.

#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "cli")]
pub mod cli;
pub mod derived;
pub mod export;
pub mod file_error;
pub mod fsutil;
pub mod fuzz;
pub mod gait;
pub mod json_file;
pub mod map;
pub mod path;
pub mod plan;
#[cfg(feature = "render")]
pub mod render;
pub mod rng;
pub mod robot;
pub mod settings;
pub mod sim;
pub mod walk;
