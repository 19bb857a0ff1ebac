//! What an FMU packages besides its binary: the model and the simulation
//! settings, serialized together into `resources/model.json`.

use hand_control::{model_pd_gains, GainDesign, ModelGains};
use hand_dynamics::{check_explicit_step, HeldLaw, IntegratorKind, StepCheck};
use hand_kinematics::Model;
use serde::{Deserialize, Serialize};

use crate::error::{invalid, FmuError, Result};
use crate::fnv::{fnv1a, FNV_BASIS};

/// The controller the FMU runs around the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Controller {
    /// Inputs are the joint torques τ (N·m), applied as they are.
    None,
    /// Inputs are joint set-points q_ref (rad) and fingertip force
    /// set-points F_d,f (N); the applied torque is the hybrid
    /// posture/force law τ = k_p (q_ref − q) − k_d q̇ + Σ_f J_fᵀ F_d,f
    /// (k_p in N·m/rad, k_d in N·m·s/rad), re-evaluated every internal
    /// sub-step.
    Pd,
    /// Computed torque (feedback linearisation through the model's inverse
    /// dynamics): inputs are the reference q_ref (rad), q̇_ref (rad/s, start
    /// 0), q̈_ref (rad/s², start 0) and the fingertip force set-points
    /// F_d,f (N); the applied torque is
    /// τ = M(q) (q̈_ref + k_p (q_ref − q) + k_d (q̇_ref − q̇)) + C(q, q̇) q̇ + G(q)
    ///     + Sᵀ (b θ̇ + τ_f sgn θ̇) + Σ_f J_fᵀ F_d,f,
    /// hand-control's `ComputedTorque`: RNEA at q̈_des = q̈_ref + k_p e + k_d ė
    /// (armature included) with the model's joint damping b and friction τ_f
    /// cancelled, every internal sub-step (k_p in 1/s², k_d in 1/s). Without
    /// external forces and joint stops the error e = q_ref − q then obeys
    /// ë + k_d ė + k_p e = 0 (up to the sub-step's zero-order hold).
    ComputedTorque,
}

/// The FMI interfaces an FMU offers (`<CoSimulation>`, `<ModelExchange>`
/// or both elements in `modelDescription.xml`; one shared library serves
/// both).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interface {
    /// Co-simulation: the FMU integrates itself (`DoStep`).
    #[default]
    CoSimulation,
    /// Model exchange: the importer integrates the continuous states
    /// x = (q, q̇) from the derivatives the FMU returns, with the joint stops
    /// as state events (`crate::engine::Instance::derivatives`).
    ModelExchange,
    /// Both interfaces in one FMU.
    Both,
}

impl Interface {
    /// True when the FMU offers co-simulation.
    pub fn co_simulation(self) -> bool {
        matches!(self, Interface::CoSimulation | Interface::Both)
    }

    /// True when the FMU offers model exchange.
    pub fn model_exchange(self) -> bool {
        matches!(self, Interface::ModelExchange | Interface::Both)
    }

    fn is_co_simulation_only(&self) -> bool {
        *self == Interface::CoSimulation
    }
}

/// Simulation settings of an FMU: controller, integrator, internal step,
/// default gains and the default experiment written into
/// `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Settings {
    /// Controller around the plant.
    pub controller: Controller,
    /// Integration scheme of the plant. With [`Controller::Pd`] and
    /// [`IntegratorKind::ImplicitVelocity`] the PD gains are the
    /// integrator's linear feedback (integrated implicitly, see
    /// `hand_dynamics::Integrator::set_linear_feedback`); the joint damping
    /// is implicit with every controller. Packages written before this
    /// setting existed ran RK4 and read back as RK4.
    #[serde(default = "explicit_rk4")]
    pub integrator: IntegratorKind,
    /// Internal fixed step of the integrator (s); a communication step h
    /// is split into ⌈h / step⌉ equal sub-steps.
    pub step: f64,
    /// Default proportional gain k_p: N·m/rad (PD) or 1/s² (computed
    /// torque).
    pub kp: Gains,
    /// Default derivative gain k_d: N·m·s/rad (PD) or 1/s (computed torque).
    pub kd: Gains,
    /// How the default gains were derived (the formula and its ω_n, ζ), when
    /// [`Settings::for_model`] derived them; said in the model description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains_origin: Option<String>,
    /// Default communication step of the experiment (s).
    pub communication_step: f64,
    /// Default stop time of the experiment (s).
    pub stop_time: f64,
    /// The interfaces the FMU offers (co-simulation when absent from
    /// `model.json`, so a co-simulation package reads and hashes as before).
    #[serde(default, skip_serializing_if = "Interface::is_co_simulation_only")]
    pub interface: Interface,
}

