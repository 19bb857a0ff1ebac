//! The generic 22-sensor data glove: its sensor layout, its mapping onto
//! the built-in `seed_hand` and a nominal model of its sensors.

use crate::error::{check_len, check_slice, Result};

/// Names of the 22 sensors of the generic glove, in reading order
/// (CyberGlove-style: bend sensors over the joints, abduction sensors
/// between neighbouring fingers).
pub const GENERIC22_SENSORS: [&str; 22] = [
    "thumb_rotation",         // 0: thumb roll across the palm (opposition)
    "thumb_mcp",              // 1: thumb MCP flexion
    "thumb_ip",               // 2: thumb IP flexion
    "thumb_abduction",        // 3: thumb–index abduction
    "index_mcp",              // 4
    "index_pip",              // 5
    "index_dip",              // 6
    "middle_mcp",             // 7
    "middle_pip",             // 8
    "middle_dip",             // 9
    "index_middle_abduction", // 10
    "ring_mcp",               // 11
    "ring_pip",               // 12
    "ring_dip",               // 13
    "middle_ring_abduction",  // 14
    "little_mcp",             // 15
    "little_pip",             // 16
    "little_dip",             // 17
    "ring_little_abduction",  // 18
    "palm_arch",              // 19
    "wrist_flexion",          // 20
    "wrist_abduction",        // 21
];

/// Which glove sensors drive each robot coordinate, and with what share.
#[derive(Debug, Clone, PartialEq)]
pub struct GloveLayout {
    /// Sensor names in reading order (the reading's length).
    pub sensor_names: Vec<String>,
    /// Per robot coordinate j, the pairs (sensor s, weight w_js): the share
    /// of coordinate j's open→fist motion attributed to sensor s (the
    /// weights of a row sum to 1).
    pub rows: Vec<Vec<(usize, f64)>>,
}

impl GloveLayout {
    /// The generic 22-sensor glove ([`GENERIC22_SENSORS`]) on the built-in
    /// `seed_hand` (q0–q3 thumb_j1…j4, then j1…j4 of index, middle, ring,
    /// little; j1 is the finger's abduction, j2–j4 its MCP, PIP and DIP
    /// flexion):
    ///
    /// | coordinate | sensors (weight) |
    /// |---|---|
    /// | thumb_j1 (base abduction/rotation) | thumb_abduction 0.6, thumb_rotation 0.4 |
    /// | thumb_j2 (opposition flexion) | thumb_rotation 0.7, palm_arch 0.2, thumb_abduction 0.1 |
    /// | thumb_j3, thumb_j4 | thumb_mcp, thumb_ip |
    /// | index_j1 | index_middle_abduction |
    /// | middle_j1 | index_middle_abduction 0.5, middle_ring_abduction 0.5 |
    /// | ring_j1 | middle_ring_abduction |
    /// | little_j1 | ring_little_abduction |
    /// | finger j2, j3, j4 | the finger's MCP, PIP, DIP sensor |
    ///
    /// The wrist sensors (20, 21) drive nothing: the seed hand has no wrist.
    pub fn generic22_seed_hand() -> Self {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![
            vec![(3, 0.6), (0, 0.4)],
            vec![(0, 0.7), (19, 0.2), (3, 0.1)],
            vec![(1, 1.0)],
            vec![(2, 1.0)],
        ];
        // (abduction terms, MCP sensor) per finger; PIP and DIP follow MCP.
        let fingers: [(Vec<(usize, f64)>, usize); 4] = [
            (vec![(10, 1.0)], 4),
            (vec![(10, 0.5), (14, 0.5)], 7),
            (vec![(14, 1.0)], 11),
            (vec![(18, 1.0)], 15),
        ];
        for (abduction, mcp) in fingers {
            rows.push(abduction);
            rows.extend((0..3).map(|k| vec![(mcp + k, 1.0)]));
        }
        Self {
            sensor_names: GENERIC22_SENSORS.iter().map(|s| s.to_string()).collect(),
            rows,
        }
    }
}

/// The `seed_hand` posture the open-hand calibration reading stands for
/// (rad): thumb retroposed, fingers spread and slightly flexed.
pub fn seed_hand_open_posture() -> Vec<f64> {
    let mut q = vec![-0.35, 0.1, 0.05, 0.05];
    for spread in [-0.25, -0.05, 0.15, 0.25] {
        q.extend([spread, 0.05, 0.05, 0.05]);
    }
    q
}

