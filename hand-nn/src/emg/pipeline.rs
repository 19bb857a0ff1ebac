//! The EMG pre-processing chain, in streaming (sample by sample) and batch
//! form: notch → band-pass → (full-wave rectification → low-pass envelope)
//! and windowed features of the band-passed signal, optionally min–max
//! normalised.

use hand_check::InputError;
use nalgebra::DMatrix;

use super::features::{check_window, windowed_features, FeatureWindow, Features};
use super::filters::{check_frequency, check_sample_rate, BandPass, Biquad};
use crate::error::{check_count, check_finite, NnError, Result};
use crate::scaling::MinMaxScaler;

/// Parameters of the EMG chain. Frequencies in Hz, window and hop in samples,
/// the zero-crossing threshold in the signal's units. Start from
/// [`EmgConfig::surface_1khz`] or [`EmgConfig::myo_200hz`] and set the
/// fields.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub struct EmgConfig {
    /// Sample rate fs.
    pub sample_rate_hz: f64,
    /// Band-pass [low, high] (2nd-order Butterworth high-pass + low-pass),
    /// both below fs/2; `None` skips it.
    pub band_hz: Option<(f64, f64)>,
    /// Mains notch (50 or 60 Hz), below fs/2; `None` skips it.
    pub notch_hz: Option<f64>,
    /// Quality factor of the notch.
    pub notch_q: f64,
    /// Cut-off of the 2nd-order Butterworth envelope low-pass applied to
    /// the rectified signal.
    pub envelope_cutoff_hz: f64,
    /// Feature window length.
    pub window: usize,
    /// Samples between feature windows.
    pub hop: usize,
    /// Threshold of the zero-crossing count.
    pub zc_threshold: f64,
}

impl EmgConfig {
    /// Conventional surface-EMG settings for fs = 1 kHz: 20–450 Hz band,
    /// 50 Hz notch (Q = 10), 5 Hz envelope, 200 ms windows every 50 ms.
    pub fn surface_1khz() -> Self {
        Self {
            sample_rate_hz: 1000.0,
            band_hz: Some((20.0, 450.0)),
            notch_hz: Some(50.0),
            notch_q: 10.0,
            envelope_cutoff_hz: 5.0,
            window: 200,
            hop: 50,
            zc_threshold: 0.01,
        }
    }

    /// Settings for the Myo armband's ≈200 Hz int8 EMG (Nyquist 100 Hz, so
    /// 20–450 Hz is impossible): 10–90 Hz band, 50 Hz notch (Q = 10), 2 Hz
    /// envelope, 200 ms windows (40 samples) every 50 ms (10 samples), a
    /// zero-crossing threshold of 2 counts.
    pub fn myo_200hz() -> Self {
        Self {
            sample_rate_hz: 200.0,
            band_hz: Some((10.0, 90.0)),
            notch_hz: Some(50.0),
            notch_q: 10.0,
            envelope_cutoff_hz: 2.0,
            window: 40,
            hop: 10,
            zc_threshold: 2.0,
        }
    }

    /// Checks every parameter against the sample rate; the error names it.
    pub fn validate(&self) -> Result<()> {
        let fs = self.sample_rate_hz;
        check_sample_rate(fs)?;
        if let Some((lo, hi)) = self.band_hz {
            BandPass::new(fs, lo, hi)?;
        }
        if let Some(f0) = self.notch_hz {
            Biquad::notch(fs, f0, self.notch_q)?;
        }
        check_frequency("envelope cut-off", self.envelope_cutoff_hz, fs)?;
        check_window(self.window, self.hop, self.zc_threshold)
    }
}

/// Names of the feature-vector entries, channel-major:
/// `emg{c}_mav, emg{c}_rms, emg{c}_wl, emg{c}_zc`.
pub fn feature_names(n_channels: usize) -> Vec<String> {
    (0..n_channels)
        .flat_map(|c| ["mav", "rms", "wl", "zc"].map(|f| format!("emg{c}_{f}")))
        .collect()
}