/// A default gain of [`Settings`]: one value for every coordinate (the FMU
/// variable `kp` or `kd`) or one per coordinate in `model.coordinates()`
/// order (the variables `c.kp`, `c.kd`). In `model.json` a number or an
/// array.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Gains {
    /// The same gain on every coordinate.
    Uniform(f64),
    /// One gain per coordinate.
    PerCoordinate(Vec<f64>),
}

impl Gains {
    /// The gain of every coordinate of a model with `nq` coordinates.
    pub fn per_coordinate(&self, nq: usize) -> Vec<f64> {
        match self {
            Gains::Uniform(g) => vec![*g; nq],
            Gains::PerCoordinate(g) => g.clone(),
        }
    }

    fn values(&self) -> &[f64] {
        match self {
            Gains::Uniform(g) => std::slice::from_ref(g),
            Gains::PerCoordinate(g) => g,
        }
    }
}

/// The integrator of packages that do not name one.
fn explicit_rk4() -> IntegratorKind {
    IntegratorKind::Rk4
}

impl Default for Settings {
    /// No controller, the implicit-in-velocity integrator at 1 ms internal
    /// steps (one step per 1 ms communication step), uniform
    /// k_p = 1 N·m/rad, k_d = 10⁻² N·m·s/rad (not derived from a model:
    /// [`Settings::for_model`] derives them), 1 ms communication steps, 1 s. The implicit
    /// step is stable at any step for the joint damping and the PD gains
    /// (light links with URDF damping included); it is first order
    /// (accuracy: `hand_dynamics::integrator`). An explicit scheme with the
    /// torque held over each sub-step is stable only below
    /// h* ≈ min(2 λ_min(M) / k_d, 2 k_d / k_p) (`hand_dynamics::stable_step`):
    /// 2 ms on the seed fingers (rotor armature 10⁻⁵ kg·m² per joint),
    /// 1.2 ms on Allegro, 0.5 ms on LEAP, about 1 µs on a light hand with
    /// URDF damping. On the seed fingers the damping ratio
    /// k_d / (2 √(k_p J)) is 0.9–1.6 (J the joint inertia with armature),
    /// settling in ≈ 10 ms.
    fn default() -> Self {
        Self {
            controller: Controller::None,
            integrator: IntegratorKind::ImplicitVelocity,
            step: 1e-3,
            kp: Gains::Uniform(1.0),
            kd: Gains::Uniform(1e-2),
            gains_origin: None,
            communication_step: 1e-3,
            stop_time: 1.0,
            interface: Interface::CoSimulation,
        }
    }
}

/// Internal step of the explicit schemes (RK4, semi-implicit Euler) when
/// none is given (s): [`Settings::with_integrator`].
pub const EXPLICIT_DEFAULT_STEP: f64 = 1e-4;

impl Settings {
    /// [`Settings::for_controller`] with `integrator`, at the internal step
    /// [`EXPLICIT_DEFAULT_STEP`] for an explicit one (1 ms, the default,
    /// for the implicit one): the defaults of `dexhand fmu build` and
    /// `dexhand.fmu.build`.
    pub fn with_integrator(controller: Controller, integrator: IntegratorKind) -> Self {
        let mut s = Self::for_controller(controller);
        s.integrator = integrator;
        if integrator != IntegratorKind::ImplicitVelocity {
            s.step = EXPLICIT_DEFAULT_STEP;
        }
        s
    }

