//! What the map readers share beyond [`crate::fsutil`]: a map's name from its file.

use std::path::Path;

/// A file's name without its extension, as a map name.
pub fn stem_name(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("map")
        .to_owned()
}
