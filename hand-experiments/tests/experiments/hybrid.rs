//! Paper 000's hybrid closed loop ([`run_closed_loop`]): a constant EMG
//! level on stiff walls gives the calibrated force, against the closed form
//! of the steady state and an independent evaluation of the network.

use dexhand_tests::nn_fixtures::{random_network, untrained_metadata};
use hand_control::glove::{GloveMap, GloveRecording, GloveSensorModel, GloveStream};
use hand_control::{EmgForceEstimator, ForceCalibration, GraspDirections, HybridPipeline};
use hand_experiments::hybrid::{run_closed_loop, EmgSamples, HybridGains, TipWalls};
use hand_kinematics::{builtin, Model};
use hand_nn::emg::{process_batch, EmgConfig};
use hand_nn::{MinMaxScaler, TrainedMlp};
use nalgebra::DMatrix;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Posture stiffness k_p (N·m/rad) and wall stiffness k (N/m) of the wall test.
const KP: f64 = 0.5;
const STIFFNESS: f64 = 2e4;

/// `model` without joint damping and friction (the closed form below
/// has none).
fn without_passive_torques(model: &Model) -> Model {
    let mut model = model.clone();
    for j in 0..model.nj() {
        let mut dynamics = model.joints()[j].dynamics;
        dynamics.damping = 0.0;
        dynamics.friction = 0.0;
        model.set_joint_dynamics(j, dynamics).unwrap();
    }
    model
}

/// The reading of the glove at closure c without tremor or noise.
fn closure_reading(glove: &GloveSensorModel, c: f64) -> Vec<f64> {
    let angles: Vec<f64> = (0..glove.sensor_count())
        .map(|s| glove.open_angles[s] + c * (glove.fist_angles[s] - glove.open_angles[s]))
        .collect();
    let mut reading = vec![0.0; glove.sensor_count()];
    glove.reading_into(&angles, &mut reading).unwrap();
    reading
}