#[derive(Debug, Clone, PartialEq)]
struct Channel {
    notch: Option<Biquad>,
    band: Option<BandPass>,
    envelope: Biquad,
    window: FeatureWindow,
}

/// Streaming EMG chain for `n` channels. Per channel and sample x:
/// e = BP(notch(x)), envelope = LP(|e|); every `hop` samples (once `window`
/// samples are in) the feature vector [MAV, RMS, WL, ZC] of the last `window`
/// values of e for each channel, channel-major (4n entries), min–max scaled
/// if a scaler is set. [`EmgStream::push`] allocates nothing.
///
/// ```
/// use hand_nn::emg::{EmgConfig, EmgStream};
/// let mut stream = EmgStream::new(&EmgConfig::myo_200hz(), 8).unwrap();
/// let mut windows = 0;
/// for t in 0..400 {
///     let x = [((t * 37) % 17) as f64 - 8.0; 8];
///     if stream.push(&x).unwrap() {
///         windows += 1; // stream.features() holds 32 new values
///     }
/// }
/// assert_eq!(windows, (400 - 40) / 10 + 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct EmgStream {
    channels: Vec<Channel>,
    filtered: Vec<f64>,
    envelope: Vec<f64>,
    features: Vec<f64>,
    scaler: Option<MinMaxScaler>,
    n_samples: usize,
}

impl EmgStream {
    /// A stream for `n_channels` channels with the given settings.
    pub fn new(config: &EmgConfig, n_channels: usize) -> Result<Self> {
        config.validate()?;
        if n_channels == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "EMG channel count".into(),
                reason: "must be at least 1".into(),
            }));
        }
        let fs = config.sample_rate_hz;
        let channel = Channel {
            notch: config
                .notch_hz
                .map(|f0| Biquad::notch(fs, f0, config.notch_q))
                .transpose()?,
            band: config
                .band_hz
                .map(|(lo, hi)| BandPass::new(fs, lo, hi))
                .transpose()?,
            envelope: Biquad::butterworth_lowpass(fs, config.envelope_cutoff_hz)?,
            window: FeatureWindow::new(config.window, config.hop, config.zc_threshold)?,
        };
        Ok(Self {
            channels: vec![channel; n_channels],
            filtered: vec![0.0; n_channels],
            envelope: vec![0.0; n_channels],
            features: vec![0.0; Features::COUNT * n_channels],
            scaler: None,
            n_samples: 0,
        })
    }

    /// The same stream, min–max scaling every feature vector with `scaler`
    /// (fitted on training features, 4n columns).
    pub fn with_scaler(mut self, scaler: MinMaxScaler) -> Result<Self> {
        check_count(
            "EMG feature scaler",
            "features",
            self.features.len(),
            scaler.dim(),
        )?;
        self.scaler = Some(scaler);
        Ok(self)
    }

    /// Number of channels.
    pub fn n_channels(&self) -> usize {
        self.channels.len()
    }

    /// Filters one multi-channel sample; returns `true` when a new feature
    /// vector is ready in [`EmgStream::features`].
    pub fn push(&mut self, sample: &[f64]) -> Result<bool> {
        check_count("EMG sample", "channels", self.channels.len(), sample.len())?;
        check_finite("EMG sample", sample)?;
        let mut ready = false;
        for (c, (ch, &x)) in self.channels.iter_mut().zip(sample).enumerate() {
            let mut e = x;
            if let Some(n) = ch.notch.as_mut() {
                e = n.process(e);
            }
            if let Some(b) = ch.band.as_mut() {
                e = b.process(e);
            }
            self.filtered[c] = e;
            self.envelope[c] = ch.envelope.process(e.abs());
            if let Some(f) = ch.window.push(e) {
                self.features[Features::COUNT * c..Features::COUNT * (c + 1)]
                    .copy_from_slice(&f.to_array());
                ready = true;
            }
        }
        if ready {
            if let Some(s) = &self.scaler {
                s.transform_in_place(&mut self.features)?;
            }
        }
        self.n_samples += 1;
        Ok(ready)
    }

    /// Band-passed (and notched) value of each channel for the last sample.
    pub fn filtered(&self) -> &[f64] {
        &self.filtered
    }

    /// Envelope LP(|e|) of each channel for the last sample.
    pub fn envelope(&self) -> &[f64] {
        &self.envelope
    }

    /// The last feature vector (4n entries, channel-major).
    pub fn features(&self) -> &[f64] {
        &self.features
    }

    /// Clears all filter states and windows.
    pub fn reset(&mut self) {
        for ch in &mut self.channels {
            if let Some(n) = ch.notch.as_mut() {
                n.reset();
            }
            if let Some(b) = ch.band.as_mut() {
                b.reset();
            }
            ch.envelope.reset();
            ch.window.reset();
        }
        self.n_samples = 0;
    }
}

