//! The streaming EMG → force estimator allocates nothing per sample once
//! its normalisation is fitted, counted by a global allocator. In its own
//! test binary so no other test allocates meanwhile.

use hand_nn::emg::{load_recording, LoadOptions};
use hand_nn::emg_force::{EmgForceModel, EmgForceStream, PipelineSettings, StreamCalibration};
use hand_nn::TrainerConfig;

#[test]
fn a_calibrated_stream_allocates_nothing_per_sample() {
    let dir =
        dexhand_tests::shared_path("data/emg_grip_force/raw").unwrap_or_else(|e| panic!("{e}"));
    let train = load_recording(dir.join("01.csv"), &LoadOptions::default()).unwrap();
    let test = load_recording(dir.join("10.csv"), &LoadOptions::default()).unwrap();
    let mut trainer = TrainerConfig::emg_force();
    trainer.options.stop.max_epochs = 5;
    let (model, _) = EmgForceModel::fit(&[&train], &PipelineSettings::default(), &trainer).unwrap();
    let samples: Vec<[f64; 8]> = (0..test.n_samples())
        .map(|t| std::array::from_fn(|c| test.emg[(t, c)]))
        .collect();
    let calibrations = [
        StreamCalibration::FirstSeconds(10.0),
        StreamCalibration::Recording(test.emg.rows(0, 2000).into_owned()),
    ];
    for calibration in &calibrations {
        let mut stream = EmgForceStream::new(&model, 200.0, calibration).unwrap();
        let warm = 2000;
        for s in &samples[..warm] {
            stream.push(s).unwrap();
        }
        assert!(stream.is_calibrated());
        let before = dexhand_tests::allocation_count();
        let mut estimates = 0;
        let mut sum = 0.0;
        for s in &samples[warm..warm + 4000] {
            if let Some(e) = stream.push(s).unwrap() {
                estimates += 1;
                sum += e.force;
            }
        }
        let allocations = dexhand_tests::allocation_count() - before;
        assert_eq!(allocations, 0, "{calibration:?}: {allocations} allocations");
        assert_eq!(estimates, 200, "one estimate every 20 rows");
        assert!(sum.is_finite());
    }
}
