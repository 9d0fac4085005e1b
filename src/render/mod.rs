//! Rendering without a window: the map layers as a display list, drawn by the app and
//! rasterised to PNG by the command line, and the colour maps they use.

pub mod colormap;
pub mod layers;
pub mod raster;
