//! The adaptive RBF-network controller of paper 002 in fingertip (task)
//! coordinates, after Ge, Lee & Harris (1998), with RPCL centres and an
//! optional least-squares initial fit.
//!
//! # The law
//!
//! For every controlled finger, with task x (see [`Task`](task::Task):
//! the fingertip position for fingers of ≥ 3 coordinates, the coordinates
//! themselves for one- and two-coordinate fingers), e = x_d − x,
//!
//! ẋ_r = ẋ_d + Λ e,  ẍ_r = ẍ_d + Λ ė,  r = ẋ_r − ẋ = ė + Λ e,
//!
//! F_x = D̂_x(q) ẍ_r + Ĉ_x(z) ẋ_r + Ĝ_x(q) + K r + k_s s(r) + F_d,
//! τ_f = Jᵀ F_x (+ the null-space posture term of a redundant finger),
//!
//! with D̂_x,ij = θ̂_ijᵀ ξ(q), Ĉ_x,ij = α̂_ijᵀ ζ(z), Ĝ_x,i = β̂_iᵀ ξ(q),
//! z = [q_f; q̇_f], ξ and ζ Gaussian bases whose centres and widths come
//! from [`hand_nn::rpcl`] on sampled postures (and velocities) of the
//! finger. D_x and G_x are both functions of q over the same postures, so
//! they share one basis ξ (the paper's Ξ and H; one set of exponentials per
//! call instead of two). s(r) = sgn(r) (the paper) or sat(r/φ) (boundary
//! layer), per component; Λ = λ·1, K = k·1. F_d is the reference tip force
//! (0 in tracking).
//!
//! # Adaptation
//!
//! With the task dynamics D_x ẍ + C_x ẋ + G_x = F_x and the skew symmetry
//! of Ḋ_x − 2C_x, the closed loop is
//! D_x ṙ + (C_x + K) r + k_s s(r) = D̃ ẍ_r + C̃ ẋ_r + G̃ + E (W̃ = W* − Ŵ,
//! E the approximation error), and
//! V = ½ rᵀ D_x r + ½ Σ tr(W̃ᵀ Γ⁻¹ W̃) has
//! V̇ = −rᵀ K r − k_s rᵀ s(r) + rᵀ E + Σ_ij θ̃_ijᵀ (ξ ẍ_r,j r_i − Γ_D⁻¹ θ̂̇_ij) + …,
//! so the gradient laws
//!
//! θ̂̇_ij = Γ_D (ξ ẍ_r,j r_i − σ θ̂_ij),
//! α̂̇_ij = Γ_C (ζ ẋ_r,j r_i − σ α̂_ij),
//! β̂̇_i  = Γ_G (ξ r_i − σ β̂_i)
//!
//! leave V̇ = −rᵀ K r − k_s Σ|r_i| + rᵀ E − σ Σ tr(W̃ᵀ Ŵ), negative outside
//! a compact set (uniformly ultimately bounded r and W̃), and V̇ ≤ 0 with
//! σ = 0 and k_s ≥ ‖E‖.
//!
//! Boundedness of the weights, two mechanisms, both on by default:
//! - σ-modification (leakage, Ioannou): needs no prior bound on the true
//!   weights and keeps Ŵ bounded under the bounded disturbance E, at the
//!   price of a bias σ Ŵ* that grows with σ (so σ is small);
//! - projection onto the ball ‖Ŵ‖_F ≤ R per network: after each step a
//!   weight matrix outside the ball is scaled back onto it. Projection onto
//!   a convex set that contains W* never increases ‖W̃‖, so it keeps the
//!   Lyapunov argument while giving a hard bound that holds whatever σ,
//!   Γ or the excitation do (σ alone bounds the weights only asymptotically,
//!   through a bound that depends on the disturbance). R is
//!   [`RbfAdaptiveConfig::weight_bound`] × Y_max √(outputs × units), Y_max
//!   the largest entry of the nominal model's D_x, C_x or G_x over the
//!   sampled postures (a floor scaled from D_x when a term is absent, e.g.
//!   no gravity in a horizontal task): room for a plant that many times
//!   the nominal.
//!
//! The weights are integrated over the time Δt elapsed since the previous
//! call, with the regressors and r of the current call held over Δt,
//! exactly for the linear leak: Ŵ ← e^{−σΓΔt} Ŵ + (1 − e^{−σΓΔt})/σ · Φ
//! (Φ the regressor product; Γ Δt Φ when σ = 0). A call at the same time
//! changes nothing; a time earlier than the previous call is an error until
//! [`Controller::reset`].
//!
//! # sgn or sat
//!
//! s = sgn(r) makes r = 0 reachable in finite time when k_s ≥ ‖E‖ (exact
//! convergence in continuous time), but a sampled controller switches its
//! full k_s every sample near r = 0: the torque chatters at the sample rate
//! and r oscillates with amplitude ≈ k_s Δt / D_x. s = sat(r/φ) replaces
//! the switch by the gain k_s/φ inside |r_i| < φ: r converges to a layer
//! |r_i| ≲ φ (the steady error |e| ≲ φ / Λ, and smaller as K grows: inside
//! the layer the disturbance is balanced by (K + k_s/φ) r), with a smooth
//! torque.
//!
//! # Redundant fingers and other coordinates
//!
//! On a finger of k > 3 coordinates Jᵀ F_x leaves k − 3 directions
//! uncontrolled; the posture torque τ₀ = K_n (q_d − q) + D_n (q̇_d − q̇)
//! is projected into the task null space, τ_n = (1 − Jᵀ (J Jᵀ + λ²1)⁻¹ J) τ₀
//! (λ² = [`crate::NULL_SPACE_REGULARISATION`]), so it exerts no static tip
//! force; it also holds the null-space part of gravity, which Ĝ_x (a task
//! force) cannot compensate. Coordinates of fingers not under the law get
//! τ₀ alone.
//!
//! # Cost
//!
//! One forward kinematics of the hand (when a tip task is present), per
//! finger one fingertip Jacobian, |ξ| + |ζ| exponentials and
//! O(m² (|ξ| + |ζ|)) multiply-adds for the network outputs and the same for
//! the update; no allocation.

