//! The linear map from raw glove sensor readings to robot joint targets.

use hand_kinematics::Model;

use super::layout::GloveLayout;
use crate::error::{check_len, check_slice, invalid, Result};

/// One sensor's contribution K_js (x_s − a_js) to robot coordinate j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorTerm {
    /// Index s of the glove sensor.
    pub sensor: usize,
    /// Gain K_js (rad per raw unit).
    pub gain: f64,
    /// Offset a_js (raw units).
    pub offset: f64,
}

/// What [`GloveMap::map`] did to keep the targets inside the joint limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MapReport {
    /// How many coordinates were clamped into their limits.
    pub clamped: usize,
    /// The first clamped coordinate, if any.
    pub first_clamped: Option<usize>,
}

/// Glove readings → robot joint targets, the linear map of paper 000,
/// y = K (x − a), one row per robot coordinate:
///
/// y_j = clamp( Σ_s K_js (x_s − a_js), lower_j, upper_j ),
///
/// where x is the raw reading of the glove's sensors. An ordinary joint has
/// one term (its own flexion sensor); composite motions such as the thumb's
/// flexion/abduction/opposition mix a few sensors (a sparse row). A row
/// without terms holds its coordinate at 0 (clamped into the limits).
///
/// ```
/// use hand_control::glove::{GloveMap, GloveSensorModel};
/// use hand_kinematics::builtin;
///
/// let model = builtin::seed_hand()?;
/// let map = GloveMap::seed_hand_glove22(&model)?;
/// let glove = GloveSensorModel::generic22();
/// let mut q = vec![0.0; model.nq()];
/// let report = map.map(&glove.fist_reading(), &mut q)?;
/// assert_eq!(report.clamped, 0);
/// assert!((q[5] - 1.45).abs() < 1e-12); // index_j2 of the fist posture
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GloveMap {
    sensor_count: usize,
    /// Terms of row j at `terms[row_starts[j]..row_starts[j + 1]]`.
    terms: Vec<SensorTerm>,
    row_starts: Vec<usize>,
    names: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl GloveMap {
    /// A map for `model` from a glove of `sensor_count` sensors with
    /// `rows[j]` the terms of coordinate j (one row per coordinate).
    ///
    /// Errors name the item: `glove map row q5 (index_j2) term 0` for a
    /// sensor index out of range or a gain/offset that is not finite.
    pub fn new(model: &Model, sensor_count: usize, rows: &[Vec<SensorTerm>]) -> Result<Self> {
        let coordinates = model.coordinates();
        check_len("glove map rows", coordinates.len(), rows.len())?;
        let names: Vec<String> = coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| format!("q{i} ({})", c.name))
            .collect();
        let mut terms = Vec::new();
        let mut row_starts = vec![0];
        for (j, row) in rows.iter().enumerate() {
            for (n, term) in row.iter().enumerate() {
                let what = || format!("glove map row {} term {n}", names[j]);
                if term.sensor >= sensor_count {
                    return Err(invalid(
                        what(),
                        format!(
                            "sensor {} does not exist (the glove has {sensor_count})",
                            term.sensor
                        ),
                    )
                    .into());
                }
                if !term.gain.is_finite() || !term.offset.is_finite() {
                    return Err(invalid(
                        what(),
                        format!(
                            "gain {} and offset {} must be finite",
                            term.gain, term.offset
                        ),
                    )
                    .into());
                }
                terms.push(*term);
            }
            row_starts.push(terms.len());
        }
        Ok(Self {
            sensor_count,
            terms,
            row_starts,
            names,
            lower: coordinates.iter().map(|c| c.limits.lower).collect(),
            upper: coordinates.iter().map(|c| c.limits.upper).collect(),
        })
    }

    /// Calibrates `layout` from two readings of the worn glove: the hand
    /// open (`open_reading`, robot posture `q_open`) and a fist
    /// (`fist_reading`, robot posture `q_fist`).
    ///
    /// For a term of weight w_js (the share of coordinate j's motion that
    /// sensor s carries; the weights of a row sum to 1)
    ///
    /// K_js = w_js (q_fist,j − q_open,j) / (x_fist,s − x_open,s),
    /// a_js = x_open,s − w_js q_open,j / K_js,
    ///
    /// so the map sends the open reading to `q_open` and the fist reading
    /// to `q_fist` (for one sensor: K = (q_fist − q_open)/(x_fist − x_open),
    /// a = x_open − q_open/K). Errors name the coordinate or sensor: a
    /// coordinate whose open and fist postures are equal, a sensor that
    /// reads the same in both, a row without sensors.
    pub fn calibrate(
        model: &Model,
        layout: &GloveLayout,
        open_reading: &[f64],
        fist_reading: &[f64],
        q_open: &[f64],
        q_fist: &[f64],
    ) -> Result<Self> {
        let sensor_count = layout.sensor_names.len();
        let nq = model.nq();
        check_len("glove layout rows", nq, layout.rows.len())?;
        check_slice("open reading", sensor_count, open_reading)?;
        check_slice("fist reading", sensor_count, fist_reading)?;
        check_slice("open posture", nq, q_open)?;
        check_slice("fist posture", nq, q_fist)?;
        let coordinates = model.coordinates();
        let mut rows = Vec::with_capacity(nq);
        for (j, layout_row) in layout.rows.iter().enumerate() {
            let name = format!("q{j} ({})", coordinates[j].name);
            if layout_row.is_empty() {
                return Err(invalid(format!("glove layout row {name}"), "has no sensor").into());
            }
            let span = q_fist[j] - q_open[j];
            if span == 0.0 {
                return Err(invalid(
                    format!("calibration of {name}"),
                    format!("open and fist postures are both {}", q_open[j]),
                )
                .into());
            }
            let mut row = Vec::with_capacity(layout_row.len());
            for &(sensor, weight) in layout_row {
                let Some(sensor_name) = layout.sensor_names.get(sensor) else {
                    return Err(invalid(
                        format!("glove layout row {name}"),
                        format!("sensor {sensor} does not exist (the glove has {sensor_count})"),
                    )
                    .into());
                };
                if !weight.is_finite() || weight == 0.0 {
                    return Err(invalid(
                        format!(
                            "glove layout row {name} weight of sensor {sensor} ({sensor_name})"
                        ),
                        format!("{weight} is not a finite non-zero share"),
                    )
                    .into());
                }
                let reading_span = fist_reading[sensor] - open_reading[sensor];
                if reading_span == 0.0 {
                    return Err(invalid(
                        format!("calibration of sensor {sensor} ({sensor_name}) for {name}"),
                        format!("open and fist readings are both {}", open_reading[sensor]),
                    )
                    .into());
                }
                let gain = weight * span / reading_span;
                row.push(SensorTerm {
                    sensor,
                    gain,
                    offset: open_reading[sensor] - weight * q_open[j] / gain,
                });
            }
            rows.push(row);
        }
        Self::new(model, sensor_count, &rows)
    }

    /// The built-in map of the generic 22-sensor glove
    /// ([`GloveLayout::generic22_seed_hand`]) onto the built-in `seed_hand`,
    /// calibrated from the nominal open and fist readings of
    /// [`super::GloveSensorModel::generic22`] and the postures
    /// [`super::seed_hand_open_posture`] / [`super::seed_hand_fist_posture`].
    pub fn seed_hand_glove22(model: &Model) -> Result<Self> {
        let glove = super::GloveSensorModel::generic22();
        Self::calibrate(
            model,
            &GloveLayout::generic22_seed_hand(),
            &glove.open_reading(),
            &glove.fist_reading(),
            &super::seed_hand_open_posture(),
            &super::seed_hand_fist_posture(),
        )
    }

    /// Maps a raw `reading` (one value per sensor) into the joint targets
    /// `q` (one per coordinate), clamped into the joint limits, without
    /// allocating. Errors name the item (`glove reading[7]` for a NaN).
    pub fn map(&self, reading: &[f64], q: &mut [f64]) -> Result<MapReport> {
        check_slice("glove reading", self.sensor_count, reading)?;
        check_len("glove joint targets", self.lower.len(), q.len())?;
        let mut report = MapReport::default();
        for (j, target) in q.iter_mut().enumerate() {
            let raw: f64 = self
                .row(j)
                .iter()
                .map(|term| term.gain * (reading[term.sensor] - term.offset))
                .sum();
            let clamped = raw.clamp(self.lower[j], self.upper[j]);
            if clamped != raw {
                report.clamped += 1;
                report.first_clamped.get_or_insert(j);
            }
            *target = clamped;
        }
        Ok(report)
    }

    /// The terms of coordinate j's row (empty when j is out of range).
    pub fn row(&self, j: usize) -> &[SensorTerm] {
        match (self.row_starts.get(j), self.row_starts.get(j + 1)) {
            (Some(&start), Some(&end)) => &self.terms[start..end],
            _ => &[],
        }
    }

    /// Number of glove sensors a reading holds.
    pub fn sensor_count(&self) -> usize {
        self.sensor_count
    }

    /// Number of robot coordinates (nq).
    pub fn coordinate_count(&self) -> usize {
        self.lower.len()
    }

    /// `q{j} ({name})` of coordinate j, as errors name it.
    pub fn coordinate_name(&self, j: usize) -> Option<&str> {
        self.names.get(j).map(String::as_str)
    }
}
