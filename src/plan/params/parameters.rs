//! The planners' parameters with their defaults (SPEC §2–§3, tuned as docs/planners.md says),
//! the range of every real-valued one, validation with messages that name the problem, and
//! `NAME=VALUE` editing for the command line and the GUI.

use serde::{Deserialize, Serialize};

use super::error::ParamError;
use super::switches::{Switch, Switches, algorithm_switches};

/// The heuristic of classic ACO, used while the `heuristic` switch is off (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeuristicKind {
    /// `η_ij = 1 / d_ij`: the paper's classic ACO, which knows only the step length.
    Step,
    /// `η_ij = 1 / d_jG`: the common MATLAB baseline. It is infinite at the goal, so an ant next
    /// to the goal always steps onto it (the limit of eq. 1).
    Goal,
    /// `η_ij = 1 / (ω1·d_ij + ω2·d_jG)`: DIACO's goal-aware heuristic (SPEC §3.2).
    Weighted,
}

/// A real-valued parameter: its `--set` name, where it lives in [`Parameters`], the values it
/// may take and how the app's drag field steps it. The one place a range is written down: the
/// checks of [`Parameters::validate`] and the app's fields both read it.
#[derive(Debug, Clone, Copy)]
pub struct RealParameter {
    /// The name `--set` and the app use.
    pub name: &'static str,
    /// Reads the field in [`Parameters`].
    pub get: fn(&Parameters) -> f64,
    /// The field in [`Parameters`], for editing.
    pub field: fn(&mut Parameters) -> &mut f64,
    /// The smallest allowed value (itself refused when `min_excluded`).
    pub min: f64,
    /// Whether `min` itself is refused.
    pub min_excluded: bool,
    /// The largest allowed value (itself refused when `max_excluded`; infinite: no bound).
    pub max: f64,
    /// Whether `max` itself is refused.
    pub max_excluded: bool,
    /// The range in words, for messages.
    pub expected: &'static str,
    /// How far the app's drag field moves the value per point.
    pub drag_step: f64,
}

impl RealParameter {
    /// Whether `value` is finite and within the range.
    pub fn allows(&self, value: f64) -> bool {
        let above = if self.min_excluded {
            value > self.min
        } else {
            value >= self.min
        };
        let below = if self.max_excluded {
            value < self.max
        } else {
            value <= self.max
        };
        value.is_finite() && above && below
    }

    /// The closed range a drag field may cover: excluded ends pulled in by a millionth, an
    /// unbounded end left open.
    pub fn drag_range(&self) -> std::ops::RangeInclusive<f64> {
        let inset = 1e-6;
        let lo = if self.min_excluded {
            self.min + inset
        } else {
            self.min
        };
        let hi = if self.max_excluded {
            self.max - inset
        } else {
            self.max
        };
        lo..=hi
    }
}

/// How many of [`REAL_PARAMETERS`] belong to classic ACO (§2); the rest are DIACO's (§3) and
/// then ours ([`OUR_REAL_PARAMETERS`]).
pub const CLASSIC_REAL_PARAMETERS: usize = 5;

/// How many of [`REAL_PARAMETERS`], at its end, belong to our large-map switches.
pub const OUR_REAL_PARAMETERS: usize = 3;

/// Builds a [`RealParameter`] row of [`REAL_PARAMETERS`].
macro_rules! real {
    ($name:literal, $field:ident, $min:expr, $min_ex:expr, $max:expr, $max_ex:expr, $expected:literal, $step:expr) => {
        RealParameter {
            name: $name,
            get: |p| p.$field,
            field: |p| &mut p.$field,
            min: $min,
            min_excluded: $min_ex,
            max: $max,
            max_excluded: $max_ex,
            expected: $expected,
            drag_step: $step,
        }
    };
}

