//! Fingers, tips and meshes of URDF hands as they come: palm frames are not
//! fingers, missing tip links give estimated tips at the far end of the
//! distal geometry, `set_fingertip` moves a tip (and its Jacobian), missing
//! meshes warn (or fail in strict mode), STL meshes load as hulls.

use hand_kinematics::{
    forward_kinematics, frame_jacobian, Data, FrameKind, Model, Shape, UrdfOptions,
};
use nalgebra::{Matrix6xX, Vector3};
use parry3d_f64::glamx::DVec3;
use parry3d_f64::shape::{ConvexPolyhedron, Shape as _};

fn revolute(name: &str, parent: &str, child: &str, xyz: &str, axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/>\
         <child link=\"{child}\"/><origin xyz=\"{xyz}\" rpy=\"0.1 -0.2 0.3\"/>\
         <axis xyz=\"{axis}\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"1\" velocity=\"1\"/></joint>"
    )
}

fn fixed(name: &str, parent: &str, child: &str, xyz: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/>\
         <child link=\"{child}\"/><origin xyz=\"{xyz}\"/></joint>"
    )
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dexhand_tips_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A palm with an IMU and an `ee_link` on fixed joints, a two-joint finger
/// with a tip link, and a one-joint finger with a sensor on its first link
/// besides a further joint: two fingers, the fixed leaves are frames.
#[test]
fn palm_sensor_and_ee_link_are_frames_not_fingers() {
    let xml = format!(
        "<robot name=\"h\"><link name=\"palm\"/><link name=\"imu\"/><link name=\"ee_link\"/>\
         <link name=\"a1\"/><link name=\"a2\"/><link name=\"a_tip\"/>\
         <link name=\"b1\"/><link name=\"b_sensor\"/><link name=\"b2\"/><link name=\"b_tip\"/>\
         {}{}{}{}{}{}{}{}{}</robot>",
        fixed("imu_joint", "palm", "imu", "0 0 0.01"),
        fixed("ee_joint", "palm", "ee_link", "0 0 0.1"),
        revolute("a_j1", "palm", "a1", "0.02 0 0.05", "0 1 0"),
        revolute("a_j2", "a1", "a2", "0 0 0.04", "0 1 0"),
        fixed("a_tip_joint", "a2", "a_tip", "0 0 0.03"),
        revolute("b_j1", "palm", "b1", "-0.02 0 0.05", "1 0 0"),
        fixed("b_sensor_joint", "b1", "b_sensor", "0.005 0 0.01"),
        revolute("b_j2", "b1", "b2", "0 0 0.04", "1 0 0"),
        fixed("b_tip_joint", "b2", "b_tip", "0 0 0.025"),
    );
    let model = Model::from_urdf_str(&xml, None, "sensors").unwrap();
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["a", "b"]);
    for finger in model.fingers() {
        assert_eq!(finger.joints.len(), 2, "{}", finger.name);
        assert!(!finger.tip_estimated);
    }
    for frame in ["imu", "ee_link", "b_sensor"] {
        let f = &model.frames()[model.frame_index(frame).unwrap()];
        assert_eq!(f.kind, FrameKind::Operational, "{frame}");
    }
    // Behind a wrist joint, the palm's fixed frames are still no fingers:
    // the wrist body carries the palm's joints, so it ends no finger.
    let xml = format!(
        "<robot name=\"w\"><link name=\"forearm\"/><link name=\"palm\"/><link name=\"imu\"/>\
         <link name=\"f1\"/><link name=\"f_tip\"/>{}{}{}{}</robot>",
        revolute("wrist", "forearm", "palm", "0 0 0.1", "0 1 0"),
        fixed("imu_joint", "palm", "imu", "0 0 0.01"),
        revolute("f_j1", "palm", "f1", "0 0 0.05", "0 1 0"),
        fixed("f_tip_joint", "f1", "f_tip", "0 0 0.03"),
    );
    let model = Model::from_urdf_str(&xml, None, "wrist").unwrap();
    assert_eq!(model.fingers().len(), 1);
    assert_eq!(model.fingers()[0].name, "f");
    assert_eq!(model.fingers()[0].joints.len(), 2);
}

