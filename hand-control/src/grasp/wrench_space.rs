//! Primitive contact wrenches and the L1 grasp wrench space: force closure,
//! the Ferrari–Canny ε and the hull volume.

use nalgebra::{DMatrix, Matrix6, Vector3, Vector6};

use crate::error::{check_positive, invalid, ControlError, Result};
use crate::grasp::contact::{Contact, ContactModel};
use crate::grasp::friction_cone::{check_edge_count, FrictionCone};
use crate::grasp::grasp_matrix::check_contacts;
use crate::grasp::hull::{convex_hull_6d, HullFacet, HullFailure};

/// Relative tolerance of the rank test: singular values below
/// `RANK_TOLERANCE · σ_max` of the centred wrench set count as zero.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Relative tolerance of the interior test: the origin is strictly inside the
/// hull when every facet is farther than `INTERIOR_TOLERANCE · max_j ‖w_j‖`.
pub const INTERIOR_TOLERANCE: f64 = 1e-10;

/// The friction model shared by every contact of a wrench-space analysis:
/// start from `Default` and set the fields.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct GraspQualityOptions {
    /// Friction coefficient μ ≥ 0.
    pub mu: f64,
    /// Number m ≥ 3 of friction-cone edges per contact.
    pub edges: usize,
    /// Torque scale λ (1/m) of the wrench [f; λ (p × f)]; `None` takes
    /// [`default_torque_scale`].
    pub torque_scale: Option<f64>,
}

impl Default for GraspQualityOptions {
    /// μ = 0.5, m = 8 edges, λ = 1 / max‖p_i‖.
    fn default() -> Self {
        Self {
            mu: 0.5,
            edges: 8,
            torque_scale: None,
        }
    }
}

/// The default torque scale λ = 1 / max_i ‖p_i‖, which makes torques and
/// forces of the primitive wrenches comparable; λ = 1 when every contact is
/// at the origin.
pub fn default_torque_scale(contacts: &[Contact]) -> f64 {
    let reach = contacts
        .iter()
        .map(|c| c.position.norm())
        .fold(0.0_f64, f64::max);
    if reach > 0.0 && reach.is_finite() {
        1.0 / reach
    } else {
        1.0
    }
}

/// The primitive wrenches of a grasp and the torque scale they were built
/// with.
#[derive(Debug, Clone, PartialEq)]
pub struct PrimitiveWrenches {
    /// Wrenches [f; λ τ], contact by contact, edge by edge.
    pub wrenches: Vec<Vector6<f64>>,
    /// The torque scale λ used (1/m).
    pub torque_scale: f64,
}

/// The primitive wrenches of the linearised friction cones: for contact i
/// and edge j, e_ij = n_i + μ (cos θ_j t1_i + sin θ_j t2_i) with θ_j = 2πj/m
/// (see [`FrictionCone::edges`]) and
///
/// w_ij = [e_ij; λ (p_i × e_ij)]      (point contact, m wrenches),
/// w_ij± = [e_ij; λ (p_i × e_ij ± γ n_i)]  (soft finger, 2m wrenches),
///
/// the vertices of the linearised cone {‖f_t‖ ≤ μ f_n, |m_n| ≤ γ f_n} at unit
/// normal force. Allocates one `Vec` of k·m (or 2k·m) wrenches.
pub fn primitive_wrenches(
    contacts: &[Contact],
    options: &GraspQualityOptions,
) -> Result<PrimitiveWrenches> {
    check_contacts(contacts)?;
    let cone = FrictionCone::new(options.mu)?;
    check_edge_count(options.edges)?;
    let torque_scale = match options.torque_scale {
        Some(scale) => {
            check_positive("torque scale λ", scale)?;
            scale
        }
        None => default_torque_scale(contacts),
    };
    let mut wrenches = Vec::with_capacity(2 * contacts.len() * options.edges);
    for (i, contact) in contacts.iter().enumerate() {
        let normal = contact.checked_normal(&format!("contact {i}"))?;
        let wrench = |force: &Vector3<f64>, moment: Vector3<f64>| {
            let torque = (contact.position.cross(force) + moment) * torque_scale;
            Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z)
        };
        for edge in cone.edges(&normal, options.edges)? {
            match contact.model {
                ContactModel::PointWithFriction => wrenches.push(wrench(&edge, Vector3::zeros())),
                ContactModel::SoftFinger { torsional_friction } => {
                    wrenches.push(wrench(&edge, normal * torsional_friction));
                    wrenches.push(wrench(&edge, normal * -torsional_friction));
                }
            }
        }
    }
    Ok(PrimitiveWrenches {
        wrenches,
        torque_scale,
    })
}

