//! Convex hull of a point set in 6-D by quickhull with simplicial facets.
//!
//! The hull is kept as a list of oriented 5-simplices (6 vertices each);
//! neighbouring facets share a ridge (5 vertices), found through a map from
//! sorted ridges to the two facets that hold them. Each facet keeps the
//! points outside it (its conflict list); the farthest such point is added by
//! deleting the facets it sees and coning the horizon to it. Points within
//! `tolerance` of a facet's plane count as inside, so co-hyperplanar points
//! leave that region triangulated by the points already added (like qhull's
//! `Qt` output). Orientation is fixed with a point strictly inside the first
//! simplex. After the build every ridge must have two facets and every input
//! point must lie inside every facet; otherwise the input is perturbed by a
//! deterministic amount of relative size 1e-12 and the build is repeated.

use std::collections::HashMap;

use nalgebra::{Matrix5, Vector6};

/// One facet of the hull: a·x = b with a the outward unit normal.
#[derive(Debug, Clone, PartialEq)]
pub struct HullFacet {
    /// Sorted indices of the facet's 6 vertices in the input.
    pub vertices: [usize; 6],
    /// Outward unit normal a.
    pub normal: Vector6<f64>,
    /// Offset b = a·v for every vertex v; the signed distance of the origin
    /// to the facet's plane, positive when the origin is on the inner side.
    pub offset: f64,
}

/// Why a hull could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HullFailure {
    /// The points do not span 6-D (fewer than 7 or all within a hyperplane).
    LowerDimensional,
    /// The build stayed inconsistent after every perturbation.
    Inconsistent,
}

/// The facets of the convex hull of `points` (finite): every facet a·x = b
/// has all points with a·x ≤ b + tolerance. Cost: O(N F) plane tests for N
/// points and F facets, allocating the facet list and conflict lists.
pub fn convex_hull_6d(points: &[Vector6<f64>]) -> Result<Vec<HullFacet>, HullFailure> {
    let scale = points
        .iter()
        .map(|p| p.amax())
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE);
    for attempt in 0..4 {
        let perturbed;
        let input = if attempt == 0 {
            points
        } else {
            let size = scale * 1e-12 * 10f64.powi(attempt - 1);
            perturbed = perturb(points, size);
            &perturbed[..]
        };
        match build(input, scale) {
            Ok(facets) => return Ok(facets),
            Err(HullFailure::LowerDimensional) => return Err(HullFailure::LowerDimensional),
            Err(HullFailure::Inconsistent) => continue,
        }
    }
    Err(HullFailure::Inconsistent)
}

/// Each coordinate moved by `size` times a fixed pseudo-random number in
/// [−1, 1] (a SplitMix64 sequence), so results are reproducible.
fn perturb(points: &[Vector6<f64>], size: f64) -> Vec<Vector6<f64>> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    points
        .iter()
        .map(|p| p.map(|x| x + size * next()))
        .collect()
}

struct Facet {
    vertices: [usize; 6],
    normal: Vector6<f64>,
    offset: f64,
    outside: Vec<usize>,
    alive: bool,
}

impl Facet {
    fn distance(&self, point: &Vector6<f64>) -> f64 {
        self.normal.dot(point) - self.offset
    }
}

/// The ridge of `vertices` without entry `skip`, sorted.
fn ridge_without(vertices: &[usize; 6], skip: usize) -> [usize; 5] {
    let mut ridge = [0; 5];
    let mut k = 0;
    for (i, &v) in vertices.iter().enumerate() {
        if i != skip {
            ridge[k] = v;
            k += 1;
        }
    }
    ridge
}

/// The plane through 6 points, oriented away from `interior`: the normal is
/// the generalised cross product of the 5 edge vectors from the first vertex
/// (cofactors of the 5 × 6 edge matrix). `None` when the points are affinely
/// dependent relative to their size or `interior` is on the plane.
fn oriented_plane(
    points: &[Vector6<f64>],
    vertices: &[usize; 6],
    interior: &Vector6<f64>,
    tolerance: f64,
) -> Option<(Vector6<f64>, f64)> {
    let origin = points[vertices[0]];
    let edges: Vec<Vector6<f64>> = vertices[1..].iter().map(|&v| points[v] - origin).collect();
    let mut normal = Vector6::zeros();
    for column in 0..6 {
        let minor = Matrix5::from_fn(|r, c| edges[r][if c < column { c } else { c + 1 }]);
        let sign = if column % 2 == 0 { 1.0 } else { -1.0 };
        normal[column] = sign * minor.determinant();
    }
    let length = normal.norm();
    let edge_product: f64 = edges.iter().map(|e| e.norm()).product();
    if !length.is_finite() || length <= 1e-13 * edge_product {
        return None;
    }
    normal /= length;
    let mut offset = normal.dot(&origin);
    if normal.dot(interior) > offset {
        normal = -normal;
        offset = -offset;
    }
    if offset - normal.dot(interior) <= tolerance {
        return None;
    }
    Some((normal, offset))
}

