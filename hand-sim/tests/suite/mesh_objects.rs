//! Objects from OBJ meshes: a cube written here, decomposed by VHACD, with
//! the closed form of a solid box (V = a³, I = m a² / 6 about each axis)
//! and m g on the table; errors name the file.

use std::path::PathBuf;

use hand_sim::{SimObject, SimWorld};
use nalgebra::{Isometry3, Matrix3, Vector3};

const G: f64 = 9.81;
/// Edge of the cube (m) and where its corner sits in the file (m).
const EDGE: f64 = 0.04;
const OFFSET: [f64; 3] = [0.1, -0.2, 0.3];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hand-sim-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The cube's OBJ text, faces counter-clockwise seen from outside; the
/// faces `skip` left out.
fn cube_obj(skip: usize) -> String {
    let mut text = String::from("# a cube\n");
    for k in 0..8 {
        let corner = [(k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64];
        text += &format!(
            "v {} {} {}\n",
            OFFSET[0] + EDGE * corner[0],
            OFFSET[1] + EDGE * corner[1],
            OFFSET[2] + EDGE * corner[2]
        );
    }
    // Vertex k = x + 2 y + 4 z, 1-based in the file.
    let quads = [
        [1, 3, 4, 2], // z = 0, normal −z
        [5, 6, 8, 7], // z = 1
        [1, 2, 6, 5], // y = 0
        [3, 7, 8, 4], // y = 1
        [1, 5, 7, 3], // x = 0
        [2, 4, 8, 6], // x = 1
    ];
    for q in &quads[..6 - skip] {
        text += &format!("f {} {} {} {}\n", q[0], q[1], q[2], q[3]);
    }
    text
}

fn write(name: &str, text: &str) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_mesh_cube_has_the_volume_and_inertia_of_a_box() {
    let path = write("cube.obj", &cube_obj(0));
    let cube: SimObject = format!("mesh:{},m=0.2,friction=0.7", path.display())
        .parse()
        .unwrap();
    assert!(cube.warnings().is_empty(), "{:?}", cube.warnings());
    assert_eq!(cube.friction(), 0.7);
    let volume = EDGE.powi(3);
    assert!(
        (cube.volume() - volume).abs() < 1e-12 * volume,
        "{}",
        cube.volume()
    );
    let props = cube.mass_properties();
    assert_eq!(props.mass, 0.2);
    // The frame is the bounding box's centre: the cube's centre.
    assert!(
        props.center_of_mass.norm() < 1e-12,
        "{}",
        props.center_of_mass
    );
    let expected = Matrix3::identity() * (0.2 * EDGE * EDGE / 6.0);
    eprintln!(
        "inertia {} vs m a²/6 = {:.6e}",
        props.inertia,
        expected[(0, 0)]
    );
    assert!((props.inertia - expected).norm() < 1e-9 * expected[(0, 0)]);
    assert!((cube.local_extent() - Vector3::repeat(EDGE)).norm() < 1e-6);
    // The contact shape: VHACD's convex parts cover the cube.
    let hulls = SimObject::new("hulls", cube.parts().to_vec(), 0.2, 0.5, 0.1).unwrap();
    eprintln!(
        "{} convex parts, volume {:.6e} m³ vs a³ = {volume:.6e} m³",
        cube.parts().len(),
        hulls.volume()
    );
    assert!((hulls.volume() - volume).abs() < 0.02 * volume);
    // Or from a density: m = ρ V.
    let light: SimObject = format!("mesh:{},density=500", path.display())
        .parse()
        .unwrap();
    assert!((light.mass() - 500.0 * volume).abs() < 1e-12);
}

#[test]
fn a_mesh_cube_resting_on_the_table_carries_its_weight() {
    let path = write("cube_table.obj", &cube_obj(0));
    let cube: SimObject = format!("mesh:{},m=0.2", path.display()).parse().unwrap();
    let mut world = SimWorld::with_table(Vector3::new(0.0, 0.0, -G), 1e-3).unwrap();
    let handle = world
        .add_object(&cube, &Isometry3::translation(0.0, 0.0, 0.5 * EDGE + 1e-4))
        .unwrap();
    let mut force = Vector3::zeros();
    for _ in 0..1000 {
        world.step().unwrap();
        force = world.table_force(handle);
    }
    let weight = 0.2 * G;
    eprintln!("table force {:.6} N, m g = {weight:.6} N", force.z);
    assert!((force.z - weight).abs() < 0.01 * weight, "{force:?}");
    assert!(world.velocity(handle).norm() < 1e-3);
}

#[test]
fn bad_meshes_are_errors_naming_the_file() {
    let error = |path: &PathBuf| {
        format!("mesh:{},m=0.1", path.display())
            .parse::<SimObject>()
            .unwrap_err()
            .to_string()
    };
    let missing = scratch("missing.obj");
    let e = error(&missing);
    assert!(e.contains("missing.obj") && e.contains("mesh file"), "{e}");
    let empty = write("empty.obj", "# nothing\n");
    let e = error(&empty);
    assert!(e.contains("empty.obj") && e.contains("no vertices"), "{e}");
    let points = write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    let e = error(&points);
    assert!(e.contains("points.obj") && e.contains("no faces"), "{e}");
    // Open: its convex hull, the whole cube, with a warning; strict: refused.
    let open = write("open.obj", &cube_obj(1));
    let hull: SimObject = format!("mesh:{},m=0.1", open.display()).parse().unwrap();
    assert!(
        (hull.volume() - EDGE.powi(3)).abs() < 1e-12,
        "{}",
        hull.volume()
    );
    assert!(
        hull.warnings()[0].contains("4 boundary edges"),
        "{:?}",
        hull.warnings()
    );
    let strict = hand_sim::mesh_object::MeshOptions::with_strict_meshes(true);
    let e = SimObject::from_spec_with(&format!("mesh:{},m=0.1", open.display()), &strict)
        .unwrap_err()
        .to_string();
    assert!(e.contains("open.obj") && e.contains("not closed"), "{e}");
    let e = format!("mesh:{},m=0.1,density=3", open.display())
        .parse::<SimObject>()
        .unwrap_err()
        .to_string();
    assert!(e.contains("not both"), "{e}");
}
