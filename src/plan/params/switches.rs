//! The switches that turn DIACO into classic ACO one improvement at a time, and the named
//! algorithms (the presets and their ablations) built from them.

use serde::{Deserialize, Serialize};

use super::error::ParamError;

/// One on/off improvement of DIACO over classic ACO: the paper's six and our two (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Switch {
    /// §3.1 non-uniform initial pheromone.
    Init,
    /// §3.2 goal-aware heuristic.
    Heuristic,
    /// §3.3 decreasing heuristic factor β(k).
    BetaDecay,
    /// §3.4 obstacle-aware deposit.
    Deposit,
    /// §3.5 best/worst global update with a growing gain and the τ_min floor.
    BestWorst,
    /// §3.6 pheromone diffusion guided by the potential field.
    Diffusion,
    /// §3.7 (ours) path straightening before the deposit.
    Straighten,
    /// §2 / §3.7 (ours) `dead_end = backtrack`: a stuck ant steps back instead of dying.
    Backtrack,
    /// (ours) obstacle-aware distances: `d_jG`, `d_Sj` and `d_SG` are shortest legal path
    /// lengths (one Dijkstra from the goal and one from the start) instead of straight lines.
    Geodesic,
    /// (ours) the progress heuristic `η_ij = exp(−κ·(d_ij + h_j − h_i))`, whose contrast
    /// between neighbours does not fade with the distance to the goal.
    Progress,
    /// (ours) dead-end filling before the ants start: cells no shortest path uses are walls.
    FillDeadEnds,
    /// (ours) MAX–MIN bounds on the pheromone (Stützle and Hoos 2000).
    MaxMin,
    /// (ours) a step limit of `s·L_SG` per ant (`L_SG` the obstacle-aware S–G distance)
    /// instead of `W·H`.
    StepBudget,
    /// (ours) stop once the best path has not improved for `patience` iterations.
    EarlyStop,
    /// (a peer's) loop erasing instead of the taboo list: an ant may step onto any legal
    /// neighbour, and stepping back onto its own path cuts the loop out (vss2sn's grid ACO).
    LoopErase,
    /// (the paper's eq. 2 read literally) each ant's deposit is laid as soon as it arrives,
    /// so the later ants of the same iteration smell it; the ants then walk one after another.
    LocalUpdate,
    /// (a peer's) pheromone on the directed moves `i → j` instead of on the cells
    /// (ros_motion_planning's ACO): τ_ij, eight per cell.
    EdgePheromone,
}

impl Switch {
    /// Every switch, the paper's six first, then ours, then the peers' variants.
    pub const ALL: [Switch; 17] = [
        Switch::Init,
        Switch::Heuristic,
        Switch::BetaDecay,
        Switch::Deposit,
        Switch::BestWorst,
        Switch::Diffusion,
        Switch::Straighten,
        Switch::Backtrack,
        Switch::Geodesic,
        Switch::Progress,
        Switch::FillDeadEnds,
        Switch::MaxMin,
        Switch::StepBudget,
        Switch::EarlyStop,
        Switch::LoopErase,
        Switch::LocalUpdate,
        Switch::EdgePheromone,
    ];

    /// The variants other colonies have (none of them in a preset): loop erasing, the local
    /// update while walking, and edge pheromone.
    pub const VARIANTS: [Switch; 3] = [
        Switch::LoopErase,
        Switch::LocalUpdate,
        Switch::EdgePheromone,
    ];

    /// Our switches that `diaco+` adds to the paper's six (see "Large maps" in docs/planners.md for
    /// what each buys on which maps); each has its ablation `diaco+-no-NAME`.
    pub const PLUS: [Switch; 7] = [
        Switch::Straighten,
        Switch::Backtrack,
        Switch::Geodesic,
        Switch::Progress,
        Switch::FillDeadEnds,
        Switch::StepBudget,
        Switch::EarlyStop,
    ];

    /// The paper's six switches (the faithful `diaco` preset).
    pub const PAPER: [Switch; 6] = [
        Switch::Init,
        Switch::Heuristic,
        Switch::BetaDecay,
        Switch::Deposit,
        Switch::BestWorst,
        Switch::Diffusion,
    ];

