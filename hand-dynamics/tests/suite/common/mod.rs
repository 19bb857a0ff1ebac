//! Matrix helpers shared by the operational-space and task-dynamics tests,
//! and the random hands of the derivative and batch tests.

pub mod differences;

use hand_kinematics::{
    FrameKind, JointDynamics, JointKind, JointSpec, LinkInertia, Model, ModelBuilder, Pose,
};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Translation3, Vector3};
use rand::{Rng, SeedableRng};

/// The square sub-matrix of `m` on the rows and columns `coords`.
pub fn block(m: &DMatrix<f64>, coords: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(coords.len(), coords.len(), |r, c| m[(coords[r], coords[c])])
}

/// The entries `coords` of `v`.
pub fn pick(v: &[f64], coords: &[usize]) -> DVector<f64> {
    DVector::from_iterator(coords.len(), coords.iter().map(|&c| v[c]))
}

/// max |a − b| relative to the larger max |entry| of the two.
pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / a.abs().max().max(b.abs().max()).max(1e-300)
}

/// A random hand: an optional palm joint carrying three fingers of two to
/// four joints (revolute about random axes, one in five of those outside
/// a mimic pair prismatic), random
/// placements, masses, inertias, damping, friction and armature, random
/// gravity, and mimic joints (θ_f = r θ_l + θ₀) in two fingers.
pub fn random_hand(seed: u64) -> Model {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut b = ModelBuilder::new("random_hand");
    let unit = |rng: &mut rand_chacha::ChaCha8Rng| {
        Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .try_normalize(1e-3)
        .unwrap_or(Vector3::z())
    };
    let joint = |b: &mut ModelBuilder,
                 rng: &mut rand_chacha::ChaCha8Rng,
                 name: String,
                 parent: Option<usize>,
                 prismatic: bool| {
        let placement = Pose::from_parts(
            Translation3::new(
                rng.random_range(-0.05..0.05),
                rng.random_range(-0.05..0.05),
                rng.random_range(-0.05..0.05),
            ),
            Rotation3::from_euler_angles(
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                rng.random_range(-3.0..3.0),
            ),
        );
        let axis = unit(rng);
        let mut spec = JointSpec::revolute(name, parent, placement, axis, -1.0, 1.0);
        if prismatic && rng.random_bool(0.2) {
            spec.kind = JointKind::Prismatic;
        }
        let a = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        spec.inertia = LinkInertia {
            mass: rng.random_range(0.01..0.2),
            com: Vector3::new(
                rng.random_range(-0.03..0.03),
                rng.random_range(-0.03..0.03),
                rng.random_range(-0.03..0.03),
            ),
            inertia: (a * a.transpose() + Matrix3::identity()) * 1e-5,
        };
        spec.dynamics = JointDynamics {
            damping: rng.random_range(0.0..0.05),
            friction: rng.random_range(0.0..0.02),
            armature: rng.random_range(0.0..1e-3),
        };
        b.add_joint(spec).unwrap()
    };
    let palm = rng
        .random_bool(0.5)
        .then(|| joint(&mut b, &mut rng, "palm".into(), None, true));
    for f in 0..3 {
        let mut parent = palm;
        let count = rng.random_range(2..=4);
        for k in 0..count {
            // The mimic pair (the last two) shares one kind.
            let prismatic = f == 2 || k + 2 < count;
            parent = Some(joint(
                &mut b,
                &mut rng,
                format!("f{f}_j{k}"),
                parent,
                prismatic,
            ));
        }
        let tip = b
            .add_frame(
                format!("f{f}_tip"),
                parent,
                Pose::identity(),
                FrameKind::Fingertip,
            )
            .unwrap();
        b.add_finger(format!("f{f}"), tip).unwrap();
        if f < 2 {
            let ratio = rng.random_range(0.3..1.2) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let offset = rng.random_range(-0.3..0.3);
            b.add_coupling(
                format!("f{f}_j{}", count - 1),
                format!("f{f}_j{}", count - 2),
                ratio,
                offset,
            );
        }
    }
    b.set_gravity(unit(&mut rng) * 9.81);
    b.build().unwrap()
}
