//! Rendering: the map layers as a display list (drawn by the app with egui, rasterised on the
//! CPU or on wgpu to PNG), the 3D scene of the map, the path and the robot on wgpu — offscreen
//! for the command line and the tests, inside egui for the app — and the colour maps they use.
//!
//! Data: [`layers`] (what the 2D map shows) → [`map_shapes`] (pixel shapes) → [`raster`] (CPU)
//! or [`map_gpu`] (wgpu); [`scene3d`] (what the 3D view shows) → [`mesh`] (triangles) →
//! [`scene_renderer`] (wgpu) → [`offscreen`] (PNG) or [`egui_view`] (the app). Shaders live in
//! `shaders/`.

pub mod animation;
pub mod camera;
pub mod colormap;
#[cfg(feature = "gui")]
pub mod egui_view;
pub mod gpu;
pub mod layers;
pub mod map_gpu;
pub mod map_shapes;
pub mod mesh;
pub mod offscreen;
pub mod raster;
pub mod scene3d;
pub mod scene_renderer;