    /// [`Settings::with_integrator`] with the default gains of `model` for
    /// `controller` in the closed loop `design`: PD gets
    /// `hand_control::model_pd_gains` per coordinate
    /// (k_p,i = M_ii ω_n², k_d,i = 2ζω_n M_ii − b_i, capped by the effort
    /// limit), computed torque (k_p, k_d) = (ω_n², 2ζω_n) on every
    /// coordinate, no controller the gains of [`Settings::default`]
    /// (unused). Returns the PD derivation too (its warnings name joints
    /// with `effort="0"`).
    pub fn for_model(
        model: &Model,
        controller: Controller,
        integrator: IntegratorKind,
        design: GainDesign,
    ) -> Result<(Self, Option<ModelGains>)> {
        let mut s = Self::with_integrator(controller, integrator);
        let bad = |e: hand_control::ControlError| invalid("settings.kp", e.to_string());
        design.check().map_err(bad)?;
        match controller {
            Controller::None => Ok((s, None)),
            Controller::ComputedTorque => {
                let (kp, kd) = design.computed_torque_gains();
                s.kp = Gains::Uniform(kp);
                s.kd = Gains::Uniform(kd);
                s.gains_origin = Some(format!(
                    "k_p = ω_n², k_d = 2 ζ ω_n (ω_n = {} rad/s, ζ = {})",
                    design.omega, design.zeta
                ));
                Ok((s, None))
            }
            Controller::Pd => {
                let gains = model_pd_gains(model, design).map_err(bad)?;
                s.kp = Gains::PerCoordinate(gains.kp.clone());
                s.kd = Gains::PerCoordinate(gains.kd.clone());
                s.gains_origin = Some(format!(
                    "k_p = M_ii ω_n², k_d = 2 ζ ω_n M_ii − b_i per coordinate, M_ii the largest \
                     reflected inertia over 5 postures, k_p raised where the damping b_i alone \
                     overdamps, k_p ≤ effort / range (ω_n = {} rad/s, ζ = {}; \
                     hand_control::model_pd_gains)",
                    design.omega, design.zeta
                ));
                Ok((s, Some(gains)))
            }
        }
    }

    /// For an explicit integrator: checks the internal step against the
    /// stable step h* of `model` at the FMU's start posture
    /// ([`crate::engine::start_posture()`]) for the loop built
    /// ([`hand_dynamics::HeldLaw`]: the PD gains for [`Controller::Pd`],
    /// computed torque's error dynamics for [`Controller::ComputedTorque`],
    /// the passive hand without a controller), by
    /// [`hand_dynamics::check_explicit_step`], and divides it by
    /// k = ⌈step / h*⌉ when it is above ([`StepCheck::Split`]; `self.step`
    /// is then the divided step). The implicit integrator needs no check
    /// ([`StepCheck::Stable`]). Errors when more than
    /// [`hand_dynamics::MAX_SUBSTEPS`] sub-steps would be needed, and when no
    /// step is stable for a stable continuous loop ([`StepCheck::Unstable`],
    /// the reason named: the FMU would diverge within its first steps)
    /// unless `allow_unstable`, which returns it and keeps the step. A loop
    /// unstable in continuous time (a hand falling under gravity) is
    /// [`StepCheck::Unknown`], kept.
    pub fn fit_explicit_step(&mut self, model: &Model, allow_unstable: bool) -> Result<StepCheck> {
        if self.integrator == IntegratorKind::ImplicitVelocity {
            return Ok(StepCheck::Stable);
        }
        let n = model.nq();
        let (kp, kd) = (self.kp.per_coordinate(n), self.kd.per_coordinate(n));
        let law = match self.controller {
            Controller::None => HeldLaw::Passive,
            Controller::Pd => HeldLaw::Pd { kp: &kp, kd: &kd },
            Controller::ComputedTorque => HeldLaw::ComputedTorque { kp: &kp, kd: &kd },
        };
        let q0 = crate::engine::start_posture(model);
        let check = check_explicit_step(model, &q0, law, self.integrator, self.step)
            .map_err(|e| invalid("settings.step", e.to_string()))?;
        match &check {
            StepCheck::Split { substeps, .. } => self.step /= *substeps as f64,
            StepCheck::Unstable(reason) if !allow_unstable => {
                return Err(invalid(
                    "settings.integrator",
                    format!(
                        "no stable step for {} at the start posture: {reason}; the FMU would \
                         diverge within its first steps (use the implicit integrator, or allow \
                         an unstable step explicitly)",
                        self.integrator.label()
                    ),
                )
                .into())
            }
            _ => {}
        }
        Ok(check)
    }

    /// These settings with k_p = `kp` and k_d = `kd` on every coordinate
    /// where given (a caller's override of the default gains), and
    /// [`Settings::gains_origin`] saying which half is still derived
    /// (`k_p given, k_d from …`; none when both are given).
    pub fn with_uniform_gains(mut self, kp: Option<f64>, kd: Option<f64>) -> Self {
        for (given, field) in [(kp, &mut self.kp), (kd, &mut self.kd)] {
            if let Some(value) = given {
                *field = Gains::Uniform(value);
            }
        }
        self.gains_origin = match (kp.is_some(), kd.is_some(), self.gains_origin.take()) {
            (false, false, origin) => origin,
            (true, true, _) | (_, _, None) => None,
            (true, false, Some(origin)) => Some(format!("k_p given, k_d from {origin}")),
            (false, true, Some(origin)) => Some(format!("k_d given, k_p from {origin}")),
        };
        self
    }

