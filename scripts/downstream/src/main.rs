//! A downstream user of the packaged dexhand crates: forward kinematics,
//! RNEA against gravity, a PD torque, an FMU build, an MLP prediction, a
//! 3D view page, a box on a table, one bad argument matched the same way
//! from three crates, an experiment's refused field and a PNG plot, each
//! checked;
//! exits non-zero on the first failure.

use std::error::Error;
use std::path::Path;

use hand_check::{InputError, InputErrorSource};
use hand_control::{Controller, Pid, Reference, State};
use hand_experiments::track::{run_track, TrackConfig};
use hand_dynamics::{gravity, rnea, DynamicsData};
use hand_fmu::package::{build_fmu_with, locate_library};
use hand_fmu::{FmiVersion, Settings};
use hand_kinematics::{builtin, forward_kinematics, Data};
use hand_nn::{Activation, Architecture, LayerSpec, Mlp, MlpWorkspace};
use hand_plot::{plot_force_prediction, ForceSeries};
use hand_sim::{SimObject, SimWorld};
use hand_view::{page_html, Scene, ThreeSource};

fn main() -> Result<(), Box<dyn Error>> {
    let out_dir = std::env::args()
        .nth(1)
        .ok_or("usage: dexhand-downstream OUT_DIR")?;
    let model = builtin::seed_hand()?;
    let n = model.nq();
    let q = model.neutral();

    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, q.as_slice())?;
    let tip = data.frame_poses[model.fingers()[1].tip_frame]
        .translation
        .vector;
    if !(tip.norm() > 0.05 && tip.norm() < 0.3) {
        return Err(format!("index tip at {tip}: not on a hand-sized hand").into());
    }

    let mut dynamics = DynamicsData::new(&model);
    let zero = vec![0.0; n];
    let tau = rnea(&model, &mut dynamics, q.as_slice(), &zero, &zero)?.to_vec();
    let g = gravity(&model, &mut dynamics, q.as_slice())?.to_vec();
    let largest = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest == 0.0
        || tau
            .iter()
            .zip(&g)
            .any(|(a, b)| (a - b).abs() > 1e-12 * largest)
    {
        return Err(format!("RNEA(q, 0, 0) = {tau:?} differs from G(q) = {g:?}").into());
    }

    let mut pd = Pid::pd(&model, &vec![2.0; n], &vec![0.01; n])?;
    let target = vec![0.1; n];
    let reference = Reference::hold(&model, &target)?;
    let mut torque = vec![0.0; n];
    pd.torque(
        &model,
        &mut dynamics,
        &State::new(0.0, q.as_slice(), &zero),
        &reference,
        &mut torque,
    )?;
    if (0..n).any(|i| (torque[i] - 2.0 * (target[i] - q[i])).abs() > 1e-12) {
        return Err(format!("PD torque {torque:?}").into());
    }

    let library = locate_library()?;
    let fmu = Path::new(&out_dir).join("seed_hand.fmu");
    build_fmu_with(
        &model,
        Settings::default(),
        FmiVersion::Fmi2,
        &library,
        &fmu,
    )?;
    let bytes = std::fs::read(&fmu)?;
    if !bytes.starts_with(b"PK") {
        return Err(format!("{} is not a zip archive", fmu.display()).into());
    }

    let arch = Architecture::new(
        8,
        &[LayerSpec::new(10, Activation::Sigmoid)],
        LayerSpec::new(1, Activation::Linear),
    )?;
    let mlp = Mlp::new(
        arch.clone(),
        nalgebra::DVector::from_element(arch.n_params(), 0.1),
    )?;
    let mut workspace = MlpWorkspace::new(&arch);
    // Every hidden neuron sees 0.1 (1 + 8·0.2) = 0.26; the output is
    // 0.1 (1 + 10 σ(0.26)).
    let expected = 0.1 * (1.0 + 10.0 / (1.0 + (-0.26f64).exp()));
    let force = mlp.forward(&[0.2; 8], &mut workspace)?[0];
    if (force - expected).abs() > 1e-12 {
        return Err(format!("MLP prediction {force} vs {expected}").into());
    }

    let page = page_html(&Scene::new(&model)?, &ThreeSource::Cdn)?;
    if !(page.contains("<html") && page.contains("seed_hand")) {
        return Err("the view page lacks its HTML or the model's name".into());
    }

    // A 200 g box resting on the table carries m g.
    let mut world = SimWorld::with_table(nalgebra::Vector3::new(0.0, 0.0, -9.81), 1e-3)?;
    let block: SimObject = "box:x=40mm,y=40mm,z=20mm,m=200g".parse()?;
    let handle = world.add_object(&block, &nalgebra::Isometry3::translation(0.0, 0.0, 0.0101))?;
    for _ in 0..500 {
        world.step()?;
    }
    let weight = world.table_force(handle).z;
    if (weight - 0.2 * 9.81).abs() > 0.01 * 0.2 * 9.81 {
        return Err(format!("table force {weight} N vs m g = {} N", 0.2 * 9.81).into());
    }

    // q one entry short: the same InputError from hand-kinematics,
    // hand-dynamics and hand-control.
    let short = vec![0.0; n - 1];
    let errors: [Box<dyn Error>; 3] = [
        forward_kinematics(&model, &mut data, &short).unwrap_err().into(),
        rnea(&model, &mut dynamics, &short, &zero, &zero).unwrap_err().into(),
        pd.torque(
            &model,
            &mut dynamics,
            &State::new(0.0, &short, &zero),
            &reference,
            &mut torque,
        )
        .unwrap_err()
        .into(),
    ];
    for e in &errors {
        let found = e.as_ref().input_error();
        if !matches!(found, Some(InputError::LengthMismatch { expected, got, .. }) if *expected == n && *got == n - 1)
        {
            return Err(format!("`{e}` is not q's length mismatch ({found:?})").into());
        }
    }

    // An experiment names the configuration field it refuses.
    let mut config = TrackConfig::default();
    config.finger = "sixth".into();
    let refused = run_track(builtin::by_name("biomimetic_hand")?, &config).unwrap_err();
    if refused.input() != "finger"
        || !matches!(refused.input_error(), Some(InputError::InvalidParameter { .. }))
    {
        return Err(format!("run_track with finger `sixth`: {refused}").into());
    }

    // A PNG plot with the embedded font.
    let png = Path::new(&out_dir).join("force.png");
    let series = ForceSeries {
        name: "ramp".into(),
        measured: (0..20).map(|k| 0.05 * k as f64).collect(),
        predicted: (0..20).map(|k| 0.045 * k as f64).collect(),
    };
    plot_force_prediction(&png, "downstream", &[series])?;
    let png_bytes = std::fs::read(&png)?;
    if png_bytes.get(1..4) != Some(b"PNG".as_slice()) {
        return Err(format!("{} is not a PNG", png.display()).into());
    }

    println!(
        "downstream: FK, RNEA = G, PD, FMU ({} bytes), MLP ({force:.6}), a view page ({} bytes), a box on a table ({weight:.4} N), one InputError from three crates, an experiment's refused field and a PNG ({} bytes) through the packaged crates: OK",
        bytes.len(),
        page.len(),
        png_bytes.len()
    );
    Ok(())
}
