//! Workspace sampling against closed-form reach and extents.

use hand_kinematics::Pose;
use hand_kinematics::{
    builtin, sample_workspace, Data, FrameKind, JointDynamics, JointKind, JointLimits, JointSpec,
    LinkInertia, Model, ModelBuilder, WorkspaceOptions,
};
use nalgebra::{Point3, Vector3};

fn sample(model: &Model, samples: usize, seed: u64) -> Vec<hand_kinematics::FingerWorkspace> {
    let mut data = Data::new(model);
    sample_workspace(model, &mut data, &WorkspaceOptions::new(samples, seed)).unwrap()
}

#[test]
fn a_one_joint_finger_sweeps_an_arc_of_its_radius() {
    // Revolute about z through the origin, tip at (r, 0, h): the tip stays
    // on the circle of radius r at height h, at angles within the limits.
    let (r, h, lower, upper) = (0.04, 0.01, -1.0, 2.0);
    let mut b = ModelBuilder::new("one_joint");
    let j = b
        .add_joint(JointSpec::revolute(
            "hinge",
            None,
            Pose::identity(),
            Vector3::z(),
            lower,
            upper,
        ))
        .unwrap();
    let tip = b
        .add_frame(
            "tip",
            Some(j),
            Pose::translation(r, 0.0, h),
            FrameKind::Fingertip,
        )
        .unwrap();
    b.add_finger("only", tip).unwrap();
    let model = b.build().unwrap();
    let ws = sample(&model, 500, 3);
    assert_eq!(ws.len(), 1);
    let w = &ws[0];
    assert_eq!(w.points.len(), 500);
    for p in &w.points {
        assert!((p.x.hypot(p.y) - r).abs() < 1e-15);
        assert!((p.z - h).abs() < 1e-15);
        let angle = p.y.atan2(p.x);
        assert!((lower - 1e-12..=upper + 1e-12).contains(&angle), "{angle}");
    }
    // The arc from −1 to 2 rad passes through angles 0 and π/2:
    // x ∈ [r cos 2, r], y ∈ [r sin(−1), r].
    assert!(w.max.x <= r && w.max.x > r - 1e-4);
    assert!(w.max.y <= r && w.max.y > r - 1e-4);
    assert!(w.min.x >= r * 2f64.cos() && w.min.x < r * 2f64.cos() + 1e-3);
    assert!(w.min.y >= r * (-1f64).sin() && w.min.y < r * (-1f64).sin() + 1e-3);
    assert!(w.hull_volume.abs() < 1e-15, "a flat arc has no volume");
    // One joint: a single singular value, η = 1 everywhere, w = r.
    assert!((w.mean_inverse_condition - 1.0).abs() < 1e-12);
    assert!((w.mean_manipulability - r).abs() < 1e-12);
}

