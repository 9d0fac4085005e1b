//! Everything the app draws, one file per panel; each `*_ui` function draws one part and
//! calls into [`crate::app::studio::Studio`] for every action.

pub mod ablation_chart;
pub mod ant_view;
pub mod cell_probe;
pub mod compare_stats;
pub mod compare_view;
pub mod file_dialog;
pub mod legend;
pub mod map_scene;
pub mod map_view;
pub mod menu;
pub mod palette;
pub mod paper_card;
pub mod planner_panel;
pub mod plot;
pub mod pointer;
pub mod robot_panel;
pub mod robot_plots;
pub mod robot_view;
pub mod scene_view;
pub mod slide_parts;
pub mod slides;
pub mod status;
pub mod timeline;
pub mod toolbar;
pub mod widgets;
