//! An EMG → grip-force estimator of hand-nn, fitted and tested on synthetic
//! recordings: the generator's motor-unit model gives 8-channel surface EMG
//! at 200 Hz (a Myo armband) and the thumb-tip force it produces. An
//! `EmgForceModel` (400 ms windows every 100 ms, RMS, WL, ZC and
//! log-variance per channel, rest/MVC normalisation, the EMG → force delay
//! chosen on the training recordings, an MLP trained by BFGS) is fitted on
//! three sessions and predicts, from its EMG alone, the force of a session
//! it has never seen (other motor units, noise and firing times). The check:
//! R² of the predicted against the measured normalised force.
//!
//! `cargo run --release -p dexhand-examples --example emg_force_model`

use hand_nn::emg::Recording;
use hand_nn::emg_force::score_prediction;
use hand_nn::{
    generate_synthetic_emg, EmgForceModel, Grasp, PipelineSettings, SyntheticConfig, TrainerConfig,
};

/// One synthetic session as a recording: every force sample measured.
fn session(config: &SyntheticConfig, grasp: Grasp, seed: u64) -> hand_nn::Result<Recording> {
    let synthetic = generate_synthetic_emg(config, grasp, seed)?;
    let n = synthetic.n_samples();
    Ok(Recording {
        name: format!("{grasp} #{seed}"),
        sample_rate_hz: synthetic.sample_rate_hz,
        emg: synthetic.emg,
        force: synthetic.force,
        force_valid: vec![true; n],
        dropped: Vec::new(),
        emg_updates: n,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut config = SyntheticConfig::myo_200hz();
    config.duration_s = 20.0;
    let grasp = Grasp::TwoFingerPinch;
    let training = [
        session(&config, grasp, 1)?,
        session(&config, grasp, 2)?,
        session(&config, grasp, 3)?,
    ];
    let test = session(&config, grasp, 100)?;

    let settings = PipelineSettings::default();
    let refs: Vec<&Recording> = training.iter().collect();
    let (model, record) = EmgForceModel::fit(&refs, &settings, &TrainerConfig::default())?;
    println!(
        "fitted on {} sessions of {grasp} ({} s each): {} epochs, delay {} rows",
        training.len(),
        config.duration_s,
        record.epochs,
        model.settings().features.lag
    );

    let prediction = model.predict(&test.name, &test.emg, test.sample_rate_hz, None)?;
    let score = score_prediction(&test, &prediction, model.settings())?
        .ok_or("the test session has no force")?;
    let m = &score.metrics;
    println!(
        "held-out session {}: {} windows, R² {:.3}, RMSE {:.3}, accuracy {:.1} % (normalised force)",
        test.name, m.n_test, m.r_squared, m.rmse, m.accuracy_percent
    );

    if m.r_squared < 0.7 {
        return Err(format!("R² {:.3} on the held-out session is below 0.7", m.r_squared).into());
    }
    Ok(())
}
