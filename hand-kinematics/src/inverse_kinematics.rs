//! Inverse kinematics: damped least squares (Levenberg–Marquardt) with joint
//! limits and several weighted targets at once.

mod options;
mod target;

use hand_check::InputError;
use nalgebra::{DVector, Matrix6xX, Vector3};

pub use options::{IkOptions, IkReport};
pub use target::IkTarget;

use crate::cholesky::{cholesky_in_place, cholesky_solve_in_place};
use crate::data::Data;
use crate::error::{check_len, KinematicsError, Result};
use crate::forward_kinematics::forward_kinematics;
use crate::frame_jacobian::frame_jacobian;
use crate::model::Model;

/// A reusable IK solver for one model, with every buffer preallocated so
/// that [`IkSolver::solve`] allocates nothing.
///
/// Memory: two nq × nq buffers, one 6 × nq Jacobian and a few nq vectors.
/// Cost of one iteration: one forward kinematics pass, one Jacobian per
/// target, O(k²) per target for its k chain coordinates, and nq³/6 for
/// the Cholesky factorisation.
///
/// ```
/// use hand_kinematics::{builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget};
/// let model = builtin::seed_finger().unwrap();
/// let mut data = Data::new(&model);
/// let tip = model.fingers()[0].tip_frame;
/// forward_kinematics(&model, &mut data, &[0.1, 0.6, 0.5, 0.4]).unwrap();
/// let target = IkTarget::position(tip, data.frame_poses[tip].translation.vector);
/// let mut solver = IkSolver::new(&model, 1);
/// let mut q = [0.0, 0.5, 0.6, 0.3];
/// let report = solver
///     .solve(&model, &mut data, &[target], &mut q, &IkOptions::default())
///     .unwrap();
/// assert!(report.converged && report.max_position_error < 1e-9);
/// ```
///
/// For targets t with weights w_t, position errors e_p = p*_t − p_t(q) and
/// (full-pose targets) orientation errors e_o = log(R*_t R_t(q)ᵀ) (a world
/// rotation vector), the solver minimises
///
/// C(q) = ½ Σ_t w_t (‖e_p‖² + s² ‖e_o‖²),  q ∈ [lower, upper],
///
/// with the orientation scale s = [`IkOptions::orientation_weight`] (m/rad).
/// Each iteration forms the normal matrix and gradient from the frame
/// Jacobians (6 × nq, world-aligned, couplings included),
///
/// A = Σ_t w_t (J_vᵀ J_v + s² J_ωᵀ J_ω),  g = Σ_t w_t (J_vᵀ e_p + s² J_ωᵀ e_o),
///
/// freezes the coordinates that sit on a limit with g pushing outwards, solves
/// (A + μ I) Δq = g on the free ones (in-place Cholesky), limits ‖Δq‖ to
/// [`IkOptions::max_step`], and projects q + Δq onto the limit box. The step
/// is accepted when the cost falls; μ follows the gain ratio
/// ρ = (C(q) − C(q + Δq)) / (Δqᵀ g − ½ Δqᵀ A Δq) (Madsen–Nielsen).
#[derive(Debug, Clone)]
pub struct IkSolver {
    nq: usize,
    max_targets: usize,
    jacobian: Matrix6xX<f64>,
    columns: Vec<usize>,
    /// A, n × n row by row.
    normal: Vec<f64>,
    /// The Cholesky factor of the damped free block, n × n column by column.
    factor: Vec<f64>,
    gradient: DVector<f64>,
    step: DVector<f64>,
    trial: DVector<f64>,
    best: DVector<f64>,
    free: Vec<bool>,
}

/// Cost and largest errors at one posture.
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    cost: f64,
    max_position_error: f64,
    max_orientation_error: f64,
}

impl IkSolver {
    /// A solver for `model` taking up to `max_targets` targets per solve.
    pub fn new(model: &Model, max_targets: usize) -> Self {
        let nq = model.nq();
        Self {
            nq,
            max_targets,
            jacobian: Matrix6xX::zeros(nq),
            columns: Vec::with_capacity(nq),
            normal: vec![0.0; nq * nq],
            factor: vec![0.0; nq * nq],
            gradient: DVector::zeros(nq),
            step: DVector::zeros(nq),
            trial: DVector::zeros(nq),
            best: DVector::zeros(nq),
            free: vec![true; nq],
        }
    }

    /// The largest number of targets one solve accepts.
    pub fn max_targets(&self) -> usize {
        self.max_targets
    }

