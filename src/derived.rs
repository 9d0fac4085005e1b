//! Values a file repeats for people and other tools beside the data they follow from (a
//! path's length beside its cells, a gait's poses beside its schedule, a run's metrics beside
//! its history). A reader rebuilds them with the file's own writer and checks each one it is
//! given, so an edited value is refused by name instead of silently ignored.

use serde_json::Value;

/// Checks `given` (a file's JSON) against `derived` (what its writer writes for the data read
/// from it): every key and item given must be there and agree — numbers to `tolerance`
/// (absolute up to 1, relative beyond), anything else exactly. Keys that `given` leaves out are
/// not checked. The error names the first place that differs (`"schedule"[2].body_end.x_m`)
/// and both values.
pub fn check_agrees(given: &Value, derived: &Value, tolerance: f64) -> Result<(), String> {
    let mut place = String::new();
    compare(given, derived, tolerance, &mut place)
}

fn compare(
    given: &Value,
    derived: &Value,
    tolerance: f64,
    place: &mut String,
) -> Result<(), String> {
    let differs = |place: &str| {
        Err(format!(
            "{} is {} where its data gives {}",
            if place.is_empty() { "the file" } else { place },
            shown(given),
            shown(derived)
        ))
    };
    match (given, derived) {
        (Value::Object(given), Value::Object(derived)) => {
            for (key, value) in given {
                let start = place.len();
                if place.is_empty() {
                    place.push_str(&format!("{key:?}"));
                } else {
                    place.push_str(&format!(".{key}"));
                }
                let Some(expected) = derived.get(key) else {
                    return Err(format!("{place} is not a value this file keeps"));
                };
                compare(value, expected, tolerance, place)?;
                place.truncate(start);
            }
            Ok(())
        }
        (Value::Array(items), Value::Array(expected)) => {
            if items.len() != expected.len() {
                return Err(format!(
                    "{} has {} item{} where its data gives {}",
                    if place.is_empty() { "the file" } else { place },
                    items.len(),
                    if items.len() == 1 { "" } else { "s" },
                    expected.len()
                ));
            }
            for (index, (item, expected)) in items.iter().zip(expected).enumerate() {
                let start = place.len();
                place.push_str(&format!("[{index}]"));
                compare(item, expected, tolerance, place)?;
                place.truncate(start);
            }
            Ok(())
        }
        (Value::Number(a), Value::Number(b)) => match (a.as_f64(), b.as_f64()) {
            (Some(a), Some(b)) if (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1.0) => {
                Ok(())
            }
            _ => differs(place),
        },
        _ if given == derived => Ok(()),
        _ => differs(place),
    }
}

/// A value as JSON text, shortened to a readable length.
fn shown(value: &Value) -> String {
    let text = value.to_string();
    match text.char_indices().nth(40) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn what_is_given_must_agree_and_what_is_left_out_is_not_checked() {
        let derived = json!({"length": 2.0, "cells": [[0, 0], [1, 1]], "name": "a"});
        assert_eq!(
            check_agrees(&json!({"cells": [[0, 0], [1, 1]]}), &derived, 1e-9),
            Ok(())
        );
        assert_eq!(
            check_agrees(&json!({"length": 2.0000000001}), &derived, 1e-9),
            Ok(())
        );
        assert_eq!(
            check_agrees(&json!({"length": 3.0}), &derived, 1e-9),
            Err("\"length\" is 3.0 where its data gives 2.0".to_owned())
        );
        assert_eq!(
            check_agrees(&json!({"cells": [[0, 0], [1, 2]]}), &derived, 1e-9),
            Err("\"cells\"[1][1] is 2 where its data gives 1".to_owned())
        );
        assert_eq!(
            check_agrees(&json!({"cells": [[0, 0]]}), &derived, 1e-9),
            Err("\"cells\" has 1 item where its data gives 2".to_owned())
        );
        assert!(check_agrees(&json!({"name": "b"}), &derived, 1e-9).is_err());
        assert!(check_agrees(&json!({"length": "2"}), &derived, 1e-9).is_err());
        assert!(check_agrees(&json!({"other": 1}), &derived, 1e-9).is_err());
    }
}
