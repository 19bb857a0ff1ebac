//! The geometry pairs a [`super::CollisionModel`] checks unless told
//! otherwise.

use crate::model::Model;

/// The default pairs of `model` (the rule below), as geometry
/// index pairs (a, b) with a < b, in lexicographic order. O(G²).
///
/// Default rule (papers/001 checks "between fingers"; touching neighbours in
/// a chain are always in contact at their joint and are skipped). A pair of
/// geometries on bodies B_a and B_b is checked unless
/// - B_a = B_b (two shapes of one rigid body never move relative to each other), or
/// - B_a and B_b are adjacent: one body's joint is the parent of the other's
///   (the palm counts as the parent of every first body of a finger).
///
/// On a hand whose fingers are chains from the palm this keeps exactly:
/// geometries on different fingers; non-adjacent bodies of the same finger
/// (proximal vs distal phalanx); and the palm against every finger body
/// except the first one of each finger.
pub fn default_pairs(model: &Model) -> Vec<(usize, usize)> {
    let geometries = model.geometries();
    let mut pairs = Vec::new();
    for a in 0..geometries.len() {
        for b in a + 1..geometries.len() {
            let (ba, bb) = (geometries[a].parent, geometries[b].parent);
            if ba != bb && !adjacent(model, ba, bb) {
                pairs.push((a, b));
            }
        }
    }
    pairs
}

/// True when the joint of one body is the parent of the other's (`None` is
/// the palm / base).
fn adjacent(model: &Model, a: Option<usize>, b: Option<usize>) -> bool {
    let parent_of = |body: Option<usize>| body.map(|j| model.joints()[j].parent);
    parent_of(b) == Some(a) || parent_of(a) == Some(b)
}