mod basis;
mod config;
mod offline;
mod task;

use hand_dynamics::DynamicsData;
use hand_kinematics::{forward_kinematics, Model};

use crate::controller::{check_call, elapsed, Controller, State};
use crate::error::{
    check_non_negative, check_non_negative_entries, check_positive, invalid, Result,
};
use crate::null_space::project_out_task;
use crate::pid::Pid;
use crate::reference::Reference;
use crate::tip_forces::TipForceMap;

pub use config::{RbfAdaptiveConfig, RbfBasisConfig, RbfFingerGains, RobustTerm};

use basis::GaussianBasis;
use task::Task;

/// Index of the D, C and G networks in [`RbfAdaptive::weight_norms`].
const D: usize = 0;
const C: usize = 1;
const G: usize = 2;

#[derive(Debug, Clone)]
struct FingerLaw {
    finger: usize,
    tip_frame: usize,
    tip: bool,
    coords: Vec<usize>,
    m: usize,
    gains: RbfFingerGains,
    radius: [f64; 3],
    q_basis: GaussianBasis,
    z_basis: GaussianBasis,
    xi: Vec<f64>,
    zeta: Vec<f64>,
    /// θ̂ (m² |ξ|), α̂ (m² |ζ|), β̂ (m |ξ|): network ij's weights contiguous.
    weights: [Vec<f64>; 3],
    initial: [Vec<f64>; 3],
    qf: Vec<f64>,
    qdf: Vec<f64>,
    error: [f64; 3],
    filtered: [f64; 3],
    force: [f64; 3],
}