    /// The name used on the command line, in files and in ablation names.
    pub const fn name(self) -> &'static str {
        match self {
            Switch::Init => "init",
            Switch::Heuristic => "heuristic",
            Switch::BetaDecay => "beta_decay",
            Switch::Deposit => "deposit",
            Switch::BestWorst => "best_worst",
            Switch::Diffusion => "diffusion",
            Switch::Straighten => "straighten",
            Switch::Backtrack => "backtrack",
            Switch::Geodesic => "geodesic",
            Switch::Progress => "progress",
            Switch::FillDeadEnds => "fill_dead_ends",
            Switch::MaxMin => "max_min",
            Switch::StepBudget => "step_budget",
            Switch::EarlyStop => "early_stop",
            Switch::LoopErase => "loop_erase",
            Switch::LocalUpdate => "local_update",
            Switch::EdgePheromone => "edge_pheromone",
        }
    }

    /// The switch called `name` (`-` and `_` are interchangeable).
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        let wanted = name.trim().replace('-', "_");
        Self::ALL
            .into_iter()
            .find(|switch| switch.name() == wanted)
            .ok_or_else(|| ParamError::UnknownSwitch {
                name: name.to_owned(),
                known: Self::ALL.map(Switch::name).join(", "),
            })
    }
}

/// The names of `switches` as an English list: `a, b and c`.
pub fn names_in_words(switches: &[Switch]) -> String {
    let names: Vec<&str> = switches.iter().map(|s| s.name()).collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => (*last).to_owned(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// The help of `--switches`, from [`Switch::ALL`]: every switch name, `all` and `none`.
pub fn switch_list_help() -> String {
    format!(
        "Which switches are on: a comma-separated list of {} — or all, or none (default: the algorithm's preset)",
        Switch::ALL.map(Switch::name).join(", ")
    )
}

/// What `diaco+` is, from [`Switch::PLUS`].
pub fn diaco_plus_help() -> String {
    format!(
        "DIACO with all {} of our switches as well: {}",
        Switch::PLUS.len(),
        names_in_words(&Switch::PLUS)
    )
}

/// Which improvements are on. All off is classic ACO (SPEC §2); the paper's six on is DIACO.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Switches {
    /// §3.1 non-uniform initial pheromone.
    pub init: bool,
    /// §3.2 goal-aware heuristic.
    pub heuristic: bool,
    /// §3.3 decreasing heuristic factor.
    pub beta_decay: bool,
    /// §3.4 obstacle-aware deposit.
    pub deposit: bool,
    /// §3.5 best/worst global update and the τ_min floor.
    pub best_worst: bool,
    /// §3.6 potential-field-guided diffusion.
    pub diffusion: bool,
    /// §3.7 (ours) path straightening.
    pub straighten: bool,
    /// §3.7 (ours) backtracking out of dead ends instead of discarding the ant.
    pub backtrack: bool,
    /// (ours) obstacle-aware distances in the heuristic and the initial pheromone.
    pub geodesic: bool,
    /// (ours) the progress heuristic.
    pub progress: bool,
    /// (ours) dead-end filling before the ants start.
    pub fill_dead_ends: bool,
    /// (ours) MAX–MIN pheromone bounds.
    pub max_min: bool,
    /// (ours) a step limit that scales with the S–G distance.
    pub step_budget: bool,
    /// (ours) stop once the best path has not improved for `patience` iterations.
    pub early_stop: bool,
    /// (vss2sn) loop erasing instead of the taboo list. Left out of files when off, as the
    /// two below, so files stay as they were.
    #[serde(skip_serializing_if = "is_off")]
    pub loop_erase: bool,
    /// (eq. 2) the deposit laid while the ants walk, one after another.
    #[serde(skip_serializing_if = "is_off")]
    pub local_update: bool,
    /// (ros_motion_planning) pheromone on directed moves instead of cells.
    #[serde(skip_serializing_if = "is_off")]
    pub edge_pheromone: bool,
}

/// Whether a switch is off, which files leave out for the peers' variants.
fn is_off(on: &bool) -> bool {
    !*on
}

impl Switches {
    /// Every switch off: classic ACO.
    pub const NONE: Switches = Switches {
        init: false,
        heuristic: false,
        beta_decay: false,
        deposit: false,
        best_worst: false,
        diffusion: false,
        straighten: false,
        backtrack: false,
        geodesic: false,
        progress: false,
        fill_dead_ends: false,
        max_min: false,
        step_budget: false,
        early_stop: false,
        loop_erase: false,
        local_update: false,
        edge_pheromone: false,
    };

    /// Exactly the listed switches on.
    pub fn only(list: &[Switch]) -> Self {
        let mut switches = Self::NONE;
        for &switch in list {
            switches.set(switch, true);
        }
        switches
    }

    /// Whether `switch` is on.
    pub const fn get(&self, switch: Switch) -> bool {
        match switch {
            Switch::Init => self.init,
            Switch::Heuristic => self.heuristic,
            Switch::BetaDecay => self.beta_decay,
            Switch::Deposit => self.deposit,
            Switch::BestWorst => self.best_worst,
            Switch::Diffusion => self.diffusion,
            Switch::Straighten => self.straighten,
            Switch::Backtrack => self.backtrack,
            Switch::Geodesic => self.geodesic,
            Switch::Progress => self.progress,
            Switch::FillDeadEnds => self.fill_dead_ends,
            Switch::MaxMin => self.max_min,
            Switch::StepBudget => self.step_budget,
            Switch::EarlyStop => self.early_stop,
            Switch::LoopErase => self.loop_erase,
            Switch::LocalUpdate => self.local_update,
            Switch::EdgePheromone => self.edge_pheromone,
        }
    }

    /// Turns `switch` on or off.
    pub fn set(&mut self, switch: Switch, on: bool) {
        let slot = match switch {
            Switch::Init => &mut self.init,
            Switch::Heuristic => &mut self.heuristic,
            Switch::BetaDecay => &mut self.beta_decay,
            Switch::Deposit => &mut self.deposit,
            Switch::BestWorst => &mut self.best_worst,
            Switch::Diffusion => &mut self.diffusion,
            Switch::Straighten => &mut self.straighten,
            Switch::Backtrack => &mut self.backtrack,
            Switch::Geodesic => &mut self.geodesic,
            Switch::Progress => &mut self.progress,
            Switch::FillDeadEnds => &mut self.fill_dead_ends,
            Switch::MaxMin => &mut self.max_min,
            Switch::StepBudget => &mut self.step_budget,
            Switch::EarlyStop => &mut self.early_stop,
            Switch::LoopErase => &mut self.loop_erase,
            Switch::LocalUpdate => &mut self.local_update,
            Switch::EdgePheromone => &mut self.edge_pheromone,
        };
        *slot = on;
    }

    /// The names of the switches that are on, in [`Switch::ALL`] order.
    pub fn names(&self) -> Vec<&'static str> {
        Switch::ALL
            .into_iter()
            .filter(|&switch| self.get(switch))
            .map(Switch::name)
            .collect()
    }

    /// Parses a `--switches` value: `all`, `none`, or a comma-separated list of switch names.
    pub fn parse_list(text: &str) -> Result<Self, ParamError> {
        match text.trim() {
            "all" => Ok(Self::only(&Switch::ALL)),
            "none" | "" => Ok(Self::NONE),
            list => {
                let mut switches = Self::NONE;
                for name in list.split(',').filter(|name| !name.trim().is_empty()) {
                    switches.set(Switch::from_name(name)?, true);
                }
                Ok(switches)
            }
        }
    }
}

