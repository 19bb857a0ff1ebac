//! Per-recording normalisation of the network inputs from the recording's
//! own EMG (never its force), so that people with stronger or weaker
//! signals, or electrodes with other contact, meet the network in one unit.

use hand_check::InputError;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_count, check_finite, NnError, Result};

/// How a recording's input columns x_k are mapped to a common unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Normalisation {
    /// x* = (x − min x)/(max x − min x) over the recording's windows.
    MinMax,
    /// An unsupervised rest / maximal-contraction calibration: with the
    /// activity a_j = Σ_c RMS_{j,c} of each window, the rest windows R are
    /// the `rest_fraction` of lowest activity and the contraction windows
    /// M the `mvc_fraction` of highest activity; feature q of channel c is
    ///
    /// x*_{c,q} = (x_{c,q} − mean_R x_{c,q}) / g_q,
    /// g_q = (1/8) Σ_c' (mean_M x_{c',q} − mean_R x_{c',q}),
    ///
    /// each channel's rest level removed and one gain per feature shared by
    /// the channels (a channel the grip does not engage has a
    /// rest-to-contraction span near zero, which alone would blow it up),
    /// so the channels keep their relative amplitudes. Means over segments
    /// instead of extremes: single glitch windows do not set the unit.
    RestMvc {
        /// Share of windows taken as rest, in (0, 1).
        rest_fraction: f64,
        /// Share of windows taken as maximal contraction, in (0, 1).
        mvc_fraction: f64,
    },
}

/// x* = (x − offset_k)/span_k per column, span_k ≠ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnAffine {
    /// offset_k.
    pub offset: Vec<f64>,
    /// span_k.
    pub span: Vec<f64>,
}

impl ColumnAffine {
    /// Applies the map to one row `x` in place. Allocates nothing.
    pub fn apply_in_place(&self, x: &mut [f64]) -> Result<()> {
        check_count("normalised inputs", "columns", self.offset.len(), x.len())?;
        for ((v, o), s) in x.iter_mut().zip(&self.offset).zip(&self.span) {
            *v = (*v - o) / s;
        }
        Ok(())
    }

    /// Applies the map to every row of `x` ([`ColumnAffine::apply_in_place`]).
    pub fn apply(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count("normalised inputs", "columns", self.offset.len(), x.ncols())?;
        let mut y = x.transpose();
        for mut row in y.column_iter_mut() {
            self.apply_in_place(row.as_mut_slice())?;
        }
        Ok(y.transpose())
    }
}

/// `hi − lo`, or 1 where it is 0 (a constant column maps to 0).
fn span(lo: f64, hi: f64) -> f64 {
    if hi != lo {
        hi - lo
    } else {
        1.0
    }
}

/// Mean of column k of `x` over `rows`.
fn mean_over(x: &DMatrix<f64>, rows: &[usize], k: usize) -> f64 {
    rows.iter().map(|&i| x[(i, k)]).sum::<f64>() / rows.len() as f64
}

impl Normalisation {
    /// The default calibration: 10 % rest, 5 % maximal contraction.
    pub const REST_MVC: Self = Self::RestMvc {
        rest_fraction: 0.10,
        mvc_fraction: 0.05,
    };

    /// Checks the fractions.
    pub fn validate(&self) -> Result<()> {
        if let Self::RestMvc {
            rest_fraction,
            mvc_fraction,
        } = *self
        {
            let ok = |f: f64| f > 0.0 && f < 1.0;
            if !(ok(rest_fraction) && ok(mvc_fraction) && rest_fraction + mvc_fraction <= 1.0) {
                return Err(NnError::Input(InputError::InvalidParameter {
                    what: "rest/MVC calibration".into(),
                    reason: format!(
                        "fractions {rest_fraction} and {mvc_fraction} must lie in (0, 1) with a sum ≤ 1"
                    ),
                }));
            }
        }
        Ok(())
    }

    /// A short label: `min-max` or `rest/MVC 10 %/5 %`.
    pub fn label(&self) -> String {
        match self {
            Self::MinMax => "min-max".into(),
            Self::RestMvc {
                rest_fraction,
                mvc_fraction,
            } => format!(
                "rest/MVC {:.0} %/{:.0} %",
                100.0 * rest_fraction,
                100.0 * mvc_fraction
            ),
        }
    }

