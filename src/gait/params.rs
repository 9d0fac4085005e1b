//! The gait parameters, their defaults (paper §5.2), ranges, and `--set NAME=VALUE` parsing.

use serde::{Deserialize, Serialize};

use super::GaitError;

/// How a corner of the path is turned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurnMode {
    /// Stop at the corner and turn on the spot (the paper's experiment).
    InPlace,
    /// Turn along an arc that cuts the corner, moving forward while turning, where the
    /// neighbouring segments are long enough and the arc keeps `clearance_m`; elsewhere in
    /// place.
    Blended,
}

/// Every parameter of the gait, with the names `--set` takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitParams {
    /// Swing time `T_sw` of a pair, in seconds.
    pub swing_s: f64,
    /// Support time `T_st` of a pair, in seconds; at least `swing_s` (the difference is spent
    /// with all four feet down).
    pub stance_s: f64,
    /// Stride `S`: how far the body advances per straight cycle, in metres (an upper bound:
    /// segments are split into equal cycles).
    pub stride_m: f64,
    /// Step height `H` of a swinging foot, in metres.
    pub step_height_m: f64,
    /// Largest turn of one steering cycle, `θ_max`, in degrees.
    pub max_turn_deg: f64,
    /// How corners are turned.
    pub turn: TurnMode,
    /// Whether the line-of-sight shortcut (SPEC §5) simplifies the path first.
    pub shortcut: bool,
    /// Clearance the shortcut and blended turns keep from obstacles, in metres: half the
    /// default body's width (0.20 m) plus a 0.10 m margin.
    pub clearance_m: f64,
    /// Sample rate of the timeline, in hertz.
    pub rate_hz: f64,
    /// Whether the trot slows on costly ground: over cells of cost `c` the stride is
    /// `stride_m / c` (ours, for terrain costs; it changes nothing on a map without costs).
    #[serde(default = "slow_on_terrain_default")]
    pub slow_on_terrain: bool,
}

/// Gait files written before terrain costs lack `slow_on_terrain`: it is on by default.
const fn slow_on_terrain_default() -> bool {
    true
}

impl Default for GaitParams {
    /// The paper's steering experiment (§5.2): `T_sw = T_st = 2 s`, `S = 0.25 m`,
    /// `H = 0.08 m`, `θ_max = 22.5°`, turns in place, 100 Hz; slower on costly terrain.
    fn default() -> Self {
        Self {
            swing_s: 2.0,
            stance_s: 2.0,
            stride_m: 0.25,
            step_height_m: 0.08,
            max_turn_deg: 22.5,
            turn: TurnMode::InPlace,
            shortcut: false,
            clearance_m: 0.30,
            rate_hz: 100.0,
            slow_on_terrain: slow_on_terrain_default(),
        }
    }
}

impl GaitParams {
    /// The names `--set` accepts.
    pub const NAMES: [&'static str; 10] = [
        "swing_s",
        "stance_s",
        "stride_m",
        "step_height_m",
        "max_turn_deg",
        "turn",
        "shortcut",
        "clearance_m",
        "rate_hz",
        "slow_on_terrain",
    ];

    /// `θ_max` in radians.
    pub fn max_turn_rad(&self) -> f64 {
        self.max_turn_deg.to_radians()
    }

    /// Duration of one phase (one pair's swing and the four-foot dwell after it):
    /// `(T_sw + T_st) / 2`, so a cycle of two phases lasts `T_sw + T_st`.
    pub fn phase_s(&self) -> f64 {
        (self.swing_s + self.stance_s) / 2.0
    }

    /// Radius of a blended turn: a cycle of `θ_max` then covers an arc of one stride.
    pub fn turn_radius_m(&self) -> f64 {
        self.stride_m / self.max_turn_rad()
    }

