//! Settings: every planner, gait and simulation parameter described once by a [`Param`] (its
//! name, the values it allows, unit, help text and drag step, and a typed accessor), and the text
//! form of `--set NAME=VALUE`, with one reading of numbers, whole numbers and on/off switches and
//! the same words in every error. Validation, `--set`, the app's tooltips and its drag ranges
//! all read the descriptor tables (`plan::params::PLANNER_PARAMETERS`, `gait::GAIT_PARAMETERS`,
//! `sim::SIM_PARAMETERS`), so no range is written twice.

use std::ops::RangeInclusive;

/// A number (`0.25`, `-3`, `1e-3`).
pub fn number(value: &str) -> Result<f64, String> {
    value
        .trim()
        .parse::<f64>()
        .map_err(|_| format!("expected a number, found {value:?}"))
}

/// A non-negative whole number.
pub fn count(value: &str) -> Result<u64, String> {
    value
        .trim()
        .parse::<u64>()
        .map_err(|_| format!("expected a non-negative whole number, found {value:?}"))
}

/// A switch: `on`/`off`, `true`/`false`, `yes`/`no` or `1`/`0`, in any case.
pub fn switch(value: &str) -> Result<bool, String> {
    match value.trim().to_ascii_lowercase().as_str() {
        "true" | "on" | "yes" | "1" => Ok(true),
        "false" | "off" | "no" | "0" => Ok(false),
        _ => Err(format!("expected on or off, found {value:?}")),
    }
}

/// A real value as text: as written where that is short, else in scientific notation
/// (`1e300`, not three hundred digits).
fn real_text(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude == 0.0 || !value.is_finite() || (1e-4..1e15).contains(&magnitude) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

/// One end of a range of real values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The end itself is allowed.
    Closed(f64),
    /// The end itself is refused.
    Open(f64),
    /// No bound on this side.
    Unbounded,
}

/// The values a real parameter may take: finite and between its two ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The lower end.
    pub low: End,
    /// The upper end.
    pub high: End,
}

/// How far a drag field keeps off an open end.
const OPEN_END_INSET: f64 = 1e-6;

impl Bounds {
    /// `[low, high]`.
    pub const fn closed(low: f64, high: f64) -> Self {
        Self {
            low: End::Closed(low),
            high: End::Closed(high),
        }
    }

    /// `[low, ∞)`.
    pub const fn at_least(low: f64) -> Self {
        Self {
            low: End::Closed(low),
            high: End::Unbounded,
        }
    }

    /// `(low, ∞)`.
    pub const fn above(low: f64) -> Self {
        Self {
            low: End::Open(low),
            high: End::Unbounded,
        }
    }

    /// Whether `value` is finite and within both ends.
    pub fn contains(&self, value: f64) -> bool {
        let above = match self.low {
            End::Closed(low) => value >= low,
            End::Open(low) => value > low,
            End::Unbounded => true,
        };
        let below = match self.high {
            End::Closed(high) => value <= high,
            End::Open(high) => value < high,
            End::Unbounded => true,
        };
        value.is_finite() && above && below
    }

    /// The closed range a drag field may cover: open ends pulled in by a millionth, an
    /// unbounded end left infinite.
    pub fn drag_range(&self) -> RangeInclusive<f64> {
        let low = match self.low {
            End::Closed(low) => low,
            End::Open(low) => low + OPEN_END_INSET,
            End::Unbounded => f64::NEG_INFINITY,
        };
        let high = match self.high {
            End::Closed(high) => high,
            End::Open(high) => high - OPEN_END_INSET,
            End::Unbounded => f64::INFINITY,
        };
        low..=high
    }

    /// The range in interval notation: `[0, 20]`, `(0, 3600]`, `[0.001, ∞)`.
    pub fn interval(&self) -> String {
        let low = match self.low {
            End::Closed(low) => format!("[{low}"),
            End::Open(low) => format!("({low}"),
            End::Unbounded => "(−∞".to_owned(),
        };
        let high = match self.high {
            End::Closed(high) => format!("{high}]"),
            End::Open(high) => format!("{high})"),
            End::Unbounded => "∞)".to_owned(),
        };
        format!("{low}, {high}")
    }
}