/// The adaptive RBF workspace controller of paper 002; see the
/// `hand_control::rbf_adaptive` module documentation for the law, the adaptation and the
/// choices.
///
/// ```
/// use hand_control::{Controller, RbfAdaptive, RbfAdaptiveConfig, Reference, State};
/// use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
/// let model = hand_kinematics::builtin::seed_finger_coupled().unwrap();
/// let config = RbfAdaptiveConfig::for_model(&model, 30.0).unwrap();
/// let mut control = RbfAdaptive::new(&model, config).unwrap(); // zero weights
/// let start = [0.0, 0.6, 0.6];
/// let reference = Reference::hold(&model, &[0.1, 0.7, 0.5]).unwrap();
/// let mut data = DynamicsData::new(&model);
/// let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, 2e-4).unwrap();
/// sim.set_state(&start, &[0.0; 3]).unwrap();
/// sim.try_run(1.5, |t, q, qd, tau| {
///     control.torque(&model, &mut data, &State::new(t, q, qd), &reference, tau)
/// })
/// .unwrap();
/// let e = control.tracking_error(0);
/// assert!(e.iter().map(|v| v * v).sum::<f64>().sqrt() < 2e-4); // < 0.2 mm
/// ```
#[derive(Debug, Clone)]
pub struct RbfAdaptive {
    nq: usize,
    robust: RobustTerm,
    sigma: f64,
    adapt: bool,
    /// τ₀ = K_n (q_d − q) + D_n (q̇_d − q̇), the PD law, and its value
    /// (nq) at the current call.
    posture_law: Pid,
    posture: Vec<f64>,
    /// τ₀ projected into one finger's task null space (nq).
    projected: Vec<f64>,
    laws: Vec<FingerLaw>,
    free: Vec<usize>,
    any_tip: bool,
    tip_forces: TipForceMap,
    last_time: Option<f64>,
}

impl RbfAdaptive {
    /// Builds the bases (RPCL on sampled postures and velocities of each
    /// finger, nominal model `model`) and the weights: the least-squares fit
    /// of the nominal D_x, C_x, G_x when `config.initial_fit`, else zero.
    ///
    /// Errors name the offending item: an unknown or repeated finger, a
    /// gain NaN, infinite, negative (or zero where it must be positive:
    /// λ, k, φ, the weight bound), posture gains of the wrong length, a
    /// basis setting out of range, or a failed fit.
    pub fn new(model: &Model, config: RbfAdaptiveConfig) -> Result<Self> {
        let n = model.nq();
        config.validate(model)?;
        let mut laws = Vec::with_capacity(config.fingers.len());
        let mut controlled = vec![false; n];
        for (index, gains) in config.fingers.iter().enumerate() {
            let finger = model
                .fingers()
                .iter()
                .position(|f| f.name == gains.finger)
                .ok_or_else(|| {
                    invalid(
                        format!("RBF finger `{}`", gains.finger),
                        format!("model `{}` has no such finger", model.name),
                    )
                })?;
            let f = &model.fingers()[finger];
            for &c in &f.coordinates {
                controlled[c] = true;
            }
            let mut task = Task::new(model, finger)?;
            let k = f.coordinates.len();
            let m = task.rows(k);
            let fit = offline::fit(
                model,
                &mut task,
                &f.coordinates,
                m,
                &config.basis,
                config.basis.seed.wrapping_add(index as u64),
            )
            .map_err(|e| match e {
                crate::ControlError::Input(hand_check::InputError::InvalidParameter {
                    what,
                    reason,
                }) => invalid(format!("RBF finger `{}`: {what}", gains.finger), reason).into(),
                other => other,
            })?;
            let radius = fit.radii(config.weight_bound, config.basis.velocity_range);
            let initial = if config.initial_fit {
                fit.weights.clone()
            } else {
                [
                    vec![0.0; fit.weights[D].len()],
                    vec![0.0; fit.weights[C].len()],
                    vec![0.0; fit.weights[G].len()],
                ]
            };
            laws.push(FingerLaw {
                finger,
                tip_frame: f.tip_frame,
                tip: matches!(task, Task::Tip(_)),
                coords: f.coordinates.clone(),
                m,
                gains: gains.clone(),
                radius,
                xi: vec![0.0; fit.q_basis.len()],
                zeta: vec![0.0; fit.z_basis.len()],
                q_basis: fit.q_basis,
                z_basis: fit.z_basis,
                weights: initial.clone(),
                initial,
                qf: vec![0.0; k],
                qdf: vec![0.0; k],
                error: [0.0; 3],
                filtered: [0.0; 3],
                force: [0.0; 3],
            });
        }
        Ok(Self {
            nq: n,
            robust: config.robust,
            sigma: config.sigma,
            adapt: config.adapt,
            posture_law: Pid::pd(model, &config.null_stiffness, &config.null_damping)?,
            posture: vec![0.0; model.nq()],
            projected: vec![0.0; model.nq()],
            free: (0..n).filter(|&c| !controlled[c]).collect(),
            any_tip: laws.iter().any(|l| l.tip),
            laws,
            tip_forces: TipForceMap::new(model),
            last_time: None,
        })
    }

