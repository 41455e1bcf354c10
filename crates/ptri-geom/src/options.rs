//! The one error of every option of every crate.

use std::fmt;

/// A word or value the library does not take for one of its options (a history policy, a light
/// rule, a format, a limit): which option, what was given, and what it takes. Every option of
/// every crate is parsed and checked in the core with this one error; the CLI, the WASM binding
/// and the package only translate it (a CLI flag, a JavaScript `TypeError` or `RangeError`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OptionError {
    /// The option, as the core names it (`history`, `light`, `format`, `max error`, ...).
    pub option: &'static str,
    /// What was given.
    pub value: String,
    /// What the option takes.
    pub expected: String,
    /// A word the option did not take (`TypeError` in JavaScript), rather than a value out of its
    /// range (`RangeError`).
    pub word: bool,
}

impl OptionError {
    /// An unknown word for `option`.
    pub fn word(option: &'static str, value: &str, expected: impl Into<String>) -> OptionError {
        OptionError { option, value: value.to_string(), expected: expected.into(), word: true }
    }

    /// A value out of `option`'s range.
    pub fn range(option: &'static str, value: impl fmt::Display, expected: impl Into<String>) -> OptionError {
        OptionError { option, value: value.to_string(), expected: expected.into(), word: false }
    }

    /// The message with the option called `name` (an edge's own name for it: `--dist`, `maxError`).
    #[must_use]
    pub fn named(&self, name: &str) -> String {
        if self.word {
            format!("{name} '{}': expected {}", self.value, self.expected)
        } else {
            format!("{name} {} must be {}", self.value, self.expected)
        }
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.named(self.option))
    }
}

impl std::error::Error for OptionError {}
