//! Signed distances between shapes against closed forms and the laws of a
//! distance: symmetry, d ≤ distance of any two interior points, d ≥ the
//! bounding-sphere gap, witnesses inside their shapes and d = ‖w_B − w_A‖.

use approx::assert_relative_eq;
use hand_kinematics::shape_distance;
use hand_kinematics::Pose;
use hand_kinematics::Shape;
use nalgebra::{Point3, Rotation3, Translation3, Vector3};
use proptest::prelude::*;

fn unit(v: Vector3<f64>) -> Vector3<f64> {
    if v.norm() < 1e-3 {
        Vector3::x()
    } else {
        v.normalize()
    }
}

fn pose(t: [f64; 3], r: [f64; 3]) -> Pose {
    Pose::new(Vector3::from(t), Vector3::from(r))
}

fn vec3(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

/// A random primitive (sizes in metres, a few centimetres).
fn any_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.002..0.03f64).prop_map(|radius| Shape::Sphere { radius }),
        (0.0..0.03f64, 0.002..0.02f64).prop_map(|(half_length, radius)| Shape::Capsule {
            half_length,
            radius
        }),
        vec3(0.002, 0.03).prop_map(|h| Shape::Cuboid {
            half_extents: Vector3::from(h)
        }),
        (0.002..0.03f64, 0.002..0.02f64).prop_map(|(half_length, radius)| Shape::Cylinder {
            half_length,
            radius
        }),
    ]
}

/// Bounding radius about the shape origin (which is inside the shape).
fn bounding_radius(s: &Shape) -> f64 {
    match s {
        Shape::Sphere { radius } => *radius,
        Shape::Capsule {
            half_length,
            radius,
        } => half_length + radius,
        Shape::Cuboid { half_extents } => half_extents.norm(),
        Shape::Cylinder {
            half_length,
            radius,
        } => (half_length * half_length + radius * radius).sqrt(),
        Shape::ConvexHull { .. } => unreachable!("not generated"),
    }
}

