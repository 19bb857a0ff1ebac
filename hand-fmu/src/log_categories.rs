//! The log categories of the FMU (declared in `<LogCategories>` of
//! `modelDescription.xml`) and which of them an instance sends to the
//! importer's logger.
//!
//! The rule, the same in FMI 2.0 and 3.0:
//! - after instantiation, and after `SetDebugLogging(loggingOn = false)`,
//!   the [`DEFAULT`] categories are on: rejected calls and caught panics
//!   (`logStatusError`, `logStatusFatal`) are always reported, as the
//!   Modelica Reference FMUs do, because an importer otherwise cannot learn
//!   why a call failed;
//! - `SetDebugLogging(loggingOn = true, nCategories = 0)` turns on every
//!   category except the per-call trace `logCalls` (one line per FMI call,
//!   some 2 000 per simulated second at 1 ms steps): the trace is on only
//!   when the importer names it;
//! - `SetDebugLogging(loggingOn = true, categories)` turns on exactly the
//!   named categories (an unknown name is an error, the selection then
//!   stays as it was).

/// A log category, one bit of a [`Selection`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Rejected calls and failed steps (status Error).
    StatusError,
    /// Caught panics (status Fatal).
    StatusFatal,
    /// One line per FMI call, named after the function (status OK).
    Calls,
}

/// Every category, in declaration order.
pub const ALL: [Category; 3] = [
    Category::StatusError,
    Category::StatusFatal,
    Category::Calls,
];

/// A set of categories: bit k set ⇔ [`ALL`]`[k]` is on.
pub type Selection = u32;

/// The categories on after instantiation: errors and fatal errors.
pub const DEFAULT: Selection = Category::StatusError.bit() | Category::StatusFatal.bit();

impl Category {
    /// The name in `modelDescription.xml` and in the logger callback.
    pub const fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    /// Its `description` in `modelDescription.xml`.
    pub const fn description(self) -> &'static str {
        match self {
            Category::StatusError => "rejected calls and failed steps",
            Category::StatusFatal => "caught panics",
            Category::Calls => "a trace of every FMI call (off unless named in SetDebugLogging)",
        }
    }

    /// Its bit in a [`Selection`].
    pub const fn bit(self) -> Selection {
        1 << self as u32
    }

    /// The category called `name`, if any.
    pub fn by_name(name: &str) -> Option<Self> {
        ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The selection `SetDebugLogging(logging_on, names)` makes (see the module
/// rule); errors name an unknown category.
pub fn select<'a>(
    logging_on: bool,
    names: impl IntoIterator<Item = &'a str>,
) -> Result<Selection, String> {
    let mut named = 0;
    let mut any = false;
    for name in names {
        any = true;
        named |= Category::by_name(name)
            .ok_or_else(|| {
                let known: Vec<&str> = ALL.iter().map(|c| c.name()).collect();
                format!("unknown log category `{name}` (this FMU has {known:?})")
            })?
            .bit();
    }
    Ok(match (logging_on, any) {
        (false, _) => DEFAULT,
        (true, false) => all_but_trace(),
        (true, true) => named,
    })
}

/// Every category but [`Category::Calls`].
fn all_but_trace() -> Selection {
    ALL.iter()
        .filter(|c| **c != Category::Calls)
        .fold(0, |s, c| s | c.bit())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trace_is_on_only_when_named() {
        let trace = Category::Calls.bit();
        assert_eq!(select(false, ["logCalls"]).unwrap(), DEFAULT);
        assert_eq!(select(true, []).unwrap() & trace, 0);
        assert_eq!(select(true, []).unwrap(), DEFAULT);
        assert_eq!(select(true, ["logCalls"]).unwrap(), trace);
        assert_eq!(
            select(true, ["logCalls", "logStatusError"]).unwrap(),
            trace | Category::StatusError.bit()
        );
        let err = select(true, ["logCalls", "logEverything"]).unwrap_err();
        assert!(err.contains("logEverything"), "{err}");
        for c in ALL {
            assert_eq!(Category::by_name(c.name()), Some(c));
        }
    }
}
