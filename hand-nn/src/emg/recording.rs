//! Loader of the real forearm-EMG / grip-force recordings
//! (`shared/data/emg_grip_force/raw/NN.csv`, columns `Fz,emg0,…,emg7`).
//!
//! # The force column and its corruption
//!
//! The recording script polls an ATI Mini45 over a serial line with `QR`,
//! reads whatever bytes are waiting and deletes signs, separators and
//! prompts. A complete reply therefore arrives as the status digit `0`
//! followed by the |Fz| digits (`01862` = 1862 counts; the sign is lost).
//! When a reply is split across two polls or two replies arrive in one, the
//! row holds a piece of the byte stream instead. Each `Fz` token is
//! classified, in this order:
//!
//! 1. [`DropReason::Missing`]: empty (not measured). A cell that is not
//!    digits only is a malformed file, an error naming its line: the
//!    recording script strips every non-digit from the sensor's reply;
//! 2. [`DropReason::Fragment`]: does not start with the status `0`, or is
//!    the lone status `0` — it starts or ends inside a reply (`6`, `16530`);
//! 3. [`DropReason::Glued`]: longer than a status plus four digits, i.e.
//!    several replies glued together (`018620`, `155901439`);
//! 4. [`DropReason::Truncated`]: well formed, but the next row is a
//!    tail fragment, so this reply was cut and its last digits arrived later
//!    (`0151` followed by `6`: the reading was 1516, not 151; or `0156`
//!    followed by a lone `0` and then a complete reply);
//! 5. [`DropReason::OutOfRange`]: |Fz| above [`LoadOptions::max_force_counts`].
//!
//! The data set's own processing maps values above 3000 to `value mod 1000`;
//! that keeps glued readings as wrong values and destroys genuine readings
//! above 3000 counts (recordings 20 and 22–24 hold well-formed readings of
//! 3600–4149 counts inside smooth force plateaus).
//! Here corrupted samples are never kept: they are listed in
//! [`Recording::dropped`], flagged in [`Recording::force_valid`], and the
//! force at those rows is interpolated linearly between the nearest kept
//! readings only so that the EMG rows keep their uniform clock.
//!
//! Residual limitation: a reply cut right after a digit `0` looks like a
//! complete short reply when the next poll happens to start with `0`; such a
//! short truncated reading cannot be told apart from a genuine small one by
//! its framing.
//!
//! # Sample rate
//!
//! The files carry no time column. Each row is one poll of the force sensor
//! with the latest Myo EMG sample attached. The data set's README and its
//! own signal processing use fs = 200 Hz (the Myo's EMG rate), so that is
//! the default of [`LoadOptions::sample_rate_hz`]. Note that the recording
//! script stops after 50 s, which with ≈12 150 rows would mean ≈243 rows/s,
//! and that the EMG vector repeats on consecutive rows (≈3 650 distinct EMG
//! vectors per file, see [`Recording::emg_updates`]): the EMG is a
//! sample-and-hold of the Myo stream at the poll rate, not one row per EMG
//! sample.

use hand_check::InputError;
use std::path::Path;

use nalgebra::{DMatrix, DVector};

use crate::error::{NnError, Result};

/// Number of EMG channels of the Myo armband.
pub const EMG_CHANNELS: usize = 8;

/// The expected header.
pub const HEADER: [&str; 9] = [
    "Fz", "emg0", "emg1", "emg2", "emg3", "emg4", "emg5", "emg6", "emg7",
];

/// Options of the loader.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// Sample rate assigned to the rows (the files have no time column).
    pub sample_rate_hz: f64,
    /// Physical maximum of |Fz| in sensor counts; readings above are dropped.
    pub max_force_counts: f64,
}

impl Default for LoadOptions {
    /// 200 Hz and 5000 counts (every well-formed reading in the 24 files,
    /// bar three isolated ones of 6043–9602, is ≤ 4149 counts).
    fn default() -> Self {
        Self {
            sample_rate_hz: 200.0,
            max_force_counts: 5000.0,
        }
    }
}