/// Two fingers without tip links: `box` has a 20 mm collision cube centred
/// at (0, 10, 30) mm of its distal body, so d = (0, 1, 3)/√10 and the tip is
/// the cube point farthest along d, (0, 20, 40) mm, √(20² + 40²) mm from
/// the distal joint; `ball` has only a visual sphere of radius 5 mm at
/// (0, 0, 20) mm: the tip is (0, 0, 25) mm.
fn estimated_hand() -> Model {
    let xml = format!(
        "<robot name=\"e\"><link name=\"palm\"/><link name=\"p1\"/>\
         <link name=\"box_distal\"><collision><origin xyz=\"0 0.01 0.03\"/>\
           <geometry><box size=\"0.02 0.02 0.02\"/></geometry></collision></link>\
         <link name=\"ball_distal\"><visual><origin xyz=\"0 0 0.02\"/>\
           <geometry><sphere radius=\"0.005\"/></geometry></visual></link>\
         {}{}{}</robot>",
        revolute("j1", "palm", "p1", "0.01 0 0.05", "0 1 0"),
        revolute("j2", "p1", "box_distal", "0 0 0.04", "1 0 0"),
        revolute("j3", "palm", "ball_distal", "-0.02 0 0.05", "0 1 0"),
    );
    Model::from_urdf_str(&xml, None, "estimated").unwrap()
}

#[test]
fn missing_tip_links_give_estimated_tips_at_the_far_end_of_the_geometry() {
    let model = estimated_hand();
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["box_distal", "ball_distal"]);
    let expected = [Vector3::new(0.0, 0.02, 0.04), Vector3::new(0.0, 0.0, 0.025)];
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.4, -0.7, 0.9]).unwrap();
    for (finger, tip) in model.fingers().iter().zip(expected) {
        assert!(finger.tip_estimated, "{}", finger.name);
        let frame = &model.frames()[finger.tip_frame];
        assert_eq!(frame.name, format!("{}_tip", finger.name));
        assert_eq!(frame.kind, FrameKind::Fingertip);
        assert!((frame.placement.translation.vector - tip).norm() < 1e-15);
        // In the world: the distance from the distal joint is the hand value.
        let joint = *finger.joints.last().unwrap();
        let p_joint = data.body_poses[joint].translation.vector;
        let p_tip = data.frame_poses[finger.tip_frame].translation.vector;
        assert!(((p_tip - p_joint).norm() - tip.norm()).abs() < 1e-15);
    }
    assert!((expected[0].norm() - 0.002f64.sqrt()).abs() < 1e-17);
}

