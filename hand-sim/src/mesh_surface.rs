//! A closed, consistently oriented surface from a triangle mesh as it
//! comes: vertices at the same position merged, degenerate and repeated
//! faces left out, the faces of each connected piece oriented alike by
//! propagation across the edges two faces share, and each piece turned
//! outwards (positive volume), or inwards where it lies inside an odd
//! number of other pieces (a cavity).
//!
//! The divergence theorem (V = Σ_t a_t · (b_t × c_t) / 6) needs a closed
//! oriented surface: every edge run as often one way as the other. A mesh
//! with an edge of one face (a hole) or of an odd number of faces, a
//! one-sided piece, or edges of four or more faces whose directions do not
//! balance after the orientation, has no such surface: [`Closure::Open`].

use std::collections::{HashMap, HashSet, VecDeque};

use hand_kinematics::mesh::TriangleMesh;
use nalgebra::{Point3, Vector3};

/// What [`close_surface`] made of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Closure {
    /// A closed, consistently oriented surface of positive volume.
    Closed,
    /// No closed surface: why (e.g. "12 boundary edges").
    Open(String),
}

/// The cleaned, oriented mesh, whether it is closed, and what was repaired.
#[derive(Debug, Clone)]
pub(crate) struct Surface {
    /// Merged vertices and the kept faces, oriented where it is closed.
    pub mesh: TriangleMesh,
    /// Closed, or why not.
    pub closure: Closure,
    /// What was wrong with the file's faces and was fixed (empty: nothing).
    pub repairs: Vec<String>,
}

/// The surface of `mesh` (see the [module documentation](self)); the
/// volume is taken about `centre` for precision.
pub(crate) fn close_surface(mesh: &TriangleMesh, centre: &Vector3<f64>) -> Surface {
    let (vertices, remap) = merge_vertices(&mesh.vertices);
    let mut repairs = Vec::new();
    let mut seen = HashSet::with_capacity(mesh.triangles.len());
    let (mut degenerate, mut repeated) = (0usize, 0usize);
    let mut triangles = Vec::with_capacity(mesh.triangles.len());
    for t in &mesh.triangles {
        let t = t.map(|i| remap[i as usize]);
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            degenerate += 1;
            continue;
        }
        let mut key = t;
        key.sort_unstable();
        if !seen.insert(key) {
            repeated += 1;
            continue;
        }
        triangles.push(t);
    }
    if degenerate > 0 {
        repairs.push(format!(
            "{} (a corner repeated) left out",
            count(degenerate, "degenerate face")
        ));
    }
    if repeated > 0 {
        repairs.push(format!("{} left out", count(repeated, "repeated face")));
    }
    let mut surface = Surface {
        mesh: TriangleMesh {
            vertices,
            triangles,
        },
        closure: Closure::Closed,
        repairs,
    };
    surface.closure = orient(&mut surface, centre);
    surface
}

/// One face's use of an edge: the edge's lower and higher vertex, the
/// face, and whether the face runs it from lower to higher.
type EdgeUse = (u32, u32, u32, bool);