/// The algorithms `plan` and `compare` know by name: the three presets, one ablation per paper
/// switch (`diaco` with that switch off), then one per switch `diaco+` adds (`diaco+` with that
/// switch off).
pub const ALGORITHM_NAMES: [&str; 16] = [
    "aco",
    "diaco",
    "diaco+",
    "diaco-no-init",
    "diaco-no-heuristic",
    "diaco-no-beta-decay",
    "diaco-no-deposit",
    "diaco-no-best-worst",
    "diaco-no-diffusion",
    "diaco+-no-straighten",
    "diaco+-no-backtrack",
    "diaco+-no-geodesic",
    "diaco+-no-progress",
    "diaco+-no-fill-dead-ends",
    "diaco+-no-step-budget",
    "diaco+-no-early-stop",
];

/// The switches of `diaco+`: the paper's six and [`Switch::PLUS`].
pub fn plus_switches() -> Switches {
    let mut switches = Switches::only(&Switch::PAPER);
    for switch in Switch::PLUS {
        switches.set(switch, true);
    }
    switches
}

/// The switches of a named algorithm: `aco` (none), `diaco` (the paper's six), `diaco+` (those
/// and [`Switch::PLUS`]), an ablation `diaco-no-SWITCH` (the paper's six less one) or
/// `diaco+-no-SWITCH` (`diaco+` less one of its switches) — or any name
/// [`super::switches_name`] gives: a preset followed by `-no-NAME` for each switch it lacks and
/// `+NAME` for each it adds (`aco+edge-pheromone`, `diaco-no-init-no-deposit+max-min`). A
/// switch removed that the preset lacks, or added that it has, is refused.
pub fn algorithm_switches(name: &str) -> Result<Switches, ParamError> {
    let unknown = || ParamError::UnknownAlgorithm {
        name: name.to_owned(),
        known: format!(
            "{}, or a preset with -no-SWITCH and +SWITCH, e.g. aco+edge-pheromone",
            ALGORITHM_NAMES.join(", ")
        ),
    };
    // `diaco+` is the base when what follows it is a change (or nothing), else `diaco` is.
    let is_change =
        |rest: &str| rest.is_empty() || rest.starts_with('+') || rest.starts_with("-no-");
    let (mut switches, mut rest) = match name.trim() {
        n if n.strip_prefix("diaco+").is_some_and(is_change) => (plus_switches(), &n[6..]),
        n if n.strip_prefix("diaco").is_some_and(is_change) => {
            (Switches::only(&Switch::PAPER), &n[5..])
        }
        n if n.strip_prefix("aco").is_some_and(is_change) => (Switches::NONE, &n[3..]),
        _ => return Err(unknown()),
    };
    while !rest.is_empty() {
        let (on, tail) = match rest.strip_prefix('+') {
            Some(tail) => (true, tail),
            None => (false, rest.strip_prefix("-no-").ok_or_else(unknown)?),
        };
        // The switch's name runs to the next change.
        let end = [tail.find('+'), tail.find("-no-")]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(tail.len());
        let switch = Switch::from_name(&tail[..end]).map_err(|_| unknown())?;
        if switches.get(switch) == on {
            return Err(unknown());
        }
        switches.set(switch, on);
        rest = &tail[end..];
    }
    Ok(switches)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_and_ablations() {
        assert_eq!(algorithm_switches("aco").unwrap(), Switches::NONE);
        let plus = algorithm_switches("diaco+").unwrap();
        assert!(plus.straighten && plus.backtrack && plus.diffusion);
        for switch in Switch::PLUS {
            assert!(plus.get(switch), "{}", switch.name());
            let ablation = format!("diaco+-no-{}", switch.name().replace('_', "-"));
            let less = algorithm_switches(&ablation).unwrap();
            assert!(!less.get(switch) && less.init, "{ablation}");
            assert!(ALGORITHM_NAMES.contains(&ablation.as_str()), "{ablation}");
        }
        assert!(algorithm_switches("diaco+-no-max-min").is_err());
        for name in ALGORITHM_NAMES {
            assert!(algorithm_switches(name).is_ok(), "{name}");
        }
        let ablation = algorithm_switches("diaco-no-beta-decay").unwrap();
        assert!(!ablation.beta_decay && ablation.init && !ablation.straighten);
        assert_eq!(
            Switches::only(&Switch::PAPER).names().len() - 1,
            ablation.names().len()
        );
        assert!(algorithm_switches("diaco-no-straighten").is_err());
        assert!(algorithm_switches("ant").is_err());
        assert!(algorithm_switches("acorn").is_err());
    }

    #[test]
    fn every_configuration_name_parses_back() {
        let edges = algorithm_switches("aco+edge-pheromone").unwrap();
        assert_eq!(edges, Switches::only(&[Switch::EdgePheromone]));
        let mut two = Switches::only(&Switch::PAPER);
        two.init = false;
        two.deposit = false;
        two.max_min = true;
        assert_eq!(
            algorithm_switches("diaco-no-init-no-deposit+max-min").unwrap(),
            two
        );
        let mut plus = plus_switches();
        plus.max_min = true;
        assert_eq!(algorithm_switches("diaco++max-min").unwrap(), plus);
        for bad in [
            "aco+init+init",
            "aco-no-init",
            "diaco+warp",
            "aco+",
            "diaco-no-",
        ] {
            assert!(algorithm_switches(bad).is_err(), "{bad}");
        }
        // Whatever the naming gives, the parsing takes back (2000 switch sets of a
        // fixed-seed linear congruential stream).
        let mut state = 12345u64;
        for _ in 0..2000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let bits = state >> 40;
            let switches = Switches::only(
                &Switch::ALL
                    .into_iter()
                    .enumerate()
                    .filter(|&(bit, _)| bits & (1 << bit) != 0)
                    .map(|(_, switch)| switch)
                    .collect::<Vec<_>>(),
            );
            let name = super::super::switches_name(&switches);
            assert_eq!(algorithm_switches(&name), Ok(switches), "{name}");
        }
    }

    #[test]
    fn the_help_texts_name_every_switch_of_the_table() {
        let list = switch_list_help();
        for switch in Switch::ALL {
            assert!(list.contains(switch.name()), "{list}");
        }
        let plus = diaco_plus_help();
        assert!(plus.contains("all 7 of our switches"), "{plus}");
        assert!(plus.ends_with("step_budget and early_stop"), "{plus}");
        for switch in Switch::PLUS {
            assert!(plus.contains(switch.name()), "{plus}");
        }
        assert!(!plus.contains("max_min"), "{plus}");
    }

    #[test]
    fn switch_lists() {
        assert_eq!(
            Switches::parse_list("all").unwrap(),
            Switches::only(&Switch::ALL)
        );
        assert_eq!(Switches::parse_list("none").unwrap(), Switches::NONE);
        let some = Switches::parse_list("init, beta-decay").unwrap();
        assert!(some.init && some.beta_decay && !some.heuristic);
        let error = Switches::parse_list("init,warp").unwrap_err();
        assert!(error.to_string().contains("warp"), "{error}");
    }
}
