//! The ranges a robot's numbers must lie in (lengths, masses, limits), shared by the robot
//! model file and the URDF import, and the short form numbers take in their messages.

/// The range a robot file's number must lie in: wide enough for any legged robot from a toy
/// to a large quadruped, narrow enough that the simulation's masses, inertias and motor
/// limits stay far from floating-point trouble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRange {
    /// The smallest value allowed (inclusive).
    pub min: f64,
    /// The largest value allowed (inclusive).
    pub max: f64,
    /// The unit, for messages.
    pub unit: &'static str,
}

impl ValueRange {
    const fn new(min: f64, max: f64, unit: &'static str) -> Self {
        Self { min, max, unit }
    }

    /// Refuses `value` for `name` unless it is finite and within the range.
    pub fn check(&self, name: &str, value: f64) -> Result<(), String> {
        if value.is_finite() && (self.min..=self.max).contains(&value) {
            Ok(())
        } else {
            Err(format!(
                "{name} must lie in [{}, {}] {}, found {}",
                self.min,
                self.max,
                self.unit,
                shown(value)
            ))
        }
    }
}

/// A number for a message: plain when it is of a sensible size, in exponent form otherwise
/// (`1e308`, not three hundred digits).
pub(super) fn shown(value: f64) -> String {
    if value != 0.0 && !(1e-4..1e6).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// Body sides, link lengths and the standing height.
pub const LENGTH_M: ValueRange = ValueRange::new(0.01, 10.0, "m");
/// Radii of the hip link, the links and the foot.
pub const RADIUS_M: ValueRange = ValueRange::new(0.001, 1.0, "m");
/// The body's mass.
pub const BODY_MASS_KG: ValueRange = ValueRange::new(0.1, 1000.0, "kg");
/// The mass of the hip link, a link or the foot.
pub const PART_MASS_KG: ValueRange = ValueRange::new(0.001, 100.0, "kg");
/// The foot spring's stiffness.
pub const STIFFNESS_N_PER_M: ValueRange = ValueRange::new(0.0, 1e7, "N/m");
/// The foot spring's damping.
pub const DAMPING_N_S_PER_M: ValueRange = ValueRange::new(0.0, 1e5, "N·s/m");
/// The foot spring's travel.
pub const TRAVEL_M: ValueRange = ValueRange::new(0.0, 1.0, "m");
/// Hip swing and hip pitch limits.
pub const JOINT_ANGLE_RAD: ValueRange =
    ValueRange::new(-std::f64::consts::PI, std::f64::consts::PI, "rad");
/// The knee's bend limits (magnitudes).
pub const KNEE_BEND_RAD: ValueRange = ValueRange::new(0.0, std::f64::consts::PI, "rad");
/// A joint motor's torque limit.
pub const TORQUE_N_M: ValueRange = ValueRange::new(0.01, 10_000.0, "N·m");
/// A joint motor's speed limit.
pub const SPEED_RAD_PER_S: ValueRange = ValueRange::new(0.01, 100.0, "rad/s");
