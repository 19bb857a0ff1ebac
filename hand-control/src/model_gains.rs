//! Default joint-space gains derived from the model: per coordinate, the
//! PD gains that give the closed loop a stated bandwidth and damping ratio
//! on the coordinate's reflected inertia.

use hand_dynamics::{crba, DynamicsData};
use hand_kinematics::Model;

use crate::error::{check_non_negative, invalid, Result};

/// Closed-loop natural frequency ω_n (rad/s) of the default gains.
pub const DEFAULT_BANDWIDTH: f64 = 20.0;
/// Closed-loop damping ratio ζ of the default gains.
pub const DEFAULT_DAMPING_RATIO: f64 = 1.0;

/// Fractions f of a coordinate's range of the sampled postures (see
/// [`model_pd_gains`]).
const SAMPLE_FRACTIONS: [f64; 3] = [0.1, 0.5, 0.9];

/// The closed loop asked of the gains: ë + 2ζω_n ė + ω_n² e = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainDesign {
    /// Natural frequency ω_n (rad/s), finite > 0.
    pub omega: f64,
    /// Damping ratio ζ, finite ≥ 0.
    pub zeta: f64,
}

impl Default for GainDesign {
    /// ω_n = [`DEFAULT_BANDWIDTH`] = 20 rad/s, ζ = [`DEFAULT_DAMPING_RATIO`]
    /// = 1 (critically damped: a step error falls to e₀ (1 + ω_n t) e^{−ω_n t},
    /// 2.6·10⁻⁸ e₀ after 1 s).
    fn default() -> Self {
        Self {
            omega: DEFAULT_BANDWIDTH,
            zeta: DEFAULT_DAMPING_RATIO,
        }
    }
}

impl GainDesign {
    /// Errors name ω_n or ζ when not finite, ω_n ≤ 0 or ζ < 0.
    pub fn check(&self) -> Result<()> {
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return Err(invalid(
                "bandwidth ω_n",
                format!("{} is not a finite value > 0", self.omega),
            )
            .into());
        }
        Ok(check_non_negative("damping ratio ζ", self.zeta)?)
    }

    /// The slowest decay rate σ of the design's error (1/s):
    /// ω_n (ζ − √(ζ² − 1)) when ζ ≥ 1, else ζ ω_n.
    pub fn slowest_rate(&self) -> f64 {
        if self.zeta >= 1.0 {
            self.omega * (self.zeta - (self.zeta * self.zeta - 1.0).sqrt())
        } else {
            self.zeta * self.omega
        }
    }

    /// The computed-torque gains (k_p, k_d) = (ω_n², 2ζω_n) (1/s², 1/s):
    /// computed torque divides by the model's M(q), so its error obeys
    /// ë + k_d ė + k_p e = 0 on every coordinate whatever the hand.
    pub fn computed_torque_gains(&self) -> (f64, f64) {
        (self.omega * self.omega, 2.0 * self.zeta * self.omega)
    }
}

/// Per-coordinate PD gains of [`model_pd_gains`] and what they were derived
/// from (all of length `nq`, in `model.coordinates()` order).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelGains {
    /// The design asked for.
    pub design: GainDesign,
    /// k_p,i (N·m/rad or N/m).
    pub kp: Vec<f64>,
    /// k_d,i (N·m·s/rad or N·s/m).
    pub kd: Vec<f64>,
    /// Reflected inertia M_ii: the largest diagonal entry of the
    /// joint-space mass matrix (armature included) over the sampled
    /// postures.
    pub inertia: Vec<f64>,
    /// Reflected viscous damping b_i = Σ_j r_j² b_j over the joints j
    /// driven by coordinate i (θ_j = r_j q_i + offset).
    pub damping: Vec<f64>,
    /// The leader joint's effort limit when it lowered k_p (k_p = effort /
    /// range), else `None`.
    pub effort_capped: Vec<Option<f64>>,
    /// One line per leader joint with `effort="0"`, naming it: taken as
    /// "no limit".
    pub warnings: Vec<String>,
}