/// Seven affinely independent points, each the farthest from the affine
/// span of the ones before (the first two the farthest apart along the
/// widest coordinate).
fn initial_simplex(points: &[Vector6<f64>], tolerance: f64) -> Option<[usize; 7]> {
    let mut widest = (0, 0, 0, 0.0);
    for axis in 0..6 {
        let (mut low, mut high) = (0, 0);
        for (i, p) in points.iter().enumerate() {
            if p[axis] < points[low][axis] {
                low = i;
            }
            if p[axis] > points[high][axis] {
                high = i;
            }
        }
        let spread = points[high][axis] - points[low][axis];
        if spread > widest.3 {
            widest = (axis, low, high, spread);
        }
    }
    let mut chosen = [widest.1, widest.2, 0, 0, 0, 0, 0];
    let base = points[widest.1];
    let mut basis: Vec<Vector6<f64>> = Vec::with_capacity(6);
    let first = points[widest.2] - base;
    if first.norm().is_nan() || first.norm() <= tolerance {
        return None;
    }
    basis.push(first.normalize());
    for slot in chosen.iter_mut().skip(2) {
        let mut best = (0, 0.0);
        for (i, p) in points.iter().enumerate() {
            let mut d = p - base;
            for b in &basis {
                d -= b * b.dot(&d);
            }
            let distance = d.norm();
            if distance > best.1 {
                best = (i, distance);
            }
        }
        if best.1 <= tolerance {
            return None;
        }
        let mut d = points[best.0] - base;
        for b in &basis {
            d -= b * b.dot(&d);
        }
        // A second Gram–Schmidt pass keeps the basis orthonormal.
        for b in &basis {
            d -= b * b.dot(&d);
        }
        basis.push(d.normalize());
        *slot = best.0;
    }
    Some(chosen)
}

fn build(points: &[Vector6<f64>], scale: f64) -> Result<Vec<HullFacet>, HullFailure> {
    if points.len() < 7 {
        return Err(HullFailure::LowerDimensional);
    }
    let tolerance = 1e-11 * scale;
    let simplex = initial_simplex(points, 1e-9 * scale).ok_or(HullFailure::LowerDimensional)?;
    let interior = simplex.iter().map(|&i| points[i]).sum::<Vector6<f64>>() / 7.0;

    let mut facets: Vec<Facet> = Vec::new();
    let mut ridges: HashMap<[usize; 5], [usize; 2]> = HashMap::new();
    let add_facet = |facets: &mut Vec<Facet>,
                     ridges: &mut HashMap<[usize; 5], [usize; 2]>,
                     mut vertices: [usize; 6]|
     -> Result<usize, HullFailure> {
        vertices.sort_unstable();
        let (normal, offset) = oriented_plane(points, &vertices, &interior, tolerance)
            .ok_or(HullFailure::Inconsistent)?;
        let id = facets.len();
        facets.push(Facet {
            vertices,
            normal,
            offset,
            outside: Vec::new(),
            alive: true,
        });
        for skip in 0..6 {
            let slot = ridges
                .entry(ridge_without(&vertices, skip))
                .or_insert([usize::MAX; 2]);
            if slot[0] == usize::MAX {
                slot[0] = id;
            } else if slot[1] == usize::MAX {
                slot[1] = id;
            } else {
                return Err(HullFailure::Inconsistent);
            }
        }
        Ok(id)
    };

    for skip in 0..7 {
        let mut vertices = [0; 6];
        let mut k = 0;
        for (i, &v) in simplex.iter().enumerate() {
            if i != skip {
                vertices[k] = v;
                k += 1;
            }
        }
        add_facet(&mut facets, &mut ridges, vertices)?;
    }
    let in_simplex = |i: usize| simplex.contains(&i);
    let all: Vec<usize> = (0..points.len()).filter(|&i| !in_simplex(i)).collect();
    assign_outside(points, &mut facets, 0..7, &all, tolerance);

    let mut pending: Vec<usize> = (0..7).collect();
    let mut visible: Vec<usize> = Vec::new();
    let mut horizon: Vec<[usize; 5]> = Vec::new();
    let mut marks: Vec<u8> = Vec::new(); // 0 unseen, 1 visible, 2 not visible
    while let Some(start) = pending.pop() {
        if !facets[start].alive || facets[start].outside.is_empty() {
            continue;
        }
        let apex = {
            let facet = &facets[start];
            let mut best = (facet.outside[0], f64::NEG_INFINITY);
            for &i in &facet.outside {
                let d = facet.distance(&points[i]);
                if d > best.1 {
                    best = (i, d);
                }
            }
            best.0
        };
        // Facets seen from the apex, by a walk over neighbours from `start`.
        marks.clear();
        marks.resize(facets.len(), 0);
        visible.clear();
        horizon.clear();
        visible.push(start);
        marks[start] = 1;
        let mut cursor = 0;
        while cursor < visible.len() {
            let f = visible[cursor];
            cursor += 1;
            for skip in 0..6 {
                let ridge = ridge_without(&facets[f].vertices, skip);
                let pair = ridges.get(&ridge).ok_or(HullFailure::Inconsistent)?;
                let neighbour = if pair[0] == f { pair[1] } else { pair[0] };
                if neighbour == usize::MAX {
                    return Err(HullFailure::Inconsistent);
                }
                match marks[neighbour] {
                    1 => {}
                    2 => horizon.push(ridge),
                    _ => {
                        if facets[neighbour].distance(&points[apex]) > tolerance {
                            marks[neighbour] = 1;
                            visible.push(neighbour);
                        } else {
                            marks[neighbour] = 2;
                            horizon.push(ridge);
                        }
                    }
                }
            }
        }
        // Remove the visible facets from the ridge map and gather their
        // conflict points.
        let mut orphans: Vec<usize> = Vec::new();
        for &f in &visible {
            facets[f].alive = false;
            orphans.extend(facets[f].outside.drain(..).filter(|&i| i != apex));
            for skip in 0..6 {
                let ridge = ridge_without(&facets[f].vertices, skip);
                if let Some(pair) = ridges.get_mut(&ridge) {
                    if pair[0] == f {
                        pair[0] = pair[1];
                        pair[1] = usize::MAX;
                    } else if pair[1] == f {
                        pair[1] = usize::MAX;
                    }
                    if pair[0] == usize::MAX {
                        ridges.remove(&ridge);
                    }
                }
            }
        }
        let first_new = facets.len();
        for ridge in &horizon {
            let vertices = [ridge[0], ridge[1], ridge[2], ridge[3], ridge[4], apex];
            add_facet(&mut facets, &mut ridges, vertices)?;
        }
        let new_facets = first_new..facets.len();
        assign_outside(points, &mut facets, new_facets.clone(), &orphans, tolerance);
        pending.extend(new_facets.filter(|&f| !facets[f].outside.is_empty()));
    }

    let hull: Vec<HullFacet> = facets
        .into_iter()
        .filter(|f| f.alive)
        .map(|f| HullFacet {
            vertices: f.vertices,
            normal: f.normal,
            offset: f.offset,
        })
        .collect();
    if ridges.values().any(|pair| pair[1] == usize::MAX) {
        return Err(HullFailure::Inconsistent);
    }
    let check = 1e3 * tolerance;
    for facet in &hull {
        if points
            .iter()
            .any(|p| facet.normal.dot(p) - facet.offset > check)
        {
            return Err(HullFailure::Inconsistent);
        }
    }
    Ok(hull)
}

