//! Which versions a history keeps: one policy, one grammar, for every persistent build.

use crate::OptionError;

/// Which versions a history keeps. Versions in between are rebuilt on demand by replaying the
/// recorded steps (deterministic), so every step stays reachable.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Retention {
    /// Keep only the final version (and the first): the fastest build.
    None,
    /// Keep every `k`-th version (`Every(1)`: every version, O(1) access to each).
    Every(std::num::NonZeroUsize),
}

impl std::str::FromStr for Retention {
    type Err = OptionError;
    /// `full`, `none` or `every:K`, `K` a positive integer written in plain decimal (no sign, no
    /// leading zero): the one grammar the CLI, the WASM binding and the package accept.
    fn from_str(s: &str) -> Result<Self, OptionError> {
        let bad = || OptionError::word("history", s, "'full', 'none' or 'every:K' with K a positive integer");
        match s {
            "full" => Ok(Retention::FULL),
            "none" => Ok(Retention::None),
            _ => {
                let k = s.strip_prefix("every:").ok_or_else(bad)?;
                if k.is_empty() || k.starts_with('0') || !k.bytes().all(|b| b.is_ascii_digit()) {
                    return Err(bad());
                }
                k.parse::<std::num::NonZeroUsize>().map(Retention::Every).map_err(|_| bad())
            }
        }
    }
}

impl Retention {
    /// Every version.
    pub const FULL: Retention = Retention::Every(std::num::NonZeroUsize::MIN);

    /// Every `k`-th version.
    ///
    /// # Errors
    /// `k` = 0.
    pub fn every(k: usize) -> Result<Retention, OptionError> {
        std::num::NonZeroUsize::new(k)
            .map(Retention::Every)
            .ok_or_else(|| OptionError::range("every:K", k, "at least 1"))
    }

    /// Whether version `step` is kept.
    #[must_use]
    pub fn keeps(self, step: usize) -> bool {
        match self {
            Retention::None => false,
            Retention::Every(k) => step.is_multiple_of(k.get()),
        }
    }
}

#[cfg(test)]
mod tests {
    /// One grammar for the history option, the one every edge passes through.
    #[test]
    fn the_history_grammar() {
        use crate::Retention;
        assert_eq!("full".parse::<Retention>(), Ok(Retention::FULL));
        assert_eq!("none".parse::<Retention>(), Ok(Retention::None));
        assert_eq!("every:16".parse::<Retention>(), Retention::every(16));
        for bad in [
            "every:0",
            "every:+5",
            "every:05",
            "every:",
            "every:x",
            "every:-1",
            "every: 5",
            "every:99999999999999999999999",
            "Full",
            "",
        ] {
            let e = bad.parse::<Retention>().unwrap_err();
            assert!(e.to_string().contains(&format!("history '{bad}'")), "{bad}: {e}");
            assert!(e.word, "{bad}: a word the option does not take");
        }
        assert!(Retention::every(0).is_err());
    }
}