#[test]
fn seed_finger_reach_and_extent_match_the_dh_closed_forms() {
    // Standard D-H, d1 = 10 mm, α1 = 90°, a2 = 30, a3 = 25, d4 = 5 mm:
    // the tip is (0, 0, d1) + u x1 + v ẑ + d4 z1 with
    // (u, v) = a2 e^{iθ2} + a3 e^{i(θ2+θ3)}, so its distance from joint 2's
    // origin (0, 0, d1) is √(a2² + a3² + 2 a2 a3 cos θ3 + d4²) ∈
    // [√(30² + 25² + 5²), √(55² + 5²)] mm for θ3 ∈ [0, 90°], and its height
    // is d1 + v ∈ [d1, d1 + a2 + a3] = [10, 65] mm for θ2, θ3 ∈ [0, 90°].
    let model = builtin::seed_finger().unwrap();
    let w = &sample(&model, 4000, 11)[0];
    let joint2 = Point3::new(0.0, 0.0, 0.010);
    let max_reach = (0.055f64.powi(2) + 0.005f64.powi(2)).sqrt();
    let min_reach = (0.030f64.powi(2) + 0.025f64.powi(2) + 0.005f64.powi(2)).sqrt();
    let reach: Vec<f64> = w.points.iter().map(|p| (p - joint2).norm()).collect();
    let farthest = reach.iter().copied().fold(0.0, f64::max);
    let nearest = reach.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        farthest <= max_reach + 1e-12 && farthest > max_reach - 1e-4,
        "{farthest}"
    );
    assert!(
        nearest >= min_reach - 1e-12 && nearest < min_reach + 1e-3,
        "{nearest}"
    );
    assert!(
        w.min.z >= 0.010 - 1e-12 && w.min.z < 0.010 + 5e-3,
        "{}",
        w.min.z
    );
    assert!(
        w.max.z <= 0.065 + 1e-12 && w.max.z > 0.065 - 5e-3,
        "{}",
        w.max.z
    );
    // A solid (not flat) cloud: its hull has a volume, below that of the
    // box of its extents.
    let box_volume = (w.max - w.min).iter().product::<f64>();
    assert!(w.hull_volume > 0.0 && w.hull_volume < box_volume);
    assert!(w.min_inverse_condition <= w.mean_inverse_condition);
    assert!((0.0..=1.0).contains(&w.mean_inverse_condition));
}

#[test]
fn a_cartesian_finger_fills_its_box() {
    // Three prismatic joints along x, y, z with limits [0, a], [0, b], [0, c]:
    // the workspace is the box, of volume abc; the hull of the samples lies
    // inside it and fills most of it. J = I: η = 1, w = 1.
    let (a, b_len, c) = (0.03, 0.02, 0.01);
    let mut b = ModelBuilder::new("cartesian");
    let mut parent = None;
    for (name, axis, upper) in [
        ("x", Vector3::x(), a),
        ("y", Vector3::y(), b_len),
        ("z", Vector3::z(), c),
    ] {
        let j = b
            .add_joint(JointSpec {
                name: name.into(),
                body_name: format!("{name}_link"),
                parent,
                placement: Pose::identity(),
                kind: JointKind::Prismatic,
                axis,
                limits: JointLimits::position(0.0, upper),
                inertia: LinkInertia::zero(),
                dynamics: JointDynamics::default(),
            })
            .unwrap();
        parent = Some(j);
    }
    let tip = b
        .add_frame("tip", parent, Pose::identity(), FrameKind::Fingertip)
        .unwrap();
    b.add_finger("slide", tip).unwrap();
    let model = b.build().unwrap();
    let w = &sample(&model, 3000, 5)[0];
    let volume = a * b_len * c;
    assert!(w.hull_volume <= volume * (1.0 + 1e-9));
    assert!(
        w.hull_volume > 0.85 * volume,
        "{} vs {volume}",
        w.hull_volume
    );
    assert!((w.mean_inverse_condition - 1.0).abs() < 1e-12);
    assert!((w.mean_manipulability - 1.0).abs() < 1e-12);
}

#[test]
fn same_seed_same_cloud_other_seed_other_cloud() {
    let model = builtin::seed_hand().unwrap();
    let first = sample(&model, 300, 42);
    let again = sample(&model, 300, 42);
    let other = sample(&model, 300, 43);
    assert_eq!(first, again);
    assert_ne!(first[0].points, other[0].points);
    let names: Vec<&str> = first.iter().map(|w| w.name.as_str()).collect();
    assert_eq!(names, ["thumb", "index", "middle", "ring", "little"]);
}

#[test]
fn zero_samples_or_foreign_data_are_errors() {
    let model = builtin::seed_finger().unwrap();
    let mut data = Data::new(&model);
    let err = sample_workspace(&model, &mut data, &WorkspaceOptions::new(0, 0)).unwrap_err();
    assert!(err.to_string().contains("workspace samples"), "{err}");
    let hand = builtin::seed_hand().unwrap();
    assert!(sample_workspace(&hand, &mut data, &WorkspaceOptions::default()).is_err());
}