    /// [`Settings::default`] with `controller` and uniform gains not derived
    /// from a model ([`Settings::for_model`] derives them): those of the
    /// default for [`Controller::None`] and [`Controller::Pd`];
    /// k_p = 400 s⁻², k_d = 40 s⁻¹ for [`Controller::ComputedTorque`]
    /// (error dynamics critically damped at ω = 20 rad/s, ω·step = 0.02).
    pub fn for_controller(controller: Controller) -> Self {
        let defaults = Self::default();
        let (kp, kd) = match controller {
            Controller::None | Controller::Pd => (defaults.kp.clone(), defaults.kd.clone()),
            Controller::ComputedTorque => (Gains::Uniform(400.0), Gains::Uniform(40.0)),
        };
        Self {
            controller,
            kp,
            kd,
            ..defaults
        }
    }

    /// Checks that the step and stop time are finite and > 0 and the gains
    /// finite and ≥ 0; errors name the setting.
    pub fn check(&self) -> Result<()> {
        for (what, value) in [
            ("settings.step", self.step),
            ("settings.communication_step", self.communication_step),
            ("settings.stop_time", self.stop_time),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(what, format!("{value} is not a finite value > 0")).into());
            }
        }
        for (what, gains) in [("settings.kp", &self.kp), ("settings.kd", &self.kd)] {
            if let Some(value) = gains
                .values()
                .iter()
                .find(|v| !(v.is_finite() && **v >= 0.0))
            {
                return Err(invalid(what, format!("{value} is not a finite value ≥ 0")).into());
            }
        }
        Ok(())
    }

    /// [`Settings::check`], and per-coordinate gains of length `model.nq()`.
    pub fn check_for(&self, model: &Model) -> Result<()> {
        self.check()?;
        for (what, gains) in [("settings.kp", &self.kp), ("settings.kd", &self.kd)] {
            if let Gains::PerCoordinate(g) = gains {
                if g.len() != model.nq() {
                    return Err(invalid(
                        what,
                        format!("{} gains for {} coordinates", g.len(), model.nq()),
                    )
                    .into());
                }
            }
        }
        Ok(())
    }
}

/// The packaged model: `resources/model.json` of an FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Package {
    /// The hand.
    pub model: Model,
    /// Its simulation settings.
    pub settings: Settings,
}

impl Package {
    /// A package after [`Settings::check`].
    pub fn new(model: Model, settings: Settings) -> Result<Self> {
        settings.check_for(&model)?;
        Ok(Self { model, settings })
    }

    /// The JSON text of `resources/model.json`:
    /// `{"model": …, "settings": …}`.
    pub fn to_json(&self) -> Result<String> {
        let value = serde_json::json!({
            "model": model_to_json_value(&self.model)?,
            "settings": serde_json::to_value(&self.settings).map_err(json_error)?,
        });
        serde_json::to_string(&value).map_err(json_error)
    }

    /// The package's identity: the FNV-1a hash of [`Package::to_json`]
    /// (model and settings), the same for its FMI 2 and FMI 3 builds. A
    /// saved FMU state carries it, so that another FMU refuses the state.
    pub fn identity(&self) -> Result<u64> {
        Ok(fnv1a(&self.to_json()?, FNV_BASIS))
    }

    /// A package read back from [`Package::to_json`]'s text, the model
    /// re-validated ([`Model::validate`]: deserializing does not run the
    /// `ModelBuilder` checks, so a tampered file could otherwise give NaN
    /// or out-of-range indices) and the settings checked; `source` names
    /// the file in errors.
    pub fn from_json(text: &str, source: &str) -> Result<Self> {
        let package: Self = serde_json::from_str(text).map_err(|e| FmuError::ResourceAccess {
            path: source.into(),
            source: Box::new(e),
        })?;
        package.model.validate().map_err(|e| FmuError::Resource {
            path: source.into(),
            message: format!("invalid model: {e}"),
        })?;
        package.settings.check_for(&package.model)?;
        Ok(package)
    }
}

fn json_error(e: serde_json::Error) -> FmuError {
    FmuError::ResourceAccess {
        path: "model.json".into(),
        source: Box::new(e),
    }
}

