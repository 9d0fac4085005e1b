//! The switches that turn DIACO into classic ACO one improvement at a time, and the named
//! algorithms (the presets and their ablations) built from them.
//!
//! Every switch is one row of the table at the end of this file: its enum variant, field,
//! name, where it comes from (which decides the presets it is in, its ablation and its label)
//! and its teaching text. The enum, [`Switches`], the preset lists, [`ALGORITHM_NAMES`], the
//! help texts and the app's teaching panel all come from that table.

use serde::ser::SerializeStruct;
use serde::{Deserialize, Serialize, Serializer};

use super::error::ParamError;

/// Where a switch comes from, which decides the presets it is in and its ablation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// One of the paper's six improvements: in `diaco` and `diaco+`, with the ablation
    /// `diaco-no-NAME`.
    Paper,
    /// Ours, for large maps: in `diaco+`, with the ablation `diaco+-no-NAME`.
    Ours,
    /// Ours, in no preset.
    OursAlone,
    /// The paper's eq. 2 read literally, in no preset.
    EqTwo,
    /// A variant another colony has, in no preset.
    Peers,
}

/// Declares every switch from one table (see the end of this file): `Switch` with its names,
/// origins and teaching texts, the `Switches` struct with one field per switch, and
/// [`ALGORITHM_NAMES`].
macro_rules! switch_table {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident, $field:ident, $dashed:literal, $origin:ident,
        $teaching:literal;
    )*) => {
        /// One on/off improvement of DIACO over classic ACO: the paper's six, ours, and the
        /// variants other colonies have (SPEC §3, docs/planners.md).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Switch {
            $($(#[doc = $doc])* $variant,)*
        }

        impl Switch {
            /// Every switch, the paper's six first, then ours, then the peers' variants.
            pub const ALL: [Switch; count_rows!($($variant)*)] = [$(Switch::$variant),*];

            /// The name used on the command line, in files and in ablation names.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Switch::$variant => stringify!($field),)*
                }
            }

            /// The name in configuration and ablation names: `best_worst` is `best-worst`.
            pub const fn dashed(self) -> &'static str {
                match self {
                    $(Switch::$variant => $dashed,)*
                }
            }

            /// Where it comes from.
            pub const fn origin(self) -> Origin {
                match self {
                    $(Switch::$variant => Origin::$origin,)*
                }
            }

            /// A few sentences on what it changes, with its formula: the app's tooltip and
            /// teaching panel.
            pub const fn teaching(self) -> &'static str {
                match self {
                    $(Switch::$variant => $teaching,)*
                }
            }
        }

        /// Which improvements are on. All off is classic ACO (SPEC §2); the paper's six on is
        /// DIACO. In files, a variant (a peer's, or the literal eq. 2) is left out when off, so
        /// files written before it existed stay as they were.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct Switches {
            $(
                $(#[doc = $doc])*
                pub $field: bool,
            )*
        }

        impl Switches {
            /// Every switch off: classic ACO.
            pub const NONE: Switches = Switches { $($field: false,)* };

            /// Whether `switch` is on.
            pub const fn get(&self, switch: Switch) -> bool {
                match switch {
                    $(Switch::$variant => self.$field,)*
                }
            }

            /// Turns `switch` on or off.
            pub fn set(&mut self, switch: Switch, on: bool) {
                match switch {
                    $(Switch::$variant => self.$field = on,)*
                }
            }
        }

        /// The algorithms `plan` and `compare` know by name: the three presets, one ablation
        /// per paper switch (`diaco` with that switch off), then one per switch `diaco+` adds
        /// (`diaco+` with that switch off).
        pub const ALGORITHM_NAMES: [&str; 3 + Switch::PAPER.len() + Switch::PLUS.len()] =
            ablation_names!([] [] $($origin $dashed,)*);
    };
}

/// The number of rows given.
macro_rules! count_rows {
    () => { 0 };
    ($first:ident $($rest:ident)*) => { 1 + count_rows!($($rest)*) };
}