/// The tip moved with `set_fingertip` is where it was put, and its
/// Jacobian's linear rows match central differences of its position.
#[test]
fn set_fingertip_moves_the_tip_and_the_jacobian_follows() {
    let mut model = estimated_hand();
    let offset = Vector3::new(0.004, -0.003, 0.05);
    let tip = model
        .set_fingertip("box_distal", "box_distal", offset)
        .unwrap();
    let finger = &model.fingers()[0];
    assert_eq!(finger.tip_frame, tip);
    assert!(!finger.tip_estimated);
    assert_eq!(model.frames()[tip].kind, FrameKind::Fingertip);
    let old = model.frame_index("box_distal_tip").unwrap();
    assert_eq!(model.frames()[old].kind, FrameKind::Operational);
    let mut data = Data::new(&model);
    let q = [0.3, -0.5, 0.2];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let body = data.body_poses[1];
    let at = data.frame_poses[tip].translation.vector;
    assert!((at - (body * nalgebra::Point3::from(offset)).coords).norm() < 1e-15);
    let mut j = Matrix6xX::zeros(model.nq());
    frame_jacobian(&model, &data, tip, &mut j).unwrap();
    let h = 1e-6;
    for c in 0..model.nq() {
        let mut position = |delta: f64| {
            let mut qq = q;
            qq[c] += delta;
            forward_kinematics(&model, &mut data, &qq).unwrap();
            data.frame_poses[tip].translation.vector
        };
        let fd = (position(h) - position(-h)) / (2.0 * h);
        let column = j.fixed_view::<3, 1>(0, c).into_owned();
        assert!((fd - column).norm() < 1e-9, "column {c}: {fd} vs {column}");
    }
    // The third coordinate moves the other finger only.
    assert!(j.column(2).norm() == 0.0 && j.column(0).norm() > 0.01);
    // A tip named by frame, without offset, is that frame; errors name items.
    let err = model
        .set_fingertip("ball_distal", "nowhere", Vector3::zeros())
        .unwrap_err()
        .to_string();
    assert!(err.contains("`nowhere`"), "{err}");
    let err = model
        .set_fingertip("ball_distal", "p1", Vector3::new(f64::NAN, 0.0, 0.0))
        .unwrap_err()
        .to_string();
    assert!(err.contains("ball_distal"), "{err}");
    let err = model
        .set_fingertip("thumb", "p1", Vector3::zeros())
        .unwrap_err()
        .to_string();
    assert!(err.contains("`thumb`"), "{err}");
    let err = model
        .set_fingertip("box_distal", "palm", Vector3::zeros())
        .unwrap_err()
        .to_string();
    assert!(err.contains("base"), "{err}");
    assert_eq!(
        model
            .set_fingertip("box_distal", "p1", Vector3::zeros())
            .unwrap(),
        model.frame_index("p1").unwrap()
    );
    assert_eq!(model.fingers()[0].joints, [0]);
    model.validate().unwrap();
}

#[test]
fn a_missing_mesh_warns_naming_the_file_and_fails_in_strict_mode() {
    let dir = scratch("missing");
    let xml = format!(
        "<robot name=\"m\"><link name=\"palm\"/>\
         <link name=\"distal\"><inertial><mass value=\"0.02\"/>\
           <inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/></inertial>\
           <collision><geometry><mesh filename=\"meshes/gone.stl\"/></geometry></collision>\
           <collision><origin xyz=\"0 0 0.01\"/><geometry><sphere radius=\"0.004\"/></geometry></collision>\
         </link>{}</robot>",
        revolute("j", "palm", "distal", "0 0 0.05", "0 1 0"),
    );
    let path = dir.join("hand.urdf");
    std::fs::write(&path, &xml).unwrap();
    let load = Model::from_urdf_file_with(&path, &UrdfOptions::default()).unwrap();
    assert_eq!(load.warnings.len(), 1, "{:?}", load.warnings);
    assert!(
        load.warnings[0].contains("gone.stl") && load.warnings[0].contains("`distal`"),
        "{}",
        load.warnings[0]
    );
    let model = &load.model;
    assert_eq!((model.nj(), model.geometries().len()), (1, 1));
    assert_eq!(model.joints()[0].inertia.mass, 0.02);
    assert!(matches!(model.geometries()[0].shape, Shape::Sphere { .. }));
    // The plain loader loads too.
    assert_eq!(Model::from_urdf_file(&path).unwrap(), load.model);
    let mut strict = UrdfOptions::default();
    strict.strict_meshes = true;
    let err = Model::from_urdf_file_with(&path, &strict)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("gone.stl") && err.contains("`distal`"),
        "{err}"
    );
    // An unsupported format warns as well.
    std::fs::write(&path, xml.replace("meshes/gone.stl", "meshes/gone.dae")).unwrap();
    let load = Model::from_urdf_file_with(&path, &UrdfOptions::default()).unwrap();
    assert!(load.warnings[0].contains("gone.dae"), "{:?}", load.warnings);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The 12 triangles of the cube [0, s]³.
