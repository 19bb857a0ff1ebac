//! Checking a piecewise-linear joint trajectory without stepping over a
//! collision: conservative advancement with the motion bound of
//! [`super::motion_bound`].
//!
//! On segment i, q(s) = q_i + s (q_{i+1} − q_i), s ∈ [0, 1], every point of
//! geometry g moves at most m_g · |Δs| (m_g from the motion bound), so the
//! distance of a pair (a, b) evaluated at s as d cannot fall below
//! d − (m_a + m_b) Δs (objects do not move: m = 0). The check evaluates d at
//! s, and leaves the pair alone until
//!
//! s + (d − ε + δ) / (m_a + m_b),
//!
//! so between evaluations every pair stays at distance ≥ ε − δ (δ =
//! [`CollisionOptions::trajectory_resolution`]). The next posture evaluated is
//! the earliest such time over all pairs; only the pairs due there are
//! recomputed. Each step is at least δ / (m_a + m_b) long, so the check ends.
//! A thin obstacle cannot be jumped: passing through it would need a posture
//! at distance < 0 < ε − δ inside a certified interval.
//!
//! The first evaluated posture where some pair has d < ε is reported as the
//! contact; before it, every pair was certified at ≥ ε − δ.

use hand_check::InputError;
use nalgebra::DVector;

use super::collision_model::CollisionModel;
use super::report::{ColliderId, CollisionOptions, CollisionReport, PairDistance};
use crate::data::Data;
use crate::error::{check_finite, check_len, KinematicsError, Result};
use crate::forward_kinematics::forward_kinematics;
use crate::model::Model;

/// The first contact found along a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryContact {
    /// The pair, its distance (< ε) and world witness points at the contact posture.
    pub pair: PairDistance,
    /// Name of the first collider (a geometry).
    pub first_name: String,
    /// Name of the second collider (a geometry or an object).
    pub second_name: String,
    /// Time of the contact posture, t_i + s (t_{i+1} − t_i).
    pub time: f64,
    /// Segment index i (from waypoint i to i + 1).
    pub segment: usize,
    /// Segment parameter s ∈ [0, 1].
    pub parameter: f64,
    /// The posture q(s) (length nq).
    pub posture: DVector<f64>,
}

/// Result of [`CollisionModel::check_trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryReport {
    /// The first contact, or `None` when the whole path is clear.
    pub contact: Option<TrajectoryContact>,
    /// Smallest signed distance evaluated at any posture (before the contact).
    pub min_distance: f64,
    /// Certified lower bound on every pair's distance over the checked part
    /// of the path (up to the contact, or all of it): ≥ ε − δ.
    pub certified_distance: f64,
    /// Number of postures at which forward kinematics was evaluated.
    pub postures: usize,
    /// Number of pair distance evaluations.
    pub pair_queries: usize,
}

impl TrajectoryReport {
    /// True when no contact was found.
    pub fn is_clear(&self) -> bool {
        self.contact.is_none()
    }
}

/// Scratch buffers of one trajectory check.
struct Scratch {
    q: Vec<f64>,
    theta_a: Vec<f64>,
    theta_b: Vec<f64>,
    rates: Vec<f64>,
    due: Vec<f64>,
}

