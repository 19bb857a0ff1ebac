//! Objects against closed-form mass properties (independent of parry's
//! code paths: textbook formulas), the specification parser and its errors,
//! and the built-in objects of the papers.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use hand_sim::builtin_objects::{self, NAMES, TABLE3};
use hand_sim::{Primitive, SimObject};
use nalgebra::{Matrix3, Vector3};

fn parse(spec: &str) -> SimObject {
    spec.parse().unwrap_or_else(|e| panic!("{spec}: {e}"))
}

fn error(spec: &str) -> String {
    spec.parse::<SimObject>().unwrap_err().to_string()
}

#[test]
fn primitives_have_their_textbook_inertias() {
    let (m, r, h) = (0.05, 0.02, 0.06);
    let cylinder = parse("cylinder:r=20mm,h=60mm,m=50g").mass_properties();
    let side = m * (3.0 * r * r + h * h) / 12.0;
    // The cylinder is turned onto z through parry's principal frame, whose
    // eigen-decomposition of the two equal transverse moments carries ~2e-9.
    assert_relative_eq!(
        cylinder.inertia,
        Matrix3::from_diagonal(&Vector3::new(side, side, m * r * r / 2.0)),
        epsilon = 1e-15,
        max_relative = 1e-8
    );
    assert_relative_eq!(cylinder.mass, m, max_relative = 1e-12);
    assert!(cylinder.center_of_mass.norm() < 1e-15);

    let ball = parse("sphere:r=3cm,m=100g").mass_properties();
    assert_relative_eq!(
        ball.inertia,
        Matrix3::identity() * (0.4 * 0.1 * 0.03 * 0.03),
        max_relative = 1e-12
    );

    let (x, y, z) = (0.08, 0.03, 0.02);
    let bar = parse("box:x=80mm,y=30mm,z=20mm,m=0.3kg").mass_properties();
    let expected = Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y) * (0.3 / 12.0);
    assert_relative_eq!(
        bar.inertia,
        Matrix3::from_diagonal(&expected),
        max_relative = 1e-12
    );

    // Capsule: a cylinder (length l) and two hemispheres at uniform density.
    let (m, r, l) = (0.2, 0.01, 0.05);
    let capsule = parse("capsule:r=10mm,l=50mm,m=200g").mass_properties();
    let (vc, vs) = (PI * r * r * l, 4.0 / 3.0 * PI * r.powi(3));
    let (mc, ms) = (m * vc / (vc + vs), m * vs / (vc + vs));
    let axial = mc * r * r / 2.0 + ms * 0.4 * r * r;
    let transverse =
        mc * (l * l / 12.0 + r * r / 4.0) + ms * (0.4 * r * r + l * l / 4.0 + 3.0 * l * r / 8.0);
    assert_relative_eq!(
        capsule.inertia,
        Matrix3::from_diagonal(&Vector3::new(transverse, transverse, axial)),
        max_relative = 1e-12
    );
}

#[test]
fn a_cup_is_a_base_and_a_wall_of_convex_staves() {
    let cup = builtin_objects::by_name("cup").unwrap();
    assert_eq!(cup.parts().len(), 1 + hand_sim::object::STAVES);
    let props = cup.mass_properties();
    assert_relative_eq!(props.mass, 0.12, max_relative = 1e-12);
    // Closed form of the cup it approximates: a disc base (r, b) and a
    // hollow cylinder wall (r − w … r, height h − b) at one density.
    let (r, h, w, b) = (0.04, 0.095, 0.003, 0.005);
    let (v_base, v_wall) = (PI * r * r * b, PI * (r * r - (r - w).powi(2)) * (h - b));
    let rho = 0.12 / (v_base + v_wall);
    let (m_base, m_wall) = (rho * v_base, rho * v_wall);
    let (z_base, z_wall) = (-h / 2.0 + b / 2.0, b / 2.0);
    let z_com = (m_base * z_base + m_wall * z_wall) / 0.12;
    assert!(
        props.center_of_mass.xy().norm() < 1e-12,
        "{}",
        props.center_of_mass
    );
    assert_relative_eq!(props.center_of_mass.z, z_com, max_relative = 0.02);
    let axial = m_base * r * r / 2.0 + m_wall * (r * r + (r - w).powi(2)) / 2.0;
    let (hw, ri) = (h - b, r - w);
    let transverse = m_base * (3.0 * r * r + b * b) / 12.0
        + m_base * (z_base - z_com).powi(2)
        + m_wall * (3.0 * (r * r + ri * ri) + hw * hw) / 12.0
        + m_wall * (z_wall - z_com).powi(2);
    // 24 flat staves for a round wall: a few per cent.
    assert_relative_eq!(props.inertia[(2, 2)], axial, max_relative = 0.03);
    assert_relative_eq!(props.inertia[(0, 0)], transverse, max_relative = 0.03);
    assert_relative_eq!(props.inertia[(1, 1)], transverse, max_relative = 0.03);
}

