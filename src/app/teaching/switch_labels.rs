//! How the app's teaching panel names the switches (each switch's text is its row of the
//! switch table, [`Switch::teaching`]; each parameter's formula and meaning is its
//! descriptor's help, `plan::params::PLANNER_PARAMETERS`).

use crate::plan::params::{Origin, Switch};

/// The switch's name as the panels show it: our switches (not in the paper) marked "(ours)",
/// the variants other colonies have "(peers)", the literal eq. 2 "(eq. 2)". What each switch
/// changes is its [`Switch::teaching`] text, from the switch table.
pub fn switch_label(switch: Switch) -> String {
    match switch.origin() {
        Origin::Paper => switch.name().to_owned(),
        Origin::EqTwo => format!("{} (eq. 2)", switch.name()),
        Origin::Peers => format!("{} (peers)", switch.name()),
        Origin::Ours | Origin::OursAlone => format!("{} (ours)", switch.name()),
    }
}
