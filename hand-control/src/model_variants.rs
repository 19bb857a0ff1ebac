//! Plant variants for robustness experiments: a point-mass payload at a
//! fingertip and a model with every link's mass scaled (model error).
//!
//! Both edit a copy through `Model::set_link_inertia`, which checks each
//! inertia as the model builder does.

use hand_kinematics::{LinkInertia, Model};
use nalgebra::Matrix3;

use crate::error::{check_non_negative, invalid, Result};

/// `model` with a point mass `mass` (kg, finite ≥ 0) rigidly attached at the
/// fingertip frame of finger `finger`: the distal body's inertia becomes the
/// merge of its own and the point's (parallel-axis theorem, see
/// [`LinkInertia::merged`]). Kinematics, names and couplings are unchanged,
/// so a controller built on `model` runs on the result as it is.
///
/// ```
/// use hand_control::model_variants::with_tip_payload;
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let loaded = with_tip_payload(&model, "finger", 0.1).unwrap();
/// let mass = |m: &hand_kinematics::Model| m.joints().iter().map(|j| j.inertia.mass).sum::<f64>();
/// assert!((mass(&loaded) - mass(&model) - 0.1).abs() < 1e-12);
/// ```
pub fn with_tip_payload(model: &Model, finger: &str, mass: f64) -> Result<Model> {
    check_non_negative(&format!("payload mass at finger `{finger}`"), mass)?;
    let Some(f) = model.fingers().iter().find(|f| f.name == finger) else {
        let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
        return Err(invalid(
            format!("payload finger `{finger}`"),
            format!("model `{}` has the fingers {names:?}", model.name),
        )
        .into());
    };
    let frame = &model.frames()[f.tip_frame];
    let Some(body) = frame.parent else {
        return Err(invalid(
            format!("payload finger `{finger}`"),
            "its tip frame is on the palm",
        )
        .into());
    };
    let point = LinkInertia {
        mass,
        com: frame.placement.translation.vector,
        inertia: Matrix3::zeros(),
    };
    let merged = model.joints()[body].inertia.merged(&point);
    edit_inertias(model, |j, inertia| {
        if j == body {
            *inertia = merged;
        }
    })
}

/// `model` with the mass and rotational inertia of every link multiplied by
/// `factor` (finite > 0; centres of mass, rotor armature, damping and
/// friction unchanged): the ±30 % parameter error of a controller built on
/// the nominal model.
///
/// ```
/// use hand_control::model_variants::with_scaled_masses;
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let heavy = with_scaled_masses(&model, 1.3).unwrap();
/// assert!((heavy.joints()[1].inertia.mass - 1.3 * model.joints()[1].inertia.mass).abs() < 1e-15);
/// ```
pub fn with_scaled_masses(model: &Model, factor: f64) -> Result<Model> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(invalid(
            "mass scale factor",
            format!("{factor} is not a finite value > 0"),
        )
        .into());
    }
    edit_inertias(model, |_, inertia| {
        inertia.mass *= factor;
        inertia.inertia *= factor;
    })
}

fn edit_inertias(model: &Model, mut edit: impl FnMut(usize, &mut LinkInertia)) -> Result<Model> {
    let mut edited = model.clone();
    for j in 0..model.nj() {
        let mut inertia = model.joints()[j].inertia;
        edit(j, &mut inertia);
        edited.set_link_inertia(j, inertia)?;
    }
    Ok(edited)
}
