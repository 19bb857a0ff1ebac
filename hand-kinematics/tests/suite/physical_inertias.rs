//! Link inertias a rigid body can have: the closed forms of solid bodies
//! pass, a matrix that is not positive semi-definite or not symmetric is
//! refused naming the link, and one that breaks the triangle inequality of
//! its principal moments loads with a warning (refused under
//! `strict_inertias`). The real Allegro URDF is the case of the warning.

use hand_kinematics::InputError;
use hand_kinematics::{KinematicsError, LinkInertia, Model, Pose, UrdfOptions};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

/// One revolute finger whose distal link has the inertia `ixx iyy izz`
/// (diagonal) with products `ixy`.
fn finger_urdf(ixx: f64, iyy: f64, izz: f64, ixy: f64) -> String {
    format!(
        r#"<robot name="r">
  <link name="palm"/>
  <link name="tip">
    <inertial><origin xyz="0 0 0.02" rpy="0.3 0.2 0.1"/><mass value="0.05"/>
      <inertia ixx="{ixx}" ixy="{ixy}" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>
  </link>
  <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="2" velocity="3"/></joint>
</robot>"#
    )
}

fn load(xml: &str, options: &UrdfOptions) -> hand_kinematics::Result<hand_kinematics::UrdfLoad> {
    Model::from_urdf_str_with(xml, None, "inline", options)
}

fn strict() -> UrdfOptions {
    let mut options = UrdfOptions::default();
    options.strict_inertias = true;
    options
}

/// Solid boxes and cylinders, in any orientation, are consistent; a thin
/// rod (moments 0, a, a) sits on the bound λ₁ + λ₂ = λ₃ and passes;
/// moments (1, 1, 3) break it by (3 − 2) / 5 = 20 % of tr(I), whatever the
/// axes they are written in.
#[test]
fn the_triangle_inequality_of_solid_bodies_and_of_an_impossible_one() {
    let solid = LinkInertia::solid_box(0.1, Vector3::new(0.01, 0.02, 0.07), Vector3::zeros());
    let cylinder = LinkInertia::solid_cylinder(
        0.05,
        0.008,
        Vector3::zeros(),
        Vector3::new(0.01, -0.02, 0.04),
    );
    let rod = LinkInertia {
        mass: 0.01,
        com: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(0.0, 1e-5, 1e-5)),
    };
    let turn = Pose::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        Rotation3::from_euler_angles(0.4, -1.1, 2.0),
    );
    for body in [solid, cylinder, rod] {
        assert_eq!(body.triangle_violation(), None, "{body:?}");
        assert_eq!(body.transformed(&turn).triangle_violation(), None);
        assert_eq!(body.definiteness_error(), None);
    }
    let impossible = LinkInertia {
        mass: 0.01,
        com: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(1e-6, 1e-6, 3e-6)),
    };
    for body in [impossible, impossible.transformed(&turn)] {
        let excess = body.triangle_violation().expect("moments 1, 1, 3 break it");
        assert!((excess - 0.2).abs() < 1e-9, "excess {excess}");
        assert_eq!(body.definiteness_error(), None);
    }
}

/// A negative moment (ixx < 0) is an error naming the link, strict or not;
/// so is a product of inertia that makes I indefinite while every diagonal
/// entry stays positive (ixy² > ixx iyy).
#[test]
fn an_inertia_that_is_not_positive_semi_definite_is_refused_naming_the_link() {
    for xml in [
        finger_urdf(-1e-6, 2e-6, 2e-6, 0.0),
        finger_urdf(1e-6, 1e-6, 2e-6, 3e-6),
    ] {
        for options in [UrdfOptions::default(), strict()] {
            let err = load(&xml, &options).unwrap_err();
            let text = err.to_string();
            assert!(
                matches!(
                    err,
                    KinematicsError::Input(InputError::InvalidParameter { .. })
                ) && text.contains("link `tip`")
                    && text.contains("not positive semi-definite"),
                "{text}"
            );
        }
    }
}

/// A model read from JSON goes through the same check: an asymmetric
/// inertia is refused, the untouched text reads back.
#[test]
fn a_deserialized_model_with_an_asymmetric_inertia_is_refused() {
    let model = load(&finger_urdf(2e-6, 2e-6, 3e-6, 0.0), &UrdfOptions::default())
        .unwrap()
        .model;
    let text = serde_json::to_string(&model).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let back: Model = serde_json::from_value(value.clone()).unwrap();
    assert_eq!(back, model);
    // Column-major 3×3: entry 1 is I[1, 0], entry 3 is I[0, 1].
    let entry = &mut value["joints"][0]["inertia"]["inertia"][1];
    *entry = serde_json::json!(entry.as_f64().unwrap() + 1e-6);
    let err = serde_json::from_value::<Model>(value)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("not symmetric") && err.contains("tip"),
        "{err}"
    );
}

/// Moments (1, 1, 3) µkg·m²: the model loads as written with one warning
/// naming the link and the 20 % excess; `strict_inertias` refuses it
/// naming the link.
#[test]
fn a_triangle_breaking_inertia_warns_and_strict_inertias_refuse_it() {
    let xml = finger_urdf(1e-6, 1e-6, 3e-6, 0.0);
    let loaded = load(&xml, &UrdfOptions::default()).unwrap();
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    let warning = &loaded.warnings[0];
    assert!(
        warning.contains("`tip`") && warning.contains("20.0 %"),
        "{warning}"
    );
    let izz = loaded.model.joints()[0].inertia.inertia;
    assert!((izz.trace() - 5e-6).abs() < 1e-15, "kept as written");
    let err = load(&xml, &strict()).unwrap_err().to_string();
    assert!(
        err.contains("link `tip`") && err.contains("triangle inequality"),
        "{err}"
    );
    assert!(load(&finger_urdf(2e-6, 2e-6, 3e-6, 0.0), &strict())
        .unwrap()
        .warnings
        .is_empty());
}

/// The public Allegro URDF: 13 of its link inertias break the triangle
/// inequality (by up to 16.4 % of tr(I), as a separate numpy check of the
/// file shows); it loads with one warning naming them.
#[test]
fn the_allegro_urdf_loads_with_one_warning_naming_its_impossible_inertias() {
    let path = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        .unwrap_or_else(|e| panic!("{e}"));
    let load = Model::from_urdf_file_with(&path, &UrdfOptions::default()).unwrap();
    let warning = load
        .warnings
        .iter()
        .find(|w| w.contains("triangle inequality"))
        .expect("a warning about the inertias");
    assert!(
        warning.contains("13 link(s)")
            && warning.contains("`link_1.0`")
            && warning.contains("16.4 %"),
        "{warning}"
    );
    let err = Model::from_urdf_file_with(&path, &strict())
        .unwrap_err()
        .to_string();
    assert!(err.contains("triangle inequality"), "{err}");
}