    /// Number of controlled fingers (the index `i` of the accessors).
    pub fn finger_count(&self) -> usize {
        self.laws.len()
    }

    /// Task dimension m of controlled finger `i` (3 for a tip task).
    pub fn task_rows(&self, i: usize) -> usize {
        self.laws[i].m
    }

    /// Whether finger `i` has a fingertip (3-D) task rather than a joint task.
    pub fn is_tip_task(&self, i: usize) -> bool {
        self.laws[i].tip
    }

    /// e = x_d − x of controlled finger `i` at the last call (length m).
    pub fn tracking_error(&self, i: usize) -> &[f64] {
        &self.laws[i].error[..self.laws[i].m]
    }

    /// r = ė + Λ e of controlled finger `i` at the last call (length m).
    pub fn filtered_error(&self, i: usize) -> &[f64] {
        &self.laws[i].filtered[..self.laws[i].m]
    }

    /// The task force F_x of controlled finger `i` at the last call.
    pub fn task_force(&self, i: usize) -> &[f64] {
        &self.laws[i].force[..self.laws[i].m]
    }

    /// Frobenius norms ‖Θ̂‖, ‖Â‖, ‖B̂‖ of finger `i`'s D, C, G weights.
    pub fn weight_norms(&self, i: usize) -> [f64; 3] {
        self.laws[i]
            .weights
            .each_ref()
            .map(|w| w.iter().map(|v| v * v).sum::<f64>().sqrt())
    }

    /// The projection radii R of finger `i`'s D, C, G weights.
    pub fn weight_radii(&self, i: usize) -> [f64; 3] {
        self.laws[i].radius
    }

    /// Numbers of units |ξ| (posture basis) and |ζ| (state basis) of
    /// finger `i`.
    pub fn basis_sizes(&self, i: usize) -> (usize, usize) {
        (self.laws[i].xi.len(), self.laws[i].zeta.len())
    }

    /// Switches the online adaptation on or off (the weights are kept).
    pub fn set_adaptation(&mut self, on: bool) {
        self.adapt = on;
    }
}

