//! Bad URDF input gives the right error, naming the offending item; fixed
//! links are merged with the composed placement.

use approx::assert_relative_eq;
use hand_kinematics::InputError;
use hand_kinematics::{forward_kinematics, Data, FrameKind, KinematicsError, Model, Shape};
use nalgebra::{Matrix3, Rotation3, Vector3};

fn load(body: &str) -> Result<Model, KinematicsError> {
    Model::from_urdf_str(
        &format!("<robot name=\"t\">{body}</robot>"),
        None,
        "inline.urdf",
    )
}

fn revolute(name: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/>\
         <child link=\"{child}\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\
         {extra}</joint>"
    )
}

#[test]
fn unknown_parent_and_child_links() {
    let err = load(&format!(
        "<link name=\"a\"/>{}",
        revolute("j", "ghost", "a", "")
    ))
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        KinematicsError::UnknownParentLink {
            joint: "j".into(),
            link: "ghost".into()
        }
        .to_string()
    );
    let err = load(&format!(
        "<link name=\"a\"/>{}",
        revolute("j", "a", "ghost", "")
    ))
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        KinematicsError::UnknownChildLink {
            joint: "j".into(),
            link: "ghost".into()
        }
        .to_string()
    );
}

#[test]
fn two_parents_several_roots_and_cycles() {
    let links = "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>";
    let err = load(&format!(
        "{links}{}{}{}",
        revolute("j1", "a", "b", ""),
        revolute("j2", "a", "c", ""),
        revolute("j3", "b", "c", "")
    ))
    .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::NotATree(m) if m.contains("`c`") && m.contains("`j3`")),
        "{err}"
    );
    let err = load(&format!("{links}{}", revolute("j1", "a", "b", ""))).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::NotATree(m) if m.contains("`a`") && m.contains("`c`")),
        "{err}"
    );
    // a is the root; b and c form a cycle beside it.
    let err = load(&format!(
        "{links}{}{}",
        revolute("j1", "b", "c", ""),
        revolute("j2", "c", "b", "")
    ))
    .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Cycle(l) if l == "b" || l == "c"),
        "{err}"
    );
    // Every link is somebody's child: no root at all.
    let err = load(&format!(
        "<link name=\"a\"/><link name=\"b\"/>{}{}",
        revolute("j1", "a", "b", ""),
        revolute("j2", "b", "a", "")
    ))
    .unwrap_err();
    assert!(matches!(&err, KinematicsError::Cycle(_)), "{err}");
    let err = load("<link name=\"a\"/><link name=\"a\"/>").unwrap_err();
    assert_eq!(
        err.to_string(),
        KinematicsError::DuplicateName {
            kind: "link",
            name: "a".into()
        }
        .to_string()
    );
}

#[test]
fn non_finite_numbers_are_named() {
    let bad_origin = "<link name=\"a\"/><link name=\"b\"/>\
        <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\
        <origin xyz=\"0 NaN 0\"/><axis xyz=\"0 0 1\"/>\
        <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
    let err = load(bad_origin).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::NotFinite { what, index: 1, .. }) if what.contains("`j`")),
        "{err}"
    );
    let bad_mass = format!(
        "<link name=\"a\"/><link name=\"b\"><inertial><mass value=\"inf\"/>\
         <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>{}",
        revolute("j", "a", "b", "")
    );
    let err = load(&bad_mass).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::NotFinite { what, .. }) if what.contains("link `b`")),
        "{err}"
    );
    let bad_mimic = format!(
        "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>{}{}",
        revolute("j1", "a", "b", ""),
        revolute("j2", "b", "c", "<mimic joint=\"j1\" multiplier=\"nan\"/>")
    );
    let err = load(&bad_mimic).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::NotFinite { what, .. }) if what.contains("`j2`")),
        "{err}"
    );
}

