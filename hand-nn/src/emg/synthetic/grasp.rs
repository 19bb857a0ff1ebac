//! The four grasps of the source study and their task profiles.
//!
//! Each grasp has a plateau thumb fingertip force, as a fraction of the
//! maximal voluntary contraction (MVC) of flexor pollicis longus, and a
//! muscle synergy: the excitation of every muscle of [`super::MUSCLES`]
//! relative to the FPL drive. Both are our choices, documented here: the
//! study gives the grasps and a 0–10 N force sensor, but no levels or
//! muscle activities. The synergies follow the grasps' mechanics: the power
//! grasp flexes all fingers (FDS, FDP high) with wrist co-contraction (EDC);
//! the tip pinches use mostly the index (and middle) distal flexor (FDP);
//! the lateral pinch presses the thumb on the side of the index, so the
//! finger flexors work least and EDC stabilises the wrist.

use super::muscles::N_MUSCLES;

/// A grasp of the source study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Grasp {
    /// All fingers and the palm around the object (cup).
    PowerGrasp,
    /// Thumb tip against index tip.
    TwoFingerPinch,
    /// Thumb tip against index and middle tips.
    ThreeFingerPinch,
    /// Thumb pad against the side of the index (card, key).
    LateralPinch,
}

impl Grasp {
    /// The four grasps, in the order of the study's table.
    pub const ALL: [Grasp; 4] = [
        Grasp::PowerGrasp,
        Grasp::TwoFingerPinch,
        Grasp::ThreeFingerPinch,
        Grasp::LateralPinch,
    ];

    /// Name as in the study's table.
    pub fn name(self) -> &'static str {
        match self {
            Grasp::PowerGrasp => "power grasp",
            Grasp::TwoFingerPinch => "two-finger pinch",
            Grasp::ThreeFingerPinch => "three-finger pinch",
            Grasp::LateralPinch => "lateral pinch",
        }
    }

    /// Plateau force as a fraction of MVC: power 0.20, two-finger 0.10,
    /// three-finger 0.125, lateral 0.15 (8, 4, 5 and 6 N with the default
    /// 40 N MVC: inside the study's 0–10 N sensor range).
    pub fn plateau_fraction_mvc(self) -> f64 {
        match self {
            Grasp::PowerGrasp => 0.20,
            Grasp::TwoFingerPinch => 0.10,
            Grasp::ThreeFingerPinch => 0.125,
            Grasp::LateralPinch => 0.15,
        }
    }

    /// Excitation of [FPL, FDS, FDP, EDC] relative to the FPL drive:
    /// power [1, 0.9, 1, 0.5], two-finger [1, 0.25, 0.6, 0.2], three-finger
    /// [1, 0.5, 0.7, 0.25], lateral [1, 0.15, 0.3, 0.45].
    pub fn synergy(self) -> [f64; N_MUSCLES] {
        match self {
            Grasp::PowerGrasp => [1.0, 0.9, 1.0, 0.5],
            Grasp::TwoFingerPinch => [1.0, 0.25, 0.6, 0.2],
            Grasp::ThreeFingerPinch => [1.0, 0.5, 0.7, 0.25],
            Grasp::LateralPinch => [1.0, 0.15, 0.3, 0.45],
        }
    }
}

impl std::fmt::Display for Grasp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