    /// Sets one parameter from its text form (`--set NAME=VALUE`). Ranges are checked by
    /// [`GaitParams::validate`] once every value is set, so the order of `--set`s never matters.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), GaitError> {
        let bad = |reason: String| GaitError::Parameter {
            name: name.to_owned(),
            reason,
        };
        let number = || crate::settings::number(value).map_err(bad);
        match name {
            "swing_s" => self.swing_s = number()?,
            "stance_s" => self.stance_s = number()?,
            "stride_m" => self.stride_m = number()?,
            "step_height_m" => self.step_height_m = number()?,
            "max_turn_deg" => self.max_turn_deg = number()?,
            "clearance_m" => self.clearance_m = number()?,
            "rate_hz" => self.rate_hz = number()?,
            "turn" => {
                self.turn = match value.trim() {
                    "in_place" | "in-place" => TurnMode::InPlace,
                    "blended" => TurnMode::Blended,
                    _ => {
                        return Err(bad(format!(
                            "expected in_place or blended, found {value:?}"
                        )));
                    }
                }
            }
            "shortcut" => self.shortcut = crate::settings::switch(value).map_err(bad)?,
            "slow_on_terrain" => {
                self.slow_on_terrain = crate::settings::switch(value).map_err(bad)?;
            }
            _ => {
                return Err(bad(format!(
                    "unknown parameter (known: {})",
                    Self::NAMES.join(", ")
                )));
            }
        }
        Ok(())
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), GaitError> {
        let check = |name: &str, value: f64, ok: bool, range: &str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(GaitError::Parameter {
                    name: name.to_owned(),
                    reason: format!("{value} is outside {range}"),
                })
            }
        };
        let swing_ok = self.swing_s > 0.0 && self.swing_s <= 3600.0;
        check("swing_s", self.swing_s, swing_ok, "(0, 3600] s")?;
        check(
            "stance_s",
            self.stance_s,
            self.stance_s >= self.swing_s && self.stance_s <= 3600.0,
            "[swing_s, 3600] s: a trot needs the support pair down for the whole swing",
        )?;
        check(
            "stride_m",
            self.stride_m,
            self.stride_m >= 0.001,
            "[0.001, ∞) m",
        )?;
        check(
            "step_height_m",
            self.step_height_m,
            self.step_height_m > 0.0,
            "(0, ∞) m",
        )?;
        let turn_ok = self.max_turn_deg >= 0.1 && self.max_turn_deg <= 90.0;
        check("max_turn_deg", self.max_turn_deg, turn_ok, "[0.1, 90]°")?;
        check(
            "clearance_m",
            self.clearance_m,
            self.clearance_m >= 0.0,
            "[0, ∞) m",
        )?;
        let rate_ok = self.rate_hz > 0.0 && self.rate_hz <= 10_000.0;
        check("rate_hz", self.rate_hz, rate_ok, "(0, 10000] Hz")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_parses_checks_and_names_unknown_parameters() {
        let mut params = GaitParams::default();
        params.set("stride_m", "0.2").unwrap();
        params.set("turn", "blended").unwrap();
        params.set("shortcut", "on").unwrap();
        assert_eq!(params.stride_m, 0.2);
        assert_eq!(params.turn, TurnMode::Blended);
        assert!(params.shortcut);
        params.validate().unwrap();
        for (name, value) in [("stride_m", "-1"), ("stride_m", "NaN"), ("swing_s", "3")] {
            let mut bad = params;
            bad.set(name, value).unwrap();
            assert!(bad.validate().is_err(), "{name}={value}");
        }
        // The order of settings does not matter: validation comes after all of them.
        params.set("swing_s", "5").unwrap();
        params.set("stance_s", "5").unwrap();
        params.validate().unwrap();
        assert!(params.set("max_turn_deg", "abc").is_err());
        assert!(params.set("turn", "sideways").is_err());
        let unknown = params.set("bogus", "1").unwrap_err().to_string();
        assert!(unknown.contains("unknown parameter") && unknown.contains("stride_m"));
    }
}