#[test]
fn mimic_of_a_missing_joint() {
    let err = load(&format!(
        "<link name=\"a\"/><link name=\"b\"/>{}",
        revolute("j", "a", "b", "<mimic joint=\"nobody\" multiplier=\"2\"/>")
    ))
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        KinematicsError::MimicOfMissingJoint {
            joint: "j".into(),
            leader: "nobody".into()
        }
        .to_string()
    );
}

#[test]
fn unsupported_joint_types_are_named() {
    for kind in ["floating", "planar", "spherical"] {
        let err = load(&format!(
            "<link name=\"a\"/><link name=\"b\"/><joint name=\"free\" type=\"{kind}\">\
             <parent link=\"a\"/><child link=\"b\"/></joint>"
        ))
        .unwrap_err();
        assert!(
            matches!(&err, KinematicsError::Unsupported(m) if m.contains("`free`")),
            "{kind}: {err}"
        );
    }
}

#[test]
fn malformed_xml_is_a_syntax_error_caused_by_the_urdf_parser() {
    let err = Model::from_urdf_str("<robot name=\"t\"><link name=\"a\">", None, "broken.urdf")
        .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Syntax { source_name, .. } if source_name == "broken.urdf"),
        "{err}"
    );
    let cause = std::error::Error::source(&err).expect("the URDF parser's error as the source");
    assert!(
        cause.downcast_ref::<urdf_rs::UrdfError>().is_some(),
        "{cause}"
    );
}

#[test]
fn missing_mesh_names_link_and_file() {
    let dir = std::env::temp_dir();
    let xml = "<robot name=\"t\"><link name=\"a\"><collision><geometry>\
               <mesh filename=\"package://hand/meshes/none.obj\"/></geometry></collision></link></robot>";
    // Strict mode: an error; by default a warning (see tests/urdf_tips.rs).
    let mut strict = hand_kinematics::UrdfOptions::default();
    strict.strict_meshes = true;
    let err = Model::from_urdf_str_with(xml, Some(&dir), "m.urdf", &strict).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, KinematicsError::Io { .. })
            && text.contains("`a`")
            && text.contains("none.obj"),
        "{text}"
    );
}

#[test]
fn missing_urdf_file_is_an_io_error() {
    let err = Model::from_urdf_file("/nonexistent/hand.urdf".as_ref()).unwrap_err();
    assert!(matches!(err, KinematicsError::Io { path, .. } if path.contains("hand.urdf")));
}