/// Every real-valued parameter with its range, classic ACO's first, DIACO's, then ours.
pub const REAL_PARAMETERS: [RealParameter; 22] = {
    const INF: f64 = f64::INFINITY;
    [
        real!("alpha", alpha, 0.0, false, 20.0, false, "0 ≤ α ≤ 20", 0.05),
        real!("beta", beta, 0.0, false, 20.0, false, "0 ≤ β ≤ 20", 0.1),
        real!("rho", rho, 0.0, false, 1.0, false, "0 ≤ ρ ≤ 1", 0.01),
        real!("q", q, 0.0, true, INF, false, "Q > 0", 0.1),
        real!("tau0", tau0, 0.0, true, INF, false, "τ0 > 0", 0.1),
        real!(
            "omega1",
            omega1,
            0.0,
            true,
            INF,
            false,
            "ω1 > 0 (η must be finite at the goal)",
            0.05
        ),
        real!("omega2", omega2, 0.0, false, INF, false, "ω2 ≥ 0", 0.05),
        real!("xi", xi, 0.0, false, 1.0, true, "0 ≤ ξ < 1", 0.01),
        real!("mu", mu, 0.0, false, 1.0, false, "0 ≤ μ ≤ 1", 0.01),
        real!("lambda0", lambda0, 0.0, false, INF, false, "λ0 ≥ 0", 0.01),
        real!("lambda1", lambda1, 0.0, false, INF, false, "λ1 ≥ 0", 0.01),
        real!(
            "tau_min_ratio",
            tau_min_ratio,
            0.0,
            false,
            1.0,
            false,
            "0 ≤ τ_min/τ0 ≤ 1",
            0.001
        ),
        real!("delta", delta, 0.0, false, 1.0, false, "0 ≤ δ ≤ 1", 0.01),
        real!("gamma", gamma, 0.0, false, INF, false, "γ ≥ 0", 0.01),
        real!(
            "r_max",
            r_max,
            0.0,
            true,
            8.0,
            false,
            "0 < r_max ≤ 8 cells",
            0.05
        ),
        real!("k_a", k_a, 0.0, true, INF, false, "K_a > 0", 0.05),
        real!("k_r", k_r, 0.0, false, INF, false, "K_r ≥ 0", 0.05),
        real!(
            "rho0",
            rho0,
            0.0,
            true,
            16.0,
            false,
            "0 < ρ0 ≤ 16 cells",
            0.05
        ),
        real!("epsilon", epsilon, 0.0, false, INF, false, "ε ≥ 0", 0.0001),
        real!("kappa", kappa, 0.0, true, 5.0, false, "0 < κ ≤ 5", 0.01),
        real!(
            "step_factor",
            step_factor,
            1.0,
            false,
            1000.0,
            false,
            "1 ≤ s ≤ 1000",
            0.1
        ),
        real!(
            "mmas_ratio",
            mmas_ratio,
            0.0,
            true,
            1.0,
            true,
            "0 < τ_min/τ_max < 1",
            0.001
        ),
    ]
};

/// Every parameter of ACO and DIACO with its default. Lengths are in cell units.
///
/// This struct is the one place where defaults live; the table of defaults in docs/planners.md and the
/// GUI's editor are both read from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Parameters {
    /// m, the number of ants per iteration.
    pub ants: usize,
    /// K, the number of iterations.
    pub iterations: usize,
    /// α, the weight of pheromone in the transition probability (eq. 1).
    pub alpha: f64,
    /// β0, the weight of the heuristic (eq. 1); with `beta_decay` the value at k = 0.
    pub beta: f64,
    /// ρ, the evaporation rate of eq. 3.
    pub rho: f64,
    /// Q, the deposit constant of eq. 2.
    pub q: f64,
    /// τ0, the initial pheromone.
    pub tau0: f64,
    /// The heuristic while the `heuristic` switch is off.
    pub aco_heuristic: HeuristicKind,
    /// ω1, the weight of the step length in DIACO's heuristic (must be > 0).
    pub omega1: f64,
    /// ω2, the weight of the distance to the goal in DIACO's heuristic.
    pub omega2: f64,
    /// ξ, how far β decays over the run: β(K) → β0·(1 − ξ).
    pub xi: f64,
    /// μ, how much obstacles around a cell reduce its deposit.
    pub mu: f64,
    /// λ0, the best/worst gain at the first iteration.
    pub lambda0: f64,
    /// λ1, the best/worst gain at the last iteration.
    pub lambda1: f64,
    /// τ_min / τ0, the floor of the best/worst update.
    pub tau_min_ratio: f64,
    /// δ, the diffusion trigger: diffuse from i only if `N_exit(i)/8 ≥ δ`.
    pub delta: f64,
    /// How many of the eight sectors the diffusion fan spans: 1, 3 or 5.
    pub fan: u8,
    /// γ, the diffusion constant of eq. 11.
    pub gamma: f64,
    /// r_max, the diffusion range in cells.
    pub r_max: f64,
    /// K_a, the attractive constant of the potential field.
    pub k_a: f64,
    /// K_r, the repulsive constant of the potential field.
    pub k_r: f64,
    /// ρ0, the range of the obstacles' repulsion in cells.
    pub rho0: f64,
    /// ε, the dead-point threshold: `|F| < ε·K_a` gets a push of size K_a toward the goal.
    pub epsilon: f64,
    /// κ, the contrast of the progress heuristic (ours): `η_ij = exp(−κ·(d_ij + h_j − h_i))`.
    pub kappa: f64,
    /// s, the step budget (ours): an ant may take `s·L_SG` steps, `L_SG` the obstacle-aware
    /// S–G distance.
    pub step_factor: f64,
    /// The patience of the early stop (ours): iterations without a shorter best path.
    pub patience: usize,
    /// τ_min / τ_max of the MAX–MIN bounds (ours).
    pub mmas_ratio: f64,
    /// Allow diagonal moves past obstacle corners (the classic MATLAB rule).
    pub allow_corner_cutting: bool,
    /// Which improvements are on.
    pub switches: Switches,
}

