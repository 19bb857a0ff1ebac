//! The input-pipeline options of `fit` and `score`, mapped onto
//! `hand_nn::emg_force::PipelineSettings` (defaults: its `Default`).

use clap::{Args, ValueEnum};
use hand_nn::emg_force::{FeatureSet, Normalisation, PipelineSettings, LAG_CANDIDATES};

use crate::error::{CliError, CliResult};

/// How each recording's inputs are normalised (from its own EMG).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NormalisationArg {
    /// (x − min)/(max − min) over the recording's windows.
    MinMax,
    /// Rest (10 % least active windows) to maximal contraction (5 % most
    /// active), one gain per feature shared by the channels.
    RestMvc,
}

/// Options of the input pipeline.
#[derive(Debug, Args)]
pub struct PipelineArgs {
    /// Feature window, rows (80 ≈ 400 ms at 200 Hz).
    #[arg(long, default_value_t = 80)]
    pub window: usize,
    /// Rows between windows.
    #[arg(long, default_value_t = 20)]
    pub hop: usize,
    /// Per-channel features, comma-separated among mav, rms, wl, zc, logvar.
    #[arg(long, default_value = "rms,wl,zc,logvar")]
    pub features: String,
    /// Per-recording normalisation of the inputs.
    #[arg(long, value_enum, default_value_t = NormalisationArg::RestMvc)]
    pub normalisation: NormalisationArg,
    /// Rotate each recording's channels onto the training reference pattern.
    #[arg(long)]
    pub align: bool,
    /// EMG → force delay in rows; `search` chooses it among 0, 10, 20, 40,
    /// 60, 80 on the training recordings.
    #[arg(long, default_value = "search")]
    pub lag: String,
    /// Sigmoid neurons of the hidden layer.
    #[arg(long, default_value_t = 10)]
    pub hidden: usize,
}

impl PipelineArgs {
    /// The settings these options describe.
    pub fn settings(&self) -> CliResult<PipelineSettings> {
        let mut s = PipelineSettings::default();
        s.features.emg.window = self.window;
        s.features.emg.hop = self.hop;
        s.feature_set = FeatureSet::parse(&self.features)
            .map_err(|e| CliError::argument("--features", e.to_string()))?;
        s.normalisation = match self.normalisation {
            NormalisationArg::MinMax => Normalisation::MinMax,
            NormalisationArg::RestMvc => Normalisation::REST_MVC,
        };
        s.channel_alignment = self.align;
        if self.lag == "search" {
            s.lag_candidates = Some(LAG_CANDIDATES.to_vec());
        } else {
            s.features.lag = self.lag.parse().map_err(|_| {
                CliError::argument("--lag", format!("`{}` is not `search` or rows", self.lag))
            })?;
            s.lag_candidates = None;
        }
        s.validate()
            .map_err(|e| CliError::argument("--window/--hop", e.to_string()))?;
        if self.hidden == 0 {
            return Err(CliError::argument("--hidden", "0 neurons"));
        }
        Ok(s)
    }
}