/// Orients `surface.mesh`'s faces (see the module documentation), adding
/// the repairs made; the closure found.
fn orient(surface: &mut Surface, centre: &Vector3<f64>) -> Closure {
    let triangles = &mut surface.mesh.triangles;
    let n = triangles.len();
    let mut uses: Vec<EdgeUse> = Vec::with_capacity(3 * n);
    for (f, t) in triangles.iter().enumerate() {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            uses.push((a.min(b), a.max(b), f as u32, a < b));
        }
    }
    uses.sort_unstable();
    let edges: Vec<&[EdgeUse]> = uses.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)).collect();
    let boundary = edges.iter().filter(|e| e.len() == 1).count();
    let odd = edges
        .iter()
        .filter(|e| e.len() % 2 == 1 && e.len() > 1)
        .count();
    let shared = edges.iter().filter(|e| e.len() > 2).count();
    if boundary > 0 || odd > 0 {
        let mut why = Vec::new();
        if boundary > 0 {
            why.push(format!(
                "{} (of one face)",
                count(boundary, "boundary edge")
            ));
        }
        if odd > 0 {
            why.push(format!(
                "{} shared by an odd number (≥ 3) of faces",
                count(odd, "edge")
            ));
        }
        return Closure::Open(why.join(", "));
    }
    // Neighbours across the edges of exactly two faces: (face, whether the
    // two run the edge the same way, i.e. one of them must turn).
    let mut neighbours: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
    for e in edges.iter().filter(|e| e.len() == 2) {
        let (f, g, same) = (e[0].2, e[1].2, e[0].3 == e[1].3);
        neighbours[f as usize].push((g, same));
        neighbours[g as usize].push((f, same));
    }
    let mut flip = vec![false; n];
    let mut piece = vec![u32::MAX; n];
    let mut pieces: Vec<Vec<u32>> = Vec::new();
    for seed in 0..n {
        if piece[seed] != u32::MAX {
            continue;
        }
        let id = pieces.len() as u32;
        let mut members = vec![seed as u32];
        piece[seed] = id;
        let mut queue = VecDeque::from([seed as u32]);
        while let Some(f) = queue.pop_front() {
            for &(g, same) in &neighbours[f as usize] {
                let want = flip[f as usize] ^ same;
                if piece[g as usize] == u32::MAX {
                    piece[g as usize] = id;
                    flip[g as usize] = want;
                    members.push(g);
                    queue.push_back(g);
                } else if flip[g as usize] != want {
                    return Closure::Open("a one-sided (non-orientable) piece".into());
                }
            }
        }
        pieces.push(members);
    }
    for (t, &turn) in triangles.iter_mut().zip(&flip) {
        if turn {
            t.swap(1, 2);
        }
    }
    let vertices = &surface.mesh.vertices;
    let corner = |t: &[u32; 3], k: usize| vertices[t[k] as usize].coords - centre;
    let signed_volume = |faces: &[u32]| -> f64 {
        faces
            .iter()
            .map(|&f| {
                let t = &triangles[f as usize];
                corner(t, 0).dot(&corner(t, 1).cross(&corner(t, 2))) / 6.0
            })
            .sum()
    };
    let volumes: Vec<f64> = pieces.iter().map(|p| signed_volume(p)).collect();
    // Each piece's bounding box: only a piece whose box holds the probe
    // can hold it.
    let boxes: Vec<(Vector3<f64>, Vector3<f64>)> = pieces
        .iter()
        .map(|p| {
            p.iter().flat_map(|&f| triangles[f as usize]).fold(
                (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                ),
                |(lo, hi), i| {
                    let v = &vertices[i as usize].coords;
                    (lo.inf(v), hi.sup(v))
                },
            )
        })
        .collect();
    let mut turned = vec![false; pieces.len()];
    for (c, members) in pieces.iter().enumerate() {
        let t = &triangles[members[0] as usize];
        let probe = Point3::from((corner(t, 0) + corner(t, 1) + corner(t, 2)) / 3.0 + centre);
        let inside_box = |d: usize| {
            let (lo, hi) = &boxes[d];
            (0..3).all(|k| lo[k] <= probe[k] && probe[k] <= hi[k])
        };
        let around = (0..pieces.len())
            .filter(|&d| {
                d != c
                    && inside_box(d)
                    && winding_number(&probe, &pieces[d], triangles, vertices).abs() > 0.5
            })
            .count();
        let cavity = around % 2 == 1;
        turned[c] = (volumes[c] < 0.0) != cavity && volumes[c] != 0.0;
    }
    for (members, _) in pieces.iter().zip(&turned).filter(|(_, t)| **t) {
        for &f in members {
            triangles[f as usize].swap(1, 2);
            flip[f as usize] = !flip[f as usize];
        }
    }
    let reversed = flip.iter().filter(|&&f| f).count();
    if shared > 0 {
        // Edges of four or more faces: closed only if their directions balance.
        let unbalanced = edges
            .iter()
            .filter(|e| e.len() > 2)
            .filter(|e| {
                let forward = e.iter().filter(|u| u.3 != flip[u.2 as usize]).count();
                2 * forward != e.len()
            })
            .count();
        if unbalanced > 0 {
            return Closure::Open(format!(
                "{unbalanced} of its {} shared by four or more faces cannot be oriented",
                count(shared, "edge")
            ));
        }
        surface.repairs.push(format!(
            "{} shared by four or more faces (non-manifold), the surface still closed",
            count(shared, "edge")
        ));
    }
    if reversed == n {
        surface
            .repairs
            .push("inside out (faces clockwise seen from outside): all faces reversed".into());
    } else if reversed > 0 {
        surface.repairs.push(format!(
            "{reversed} of {n} faces wound against their neighbours: reversed"
        ));
    }
    let volume: f64 = volumes
        .iter()
        .zip(&turned)
        .map(|(v, &t)| if t { -v } else { *v })
        .sum();
    if !(volume.is_finite() && volume > 0.0) {
        return Closure::Open(format!(
            "its closed surface encloses the volume {volume:e} m³"
        ));
    }
    Closure::Closed
}

/// The vertices with those at the same position merged (first-use order)
/// and each original vertex's new index.
fn merge_vertices(vertices: &[Point3<f64>]) -> (Vec<Point3<f64>>, Vec<u32>) {
    let mut index: HashMap<[u64; 3], u32> = HashMap::with_capacity(vertices.len());
    let mut merged = Vec::with_capacity(vertices.len());
    let remap = vertices
        .iter()
        .map(|p| {
            // + 0.0 makes −0.0 and 0.0 one key.
            let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
            *index.entry(key).or_insert_with(|| {
                merged.push(*p);
                (merged.len() - 1) as u32
            })
        })
        .collect();
    (merged, remap)
}

/// The winding number of the faces `faces` about `p`: Σ Ω_t / 4π over the
/// solid angles of the triangles seen from p (van Oosterom–Strackee,
/// tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|));
/// ±1 inside a closed piece, 0 outside.
fn winding_number(
    p: &Point3<f64>,
    faces: &[u32],
    triangles: &[[u32; 3]],
    vertices: &[Point3<f64>],
) -> f64 {
    let total: f64 = faces
        .iter()
        .map(|&f| {
            let [a, b, c] = triangles[f as usize].map(|i| vertices[i as usize] - p);
            let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
            let numerator = a.dot(&b.cross(&c));
            let denominator = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
            2.0 * numerator.atan2(denominator)
        })
        .sum();
    total / (4.0 * std::f64::consts::PI)
}

/// "1 edge", "2 edges".
fn count(n: usize, thing: &str) -> String {
    format!("{n} {thing}{}", if n == 1 { "" } else { "s" })
}