/// The model as a JSON value that reads back into the same model (infinite
/// joint bounds are `null`, see `hand_kinematics::JointLimits`).
pub(crate) fn model_to_json_value(model: &Model) -> Result<serde_json::Value> {
    serde_json::to_value(model).map_err(json_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn given_gains_replace_their_half_and_say_so() {
        let mut s = Settings::for_controller(Controller::Pd);
        s.kp = Gains::PerCoordinate(vec![1.0, 2.0]);
        s.kd = Gains::PerCoordinate(vec![0.1, 0.2]);
        s.gains_origin = Some("the model".into());
        let kp_only = s.clone().with_uniform_gains(Some(5.0), None);
        assert_eq!(kp_only.kp, Gains::Uniform(5.0));
        assert_eq!(kp_only.kd, s.kd);
        assert_eq!(
            kp_only.gains_origin.as_deref(),
            Some("k_p given, k_d from the model")
        );
        let kd_only = s.clone().with_uniform_gains(None, Some(0.5));
        assert_eq!((&kd_only.kp, &kd_only.kd), (&s.kp, &Gains::Uniform(0.5)));
        assert_eq!(
            kd_only.gains_origin.as_deref(),
            Some("k_d given, k_p from the model")
        );
        let both = s.clone().with_uniform_gains(Some(5.0), Some(0.5));
        assert_eq!(both.gains_origin, None);
        assert_eq!(s.clone().with_uniform_gains(None, None), s);
    }

    /// Where the hand alone cannot be stepped (gravity turns the seed
    /// finger away from its start posture, one way or the other), the RK4
    /// check's reason names the law built: the hand without feedback for no
    /// controller, computed torque checked as that hand; never a PD with
    /// zero gains.
    #[test]
    fn the_explicit_step_warning_names_the_law_built() {
        let finger = hand_kinematics::builtin::seed_finger().unwrap();
        let mut reasons = Vec::new();
        for sign in [1.0, -1.0] {
            let mut model = finger.clone();
            model.set_gravity(finger.gravity() * sign).unwrap();
            for controller in [Controller::None, Controller::ComputedTorque] {
                let mut settings = Settings::with_integrator(controller, IntegratorKind::Rk4);
                if let StepCheck::Unknown(reason) =
                    settings.fit_explicit_step(&model, true).unwrap()
                {
                    reasons.push((controller, reason));
                }
            }
        }
        assert!(!reasons.is_empty());
        for (controller, reason) in &reasons {
            assert!(!reason.contains("k_p"), "{reason}");
            let start = match controller {
                Controller::ComputedTorque => "computed torque is checked as the hand",
                _ => "the hand without feedback",
            };
            assert!(reason.starts_with(start), "{controller:?}: {reason}");
        }
    }

    #[test]
    fn package_json_round_trips_models_with_infinite_limits() {
        for name in ["seed_finger", "seed_hand", "seed_finger_coupled"] {
            let model = hand_kinematics::builtin::by_name(name).unwrap();
            assert!(model.joints()[0].limits.effort.is_infinite());
            let package = Package::new(model, Settings::default()).unwrap();
            assert_eq!(package.model.joints()[0].limits.effort, f64::INFINITY);
            let text = package.to_json().unwrap();
            assert_eq!(
                Package::from_json(&text, "test").unwrap(),
                package,
                "{name}"
            );
        }
        let bad = Settings {
            step: 0.0,
            ..Settings::default()
        };
        let err = Package::new(hand_kinematics::builtin::seed_finger().unwrap(), bad).unwrap_err();
        assert!(err.to_string().contains("settings.step"), "{err}");
        assert!(Package::from_json("{}", "x.json")
            .unwrap_err()
            .to_string()
            .contains("x.json"));
    }

    #[test]
    fn a_package_without_an_integrator_setting_reads_back_as_rk4() {
        let model = hand_kinematics::builtin::seed_finger().unwrap();
        let package = Package::new(model, Settings::default()).unwrap();
        assert_eq!(
            package.settings.integrator,
            IntegratorKind::ImplicitVelocity
        );
        let mut value: serde_json::Value =
            serde_json::from_str(&package.to_json().unwrap()).unwrap();
        value["settings"]
            .as_object_mut()
            .unwrap()
            .remove("integrator")
            .unwrap();
        let old = Package::from_json(&value.to_string(), "old.json").unwrap();
        assert_eq!(old.settings.integrator, IntegratorKind::Rk4);
        assert_eq!(old.settings.step, package.settings.step);
    }
}
