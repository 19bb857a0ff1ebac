//! Meshes as they come: a bottle with faces wound the wrong way, an open
//! can, two cubes sharing an edge, a repeated face, an inside-out cube, and
//! the same as binary and ASCII STL, all written here. Each loads with the
//! warning naming its defect; the mass properties match closed forms (the
//! facetted solid of revolution by Gauss–Legendre slabs, the N-gon prism
//! of the can's hull, boxes by the parallel-axis theorem); with strict
//! meshes each is refused with the message of a closed-mesh check; an empty
//! mesh or a NaN vertex is an error naming the file; the open can rests on
//! the table with the table's force m g.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use hand_sim::mesh_object::MeshOptions;
use hand_sim::{MassProperties, SimObject, SimWorld};
use nalgebra::{Isometry3, Matrix3, Vector3};

const G: f64 = 9.81;
/// Segments around the axis of the surfaces of revolution (a multiple of
/// 4: the bounding box is then centred on the axis).
const SEGMENTS: usize = 48;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hand-sim-raw-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A triangle soup with shared vertices: each position once.
#[derive(Default, Clone)]
struct Mesh {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[usize; 3]>,
}

impl Mesh {
    fn vertex(&mut self, p: [f64; 3]) -> usize {
        match self.vertices.iter().position(|q| *q == p) {
            Some(i) => i,
            None => {
                self.vertices.push(p);
                self.vertices.len() - 1
            }
        }
    }

    fn triangle(&mut self, a: [f64; 3], b: [f64; 3], c: [f64; 3]) {
        let t = [self.vertex(a), self.vertex(b), self.vertex(c)];
        self.triangles.push(t);
    }

    /// Faces k with k % every == 1 reversed.
    fn flip_every(mut self, every: usize) -> Self {
        for (k, t) in self.triangles.iter_mut().enumerate() {
            if k % every == 1 {
                t.swap(1, 2);
            }
        }
        self
    }

    fn scaled(mut self, s: f64) -> Self {
        for v in &mut self.vertices {
            *v = v.map(|c| c * s);
        }
        self
    }