/// `["aco", "diaco", "diaco+", diaco-no-… of the paper's rows, diaco+-no-… of ours]`, walking
/// the rows' origins and dashed names in table order.
macro_rules! ablation_names {
    ([$($paper:expr,)*] [$($ours:expr,)*]) => {
        ["aco", "diaco", "diaco+", $($paper,)* $($ours,)*]
    };
    ([$($paper:expr,)*] [$($ours:expr,)*] Paper $dashed:literal, $($rest:tt)*) => {
        ablation_names!([$($paper,)* concat!("diaco-no-", $dashed),] [$($ours,)*] $($rest)*)
    };
    ([$($paper:expr,)*] [$($ours:expr,)*] Ours $dashed:literal, $($rest:tt)*) => {
        ablation_names!([$($paper,)*] [$($ours,)* concat!("diaco+-no-", $dashed),] $($rest)*)
    };
    ([$($paper:expr,)*] [$($ours:expr,)*] $other:ident $dashed:literal, $($rest:tt)*) => {
        ablation_names!([$($paper,)*] [$($ours,)*] $($rest)*)
    };
}

impl Switch {
    /// The paper's six switches (the faithful `diaco` preset).
    pub const PAPER: [Switch; Self::count(&[Origin::Paper])] = Self::with_origin(&[Origin::Paper]);

    /// Our switches that `diaco+` adds to the paper's six (see "Large maps" in
    /// docs/planners.md for what each buys on which maps); each has its ablation
    /// `diaco+-no-NAME`.
    pub const PLUS: [Switch; Self::count(&[Origin::Ours])] = Self::with_origin(&[Origin::Ours]);

    /// The variants other colonies have and the literal eq. 2 (none of them in a preset).
    pub const VARIANTS: [Switch; Self::count(&[Origin::EqTwo, Origin::Peers])] =
        Self::with_origin(&[Origin::EqTwo, Origin::Peers]);

    /// How many switches come from one of `origins`.
    const fn count(origins: &[Origin]) -> usize {
        let mut count = 0;
        let mut i = 0;
        while i < Self::ALL.len() {
            if Self::ALL[i].comes_from_one_of(origins) {
                count += 1;
            }
            i += 1;
        }
        count
    }

    /// The switches that come from one of `origins`, in [`Switch::ALL`] order.
    const fn with_origin<const N: usize>(origins: &[Origin]) -> [Switch; N] {
        let mut out = [Switch::Init; N];
        let (mut i, mut j) = (0, 0);
        while i < Self::ALL.len() {
            if Self::ALL[i].comes_from_one_of(origins) {
                out[j] = Self::ALL[i];
                j += 1;
            }
            i += 1;
        }
        assert!(j == N, "the length is the count");
        out
    }