/// Why a force sample was dropped (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DropReason {
    /// An empty cell: not measured.
    Missing,
    /// A piece of a reply (no leading status `0`, or the status alone).
    Fragment,
    /// Several replies glued together.
    Glued,
    /// A reply whose last digits arrived in the next row.
    Truncated,
    /// Above the physical range.
    OutOfRange,
}

/// One dropped force sample.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedSample {
    /// Data row (0-based, header excluded).
    pub row: usize,
    /// The raw `Fz` text.
    pub raw: String,
    /// Why it was dropped.
    pub reason: DropReason,
}

/// One recording: EMG and force on a common clock.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// File stem, e.g. `"01"`.
    pub name: String,
    /// Sample rate of the rows (from [`LoadOptions::sample_rate_hz`]).
    pub sample_rate_hz: f64,
    /// EMG, N rows × 8 channels, int8 counts.
    pub emg: DMatrix<f64>,
    /// Grip force |Fz| in sensor counts, length N; at dropped rows linearly
    /// interpolated between the nearest kept readings (held at the ends);
    /// all 0 when no reading was kept (an EMG-only recording, see
    /// [`Recording::has_force`]).
    pub force: DVector<f64>,
    /// Whether `force[t]` is a kept measurement (false: interpolated).
    pub force_valid: Vec<bool>,
    /// Every dropped force sample, in row order.
    pub dropped: Vec<DroppedSample>,
    /// Number of rows whose EMG vector differs from the previous row's.
    pub emg_updates: usize,
}

impl Recording {
    /// Number of rows N.
    pub fn n_samples(&self) -> usize {
        self.force.len()
    }

    /// Whether at least one force reading was kept (an EMG-only file has
    /// an empty `Fz` column).
    pub fn has_force(&self) -> bool {
        self.force_valid.contains(&true)
    }

    /// Number of dropped force samples.
    pub fn n_dropped(&self) -> usize {
        self.dropped.len()
    }

    /// Number of force samples dropped for `reason`.
    pub fn dropped_for(&self, reason: DropReason) -> usize {
        self.dropped.iter().filter(|d| d.reason == reason).count()
    }

    /// Duration N / fs in seconds.
    pub fn duration_s(&self) -> f64 {
        self.n_samples() as f64 / self.sample_rate_hz
    }

    /// Only the rows with a measured force: (EMG rows, force).
    pub fn measured(&self) -> (DMatrix<f64>, DVector<f64>) {
        let rows: Vec<usize> = (0..self.n_samples())
            .filter(|&t| self.force_valid[t])
            .collect();
        let emg = DMatrix::from_fn(rows.len(), EMG_CHANNELS, |i, c| self.emg[(rows[i], c)]);
        let force = DVector::from_iterator(rows.len(), rows.iter().map(|&t| self.force[t]));
        (emg, force)
    }
}

/// Whether `t` is digits only and does not start with the status `0`.
fn is_tail(t: &str) -> bool {
    !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) && !t.starts_with('0')
}

fn classify(
    token: &str,
    next: Option<&str>,
    after: Option<&str>,
    max: f64,
) -> std::result::Result<f64, DropReason> {
    if token.is_empty() {
        return Err(DropReason::Missing);
    }
    if !token.starts_with('0') || token.len() < 2 {
        return Err(DropReason::Fragment);
    }
    if token.len() > 5 {
        return Err(DropReason::Glued);
    }
    // The rest of this reply is in the next row: a tail, or a lone `0` that
    // is not the status of a following reply (the row after it starts anew).
    let lone_zero_tail = next == Some("0") && after.is_none_or(|a| a.starts_with('0'));
    if next.is_some_and(is_tail) || lone_zero_tail {
        return Err(DropReason::Truncated);
    }
    let value = token[1..]
        .bytes()
        .fold(0.0, |v, b| 10.0 * v + f64::from(b - b'0'));
    if value > max {
        return Err(DropReason::OutOfRange);
    }
    Ok(value)
}