fn cube_triangles(s: f32) -> Vec<[[f32; 3]; 3]> {
    let c = |i: usize| {
        [
            s * (i & 1) as f32,
            s * ((i >> 1) & 1) as f32,
            s * ((i >> 2) & 1) as f32,
        ]
    };
    let quads = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    quads
        .iter()
        .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
        .collect()
}

fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for v in t {
            bytes.extend(v.iter().flat_map(|x| x.to_le_bytes()));
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

fn ascii_stl(triangles: &[[[f32; 3]; 3]]) -> String {
    let mut text = String::from("solid cube\n");
    for t in triangles {
        text.push_str("facet normal 0 0 0\nouter loop\n");
        for v in t {
            text.push_str(&format!("vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        text.push_str("endloop\nendfacet\n");
    }
    text.push_str("endsolid cube\n");
    text
}

/// A 20 mm cube as binary and ASCII STL, scaled by (2, 1, 0.5): a hull of
/// its 8 corners with volume 2 · 1 · 0.5 · 0.02³ m³ (parry's hull volume).
#[test]
fn binary_and_ascii_stl_meshes_load_as_hulls_of_the_right_volume() {
    let dir = scratch("stl");
    std::fs::write(dir.join("bin.stl"), binary_stl(&cube_triangles(0.02))).unwrap();
    std::fs::write(dir.join("text.STL"), ascii_stl(&cube_triangles(0.02))).unwrap();
    for file in ["bin.stl", "text.STL"] {
        let xml = format!(
            "<robot name=\"s\"><link name=\"palm\"/><link name=\"distal\"><collision>\
             <geometry><mesh filename=\"{file}\" scale=\"2 1 0.5\"/></geometry></collision></link>\
             {}</robot>",
            revolute("j", "palm", "distal", "0 0 0.05", "0 1 0"),
        );
        let mut strict = UrdfOptions::default();
        strict.strict_meshes = true;
        let load = Model::from_urdf_str_with(&xml, Some(&dir), file, &strict).unwrap();
        assert!(load.warnings.is_empty());
        let Shape::ConvexHull { vertices } = &load.model.geometries()[0].shape else {
            panic!("{file}: not a hull");
        };
        assert_eq!(vertices.len(), 8, "{file}");
        let points: Vec<DVec3> = vertices.iter().map(|v| DVec3::new(v.x, v.y, v.z)).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&points).unwrap();
        let volume = hull.mass_properties(1.0).mass();
        let expected = 2.0 * 0.5 * (0.02f32 as f64).powi(3);
        assert!(
            (volume - expected).abs() < 1e-12 * expected.max(1e-6) + 1e-18,
            "{file}: {volume} vs {expected}"
        );
        // The estimated tip is the corner farthest along the hull centre's
        // direction (0.02, 0.01, 0.005)/‖·‖: (0.04, 0.02, 0.01).
        let model = &load.model;
        let tip = &model.frames()[model.fingers()[0].tip_frame];
        let far = Vector3::new(0.04, 0.02, 0.01);
        assert!(
            (tip.placement.translation.vector - far).norm() < 1e-8,
            "{file}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Allegro and LEAP keep their tip links; their palm frames are no fingers.
#[test]
fn real_hands_keep_their_tip_links() {
    let shared = dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"));
    for (file, tip) in [
        ("allegro_hand/allegro_hand_right.urdf", "link_3.0_tip"),
        ("leap_hand/leap_hand_right.urdf", "index_tip_head"),
    ] {
        let load = Model::from_urdf_file_with(&shared.join(file), &UrdfOptions::default()).unwrap();
        // Every mesh loads; Allegro's only warning is about its inertias
        // (physical_inertias.rs).
        assert!(
            load.warnings
                .iter()
                .all(|w| w.contains("triangle inequality")),
            "{file}: {:?}",
            load.warnings
        );
        let model = load.model;
        assert_eq!(model.fingers().len(), 4, "{file}");
        assert!(model.fingers().iter().all(|f| !f.tip_estimated), "{file}");
        assert_eq!(model.frames()[model.fingers()[0].tip_frame].name, tip);
    }
}
