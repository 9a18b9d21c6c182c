//! Errors of the deployment and cell files: [`ConfigError`] names the file and holds a
//! [`ConfigProblem`]; a value that parses but breaks a rule is an [`InvalidValue`].
use std::fmt::Display;
use std::path::PathBuf;

use crate::CellError;

/// A configuration error: the file, and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{}: {problem}", path.display())]
pub struct ConfigError {
    /// The config file (`<config>` for text parsed without a file).
    pub path: PathBuf,
    /// What is wrong (boxed: errors stay small where they are passed up).
    #[source]
    pub problem: Box<ConfigProblem>,
}

/// What is wrong with a configuration file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigProblem {
    /// The file could not be read.
    #[error("cannot read it: {0}")]
    Read(#[source] std::io::Error),
    /// Malformed TOML, an unknown or missing key, a value of the wrong type (the TOML
    /// error gives line, column and key).
    #[error("{0}")]
    Toml(#[source] toml::de::Error),
    /// A value breaks a rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The cell file the deployment names is bad.
    #[error("cell: {0}")]
    Cell(#[source] CellError),
    /// A service's binary is missing.
    #[error("service `{service}`: binary {} does not exist", binary.display())]
    MissingBinary {
        /// The service.
        service: String,
        /// Where its binary was looked for.
        binary: PathBuf,
    },
    /// iceoryx2 refused the domain settings.
    #[error("iceoryx2 settings: {0}")]
    Iceoryx(#[source] pingrip_runtime::RuntimeError),
}

/// A value that parses but breaks a rule: its key as written in the file
/// (`jobs.max-seconds`, `service \`x\`.nice`), the value, and the rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = {value}: {rule}")]
pub struct InvalidValue {
    /// Dotted key, scoped by its section or service.
    pub key: String,
    /// The value as given.
    pub value: String,
    /// The rule it breaks ("must be >= 1").
    pub rule: String,
}

impl InvalidValue {
    /// `key = value: rule`.
    pub fn new(key: impl Into<String>, value: impl Display, rule: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// The same problem under a scope: `defaults` + `nice` gives `defaults.nice`.
    pub(crate) fn within(mut self, scope: &str) -> Self {
        self.key = format!("{scope}.{}", self.key);
        self
    }
}

/// An [`InvalidValue`] as an `Err`, for the validation helpers.
pub(crate) fn invalid<T>(
    key: impl Into<String>,
    value: impl Display,
    rule: impl Into<String>,
) -> Result<T, InvalidValue> {
    Err(InvalidValue::new(key, value, rule))
}
