//! Terrain costs: every free cell has a traversal cost `c ∈ 1..=9` (1 plain floor), and a map
//! names the costs it uses with terrain classes (floor 1, grass 2, gravel 3, …): the table
//! of [`TerrainTable::default`], editable per map and saved with it.
//!
//! One cost rule is used everywhere: a move from cell i to cell j costs
//! `d_ij · (c_i + c_j) / 2` ([`move_cost`]), `d_ij` = 1 straight and √2 diagonal. With every
//! cost 1 that is `d_ij` exactly, so an all-floor map plans bit for bit as without costs.

use serde::{Deserialize, Serialize};

use super::error::MapError;

/// The cost of plain floor, and of every cell of a map without terrain.
pub const FLOOR_COST: u8 = 1;
/// The largest cost a cell may have (costs are written as one digit).
pub const MAX_COST: u8 = 9;
/// The most classes a table may have: one per cost.
pub const MAX_CLASSES: usize = MAX_COST as usize;
/// The longest class name, in characters.
pub const MAX_CLASS_NAME: usize = 32;

/// The cost of one move of length `step` (1 or √2, in cells) between cells of costs `from`
/// and `to`: `step · (c_from + c_to) / 2`. Every planner and every path metric uses it.
pub fn move_cost(step: f64, from: u8, to: u8) -> f64 {
    // Halving by a multiplication is exact (and what keeps unit costs bit for bit).
    step * (f64::from(u16::from(from) + u16::from(to)) * 0.5)
}

/// A named terrain with its cost.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainClass {
    /// The name shown in the app and in reports (`floor`, `grass`, …).
    pub name: String,
    /// Its cost, 1 to 9.
    pub cost: u8,
}

/// The terrain classes of a map: at most one class per cost, names unique. A cost no class
/// names is still a valid cell cost; reports call it `cost N`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "Vec<TerrainClass>", into = "Vec<TerrainClass>")]
pub struct TerrainTable {
    classes: Vec<TerrainClass>,
}

impl Default for TerrainTable {
    /// floor 1, grass 2, gravel 3, stairs 4, mud 5, swamp 7, water 9.
    fn default() -> Self {
        let classes = [
            ("floor", 1),
            ("grass", 2),
            ("gravel", 3),
            ("stairs", 4),
            ("mud", 5),
            ("swamp", 7),
            ("water", 9),
        ]
        .map(|(name, cost)| TerrainClass {
            name: name.to_owned(),
            cost,
        });
        Self {
            classes: classes.to_vec(),
        }
    }
}

impl TryFrom<Vec<TerrainClass>> for TerrainTable {
    type Error = MapError;

    fn try_from(classes: Vec<TerrainClass>) -> Result<Self, MapError> {
        Self::new(classes)
    }
}

impl From<TerrainTable> for Vec<TerrainClass> {
    fn from(table: TerrainTable) -> Self {
        table.classes
    }
}

impl TerrainTable {
    /// A table of `classes`, in the order given (the app's number keys follow it). Refuses
    /// more than [`MAX_CLASSES`] classes, costs outside 1–9, two classes of one cost, and
    /// empty, overlong or repeated names.
    pub fn new(classes: Vec<TerrainClass>) -> Result<Self, MapError> {
        let bad = |reason: String| Err(MapError::BadTerrain { reason });
        if classes.len() > MAX_CLASSES {
            return bad(format!(
                "{} terrain classes, at most {MAX_CLASSES} (one per cost)",
                classes.len()
            ));
        }
        for (index, class) in classes.iter().enumerate() {
            let name = class.name.trim();
            if name.is_empty() || class.name.chars().count() > MAX_CLASS_NAME {
                return bad(format!(
                    "terrain class {index}: the name must have 1 to {MAX_CLASS_NAME} characters"
                ));
            }
            if !(FLOOR_COST..=MAX_COST).contains(&class.cost) {
                return bad(format!(
                    "terrain class {:?}: cost {} is outside 1..={MAX_COST}",
                    class.name, class.cost
                ));
            }
            if let Some(earlier) = classes[..index].iter().find(|c| c.cost == class.cost) {
                return bad(format!(
                    "terrain classes {:?} and {:?} both have cost {}",
                    earlier.name, class.name, class.cost
                ));
            }
            if classes[..index].iter().any(|c| c.name == class.name) {
                return bad(format!("terrain class {:?} appears twice", class.name));
            }
        }
        Ok(Self { classes })
    }

    /// The classes, in table order.
    pub fn classes(&self) -> &[TerrainClass] {
        &self.classes
    }

    /// The class of cost `cost`, if the table names it.
    pub fn class_of(&self, cost: u8) -> Option<&TerrainClass> {
        self.classes.iter().find(|class| class.cost == cost)
    }

    /// The name of cost `cost`: its class's name, or `cost N` if no class has it.
    pub fn name_of(&self, cost: u8) -> String {
        self.class_of(cost)
            .map_or_else(|| format!("cost {cost}"), |class| class.name.clone())
    }

    /// The class called `name`, if any.
    pub fn by_name(&self, name: &str) -> Option<&TerrainClass> {
        self.classes.iter().find(|class| class.name == name)
    }
}

/// Checks a cell cost: 1 to [`MAX_COST`].
pub fn check_cost(cost: u8) -> Result<u8, MapError> {
    if (FLOOR_COST..=MAX_COST).contains(&cost) {
        Ok(cost)
    } else {
        Err(MapError::BadTerrain {
            reason: format!("cell cost {cost} is outside 1..={MAX_COST}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_costs_give_the_plain_step() {
        for step in [1.0, std::f64::consts::SQRT_2] {
            assert_eq!(move_cost(step, 1, 1).to_bits(), step.to_bits());
        }
        assert_eq!(move_cost(1.0, 1, 5), 3.0);
        assert_eq!(move_cost(2.0_f64.sqrt(), 9, 9), 9.0 * 2.0_f64.sqrt());
    }

    #[test]
    fn default_table_names_its_costs() {
        let table = TerrainTable::default();
        assert_eq!(table.name_of(1), "floor");
        assert_eq!(table.name_of(5), "mud");
        assert_eq!(table.name_of(6), "cost 6");
        assert_eq!(table.by_name("gravel").map(|c| c.cost), Some(3));
    }

    #[test]
    fn bad_tables_are_refused() {
        let class = |name: &str, cost| TerrainClass {
            name: name.to_owned(),
            cost,
        };
        assert!(TerrainTable::new(vec![class("a", 1), class("b", 1)]).is_err());
        assert!(TerrainTable::new(vec![class("a", 1), class("a", 2)]).is_err());
        assert!(TerrainTable::new(vec![class("a", 0)]).is_err());
        assert!(TerrainTable::new(vec![class("a", 10)]).is_err());
        assert!(TerrainTable::new(vec![class(" ", 2)]).is_err());
        assert!(TerrainTable::new(vec![class("ice", 6)]).is_ok());
        assert!(check_cost(0).is_err() && check_cost(9).is_ok());
    }
}