/// What a parameter holds, how it is read and written, and which values it allows.
#[derive(Debug)]
pub enum Kind<P: 'static> {
    /// A real number within `bounds`.
    Real {
        /// Reads the value.
        get: fn(&P) -> f64,
        /// Writes the value (unchecked: validation comes after every setting).
        set: fn(&mut P, f64),
        /// The allowed values.
        bounds: Bounds,
        /// How far the app's drag field moves the value per point.
        drag_step: f64,
    },
    /// A whole number from `min` to `max`.
    Count {
        /// Reads the value (the one in use, where the field may be left to a default).
        get: fn(&P) -> usize,
        /// Writes the value (unchecked).
        set: fn(&mut P, usize),
        /// The smallest allowed value.
        min: usize,
        /// The largest allowed value.
        max: usize,
    },
    /// On or off.
    Switch {
        /// Reads the value.
        get: fn(&P) -> bool,
        /// Writes the value.
        set: fn(&mut P, bool),
    },
    /// One of a few named values (`-` and `_` are interchangeable in the text).
    Choice {
        /// The allowed names.
        names: &'static [&'static str],
        /// The current value's name (one of `names` unless the value is refused).
        get: fn(&P) -> String,
        /// Writes the value called `names[index]`.
        set: fn(&mut P, usize),
    },
}

/// One parameter of a parameter struct `P`: the one place its name, allowed values, unit, help
/// text and drag step are written down.
#[derive(Debug)]
pub struct Param<P: 'static> {
    /// The name `--set`, files and messages use.
    pub name: &'static str,
    /// The short name a panel shows (for the planners the symbol of the formulas).
    pub label: &'static str,
    /// The unit, empty where the value has none.
    pub unit: &'static str,
    /// What the parameter does, for the app's tooltip.
    pub help: &'static str,
    /// Its type, accessor and allowed values.
    pub kind: Kind<P>,
}

// By hand: a derive would ask the parameter struct itself to be `Copy`, which a table of
// accessors does not need.
impl<P> Clone for Kind<P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P> Copy for Kind<P> {}

impl<P> Clone for Param<P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P> Copy for Param<P> {}

impl<P> Param<P> {
    /// Whether the value in `params` is allowed.
    pub fn allows(&self, params: &P) -> bool {
        match self.kind {
            Kind::Real { get, bounds, .. } => bounds.contains(get(params)),
            Kind::Count { get, min, max, .. } => (min..=max).contains(&get(params)),
            Kind::Switch { .. } => true,
            Kind::Choice { names, get, .. } => names.contains(&get(params).as_str()),
        }
    }

    /// The value in `params` as text.
    pub fn value_text(&self, params: &P) -> String {
        match self.kind {
            Kind::Real { get, .. } => real_text(get(params)),
            Kind::Count { get, .. } => get(params).to_string(),
            Kind::Switch { get, .. } => if get(params) { "on" } else { "off" }.to_owned(),
            Kind::Choice { get, .. } => get(params),
        }
    }

    /// The allowed values in words: `[0.001, ∞) m`, `[1, 100]` (whole numbers),
    /// `in_place or blended`, `on or off`.
    pub fn allowed(&self) -> String {
        let values = match self.kind {
            Kind::Real { bounds, .. } => bounds.interval(),
            Kind::Count { min, max, .. } => format!("[{min}, {max}]"),
            Kind::Switch { .. } => "on or off".to_owned(),
            Kind::Choice { names, .. } => match names.split_last() {
                Some((last, [])) => (*last).to_owned(),
                Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
                None => String::new(),
            },
        };
        if self.unit.is_empty() {
            values
        } else {
            format!("{values} {}", self.unit)
        }
    }

