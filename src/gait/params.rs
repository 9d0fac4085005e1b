//! The gait parameters, their defaults (paper §5.2), their descriptor table (ranges, units,
//! help texts) and the validation and `--set NAME=VALUE` parsing that read it.

use serde::{Deserialize, Serialize};

use super::GaitError;
use crate::settings::{self, Bounds, End, Param, choice_param, real_param, switch_param};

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
    /// Clearance the body centre keeps from obstacles, in metres: the gait check asks it of the
    /// whole body track, the shortcut and blended turns keep it, and footprint planning adds it
    /// to the robot's inscribed radius. Default: half the default body's width (0.20 m) plus a
    /// 0.10 m margin.
    pub clearance_m: f64,
    /// Sample rate of the timeline, in hertz.
    pub rate_hz: f64,
    /// Whether the trot slows on costly ground: over cells of cost `c` the stride is
    /// `stride_m / c` (ours, for terrain costs; it changes nothing on a map without costs).
    #[serde(default = "slow_on_terrain_default")]
    pub slow_on_terrain: bool,
    /// How far from obstacles a path planned for the robot's footprint still pays extra,
    /// metres (nav2's `inflation_radius`); cells nearer than the inscribed radius plus
    /// `clearance_m` are walls.
    #[serde(default = "inflation_radius_default")]
    pub inflation_radius_m: f64,
    /// How fast that extra cost decays with the distance beyond the wall band, per metre
    /// (nav2's `cost_scaling_factor`).
    #[serde(default = "cost_scaling_default")]
    pub cost_scaling: f64,
}

/// Gait files written before footprint planning lack `inflation_radius_m`: 1 m.
const fn inflation_radius_default() -> f64 {
    1.0
}

/// Gait files written before footprint planning lack `cost_scaling`: 3 per metre.
const fn cost_scaling_default() -> f64 {
    3.0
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
            inflation_radius_m: inflation_radius_default(),
            cost_scaling: cost_scaling_default(),
        }
    }
}

/// Every gait parameter, in the order the Robot panel shows them: the one place their names,
/// ranges, units, help texts and drag steps are written down. The stance time must also be at
/// least the swing time, which [`GaitParams::validate`] checks after the ranges.
pub const GAIT_PARAMETERS: [Param<GaitParams>; 12] = [
    real_param!(
        swing_s,
        label: "T_sw swing (s)",
        unit: "s",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(MAX_PHASE_S),
        },
        step: 0.05,
        help: "how long a diagonal pair swings, s. Paper 5.2: 2 s, 5.3: 5 s.",
    ),
    real_param!(
        stance_s,
        label: "T_st support (s)",
        unit: "s",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(MAX_PHASE_S),
        },
        step: 0.05,
        help: "support time of a pair, s; at least T_sw (the rest of each phase all four feet stand).",
    ),
    real_param!(
        stride_m,
        label: "S stride (m)",
        unit: "m",
        bounds: Bounds::at_least(0.001),
        step: 0.005,
        help: "body advance per straight cycle, m (an upper bound: a segment is split into equal cycles). Too long a stride takes a foot out of reach.",
    ),
    real_param!(
        step_height_m,
        label: "H step height (m)",
        unit: "m",
        bounds: Bounds::above(0.0),
        step: 0.002,
        help: "apex of a swinging foot above the ground, m (the trot: 0.08 m).",
    ),
    real_param!(
        max_turn_deg,
        label: "theta_max (deg)",
        unit: "°",
        bounds: Bounds::closed(0.1, 90.0),
        step: 0.1,
        help: "largest turn of one steering cycle; a corner of d_psi takes ceil(|d_psi| / theta_max) cycles of d_psi / n each (paper 5.2: 22.5 deg).",
    ),
    choice_param!(
        turn,
        label: "Turns",
        help: "how a corner of the path is turned: in place (the paper), or blended along arcs of radius S / theta_max where both segments have room and the arc keeps the clearance.",
        choices: [TurnMode::InPlace => "in_place", TurnMode::Blended => "blended"],
    ),
    switch_param!(
        shortcut,
        label: "Shortcut the path (ours)",
        help: "drop waypoints of the grid path while the straight segment keeps clearance_m from every obstacle (SPEC 5)",
    ),
    real_param!(
        clearance_m,
        label: "clearance (m)",
        unit: "m",
        bounds: Bounds::at_least(0.0),
        step: 0.01,
        help: "kept by the body centre from every obstacle, m: the gait check asks it of the whole body track, the shortcut and blended arcs keep it, and footprint planning adds it to the robot's inscribed radius (default: half the body width + 0.10 m).",
    ),
    real_param!(
        rate_hz,
        label: "rate (Hz)",
        unit: "Hz",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(10_000.0),
        },
        step: 1.0,
        help: "samples per second of the gait timeline (the gait CSV and the playback of the plan).",
    ),
    switch_param!(
        slow_on_terrain,
        label: "Slow on costly terrain (ours)",
        help: "on a map with terrain costs, walk over cells of cost c with the stride S / c (mud, cost 5, takes five times the steps of floor); nothing changes on a map without costs",
    ),
    real_param!(
        inflation_radius_m,
        label: "inflation radius (m)",
        unit: "m",
        bounds: Bounds::closed(0.0, 100.0),
        step: 0.05,
        help: "footprint planning (nav2's inflation_radius): cells nearer an obstacle than the robot's inscribed radius + clearance are walls; from there out to this distance a cell costs up to 8 more, round(8 exp(-cost_scaling (d - r_ins - clearance))), so paths keep to the middle of aisles.",
    ),
    real_param!(
        cost_scaling,
        label: "cost scaling (1/m)",
        unit: "1/m",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(100.0),
        },
        step: 0.1,
        help: "footprint planning (nav2's cost_scaling_factor): how fast the extra cost near obstacles decays, per metre; larger keeps paths nearer the walls.",
    ),
];