impl ModelGains {
    /// These gains with k_p = `kp` and k_d = `kd` on every coordinate where
    /// given (a caller's override of the derived ones).
    pub fn with_uniform(mut self, kp: Option<f64>, kd: Option<f64>) -> Self {
        if let Some(kp) = kp {
            self.kp.fill(kp);
        }
        if let Some(kd) = kd {
            self.kd.fill(kd);
        }
        self
    }

    /// One line: the design and the ranges of k_p and k_d, e.g.
    /// `k_p = M_ii ω_n², k_d = 2 ζ ω_n M_ii − b_i (ω_n = 20 rad/s, ζ = 1):
    /// k_p 0.0312–0.81, k_d 0.0031–0.081`.
    pub fn summary(&self) -> String {
        let range = |v: &[f64]| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if v.is_empty() {
                "none".to_string()
            } else if lo == hi {
                format!("{lo:.3e}")
            } else {
                format!("{lo:.3e}–{hi:.3e}")
            }
        };
        let capped = self.effort_capped.iter().filter(|c| c.is_some()).count();
        let mut text = format!(
            "k_p = M_ii ω_n², k_d = 2 ζ ω_n M_ii − b_i (ω_n = {} rad/s, ζ = {}): \
             k_p {}, k_d {}",
            self.design.omega,
            self.design.zeta,
            range(&self.kp),
            range(&self.kd)
        );
        if capped > 0 {
            text.push_str(&format!(" ({capped} k_p lowered to effort / range)"));
        }
        text
    }
}