    /// What a value of this parameter looks like as text: `a number`, `a non-negative whole
    /// number`, `on or off` or the names of the choices.
    pub fn value_words(&self) -> String {
        match self.kind {
            Kind::Real { .. } => "a number".to_owned(),
            Kind::Count { .. } => "a non-negative whole number".to_owned(),
            Kind::Switch { .. } | Kind::Choice { .. } => self.allowed(),
        }
    }

    /// How far the app's drag field moves the value per point (one for whole numbers).
    pub fn drag_step(&self) -> f64 {
        match self.kind {
            Kind::Real { drag_step, .. } => drag_step,
            _ => 1.0,
        }
    }

    /// Writes the value `text` into `params`, without the range check (validation comes after
    /// every setting, so their order never matters). The error says what was expected and what
    /// was found.
    pub fn set_text(&self, params: &mut P, text: &str) -> Result<(), String> {
        match self.kind {
            Kind::Real { set, .. } => set(params, number(text)?),
            Kind::Count { set, .. } => {
                let value = count(text)?;
                set(
                    params,
                    usize::try_from(value).map_err(|_| format!("{value} is too many"))?,
                );
            }
            Kind::Switch { set, .. } => set(params, switch(text)?),
            Kind::Choice { names, set, .. } => {
                let wanted = text.trim().replace('-', "_");
                let index = names
                    .iter()
                    .position(|name| *name == wanted)
                    .ok_or_else(|| format!("expected {}, found {text:?}", self.value_words()))?;
                set(params, index);
            }
        }
        Ok(())
    }

    /// The closed range of the app's drag field for a real or whole-number parameter: exactly
    /// what validation allows (an open end pulled in by a millionth). `None` for switches and
    /// choices. Every panel takes its ranges from here.
    pub fn drag_range(&self) -> Option<RangeInclusive<f64>> {
        match self.kind {
            Kind::Real { bounds, .. } => Some(bounds.drag_range()),
            Kind::Count { min, max, .. } => Some(min as f64..=max as f64),
            Kind::Switch { .. } | Kind::Choice { .. } => None,
        }
    }

    /// The app's tooltip: the name, the help text and the allowed values.
    pub fn tooltip(&self) -> String {
        format!("{}: {}\nAllowed: {}.", self.name, self.help, self.allowed())
    }

    /// The help of a command-line flag that sets this parameter: `what`, then the allowed
    /// values as the panel and the validation name them (`…; a whole number in [1, 10000]`).
    pub fn flag_help(&self, what: &str) -> String {
        format!("{what}; {}", self.expected())
    }

    /// What a value should be, in words: `a whole number in [1, 10000]`, `a number in
    /// [0, 20]`, `on or off`.
    pub fn expected(&self) -> String {
        match self.kind {
            Kind::Real { .. } => format!("a number in {}", self.allowed()),
            Kind::Count { .. } => format!("a whole number in {}", self.allowed()),
            Kind::Switch { .. } | Kind::Choice { .. } => self.allowed(),
        }
    }

    /// The whole number a command-line flag of this count parameter gives in `text`, checked
    /// against the parameter's range before anything is allocated or started: the error quotes
    /// the text (cut to 40 characters) and names the allowed values ([`Self::expected`]).
    pub fn count_value(&self, text: &str) -> Result<usize, String> {
        let in_range = match self.kind {
            Kind::Count { min, max, .. } => text
                .trim()
                .parse::<usize>()
                .ok()
                .filter(|value| (min..=max).contains(value)),
            _ => None,
        };
        in_range.ok_or_else(|| {
            let shown: String = text.chars().take(40).collect();
            let cut = if shown.len() < text.len() { "…" } else { "" };
            format!(
                "{} must be {}, found {shown:?}{cut}",
                self.name,
                self.expected()
            )
        })
    }
}