    /// Whether it comes from one of `origins`.
    const fn comes_from_one_of(self, origins: &[Origin]) -> bool {
        let mut i = 0;
        while i < origins.len() {
            if origins[i] as u8 == self.origin() as u8 {
                return true;
            }
            i += 1;
        }
        false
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

/// Every switch by name in [`Switch::ALL`] order, a variant only when it is on.
impl Serialize for Switches {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let written = |switch: Switch| self.get(switch) || !Switch::VARIANTS.contains(&switch);
        let count = Switch::ALL.into_iter().filter(|&s| written(s)).count();
        let mut fields = serializer.serialize_struct("Switches", count)?;
        for switch in Switch::ALL {
            if written(switch) {
                fields.serialize_field(switch.name(), &self.get(switch))?;
            } else {
                fields.skip_field(switch.name())?;
            }
        }
        fields.end()
    }
}

impl Switches {
    /// Exactly the listed switches on.
    pub fn only(list: &[Switch]) -> Self {
        let mut switches = Self::NONE;
        for &switch in list {
            switches.set(switch, true);
        }
        switches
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

switch_table! {
    /// §3.1 non-uniform initial pheromone.
    Init, init, "init", Paper,
        "Non-uniform initial pheromone (paper §3.1, eq. 4):\nτ_j(0) = τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG).\nOn Liu 2017 the distance factor d_SG/(d_Sj + d_jG) spans only 0.71–1 and the obstacle factor N_exit/8 0.125–1, so the τ(0) picture mostly shows the obstacles. On its own it does little for classic ACO (gap to A* 29.3 % against 30.0 %, 20 seeds): ACO does not wander for want of a start, it wanders because η = 1/d_ij ignores the goal — see `heuristic`.";
    /// §3.2 goal-aware heuristic.
    Heuristic, heuristic, "heuristic", Paper,
        "Goal-aware heuristic (paper §3.1, eq. 5). The classic η = 1/d_ij only prefers short steps, and with β = 7 a diagonal step is (1/√2)^7 ≈ 0.088 times, about 11× less, likely than a straight one: classic ACO's best paths are staircases (on Liu 2017 over seeds 1–20 its best is 38.00 = 19 + 19 straight steps at the shortest, 39.49 on average; the run on screen shows its own). DIACO's η also looks at the goal:\nη_ij = 1 / (ω1·d_ij + ω2·d_jG).\nOn its own it cuts classic ACO's gap to A* from 30.0 % to 7.9 % (Liu 2017, 20 seeds).";
    /// §3.3 decreasing heuristic factor β(k).
    BetaDecay, beta_decay, "beta-decay", Paper,
        "Decreasing heuristic factor (paper §3.1, eq. 6). Early on the heuristic leads; later the pheromone the colony has learnt does:\nβ(k) = β0 · (1 − ξ·k/K).";
    /// §3.4 obstacle-aware deposit.
    Deposit, deposit, "deposit", Paper,
        "Obstacle-aware deposit (paper §3.1, eq. 7). Cells with many obstacle neighbours get less pheromone, pulling paths off walls and corners:\nΔτ_j = (Q/L_k) · (1 − μ·n_obs(j)/8).\nThe paper's deposit (eq. 2) is a local update made while walking, so later ants of the same iteration already smell it; ours collects every deposit and applies it once per iteration, with eq. 3 (SPEC §2).";
    /// §3.5 best/worst global update with a growing gain and the τ_min floor.
    BestWorst, best_worst, "best-worst", Paper,
        "Best/worst update with a growing gain (paper §3.1, eq. 8). After evaporation the iteration's best path is rewarded and its worst path punished, more and more as the run goes on:\nλ(k) = λ0 + (λ1 − λ0)·k/(K−1), then τ ≥ τ_min.\nOur tuned DIACO uses λ0 = 0.5 → λ1 = 10 (the SPEC's 0.1 → 1.0): close to elitist, τ on the best path reaches about 60. Of the paper's six it is the one that lets classic ACO settle: compare the stable column of aco+best-worst with aco's in the statistics table.";
    /// §3.6 pheromone diffusion guided by the potential field.
    Diffusion, diffusion, "diffusion", Paper,
        "Pheromone diffusion guided by a potential field (paper §3.2, eqs. 9–18). What an ant leaves at a cell also spreads into a fan of cells toward the goal (eqs. 9–11), split along the attractive/repulsive force (eqs. 12–15; the combined rule is eq. 16, the trigger threshold eq. 18), so neighbouring good cells learn too. View ▸ Diffusion fan of the hovered cell draws it. In our reading deposits, and so diffusion, act once per iteration after every ant has walked: the paper's reason (“the next ant can quickly get the pheromone”) cannot act within an iteration. On its own it makes classic ACO worse (gap 38.7 % against 30.0 %): it spreads the deposits of bad paths too.";
    /// §3.7 (ours) path straightening before the deposit.
    Straighten, straighten, "straighten", Ours,
        "Path straightening (ours, after Liu 2017; not in the paper). Before depositing, each ant's path is shortened by jumping to the furthest later cell that is a legal neighbour.";
    /// §2 / §3.7 (ours) `dead_end = backtrack`: a stuck ant steps back instead of dying.
    Backtrack, backtrack, "backtrack", Ours,
        "Backtracking (ours; not in the paper). An ant in a dead end steps back and marks the cell dead instead of dying, so fewer ants are lost in traps.";
    /// (ours) obstacle-aware distances: `d_jG`, `d_Sj` and `d_SG` are shortest legal path
    /// lengths (one Dijkstra from the goal and one from the start) instead of straight lines.
    Geodesic, geodesic, "geodesic", Ours,
        "Obstacle-aware distances (ours, as in A*-guided ant colonies). d_jG, d_Sj and d_SG in the heuristic and in τ(0) are the lengths of the shortest legal paths (one Dijkstra from G, one from S), not straight lines, so walls no longer hide the way round them. Cells that cannot reach G are never entered.";
    /// (ours) the progress heuristic `η_ij = exp(−κ·(d_ij + h_j − h_i))`, whose contrast
    /// between neighbours does not fade with the distance to the goal.
    Progress, progress, "progress", Ours,
        "Progress heuristic (ours). η_ij = exp(−κ·(d_ij + h_j − h_i)) scores a step by what it costs beyond the progress it makes toward G (h: distance to G). DIACO's 1/(ω1·d_ij + ω2·d_jG) differs by well under 1 % between neighbours 200 cells from G; this one keeps the same contrast everywhere.";
    /// (ours) dead-end filling before the ants start: cells no shortest path uses are walls.
    FillDeadEnds, fill_dead_ends, "fill-dead-ends", Ours,
        "Dead-end filling (ours, after the maze-solving method). Before the ants start, every cell whose neighbours stay one move apart without it is made a wall, again and again: pockets and dead-end corridors fill up, and no shortest path gets longer.";
    /// (ours) MAX–MIN bounds on the pheromone (Stützle and Hoos 2000).
    MaxMin, max_min, "max-min", OursAlone,
        "MAX–MIN bounds (ours, after Stützle & Hoos 2000). τ stays between τ_min = ratio·τ_max and τ_max = (1 + λ)·m·Q/(ρ·L_best), so no cell is ruled out and none runs away.";
    /// (ours) a step limit of `s·L_SG` per ant (`L_SG` the obstacle-aware S–G distance)
    /// instead of `W·H`.
    StepBudget, step_budget, "step-budget", Ours,
        "Step budget (ours). An ant may take s·L_SG steps (L_SG the obstacle-aware S–G distance) instead of W·H, so lost ants stop early on large maps.";
    /// (ours) stop once the best path has not improved for `patience` iterations.
    EarlyStop, early_stop, "early-stop", Ours,
        "Early stop (ours). The run ends once the best path has not become shorter for `patience` iterations.";
    /// (a peer's) loop erasing instead of the taboo list: an ant may step onto any legal
    /// neighbour, and stepping back onto its own path cuts the loop out (vss2sn's grid ACO).
    LoopErase, loop_erase, "loop-erase", Peers,
        "Loop erasing (a peer's: vss2sn's grid ACO). No taboo list: an ant may step onto any legal neighbour, and when it steps back onto its own path the loop since that cell is cut out. Its ants never die in a dead end (they walk back out), but a lost one wanders until its step limit.";
    /// (the paper's eq. 2 read literally) each ant's deposit is laid as soon as it arrives,
    /// so the later ants of the same iteration smell it; the ants then walk one after another.
    LocalUpdate, local_update, "local-update", EqTwo,
        "Local update (the paper's eq. 2 read literally). Each ant lays Δτ_j = Q/L_k as soon as it arrives, so the later ants of the same iteration already smell it; evaporation (eq. 3) still acts once per iteration on the pheromone it began with. What it costs: the ants of an iteration walk one after another, so large maps lose their parallel ants.";
    /// (a peer's) pheromone on the directed moves `i → j` instead of on the cells
    /// (ros_motion_planning's ACO): τ_ij, eight per cell.
    EdgePheromone, edge_pheromone, "edge-pheromone", Peers,
        "Edge pheromone (a peer's: ros_motion_planning's ACO). Pheromone lies on the moves i → j (eight per cell) instead of on the cells: eq. 1 reads τ_ij, the deposit goes on the moves of the path, and a cell's τ on the heat map is the most any move into it carries. Diffusion spreads onto every move into a cell it reaches.";
    /// (the literature's) elitist ants: the best path so far gets `e·Q/L_bs` each iteration
    /// (Dorigo, Maniezzo & Colorni 1996).
    Elitist, elitist, "elitist", Peers,
        "Elitist ants (Dorigo, Maniezzo & Colorni 1996, the Ant System's elitist strategy). Besides the iteration's ants, e = 5 elitist ants walk the best path found so far, this iteration's included: every iteration its cells (or moves) get\nΔτ_j += e·Q/L_bs\nbefore evaporation (eq. 3). The colony keeps returning to its best path; unlike best-worst, nothing is punished and the reward does not grow with k.";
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