/// Puts each of `candidates` on the conflict list of the facet among
/// `targets` it is farthest outside of (by more than `tolerance`); points
/// outside none are inside the hull and dropped.
fn assign_outside(
    points: &[Vector6<f64>],
    facets: &mut [Facet],
    targets: std::ops::Range<usize>,
    candidates: &[usize],
    tolerance: f64,
) {
    for &i in candidates {
        let mut best = (usize::MAX, tolerance);
        for f in targets.clone() {
            let d = facets[f].distance(&points[i]);
            if d > best.1 {
                best = (f, d);
            }
        }
        if best.0 != usize::MAX {
            facets[best.0].outside.push(i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn volume(points: &[Vector6<f64>], facets: &[HullFacet]) -> f64 {
        let c = points.iter().sum::<Vector6<f64>>() / points.len() as f64;
        facets
            .iter()
            .map(|f| {
                let m = nalgebra::Matrix6::from_fn(|r, k| points[f.vertices[k]][r] - c[r]);
                m.determinant().abs() / 720.0
            })
            .sum()
    }

    #[test]
    fn the_unit_cube_has_volume_one_and_its_centre_is_half_a_unit_from_every_facet() {
        let mut points = Vec::new();
        for corner in 0..64u32 {
            points.push(Vector6::from_fn(|k, _| f64::from((corner >> k) & 1) - 0.5));
        }
        points.push(Vector6::zeros()); // an interior point
        let facets = convex_hull_6d(&points).unwrap();
        assert!((volume(&points, &facets) - 1.0).abs() < 1e-12);
        for f in &facets {
            assert!((f.offset - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn the_cross_polytope_has_volume_two_to_the_sixth_over_six_factorial() {
        let mut points = Vec::new();
        for k in 0..6 {
            points.push(Vector6::from_fn(|r, _| if r == k { 1.0 } else { 0.0 }));
            points.push(Vector6::from_fn(|r, _| if r == k { -1.0 } else { 0.0 }));
        }
        let facets = convex_hull_6d(&points).unwrap();
        assert_eq!(facets.len(), 64);
        assert!((volume(&points, &facets) - 64.0 / 720.0).abs() < 1e-14);
        for f in &facets {
            assert!((f.offset - 1.0 / 6f64.sqrt()).abs() < 1e-14);
        }
    }

    #[test]
    fn points_in_a_hyperplane_are_lower_dimensional() {
        let points: Vec<Vector6<f64>> = (0..20)
            .map(|i| {
                let t = i as f64;
                Vector6::new(
                    t.sin(),
                    t.cos(),
                    (2.0 * t).sin(),
                    (3.0 * t).cos(),
                    t * 0.1,
                    0.0,
                )
            })
            .collect();
        assert_eq!(convex_hull_6d(&points), Err(HullFailure::LowerDimensional));
    }
}
