//! The swing-foot and body profiles of SPEC §6.4 as functions of normalised swing time
//! τ ∈ [0, 1]. All three come from one `sin_cos(2πτ)`: `sin(4πτ) = 2·sin(2πτ)·cos(2πτ)`.

use std::f64::consts::{PI, TAU};

/// The profiles at one instant of a swing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingProfile {
    /// `s(τ) = τ − sin(2πτ)/(2π)`: progress of the body and of the foot's forward (X)
    /// displacement, 0 → 1 with zero velocity and acceleration at both ends.
    pub progress: f64,
    /// Progress of the foot's lateral (Y) displacement: 0 until τ = ¼, then
    /// `σ − sin(2πσ)/(2π)` with σ = 2(τ − ¼), and 1 from τ = ¾ — so the foot moves sideways
    /// only while it is above half the step height.
    pub lateral: f64,
    /// Foot height as a fraction of the step height H: `2τ − sin(4πτ)/(2π)` up to the apex at
    /// τ = ½, `2(1 − τ) + sin(4πτ)/(2π)` after; zero velocity and acceleration at lift-off,
    /// apex and touch-down.
    pub height: f64,
}

impl SwingProfile {
    /// The profiles at τ, clamped into [0, 1].
    pub fn at(tau: f64) -> Self {
        let tau = tau.clamp(0.0, 1.0);
        let (sin, cos) = (TAU * tau).sin_cos();
        // sin(4πτ) / (2π) = sin·cos / π.
        let half_wave = sin * cos / PI;
        let height = if tau <= 0.5 {
            2.0 * tau - half_wave
        } else {
            2.0 * (1.0 - tau) + half_wave
        };
        let lateral = if tau <= 0.25 {
            0.0
        } else if tau >= 0.75 {
            1.0
        } else {
            // sin(2πσ) = sin(4πτ − π) = −sin(4πτ).
            2.0 * tau - 0.5 + half_wave
        };
        Self {
            progress: tau - sin / TAU,
            lateral,
            height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// First and second derivatives by central differences, step `h` (one-sided at the ends).
    fn derivatives(f: impl Fn(f64) -> f64, tau: f64) -> (f64, f64) {
        let h = 1e-4;
        let centre = tau.clamp(h, 1.0 - h);
        let velocity = (f(centre + h) - f(centre - h)) / (2.0 * h);
        let acceleration = (f(centre + h) - 2.0 * f(centre) + f(centre - h)) / (h * h);
        (velocity, acceleration)
    }

    #[test]
    fn boundary_values() {
        let start = SwingProfile::at(0.0);
        let apex = SwingProfile::at(0.5);
        let end = SwingProfile::at(1.0);
        assert_eq!(
            (start.progress, start.lateral, start.height),
            (0.0, 0.0, 0.0)
        );
        assert!((apex.height - 1.0).abs() < 1e-15);
        assert!((apex.progress - 0.5).abs() < 1e-15);
        assert!((apex.lateral - 0.5).abs() < 1e-15);
        assert!((end.progress - 1.0).abs() < 1e-15);
        assert_eq!(end.lateral, 1.0);
        assert!(end.height.abs() < 1e-15);
    }

    #[test]
    fn height_has_zero_velocity_and_acceleration_at_lift_off_apex_and_touch_down() {
        let height = |tau: f64| SwingProfile::at(tau).height;
        for tau in [0.0, 0.5, 1.0] {
            // One-sided near the ends: the error of the difference is O(h).
            let (velocity, acceleration) = derivatives(height, tau);
            assert!(velocity.abs() < 1e-3, "τ={tau}: v={velocity}");
            assert!(acceleration.abs() < 0.2, "τ={tau}: a={acceleration}");
        }
        // For comparison: mid-ascent the foot moves fast.
        assert!(derivatives(height, 0.25).0 > 3.0);
    }

    #[test]
    fn forward_and_lateral_have_zero_velocity_and_acceleration_at_the_ends() {
        let forward = |tau: f64| SwingProfile::at(tau).progress;
        let lateral = |tau: f64| SwingProfile::at(tau).lateral;
        for profile in [&forward as &dyn Fn(f64) -> f64, &lateral] {
            for tau in [0.0, 1.0] {
                let (velocity, acceleration) = derivatives(profile, tau);
                assert!(velocity.abs() < 1e-3, "τ={tau}: v={velocity}");
                assert!(acceleration.abs() < 0.2, "τ={tau}: a={acceleration}");
            }
        }
        // The lateral motion starts and ends smoothly at τ = ¼ and ¾ too.
        for tau in [0.25, 0.75] {
            let (velocity, _) = derivatives(lateral, tau);
            assert!(velocity.abs() < 1e-3, "τ={tau}: v={velocity}");
        }
    }

    #[test]
    fn lateral_motion_only_above_half_the_step_height() {
        for k in 0..=10_000 {
            let profile = SwingProfile::at(f64::from(k) / 10_000.0);
            if profile.height < 0.5 - 1e-12 {
                assert!(
                    profile.lateral == 0.0 || profile.lateral == 1.0,
                    "{profile:?}"
                );
            }
        }
    }
}