/// A constant EMG level (a 120 Hz sine of constant amplitude on every
/// channel, so every feature window is the same after the filters settle)
/// gives a constant F_d; the glove holds the grasp posture and each
/// fingertip presses on a stiff wall (k = 2·10⁴ N/m) placed at its tip at
/// that posture along its grasp direction. In steady state the wall force
/// equals |F_d,f| = s_f F up to the posture spring's share (closed form
/// below, checked per finger to 0.5 % of F_d; within 2 % of F_d),
/// and F_d itself equals an independent evaluation of the network on the
/// batch features.
#[test]
fn constant_emg_gives_the_calibrated_force_on_stiff_walls() {
    let model = without_passive_torques(&builtin::seed_hand().unwrap());
    let n = model.nq();
    let channels = 8;
    let mut config = EmgConfig::surface_1khz();
    config.sample_rate_hz = 1000.0;
    config.band_hz = Some((20.0, 450.0));
    config.notch_hz = None;
    config.envelope_cutoff_hz = 5.0;
    config.window = 200;
    config.hop = 50;
    config.zc_threshold = 0.01;
    config.notch_q = 10.0;
    let emg_at = |t: usize, c: usize| {
        (1.0 + 0.1 * c as f64)
            * (2.0 * std::f64::consts::PI * 120.0 * t as f64 / 1000.0 + c as f64).sin()
    };
    // The network: random weights, input scaler fitted on features of
    // levels 0.5–1.5 of the signal, so the constant level lands inside.
    let seconds = 1.5;
    let samples = (seconds * 1000.0) as usize;
    let levels = DMatrix::from_fn(3 * 400, channels, |t, c| {
        (0.5 + (t / 400) as f64 * 0.5) * emg_at(t, c)
    });
    let fit = process_batch(&config, &levels, None).unwrap();
    let raw = random_network(4 * channels, &fit.features, 21);
    let constant = DMatrix::from_fn(samples, channels, emg_at);
    let batch = process_batch(&config, &constant, None).unwrap();
    let last = batch.window_ends.len() - 1;
    // Shift the target scaler so the constant level predicts y = 0.6.
    let y_raw = raw.predict_batch(&batch.features).unwrap()[(last, 0)];
    let target = MinMaxScaler::fit(&DMatrix::from_column_slice(
        2,
        1,
        &[0.6 - y_raw, 1.6 - y_raw],
    ))
    .unwrap();
    let network = TrainedMlp::new(
        raw.mlp().clone(),
        raw.input_scaler().clone(),
        target,
        untrained_metadata(),
    )
    .unwrap();
    let y_last = network.predict_batch(&batch.features).unwrap()[(last, 0)];
    assert!((y_last - 0.6).abs() < 1e-9);
    let calibration = ForceCalibration::new(8.0).unwrap();
    let estimator = EmgForceEstimator::new(network, &config, channels, None, calibration).unwrap();

    let glove_model = GloveSensorModel::generic22();
    let map = GloveMap::seed_hand_glove22(&model).unwrap();
    let reading = closure_reading(&glove_model, 0.6);
    let mut q_grasp = vec![0.0; n];
    map.map(&reading, &mut q_grasp).unwrap();
    let glove = GloveStream::new(map, 5.0 * DEG, 30.0).unwrap();
    let directions = GraspDirections::thumb_opposed(&model, &q_grasp).unwrap();
    let walls =
        TipWalls::at_posture(&model, &q_grasp, directions.directions(), STIFFNESS, 30.0).unwrap();
    let pipeline = HybridPipeline::new(&model, glove, estimator, directions.clone()).unwrap();
    // The glove holds the grasp posture at 30 Hz; one EMG sample per 1 ms
    // control step.
    let glove_samples = (seconds * 30.0) as usize + 1;
    let recording = GloveRecording {
        times: (0..glove_samples).map(|k| k as f64 / 30.0).collect(),
        readings: vec![reading; glove_samples],
        closure: vec![0.6; glove_samples],
        tremor_frequency: 0.0,
    };
    let mut gains = HybridGains::default();
    gains.kp = KP;
    gains.kd = 0.02;
    let run = run_closed_loop(
        &model,
        pipeline,
        walls,
        &gains,
        &recording,
        &EmgSamples {
            samples: constant,
            rate_hz: 1000.0,
        },
        seconds,
    )
    .unwrap();
    let series = &run.series;
    // The loop starts at the glove's first mapped reading, q_grasp.
    for (a, b) in series.q[0].iter().zip(&q_grasp) {
        assert!((a - b).abs() < 1e-12, "start {a} vs q_grasp {b}");
    }
    let wall_forces = series.contact.last().unwrap();
    let force = series.desired.last().unwrap()[0] / directions.shares()[0];
    // Steady state, linearised at q_g (K_p = k_p I, gravity compensated,
    // wall at x(q_g)): J_fᵀ n (F_d − F_c) = k_p Δq and n·J_f Δq = F_c/k give
    // F_c = F_d a/(a + k_p/k) with a = |J_fᵀ n|² (m²): the posture spring's
    // share k_p/(k a) of the push is lost, small where the finger has
    // leverage along n.
    let mut kin = hand_kinematics::Data::new(&model);
    hand_kinematics::forward_kinematics(&model, &mut kin, &q_grasp).unwrap();
    let mut map = hand_control::TipForceMap::new(&model);
    for (f, finger) in model.fingers().iter().enumerate() {
        let target = directions.shares()[f] * force;
        let j = map
            .jacobian(&model, &kin, f)
            .unwrap()
            .fixed_rows::<3>(0)
            .into_owned();
        let a = (j.transpose() * directions.directions()[f]).norm_squared();
        let closed = target * a / (a + KP / STIFFNESS);
        assert!(
            (wall_forces[f] - closed).abs() < 5e-3 * target,
            "{}: wall {} N, closed form {closed} N (F_d {target} N, a {a})",
            finger.name,
            wall_forces[f]
        );
    }
    // With every finger pushing along its greatest-leverage direction (the
    // thumb towards the centroid) the lost share is small: within 2 % of
    // F_d for all five.
    for (f, finger) in model.fingers().iter().enumerate() {
        let target = directions.shares()[f] * force;
        let error = (wall_forces[f] - target).abs() / target;
        assert!(
            error < 0.02,
            "{}: wall {} N for F_d {target} N",
            finger.name,
            wall_forces[f]
        );
    }
}

/// A wall placed at the fingertip at q pushes back with k δ at a posture
/// q' that moved the fingertip a depth δ = |x(q') − x(q)| into it along its
/// normal (q̇ = 0; x by forward kinematics), the call allocates nothing,
/// and a bad stiffness is refused by name.
#[test]
fn tip_walls_push_back_by_their_stiffness_without_allocating() {
    let model = builtin::seed_finger().unwrap();
    let q = [0.05, 0.5, 0.4, 0.3];
    let pressed = [0.05, 0.51, 0.4, 0.3];
    let tip = |posture: &[f64]| {
        let mut kin = hand_kinematics::Data::new(&model);
        hand_kinematics::forward_kinematics(&model, &mut kin, posture).unwrap();
        kin.frame_poses[model.fingers()[0].tip_frame]
            .translation
            .vector
    };
    let travel = tip(&pressed) - tip(&q);
    let depth = travel.norm();
    let mut walls = TipWalls::at_posture(&model, &q, &[travel / depth], STIFFNESS, 30.0).unwrap();
    let mut tau = [0.0; 4];
    let before = dexhand_tests::allocation_count();
    walls
        .add_contact_torques(&model, &pressed, &[0.0; 4], &mut tau)
        .unwrap();
    assert_eq!(dexhand_tests::allocation_count() - before, 0);
    let expected = STIFFNESS * depth;
    assert!(
        (walls.forces()[0] - expected).abs() < 1e-9 * expected,
        "{} N vs k δ = {expected} N",
        walls.forces()[0]
    );
    let e = TipWalls::at_posture(&model, &q, &[nalgebra::Vector3::x()], -1.0, 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tip wall of finger") && e.contains("stiffness"),
        "{e}"
    );
}
