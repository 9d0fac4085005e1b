//! File-system helpers shared by every writer: atomic writes and bounded reads.

use crate::file_error::FileError;
use std::fs;
use std::io::{self, Read as _, Write as _};
use std::path::Path;

/// The largest input file any reader accepts, so a hostile or mistaken file can never make us
/// allocate without bound. A 4096 × 4096 map in our JSON format is about 17 MB.
pub const MAX_INPUT_BYTES: u64 = 128 * 1024 * 1024;

/// Writes `bytes` to `path` atomically: into a temporary file in the same directory, flushed to
/// disk, then renamed over the target. A crash leaves either the old file or the new one,
/// never a half-written file. Through a symbolic link, the file it points to is replaced and
/// the link kept; a device, pipe or socket (`--out /dev/null`, `--out /dev/stdout`) is written
/// as it is, since renaming over it would put a regular file in its place.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Ok(meta) = fs::metadata(path)
        && !meta.is_file()
        && !meta.is_dir()
    {
        return fs::OpenOptions::new()
            .write(true)
            .open(path)?
            .write_all(bytes);
    }
    let is_link = fs::symlink_metadata(path).is_ok_and(|meta| meta.file_type().is_symlink());
    match fs::canonicalize(path) {
        Ok(target) if is_link => replace_file(&target, bytes),
        _ => replace_file(path, bytes),
    }
}

/// Writes a temporary file beside `path` and renames it over `path`.
fn replace_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp_path = dir.join(tmp_name);
    let result = (|| {
        let mut file = fs::File::create(&tmp_path)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp_path, path)
    })();
    if result.is_err() {
        // Best effort: the temporary file is ours and useless after a failure.
        let _ = fs::remove_file(&tmp_path);
    }
    result
}

/// Reads a whole file, refusing files larger than [`MAX_INPUT_BYTES`] before reading them.
pub fn read_bounded(path: &Path) -> io::Result<Vec<u8>> {
    let file = fs::File::open(path)?;
    let len = file.metadata()?.len();
    if len > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("file is {len} bytes, more than the {MAX_INPUT_BYTES}-byte limit"),
        ));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("file is larger than the {MAX_INPUT_BYTES}-byte limit"),
        ));
    }
    Ok(bytes)
}

/// The text of a file, read with the size bound of [`read_bounded`]; binary garbage is
/// refused with a clear reason.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    let bytes = read_bounded(path).map_err(|e| FileError::io(path, &e))?;
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        FileError::whole(
            path,
            format!("not a text file (invalid UTF-8 at byte {offset})"),
        )
    })
}

/// Writes `text` to `path` atomically, or says why it could not be made (a serialiser's
/// error), naming the file either way.
pub fn write_text_file<E: std::fmt::Display>(
    path: &Path,
    text: Result<String, E>,
) -> Result<(), FileError> {
    let text = text.map_err(|e| FileError::whole(path, e.to_string()))?;
    write_atomic(path, text.as_bytes()).map_err(|e| FileError::io(path, &e))
}

/// Reads `path` as text (see [`read_text`]) and parses it, naming the file and the line of a
/// parse error.
pub fn read_parsed<T>(
    path: &Path,
    parse: impl FnOnce(&str) -> Result<T, crate::file_error::ParseError>,
) -> Result<T, FileError> {
    parse(&read_text(path)?).map_err(|e| FileError::parse(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn atomic_write_keeps_links_and_writes_pipes_as_they_are() -> io::Result<()> {
        use std::os::unix::fs::FileTypeExt as _;
        let dir = tempfile::tempdir()?;
        let target = dir.path().join("target.txt");
        let link = dir.path().join("link.txt");
        fs::write(&target, b"old")?;
        std::os::unix::fs::symlink(&target, &link)?;
        write_atomic(&link, b"new")?;
        assert!(fs::symlink_metadata(&link)?.file_type().is_symlink());
        assert_eq!(fs::read(&target)?, b"new");

        let fifo = dir.path().join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status()?;
        assert!(made.success());
        let reader = std::thread::spawn({
            let fifo = fifo.clone();
            move || fs::read(fifo)
        });
        write_atomic(&fifo, b"through the pipe")?;
        assert_eq!(reader.join().expect("reader thread")?, b"through the pipe");
        assert!(fs::symlink_metadata(&fifo)?.file_type().is_fifo());
        Ok(())
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() -> io::Result<()> {
        let dir = tempfile::tempdir()?;
        let path = dir.path().join("out.txt");
        write_atomic(&path, b"first")?;
        write_atomic(&path, b"second")?;
        assert_eq!(fs::read(&path)?, b"second");
        let entries: Vec<_> = fs::read_dir(dir.path())?.collect();
        assert_eq!(entries.len(), 1);
        Ok(())
    }

    #[test]
    fn atomic_write_into_missing_directory_fails_cleanly() {
        let dir = tempfile::tempdir().ok();
        let Some(dir) = dir else { return };
        let path = dir.path().join("missing").join("out.txt");
        assert!(write_atomic(&path, b"x").is_err());
    }
}