/// A [`Param`] row for the real field `$field` of the parameter struct (the name is the
/// field's name).
macro_rules! real_param {
    ($field:ident, label: $label:expr, unit: $unit:expr, bounds: $bounds:expr, step: $step:expr, help: $help:expr $(,)?) => {
        $crate::settings::Param {
            name: stringify!($field),
            label: $label,
            unit: $unit,
            help: $help,
            kind: $crate::settings::Kind::Real {
                get: |p| p.$field,
                set: |p, value| p.$field = value,
                bounds: $bounds,
                drag_step: $step,
            },
        }
    };
}
pub(crate) use real_param;

/// A [`Param`] row for the whole-number field `$field`, from `$min` to `$max`.
macro_rules! count_param {
    ($field:ident, label: $label:expr, unit: $unit:expr, min: $min:expr, max: $max:expr, help: $help:expr $(,)?) => {
        $crate::settings::Param {
            name: stringify!($field),
            label: $label,
            unit: $unit,
            help: $help,
            kind: $crate::settings::Kind::Count {
                get: |p| p.$field,
                set: |p, value| p.$field = value,
                min: $min,
                max: $max,
            },
        }
    };
}
pub(crate) use count_param;

/// A [`Param`] row for the on/off field `$field`.
macro_rules! switch_param {
    ($field:ident, label: $label:expr, help: $help:expr $(,)?) => {
        $crate::settings::Param {
            name: stringify!($field),
            label: $label,
            unit: "",
            help: $help,
            kind: $crate::settings::Kind::Switch {
                get: |p| p.$field,
                set: |p, value| p.$field = value,
            },
        }
    };
}
pub(crate) use switch_param;

/// A [`Param`] row for the field `$field` of an enum with unit variants: each variant and its
/// name, listed once (the names, `get`'s match and `set`'s order all come from the list, and
/// the compiler asks for every variant).
macro_rules! choice_param {
    ($field:ident, label: $label:expr, help: $help:expr, choices: [$($variant:path => $name:literal),+ $(,)?] $(,)?) => {
        $crate::settings::Param {
            name: stringify!($field),
            label: $label,
            unit: "",
            help: $help,
            kind: $crate::settings::Kind::Choice {
                names: &[$($name),+],
                get: |p| match p.$field { $($variant => $name,)+ }.to_owned(),
                set: |p, index| p.$field = [$($variant),+][index],
            },
        }
    };
}
pub(crate) use choice_param;

/// The parameter called `name` in `table`.
pub fn find<'t, P>(table: &'t [Param<P>], name: &str) -> Option<&'t Param<P>> {
    table.iter().find(|param| param.name == name)
}

/// The first parameter of `table` whose value in `params` is refused.
pub fn first_refused<'t, P>(table: &'t [Param<P>], params: &P) -> Option<&'t Param<P>> {
    table.iter().find(|param| !param.allows(params))
}

/// The names in `table`, in its order (for a table's `NAMES` constant).
pub const fn names_of<P, const N: usize>(table: &[Param<P>; N]) -> [&'static str; N] {
    let mut names = [""; N];
    let mut index = 0;
    while index < N {
        names[index] = table[index].name;
        index += 1;
    }
    names
}