    /// Moves `q` (warm start in, result out, length nq) to minimise the
    /// weighted target cost inside the joint limits; see [`IkSolver`] for
    /// the iteration. The start is first clamped into the limits, and the
    /// result never leaves them. Descent steps are only taken when they lower
    /// the cost and restarts are kept only when they end lower, so the result
    /// is the best posture met (never worse than the start) and always finite.
    /// On return `data` holds the forward kinematics of the result.
    ///
    /// Unreachable targets, singular postures and zero weights are not
    /// errors: the report then says `converged: false` (a zero-weight target
    /// neither pulls nor counts). The solve stops when converged, when the
    /// gradient is stationary ([`IkOptions::gradient_tolerance`]), when a
    /// rejected step is below the resolution of q, or after
    /// [`IkOptions::max_iterations`] trial steps. A stop short of the targets
    /// with coordinates resting on their limits restarts from those
    /// coordinates moved k · max_step / 10 into the box at the k-th restart
    /// (at most [`IkOptions::limit_escapes`] times), keeping the better result.
    ///
    /// Errors: `q` of the wrong length or not finite, more targets than
    /// [`IkSolver::max_targets`], a bad frame index, a non-finite target, a
    /// non-unit quaternion, a negative or non-finite weight, invalid options,
    /// or a `model`/`data` of another size than the solver's.
    pub fn solve(
        &mut self,
        model: &Model,
        data: &mut Data,
        targets: &[IkTarget],
        q: &mut [f64],
        options: &IkOptions,
    ) -> Result<IkReport> {
        self.validate(model, data, targets, q, options)?;
        let s2 = options.orientation_weight * options.orientation_weight;
        for (qi, c) in q.iter_mut().zip(model.coordinates()) {
            *qi = c.limits.clamp(*qi);
        }
        forward_kinematics(model, data, q)?;
        let start = evaluate(data, targets, s2);
        let mut iterations = 0;
        let (mut best, mut converged) =
            self.descend(model, data, targets, q, options, start, &mut iterations)?;
        let mut escapes = 0;
        while !converged && escapes < options.limit_escapes && iterations < options.max_iterations {
            escapes += 1;
            self.best.copy_from_slice(q);
            if !self.leave_limits(model, q, escapes as f64 * 0.1 * options.max_step) {
                break;
            }
            forward_kinematics(model, data, q)?;
            let nudged = evaluate(data, targets, s2);
            let (found, reached) =
                self.descend(model, data, targets, q, options, nudged, &mut iterations)?;
            if found.cost < best.cost {
                best = found;
                converged = reached;
            } else {
                q.copy_from_slice(self.best.as_slice());
                forward_kinematics(model, data, q)?;
            }
        }
        Ok(IkReport {
            converged,
            iterations,
            cost: best.cost,
            initial_cost: start.cost,
            max_position_error: best.max_position_error,
            max_orientation_error: best.max_orientation_error,
        })
    }

