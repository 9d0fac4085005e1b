//! The robot config that goes beside a URDF (`format = "diaco-robot-config"`, TOML): which
//! chains are the four legs, which joint of each is the hip abduction, the hip flexion and
//! the knee, the foot link, which way each knee points and the nominal stance height — what a
//! URDF does not say and the gait needs (CHAMP's config of which links are the legs).

use std::collections::BTreeMap;

use serde::Deserialize;

use super::leg::{KneeDirection, Leg};
use crate::file_error::ParseError;

/// The value of the `format` field of a robot config.
pub const CONFIG_FORMAT: &str = "diaco-robot-config";
/// The only config version this build reads.
pub const CONFIG_VERSION: u32 = 1;

/// A robot config as read.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Must be [`CONFIG_FORMAT`].
    pub format: String,
    /// Must be [`CONFIG_VERSION`].
    pub version: u32,
    /// The robot's name for people ("Unitree Go1"): the Robot tab's picker shows it.
    pub title: String,
    /// Height of the body frame (the URDF's root link) above flat ground in the nominal
    /// stance, metres.
    pub nominal_height_m: f64,
    /// The foot's radius when the foot link has no sphere collision (the foot centre is then
    /// the link's origin), metres.
    #[serde(default)]
    pub foot_radius_m: Option<f64>,
    /// The four legs by their names `LF`, `RF`, `LH`, `RH`.
    pub legs: BTreeMap<String, LegConfig>,
}

/// The URDF names of one leg's joints and foot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegConfig {
    /// The hip abduction joint (about the body's x axis).
    pub abduction: String,
    /// The hip flexion joint (about the body's y axis).
    pub flexion: String,
    /// The knee joint (about the body's y axis).
    pub knee: String,
    /// The foot link: the centre of its sphere collision (else its origin) is the foot.
    pub foot: String,
    /// Which side of the line from the flexion joint to the foot the knee lies on.
    pub knee_points: KneeDirection,
}

impl RobotConfig {
    /// Parses a config and checks its tag, its version and that it names exactly the four
    /// legs.
    pub fn from_toml(text: &str) -> Result<Self, ParseError> {
        let config: RobotConfig = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|span| text[..span.start.min(text.len())].lines().count().max(1));
            let reason = e.message().to_owned();
            match line {
                Some(line) => ParseError::at(line, reason),
                None => ParseError::whole(reason),
            }
        })?;
        if config.format != CONFIG_FORMAT {
            return Err(ParseError::whole(format!(
                "format is {:?}, expected {CONFIG_FORMAT:?}",
                config.format
            )));
        }
        if config.version != CONFIG_VERSION {
            return Err(ParseError::whole(format!(
                "unsupported version {} (this build reads version {CONFIG_VERSION})",
                config.version
            )));
        }
        for name in config.legs.keys() {
            if !Leg::ALL.iter().any(|leg| leg.name() == name) {
                return Err(ParseError::whole(format!(
                    "legs.{name}: a leg is LF, RF, LH or RH"
                )));
            }
        }
        for leg in Leg::ALL {
            if !config.legs.contains_key(leg.name()) {
                return Err(ParseError::whole(format!("legs.{leg} is missing")));
            }
        }
        Ok(config)
    }

    /// The config of one leg (every leg is present once parsed).
    pub fn leg(&self, leg: Leg) -> Option<&LegConfig> {
        self.legs.get(leg.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GO1: &str = include_str!("../../assets/robots/go1.toml");

    #[test]
    fn the_shipped_config_reads() {
        let config = RobotConfig::from_toml(GO1).unwrap();
        assert_eq!(config.title, "Unitree Go1");
        assert_eq!(config.leg(Leg::LF).unwrap().abduction, "FL_hip_joint");
    }

    #[test]
    fn bad_configs_are_refused_with_a_reason() {
        let cases = [
            (
                GO1.replace("version = 1", "version = 2"),
                "unsupported version",
            ),
            (GO1.replace("[legs.RH]", "[legs.XX]"), "legs.XX"),
            (GO1.replace("title", "titel"), "unknown field"),
            (
                GO1.replace("diaco-robot-config", "diaco-robot"),
                "expected \"diaco-robot-config\"",
            ),
            ("nominal_height_m = [".to_owned(), "1: "),
        ];
        for (text, expected) in cases {
            let error = RobotConfig::from_toml(&text).unwrap_err().to_string();
            assert!(error.contains(expected), "{expected}: {error}");
        }
    }
}