    fn obj(&self) -> String {
        let mut text = String::from("# written by the test\n");
        for v in &self.vertices {
            text += &format!("v {:?} {:?} {:?}\n", v[0], v[1], v[2]);
        }
        for t in &self.triangles {
            text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        text
    }

    fn stl_ascii(&self) -> String {
        let mut text = String::from("solid test\n");
        for t in &self.triangles {
            text += "  facet normal 0 0 0\n    outer loop\n";
            for &i in t {
                let v = self.vertices[i];
                text += &format!("      vertex {:e} {:e} {:e}\n", v[0], v[1], v[2]);
            }
            text += "    endloop\n  endfacet\n";
        }
        text + "endsolid test\n"
    }

    fn stl_binary(&self) -> Vec<u8> {
        let mut bytes = vec![b' '; 80];
        bytes.extend((self.triangles.len() as u32).to_le_bytes());
        for t in &self.triangles {
            for _ in 0..3 {
                bytes.extend(0f32.to_le_bytes());
            }
            for &i in t {
                for c in self.vertices[i] {
                    bytes.extend((c as f32).to_le_bytes());
                }
            }
            bytes.extend(0u16.to_le_bytes());
        }
        bytes
    }
}

/// The surface of revolution of the profile (r, z) (first and last point
/// on the axis for a closed surface), a regular `SEGMENTS`-gon around z,
/// faces counter-clockwise seen from outside.
fn revolution(profile: &[(f64, f64)]) -> Mesh {
    let mut mesh = Mesh::default();
    let point = |(r, z): (f64, f64), j: usize| {
        let angle = 2.0 * PI * (j % SEGMENTS) as f64 / SEGMENTS as f64;
        // On the axis every angle is the one pole.
        if r == 0.0 {
            [0.0, 0.0, z]
        } else {
            [r * angle.cos(), r * angle.sin(), z]
        }
    };
    for w in profile.windows(2) {
        let (lower, upper) = (w[0], w[1]);
        for j in 0..SEGMENTS {
            let (a0, a1) = (point(lower, j), point(lower, j + 1));
            let (b0, b1) = (point(upper, j), point(upper, j + 1));
            if lower.0 != 0.0 {
                mesh.triangle(a0, a1, b1);
            }
            if upper.0 != 0.0 {
                mesh.triangle(a0, b1, b0);
            }
        }
    }
    mesh
}

/// The closed form of the solid of revolution of `profile` facetted as
/// [`revolution`] does, about the centre of its bounding box, at mass m:
/// slabs of a regular N-gon of circumradius r(z) (linear on each profile
/// segment), area A = (N/2) r² sin(2π/N), polar moment A r² (1 + 2 cos²(π/N))
/// / 6 and half that about x and y, integrated over z by 3-point
/// Gauss–Legendre (exact: the integrands are polynomials of degree ≤ 4).
/// Returns (V, mass properties).
fn revolution_closed_form(profile: &[(f64, f64)], mass: f64) -> (f64, MassProperties) {
    let n = SEGMENTS as f64;
    let area = |r: f64| 0.5 * n * r * r * (2.0 * PI / n).sin();
    let polar = |r: f64| area(r) * r * r * (1.0 + 2.0 * (PI / n).cos().powi(2)) / 6.0;
    let nodes = [
        (-(0.6f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6f64).sqrt(), 5.0 / 9.0),
    ];
    // ∫ f(r(z), z) dz over the profile.
    let integrate = |f: &dyn Fn(f64, f64) -> f64| -> f64 {
        profile
            .windows(2)
            .map(|w| {
                let ((r0, z0), (r1, z1)) = (w[0], w[1]);
                let half = 0.5 * (z1 - z0);
                nodes
                    .iter()
                    .map(|(x, weight)| {
                        let s = 0.5 * (1.0 + x);
                        weight * half * f(r0 + s * (r1 - r0), z0 + s * (z1 - z0))
                    })
                    .sum::<f64>()
            })
            .sum()
    };
    let volume = integrate(&|r, _| area(r));
    let zc = integrate(&|r, z| area(r) * z) / volume;
    let rho = mass / volume;
    let izz = rho * integrate(&|r, _| polar(r));
    let ixx = rho * integrate(&|r, z| 0.5 * polar(r) + area(r) * (z - zc).powi(2));
    let (zmin, zmax) = profile
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    let props = MassProperties {
        mass,
        center_of_mass: Vector3::new(0.0, 0.0, zc - 0.5 * (zmin + zmax)),
        inertia: Matrix3::from_diagonal(&Vector3::new(ixx, ixx, izz)),
    };
    (volume, props)
}

/// A bottle: body r = 35 mm to 150 mm, a conical shoulder to the neck
/// r = 12 mm at 190 mm, neck to 220 mm (m).
const BOTTLE: [(f64, f64); 6] = [
    (0.0, 0.0),
    (0.035, 0.0),
    (0.035, 0.15),
    (0.012, 0.19),
    (0.012, 0.22),
    (0.0, 0.22),
];
/// A can r = 33 mm, h = 120 mm, without its top.
const CAN_RADIUS: f64 = 0.033;
const CAN_HEIGHT: f64 = 0.12;

fn open_can() -> Mesh {
    revolution(&[(0.0, 0.0), (CAN_RADIUS, 0.0), (CAN_RADIUS, CAN_HEIGHT)])
}

/// The can's convex hull: the closed can.
const CLOSED_CAN: [(f64, f64); 4] = [
    (0.0, 0.0),
    (CAN_RADIUS, 0.0),
    (CAN_RADIUS, CAN_HEIGHT),
    (0.0, CAN_HEIGHT),
];

/// A cube of edge a with its minimum corner at `corner`, counter-clockwise
/// from outside.
fn cube(mesh: &mut Mesh, corner: [f64; 3], a: f64) {
    let p = |k: usize| [0, 1, 2].map(|i| corner[i] + a * ((k >> i) & 1) as f64);
    // Vertex k = x + 2 y + 4 z.
    for q in [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ] {
        mesh.triangle(p(q[0]), p(q[1]), p(q[2]));
        mesh.triangle(p(q[0]), p(q[2]), p(q[3]));
    }
}

fn write(name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn load(path: &Path, keys: &str) -> SimObject {
    let spec = format!("mesh:{}{keys}", path.display());
    spec.parse()
        .unwrap_or_else(|e| panic!("{spec} does not load: {e}"))
}

fn strict_error(path: &Path) -> String {
    let spec = format!("mesh:{},m=0.1", path.display());
    SimObject::from_spec_with(&spec, &MeshOptions::with_strict_meshes(true))
        .unwrap_err()
        .to_string()
}

/// The one warning of `object`, checked to name the file and hold every
/// one of `words`.
fn warning<'a>(object: &'a SimObject, path: &Path, words: &[&str]) -> &'a str {
    assert_eq!(object.warnings().len(), 1, "{:?}", object.warnings());
    let w = &object.warnings()[0];
    eprintln!("warning: {w}");
    assert!(w.contains(&path.display().to_string()), "{w}");
    for word in words {
        assert!(w.contains(word), "`{word}` not in: {w}");
    }
    w
}