    /// Projected Levenberg–Marquardt from `q` (whose evaluation is
    /// `current`), counting trial steps in `iterations`. Returns the
    /// evaluation at the final `q` and whether it converged; `data` then
    /// holds the forward kinematics of `q`.
    #[allow(clippy::too_many_arguments)]
    fn descend(
        &mut self,
        model: &Model,
        data: &mut Data,
        targets: &[IkTarget],
        q: &mut [f64],
        options: &IkOptions,
        mut current: Evaluation,
        iterations: &mut usize,
    ) -> Result<(Evaluation, bool)> {
        let s2 = options.orientation_weight * options.orientation_weight;
        let mut mu = f64::NAN;
        let mut nu = 2.0;
        let mut data_current = true;
        let converged = 'outer: loop {
            if is_converged(&current, options) {
                break true;
            }
            let trace = self.build_normal_equations(model, data, targets, s2)?;
            let g_norm = self.freeze_active_limits(model, q);
            if g_norm == 0.0
                || g_norm <= options.gradient_tolerance * (trace * 2.0 * current.cost).sqrt()
                || *iterations >= options.max_iterations
            {
                break false;
            }
            if mu.is_nan() {
                let max_diag = (0..self.nq)
                    .map(|i| self.normal[i * self.nq + i])
                    .fold(0.0, f64::max);
                mu = options.initial_damping * if max_diag > 0.0 { max_diag } else { 1.0 };
            }
            loop {
                *iterations += 1;
                if !self.damped_step(mu) {
                    mu *= nu;
                    nu *= 2.0;
                    if !mu.is_finite() || *iterations >= options.max_iterations {
                        break 'outer false;
                    }
                    continue;
                }
                let (predicted, step_norm) = self.project_step(model, q, options.max_step);
                forward_kinematics(model, data, self.trial.as_slice())?;
                let trial = evaluate(data, targets, s2);
                if trial.cost < current.cost {
                    let rho = if predicted > 0.0 {
                        (current.cost - trial.cost) / predicted
                    } else {
                        1.0
                    };
                    mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                    nu = 2.0;
                    q.copy_from_slice(self.trial.as_slice());
                    current = trial;
                    data_current = true;
                    continue 'outer;
                }
                data_current = false;
                mu *= nu;
                nu *= 2.0;
                let q_norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
                if step_norm <= f64::EPSILON * (1.0 + q_norm)
                    || !mu.is_finite()
                    || *iterations >= options.max_iterations
                {
                    break 'outer false;
                }
            }
        };
        if !data_current {
            forward_kinematics(model, data, q)?;
        }
        Ok((current, converged))
    }

    /// Moves every coordinate that rests on a limit and moves a weighted
    /// target (Aᵢᵢ > 0 at the posture of the last descent) into the box by
    /// min(distance, half its range): the escape from the saddle points
    /// a straight finger on its limits creates (aligned joints give parallel
    /// Jacobian columns, and a residual along the finger is orthogonal to
    /// them, so g = 0 although bending one joint and unbending the other
    /// would reach the target). Returns whether any coordinate moved.
    fn leave_limits(&self, model: &Model, q: &mut [f64], distance: f64) -> bool {
        let mut moved = false;
        for (i, c) in model.coordinates().iter().enumerate() {
            if self.normal[i * self.nq + i] <= 0.0 {
                continue;
            }
            let half_range = 0.5 * (c.limits.upper - c.limits.lower);
            let nudge = distance.min(half_range);
            if nudge <= 0.0 {
                continue;
            }
            // "On" a limit up to a hair: steps end a rounding error off it.
            let hair = 1e-6 * (1.0 + half_range);
            if q[i] <= c.limits.lower + hair {
                q[i] = c.limits.lower + nudge;
                moved = true;
            } else if q[i] >= c.limits.upper - hair {
                q[i] = c.limits.upper - nudge;
                moved = true;
            }
        }
        moved
    }

    fn validate(
        &self,
        model: &Model,
        data: &Data,
        targets: &[IkTarget],
        q: &[f64],
        options: &IkOptions,
    ) -> Result<()> {
        check_len("model coordinates for this IK solver", self.nq, model.nq())?;
        check_len("data bodies", model.nj(), data.body_poses.len())?;
        check_len("data frames", model.frames().len(), data.frame_poses.len())?;
        model.check_configuration("q", q)?;
        if targets.len() > self.max_targets {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: "IK targets".into(),
                reason: format!(
                    "{} targets given, the solver was built for at most {}",
                    targets.len(),
                    self.max_targets
                ),
            }));
        }
        for (i, t) in targets.iter().enumerate() {
            t.validate(model, i)?;
        }
        options.validate()
    }

    /// Fills A and g at the posture held in `data`; returns tr(A).
    fn build_normal_equations(
        &mut self,
        model: &Model,
        data: &Data,
        targets: &[IkTarget],
        s2: f64,
    ) -> Result<f64> {
        self.normal.as_mut_slice().fill(0.0);
        self.gradient.as_mut_slice().fill(0.0);
        for t in targets.iter().filter(|t| t.weight > 0.0) {
            frame_jacobian(model, data, t.frame, &mut self.jacobian)?;
            let (e_p, e_o) = errors(data, t);
            let w = t.weight;
            let w_o = if t.orientation.is_some() { w * s2 } else { 0.0 };
            self.columns.clear();
            for c in 0..self.nq {
                if self.jacobian.column(c).iter().any(|&v| v != 0.0) {
                    self.columns.push(c);
                }
            }
            for (a, &i) in self.columns.iter().enumerate() {
                let ji = self.jacobian.column(i);
                let lin_i = ji.fixed_rows::<3>(0);
                let ang_i = ji.fixed_rows::<3>(3);
                self.gradient[i] += w * lin_i.dot(&e_p) + w_o * ang_i.dot(&e_o);
                for &k in &self.columns[a..] {
                    let jk = self.jacobian.column(k);
                    let v = w * lin_i.dot(&jk.fixed_rows::<3>(0))
                        + w_o * ang_i.dot(&jk.fixed_rows::<3>(3));
                    self.normal[i * self.nq + k] += v;
                    if k != i {
                        self.normal[k * self.nq + i] += v;
                    }
                }
            }
        }
        Ok((0..self.nq).map(|i| self.normal[i * self.nq + i]).sum())
    }

    /// Marks as frozen every coordinate on a limit whose descent direction g
    /// points out of the box; returns ‖g‖ over the free coordinates.
    fn freeze_active_limits(&mut self, model: &Model, q: &[f64]) -> f64 {
        let mut norm2 = 0.0;
        for (i, c) in model.coordinates().iter().enumerate() {
            let g = self.gradient[i];
            let frozen =
                (q[i] <= c.limits.lower && g <= 0.0) || (q[i] >= c.limits.upper && g >= 0.0);
            self.free[i] = !frozen;
            if !frozen {
                norm2 += g * g;
            }
        }
        norm2.sqrt()
    }

    /// Solves (A + μ I) Δq = g over the free coordinates into `step`
    /// (frozen ones get Δq = 0). `false` when the factorisation fails.
    fn damped_step(&mut self, mu: f64) -> bool {
        let n = self.nq;
        for i in 0..n {
            // Column i of the lower triangle (rows i..n); A is symmetric, so
            // it is row i of the normal matrix from its diagonal on.
            let column = &mut self.factor[i * n + i..(i + 1) * n];
            if self.free[i] {
                column.copy_from_slice(&self.normal[i * n + i..(i + 1) * n]);
                for (entry, free) in column.iter_mut().zip(&self.free[i..]) {
                    if !free {
                        *entry = 0.0;
                    }
                }
                column[0] += mu;
                self.step[i] = self.gradient[i];
            } else {
                column.fill(0.0);
                column[0] = 1.0;
                self.step[i] = 0.0;
            }
        }
        if cholesky_in_place(&mut self.factor, n, 0.0).is_err() {
            return false;
        }
        cholesky_solve_in_place(&self.factor, n, self.step.as_mut_slice());
        self.step.iter().all(|v| v.is_finite())
    }

    /// Scales `step` to at most `max_step`, writes the projected trial
    /// posture clamp(q + Δq) into `trial`, and returns the model's predicted
    /// cost decrease δᵀg − ½ δᵀAδ for the actual step δ = trial − q, and ‖δ‖.
    fn project_step(&mut self, model: &Model, q: &[f64], max_step: f64) -> (f64, f64) {
        let norm = self.step.norm();
        if norm > max_step {
            self.step *= max_step / norm;
        }
        for (i, c) in model.coordinates().iter().enumerate() {
            self.trial[i] = c.limits.clamp(q[i] + self.step[i]);
            self.step[i] = self.trial[i] - q[i];
        }
        let mut linear = 0.0;
        let mut quadratic = 0.0;
        for i in 0..self.nq {
            let d = self.step[i];
            if d == 0.0 {
                continue;
            }
            linear += d * self.gradient[i];
            let row = &self.normal[i * self.nq..(i + 1) * self.nq];
            let a_step: f64 = row.iter().zip(self.step.iter()).map(|(a, s)| a * s).sum();
            quadratic += d * a_step;
        }
        (linear - 0.5 * quadratic, self.step.norm())
    }
}

