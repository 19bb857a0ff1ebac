//! Grasp analysis against the scipy reference fixture and against physics:
//! force closure of textbook grasps, ε monotone in μ, balancing forces in
//! the cones, and invariance of the wrench-space quality under rotation.

use std::f64::consts::PI;

use hand_control::grasp::hull::convex_hull_6d;
use hand_control::grasp::wrench_space::wrench_hull;
use hand_control::grasp::{
    distribute_forces, grasp_matrix, grasp_quality, grasp_quality_under_loads, primitive_wrenches,
    Contact, DistributionObjective, FrictionCone, GraspQualityOptions,
};
use hand_control::ControlError;
use nalgebra::{DVector, Matrix6, Rotation3, Vector3, Vector6};
use proptest::prelude::*;
use serde_json::Value;

fn fixture() -> Value {
    let text = include_str!("../fixtures/grasp_quality.json");
    serde_json::from_str(text).expect("the fixture is JSON")
}

fn vec3(v: &Value) -> Vector3<f64> {
    let a: Vec<f64> = serde_json::from_value(v.clone()).expect("3-vector");
    Vector3::new(a[0], a[1], a[2])
}

fn fixture_contacts(case: &Value) -> Vec<Contact> {
    case["contacts"]
        .as_array()
        .expect("contacts")
        .iter()
        .map(|c| {
            let p = vec3(&c["position"]);
            let n = vec3(&c["normal"]);
            match c.get("torsional_friction").and_then(Value::as_f64) {
                Some(gamma) => Contact::soft_finger(p, n, gamma),
                None => Contact::point(p, n),
            }
        })
        .collect()
}

fn fixture_options(case: &Value) -> GraspQualityOptions {
    {
        let mut config = GraspQualityOptions::default();
        config.mu = case["mu"].as_f64().expect("mu");
        config.edges = case["edges"].as_u64().expect("edges") as usize;
        config.torque_scale = case["torque_scale_given"].as_f64();
        config
    }
}