/// Relative errors of mass, centre (over `scale`) and inertia against
/// `expected`, printed and checked below `tolerance`.
fn check(name: &str, got: &MassProperties, expected: &MassProperties, scale: f64, tolerance: f64) {
    let mass = (got.mass - expected.mass).abs() / expected.mass;
    let centre = (got.center_of_mass - expected.center_of_mass).norm() / scale;
    let inertia = (got.inertia - expected.inertia).norm() / expected.inertia.norm();
    eprintln!(
        "{name}: mass {:.6} kg (error {mass:.1e}), centre error {centre:.1e} of {scale} m, inertia error {inertia:.1e}",
        got.mass
    );
    assert!(
        mass < tolerance,
        "{name}: mass {} vs {}",
        got.mass,
        expected.mass
    );
    assert!(
        centre < tolerance,
        "{name}: centre {} vs {}",
        got.center_of_mass,
        expected.center_of_mass
    );
    assert!(
        inertia < tolerance,
        "{name}: inertia {} vs {}",
        got.inertia,
        expected.inertia
    );
}

#[test]
fn a_bottle_with_faces_wound_the_wrong_way_is_turned_round() {
    let bottle = revolution(&BOTTLE).flip_every(7);
    let flipped = (0..bottle.triangles.len()).filter(|k| k % 7 == 1).count();
    let path = write("bottle.obj", bottle.obj());
    let object = load(&path, ",m=0.5");
    warning(
        &object,
        &path,
        &[
            &format!(
                "{flipped} of {} faces wound against their neighbours",
                bottle.triangles.len()
            ),
            "mass properties from the repaired closed surface",
        ],
    );
    let (volume, expected) = revolution_closed_form(&BOTTLE, 0.5);
    eprintln!(
        "bottle V = {:.6e} m³, closed form {volume:.6e} m³",
        object.volume()
    );
    assert!((object.volume() - volume).abs() < 1e-9 * volume);
    check("bottle", &object.mass_properties(), &expected, 0.22, 1e-9);
    // The smooth bottle differs by the facetting, (2π/N)²/6 = 0.29 %.
    let smooth = PI
        * (0.035f64.powi(2) * 0.15
            + 0.04 / 3.0 * (0.035f64.powi(2) + 0.035 * 0.012 + 0.012f64.powi(2))
            + 0.012f64.powi(2) * 0.03);
    assert!(
        ((volume - smooth) / smooth).abs() < 0.004,
        "{volume} vs {smooth}"
    );
    // VHACD's parts for the contacts.
    assert!(object.parts().len() > 1, "{} parts", object.parts().len());
    // The same bottle in millimetres, scale=0.001.
    let mm = write(
        "bottle_mm.obj",
        revolution(&BOTTLE).flip_every(7).scaled(1e3).obj(),
    );
    let object_mm = load(&mm, ",m=0.5,scale=0.001");
    check(
        "bottle in mm",
        &object_mm.mass_properties(),
        &expected,
        0.22,
        1e-9,
    );
    // A density gives m = ρ V of the repaired surface.
    let light = load(&path, ",density=800");
    assert!((light.mass() - 800.0 * volume).abs() < 1e-9 * light.mass());
    let e = strict_error(&path);
    assert!(
        e.contains("bottle.obj") && e.contains("runs the same way in two faces"),
        "{e}"
    );
}

#[test]
fn an_open_can_is_its_convex_hull() {
    let path = write("can.obj", open_can().obj());
    let object = load(&path, ",m=0.35");
    warning(
        &object,
        &path,
        &[
            &format!("{SEGMENTS} boundary edges"),
            "not closed",
            "contacts and mass properties from its convex hull",
        ],
    );
    assert_eq!(object.parts().len(), 1);
    // The hull is the closed can: the N-gon prism exactly …
    let (volume, expected) = revolution_closed_form(&CLOSED_CAN, 0.35);
    assert!((object.volume() - volume).abs() < 1e-9 * volume);
    check(
        "open can",
        &object.mass_properties(),
        &expected,
        CAN_HEIGHT,
        1e-9,
    );
    // … and the solid cylinder within the facetting, (2π/N)²/6 = 0.29 %.
    let (r, h, m) = (CAN_RADIUS, CAN_HEIGHT, 0.35);
    let cylinder = MassProperties {
        mass: m,
        center_of_mass: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(
            m * (3.0 * r * r + h * h) / 12.0,
            m * (3.0 * r * r + h * h) / 12.0,
            m * r * r / 2.0,
        )),
    };
    check(
        "open can vs cylinder",
        &object.mass_properties(),
        &cylinder,
        h,
        0.004,
    );
    let cylinder_volume = PI * r * r * h;
    eprintln!(
        "can hull V = {:.6e} m³, cylinder {cylinder_volume:.6e} m³ ({:.3} %)",
        object.volume(),
        100.0 * (object.volume() / cylinder_volume - 1.0)
    );
    assert!((object.volume() / cylinder_volume - 1.0).abs() < 0.004);
    let e = strict_error(&path);
    assert!(
        e.contains("can.obj") && e.contains("not closed") && e.contains("one face only"),
        "{e}"
    );
}