impl Controller for RbfAdaptive {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        check_call("RBF adaptive", self.nq, model, state, reference, tau)?;
        let dt = elapsed("RBF adaptive state", self.last_time, state.time)?;
        if self.any_tip {
            forward_kinematics(model, &mut data.kinematics, state.q)?;
        }
        self.posture_law
            .torque(model, data, state, reference, &mut self.posture)?;
        tau.fill(0.0);
        for &c in &self.free {
            tau[c] = self.posture[c];
        }
        let update = self.adapt && dt > 0.0;
        for law in &mut self.laws {
            let m = law.m;
            for (a, &c) in law.coords.iter().enumerate() {
                law.qf[a] = state.q[c];
                law.qdf[a] = state.qd[c];
            }
            // Task state and reference.
            let (mut x, mut xd) = ([0.0; 3], [0.0; 3]);
            let (mut x_d, mut xd_d, mut xdd_d) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            let mut f_d = [0.0; 3];
            if law.tip {
                let p = data.kinematics.frame_poses[law.tip_frame]
                    .translation
                    .vector;
                let jacobian = self
                    .tip_forces
                    .jacobian(model, &data.kinematics, law.finger)?;
                for r in 0..3 {
                    x[r] = p[r];
                    xd[r] = law
                        .coords
                        .iter()
                        .map(|&c| jacobian[(r, c)] * state.qd[c])
                        .sum();
                }
                let tip = &reference.tips[law.finger];
                x_d.copy_from_slice(tip.position.as_slice());
                xd_d.copy_from_slice(tip.velocity.as_slice());
                xdd_d.copy_from_slice(tip.acceleration.as_slice());
                f_d.copy_from_slice(tip.force.as_slice());
            } else {
                for (a, &c) in law.coords.iter().enumerate() {
                    x[a] = state.q[c];
                    xd[a] = state.qd[c];
                    x_d[a] = reference.q[c];
                    xd_d[a] = reference.qd[c];
                    xdd_d[a] = reference.qdd[c];
                }
            }
            let lambda = law.gains.lambda;
            let (mut xr_d, mut xr_dd) = ([0.0; 3], [0.0; 3]);
            for i in 0..m {
                let e = x_d[i] - x[i];
                let e_dot = xd_d[i] - xd[i];
                law.error[i] = e;
                law.filtered[i] = e_dot + lambda * e;
                xr_d[i] = xd_d[i] + lambda * e;
                xr_dd[i] = xdd_d[i] + lambda * e_dot;
            }
            law.q_basis.evaluate(&law.qf, &[], &mut law.xi);
            law.z_basis.evaluate(&law.qf, &law.qdf, &mut law.zeta);
            if update {
                law.adapt(dt, self.sigma, &xr_d, &xr_dd);
            }
            law.compute_force(self.robust, &xr_d, &xr_dd, &f_d);
            if law.tip {
                let jacobian = self
                    .tip_forces
                    .jacobian(model, &data.kinematics, law.finger)?;
                for &c in &law.coords {
                    tau[c] += (0..3).map(|r| jacobian[(r, c)] * law.force[r]).sum::<f64>();
                }
                if law.coords.len() > 3 {
                    // The Jacobian's columns off the finger are zero, so the
                    // projection changes only the finger's coordinates.
                    self.projected.copy_from_slice(&self.posture);
                    project_out_task(jacobian, &mut self.projected);
                    for &c in &law.coords {
                        tau[c] += self.projected[c];
                    }
                }
            } else {
                for (a, &c) in law.coords.iter().enumerate() {
                    tau[c] += law.force[a];
                }
            }
        }
        self.last_time = Some(state.time);
        Ok(())
    }

    fn reset(&mut self) {
        for law in &mut self.laws {
            for (w, w0) in law.weights.iter_mut().zip(&law.initial) {
                w.copy_from_slice(w0);
            }
            law.error = [0.0; 3];
            law.filtered = [0.0; 3];
            law.force = [0.0; 3];
        }
        self.posture_law.reset();
        self.last_time = None;
    }

    fn name(&self) -> &'static str {
        "rbf-adaptive"
    }
}