fn relative_close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn epsilon_and_volume_agree_with_scipy_convex_hull() {
    let fixture = fixture();
    let cases = fixture["cases"].as_array().expect("cases");
    assert!(cases.len() >= 10);
    let mut closures = 0;
    let mut worst = 0.0_f64;
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let quality = grasp_quality(&fixture_contacts(case), &fixture_options(case)).unwrap();
        let epsilon = case["epsilon"].as_f64().unwrap();
        let volume = case["volume"].as_f64().unwrap();
        assert_eq!(
            quality.force_closure,
            case["force_closure"].as_bool().unwrap(),
            "{name}"
        );
        assert_eq!(
            quality.wrench_count as u64,
            case["wrench_count"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(
            quality.rank as u64,
            case["rank"].as_u64().unwrap(),
            "{name}"
        );
        assert!(
            relative_close(
                quality.torque_scale,
                case["torque_scale"].as_f64().unwrap(),
                1e-14
            ),
            "{name}"
        );
        assert!(
            relative_close(quality.epsilon, epsilon, 1e-9) || quality.epsilon == epsilon,
            "{name}: ε {} vs scipy {epsilon}",
            quality.epsilon
        );
        assert!(
            relative_close(quality.volume, volume, 1e-9) || quality.volume == volume,
            "{name}: volume {} vs scipy {volume}",
            quality.volume
        );
        if let Some(bound) = case["min_vertex_norm"].as_f64() {
            assert!(quality.epsilon <= bound * (1.0 + 1e-12), "{name}");
        }
        closures += usize::from(quality.force_closure);
        for (ours, theirs) in [(quality.epsilon, epsilon), (quality.volume, volume)] {
            if theirs != 0.0 {
                worst = worst.max((ours - theirs).abs() / theirs.abs());
            }
        }
    }
    eprintln!("largest relative difference from scipy: {worst:.2e}");
    // The fixture mixes closure and non-closure sets.
    assert!(closures >= 4 && closures < cases.len(), "{closures}");
}

/// The load a grasp resists against a unit weight along −z through the
/// origin, against scipy's linprog on the same wrenches (an LP over the
/// hull's weights, no hull), and s ≥ ε.
#[test]
fn load_resistance_agrees_with_scipy_linprog() {
    let fixture = fixture();
    let mut compared = 0;
    for case in fixture["cases"].as_array().expect("cases") {
        let name = case["name"].as_str().expect("name");
        let down = Vector6::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
        let (quality, s) =
            grasp_quality_under_loads(&fixture_contacts(case), &fixture_options(case), &[down])
                .unwrap();
        let s = s[0];
        let reference = case["load_resistance_down"].as_f64().unwrap();
        assert!(
            (s - reference).abs() <= 1e-9 * reference.max(1.0),
            "{name}: s = {s} vs linprog {reference}"
        );
        assert!(s >= quality.epsilon - 1e-12, "{name}: s = {s} < ε");
        compared += usize::from(reference > 0.0);
    }
    assert!(compared >= 5, "{compared} cases with a load held");
}

/// Contacts at radius r along the unit directions, normals pointing inward.
fn on_sphere(radius: f64, directions: &[Vector3<f64>]) -> Vec<Contact> {
    directions
        .iter()
        .map(|d| {
            let d = d.normalize();
            Contact::point(d * radius, -d)
        })
        .collect()
}

fn options(mu: f64, edges: usize) -> GraspQualityOptions {
    {
        let mut config = GraspQualityOptions::default();
        config.mu = mu;
        config.edges = edges;
        config.torque_scale = None;
        config
    }
}

#[test]
fn an_antipodal_pair_needs_soft_fingers_for_force_closure() {
    let pair = on_sphere(0.05, &[Vector3::x(), -Vector3::x()]);
    let point = grasp_quality(&pair, &options(0.8, 8)).unwrap();
    // No point contact on the x axis exerts torque about x: rank 5.
    assert!(!point.force_closure);
    assert_eq!((point.epsilon, point.volume, point.rank), (0.0, 0.0, 5));
    let soft: Vec<Contact> = pair
        .iter()
        .map(|c| Contact::soft_finger(c.position, c.normal, 0.01))
        .collect();
    let soft_quality = grasp_quality(&soft, &options(0.8, 8)).unwrap();
    assert!(soft_quality.force_closure && soft_quality.epsilon > 0.0);
    assert_eq!(soft_quality.wrench_count, 32);
}

#[test]
fn well_placed_contacts_on_a_sphere_are_force_closure_and_one_sided_ones_are_not() {
    let tetrahedron = [
        Vector3::new(1.0, 1.0, 1.0),
        Vector3::new(1.0, -1.0, -1.0),
        Vector3::new(-1.0, 1.0, -1.0),
        Vector3::new(-1.0, -1.0, 1.0),
    ];
    let q = grasp_quality(&on_sphere(0.04, &tetrahedron), &options(0.4, 8)).unwrap();
    assert!(q.force_closure && q.epsilon > 0.05 && q.volume > 0.0);
    // Every contact on the upper cap pushes downwards: nothing holds the
    // object against a downward force.
    let cap = [
        Vector3::new(0.3, 0.0, 1.0),
        Vector3::new(-0.2, 0.3, 1.0),
        Vector3::new(-0.2, -0.3, 1.0),
        Vector3::new(0.0, 0.0, 1.0),
    ];
    let q = grasp_quality(&on_sphere(0.04, &cap), &options(0.3, 8)).unwrap();
    assert!(!q.force_closure && q.epsilon == 0.0 && q.volume > 0.0);
}

#[test]
fn epsilon_grows_with_friction() {
    let directions: Vec<Vector3<f64>> = (0..3)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / 3.0;
            Vector3::new(a.cos(), a.sin(), 0.3)
        })
        .collect();
    let contacts = on_sphere(0.05, &directions);
    // Below μ ≈ 0.35 this grasp is not force closure (ε = 0).
    assert_eq!(
        grasp_quality(&contacts, &options(0.3, 8)).unwrap().epsilon,
        0.0
    );
    let epsilons: Vec<f64> = [0.4, 0.5, 0.6, 0.8, 1.0]
        .iter()
        .map(|&mu| grasp_quality(&contacts, &options(mu, 8)).unwrap().epsilon)
        .collect();
    assert!(epsilons[0] > 0.0, "{epsilons:?}");
    for pair in epsilons.windows(2) {
        assert!(pair[1] > pair[0], "{epsilons:?}");
    }
    // Without friction three point contacts cannot be force closure.
    assert!(
        !grasp_quality(&contacts, &options(0.0, 8))
            .unwrap()
            .force_closure
    );
}