    /// Fits the map on the windows `x` (W × k, channel-major with
    /// `per_channel` features per channel) of one recording with their
    /// activity `activity` (length W).
    pub fn fit(
        &self,
        x: &DMatrix<f64>,
        per_channel: usize,
        activity: &[f64],
    ) -> Result<ColumnAffine> {
        self.validate()?;
        if per_channel == 0 || !x.ncols().is_multiple_of(per_channel) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "features per channel".into(),
                reason: format!("{per_channel} does not divide {} columns", x.ncols()),
            }));
        }
        check_count("window activity", "windows", x.nrows(), activity.len())?;
        check_finite("normalisation inputs", x.as_slice())?;
        check_finite("window activity", activity)?;
        if x.nrows() == 0 {
            return Err(NnError::InsufficientData {
                what: "input normalisation".into(),
                reason: "no windows".into(),
            });
        }
        let (offset, span) = match *self {
            Self::MinMax => x
                .column_iter()
                .map(|c| (c.min(), span(c.min(), c.max())))
                .unzip(),
            Self::RestMvc {
                rest_fraction,
                mvc_fraction,
            } => {
                let w = x.nrows();
                let mut order: Vec<usize> = (0..w).collect();
                order.sort_by(|&a, &b| activity[a].total_cmp(&activity[b]));
                let count = |f: f64| ((f * w as f64).round() as usize).clamp(1, w);
                let rest = &order[..count(rest_fraction)];
                let mvc = &order[w - count(mvc_fraction)..];
                let rest_mean: Vec<f64> = (0..x.ncols()).map(|k| mean_over(x, rest, k)).collect();
                let mvc_mean: Vec<f64> = (0..x.ncols()).map(|k| mean_over(x, mvc, k)).collect();
                let channels = x.ncols() / per_channel;
                let gain: Vec<f64> = (0..per_channel)
                    .map(|q| {
                        let sum: f64 = (0..channels)
                            .map(|c| mvc_mean[c * per_channel + q] - rest_mean[c * per_channel + q])
                            .sum();
                        span(0.0, sum / channels as f64)
                    })
                    .collect();
                let span = (0..x.ncols()).map(|k| gain[k % per_channel]).collect();
                (rest_mean, span)
            }
        };
        Ok(ColumnAffine { offset, span })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_mvc_removes_each_rest_level_and_shares_one_gain() {
        // 20 windows with activity j, 2 channels × 2 features:
        // (c0 q0) = 2j, (c0 q1) = 100 − j, (c1 q0) = 4j + 1, (c1 q1) = 7.
        let x = DMatrix::from_fn(20, 4, |j, k| {
            let j = j as f64;
            [2.0 * j, 100.0 - j, 4.0 * j + 1.0, 7.0][k]
        });
        let activity: Vec<f64> = (0..20).map(|j| j as f64).collect();
        let n = Normalisation::RestMvc {
            rest_fraction: 0.1,
            mvc_fraction: 0.1,
        };
        let a = n.fit(&x, 2, &activity).unwrap();
        // Rest windows 0, 1 (j̄ = 0.5), contraction windows 18, 19 (j̄ = 18.5).
        assert_eq!(a.offset, vec![1.0, 99.5, 3.0, 7.0]);
        // q0: spans 36 and 72, gain 54; q1: spans −18 and 0, gain −9.
        assert_eq!(a.span, vec![54.0, -9.0, 54.0, -9.0]);
        let y = a.apply(&x).unwrap();
        assert_eq!(y[(19, 2)], (77.0 - 3.0) / 54.0);
        assert_eq!(y[(5, 3)], 0.0);
        let m = Normalisation::MinMax.fit(&x, 2, &activity).unwrap();
        assert_eq!((m.offset[0], m.span[0]), (0.0, 38.0));
        assert_eq!(m.span[3], 1.0);
        assert!(Normalisation::RestMvc {
            rest_fraction: 0.0,
            mvc_fraction: 0.1
        }
        .validate()
        .is_err());
        assert!(n.fit(&x, 2, &activity[..3]).is_err());
        assert!(n.fit(&x, 3, &activity).is_err());
    }
}
