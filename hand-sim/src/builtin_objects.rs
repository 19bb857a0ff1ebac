//! The objects of the papers' grasp experiments.
//!
//! | name | object | source | our choices |
//! | --- | --- | --- | --- |
//! | `plastic-cylinder` | 50 g, Ø 40 × 60 mm | paper 003, Table 3 (grasped in 100 % of trials) | μ = 0.4 |
//! | `rubber-ball` | 100 g, Ø 60 mm | paper 003, Table 3 (95 %) | μ = 0.9, e = 0.5 |
//! | `metal-tool` | 300 g, 80 × 30 × 20 mm | paper 003, Table 3 (90 %) | a box; μ = 0.3 |
//! | `fragile-box` | 200 g, 100 × 50 × 30 mm | paper 003, Table 3 (98 %) | μ = 0.5 |
//! | `irregular-object` | 500 g, ~120 mm | paper 003, Table 3 (85 %) | an L of two boxes: a 120 × 40 × 30 mm bar with a 40 × 40 × 40 mm block on one end (non-convex); μ = 0.5 |
//! | `card` | a thin card | paper 000 (the virtual hand grasps a card) | ISO/IEC 7810 ID-1 size 85.6 × 54 × 0.76 mm, 5 g, μ = 0.4 |
//! | `cup` | a cup | paper 000 (the virtual hand grasps a cup) | outer Ø 80 mm, 95 mm high, 3 mm wall, 5 mm base, 120 g, μ = 0.5 |

use nalgebra::Vector3;

use crate::object::{Part, Primitive, SimObject};

/// The built-in object names.
pub const NAMES: [&str; 7] = [
    "plastic-cylinder",
    "rubber-ball",
    "metal-tool",
    "fragile-box",
    "irregular-object",
    "card",
    "cup",
];

/// The five objects of paper 003's Table 3 and the grasp success rate the
/// paper reports for each (fraction of trials).
pub const TABLE3: [(&str, f64); 5] = [
    ("plastic-cylinder", 1.00),
    ("rubber-ball", 0.95),
    ("metal-tool", 0.90),
    ("fragile-box", 0.98),
    ("irregular-object", 0.85),
];

/// ID-1 card edges (m).
pub const CARD_SIZE: Vector3<f64> = Vector3::new(0.0856, 0.054, 0.00076);
/// Card mass (kg).
pub const CARD_MASS: f64 = 0.005;

/// The built-in object `name`, or `None`.
pub fn by_name(name: &str) -> Option<SimObject> {
    let cuboid = |x: f64, y: f64, z: f64| Primitive::Cuboid {
        size: Vector3::new(x, y, z),
    };
    let with = |object: SimObject, friction: f64, restitution: f64| {
        SimObject::new(name, object.parts, object.mass, friction, restitution)
    };
    let object = match name {
        "plastic-cylinder" => SimObject::primitive(
            name,
            Primitive::Cylinder {
                radius: 0.02,
                height: 0.06,
            },
            0.05,
        )
        .and_then(|o| with(o, 0.4, 0.1)),
        "rubber-ball" => SimObject::primitive(name, Primitive::Sphere { radius: 0.03 }, 0.1)
            .and_then(|o| with(o, 0.9, 0.5)),
        "metal-tool" => SimObject::primitive(name, cuboid(0.08, 0.03, 0.02), 0.3)
            .and_then(|o| with(o, 0.3, 0.1)),
        "fragile-box" => {
            SimObject::primitive(name, cuboid(0.1, 0.05, 0.03), 0.2).and_then(|o| with(o, 0.5, 0.1))
        }
        "irregular-object" => SimObject::new(
            name,
            vec![
                Part::at(Vector3::new(0.0, 0.0, -0.015), cuboid(0.12, 0.04, 0.03)),
                Part::at(Vector3::new(0.04, 0.0, 0.02), cuboid(0.04, 0.04, 0.04)),
            ],
            0.5,
            0.5,
            0.1,
        ),
        "card" => SimObject::primitive(name, Primitive::Cuboid { size: CARD_SIZE }, CARD_MASS)
            .and_then(|o| with(o, 0.4, 0.1)),
        "cup" => SimObject::cup(name, 0.04, 0.095, 0.003, 0.005, 0.12),
        _ => return None,
    };
    object.ok()
}