#[test]
fn bad_inputs_are_refused_by_name() {
    let good = on_sphere(0.05, &[Vector3::x(), -Vector3::x(), Vector3::y()]);
    let message = |r: Result<_, ControlError>| {
        r.map(|_: hand_control::GraspQuality| ())
            .unwrap_err()
            .to_string()
    };
    assert!(message(grasp_quality(&[], &options(0.5, 8))).contains("contacts"));
    assert!(message(grasp_quality(&good, &options(-0.5, 8))).contains("μ"));
    assert!(message(grasp_quality(&good, &options(f64::NAN, 8))).contains("μ"));
    assert!(message(grasp_quality(&good, &options(0.5, 2))).contains("edge count"));
    let mut bad = good.clone();
    bad[2].normal = Vector3::zeros();
    assert!(message(grasp_quality(&bad, &options(0.5, 8))).contains("contact 2 normal"));
    bad[2].normal = Vector3::new(0.0, f64::INFINITY, 0.0);
    assert!(message(grasp_quality(&bad, &options(0.5, 8))).contains("contact 2 normal[1]"));
    let mut scaled = options(0.5, 8);
    scaled.torque_scale = Some(0.0);
    assert!(message(grasp_quality(&good, &scaled)).contains("torque scale"));
}

#[test]
fn a_box_between_two_fingers_needs_m_g_over_two_mu_of_normal_force() {
    let (mass, gravity, mu) = (0.4, 9.81, 0.5);
    let contacts = [
        Contact::point(Vector3::new(0.03, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)),
        Contact::point(Vector3::new(-0.03, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
    ];
    let weight = Vector6::new(0.0, 0.0, -mass * gravity, 0.0, 0.0, 0.0);
    let result = distribute_forces(
        &contacts,
        mu,
        &weight,
        DistributionObjective::MinimumNormalForce,
    )
    .unwrap();
    let expected = mass * gravity / (2.0 * mu);
    for (contact, force) in contacts.iter().zip(&result.forces) {
        let normal_force = contact.normal.dot(force);
        assert!(
            (normal_force - expected).abs() < 1e-6 * expected,
            "{normal_force}"
        );
        assert!((force.z - mass * gravity / 2.0).abs() < 1e-6);
    }
    assert!(result.residual < 1e-7);
    // The least-norm forces squeeze just as hard: a smaller normal force
    // would leave the cone.
    let least_norm =
        distribute_forces(&contacts, mu, &weight, DistributionObjective::MinimumNorm).unwrap();
    for (contact, force) in contacts.iter().zip(&least_norm.forces) {
        assert!((contact.normal.dot(force) - expected).abs() < 1e-5 * expected);
    }
}

#[test]
fn balancing_forces_satisfy_g_f_equals_minus_w_and_lie_in_the_cones() {
    let tetrahedron = [
        Vector3::new(1.0, 1.0, 1.0),
        Vector3::new(1.0, -1.0, -1.0),
        Vector3::new(-1.0, 1.0, -1.0),
        Vector3::new(-1.0, -1.0, 1.0),
    ];
    let mut contacts = on_sphere(0.04, &tetrahedron);
    contacts[3] = Contact::soft_finger(contacts[3].position, contacts[3].normal, 0.005);
    let mu = 0.6;
    let cone = FrictionCone::new(mu).unwrap();
    let g = grasp_matrix(&contacts).unwrap();
    for wrench in [
        Vector6::new(0.0, 0.0, -3.0, 0.0, 0.0, 0.0),
        Vector6::new(1.0, -0.5, 0.2, 0.02, -0.01, 0.03),
    ] {
        for objective in [
            DistributionObjective::MinimumNorm,
            DistributionObjective::MinimumNormalForce,
        ] {
            let result = distribute_forces(&contacts, mu, &wrench, objective).unwrap();
            let balance = &g * &result.components + DVector::from_column_slice(wrench.as_slice());
            assert!(balance.norm() < 1e-6, "{objective:?}: {}", balance.norm());
            for (contact, force) in contacts.iter().zip(&result.forces) {
                let n = contact.normal.normalize();
                assert!(cone.contains(&n, force, 1e-6), "{objective:?}: {force}");
            }
            assert!(
                result.moments[3].abs()
                    <= 0.005 * contacts[3].normal.normalize().dot(&result.forces[3]) + 1e-7
            );
            assert_eq!(result.moments[0], 0.0);
        }
    }
}

#[test]
fn an_unbalanceable_wrench_is_infeasible_and_named() {
    // Both fingers push down on the top of the object: no upward force.
    let contacts = on_sphere(
        0.05,
        &[Vector3::new(0.2, 0.0, 1.0), Vector3::new(-0.2, 0.0, 1.0)],
    );
    let weight = Vector6::new(0.0, 0.0, -2.5, 0.0, 0.0, 0.0);
    let error =
        distribute_forces(&contacts, 0.5, &weight, DistributionObjective::MinimumNorm).unwrap_err();
    assert!(matches!(error, ControlError::Infeasible(_)));
    assert!(
        error.to_string().contains("external wrench [0, 0, -2.5"),
        "{error}"
    );
    let nan = Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    let error = distribute_forces(&contacts, 0.5, &nan, DistributionObjective::MinimumNorm)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("external wrench is not finite (entry 1 = NaN)"),
        "{error}"
    );
}

fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (0.0..2.0 * PI, -1.0f64..1.0).prop_map(|(azimuth, z)| {
        let r = (1.0 - z * z).sqrt();
        Vector3::new(r * azimuth.cos(), r * azimuth.sin(), z)
    })
}