/// Parses the text of one recording; `name` labels errors and the result.
pub fn parse_recording(name: &str, text: &str, options: &LoadOptions) -> Result<Recording> {
    if !(options.sample_rate_hz.is_finite() && options.sample_rate_hz > 0.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "recording sample rate".into(),
            reason: format!("must be finite and > 0, got {}", options.sample_rate_hz),
        }));
    }
    if !(options.max_force_counts.is_finite() && options.max_force_counts > 0.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "maximum force".into(),
            reason: format!("must be finite and > 0, got {}", options.max_force_counts),
        }));
    }
    let parse_err = |line: usize, message: String| NnError::Parse {
        source_name: format!("{name} line {line}"),
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| parse_err(1, "empty file".into()))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols != HEADER {
        return Err(parse_err(
            1,
            format!("header is {cols:?}, expected {HEADER:?}"),
        ));
    }
    let mut tokens: Vec<String> = Vec::new();
    let mut emg_rows: Vec<[f64; EMG_CHANNELS]> = Vec::new();
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != HEADER.len() {
            return Err(parse_err(
                i + 1,
                format!("{} fields, expected {}", fields.len(), HEADER.len()),
            ));
        }
        let mut emg = [0.0; EMG_CHANNELS];
        for (c, (v, f)) in emg.iter_mut().zip(&fields[1..]).enumerate() {
            let x: i32 = f
                .parse()
                .map_err(|_| parse_err(i + 1, format!("emg{c} = {f:?} is not an integer")))?;
            if !(-128..=127).contains(&x) {
                return Err(parse_err(
                    i + 1,
                    format!("emg{c} = {x} is outside the int8 range of the Myo"),
                ));
            }
            *v = x as f64;
        }
        if !fields[0].bytes().all(|b| b.is_ascii_digit()) {
            return Err(parse_err(
                i + 1,
                format!("Fz = {:?} is not digits only", fields[0]),
            ));
        }
        tokens.push(fields[0].to_string());
        emg_rows.push(emg);
    }
    let n = tokens.len();
    if n == 0 {
        return Err(NnError::InsufficientData {
            what: format!("recording {name}"),
            reason: "no data rows".into(),
        });
    }
    let mut force = vec![f64::NAN; n];
    let mut valid = vec![false; n];
    let mut dropped = Vec::new();
    for t in 0..n {
        let next = tokens.get(t + 1).map(String::as_str);
        let after = tokens.get(t + 2).map(String::as_str);
        match classify(&tokens[t], next, after, options.max_force_counts) {
            Ok(v) => {
                force[t] = v;
                valid[t] = true;
            }
            Err(reason) => dropped.push(DroppedSample {
                row: t,
                raw: tokens[t].clone(),
                reason,
            }),
        }
    }
    if interpolate_gaps(&mut force, &valid).is_none() {
        force.fill(0.0);
    }
    let emg_updates = 1 + emg_rows.windows(2).filter(|w| w[0] != w[1]).count();
    let emg = DMatrix::from_fn(n, EMG_CHANNELS, |t, c| emg_rows[t][c]);
    Ok(Recording {
        name: name.to_string(),
        sample_rate_hz: options.sample_rate_hz,
        emg,
        force: DVector::from_vec(force),
        force_valid: valid,
        dropped,
        emg_updates,
    })
}

/// Fills the invalid entries linearly between the nearest valid ones (held
/// at the ends). `None` if nothing is valid.
fn interpolate_gaps(x: &mut [f64], valid: &[bool]) -> Option<()> {
    let first = valid.iter().position(|&v| v)?;
    let last = valid.iter().rposition(|&v| v)?;
    let (head, tail) = (x[first], x[last]);
    x[..first].iter_mut().for_each(|v| *v = head);
    x[last + 1..].iter_mut().for_each(|v| *v = tail);
    let mut prev = first;
    for t in first + 1..=last {
        if valid[t] {
            let span = (t - prev) as f64;
            let (a, b) = (x[prev], x[t]);
            for (k, v) in x[prev + 1..t].iter_mut().enumerate() {
                *v = a + (b - a) * (k + 1) as f64 / span;
            }
            prev = t;
        }
    }
    Some(())
}

/// Reads one recording CSV; the name is the file stem.
pub fn load_recording(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Recording> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        source: e,
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    parse_recording(&name, &text, options)
}