impl CollisionModel {
    /// Bound on how far any point of geometry `geometry` moves along the
    /// straight joint-space path from `q0` to `q1`: Σ_j |Δθ_j| r_j over the
    /// joints j of its chain, r_j = 1 for a prismatic joint and, for a
    /// revolute one, r_j = Σ_{k after j} (‖t_k‖ + [k prismatic] max|θ_k|) + ‖c‖ + ρ
    /// (t_k joint placement offsets, (c, ρ) the geometry's bounding sphere in its
    /// body frame), a bound on the distance from joint j's axis to the geometry.
    /// O(chain length²).
    pub fn motion_bound(
        &self,
        model: &Model,
        geometry: usize,
        q0: &[f64],
        q1: &[f64],
    ) -> Result<f64> {
        model.check_configuration("q0", q0)?;
        model.check_configuration("q1", q1)?;
        if geometry >= self.geometries.len() {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("geometry index {geometry}"),
                reason: format!("the model has {} geometries", self.geometries.len()),
            }));
        }
        let mut theta_a = vec![0.0; model.nj()];
        let mut theta_b = vec![0.0; model.nj()];
        model.joint_positions_into(q0, &mut theta_a)?;
        model.joint_positions_into(q1, &mut theta_b)?;
        Ok(self.motion.rate(geometry, &theta_a, &theta_b))
    }

    /// Checks the piecewise-linear path through `waypoints` (each of length
    /// nq) at `times` (strictly increasing, one per waypoint) against every
    /// checked pair and object, by conservative advancement (module
    /// documentation). Leaves `data` at the last evaluated posture.
    ///
    /// Cost: one forward kinematics per evaluated posture and one GJK per due
    /// pair; the number of postures grows with the motion bound over the
    /// distance to the nearest obstacles (≥ 1 step per δ / m near contact).
    /// Allocates its O(P + nj) scratch buffers once per call.
    ///
    /// ```
    /// use hand_kinematics::{CollisionModel, CollisionOptions};
    /// use hand_kinematics::{builtin, Data, Pose, Shape};
    /// use nalgebra::{DVector, Vector3};
    /// let model = builtin::seed_finger().unwrap();
    /// let mut collision = CollisionModel::new(&model).unwrap();
    /// // A 1 mm plate standing across the path of the flexing finger.
    /// let plate = Shape::Cuboid { half_extents: Vector3::new(0.0005, 0.02, 0.02) };
    /// collision.add_object("plate", plate, Pose::translation(0.02, 0.0, 0.045)).unwrap();
    /// let q0 = DVector::zeros(4);
    /// let q1 = DVector::from_vec(vec![0.0, 1.5, 0.0, 0.0]);
    /// let mut data = Data::new(&model);
    /// let report = collision
    ///     .check_trajectory(&model, &mut data, &[q0, q1], &[0.0, 0.05], &CollisionOptions::default())
    ///     .unwrap();
    /// let contact = report.contact.expect("the plate is in the way");
    /// assert_eq!(contact.second_name, "plate");
    /// ```
    pub fn check_trajectory(
        &mut self,
        model: &Model,
        data: &mut Data,
        waypoints: &[DVector<f64>],
        times: &[f64],
        options: &CollisionOptions,
    ) -> Result<TrajectoryReport> {
        options.validate()?;
        self.check_model(model, data)?;
        check_path(model, waypoints, times)?;
        let mut report = std::mem::take(&mut self.report);
        self.prepare_report(&mut report);
        let result = self.advance(model, data, waypoints, times, options, &mut report);
        self.report = report;
        result
    }

    fn advance(
        &self,
        model: &Model,
        data: &mut Data,
        waypoints: &[DVector<f64>],
        times: &[f64],
        options: &CollisionOptions,
        report: &mut CollisionReport,
    ) -> Result<TrajectoryReport> {
        let entries = report.entries.len();
        let mut scratch = Scratch {
            q: vec![0.0; model.nq()],
            theta_a: vec![0.0; model.nj()],
            theta_b: vec![0.0; model.nj()],
            rates: vec![0.0; self.geometries.len()],
            due: vec![0.0; entries],
        };
        let mut out = TrajectoryReport {
            contact: None,
            min_distance: f64::INFINITY,
            certified_distance: f64::INFINITY,
            postures: 0,
            pair_queries: 0,
        };
        let (eps, delta) = (options.tolerance, options.trajectory_resolution);
        let segments = waypoints.len() - 1;
        for i in 0..segments.max(1) {
            let (qa, qb) = if segments == 0 {
                (&waypoints[0], &waypoints[0])
            } else {
                (&waypoints[i], &waypoints[i + 1])
            };
            model.joint_positions_into(qa.as_slice(), &mut scratch.theta_a)?;
            model.joint_positions_into(qb.as_slice(), &mut scratch.theta_b)?;
            for (g, rate) in scratch.rates.iter_mut().enumerate() {
                *rate = self.motion.rate(g, &scratch.theta_a, &scratch.theta_b);
            }
            scratch.due.iter_mut().for_each(|d| *d = 0.0);
            let last = i + 1 >= segments;
            let mut s = 0.0;
            loop {
                for (q, (a, b)) in scratch.q.iter_mut().zip(qa.iter().zip(qb.iter())) {
                    *q = a + s * (b - a);
                }
                forward_kinematics(model, data, &scratch.q)?;
                self.update_poses(data, &mut report.workspace)?;
                out.postures += 1;
                // At the final waypoint every pair is evaluated, not only the due ones.
                let end = last && (s >= 1.0 || segments == 0);
                let mut next = f64::INFINITY;
                for k in 0..entries {
                    if scratch.due[k] > s && !end {
                        next = next.min(scratch.due[k]);
                        continue;
                    }
                    let raw = self.evaluate_entry(k, &mut report.workspace);
                    out.pair_queries += 1;
                    let (a, second) = self.entry_colliders(k);
                    if raw.distance < eps {
                        let pair = PairDistance {
                            first: ColliderId::Geometry(a),
                            second,
                            separation: raw.to_separation(),
                            colliding: true,
                        };
                        let time = if segments == 0 {
                            times[0]
                        } else {
                            times[i] + s * (times[i + 1] - times[i])
                        };
                        out.contact = Some(TrajectoryContact {
                            first_name: self.label(pair.first)?.name.to_string(),
                            second_name: self.label(second)?.name.to_string(),
                            pair,
                            time,
                            segment: i,
                            parameter: s,
                            posture: DVector::from_column_slice(&scratch.q),
                        });
                        return Ok(out);
                    }
                    out.min_distance = out.min_distance.min(raw.distance);
                    let rate = scratch.rates[a]
                        + match second {
                            ColliderId::Geometry(b) => scratch.rates[b],
                            ColliderId::Object(_) => 0.0,
                        };
                    let span = if rate > 0.0 {
                        (raw.distance - eps + delta) / rate
                    } else {
                        f64::INFINITY
                    };
                    scratch.due[k] = s + span;
                    let reach = (s + span).min(1.0) - s;
                    out.certified_distance =
                        out.certified_distance.min(raw.distance - rate * reach);
                    next = next.min(scratch.due[k]);
                }
                if end {
                    break;
                }
                if next >= 1.0 {
                    if !last {
                        break;
                    }
                    next = 1.0;
                }
                if next <= s {
                    return Err(KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("trajectory segment {i}"),
                        reason: "the motion bound is too large for the step to advance in f64"
                            .into(),
                    }));
                }
                s = next;
            }
        }
        Ok(out)
    }
}

fn check_path(model: &Model, waypoints: &[DVector<f64>], times: &[f64]) -> Result<()> {
    if waypoints.is_empty() {
        return Err(KinematicsError::Input(InputError::InvalidParameter {
            what: "trajectory waypoints".into(),
            reason: "need at least one waypoint".into(),
        }));
    }
    check_len("trajectory times", waypoints.len(), times.len())?;
    check_finite("trajectory times", times)?;
    for (k, w) in waypoints.iter().enumerate() {
        model.check_configuration(&format!("trajectory waypoint {k}"), w.as_slice())?;
    }
    for (k, t) in times.windows(2).enumerate() {
        if t[1] <= t[0] {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("trajectory time {}", k + 1),
                reason: format!("times must increase strictly ({} after {})", t[1], t[0]),
            }));
        }
    }
    Ok(())
}
