//! Our tagged JSON files (map, run, lesson, path, gait, robot): the `format` and `version`
//! header checked before the rest is read, serde_json's errors as a [`ParseError`] on their
//! line, and the indented text every one of them is written as.

use serde::Deserialize;

use crate::file_error::ParseError;

/// Only the fields that decide how to read the rest, so a newer version is refused by its
/// number rather than by the first field it added.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<serde_json::Value>,
}

/// A serde_json error as a parse error on its line, without serde's " at line L column C" tail.
pub fn json_error(error: &serde_json::Error) -> ParseError {
    let reason = error.to_string();
    // serde_json appends " at line L column C"; we report the line ourselves.
    let reason = match reason.rfind(" at line ") {
        Some(at) => reason[..at].to_owned(),
        None => reason,
    };
    if error.line() == 0 {
        ParseError::whole(reason)
    } else {
        ParseError::at(error.line(), reason)
    }
}

/// One of our JSON files as text: indented, ending in a newline.
pub fn pretty_text(value: &impl serde::Serialize) -> Result<String, serde_json::Error> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    Ok(text)
}

/// Reads one of our tagged JSON files (run, lesson, path, gait): its `format` and `version`
/// checked with [`check_header`], then its fields, every error with its line.
pub fn parse_tagged<T: serde::de::DeserializeOwned>(
    text: &str,
    tag: &str,
    version: u32,
) -> Result<T, ParseError> {
    check_header(text, tag, version)?;
    serde_json::from_str(text).map_err(|e| json_error(&e))
}

/// Checks the `format` and `version` fields of a map or run file, so other tools' JSON and
/// newer versions get a clear message.
pub fn check_header(text: &str, tag: &str, version: u32) -> Result<(), ParseError> {
    check_header_versions(text, tag, &[version]).map(|_| ())
}

/// Checks the `format` field and that `version` is one of `versions`; returns the version.
pub fn check_header_versions(text: &str, tag: &str, versions: &[u32]) -> Result<u32, ParseError> {
    let header: Header = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    match header.format.as_deref() {
        Some(found) if found == tag => {}
        Some(other) => {
            return Err(ParseError::whole(format!(
                "\"format\" is \"{other}\", expected \"{tag}\""
            )));
        }
        None => {
            return Err(ParseError::whole(format!(
                "missing \"format\": \"{tag}\" field"
            )));
        }
    }
    let found = match &header.version {
        Some(serde_json::Value::Number(n)) => versions
            .iter()
            .copied()
            .find(|&v| n.as_u64() == Some(u64::from(v))),
        _ => None,
    };
    match (header.version, found) {
        (_, Some(version)) => Ok(version),
        (Some(other), None) => {
            let list: Vec<String> = versions.iter().map(u32::to_string).collect();
            let (noun, list) = match list.split_last() {
                Some((last, rest)) if !rest.is_empty() => {
                    ("versions", format!("{} and {last}", rest.join(", ")))
                }
                _ => ("version", list.join("")),
            };
            Err(ParseError::whole(format!(
                "unsupported version {other} (this build reads {noun} {list})"
            )))
        }
        (None, None) => Err(ParseError::whole("missing \"version\" field")),
    }
}
