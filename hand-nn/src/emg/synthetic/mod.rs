//! A physiologically grounded generator of surface EMG and thumb fingertip
//! force for the four grasps of the source study (power grasp, two-finger
//! pinch, three-finger pinch, lateral pinch).
//!
//! Four forearm muscles ([`MUSCLES`]: FPL, FDS, FDP, EDC) each hold a
//! motor-unit pool after Fuglevand, Winter & Patla (1993)
//! ([`motor_unit_pool`]). A force controller drives flexor pollicis longus so
//! that the thumb fingertip force follows a trapezoidal target
//! ([`TaskProfile`]); the other muscles follow a grasp-specific synergy
//! ([`Grasp::synergy`]). Twitches of the FPL units, with the force–frequency
//! non-linearity, sum into the force, delayed by the electromechanical delay;
//! the action potentials of all units ([`muap`]) sum into C electrodes
//! around the forearm; noise is added at a chosen SNR ([`generator`]).
//! The output [`SyntheticRecording`] feeds [`crate::emg::process_batch`],
//! [`crate::emg::EmgStream`] and [`crate::train`] directly.
//!
//! # Parameters and their sources
//!
//! | parameter | default | source |
//! | --- | --- | --- |
//! | units per muscle n | 120 | Fuglevand et al. 1993 |
//! | recruitment range RR | 30 (last unit at RR/E_max = 64 % of E_max) | Fuglevand et al. 1993 |
//! | twitch force range RP | 100 | Fuglevand et al. 1993 |
//! | longest contraction time T_L, range RT | 90 ms, 3 | Fuglevand et al. 1993 |
//! | minimum firing rate MFR, gain g_e | 8 Hz, 1 Hz per excitation unit | Fuglevand et al. 1993 |
//! | peak rates PFR_1, PFRD | 35 Hz, 10 Hz (35 → 25 Hz) | Fuglevand et al. 1993 |
//! | ISI coefficient of variation | 0.2 (Gaussian, truncated at ±3σ) | Fuglevand et al. 1993 |
//! | twitch, force–frequency gain | P·t/T·e^{1−t/T}; S(x) = 1 − e^{−2x³}, knee x = 0.4 | Fuglevand et al. 1993 |
//! | MUAP shape | 1st-order Hermite–Rodriguez | Lo Conte et al. 1994 |
//! | MUAP amplitude | 3 mV·(P/RP)·e^{−d/6 mm} | our choice (amplitude ∝ innervation number) |
//! | MUAP width | 1.2 ms + 0.12 ms/mm·d | our choice (tissue low-pass; 10–40 ms duration) |
//! | forearm radius | 40 mm | 25 cm circumference under a Myo |
//! | channels | 8, evenly spaced | Myo armband |
//! | simulation / output rate | 1 kHz / 1 kHz or 200 Hz | source study (1 kHz) / Myo data (200 Hz) |
//! | anti-alias filter | 8th-order Butterworth at 0.8·fs_out/2 | [`decimation`] |
//! | MVC thumb force | 40 N | adult tip-pinch strength ≈ 35–60 N |
//! | plateau forces | power 20 %, two-finger 10 %, three-finger 12.5 %, lateral 15 % MVC | our choice, inside the study's 0–10 N sensor range |
//! | profile | 1 s rest, 1 s ramps, 3 s holds at [1, 0.5, 0.75]·plateau | the study's approach–grasp–hold–release cycles |
//! | electromechanical delay | 40 ms | reported 30–100 ms |
//! | controller | feed-forward F̄⁻¹ + integral, k_i = 2/s | our choice |
//! | EMG SNR, force noise | 20 dB, 0.02 N | our choice |
//!
//! # Limitations
//!
//! One pool description for all four muscles; no fatigue, no
//! potentiation, no crosstalk beyond the volume conductor's attenuation,
//! no MUAP propagation along the fibres (a single stationary wave per
//! unit and electrode), spikes on the simulation grid (1 ms at 1 kHz), no
//! int8 quantisation of the Myo.

pub mod decimation;
pub mod generator;
pub mod grasp;
pub mod motor_unit_pool;
pub mod muap;
pub mod muscles;
pub mod normal;
pub mod profile;
pub mod twitch;

pub use decimation::{butterworth_lowpass_sections, decimate};
pub use generator::{generate, generate_open_loop, SyntheticConfig, SyntheticRecording};
pub use grasp::Grasp;
pub use motor_unit_pool::{force_frequency_gain, MotorUnitPool, PoolParams};
pub use muap::{hermite_rodriguez, MuapParams};
pub use muscles::{Muscle, FORCE_MUSCLE, MUSCLES, N_MUSCLES};
pub use profile::{Hold, TaskProfile};
pub use twitch::TwitchFilter;
