//! Objects from text: `SHAPE:key=value,…` with units, or a built-in name.
//!
//! | shape | keys (lengths m / cm / mm, mass kg / g) |
//! | --- | --- |
//! | `sphere` | `r`, `m` |
//! | `cylinder` | `r`, `h`, `m` |
//! | `box` | `x`, `y`, `z` (full edges), `m` |
//! | `capsule` | `r`, `l` (cylindrical part), `m` |
//! | `card` | `x`, `y`, `z` (default 85.6 × 54 × 0.76 mm), `m` (default 5 g) |
//! | `cup` | `r`, `h`, `wall`, `base`, `m` |
//!
//! Every shape also takes `mu` (friction, default 0.5) and `e` (restitution,
//! default 0.1). A bare number is in SI units. The built-in names are those
//! of [`crate::builtin_objects`].

use std::str::FromStr;

use nalgebra::Vector3;

use crate::builtin_objects;
use crate::error::{Result, SimError};
use crate::object::{Primitive, SimObject, DEFAULT_FRICTION, DEFAULT_RESTITUTION};

/// The keys every shape takes besides its dimensions.
const COMMON_KEYS: [&str; 3] = ["m", "mu", "e"];

impl FromStr for SimObject {
    type Err = SimError;

    /// Parses `SHAPE:key=value,…` or a built-in name (see the [module
    /// documentation](crate::object_spec)); errors name the spec and the
    /// key, the unit or the value that is wrong.
    fn from_str(spec: &str) -> Result<Self> {
        let spec = spec.trim();
        let fail = |reason: String| SimError::ObjectSpec {
            spec: spec.into(),
            reason,
        };
        let Some((shape, args)) = spec.split_once(':') else {
            return builtin_objects::by_name(spec).ok_or_else(|| {
                fail(format!(
                    "not SHAPE:key=value,… and not a built-in object (one of {})",
                    builtin_objects::NAMES.join(", ")
                ))
            });
        };
        let mut values: Vec<(&str, f64)> = Vec::new();
        for item in args.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (key, text) = item
                .split_once('=')
                .ok_or_else(|| fail(format!("`{item}` is not key=value")))?;
            let key = key.trim();
            if values.iter().any(|(k, _)| *k == key) {
                return Err(fail(format!("`{key}` is given twice")));
            }
            let value = parse_quantity(key, text.trim()).map_err(fail)?;
            values.push((key, value));
        }
        let shape = shape.trim();
        let keys: &[&str] = match shape {
            "sphere" => &["r"],
            "cylinder" => &["r", "h"],
            "box" | "card" => &["x", "y", "z"],
            "capsule" => &["r", "l"],
            "cup" => &["r", "h", "wall", "base"],
            other => {
                return Err(fail(format!(
                    "unknown shape `{other}` (sphere, cylinder, box, capsule, card, cup)"
                )))
            }
        };
        if let Some((key, _)) = values
            .iter()
            .find(|(k, _)| !keys.contains(k) && !COMMON_KEYS.contains(k))
        {
            return Err(fail(format!(
                "`{key}` is not a key of {shape} (its keys: {}, m, mu, e)",
                keys.join(", ")
            )));
        }
        let get = |key: &str| values.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
        let card = builtin_objects::CARD_SIZE;
        let need = |key: &str| {
            get(key)
                .or(match (shape, key) {
                    ("card", "x") => Some(card.x),
                    ("card", "y") => Some(card.y),
                    ("card", "z") => Some(card.z),
                    ("card", "m") => Some(builtin_objects::CARD_MASS),
                    _ => None,
                })
                .ok_or_else(|| fail(format!("{shape} needs `{key}`")))
        };
        let mass = need("m")?;
        let mut object = match shape {
            "sphere" => SimObject::primitive(shape, Primitive::Sphere { radius: need("r")? }, mass),
            "cylinder" => SimObject::primitive(
                shape,
                Primitive::Cylinder {
                    radius: need("r")?,
                    height: need("h")?,
                },
                mass,
            ),
            "box" | "card" => SimObject::primitive(
                shape,
                Primitive::Cuboid {
                    size: Vector3::new(need("x")?, need("y")?, need("z")?),
                },
                mass,
            ),
            "capsule" => SimObject::primitive(
                shape,
                Primitive::Capsule {
                    radius: need("r")?,
                    length: need("l")?,
                },
                mass,
            ),
            _ => SimObject::cup(
                shape,
                need("r")?,
                need("h")?,
                need("wall")?,
                need("base")?,
                mass,
            ),
        }
        .map_err(|e| fail(e.to_string()))?;
        let friction = get("mu").unwrap_or(DEFAULT_FRICTION);
        let restitution = get("e").unwrap_or(DEFAULT_RESTITUTION);
        object = SimObject::new(spec, object.parts, object.mass, friction, restitution)
            .map_err(|e| fail(e.to_string()))?;
        Ok(object)
    }
}

/// A number with an optional unit, in SI: lengths m, cm, mm; masses kg, g;
/// `mu` and `e` bare. Errors name the key and the text.
fn parse_quantity(key: &str, text: &str) -> std::result::Result<f64, String> {
    let units: &[(&str, f64)] = match key {
        "m" => &[("kg", 1.0), ("g", 1e-3)],
        "mu" | "e" => &[],
        _ => &[("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)],
    };
    let (number, scale) = units
        .iter()
        .find_map(|(unit, scale)| text.strip_suffix(unit).map(|n| (n, *scale)))
        .unwrap_or((text, 1.0));
    let value: f64 = number.trim().parse().map_err(|_| {
        format!(
            "`{key}={text}`: `{number}` is not a number{}",
            unit_hint(units)
        )
    })?;
    if !value.is_finite() {
        return Err(format!("`{key}={text}` is not finite"));
    }
    Ok(value * scale)
}

fn unit_hint(units: &[(&str, f64)]) -> String {
    if units.is_empty() {
        String::new()
    } else {
        let names: Vec<&str> = units.iter().map(|(u, _)| *u).collect();
        format!(" (units: {})", names.join(", "))
    }
}