/// Force closure, Ferrari–Canny ε and volume of a grasp's L1 wrench space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspQuality {
    /// Whether the origin is strictly inside the hull (rank 6 and ε > 0):
    /// the contacts can resist any external wrench.
    pub force_closure: bool,
    /// Ferrari–Canny ε: the distance from the origin to the nearest hull
    /// facet, 0 when not force closure.
    pub epsilon: f64,
    /// The 6-D volume of the hull, 0 when the wrenches do not span 6-D.
    pub volume: f64,
    /// Affine rank (0…6) of the wrench set.
    pub rank: usize,
    /// Number of primitive wrenches.
    pub wrench_count: usize,
    /// Torque scale λ used (1/m).
    pub torque_scale: f64,
}

/// The grasp quality of `contacts` in GraspIt's L1 convention: the convex
/// hull W = conv(∪_i {w_ij}) of all primitive wrenches
/// ([`primitive_wrenches`]), ε = min over facets {a·w = b} (‖a‖ = 1, outward)
/// of b, the volume of W, and force closure ⇔ rank 6 and ε > 0.
///
/// Fewer than 7 wrenches or a set of affine rank < 6 give
/// `force_closure = false`, ε = 0, volume = 0.
///
/// Cost: one 6-D quickhull of the N = k·m (2k·m soft) wrenches, O(N·F) plane
/// tests for F hull facets (F grows roughly like N³ in 6-D: about 10⁴ for
/// N = 32, a few milliseconds), plus one 6 × N SVD; it allocates and is meant
/// for grasp planning, not for a control loop.
///
/// ```
/// use hand_control::grasp::{grasp_quality, Contact, GraspQualityOptions};
/// use nalgebra::Vector3;
///
/// // Three fingers 120° apart on the equator of a unit sphere, plus one on top.
/// let mut contacts: Vec<Contact> = (0..3)
///     .map(|i| {
///         let a = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
///         let p = Vector3::new(a.cos(), a.sin(), 0.0);
///         Contact::point(p, -p)
///     })
///     .collect();
/// contacts.push(Contact::point(Vector3::z(), -Vector3::z()));
/// let options = GraspQualityOptions::default(); // μ = 0.5, 8 edges, λ = 1 / max‖p_i‖
/// let quality = grasp_quality(&contacts, &options)?;
/// assert!(quality.force_closure && quality.epsilon > 0.0);
/// assert_eq!(quality.wrench_count, 32);
/// # Ok::<(), hand_control::ControlError>(())
/// ```
pub fn grasp_quality(contacts: &[Contact], options: &GraspQualityOptions) -> Result<GraspQuality> {
    Ok(grasp_quality_under_loads(contacts, options, &[])?.0)
}

/// Whether the grasp is force closure ([`grasp_quality`]`.force_closure`).
pub fn is_force_closure(contacts: &[Contact], options: &GraspQualityOptions) -> Result<bool> {
    Ok(grasp_quality(contacts, options)?.force_closure)
}

/// Force closure, ε, volume and rank of the convex hull of a wrench set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchHull {
    /// Origin strictly inside the hull.
    pub force_closure: bool,
    /// Distance from the origin to the nearest facet (0 unless closure).
    pub epsilon: f64,
    /// 6-D volume (0 unless full rank).
    pub volume: f64,
    /// Affine rank of the set.
    pub rank: usize,
}

impl WrenchHull {
    fn degenerate(rank: usize) -> Self {
        Self {
            force_closure: false,
            epsilon: 0.0,
            volume: 0.0,
            rank,
        }
    }
}

/// The convex hull of `wrenches` in 6-D ([`convex_hull_6d`]): ε = min over
/// facets of b (facet a·w = b, ‖a‖ = 1, outward), set to 0 unless every b
/// exceeds [`INTERIOR_TOLERANCE`] · max‖w‖, and volume = Σ_facets
/// |det[v_1 − c … v_6 − c]| / 6! over the simplicial facets, c the centroid
/// of the wrenches. Wrenches must be finite (the grasp functions check this);
/// a set of fewer than 7 or of affine rank < 6 is degenerate (all zero).
/// Errors only if the hull stays inconsistent on a full-rank set.
pub fn wrench_hull(wrenches: &[Vector6<f64>]) -> Result<WrenchHull> {
    Ok(hull_and_facets(wrenches)?.0)
}

