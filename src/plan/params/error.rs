//! Why a planner parameter set, a switch list or an algorithm name was refused.

/// Why a parameter set, a switch list or an algorithm name was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A parameter value outside its allowed range.
    #[error("parameter {name} = {value} is out of range: expected {expected}")]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// The refused value, as text.
        value: String,
        /// The allowed range in words.
        expected: String,
    },
    /// A `NAME=VALUE` whose name is not a parameter.
    #[error("unknown parameter {name:?} (known: {known})")]
    UnknownName {
        /// The name given.
        name: String,
        /// Every known name, comma separated.
        known: String,
    },
    /// A `NAME=VALUE` whose value does not parse as the parameter's type.
    #[error("parameter {name}: cannot use {value:?}, expected {expected}")]
    BadValue {
        /// The parameter's name.
        name: String,
        /// The refused value.
        value: String,
        /// What a value of this parameter looks like.
        expected: String,
    },
    /// A `NAME=VALUE` setting without the `=`.
    #[error("expected NAME=VALUE, found {0:?}")]
    MissingEquals(String),
    /// A switch name that does not exist.
    #[error("unknown switch {name:?} (known: {known}, or all / none)")]
    UnknownSwitch {
        /// The name given.
        name: String,
        /// Every switch name, comma separated.
        known: String,
    },
    /// An algorithm name that is neither a preset nor an ablation.
    #[error("unknown algorithm {name:?} (known: {known})")]
    UnknownAlgorithm {
        /// The name given.
        name: String,
        /// Every algorithm name, comma separated.
        known: String,
    },
}