fn contact_set() -> impl Strategy<Value = Vec<Contact>> {
    prop::collection::vec(
        (unit_vector(), 0.02f64..0.06, unit_vector(), 0.0f64..0.5),
        3..6,
    )
    .prop_map(|entries| {
        entries
            .into_iter()
            .map(|(d, r, tilt, amount)| Contact::point(d * r, -d + tilt * amount))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Rotating every contact by R turns each primitive wrench [f; λ τ] into
    /// [R f; λ R τ] (for the same edge phase): the hull, hence ε and the
    /// volume, must not change when λ is fixed.
    #[test]
    fn rotating_the_wrenches_leaves_epsilon_and_volume_unchanged(
        contacts in contact_set(),
        axis in unit_vector(),
        angle in 0.0..2.0 * PI,
        mu in 0.2f64..1.0,
    ) {
        let mut opts = GraspQualityOptions::default();
        opts.mu = mu;
        opts.edges = 6;
        opts.torque_scale = Some(20.0);
        let wrenches = primitive_wrenches(&contacts, &opts).unwrap().wrenches;
        let rotation = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let mut block = Matrix6::zeros();
        block.fixed_view_mut::<3, 3>(0, 0).copy_from(rotation.matrix());
        block.fixed_view_mut::<3, 3>(3, 3).copy_from(rotation.matrix());
        let rotated: Vec<Vector6<f64>> = wrenches.iter().map(|w| block * w).collect();
        let before = wrench_hull(&wrenches).unwrap();
        let after = wrench_hull(&rotated).unwrap();
        prop_assert_eq!(before.force_closure, after.force_closure);
        prop_assert!(relative_close(before.epsilon, after.epsilon, 1e-9) || before.epsilon == after.epsilon,
            "ε {} vs {}", before.epsilon, after.epsilon);
        prop_assert!(relative_close(before.volume, after.volume, 1e-9),
            "volume {} vs {}", before.volume, after.volume);
    }

    /// ε is the radius of a ball about the origin inside the hull, so along
    /// every direction u some wrench reaches at least ε: ε ≤ max_j u·w_j
    /// (ε = 0 when not force closure); every wrench lies inside every hull
    /// facet, and ε is the nearest facet's offset.
    #[test]
    fn epsilon_is_below_the_support_function_in_every_direction(
        contacts in contact_set(),
        directions in prop::collection::vec((unit_vector(), unit_vector()), 16),
        mu in 0.3f64..1.2,
    ) {
        let mut opts = GraspQualityOptions::default();
        opts.mu = mu;
        opts.edges = 6;
        opts.torque_scale = None;
        let quality = grasp_quality(&contacts, &opts).unwrap();
        let wrenches = primitive_wrenches(&contacts, &opts).unwrap().wrenches;
        for (a, b) in &directions {
            let u = Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z).normalize();
            let support = wrenches.iter().map(|w| u.dot(w)).fold(f64::NEG_INFINITY, f64::max);
            prop_assert!(quality.epsilon <= support.max(0.0) + 1e-12, "ε {} > h(u) {support}", quality.epsilon);
        }
        if quality.rank == 6 {
            let facets = convex_hull_6d(&wrenches).unwrap();
            for facet in &facets {
                for w in &wrenches {
                    prop_assert!(facet.normal.dot(w) - facet.offset < 1e-8);
                }
            }
            let nearest = facets.iter().map(|f| f.offset).fold(f64::INFINITY, f64::min);
            if quality.force_closure {
                prop_assert!(relative_close(quality.epsilon, nearest, 1e-15));
            } else {
                prop_assert!(nearest <= 1e-9 && quality.epsilon == 0.0);
            }
        }
    }
}