/// The `seed_hand` posture the fist calibration reading stands for (rad):
/// thumb opposed and flexed, fingers adducted and closed.
pub fn seed_hand_fist_posture() -> Vec<f64> {
    let mut q = vec![0.35, 1.1, 0.9, 0.8];
    for _ in 0..4 {
        q.extend([0.0, 1.45, 1.5, 1.1]);
    }
    q
}

/// A nominal linear model of a glove's sensors: sensor s reads
/// x_s = offset_s + gain_s · θ_s raw units for the human joint angle θ_s
/// (rad) it spans, with nominal human open-hand and fist angles. It gives
/// the built-in calibration readings and, inverted, the raw units of the
/// synthetic traces.
#[derive(Debug, Clone, PartialEq)]
pub struct GloveSensorModel {
    /// Sensor names in reading order.
    pub sensor_names: Vec<String>,
    /// Raw units per radian of each sensor (negative when the raw value
    /// falls as the angle grows).
    pub gain: Vec<f64>,
    /// Raw reading at θ = 0.
    pub offset: Vec<f64>,
    /// Human joint angles of the open hand (rad).
    pub open_angles: Vec<f64>,
    /// Human joint angles of a fist (rad).
    pub fist_angles: Vec<f64>,
}

impl GloveSensorModel {
    /// A model of the generic 22-sensor glove ([`GENERIC22_SENSORS`]) with
    /// 8-bit raw readings (0–255): bend sensors about 100 raw units per
    /// radian (≈ 1.75 per degree) from an offset near 40, abduction sensors
    /// falling with spread (−120 per radian from about 200).
    pub fn generic22() -> Self {
        let mut gain = Vec::with_capacity(22);
        let mut offset = Vec::with_capacity(22);
        let mut open_angles = Vec::with_capacity(22);
        let mut fist_angles = Vec::with_capacity(22);
        for (s, name) in GENERIC22_SENSORS.iter().enumerate() {
            let spread = name.ends_with("abduction");
            let (g, o) = if spread {
                (-120.0, 200.0 - 3.0 * s as f64)
            } else {
                (100.0 + 2.0 * (s % 5) as f64, 40.0 + s as f64)
            };
            let (open, fist) = match *name {
                "thumb_rotation" => (0.0, 0.9),
                "thumb_mcp" | "thumb_ip" => (0.1, 0.9),
                "thumb_abduction" => (0.8, 0.2),
                "palm_arch" => (0.0, 0.4),
                "wrist_flexion" | "wrist_abduction" => (0.0, 0.0),
                n if n.ends_with("abduction") => (0.35, 0.02),
                n if n.ends_with("mcp") => (0.05, 1.5),
                n if n.ends_with("pip") => (0.05, 1.6),
                _ => (0.05, 1.2),
            };
            gain.push(g);
            offset.push(o);
            open_angles.push(open);
            fist_angles.push(fist);
        }
        Self {
            sensor_names: GENERIC22_SENSORS.iter().map(|s| s.to_string()).collect(),
            gain,
            offset,
            open_angles,
            fist_angles,
        }
    }

    /// Number of sensors.
    pub fn sensor_count(&self) -> usize {
        self.sensor_names.len()
    }

    /// The raw reading x_s = offset_s + gain_s θ_s of human angles θ into
    /// `reading`, without allocating.
    pub fn reading_into(&self, angles: &[f64], reading: &mut [f64]) -> Result<()> {
        check_slice("human joint angles", self.sensor_count(), angles)?;
        check_len("glove reading", self.sensor_count(), reading.len())?;
        for (s, x) in reading.iter_mut().enumerate() {
            *x = self.offset[s] + self.gain[s] * angles[s];
        }
        Ok(())
    }

    /// The nominal raw reading of the open hand.
    pub fn open_reading(&self) -> Vec<f64> {
        self.raw(&self.open_angles)
    }

    /// The nominal raw reading of a fist.
    pub fn fist_reading(&self) -> Vec<f64> {
        self.raw(&self.fist_angles)
    }

    fn raw(&self, angles: &[f64]) -> Vec<f64> {
        angles
            .iter()
            .enumerate()
            .map(|(s, &a)| self.offset[s] + self.gain[s] * a)
            .collect()
    }
}
