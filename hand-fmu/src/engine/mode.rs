//! The modes of the FMI co-simulation state machine.

/// Where an instance is in the FMI co-simulation state machine:
/// Instantiated → (EnterInitializationMode) InitializationMode →
/// (ExitInitializationMode) StepMode → (Terminate) Terminated; any failed
/// call moves to Error, from which only getters, restoring an FMU state,
/// Reset and FreeInstance lead on. Reset returns to Instantiated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation (or reset): parameters and inputs may be set.
    Instantiated,
    /// Between Enter- and ExitInitializationMode.
    InitializationMode,
    /// Stepping: inputs and tunable parameters may be set, DoStep runs.
    StepMode,
    /// After Terminate: only getters.
    Terminated,
    /// After a failed call.
    Error,
}

impl Mode {
    /// The byte stored in a serialized FMU state.
    pub fn to_byte(self) -> u8 {
        match self {
            Mode::Instantiated => 0,
            Mode::InitializationMode => 1,
            Mode::StepMode => 2,
            Mode::Terminated => 3,
            Mode::Error => 4,
        }
    }

    /// The mode of a serialized byte, `None` for an unknown byte.
    pub fn from_byte(byte: u8) -> Option<Self> {
        Some(match byte {
            0 => Mode::Instantiated,
            1 => Mode::InitializationMode,
            2 => Mode::StepMode,
            3 => Mode::Terminated,
            4 => Mode::Error,
            _ => return None,
        })
    }

    /// True where values may be read (not right after instantiation).
    pub fn can_get(self) -> bool {
        !matches!(self, Mode::Instantiated)
    }
}