#[test]
fn two_cubes_sharing_an_edge_still_close() {
    let a = 0.03;
    let mut mesh = Mesh::default();
    cube(&mut mesh, [0.0, 0.0, 0.0], a);
    cube(&mut mesh, [a, a, 0.0], a);
    let path = write("two_cubes.obj", mesh.obj());
    let object = load(&path, ",m=0.2");
    warning(
        &object,
        &path,
        &[
            "1 edge shared by four or more faces (non-manifold)",
            "repaired closed surface",
        ],
    );
    // Two boxes of a³ at ±(a/2, a/2, 0) from the bounding box's centre.
    let half = 0.1;
    let own = Matrix3::identity() * (half * a * a / 6.0);
    let d = Vector3::new(0.5 * a, 0.5 * a, 0.0);
    let shifted = (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * half;
    let expected = MassProperties {
        mass: 0.2,
        center_of_mass: Vector3::zeros(),
        inertia: (own + shifted) * 2.0,
    };
    assert!((object.volume() - 2.0 * a.powi(3)).abs() < 1e-12);
    check("two cubes", &object.mass_properties(), &expected, a, 1e-9);
    let e = strict_error(&path);
    assert!(
        e.contains("two_cubes.obj") && e.contains("runs the same way in two faces"),
        "{e}"
    );
}

#[test]
fn a_repeated_face_and_an_inside_out_cube_are_fixed() {
    let a = 0.04;
    let solid = |m: f64| MassProperties {
        mass: m,
        center_of_mass: Vector3::zeros(),
        inertia: Matrix3::identity() * (m * a * a / 6.0),
    };
    let mut mesh = Mesh::default();
    cube(&mut mesh, [0.1, 0.2, 0.3], a);
    let mut repeated = mesh.clone();
    let again = repeated.triangles[3];
    repeated.triangles.push([again[1], again[2], again[0]]);
    let path = write("repeated_face.obj", repeated.obj());
    let object = load(&path, ",m=0.1");
    warning(
        &object,
        &path,
        &["1 repeated face left out", "repaired closed surface"],
    );
    check(
        "repeated face",
        &object.mass_properties(),
        &solid(0.1),
        a,
        1e-9,
    );
    let e = strict_error(&path);
    assert!(
        e.contains("repeated_face.obj") && e.contains("runs the same way in two faces"),
        "{e}"
    );

    let mut inside_out = mesh.clone();
    for t in &mut inside_out.triangles {
        t.swap(1, 2);
    }
    let path = write("inside_out.obj", inside_out.obj());
    let object = load(&path, ",m=0.1");
    warning(&object, &path, &["inside out", "all faces reversed"]);
    check(
        "inside out",
        &object.mass_properties(),
        &solid(0.1),
        a,
        1e-9,
    );
    // The closed-mesh check takes a mesh inside out as it is, its volume
    // and inertia negated back.
    let strict = SimObject::from_spec_with(
        &format!("mesh:{},m=0.1", path.display()),
        &MeshOptions::with_strict_meshes(true),
    )
    .unwrap();
    assert!(strict.warnings().is_empty());
    check(
        "inside out, strict",
        &strict.mass_properties(),
        &solid(0.1),
        a,
        1e-9,
    );
    // A closed, well-wound cube loads without a warning.
    let path = write("good_cube.obj", mesh.obj());
    assert!(load(&path, ",m=0.1").warnings().is_empty());
}

#[test]
fn binary_and_ascii_stl_meshes_load_and_are_repaired() {
    // Binary: the bottle with faces wound the wrong way (f32 coordinates).
    let bottle = revolution(&BOTTLE).flip_every(5);
    let path = write("bottle.stl", bottle.stl_binary());
    let object = load(&path, ",m=0.5");
    warning(
        &object,
        &path,
        &[
            "faces wound against their neighbours",
            "repaired closed surface",
        ],
    );
    let (_, expected) = revolution_closed_form(&BOTTLE, 0.5);
    check(
        "binary STL bottle",
        &object.mass_properties(),
        &expected,
        0.22,
        1e-6,
    );
    let e = strict_error(&path);
    assert!(
        e.contains("bottle.stl") && e.contains("runs the same way in two faces"),
        "{e}"
    );
    // ASCII: the open can in millimetres.
    let path = write("can.stl", open_can().scaled(1e3).stl_ascii());
    let object = load(&path, ",m=0.35,scale=0.001");
    warning(&object, &path, &["boundary edges", "convex hull"]);
    let (_, expected) = revolution_closed_form(&CLOSED_CAN, 0.35);
    check(
        "ASCII STL can",
        &object.mass_properties(),
        &expected,
        CAN_HEIGHT,
        1e-6,
    );
    let e = strict_error(&path);
    assert!(e.contains("can.stl") && e.contains("not closed"), "{e}");
}

#[test]
fn empty_and_non_finite_meshes_are_errors_naming_the_file() {
    let error = |path: &Path| {
        format!("mesh:{},m=0.1", path.display())
            .parse::<SimObject>()
            .unwrap_err()
            .to_string()
    };
    let e = error(&write("nothing.obj", "# nothing\n"));
    assert!(
        e.contains("nothing.obj") && e.contains("no vertices"),
        "{e}"
    );
    let e = error(&write(
        "faceless.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n",
    ));
    assert!(e.contains("faceless.obj") && e.contains("no faces"), "{e}");
    let e = error(&write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"));
    assert!(e.contains("nan.obj") && e.contains("non-finite"), "{e}");
    let e = error(&write(
        "flat.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n",
    ));
    assert!(e.contains("flat.obj") && e.contains("no volume"), "{e}");
    let e = error(&write("degenerate.obj", "v 0 0 0\nv 1 0 0\nf 1 1 2\n"));
    assert!(e.contains("degenerate.obj"), "{e}");
    let e = error(&write("empty.stl", Mesh::default().stl_binary()));
    assert!(e.contains("empty.stl") && e.contains("no vertices"), "{e}");
    let mut nan = Mesh::default();
    nan.triangle([0.0, 0.0, 0.0], [f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0]);
    let e = error(&write("nan.stl", nan.stl_binary()));
    assert!(e.contains("nan.stl") && e.contains("not finite"), "{e}");
    let cube_path = {
        let mut mesh = Mesh::default();
        cube(&mut mesh, [0.0; 3], 0.01);
        write("scaled_cube.obj", mesh.obj())
    };
    for scale in ["0", "-1", "inf"] {
        let e = error(&PathBuf::from(format!(
            "{},scale={scale}",
            cube_path.display()
        )));
        assert!(
            e.contains("scaled_cube.obj") && e.contains("scale"),
            "{scale}: {e}"
        );
    }
}

#[test]
fn an_open_can_rests_on_the_table_with_its_weight() {
    let path = write("can_table.obj", open_can().obj());
    let can = load(&path, ",m=0.35");
    let mut world = SimWorld::with_table(Vector3::new(0.0, 0.0, -G), 1e-3).unwrap();
    let handle = world
        .add_object(
            &can,
            &Isometry3::translation(0.0, 0.0, 0.5 * CAN_HEIGHT + 1e-4),
        )
        .unwrap();
    // Rapier's contact on the hull's 48-gon base jitters (speeds of some
    // cm/s, as for any hull of a many-sided face): the table's force
    // averaged over the second half second carries the weight.
    let (steps, mut mean) = (1000, Vector3::zeros());
    for k in 0..steps {
        world.step().unwrap();
        if k >= steps / 2 {
            mean += world.table_force(handle) / (steps / 2) as f64;
        }
    }
    let weight = 0.35 * G;
    eprintln!(
        "open can: mean table force {:.6} N, m g = {weight:.6} N",
        mean.z
    );
    assert!((mean.z - weight).abs() < 0.01 * weight, "{mean:?}");
    // Still standing where it was put (the jitter rocks it by ~2°).
    let pose = world.pose(handle);
    let tilt = (pose.rotation * Vector3::z())
        .angle(&Vector3::z())
        .to_degrees();
    let drift = (pose.translation.vector - Vector3::new(0.0, 0.0, 0.5 * CAN_HEIGHT)).norm();
    eprintln!("open can: tilt {tilt:.3}°, drift {:.3} mm", drift * 1e3);
    assert!(tilt < 5.0 && drift < 0.01, "tilt {tilt}°, drift {drift} m");
}