impl Default for Parameters {
    /// The defaults of SPEC §2–§3 as tuned on the shipped maps (see docs/planners.md), with the
    /// paper's six switches on.
    fn default() -> Self {
        Self {
            ants: 50,
            iterations: 200,
            alpha: 1.0,
            beta: 7.0,
            rho: 0.3,
            q: 1.0,
            tau0: 1.0,
            aco_heuristic: HeuristicKind::Step,
            omega1: 1.0,
            omega2: 1.0,
            xi: 0.5,
            mu: 0.5,
            lambda0: 0.5,
            lambda1: 10.0,
            tau_min_ratio: 0.01,
            delta: 0.5,
            fan: 3,
            gamma: 0.3,
            r_max: 2.0,
            k_a: 1.0,
            k_r: 4.0,
            rho0: 2.0,
            epsilon: 1e-3,
            kappa: 1.0,
            step_factor: 4.0,
            patience: 50,
            mmas_ratio: 0.01,
            allow_corner_cutting: false,
            switches: Switches::only(&Switch::PAPER),
        }
    }
}

/// The largest number of ants per iteration we accept.
pub const MAX_ANTS: usize = 10_000;
/// The largest number of iterations we accept (a run keeps one history record each).
pub const MAX_ITERATIONS: usize = 100_000;
/// The most ant walks (`ants × iterations`) one run may make: 200 times the default 50 × 200,
/// minutes of work on a large map rather than days.
pub const MAX_ANT_WALKS: usize = 2_000_000;

impl Parameters {
    /// The defaults with the switches of the algorithm called `name` (see [`ALGORITHM_NAMES`]).
    pub fn for_algorithm(name: &str) -> Result<Self, ParamError> {
        Ok(Self {
            switches: algorithm_switches(name)?,
            ..Self::default()
        })
    }

    /// The move rule these parameters plan under.
    pub fn move_rule(&self) -> crate::map::MoveRule {
        crate::map::MoveRule::from_corner_cutting(self.allow_corner_cutting)
    }

    /// τ_min, the pheromone floor of the best/worst update.
    pub fn tau_min(&self) -> f64 {
        self.tau_min_ratio * self.tau0
    }

    /// The heuristic in use: DIACO's weighted one when the switch is on, else `aco_heuristic`.
    pub fn heuristic_kind(&self) -> HeuristicKind {
        if self.switches.heuristic {
            HeuristicKind::Weighted
        } else {
            self.aco_heuristic
        }
    }

    /// Checks every value against its allowed range; the first problem is reported by name.
    pub fn validate(&self) -> Result<(), ParamError> {
        let count = |name: &'static str, value: usize, max: usize, expected: &'static str| {
            if (1..=max).contains(&value) {
                Ok(())
            } else {
                Err(ParamError::OutOfRange {
                    name,
                    value: value.to_string(),
                    expected,
                })
            }
        };
        count(
            "ants",
            self.ants,
            MAX_ANTS,
            "a whole number from 1 to 10000",
        )?;
        count(
            "iterations",
            self.iterations,
            MAX_ITERATIONS,
            "a whole number from 1 to 100000",
        )?;
        count(
            "patience",
            self.patience,
            MAX_ITERATIONS,
            "a whole number from 1 to 100000",
        )?;
        if self.ants * self.iterations > MAX_ANT_WALKS {
            return Err(ParamError::OutOfRange {
                name: "ants × iterations",
                value: (self.ants * self.iterations).to_string(),
                expected: "at most 2000000 ant walks per run",
            });
        }
        for real in REAL_PARAMETERS {
            let value = (real.get)(self);
            if !real.allows(value) {
                return Err(ParamError::OutOfRange {
                    name: real.name,
                    value: value.to_string(),
                    expected: real.expected,
                });
            }
        }
        if ![1, 3, 5].contains(&self.fan) {
            return Err(ParamError::OutOfRange {
                name: "fan",
                value: self.fan.to_string(),
                expected: "1, 3 or 5 sectors",
            });
        }
        Ok(())
    }

    /// Every name [`Parameters::set`] accepts, in declaration order; switches as `switches.NAME`.
    pub fn names() -> Vec<String> {
        let mut names = Vec::new();
        if let Ok(serde_json::Value::Object(fields)) = serde_json::to_value(Self::default()) {
            for (name, value) in fields {
                match value {
                    serde_json::Value::Object(inner) => {
                        names.extend(inner.keys().map(|key| format!("{name}.{key}")));
                    }
                    _ => names.push(name),
                }
            }
        }
        names
    }