#[test]
fn the_irregular_object_has_the_centre_of_mass_of_its_two_boxes() {
    let object = builtin_objects::by_name("irregular-object").unwrap();
    let props = object.mass_properties();
    // Volumes 120·40·30 and 40·40·40 mm³ at (0, 0, −15) and (40, 0, 20) mm.
    let (v1, v2) = (120.0 * 40.0 * 30.0, 40.0f64.powi(3));
    let com =
        (Vector3::new(0.0, 0.0, -0.015) * v1 + Vector3::new(0.04, 0.0, 0.02) * v2) / (v1 + v2);
    assert_relative_eq!(props.center_of_mass, com, epsilon = 1e-15);
    assert_relative_eq!(props.mass, 0.5, max_relative = 1e-12);
    // Non-convex: its parts' volume is less than its bounding box's.
    assert!(object.volume() < 0.12 * 0.04 * 0.07);
}

#[test]
fn specifications_read_units_and_defaults() {
    let a = parse("cylinder:r=20mm,h=6cm,m=50g");
    let b = parse("cylinder: r = 0.02 , h=0.06m, m=0.05kg");
    assert_eq!(a.parts(), b.parts());
    assert_eq!(a.mass(), 0.05);
    assert_eq!((a.friction(), a.restitution()), (0.5, 0.1));
    let c = parse("box:x=80mm,y=30mm,z=2cm,m=300g,mu=0.3,e=0");
    assert_eq!((c.friction(), c.restitution()), (0.3, 0.0));
    assert_eq!(
        c.parts()[0].primitive,
        Primitive::Cuboid {
            size: Vector3::new(0.08, 0.03, 0.02)
        }
    );
    let card = parse("card");
    assert_eq!(card.mass(), builtin_objects::CARD_MASS);
    let thicker = parse("card:z=2mm");
    assert_eq!(thicker.mass(), builtin_objects::CARD_MASS);
    assert_eq!(
        thicker.parts()[0].primitive,
        Primitive::Cuboid {
            size: Vector3::new(0.0856, 0.054, 0.002)
        }
    );
}

#[test]
fn bad_specifications_are_errors_naming_the_item() {
    for (spec, words) in [
        ("cylinder:r=0mm,h=60mm,m=50g", &["radius", "> 0"][..]),
        ("cylinder:r=20mm,h=-6cm,m=50g", &["height"]),
        ("sphere:r=10mm,m=-1g", &["mass"]),
        ("sphere:r=10mm,m=0g", &["mass"]),
        ("pyramid:r=1", &["unknown shape", "pyramid"]),
        ("sphere:r=10mm", &["needs `m`"]),
        ("sphere:r=10mm,m=5g,h=3mm", &["`h`", "not a key of sphere"]),
        ("sphere:r=ten,m=5g", &["`r=ten`", "not a number"]),
        ("sphere:r=1cm,m=5lb", &["`m=5lb`", "kg, g"]),
        ("sphere:r=1cm,m=5g,e=2", &["restitution"]),
        ("sphere:r=1cm,m=5g,mu=-0.1", &["friction"]),
        ("sphere:r=1cm,r=2cm,m=5g", &["`r` is given twice"]),
        ("sphere:r", &["`r` is not key=value"]),
        ("sphere:r=inf,m=5g", &["not finite"]),
        ("cup:r=40mm,h=95mm,wall=50mm,base=5mm,m=0.1", &["wall"]),
        ("teapot", &["not a built-in object", "plastic-cylinder"]),
    ] {
        let message = error(spec);
        assert!(message.contains(spec.trim()), "{spec}: {message}");
        for word in words {
            assert!(message.contains(word), "{spec}: `{message}` lacks `{word}`");
        }
    }
}

#[test]
fn the_built_in_objects_are_the_papers_objects() {
    for name in NAMES {
        let object = parse(name);
        let props = object.mass_properties();
        assert!(
            props.mass > 0.0 && props.inertia.symmetric_eigenvalues().min() > 0.0,
            "{name}"
        );
    }
    let masses: Vec<f64> = TABLE3.iter().map(|(n, _)| parse(n).mass()).collect();
    assert_eq!(masses, [0.05, 0.1, 0.3, 0.2, 0.5]);
    let rates: Vec<f64> = TABLE3.iter().map(|(_, r)| *r).collect();
    assert_eq!(rates, [1.0, 0.95, 0.9, 0.98, 0.85]);
    assert_eq!(
        parse("plastic-cylinder").parts(),
        parse("cylinder:r=20mm,h=60mm,m=50g").parts()
    );
    assert_eq!(
        parse("rubber-ball").parts(),
        parse("sphere:r=30mm,m=100g").parts()
    );
}