/// A fixed link carrying mass, a box and a mesh, hung rotated under a
/// moving body: its inertia, geometry and frame land in the body at the
/// composed placement, the mesh is scaled, and it is the fingertip.
#[test]
fn fixed_links_merge_into_their_body() {
    let dir = std::env::temp_dir().join(format!("dexhand_urdf_merge_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(
        dir.join("meshes/pad.obj"),
        "v 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 0 0\n",
    )
    .unwrap();
    let xml = format!(
        "<robot name=\"t\"><link name=\"palm\"/>\
         <link name=\"finger\"><inertial><origin xyz=\"0 0 0.02\"/><mass value=\"0.1\"/>\
           <inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" izz=\"2e-6\"/></inertial></link>\
         <link name=\"pad\"><inertial><origin xyz=\"0.01 0 0\" rpy=\"0 0 1.5707963267948966\"/>\
           <mass value=\"0.05\"/><inertia ixx=\"3e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"2e-6\"/>\
           </inertial>\
           <collision><origin xyz=\"0 0 0.005\"/><geometry><box size=\"0.02 0.01 0.004\"/></geometry></collision>\
           <collision name=\"pad_mesh\"><geometry><mesh filename=\"meshes/pad.obj\" scale=\"0.01 0.02 0.03\"/></geometry></collision>\
         </link>\
         {}\
         <joint name=\"fix\" type=\"fixed\"><parent link=\"finger\"/><child link=\"pad\"/>\
           <origin xyz=\"0 0 0.04\" rpy=\"1.5707963267948966 0 0\"/></joint></robot>",
        revolute("flex", "palm", "finger", "<dynamics damping=\"0.3\" friction=\"0.02\"/>")
    );
    let model = Model::from_urdf_str(&xml, Some(&dir), "merge").unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!((model.nj(), model.nq()), (1, 1));
    let joint = &model.joints()[0];
    assert_eq!(
        (joint.dynamics.damping, joint.dynamics.friction),
        (0.3, 0.02)
    );
    // Pad frame in the body: Trans(0, 0, 0.04) · Rx(π/2).
    let rx = Rotation3::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
    let pad = model.frame_index("pad").unwrap();
    assert_eq!(model.frames()[pad].kind, FrameKind::Fingertip);
    assert_eq!(model.frames()[pad].parent, Some(0));
    assert_eq!(model.fingers()[0].name, "pad");
    assert_relative_eq!(
        model.frames()[pad].placement.translation.vector,
        Vector3::new(0.0, 0.0, 0.04)
    );
    // Pad inertia by hand: com 0.04 ẑ + Rx(π/2)·0.01 x̂ = (0.01, 0, 0.04); its
    // principal axes are x̂ ↦ ẑ(yaw 90°) ↦ then Rx: diag(3,1,2)e-6 becomes
    // I_xx = 1e-6, I_yy = 2e-6, I_zz = 3e-6 in body axes.
    let (m1, m2) = (0.1, 0.05);
    let c1 = Vector3::new(0.0, 0.0, 0.02);
    let c2 = Vector3::new(0.01, 0.0, 0.04);
    let com = (c1 * m1 + c2 * m2) / (m1 + m2);
    let shift =
        |m: f64, d: Vector3<f64>| (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
    let expected = Matrix3::from_diagonal(&Vector3::new(1e-5, 1e-5, 2e-6))
        + shift(m1, c1 - com)
        + Matrix3::from_diagonal(&Vector3::new(1e-6, 2e-6, 3e-6))
        + shift(m2, c2 - com);
    assert_relative_eq!(joint.inertia.mass, 0.15, epsilon = 1e-15);
    assert_relative_eq!(joint.inertia.com, com, epsilon = 1e-15);
    assert_relative_eq!(joint.inertia.inertia, expected, epsilon = 1e-18);
    // Box centre: 0.04 ẑ + Rx(π/2)·0.005 ẑ = (0, −0.005, 0.04).
    let boxed = &model.geometries()[0];
    assert_eq!(boxed.name, "pad/collision0");
    assert_eq!(boxed.parent, Some(0));
    assert_relative_eq!(
        boxed.placement.translation.vector,
        Vector3::new(0.0, -0.005, 0.04),
        epsilon = 1e-15
    );
    assert!((boxed.placement.rotation.matrix() - rx.matrix()).amax() < 1e-15);
    let Shape::ConvexHull { vertices } = &model.geometries()[1].shape else {
        panic!("mesh is not a hull");
    };
    assert_eq!(model.geometries()[1].name, "pad_mesh");
    assert_eq!(vertices[2].coords, Vector3::new(0.0, 0.0, 0.03));
    // FK: the pad tip follows the joint.
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.5]).unwrap();
    assert_relative_eq!(
        data.frame_poses[pad].translation.vector,
        Vector3::new(0.0, 0.0, 0.14),
        epsilon = 1e-15
    );
}

#[test]
fn continuous_joints_are_unbounded_revolutes() {
    let model = load(
        "<link name=\"a\"/><link name=\"b\"/><joint name=\"spin\" type=\"continuous\">\
         <parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 2 0\"/></joint>",
    )
    .unwrap();
    let j = &model.joints()[0];
    assert_eq!(j.kind, hand_kinematics::JointKind::Revolute);
    assert_eq!(
        (j.limits.lower, j.limits.upper),
        (f64::NEG_INFINITY, f64::INFINITY)
    );
    assert_eq!(j.axis.into_inner(), Vector3::y());
}