    /// Sets one parameter from `NAME=VALUE` text (a switch as `switches.NAME` or just `NAME`),
    /// then validates the whole set.
    pub fn set_text(&mut self, assignment: &str) -> Result<(), ParamError> {
        let Some((name, value)) = assignment.split_once('=') else {
            return Err(ParamError::MissingEquals(assignment.to_owned()));
        };
        self.set(name.trim(), value.trim())
    }

    /// Sets the parameter `name` to the value written as `value`, then validates the whole set.
    /// Numbers, `true`/`false` (also `on`/`off`, `1`/`0`) and enum names are accepted according
    /// to the parameter's type.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), ParamError> {
        let unknown = || ParamError::UnknownName {
            name: name.to_owned(),
            known: Self::names().join(", "),
        };
        let bad_value = |expected: &str| ParamError::BadValue {
            name: name.to_owned(),
            value: value.to_owned(),
            expected: expected.to_owned(),
        };
        let mut tree = serde_json::to_value(&*self).map_err(|_| unknown())?;
        let path: Vec<&str> = match name.split_once('.') {
            Some((outer, inner)) => vec![outer, inner],
            None if tree.get(name).is_some() => vec![name],
            None => vec!["switches", name],
        };
        let mut slot = &mut tree;
        for key in &path {
            slot = slot.get_mut(*key).ok_or_else(unknown)?;
        }
        let new_value = match slot {
            serde_json::Value::Bool(_) => crate::settings::switch(value)
                .map(serde_json::Value::Bool)
                .map_err(|_| bad_value("on or off"))?,
            serde_json::Value::Number(number) if number.is_u64() => value
                .parse::<u64>()
                .map(serde_json::Value::from)
                .map_err(|_| bad_value("a non-negative whole number"))?,
            serde_json::Value::Number(_) => {
                let parsed: f64 = value.parse().map_err(|_| bad_value("a number"))?;
                serde_json::Number::from_f64(parsed)
                    .map(serde_json::Value::Number)
                    .ok_or_else(|| bad_value("a finite number"))?
            }
            serde_json::Value::String(_) => serde_json::Value::String(value.to_owned()),
            _ => return Err(unknown()),
        };
        *slot = new_value;
        let updated: Self = serde_json::from_value(tree).map_err(|e| {
            let reason = e.to_string();
            bad_value(
                reason
                    .split_once("expected ")
                    .map_or(reason.as_str(), |(_, expected)| expected),
            )
        })?;
        updated.validate()?;
        *self = updated;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_real_parameter_default_and_drag_end_is_allowed() {
        let defaults = Parameters::default();
        for real in REAL_PARAMETERS {
            assert!(real.allows((real.get)(&defaults)), "{} default", real.name);
            let range = real.drag_range();
            for end in [*range.start(), *range.end()] {
                assert!(
                    end.is_infinite() || real.allows(end),
                    "{} drag end {end}",
                    real.name
                );
            }
            let mut params = defaults.clone();
            *(real.field)(&mut params) = if real.min_excluded { real.min } else { -1.0 };
            assert!(params.validate().is_err(), "{} below its range", real.name);
        }
    }

    #[test]
    fn defaults_are_valid_and_paper_switches_on() {
        let params = Parameters::default();
        assert!(params.validate().is_ok());
        assert_eq!(params.switches, algorithm_switches("diaco").unwrap());
        assert_eq!(params.tau_min(), 0.01);
    }

    #[test]
    fn set_parses_by_type_and_validates() {
        let mut params = Parameters::default();
        params.set_text("beta=5.5").unwrap();
        assert_eq!(params.beta, 5.5);
        params.set_text("ants=12").unwrap();
        assert_eq!(params.ants, 12);
        params.set_text("switches.straighten=on").unwrap();
        assert!(params.switches.straighten);
        params.set_text("init=false").unwrap();
        assert!(!params.switches.init);
        params.set_text("aco_heuristic=goal").unwrap();
        assert_eq!(params.aco_heuristic, HeuristicKind::Goal);
        let before = params.clone();
        for bad in [
            "beta",
            "warp=1",
            "ants=-3",
            "ants=0",
            "rho=1.5",
            "xi=1",
            "fan=2",
            "alpha=abc",
            "aco_heuristic=smell",
            "switches.init=maybe",
            "omega1=0",
            "gamma=NaN",
        ] {
            let error = params.set_text(bad).unwrap_err();
            assert!(!error.to_string().is_empty(), "{bad}");
        }
        assert_eq!(params, before, "a refused setting changes nothing");
        let error = params.set_text("rho=1.5").unwrap_err();
        assert!(error.to_string().contains("rho"), "{error}");
    }

    #[test]
    fn names_cover_switches() {
        let names = Parameters::names();
        assert!(names.contains(&"beta".to_owned()));
        assert!(names.contains(&"switches.diffusion".to_owned()));
    }
}