/// Default PD gains of `model` for the closed loop `design`, per
/// independent coordinate i (a `<mimic>` follower moves with its leader's
/// coordinate and adds its inertia and damping to it):
///
/// k_p,i = M_ii ω_n², k_d,i = max(2 ζ ω_n M_ii − b_i, 0),
///
/// so that M_ii ë + (b_i + k_d,i) ė + k_p,i e = 0 has poles at ω_n, ζ.
/// Where the joint's own damping exceeds the design (b_i > 2 ζ ω_n M_ii,
/// light links with URDF damping: k_d,i = 0) that loop is overdamped and
/// its slow pole k_p,i / b_i can be far below ω_n; k_p,i is then raised to
/// k_p,i = max(M_ii ω_n², σ (b_i − σ M_ii)), which puts the slow pole at the
/// design's slowest decay rate σ = ω_n (ζ − √(ζ² − 1)) (ζ ≥ 1) or ζ ω_n
/// (ζ < 1); at b_i = 2 ζ ω_n M_ii both expressions agree.
/// M_ii is the largest diagonal entry of the joint-space mass matrix
/// (CRBA, rotor armature included) over five postures: every coordinate at
/// the fraction f = 0.1, 0.5, 0.9 of its range, and f = 0.1, 0.9 on even
/// coordinates with 1 − f on odd ones (a range is [−π, π] where a limit is
/// infinite). b_i = Σ_j r_j² b_j over the joints driven by i. Where the
/// leader joint has an effort limit τ_max and a finite range
/// Δ = upper − lower, k_p,i ≤ τ_max / Δ (a full-range error asks at most
/// τ_max), the loop then designed at ω_i = √(k_p,i / M_ii) with the same ζ:
/// k_d,i = max(2 ζ ω_i M_ii − b_i, 0). A URDF `effort="0"` is taken as no
/// limit (URDF requires the attribute and many files write 0 for
/// "unspecified"); each such leader joint adds a warning naming it.
///
/// Not a hot path (allocates the samples' buffers). Errors: a bad design
/// ([`GainDesign::check`]), a mass matrix that fails.
pub fn model_pd_gains(model: &Model, design: GainDesign) -> Result<ModelGains> {
    design.check()?;
    let n = model.nq();
    let mut data = DynamicsData::new(model);
    let bounds: Vec<(f64, f64)> = model
        .coordinates()
        .iter()
        .map(|c| {
            let (lo, hi) = (c.limits.lower, c.limits.upper);
            if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                (
                    if lo.is_finite() {
                        lo
                    } else {
                        -std::f64::consts::PI
                    },
                    if hi.is_finite() {
                        hi
                    } else {
                        std::f64::consts::PI
                    },
                )
            }
        })
        .collect();
    let mut inertia = vec![0.0_f64; n];
    let mut q = vec![0.0; n];
    let mut sample = |fraction: &dyn Fn(usize) -> f64| -> Result<()> {
        for (i, (lo, hi)) in bounds.iter().enumerate() {
            q[i] = lo + fraction(i) * (hi - lo);
        }
        let m = crba(model, &mut data, &q)?;
        for (i, m_ii) in inertia.iter_mut().enumerate() {
            *m_ii = m_ii.max(m[(i, i)]);
        }
        Ok(())
    };
    for f in SAMPLE_FRACTIONS {
        sample(&|_| f)?;
    }
    for f in [SAMPLE_FRACTIONS[0], SAMPLE_FRACTIONS[2]] {
        sample(&|i| if i % 2 == 0 { f } else { 1.0 - f })?;
    }
    let mut damping = vec![0.0; n];
    for joint in model.joints() {
        let r = joint.coupling.ratio;
        damping[joint.coupling.coordinate] += r * r * joint.dynamics.damping;
    }
    let mut warnings = Vec::new();
    let (mut kp, mut kd, mut effort_capped) = (vec![0.0; n], vec![0.0; n], vec![None; n]);
    for (i, c) in model.coordinates().iter().enumerate() {
        let effort = model.joints()[c.joint].limits.effort;
        if effort == 0.0 {
            warnings.push(format!(
                "joint `{}` has effort=\"0\": taken as no effort limit for its default gains",
                c.name
            ));
        }
        let range = c.limits.upper - c.limits.lower;
        let mut omega = design.omega;
        kp[i] = inertia[i] * omega * omega;
        if damping[i] > 2.0 * design.zeta * omega * inertia[i] {
            let sigma = design.slowest_rate();
            kp[i] = kp[i].max(sigma * (damping[i] - sigma * inertia[i]));
        }
        if effort > 0.0 && effort.is_finite() && range.is_finite() && kp[i] * range > effort {
            kp[i] = effort / range;
            omega = omega.min((kp[i] / inertia[i]).sqrt());
            effort_capped[i] = Some(effort);
        }
        kd[i] = (2.0 * design.zeta * omega * inertia[i] - damping[i]).max(0.0);
    }
    Ok(ModelGains {
        design,
        kp,
        kd,
        inertia,
        damping,
        effort_capped,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::{JointDynamics, Model};

    /// One link of mass m, centre at l on a revolute z joint of range
    /// [−1, 1] (effort `effort`), optionally a mimic follower of ratio r
    /// carrying a second such link.
    fn pendulum(effort: &str, mimic: Option<f64>) -> Model {
        let link = |name: &str| {
            format!(
                r#"<link name="{name}"><inertial><origin xyz="0.05 0 0"/><mass value="0.3"/>
                <inertia ixx="2e-5" iyy="2e-5" izz="2e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
            )
        };
        let follower = match mimic {
            Some(r) => format!(
                r#"{}<joint name="f" type="revolute"><parent link="base"/><child link="arm2"/>
                <origin xyz="0 0.1 0"/><axis xyz="0 0 1"/>
                <limit lower="-2" upper="2" effort="0" velocity="1"/>
                <dynamics damping="2e-3"/><mimic joint="j" multiplier="{r}"/></joint>"#,
                link("arm2")
            ),
            None => String::new(),
        };
        let text = format!(
            r#"<robot name="pendulum"><link name="base"/>{}
            <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="{effort}" velocity="1"/>
            <dynamics damping="1e-3"/></joint>{follower}</robot>"#,
            link("arm")
        );
        Model::from_urdf_str(&text, None, "pendulum").unwrap()
    }

    /// Gravity off, M = m l² + I_c + J_a and the closed loop
    /// M s² + (b + k_d) s + k_p: its roots are −ζω_n ± ω_n √(ζ² − 1).
    #[test]
    fn a_pendulum_gets_the_stated_poles() {
        let mut model = pendulum("100", None);
        let armature = 1e-5;
        model
            .set_joint_dynamics(
                0,
                JointDynamics {
                    damping: 1e-3,
                    friction: 0.0,
                    armature,
                },
            )
            .unwrap();
        let inertia = 0.3 * 0.05 * 0.05 + 2e-5 + armature;
        for (omega, zeta) in [(20.0, 1.0), (5.0, 0.7), (50.0, 2.0)] {
            let g = model_pd_gains(&model, GainDesign { omega, zeta }).unwrap();
            assert!((g.inertia[0] - inertia).abs() < 1e-12 * inertia);
            assert_eq!(g.effort_capped[0], None);
            let a = (1e-3 + g.kd[0]) / inertia;
            let c = g.kp[0] / inertia;
            let disc = nalgebra::Complex::new(a * a - 4.0 * c, 0.0).sqrt();
            let pole = (-a + disc) / 2.0;
            let expected =
                -zeta * omega + omega * nalgebra::Complex::new(zeta * zeta - 1.0, 0.0).sqrt();
            // A double root (ζ = 1) is known to √ε only.
            assert!(
                (pole - expected).norm() < 1e-6 * omega,
                "{pole} vs {expected}"
            );
        }
    }

    /// An effort limit of 0.01 N·m on a range of 2 rad caps k_p at
    /// 0.005 N·m/rad and keeps ζ at the lower ω; `effort="0"` is no limit,
    /// with a warning naming the joint.
    #[test]
    fn effort_limits_cap_k_p_and_zero_effort_is_no_limit() {
        let design = GainDesign::default();
        let free = model_pd_gains(&pendulum("0", None), design).unwrap();
        assert_eq!(free.effort_capped[0], None);
        assert!((free.kp[0] - free.inertia[0] * 400.0).abs() < 1e-12);
        assert_eq!(free.warnings.len(), 1);
        assert!(free.warnings[0].contains("`j`"), "{}", free.warnings[0]);
        let capped = model_pd_gains(&pendulum("0.01", None), design).unwrap();
        assert!(capped.warnings.is_empty());
        assert_eq!(capped.effort_capped[0], Some(0.01));
        assert!((capped.kp[0] - 0.005).abs() < 1e-15);
        let m = capped.inertia[0];
        let zeta = (capped.kd[0] + 1e-3) / (2.0 * (capped.kp[0] * m).sqrt());
        assert!((zeta - 1.0).abs() < 1e-12, "ζ = {zeta}");
    }

    /// A link so light that its damping b exceeds 2ζω_n M: k_d = 0 and the
    /// slower root of M s² + b s + k_p sits at σ = ω_n (ζ = 1).
    #[test]
    fn a_damped_light_link_keeps_the_design_rate() {
        let mut model = pendulum("100", None);
        let d = model.joints()[0].dynamics;
        model
            .set_joint_dynamics(0, JointDynamics { damping: 0.1, ..d })
            .unwrap();
        for zeta in [1.0, 0.7, 1.5] {
            let design = GainDesign { omega: 20.0, zeta };
            let g = model_pd_gains(&model, design).unwrap();
            assert_eq!(g.kd[0], 0.0);
            let (m, b, k) = (g.inertia[0], 0.1, g.kp[0]);
            let slow = (b - (b * b - 4.0 * m * k).sqrt()) / (2.0 * m);
            let sigma = design.slowest_rate();
            assert!(
                (slow - sigma).abs() < 1e-6 * sigma,
                "ζ {zeta}: {slow} vs {sigma}"
            );
        }
    }

    /// A mimic follower θ_f = r q adds r² (its inertia about its axis) and
    /// r² b_f to its leader's coordinate: one gain pair per coordinate.
    #[test]
    fn a_mimic_follower_adds_its_reflected_inertia() {
        let r = -0.5;
        let model = pendulum("100", Some(r));
        assert_eq!(model.nq(), 1);
        let g = model_pd_gains(&model, GainDesign::default()).unwrap();
        let link = 0.3 * 0.05 * 0.05 + 2e-5;
        assert!((g.inertia[0] - (1.0 + r * r) * link).abs() < 1e-12);
        assert!((g.damping[0] - (1e-3 + r * r * 2e-3)).abs() < 1e-15);
        assert!((g.kp[0] - 400.0 * g.inertia[0]).abs() < 1e-12);
        assert!(g.warnings.is_empty(), "the follower's effort is not used");
        let bad = GainDesign {
            omega: 0.0,
            zeta: 1.0,
        };
        let err = model_pd_gains(&model, bad).unwrap_err().to_string();
        assert!(err.contains("ω_n"), "{err}");
    }
}
