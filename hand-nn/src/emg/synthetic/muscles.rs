//! The four forearm muscles under the armband and their places.
//!
//! Angles are around the forearm, 0 at the ventral (palmar) midline where
//! channel 0 of the armband sits, increasing towards the radius; depths are
//! the range over which the muscle's units are spread, below the skin.
//! Illustrative anatomy of the proximal third of the forearm (where a Myo is
//! worn), not a measured cross-section.

/// One muscle of the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Muscle {
    /// Anatomical name.
    pub name: &'static str,
    /// Angle of the centre of the muscle's territory, rad.
    pub angle_rad: f64,
    /// Shallowest and deepest unit, m below the skin.
    pub depth_m: (f64, f64),
}

/// Number of muscles of the model.
pub const N_MUSCLES: usize = 4;

/// Index of flexor pollicis longus, the muscle whose force is the thumb
/// fingertip force (the source study records it).
pub const FORCE_MUSCLE: usize = 0;

/// The muscles: FPL (thumb flexor, deep radial-ventral), FDS (superficial
/// ventral), FDP (deep ulnar-ventral), EDC (superficial dorsal, the
/// antagonist that co-contracts to stabilise the wrist).
pub const MUSCLES: [Muscle; N_MUSCLES] = [
    Muscle {
        name: "flexor pollicis longus",
        angle_rad: 0.8,
        depth_m: (0.010, 0.020),
    },
    Muscle {
        name: "flexor digitorum superficialis",
        angle_rad: 0.0,
        depth_m: (0.004, 0.012),
    },
    Muscle {
        name: "flexor digitorum profundus",
        angle_rad: -0.8,
        depth_m: (0.010, 0.022),
    },
    Muscle {
        name: "extensor digitorum communis",
        angle_rad: std::f64::consts::PI,
        depth_m: (0.004, 0.012),
    },
];
