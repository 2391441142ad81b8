//! The vocabulary of an instance's life: its phase, what a failed call reports, and the
//! importer's logger as the instance calls it.

/// Where the instance is in the FMI life cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated (or reset): parameters and inputs may be set.
    Instantiated,
    /// Between entering and leaving initialisation mode.
    Initialization,
    /// Stepping (FMI 2.0 "slave initialized", FMI 3.0 step mode).
    Stepping,
    Terminated,
}

/// What a failed call reports: the message the FMU logs.
pub type Failure = String;

/// Where a log message comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Warning,
    Error,
}

impl Severity {
    /// The FMI status code (both versions) and the log category the description declares.
    pub fn status_and_category(self) -> (i32, &'static std::ffi::CStr) {
        match self {
            Severity::Warning => (1, c"logStatusWarning"),
            Severity::Error => (3, c"logStatusError"),
        }
    }
}

/// The importer's logger, wrapped by the version's exports.
pub type Logger = Box<dyn Fn(Severity, &str) + Send>;