/// The names in `table`, comma separated, a choice with its values: `turn (in_place|blended)`
/// (for `--set`'s help and for an unknown name's error).
pub fn names<P>(table: &[Param<P>]) -> String {
    table
        .iter()
        .map(|param| match param.kind {
            Kind::Choice { names, .. } => format!("{} ({})", param.name, names.join("|")),
            _ => param.name.to_owned(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_and_errors_quote_the_input() {
        assert_eq!(number(" 0.5 "), Ok(0.5));
        assert_eq!(count("7"), Ok(7));
        assert!(count("-1").is_err());
        assert_eq!(switch("ON"), Ok(true));
        assert_eq!(switch("0"), Ok(false));
        assert_eq!(
            switch("maybe"),
            Err("expected on or off, found \"maybe\"".to_owned())
        );
        assert!(number("x").unwrap_err().contains("\"x\""));
    }

    /// A count flag is read and checked in one step, with the range in the table's words.
    #[test]
    fn count_values_are_checked_against_their_row() {
        let seeds = crate::plan::batch::SEEDS;
        assert_eq!(seeds.count_value(" 20 "), Ok(20));
        assert_eq!(seeds.count_value("10000"), Ok(10_000));
        for refused in [
            "0",
            "10001",
            "-1",
            "NaN",
            "4294967296",
            "9223372036854775807",
            "1.5",
        ] {
            let error = seeds.count_value(refused).unwrap_err();
            assert_eq!(
                error,
                format!("seeds must be a whole number in [1, 10000], found {refused:?}")
            );
        }
        let huge = "9".repeat(100_000);
        let error = seeds.count_value(&huge).unwrap_err();
        assert!(error.len() < 120 && error.ends_with('…'), "{error}");
        assert_eq!(
            crate::plan::params::ANTS.flag_help("Ants"),
            "Ants; a whole number in [1, 10000]"
        );
    }

    #[test]
    fn bounds_allow_their_closed_ends_only() {
        let bounds = Bounds {
            low: End::Open(0.0),
            high: End::Closed(3600.0),
        };
        assert!(!bounds.contains(0.0) && bounds.contains(1e-9) && bounds.contains(3600.0));
        assert!(!bounds.contains(3600.1) && !bounds.contains(f64::NAN));
        assert_eq!(bounds.interval(), "(0, 3600]");
        assert_eq!(Bounds::at_least(0.001).interval(), "[0.001, ∞)");
        assert!(!Bounds::at_least(0.0).contains(f64::INFINITY));
        assert_eq!(*Bounds::above(0.0).drag_range().end(), f64::INFINITY);
        assert_eq!(real_text(1e300), "1e300");
        assert_eq!(real_text(-2.5), "-2.5");
    }

    /// Every drag range of every panel is exactly what validation allows: the descriptor allows
    /// its finite ends, and `validate` refuses the values just beyond them.
    #[test]
    fn every_panel_drag_range_equals_its_validation_range() {
        fn check<P: Clone>(table: &[Param<P>], defaults: &P, valid: impl Fn(&P) -> bool) {
            assert!(valid(defaults));
            for param in table {
                let Some(range) = param.drag_range() else {
                    continue;
                };
                let with = |value: f64| {
                    let mut params = defaults.clone();
                    let text = match param.kind {
                        Kind::Count { .. } => format!("{value:.0}"),
                        _ => value.to_string(),
                    };
                    param.set_text(&mut params, &text).unwrap();
                    params
                };
                for (end, outward) in [(*range.start(), -1.0), (*range.end(), 1.0)] {
                    if end.is_infinite() {
                        continue;
                    }
                    assert!(param.allows(&with(end)), "{} drag end {end}", param.name);
                    let beyond = match param.kind {
                        Kind::Count { .. } => end + outward,
                        _ => end + outward * 2.0 * OPEN_END_INSET * end.abs().max(1.0),
                    };
                    assert!(!valid(&with(beyond)), "{} at {beyond}", param.name);
                }
            }
        }
        check(
            &crate::plan::params::PLANNER_PARAMETERS,
            &crate::plan::params::Parameters::default(),
            |p| p.validate().is_ok(),
        );
        check(
            &crate::gait::GAIT_PARAMETERS,
            &crate::gait::GaitParams::default(),
            |p| p.validate().is_ok(),
        );
        check(
            &crate::sim::SIM_PARAMETERS,
            &crate::sim::SimConfig::default(),
            |p| p.validate().is_ok(),
        );
        check(&[crate::plan::batch::SEEDS], &20, |seeds| {
            crate::plan::batch::SEEDS.allows(seeds)
        });
        check(&[crate::plan::batch::JOBS], &2, |jobs| {
            crate::plan::batch::JOBS.allows(jobs)
        });
        check(
            &[crate::walk::TURN_DEG],
            &crate::gait::preset::STEERING_TURN_DEG,
            |turn_deg| crate::walk::TURN_DEG.allows(turn_deg),
        );
    }
}
