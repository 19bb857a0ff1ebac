//! The streaming EMG → force estimator on a real recording: one block of
//! 200 samples (1 s at 200 Hz, 10 estimates) pushed through a calibrated
//! [`EmgForceStream`], and the batch `predict` of the whole recording for
//! comparison (criterion's throughput gives both per sample).
//!
//! The model is the default pipeline fitted (25 epochs) on shared
//! recording 01; recording 10 is streamed, normalised on its first 20 s.
//! Without the shared data the benchmark says so and does nothing.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hand_nn::emg::{load_recording, LoadOptions};
use hand_nn::emg_force::{EmgForceModel, EmgForceStream, PipelineSettings, StreamCalibration};
use hand_nn::TrainerConfig;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let Ok(dir) = dexhand_tests::shared_path("data/emg_grip_force/raw") else {
        eprintln!("shared recordings not found: emg_stream benchmark skipped");
        return;
    };
    let train = load_recording(dir.join("01.csv"), &LoadOptions::default()).unwrap();
    let test = load_recording(dir.join("10.csv"), &LoadOptions::default()).unwrap();
    let mut trainer = TrainerConfig::emg_force();
    trainer.options.stop.max_epochs = 25;
    let (model, _) = EmgForceModel::fit(&[&train], &PipelineSettings::default(), &trainer).unwrap();
    let samples: Vec<[f64; 8]> = (0..test.n_samples())
        .map(|t| std::array::from_fn(|c| test.emg[(t, c)]))
        .collect();
    let mut stream =
        EmgForceStream::new(&model, 200.0, &StreamCalibration::FirstSeconds(20.0)).unwrap();
    for s in &samples[..4000] {
        stream.push(s).unwrap();
    }
    let block = 200;
    let mut at = 4000;
    let mut group = c.benchmark_group("emg_force_stream");
    group.throughput(Throughput::Elements(block as u64));
    group.bench_function("push_200_samples", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for _ in 0..block {
                if at == samples.len() {
                    at = 4000;
                }
                if let Some(e) = stream.push(black_box(&samples[at])).unwrap() {
                    sum += e.force;
                }
                at += 1;
            }
            black_box(sum)
        })
    });
    group.throughput(Throughput::Elements(test.n_samples() as u64));
    let calibration = test.emg.rows(0, 4000).into_owned();
    group.bench_function("batch_predict_whole_recording", |b| {
        b.iter(|| {
            model
                .predict(&test.name, black_box(&test.emg), 200.0, Some(&calibration))
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(stream, benches);
criterion_main!(stream);