/// The batch result of [`process_batch`].
#[derive(Debug, Clone, PartialEq)]
pub struct EmgBatch {
    /// Notched and band-passed signal e (N × n).
    pub filtered: DMatrix<f64>,
    /// Envelope LP(|e|) (N × n).
    pub envelope: DMatrix<f64>,
    /// Feature vectors, one row per window (W × 4n), channel-major.
    pub features: DMatrix<f64>,
    /// Index of the last sample of each window (window − 1 + j·hop).
    pub window_ends: Vec<usize>,
}

/// Runs the chain of [`EmgStream`] on a whole recording `data` (N samples ×
/// n channels), stage by stage over each column, and returns the same values
/// the stream produces sample by sample.
pub fn process_batch(
    config: &EmgConfig,
    data: &DMatrix<f64>,
    scaler: Option<&MinMaxScaler>,
) -> Result<EmgBatch> {
    config.validate()?;
    let (n, n_channels) = data.shape();
    if n_channels == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "EMG channel count".into(),
            reason: "must be at least 1".into(),
        }));
    }
    check_finite("EMG data", data.as_slice())?;
    if let Some(s) = scaler {
        check_count(
            "EMG feature scaler",
            "features",
            Features::COUNT * n_channels,
            s.dim(),
        )?;
    }
    let fs = config.sample_rate_hz;
    let mut filtered = DMatrix::zeros(n, n_channels);
    let mut envelope = DMatrix::zeros(n, n_channels);
    let n_windows = if n >= config.window {
        (n - config.window) / config.hop + 1
    } else {
        0
    };
    let mut features = DMatrix::zeros(n_windows, Features::COUNT * n_channels);
    let mut buf = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    for c in 0..n_channels {
        buf.copy_from_slice(data.column(c).as_slice());
        if let Some(f0) = config.notch_hz {
            Biquad::notch(fs, f0, config.notch_q)?.filter_into(&buf, &mut tmp)?;
            std::mem::swap(&mut buf, &mut tmp);
        }
        if let Some((lo, hi)) = config.band_hz {
            let bp = BandPass::new(fs, lo, hi)?;
            bp.highpass.filter_into(&buf, &mut tmp)?;
            bp.lowpass.filter_into(&tmp, &mut buf)?;
        }
        filtered.column_mut(c).copy_from_slice(&buf);
        let rectified: Vec<f64> = buf.iter().map(|v| v.abs()).collect();
        Biquad::butterworth_lowpass(fs, config.envelope_cutoff_hz)?
            .filter_into(&rectified, &mut tmp)?;
        envelope.column_mut(c).copy_from_slice(&tmp);
        let windows = windowed_features(&buf, config.window, config.hop, config.zc_threshold)?;
        for (w, f) in windows.iter().enumerate() {
            for (j, v) in f.to_array().iter().enumerate() {
                features[(w, Features::COUNT * c + j)] = *v;
            }
        }
    }
    if let Some(s) = scaler {
        features = s.transform(&features)?;
    }
    let window_ends = (0..n_windows)
        .map(|w| config.window - 1 + w * config.hop)
        .collect();
    Ok(EmgBatch {
        filtered,
        envelope,
        features,
        window_ends,
    })
}
