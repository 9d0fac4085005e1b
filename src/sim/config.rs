//! The simulation's settings: [`SimConfig`] (solver, gains, ground, the balance and the
//! foot model), its parameter table [`SIM_PARAMETERS`] (what `--set`, the Robot tab's fields
//! and their tooltips read), its checks and [`SimError`].

use serde::Serialize;

use crate::gait::{GaitError, GaitPlan};
use crate::settings::{self, Bounds, Kind, Param, choice_param, real_param, switch_param};

/// The most physics steps one run may take: the longest gait timeline (500 000 samples at
/// 100 Hz, 5000 s) at the default 1/240 s.
const MAX_STEPS: f64 = 1_200_000.0;

/// The collision shape of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FootShape {
    /// A sphere of the robot file's foot radius (the model's shape).
    Sphere,
    /// A cube whose half side is the foot radius, aligned with the shank: a flat sole, to see
    /// how much the results depend on the contact model.
    Box,
}

/// Which robots the balance controller (`sim/balance.rs`) holds over the support diagonal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BalanceMode {
    /// Robots read from a URDF (the default): our own robot's figures stay those of the
    /// paper's open-loop gait.
    Urdf,
    /// Every robot.
    On,
    /// None.
    Off,
}

/// Every setting of a run, with the names `--set` takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimConfig {
    /// Fixed physics step, seconds.
    pub step_s: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`): each one rebuilds the
    /// multibody's mass matrix and integrates a fraction of the step. `None`: chosen for the
    /// feet (see [`SimConfig::solver_counts`]).
    pub substeps: Option<usize>,
    /// Projected Gauss–Seidel iterations per substep (rapier's `num_internal_pgs_iterations`).
    /// `None`: chosen for the feet.
    pub solver_iterations: Option<usize>,
    /// Whether rapier may keep a contact pair's points until the bodies moved 5 cm (rapier's
    /// `contact_recycling`; off: every contact is recomputed every step).
    pub contact_recycling: bool,
    /// Motor stiffness, N·m/rad (force-based position motors).
    pub kp: f64,
    /// Motor damping, N·m·s/rad.
    pub kd: f64,
    /// Friction coefficient of the ground, obstacles and robot.
    pub friction: f64,
    /// Recording rate, hertz (at least 50).
    pub record_hz: f64,
    /// Whether the joint motors are on (off: the robot collapses).
    pub motors: bool,
    /// Whether the prismatic spring-damper before each foot is simulated.
    pub foot_spring: bool,
    /// The foot's collision shape.
    pub foot_shape: FootShape,
    /// Whether heading and position feedback re-aims the next phases.
    pub feedback: bool,
    /// Fraction of the pose error the feedback removes per phase.
    pub feedback_gain: f64,
    /// Which robots the balance controller holds over the support diagonal in phases whose
    /// body stays in place (`sim/balance.rs`).
    pub balance: BalanceMode,
    /// The rate at which it removes the angular momentum about the support line, 1/s (`k_L`).
    pub balance_rate_per_s: f64,
    /// The rate at which its body roll brings the centre of mass's lean to the wanted one,
    /// 1/s (`k_θ`).
    pub balance_servo_per_s: f64,
    /// The largest body roll it commands, degrees.
    pub balance_max_deg: f64,
    /// Simulate at most this long, seconds (0: the whole plan).
    pub duration_s: f64,
}

impl Default for SimConfig {
    /// 1/240 s, the solver counts chosen for the feet, no contact recycling, kp 3000, kd 30,
    /// friction 0.9, 60 Hz, motors on, no foot spring, sphere feet, no feedback, balance for
    /// URDF robots (4/s, 10/s, at most 10°).
    fn default() -> Self {
        Self {
            step_s: 1.0 / 240.0,
            substeps: None,
            solver_iterations: None,
            contact_recycling: false,
            kp: 3000.0,
            kd: 30.0,
            friction: 0.9,
            record_hz: 60.0,
            motors: true,
            foot_spring: false,
            foot_shape: FootShape::Sphere,
            feedback: false,
            feedback_gain: 0.5,
            balance: BalanceMode::Urdf,
            balance_rate_per_s: 4.0,
            balance_servo_per_s: 10.0,
            balance_max_deg: 10.0,
            duration_s: 0.0,
        }
    }
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A setting is unknown or out of its range.
    #[error("simulation parameter {name}: {reason}")]
    Parameter {
        /// The setting's name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The plan could not be sampled.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// Rapier refused a joint of the robot.
    #[error("the robot could not be built as a multibody")]
    Build,
}

impl SimConfig {
    /// Substeps and solver iterations per substep that rigid feet get unless set: one substep
    /// of eight iterations (the steering preset turns 100 ± 4 % of its 90°, docs/simulation.md).
    pub const RIGID_FEET_SOLVER: (usize, usize) = (1, 8);
    /// Those foot springs get unless set: four substeps of two iterations, so a substep lasts
    /// about a tenth of the built-in spring's 10 ms period (with one substep the spring is too
    /// stiff for the step and the steering preset turns only 78 %).
    pub const SPRING_FEET_SOLVER: (usize, usize) = (4, 2);

    /// The substeps per step and the solver iterations per substep a run uses: those set, or
    /// those chosen for the feet ([`Self::RIGID_FEET_SOLVER`], [`Self::SPRING_FEET_SOLVER`]).
    pub fn solver_counts(&self) -> (usize, usize) {
        let (substeps, iterations) = if self.foot_spring {
            Self::SPRING_FEET_SOLVER
        } else {
            Self::RIGID_FEET_SOLVER
        };
        (
            self.substeps.unwrap_or(substeps),
            self.solver_iterations.unwrap_or(iterations),
        )
    }

    /// The names `--set` accepts, those of [`SIM_PARAMETERS`].
    pub const NAMES: [&'static str; SIM_PARAMETERS.len()] = settings::names_of(&SIM_PARAMETERS);

    /// Sets one setting from its text form; `Ok(false)` if `name` is not a simulation setting.
    pub fn set(&mut self, name: &str, value: &str) -> Result<bool, SimError> {
        let Some(param) = settings::find(&SIM_PARAMETERS, name) else {
            return Ok(false);
        };
        param
            .set_text(self, value)
            .map_err(|reason| SimError::Parameter {
                name: name.to_owned(),
                reason,
            })?;
        Ok(true)
    }

    /// Whether the balance controller walks `robot`.
    pub fn balances(&self, robot: &crate::robot::Robot) -> bool {
        match self.balance {
            BalanceMode::Urdf => robot.imported.is_some(),
            BalanceMode::On => true,
            BalanceMode::Off => false,
        }
    }

    /// How long a run of `plan` lasts: the plan, or `duration_s` if that is shorter.
    pub fn horizon_s(&self, plan: &GaitPlan) -> f64 {
        if self.duration_s > 0.0 {
            self.duration_s.min(plan.duration_s())
        } else {
            plan.duration_s()
        }
    }

    /// [`SimConfig::validate`], and that walking `plan` up to its horizon takes at most
    /// 1 200 000 steps.
    pub fn validate_for(&self, plan: &GaitPlan) -> Result<(), SimError> {
        self.validate()?;
        if self.horizon_s(plan) / self.step_s > MAX_STEPS {
            return Err(SimError::Parameter {
                name: "step_s".to_owned(),
                reason: format!(
                    "a {:.1} s run at {} s per step takes more than {MAX_STEPS} steps",
                    self.horizon_s(plan),
                    self.step_s
                ),
            });
        }
        Ok(())
    }

    /// Checks every setting against its range in [`SIM_PARAMETERS`], then the two limits that
    /// depend on the step: recording at most once per step, and at most 1 200 000 steps.
    pub fn validate(&self) -> Result<(), SimError> {
        let refuse = |name: &str, reason: String| {
            Err(SimError::Parameter {
                name: name.to_owned(),
                reason,
            })
        };
        if let Some(param) = settings::first_refused(&SIM_PARAMETERS, self) {
            let value = param.value_text(self);
            return refuse(
                param.name,
                format!("{value} is outside {}", param.allowed()),
            );
        }
        if self.record_hz > 1.0 / self.step_s + 1e-9 {
            return refuse(
                "record_hz",
                format!("{} is outside [50, 1/step_s] Hz", self.record_hz),
            );
        }
        if self.duration_s / self.step_s > MAX_STEPS {
            return refuse(
                "duration_s",
                format!("{} is outside [0, {MAX_STEPS} × step_s] s", self.duration_s),
            );
        }
        Ok(())
    }
}

/// The simulated time, at most `duration_s` (0: the whole plan); the Robot panel's horizon.
pub const DURATION_S: Param<SimConfig> = real_param!(
    duration_s,
    label: "horizon (s)",
    unit: "s",
    bounds: Bounds::at_least(0.0),
    step: 0.5,
    help: "simulate at most this long, s (0: the whole plan). The 1560 s avoidance walk takes minutes; a few seconds give a quick look.",
);

/// Heading and position feedback.
pub const FEEDBACK: Param<SimConfig> = switch_param!(
    feedback,
    label: "Heading and position feedback",
    help: "(ours) at each swing phase part of the body's pose error against the plan (feedback_gain, default half) is removed by moving the support feet. Off in the steering preset, which measures the raw gait.",
);

/// The passive spring-damper before each foot.
pub const FOOT_SPRING: Param<SimConfig> = switch_param!(
    foot_spring,
    label: "Foot springs",
    help: "the paper's passive spring-damper before each foot (20 kN/m, 400 N s/m); off by default, it costs yaw and speed.",
);

/// Every simulation setting: the one place their names, ranges, units and help texts are
/// written down.
pub const SIM_PARAMETERS: [Param<SimConfig>; 18] = [
    real_param!(
        step_s,
        label: "step (s)",
        unit: "s",
        bounds: Bounds::closed(1e-4, 0.02),
        step: 1e-4,
        help: "the fixed physics step, s.",
    ),
    Param {
        name: "substeps",
        label: "substeps",
        unit: "",
        help: "solver substeps per step (rapier's num_solver_iterations), each rebuilding the multibody's mass matrix; unless set 1, or 4 with foot springs.",
        kind: Kind::Count {
            get: |p| p.solver_counts().0,
            set: |p, count| p.substeps = Some(count),
            min: 1,
            max: MAX_SOLVER_COUNT,
        },
    },
    Param {
        name: "solver_iterations",
        label: "solver iterations",
        unit: "",
        help: "projected Gauss–Seidel iterations per substep (rapier's num_internal_pgs_iterations); unless set 8, or 2 with foot springs.",
        kind: Kind::Count {
            get: |p| p.solver_counts().1,
            set: |p, count| p.solver_iterations = Some(count),
            min: 1,
            max: MAX_SOLVER_COUNT,
        },
    },
    switch_param!(
        contact_recycling,
        label: "contact recycling",
        help: "let rapier keep a contact pair's points until the bodies moved 5 cm (off: every contact is recomputed every step).",
    ),
    real_param!(
        kp,
        label: "kp",
        unit: "N·m/rad",
        bounds: Bounds::closed(0.0, 1e6),
        step: 10.0,
        help: "the stiffness of the force-based joint position motors.",
    ),
    real_param!(
        kd,
        label: "kd",
        unit: "N·m·s/rad",
        bounds: Bounds::closed(0.0, 1e4),
        step: 0.5,
        help: "the damping of the joint motors.",
    ),
    real_param!(
        friction,
        label: "friction",
        unit: "",
        bounds: Bounds::closed(0.0, 10.0),
        step: 0.01,
        help: "the friction coefficient of the ground, the obstacles and the robot.",
    ),
    real_param!(
        record_hz,
        label: "record (Hz)",
        unit: "Hz",
        bounds: Bounds::closed(50.0, 10_000.0),
        step: 1.0,
        help: "the recording rate, Hz: at least 50, at most once per physics step.",
    ),
    switch_param!(
        motors,
        label: "motors",
        help: "the joint motors (off: the robot collapses).",
    ),
    FOOT_SPRING,
    choice_param!(
        foot_shape,
        label: "foot shape",
        help: "the foot's collision shape: a sphere of the robot file's foot radius, or a box of that half side aligned with the shank (a flat sole).",
        choices: [FootShape::Sphere => "sphere", FootShape::Box => "box"],
    ),
    FEEDBACK,
    real_param!(
        feedback_gain,
        label: "feedback gain",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.01,
        help: "the fraction of the pose error the feedback removes per phase.",
    ),
    choice_param!(
        balance,
        label: "balance",
        help: "(ours) which robots are held with the centre of mass over the support diagonal while a pair swings in place (stepping or turning in place), by rolling the body about the support line: urdf (robots read from a URDF, the default), on (every robot) or off (docs/simulation.md, Balance).",
        choices: [
            BalanceMode::Urdf => "urdf",
            BalanceMode::On => "on",
            BalanceMode::Off => "off",
        ],
    ),
    real_param!(
        balance_rate_per_s,
        label: "balance rate (1/s)",
        unit: "1/s",
        bounds: Bounds::closed(0.5, 50.0),
        step: 0.5,
        help: "k_L: how fast the balance removes the robot's angular momentum about the support line, 1/s (4: about the pendulum's own rate).",
    ),
    real_param!(
        balance_servo_per_s,
        label: "balance servo (1/s)",
        unit: "1/s",
        bounds: Bounds::closed(0.5, 100.0),
        step: 0.5,
        help: "k_θ: how fast the body roll brings the centre of mass's lean across the support line to the one the balance wants, 1/s (10: slower than the joint motors, faster than k_L).",
    ),
    real_param!(
        balance_max_deg,
        label: "balance roll max (°)",
        unit: "°",
        bounds: Bounds::closed(0.0, 30.0),
        step: 0.5,
        help: "the largest roll of the body about the support line the balance commands, degrees.",
    ),
    DURATION_S,
];

/// The most substeps per step, and solver iterations per substep, we accept.
const MAX_SOLVER_COUNT: usize = 100;
