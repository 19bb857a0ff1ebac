//! The report of [`run_current_grasp`](super::run_current_grasp) (the
//! `--json` form of `dexhand control current-grasp`, and what its tables
//! and PNG print) and the paper's figures it carries.

use serde::Serialize;

use super::published::{
    PUBLISHED_FORCE_LAW, PUBLISHED_SPEED_TABLE_CURRENT_MA, PUBLISHED_SPEED_TABLE_SPEED_DEG_S,
};

/// Which force/speed laws the loop uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CalibrationChoice {
    /// The paper's procedure repeated on the simulated finger (20 stall
    /// points → cubic F(C); no-load runs at 7–12 V → quadratic ω(C)).
    Plant,
    /// The paper's printed polynomials (they describe the paper's motor).
    Published,
}

/// The paper's figures printed beside ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperFigures {
    /// F_s(C) coefficients (mA → N), highest power first.
    pub force_law_ma: [f64; 4],
    /// Below this current, no contact (mA).
    pub no_contact_below_ma: f64,
    /// Initial-contact band (mA).
    pub initial_contact_ma: [f64; 2],
    /// Above this current the finger tightens (mA).
    pub tightening_above_ma: f64,
    /// Table 2: (V, mA, °/s).
    pub table_2: Vec<[f64; 3]>,
    /// What the paper claims for the angle model (no figure given).
    pub angle_claim: &'static str,
}

/// Our Table 2 row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoLoadSpeedRow {
    /// Drive voltage (V).
    pub voltage: f64,
    /// No-load current (mA).
    pub current_ma: f64,
    /// No-load speed (°/s).
    pub speed_deg_s: f64,
}

/// The report of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurrentGraspReport {
    /// Model name.
    pub model: String,
    /// Finger.
    pub finger: String,
    /// Driven coordinate.
    pub coordinate: String,
    /// Calibration used by the loop.
    pub calibration: CalibrationChoice,
    /// Target force F_d (N).
    pub target_force: f64,
    /// Target current C* = F⁻¹(F_d) (mA).
    pub target_current_ma: f64,
    /// Object stiffness (N/m), damping (N·s/m).
    pub stiffness: f64,
    /// Object damping (N·s/m).
    pub damping: f64,
    /// Object distance: fingertip arc (mm) and drive-joint travel (deg).
    pub object_distance_mm: f64,
    /// Drive-joint travel to the surface (deg).
    pub object_angle_deg: f64,
    /// Lever arm from the drive axis to the fingertip (mm).
    pub lever_arm_mm: f64,
    /// True first penetration time (s); null when never reached.
    pub true_contact_time: Option<f64>,
    /// Drive travel at the true contact (deg).
    pub true_contact_angle_deg: Option<f64>,
    /// The loop's contact onset (s).
    pub detected_onset_time: Option<f64>,
    /// The loop's confirmation time (s).
    pub detected_time: Option<f64>,
    /// The loop's ω(C)·T_d estimate at the onset (deg).
    pub estimated_contact_angle_deg: Option<f64>,
    /// (estimated − true) / true.
    pub angle_error: Option<f64>,
    /// Mean true force over the last 0.3 s before the release (N).
    pub held_force: Option<f64>,
    /// (held − F_d) / F_d.
    pub force_error: Option<f64>,
    /// Force the loop reads from its filtered current at the end of the hold (N).
    pub estimated_force: Option<f64>,
    /// Mean measured current during free closing after the warm-up (mA).
    pub free_current_ma: f64,
    /// Our dead zone: no force below it (mA).
    pub dead_zone_ma: f64,
    /// Our fitted F(C) coefficients (mA → N), highest power first.
    pub force_law_ma: [f64; 4],
    /// Our Table 2.
    pub table_2: Vec<NoLoadSpeedRow>,
    /// Times the loop entered Contact, Holding, Releasing (s).
    pub phase_times: PhaseTimes,
    /// The paper's figures.
    pub paper: PaperFigures,
}

/// When each phase began (s).
#[derive(Debug, Serialize, Default, Clone, Copy, PartialEq)]
pub struct PhaseTimes {
    /// Contact.
    pub contact: Option<f64>,
    /// Holding.
    pub holding: Option<f64>,
    /// Releasing.
    pub releasing: Option<f64>,
}

impl PaperFigures {
    /// Paper 003's figures: F_s(C), the current bands of its contact
    /// description, Table 2 (7–12 V) and its claim for the angle model.
    pub fn paper_003() -> Self {
        Self {
            force_law_ma: PUBLISHED_FORCE_LAW,
            no_contact_below_ma: 120.0,
            initial_contact_ma: [121.0, 182.0],
            tightening_above_ma: 431.0,
            table_2: (0..6)
                .map(|k| {
                    [
                        7.0 + k as f64,
                        PUBLISHED_SPEED_TABLE_CURRENT_MA[k],
                        PUBLISHED_SPEED_TABLE_SPEED_DEG_S[k],
                    ]
                })
                .collect(),
            angle_claim: "θ = ω_s(C)·T_d \"enables precise motion control\" (no accuracy figure)",
        }
    }
}