/// Position error p* − p and orientation error log(R* Rᵀ) (zero for a
/// position-only target) of target `t` at the posture held in `data`.
fn errors(data: &Data, t: &IkTarget) -> (Vector3<f64>, Vector3<f64>) {
    let pose = &data.frame_poses[t.frame];
    let e_p = t.position - pose.translation.vector;
    let e_o = match &t.orientation {
        Some(r) => (r * pose.rotation.inverse()).scaled_axis(),
        None => Vector3::zeros(),
    };
    (e_p, e_o)
}

/// The weighted cost and the largest errors of the weighted targets.
fn evaluate(data: &Data, targets: &[IkTarget], s2: f64) -> Evaluation {
    let mut e = Evaluation {
        cost: 0.0,
        max_position_error: 0.0,
        max_orientation_error: 0.0,
    };
    for t in targets.iter().filter(|t| t.weight > 0.0) {
        let (e_p, e_o) = errors(data, t);
        let p = e_p.norm();
        let o = e_o.norm();
        e.cost += 0.5 * t.weight * (p * p + s2 * o * o);
        e.max_position_error = e.max_position_error.max(p);
        e.max_orientation_error = e.max_orientation_error.max(o);
    }
    e
}

fn is_converged(e: &Evaluation, options: &IkOptions) -> bool {
    e.max_position_error <= options.position_tolerance
        && e.max_orientation_error <= options.orientation_tolerance
}