/// Independent containment test in the shape frame, with slack `tol`.
fn contains(s: &Shape, pose: &Pose, world: &Point3<f64>, tol: f64) -> bool {
    let p = pose.inverse_transform_point(world);
    match s {
        Shape::Sphere { radius } => p.coords.norm() <= radius + tol,
        Shape::Capsule {
            half_length,
            radius,
        } => {
            let z = p.z.clamp(-half_length, *half_length);
            (p.coords - Vector3::new(0.0, 0.0, z)).norm() <= radius + tol
        }
        Shape::Cuboid { half_extents } => (0..3).all(|k| p[k].abs() <= half_extents[k] + tol),
        Shape::Cylinder {
            half_length,
            radius,
        } => p.z.abs() <= half_length + tol && p.xy().coords.norm() <= radius + tol,
        Shape::ConvexHull { .. } => unreachable!("not generated"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn distance_laws(a in any_shape(), b in any_shape(),
                     ta in vec3(-0.05, 0.05), ra in vec3(-3.0, 3.0),
                     tb in vec3(-0.05, 0.05), rb in vec3(-3.0, 3.0)) {
        let (pa, pb) = (pose(ta, ra), pose(tb, rb));
        let ab = shape_distance(&a, &pa, &b, &pb).unwrap();
        let ba = shape_distance(&b, &pb, &a, &pa).unwrap();
        // Symmetric, witnesses swapped.
        prop_assert!((ab.distance - ba.distance).abs() < 1e-7 * (1.0 + ab.distance.abs()).max(1e-2),
            "d(A,B) = {} but d(B,A) = {}", ab.distance, ba.distance);
        // The shape origins are interior points: d ≤ ‖o_A − o_B‖.
        let centres = (pa.translation.vector - pb.translation.vector).norm();
        prop_assert!(ab.distance <= centres + 1e-12);
        // Bounding spheres: d ≥ ‖o_A − o_B‖ − ρ_A − ρ_B, so d ≥ 0 when they are apart.
        let gap = centres - bounding_radius(&a) - bounding_radius(&b);
        prop_assert!(ab.distance >= gap - 1e-9);
        if gap > 0.0 {
            prop_assert!(ab.distance >= 0.0);
        }
        if ab.distance > 1e-6 {
            // Separated: the witnesses realise the distance and lie in their shapes.
            let w = ab.point_second - ab.point_first;
            prop_assert!((w.norm() - ab.distance).abs() < 1e-9);
            prop_assert!((w - ab.normal * ab.distance).norm() < 1e-9);
            prop_assert!(contains(&a, &pa, &ab.point_first, 1e-9));
            prop_assert!(contains(&b, &pb, &ab.point_second, 1e-9));
            prop_assert!((ab.point_first - ba.point_second).norm() < 1e-5 * (1.0 + ab.distance));
        }
        prop_assert!((ab.normal.norm() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn two_spheres_apart_by_d(d in 0.0..0.05f64, r1 in 0.001..0.03f64, r2 in 0.001..0.03f64,
                              dir in vec3(-1.0, 1.0), c in vec3(-0.1, 0.1)) {
        let u = unit(Vector3::from(dir));
        let c1 = Vector3::from(c);
        let c2 = c1 + u * (r1 + r2 + d);
        let s = shape_distance(&Shape::Sphere { radius: r1 }, &Pose::translation(c1.x, c1.y, c1.z),
                               &Shape::Sphere { radius: r2 }, &Pose::translation(c2.x, c2.y, c2.z)).unwrap();
        prop_assert!((s.distance - d).abs() < 1e-12);
        prop_assert!((s.point_first.coords - (c1 + u * r1)).norm() < 1e-12);
        prop_assert!((s.point_second.coords - (c2 - u * r2)).norm() < 1e-12);
    }

    #[test]
    fn two_parallel_capsules_apart_by_d(d in -0.004..0.05f64, h1 in 0.0..0.03f64, h2 in 0.0..0.03f64,
                                        r1 in 0.002..0.02f64, r2 in 0.002..0.02f64,
                                        slide in -0.9..0.9f64, rot in vec3(-3.0, 3.0), c in vec3(-0.1, 0.1)) {
        // Both along the frame's z, offset along x by r1 + r2 + d and slid along z
        // by less than the overlap of their segments: d is exact, even when negative.
        let frame = pose(c, rot);
        let overlap = h1.min(h2);
        let a = frame;
        let b = frame * Pose::translation(r1 + r2 + d, 0.0, slide * overlap);
        let s = shape_distance(&Shape::Capsule { half_length: h1, radius: r1 }, &a,
                               &Shape::Capsule { half_length: h2, radius: r2 }, &b).unwrap();
        prop_assert!((s.distance - d).abs() < 1e-12, "{} vs {}", s.distance, d);
    }

    #[test]
    fn box_and_sphere_apart_by_d(d in 0.0..0.05f64, h in vec3(0.005, 0.03), r in 0.001..0.03f64,
                                 face in 0usize..6, u in -0.9..0.9f64, v in -0.9..0.9f64,
                                 rot in vec3(-3.0, 3.0), c in vec3(-0.1, 0.1)) {
        // Sphere centre above face `face`, within the face, at height d + r.
        let axis = face % 3;
        let sign = if face < 3 { 1.0 } else { -1.0 };
        let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
        let mut local = Vector3::zeros();
        local[axis] = sign * (h[axis] + d + r);
        local[i] = u * h[i];
        local[j] = v * h[j];
        let frame = pose(c, rot);
        let centre = frame * Point3::from(local);
        let s = shape_distance(&Shape::Cuboid { half_extents: Vector3::from(h) }, &frame,
                               &Shape::Sphere { radius: r }, &Pose::translation(centre.x, centre.y, centre.z)).unwrap();
        prop_assert!((s.distance - d).abs() < 1e-10, "{} vs {}", s.distance, d);
    }

    #[test]
    fn skew_capsules_match_the_segment_closed_form(h in 0.001..0.05f64, r1 in 0.001..0.01f64, r2 in 0.001..0.01f64,
                                                   gap in 0.0..0.03f64, angle in 0.2..2.9f64,
                                                   rot in vec3(-3.0, 3.0), c in vec3(-0.1, 0.1)) {
        // Segment A: x ∈ [−L, L] on the x axis. Segment B at height h, direction
        // at `angle` to x in the plane z = h, centred at (x0, 0, h).
        // Crossing case (x0 = 0): closest points (0,0,0), (0,0,h), d = h − r1 − r2.
        // Off-end case (x0 = L + gap, B ⟂ A): closest points (L,0,0), (L+gap,0,h),
        // d = √(gap² + h²) − r1 − r2.
        let l = 0.02;
        let frame = pose(c, rot);
        let cap_a = Shape::Capsule { half_length: l, radius: r1 };
        let cap_b = Shape::Capsule { half_length: 0.015, radius: r2 };
        // A capsule's axis is its local z: turn z onto x for A.
        let pose_a = frame * Pose::from_parts(Translation3::identity(),
            Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2));
        let along = |theta: f64| Rotation3::rotation_between(&Vector3::z(), &Vector3::new(theta.cos(), theta.sin(), 0.0))
            .unwrap();
        let crossing = frame * Pose::from_parts(Translation3::new(0.0, 0.0, h), along(angle));
        let s = shape_distance(&cap_a, &pose_a, &cap_b, &crossing).unwrap();
        prop_assert!((s.distance - (h - r1 - r2)).abs() < 1e-12, "crossing: {} vs {}", s.distance, h - r1 - r2);
        let off = frame * Pose::from_parts(Translation3::new(l + gap, 0.0, h), along(std::f64::consts::FRAC_PI_2));
        let s = shape_distance(&cap_a, &pose_a, &cap_b, &off).unwrap();
        let expected = (gap * gap + h * h).sqrt() - r1 - r2;
        prop_assert!((s.distance - expected).abs() < 1e-12, "off-end: {} vs {}", s.distance, expected);
        let w_a = frame * Point3::new(l, 0.0, 0.0);
        let w_b = frame * Point3::new(l + gap, 0.0, h);
        let n = (w_b - w_a).normalize();
        prop_assert!((s.point_first - (w_a + n * r1)).norm() < 1e-12);
        prop_assert!((s.point_second - (w_b - n * r2)).norm() < 1e-12);
    }
}

#[test]
fn penetrating_spheres_report_minus_the_depth() {
    let s = shape_distance(
        &Shape::Sphere { radius: 0.01 },
        &Pose::identity(),
        &Shape::Sphere { radius: 0.02 },
        &Pose::translation(0.0, 0.025, 0.0),
    )
    .unwrap();
    assert_relative_eq!(s.distance, -0.005, epsilon = 1e-15);
}

#[test]
fn overlapping_boxes_get_the_epa_penetration_depth() {
    // Unit cubes overlapping by 0.1 along x (cores overlap: EPA path).
    let cube = Shape::Cuboid {
        half_extents: Vector3::repeat(0.5),
    };
    let s = shape_distance(
        &cube,
        &Pose::identity(),
        &cube,
        &Pose::translation(0.9, 0.2, 0.1),
    )
    .unwrap();
    assert_relative_eq!(s.distance, -0.1, epsilon = 1e-6);
    assert_relative_eq!(s.normal.x.abs(), 1.0, epsilon = 1e-6);
}

#[test]
fn capsule_axis_inside_a_box_gets_a_penetration_depth() {
    // Capsule (r = 1 cm) lying along x at height 2 cm inside a box whose top is at 3 cm:
    // the axis is inside the box, deepest escape is up: depth = 3 − 2 + 1 = 2 cm.
    let slab = Shape::Cuboid {
        half_extents: Vector3::new(0.1, 0.1, 0.03),
    };
    let along_x = Pose::from_parts(
        Translation3::new(0.0, 0.0, 0.02),
        Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
    );
    let s = shape_distance(
        &slab,
        &Pose::identity(),
        &Shape::Capsule {
            half_length: 0.02,
            radius: 0.01,
        },
        &along_x,
    )
    .unwrap();
    assert_relative_eq!(s.distance, -0.02, epsilon = 1e-6);
}

#[test]
fn cylinder_axis_is_local_z() {
    let cyl = Shape::Cylinder {
        half_length: 0.05,
        radius: 0.01,
    };
    let ball = Shape::Sphere { radius: 0.002 };
    // Beyond the cap along z: d = 0.06 − 0.05 − 0.002.
    let s = shape_distance(
        &cyl,
        &Pose::identity(),
        &ball,
        &Pose::translation(0.0, 0.0, 0.06),
    )
    .unwrap();
    assert_relative_eq!(s.distance, 0.008, epsilon = 1e-12);
    // Beside the barrel along y: d = 0.03 − 0.01 − 0.002.
    let s = shape_distance(
        &cyl,
        &Pose::identity(),
        &ball,
        &Pose::translation(0.0, 0.03, 0.04),
    )
    .unwrap();
    assert_relative_eq!(s.distance, 0.018, epsilon = 1e-9);
}

#[test]
fn convex_hull_of_a_cube_matches_the_cuboid() {
    let h = Vector3::new(0.01, 0.02, 0.03);
    let mut vertices = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                vertices.push(Point3::new(sx * h.x, sy * h.y, sz * h.z));
            }
        }
    }
    // An interior point must not change the hull.
    vertices.push(Point3::new(0.001, 0.0, -0.002));
    let hull = Shape::ConvexHull { vertices };
    let cuboid = Shape::Cuboid { half_extents: h };
    let ball = Shape::Sphere { radius: 0.005 };
    for (k, at) in [
        Vector3::new(0.03, 0.005, 0.0),
        Vector3::new(0.02, 0.03, 0.04),
        Vector3::new(-0.004, -0.001, -0.05),
    ]
    .iter()
    .enumerate()
    {
        let p = Pose::translation(at.x, at.y, at.z);
        let rot = Pose::rotation(Vector3::new(0.3, -0.2, 0.1));
        let a = shape_distance(&hull, &rot, &ball, &p).unwrap();
        let b = shape_distance(&cuboid, &rot, &ball, &p).unwrap();
        assert_relative_eq!(a.distance, b.distance, epsilon = 1e-9);
        assert!(a.distance > 0.0, "case {k}");
    }
}

#[test]
fn degenerate_shapes_are_errors() {
    let ball = Shape::Sphere { radius: 0.01 };
    let id = Pose::identity();
    let collinear = Shape::ConvexHull {
        vertices: (0..5).map(|k| Point3::new(k as f64, 0.0, 0.0)).collect(),
    };
    assert!(shape_distance(&collinear, &id, &ball, &id).is_err());
    let zero_box = Shape::Cuboid {
        half_extents: Vector3::new(0.01, 0.0, 0.01),
    };
    assert!(shape_distance(&zero_box, &id, &ball, &id).is_err());
    let nan_pose = Pose::translation(f64::NAN, 0.0, 0.0);
    let err = shape_distance(&ball, &nan_pose, &ball, &id).unwrap_err();
    assert!(err.to_string().contains("first shape"), "{err}");
}

#[test]
fn crossing_capsule_axes_get_the_epa_depth_r1_plus_r2() {
    // Perpendicular capsules whose axes intersect: the cores touch, so the
    // depth comes from EPA; pushing one off along the common normal by
    // r1 + r2 separates them, so d = −(r1 + r2).
    let (r1, r2) = (0.007, 0.005);
    let along_x = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
    );
    let along_y = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    let s = shape_distance(
        &Shape::Capsule {
            half_length: 0.03,
            radius: r1,
        },
        &along_x,
        &Shape::Capsule {
            half_length: 0.02,
            radius: r2,
        },
        &along_y,
    )
    .unwrap();
    assert_relative_eq!(s.distance, -(r1 + r2), epsilon = 1e-6);
    assert_relative_eq!(s.normal.z.abs(), 1.0, epsilon = 1e-3);
}
