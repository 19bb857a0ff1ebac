//! The modes of the FMI co-simulation and model-exchange state machines.

/// Where an instance is in the FMI state machine. Co-simulation:
/// Instantiated → (EnterInitializationMode) InitializationMode →
/// (ExitInitializationMode) StepMode → (Terminate) Terminated. Model
/// exchange: … InitializationMode → (ExitInitializationMode) EventMode ⇄
/// ContinuousTimeMode (EnterContinuousTimeMode, EnterEventMode) →
/// (Terminate) Terminated. Any failed call moves to Error, from which only
/// getters, restoring an FMU state, Reset and FreeInstance lead on. Reset
/// returns to Instantiated.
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
    /// Model exchange: event iteration (NewDiscreteStates /
    /// UpdateDiscreteStates), inputs and tunable parameters may be set.
    EventMode,
    /// Model exchange: the importer integrates the continuous states
    /// (SetTime, SetContinuousStates, GetDerivatives, GetEventIndicators).
    ContinuousTimeMode,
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
            Mode::EventMode => 5,
            Mode::ContinuousTimeMode => 6,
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
            5 => Mode::EventMode,
            6 => Mode::ContinuousTimeMode,
            _ => return None,
        })
    }

    /// True where values may be read (not right after instantiation).
    pub fn can_get(self) -> bool {
        !matches!(self, Mode::Instantiated)
    }
}
