//! The name of any configuration, by what it is: a preset or ablation by its own name, any
//! other switch set as the nearest preset plus or minus switches (`aco+best-worst`,
//! `diaco-no-init-no-deposit`), and classic ACO's heuristic when it is not `η = 1/d_ij`.

use super::parameters::{HeuristicKind, Parameters};
use super::switches::{ALGORITHM_NAMES, Switch, Switches, algorithm_switches, plus_switches};

/// The name of the switch set `switches`: a preset or ablation of [`ALGORITHM_NAMES`] by its
/// name; anything else as the preset (`aco`, `diaco`, `diaco+`) it differs least from, then
/// `-no-NAME` for each switch it lacks and `+NAME` for each it adds, in [`Switch::ALL`] order.
pub fn switches_name(switches: &Switches) -> String {
    if let Some(name) = ALGORITHM_NAMES
        .iter()
        .find(|name| algorithm_switches(name).is_ok_and(|s| s == *switches))
    {
        return (*name).to_owned();
    }
    let presets = [
        ("aco", Switches::NONE),
        ("diaco", Switches::only(&Switch::PAPER)),
        ("diaco+", plus_switches()),
    ];
    let differences = |base: &Switches| {
        Switch::ALL
            .into_iter()
            .filter(|&s| base.get(s) != switches.get(s))
            .count()
    };
    // The first of the presets with the fewest differences: `min_by_key` keeps the first.
    let (base_name, base) = presets
        .iter()
        .min_by_key(|(_, base)| differences(base))
        .copied()
        .unwrap_or(("aco", Switches::NONE));
    let mut name = base_name.to_owned();
    for switch in Switch::ALL {
        if base.get(switch) && !switches.get(switch) {
            name.push_str(&format!("-no-{}", switch.dashed()));
        }
    }
    for switch in Switch::ALL {
        if !base.get(switch) && switches.get(switch) {
            name.push_str(&format!("+{}", switch.dashed()));
        }
    }
    name
}

/// The name of the configuration `params` runs: [`switches_name`] of its switches, and
/// `(aco_heuristic=goal)` or `(aco_heuristic=weighted)` when the `heuristic` switch is off and
/// classic ACO's heuristic is not the paper's `η = 1/d_ij` (the MATLAB-style baseline is
/// `aco (aco_heuristic=goal)`).
pub fn configuration_name(params: &Parameters) -> String {
    let name = switches_name(&params.switches);
    match (params.switches.heuristic, params.aco_heuristic) {
        (false, HeuristicKind::Goal) => format!("{name} (aco_heuristic=goal)"),
        (false, HeuristicKind::Weighted) => format!("{name} (aco_heuristic=weighted)"),
        _ => name,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_algorithm_keeps_its_name() {
        for name in ALGORITHM_NAMES {
            assert_eq!(switches_name(&algorithm_switches(name).unwrap()), name);
        }
    }

    #[test]
    fn other_switch_sets_are_named_from_the_nearest_preset() {
        let mut switches = Switches::NONE;
        switches.best_worst = true;
        assert_eq!(switches_name(&switches), "aco+best-worst");
        switches.diffusion = true;
        assert_eq!(switches_name(&switches), "aco+best-worst+diffusion");
        let mut less_two = Switches::only(&Switch::PAPER);
        less_two.init = false;
        less_two.deposit = false;
        assert_eq!(switches_name(&less_two), "diaco-no-init-no-deposit");
        less_two.max_min = true;
        assert_eq!(switches_name(&less_two), "diaco-no-init-no-deposit+max-min");
        let mut plus = plus_switches();
        plus.max_min = true;
        assert_eq!(switches_name(&plus), "diaco++max-min");
    }

    #[test]
    fn the_matlab_baseline_says_its_heuristic() {
        let mut params = Parameters::for_algorithm("aco").unwrap();
        assert_eq!(configuration_name(&params), "aco");
        params.aco_heuristic = HeuristicKind::Goal;
        assert_eq!(configuration_name(&params), "aco (aco_heuristic=goal)");
        // With DIACO's heuristic on, classic ACO's choice is not used and not named.
        let mut diaco = Parameters::for_algorithm("diaco").unwrap();
        diaco.aco_heuristic = HeuristicKind::Goal;
        assert_eq!(configuration_name(&diaco), "diaco");
    }
}
