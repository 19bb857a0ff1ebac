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
//!
//! `mesh:PATH[,m=…|mass=…][,density=…][,scale=…][,mu=…|friction=…][,e=…]`
//! reads the Wavefront OBJ or (`.stl`) STL mesh at PATH
//! ([`crate::mesh_object`]): its mass m, or its density ρ in kg/m³
//! (default 1000, m = ρ V); the file's coordinates times `scale` are metres
//! (default 1; `scale=0.001` for a mesh in millimetres). A mesh that is
//! not a closed surface loads with a warning ([`SimObject::warnings`]);
//! [`SimObject::from_spec_with`] with [`MeshOptions::strict_meshes`]
//! refuses it instead.

use std::str::FromStr;

use nalgebra::Vector3;

use crate::builtin_objects;
use crate::error::{Result, SimError};
use crate::mesh_object::{mesh_object, MeshMass, MeshOptions};
use crate::object::{Primitive, SimObject, DEFAULT_FRICTION, DEFAULT_RESTITUTION};

/// The keys every shape takes besides its dimensions.
const COMMON_KEYS: [&str; 3] = ["m", "mu", "e"];

impl FromStr for SimObject {
    type Err = SimError;

    /// Parses `SHAPE:key=value,…` or a built-in name (see the [module
    /// documentation](crate::object_spec)); errors name the spec and the
    /// key, the unit or the value that is wrong. A mesh is read with the
    /// default [`MeshOptions`] (repaired, with warnings).
    fn from_str(spec: &str) -> Result<Self> {
        Self::from_spec_with(spec, &MeshOptions::default())
    }
}

impl SimObject {
    /// Parses an object spec as [`str::parse`] does, reading a `mesh:` with
    /// `options` (`strict_meshes`: a mesh that is not a closed surface is an
    /// error).
    ///
    /// ```
    /// use hand_sim::mesh_object::MeshOptions;
    /// use hand_sim::SimObject;
    /// let strict = MeshOptions::with_strict_meshes(true);
    /// let ball = SimObject::from_spec_with("sphere:r=2cm,m=50g", &strict)?;
    /// assert!(ball.warnings().is_empty());
    /// # Ok::<(), hand_sim::SimError>(())
    /// ```
    pub fn from_spec_with(spec: &str, options: &MeshOptions) -> Result<Self> {
        let spec = spec.trim();
        let fail = |reason: String| SimError::ObjectSpec {
            spec: spec.into(),
            reason,
        };
        if let Some(rest) = spec.strip_prefix("mesh:") {
            return mesh_spec(rest, options)
                .map(|mut object| {
                    object.name = spec.into();
                    object
                })
                .map_err(fail);
        }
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

/// The object of `mesh:` spec's text after the colon; errors are the
/// spec's reason.
fn mesh_spec(rest: &str, options: &MeshOptions) -> std::result::Result<SimObject, String> {
    let (path, args) = rest.split_once(',').unwrap_or((rest, ""));
    let path = path.trim();
    if path.is_empty() {
        return Err("mesh needs a file path: mesh:PATH[,m=…]".into());
    }
    let mut values: Vec<(&str, f64)> = Vec::new();
    for item in args.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (key, text) = item
            .split_once('=')
            .ok_or_else(|| format!("`{item}` is not key=value"))?;
        let key = match key.trim() {
            "mass" => "m",
            "friction" => "mu",
            other => other,
        };
        if !["m", "density", "scale", "mu", "e"].contains(&key) {
            return Err(format!(
                "`{key}` is not a key of mesh (its keys: m or mass, density, scale, mu or friction, e)"
            ));
        }
        if values.iter().any(|(k, _)| *k == key) {
            return Err(format!("`{key}` is given twice"));
        }
        values.push((key, parse_quantity(key, text.trim())?));
    }
    let get = |key: &str| values.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
    let mass = match (get("m"), get("density")) {
        (Some(_), Some(_)) => return Err("give the mass or the density, not both".into()),
        (Some(m), None) => MeshMass::Mass(m),
        (None, density) => MeshMass::Density(density.unwrap_or(DEFAULT_DENSITY)),
    };
    mesh_object(
        std::path::Path::new(path),
        mass,
        get("scale").unwrap_or(1.0),
        get("mu").unwrap_or(DEFAULT_FRICTION),
        get("e").unwrap_or(DEFAULT_RESTITUTION),
        options,
    )
    .map_err(|e| e.to_string())
}

/// The specs of a comma-separated list, where a comma also separates a
/// spec's keys: a new spec starts at an item with `:` or without `=`.
///
/// ```
/// use hand_sim::object_spec::split_specs;
/// let specs = split_specs("card, sphere:r=2cm,m=50g, mesh:a.obj,scale=0.001");
/// assert_eq!(specs, ["card", "sphere:r=2cm,m=50g", "mesh:a.obj,scale=0.001"]);
/// ```
pub fn split_specs(list: &str) -> Vec<String> {
    let mut specs: Vec<String> = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let starts = item.contains(':') || !item.contains('=');
        match specs.last_mut() {
            Some(last) if !starts => {
                last.push(',');
                last.push_str(item);
            }
            _ => specs.push(item.to_string()),
        }
    }
    specs
}

/// The length of `key=text` in metres: a number with an optional unit m,
/// cm or mm (a bare number is in metres), as the shapes' dimensions are
/// written; errors name the key and the text.
///
/// ```
/// use hand_sim::object_spec::parse_length;
/// assert_eq!(parse_length("px", "25mm"), Ok(0.025));
/// assert!(parse_length("px", "25 furlongs").is_err());
/// ```
pub fn parse_length(key: &str, text: &str) -> std::result::Result<f64, String> {
    parse_in_units(key, text.trim(), LENGTH_UNITS)
}

/// The units of a length and their scale to metres.
const LENGTH_UNITS: &[(&str, f64)] = &[("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)];

/// Density of a mesh object given neither mass nor density (kg/m³).
pub const DEFAULT_DENSITY: f64 = 1000.0;

/// A number with an optional unit, in SI: lengths m, cm, mm; masses kg, g;
/// `mu` and `e` bare. Errors name the key and the text.
fn parse_quantity(key: &str, text: &str) -> std::result::Result<f64, String> {
    let units: &[(&str, f64)] = match key {
        "m" => &[("kg", 1.0), ("g", 1e-3)],
        "mu" | "e" | "density" => &[],
        _ => LENGTH_UNITS,
    };
    parse_in_units(key, text, units)
}

/// `key=text` as a number with one of `units` (or none: scale 1), in SI.
fn parse_in_units(
    key: &str,
    text: &str,
    units: &[(&str, f64)],
) -> std::result::Result<f64, String> {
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