// Index loops over i, j = 0…m mirror the formulas (D̂_ij, r_i, ẍ_r,j).
#[allow(clippy::needless_range_loop)]
impl FingerLaw {
    /// One step of the adaptation laws over Δt (module documentation).
    fn adapt(&mut self, dt: f64, sigma: f64, xr_d: &[f64; 3], xr_dd: &[f64; 3]) {
        let m = self.m;
        let r = self.filtered;
        let step = |gamma: f64| {
            let a = sigma * gamma * dt;
            if a > 0.0 {
                ((-a).exp(), -(-a).exp_m1() / sigma)
            } else {
                (1.0, gamma * dt)
            }
        };
        let (nx, nz) = (self.xi.len(), self.zeta.len());
        let (decay, gain) = step(self.gains.gamma_d);
        for i in 0..m {
            for j in 0..m {
                let g = gain * xr_dd[j] * r[i];
                let w = &mut self.weights[D][(i * m + j) * nx..(i * m + j + 1) * nx];
                for (w, &h) in w.iter_mut().zip(&self.xi) {
                    *w = decay * *w + g * h;
                }
            }
        }
        let (decay, gain) = step(self.gains.gamma_c);
        for i in 0..m {
            for j in 0..m {
                let g = gain * xr_d[j] * r[i];
                let w = &mut self.weights[C][(i * m + j) * nz..(i * m + j + 1) * nz];
                for (w, &h) in w.iter_mut().zip(&self.zeta) {
                    *w = decay * *w + g * h;
                }
            }
        }
        let (decay, gain) = step(self.gains.gamma_g);
        for i in 0..m {
            let g = gain * r[i];
            let w = &mut self.weights[G][i * nx..(i + 1) * nx];
            for (w, &h) in w.iter_mut().zip(&self.xi) {
                *w = decay * *w + g * h;
            }
        }
        for (w, &radius) in self.weights.iter_mut().zip(&self.radius) {
            let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > radius {
                let scale = radius / norm;
                w.iter_mut().for_each(|v| *v *= scale);
            }
        }
    }

    /// F_x = D̂ ẍ_r + Ĉ ẋ_r + Ĝ + K r + k_s s(r) + F_d.
    fn compute_force(
        &mut self,
        robust: RobustTerm,
        xr_d: &[f64; 3],
        xr_dd: &[f64; 3],
        f_d: &[f64; 3],
    ) {
        let m = self.m;
        let (nx, nz) = (self.xi.len(), self.zeta.len());
        let dot = |w: &[f64], h: &[f64]| w.iter().zip(h).map(|(a, b)| a * b).sum::<f64>();
        for i in 0..m {
            let mut f = dot(&self.weights[G][i * nx..(i + 1) * nx], &self.xi);
            for j in 0..m {
                let ij = i * m + j;
                f += dot(&self.weights[D][ij * nx..(ij + 1) * nx], &self.xi) * xr_dd[j];
                f += dot(&self.weights[C][ij * nz..(ij + 1) * nz], &self.zeta) * xr_d[j];
            }
            let r = self.filtered[i];
            let s = match robust {
                RobustTerm::Sign => {
                    if r > 0.0 {
                        1.0
                    } else if r < 0.0 {
                        -1.0
                    } else {
                        0.0
                    }
                }
                RobustTerm::Saturation(phi) => (r / phi).clamp(-1.0, 1.0),
            };
            self.force[i] = f + self.gains.k * r + self.gains.ks * s + f_d[i];
        }
    }
}

/// Checks shared by [`RbfAdaptiveConfig::validate`].
fn check_gain_set(gains: &RbfFingerGains) -> Result<()> {
    let name = |g: &str| format!("RBF gain {g} of finger `{}`", gains.finger);
    check_positive(&name("lambda"), gains.lambda)?;
    check_positive(&name("k"), gains.k)?;
    check_non_negative(&name("ks"), gains.ks)?;
    check_non_negative(&name("gamma_d"), gains.gamma_d)?;
    check_non_negative(&name("gamma_c"), gains.gamma_c)?;
    check_non_negative(&name("gamma_g"), gains.gamma_g)?;
    Ok(())
}

fn check_posture_gains(model: &Model, stiffness: &[f64], damping: &[f64]) -> Result<()> {
    check_non_negative_entries("RBF null_stiffness", model.nq(), stiffness)?;
    Ok(check_non_negative_entries(
        "RBF null_damping",
        model.nq(),
        damping,
    )?)
}