/// The longest swing or support time we accept, seconds.
const MAX_PHASE_S: f64 = 3600.0;

/// The leg length the defaults were chosen for: our own robot's thigh and shank, 0.30 + 0.30 m.
pub const REFERENCE_LEG_M: f64 = 0.60;

impl GaitParams {
    /// These parameters for `robot`: for a robot read from a URDF the stride and the step
    /// height are scaled by its leg length (thigh plus shank in the sagittal plane) over
    /// [`REFERENCE_LEG_M`], so a Go1 (0.426 m) steps 0.71 times as far and as high as our own
    /// robot in the same time and turns the same angles; our own robot's are returned as they
    /// are (docs/gait.md#robots-from-a-urdf).
    pub fn scaled_for(self, robot: &crate::robot::Robot) -> Self {
        if robot.imported.is_none() {
            return self;
        }
        let scale = (robot.thigh.length_m + robot.shank.length_m) / REFERENCE_LEG_M;
        Self {
            stride_m: self.stride_m * scale,
            step_height_m: self.step_height_m * scale,
            ..self
        }
    }

    /// The names `--set` accepts, those of [`GAIT_PARAMETERS`].
    pub const NAMES: [&'static str; GAIT_PARAMETERS.len()] = settings::names_of(&GAIT_PARAMETERS);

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
        let param = settings::find(&GAIT_PARAMETERS, name).ok_or_else(|| {
            bad(format!(
                "unknown parameter (known: {})",
                settings::names(&GAIT_PARAMETERS)
            ))
        })?;
        param.set_text(self, value).map_err(bad)
    }

    /// Checks every parameter against its range in [`GAIT_PARAMETERS`], then that the stance
    /// lasts at least the swing.
    pub fn validate(&self) -> Result<(), GaitError> {
        if let Some(param) = settings::first_refused(&GAIT_PARAMETERS, self) {
            return Err(GaitError::Parameter {
                name: param.name.to_owned(),
                reason: format!("{} is outside {}", param.value_text(self), param.allowed()),
            });
        }
        if self.stance_s < self.swing_s {
            return Err(GaitError::Parameter {
                name: "stance_s".to_owned(),
                reason: format!(
                    "{} is outside [swing_s, {MAX_PHASE_S}] s: a trot needs the support pair down for the whole swing",
                    self.stance_s
                ),
            });
        }
        Ok(())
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