/// Reads every `*.csv` of `dir`, sorted by file name.
pub fn load_recordings(dir: impl AsRef<Path>, options: &LoadOptions) -> Result<Vec<Recording>> {
    let dir = dir.as_ref();
    let io = |e: std::io::Error| NnError::Io {
        path: dir.display().to_string(),
        source: e,
    };
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(NnError::InsufficientData {
            what: format!("recording folder {}", dir.display()),
            reason: "no .csv files".into(),
        });
    }
    paths.iter().map(|p| load_recording(p, options)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SYNTHETIC: &str = "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7
01000,1,2,3,4,5,6,7,8
01010,1,2,3,4,5,6,7,8
0102,0,0,0,0,0,0,0,0
0,0,0,0,0,0,0,0,0
01030,1,1,1,1,1,1,1,1
01040,1,1,1,1,1,1,1,1
010500,2,2,2,2,2,2,2,2
10600,2,2,2,2,2,2,2,2
01070,3,3,3,3,3,3,3,3
08000,3,3,3,3,3,3,3,3
,3,3,3,3,3,3,3,3
01100,-128,127,0,0,0,0,0,0
";

    #[test]
    fn planted_glitches_are_dropped_and_named() {
        let r = parse_recording("synthetic", SYNTHETIC, &LoadOptions::default()).unwrap();
        assert_eq!(r.n_samples(), 12);
        let got: Vec<(usize, DropReason)> = r.dropped.iter().map(|d| (d.row, d.reason)).collect();
        assert_eq!(
            got,
            vec![
                (2, DropReason::Truncated),
                (3, DropReason::Fragment),
                (6, DropReason::Glued),
                (7, DropReason::Fragment),
                (9, DropReason::OutOfRange),
                (10, DropReason::Missing),
            ]
        );
        assert_eq!(r.dropped[0].raw, "0102");
        // Kept readings are exact; gaps are linear between kept neighbours.
        assert_eq!(r.force[0], 1000.0);
        assert_eq!(r.force[1], 1010.0);
        assert!((r.force[2] - (1010.0 + 20.0 / 3.0)).abs() < 1e-12);
        assert!((r.force[3] - (1010.0 + 40.0 / 3.0)).abs() < 1e-12);
        assert!((r.force[7] - 1060.0).abs() < 1e-12);
        assert!((r.force[10] - 1090.0).abs() < 1e-12);
        assert_eq!(r.force[11], 1100.0);
        assert_eq!(
            r.force_valid,
            vec![true, true, false, false, true, true, false, false, true, false, false, true]
        );
        assert_eq!((r.emg[(11, 0)], r.emg[(11, 1)]), (-128.0, 127.0));
        assert_eq!(r.emg_updates, 6);
        let (emg, force) = r.measured();
        assert_eq!((emg.nrows(), force.len()), (6, 6));
        assert_eq!(force[3], 1040.0);
        assert_eq!(emg[(2, 0)], 1.0);
    }

    #[test]
    fn malformed_files_are_errors_naming_the_line() {
        let opts = LoadOptions::default();
        let err = parse_recording("f", "Fz,emg0\n1,2\n", &opts).unwrap_err();
        assert!(err.to_string().contains("f line 1"), "{err}");
        let bad = "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n01000,1,2,3,4,5,6,7\n";
        let err = parse_recording("f", bad, &opts).unwrap_err();
        assert!(err.to_string().contains("f line 2"), "{err}");
        let bad = "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n01000,1,2,3,4,5,6,7,300\n";
        let err = parse_recording("f", bad, &opts).unwrap_err();
        assert!(err.to_string().contains("emg7 = 300"), "{err}");
        let bad = "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n01000,1,2,3,4,5,6,7,8\nx12,1,2,3,4,5,6,7,8\n";
        let err = parse_recording("f", bad, &opts).unwrap_err();
        assert!(err.to_string().contains("f line 3: Fz = \"x12\""), "{err}");
        let emg_only =
            "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n,1,2,3,4,5,6,7,8\n5,1,2,3,4,5,6,7,8\n";
        let r = parse_recording("f", emg_only, &opts).unwrap();
        assert!(!r.has_force());
        assert_eq!(r.force.as_slice(), &[0.0, 0.0]);
        let err = load_recording("/nonexistent/07.csv", &opts).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/07.csv"), "{err}");
    }
}
