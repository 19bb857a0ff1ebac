//! The support point of a convex hull by hill climbing over its vertex
//! graph: from a start vertex, move to the neighbour with the largest
//! p · d while one is larger. A linear function on a convex polytope has
//! no local maximum over its vertex graph that is not global, so the
//! climb ends at a support point s(d) = argmax p · d, like parry's scan
//! of all the vertices, in the few steps between nearby directions (the
//! climb starts where the last one ended) instead of n dot products.

use std::cell::Cell;

use parry3d_f64::math::Vector;
use parry3d_f64::shape::{ConvexPolyhedron, SupportMap};

/// The vertex graph of a hull: the neighbours of vertex i are
/// `neighbours[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone)]
pub(crate) struct HullGraph {
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
}

impl HullGraph {
    /// The graph of the edges of `hull`.
    pub(crate) fn new(hull: &ConvexPolyhedron) -> Self {
        let n = hull.points().len();
        let mut degree = vec![0u32; n + 1];
        for edge in hull.edges() {
            for &v in &edge.vertices {
                degree[v as usize + 1] += 1;
            }
        }
        let mut offsets = degree;
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut neighbours = vec![0u32; offsets[n] as usize];
        for edge in hull.edges() {
            let [a, b] = edge.vertices;
            for (from, to) in [(a, b), (b, a)] {
                neighbours[fill[from as usize] as usize] = to;
                fill[from as usize] += 1;
            }
        }
        Self {
            offsets,
            neighbours,
        }
    }
}

/// A hull with its graph as a support map; the climb's start is the last
/// climb's end.
pub(crate) struct ClimbingHull<'a> {
    points: &'a [Vector],
    graph: &'a HullGraph,
    start: Cell<u32>,
}

impl<'a> ClimbingHull<'a> {
    /// `hull` with its graph `graph` (of [`HullGraph::new`] on it).
    pub(crate) fn new(hull: &'a ConvexPolyhedron, graph: &'a HullGraph) -> Self {
        Self {
            points: hull.points(),
            graph,
            start: Cell::new(0),
        }
    }
}

impl SupportMap for ClimbingHull<'_> {
    fn local_support_point(&self, dir: Vector) -> Vector {
        let mut best = self.start.get() as usize;
        let mut best_dot = self.points[best].dot(dir);
        loop {
            let range = self.graph.offsets[best] as usize..self.graph.offsets[best + 1] as usize;
            let mut moved = false;
            for &v in &self.graph.neighbours[range] {
                let dot = self.points[v as usize].dot(dir);
                if dot > best_dot {
                    (best, best_dot, moved) = (v as usize, dot, true);
                }
            }
            if !moved {
                break;
            }
        }
        self.start.set(best as u32);
        self.points[best]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_climb_reaches_the_scans_support_value() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let points: Vec<Vector> = (0..400)
            .map(|_| {
                let v = Vector::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                v.normalize() * Vector::new(0.012, 0.010, 0.016)
            })
            .collect();
        let hull = ConvexPolyhedron::from_convex_hull(&points).expect("a hull");
        let graph = HullGraph::new(&hull);
        let climbing = ClimbingHull::new(&hull, &graph);
        for _ in 0..2000 {
            let dir = Vector::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let scan = hull.local_support_point(dir).dot(dir);
            let climb = climbing.local_support_point(dir).dot(dir);
            assert!(
                (scan - climb).abs() <= 1e-15,
                "{scan} vs {climb} along {dir:?}"
            );
        }
    }
}