/// [`wrench_hull`] and the hull's facets (none for a degenerate set).
fn hull_and_facets(wrenches: &[Vector6<f64>]) -> Result<(WrenchHull, Vec<HullFacet>)> {
    let rank = affine_rank(wrenches);
    if wrenches.len() < 7 || rank < 6 {
        return Ok((WrenchHull::degenerate(rank), Vec::new()));
    }
    let facets = match convex_hull_6d(wrenches) {
        Ok(facets) => facets,
        Err(HullFailure::LowerDimensional) => {
            return Ok((WrenchHull::degenerate(rank), Vec::new()))
        }
        Err(HullFailure::Inconsistent) => {
            return Err(ControlError::Infeasible(
                "convex hull of the grasp wrenches: the quickhull stayed inconsistent".into(),
            ))
        }
    };
    let scale = wrenches.iter().map(|w| w.norm()).fold(0.0, f64::max);
    let centroid = wrenches.iter().sum::<Vector6<f64>>() / wrenches.len() as f64;
    let mut nearest = f64::INFINITY;
    let mut volume = 0.0;
    for facet in &facets {
        nearest = nearest.min(facet.offset);
        let simplex =
            Matrix6::from_fn(|row, column| wrenches[facet.vertices[column]][row] - centroid[row]);
        volume += simplex.determinant().abs() / 720.0;
    }
    let force_closure = nearest > INTERIOR_TOLERANCE * scale;
    let hull = WrenchHull {
        force_closure,
        epsilon: if force_closure { nearest } else { 0.0 },
        volume,
        rank,
    };
    Ok((hull, facets))
}

/// [`grasp_quality`] and the loads the grasp resists: for each load wrench
/// (force f, torque τ about the contacts' origin) scaled to
/// ŵ = [f; λ τ] / ‖[f; λ τ]‖ as the primitives are, the largest s with
/// −s ŵ ∈ W, s = min over the facets {a·w = b} with a·(−ŵ) > 0 of
/// b / (a·(−ŵ)): contact forces of unit total normal force balance a load
/// of up to s along ŵ (so holding a load of magnitude L takes a normal
/// force of L / s). Each s ≥ ε, and s = 0 unless force closure. One hull
/// for all the loads.
///
/// ```
/// use hand_control::grasp::{grasp_quality_under_loads, Contact, GraspQualityOptions};
/// use nalgebra::{Vector3, Vector6};
///
/// // Two pinches across a unit sphere: a load along +x is held by the
/// // contact at +x pressing along −x with all of the unit normal force
/// // (the others' friction gives at most μ = 0.5 per unit), so s = 1.
/// let contacts = [
///     Contact::point(Vector3::x(), -Vector3::x()),
///     Contact::point(-Vector3::x(), Vector3::x()),
///     Contact::point(Vector3::y(), -Vector3::y()),
///     Contact::point(-Vector3::y(), Vector3::y()),
/// ];
/// let mut options = GraspQualityOptions::default(); // μ = 0.5, 8 edges
/// options.torque_scale = Some(1.0);
/// let along_x = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// let (quality, s) = grasp_quality_under_loads(&contacts, &options, &[along_x])?;
/// assert!(quality.force_closure && s[0] >= quality.epsilon);
/// assert!((s[0] - 1.0).abs() < 1e-9);
/// # Ok::<(), hand_control::ControlError>(())
/// ```
pub fn grasp_quality_under_loads(
    contacts: &[Contact],
    options: &GraspQualityOptions,
    loads: &[Vector6<f64>],
) -> Result<(GraspQuality, Vec<f64>)> {
    let primitives = primitive_wrenches(contacts, options)?;
    let scale = primitives.torque_scale;
    let mut directions = Vec::with_capacity(loads.len());
    for (i, load) in loads.iter().enumerate() {
        let scaled = Vector6::new(
            load[0],
            load[1],
            load[2],
            scale * load[3],
            scale * load[4],
            scale * load[5],
        );
        let direction = scaled
            .try_normalize(0.0)
            .filter(|d| d.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                invalid(
                    format!("load wrench {i}"),
                    format!("{load:?} is zero or not finite"),
                )
            })?;
        directions.push(direction);
    }
    let (hull, facets) = hull_and_facets(&primitives.wrenches)?;
    let resistances = directions
        .iter()
        .map(|direction| {
            if !hull.force_closure {
                return 0.0;
            }
            facets
                .iter()
                .filter_map(|facet| {
                    let along = -facet.normal.dot(direction);
                    (along > 0.0).then(|| facet.offset / along)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let quality = GraspQuality {
        force_closure: hull.force_closure,
        epsilon: hull.epsilon,
        volume: hull.volume,
        rank: hull.rank,
        wrench_count: primitives.wrenches.len(),
        torque_scale: scale,
    };
    Ok((quality, resistances))
}

/// Affine rank of a point set: the number of singular values of the centred
/// 6 × N matrix above [`RANK_TOLERANCE`] · σ_max (0 for a single point or an
/// empty set).
pub fn affine_rank(points: &[Vector6<f64>]) -> usize {
    if points.len() < 2 {
        return 0;
    }
    let centroid = points.iter().sum::<Vector6<f64>>() / points.len() as f64;
    let centred = DMatrix::from_fn(6, points.len(), |row, column| {
        points[column][row] - centroid[row]
    });
    let singular = centred.singular_values();
    let largest = singular.iter().cloned().fold(0.0, f64::max);
    if !largest.is_finite() || largest <= 0.0 {
        return 0;
    }
    singular
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * largest)
        .count()
}
