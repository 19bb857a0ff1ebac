//! The variable table of an FMU instance: every exposed scalar with its
//! value reference, causality, variability, unit and start value. The
//! engine reads and writes through it and `modelDescription.xml` is
//! generated from it, so the two cannot disagree.

use hand_kinematics::Model;

use crate::settings::{Controller, Interface, Settings};

/// FMI causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Fixed or tunable parameter.
    Parameter,
    /// Input set by the importer.
    Input,
    /// Output computed by the FMU.
    Output,
    /// The independent variable (time).
    Independent,
    /// Computed inside the FMU, exposed for model exchange (state
    /// derivatives, event indicators).
    Local,
}

/// FMI variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before the simulation only (instantiated / initialization mode).
    Fixed,
    /// Parameter that may also change between communication steps.
    Tunable,
    /// Changes continuously with time.
    Continuous,
}

/// What a variable stands for, with the index it addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Input joint torque τᵢ (no controller).
    Torque(usize),
    /// Input set-point q_ref,ᵢ (PD and computed torque).
    Setpoint(usize),
    /// Input reference velocity q̇_ref,ᵢ (computed torque).
    SetpointVelocity(usize),
    /// Input reference acceleration q̈_ref,ᵢ (computed torque).
    SetpointAcceleration(usize),
    /// Input external force on fingertip `finger` along world `axis` (N).
    ExternalForce {
        /// Finger index.
        finger: usize,
        /// Axis 0, 1, 2.
        axis: usize,
    },
    /// Input fingertip force set-point F_d of `finger` along world `axis`
    /// (N; PD and computed torque).
    ForceSetpoint {
        /// Finger index.
        finger: usize,
        /// Axis 0, 1, 2.
        axis: usize,
    },
    /// Output coordinate qᵢ.
    Position(usize),
    /// Output velocity q̇ᵢ.
    Velocity(usize),
    /// Output actuator torque applied to coordinate i over the next
    /// sub-step (the controller law, fingertip force set-points included).
    AppliedTorque(usize),
    /// Output generalised torque Σ_f (J_fᵀ F_ext,f)ᵢ of the external
    /// fingertip forces on coordinate i over the next sub-step.
    ExternalTorque(usize),
    /// Output world position of fingertip `finger` along `axis` (0 = x, 1 = y, 2 = z).
    Tip {
        /// Finger index.
        finger: usize,
        /// Axis 0, 1, 2.
        axis: usize,
    },
    /// Output kinetic energy T = ½ q̇ᵀ M q̇.
    KineticEnergy,
    /// Parameter: gravity along the base z axis (m/s²).
    GravityZ,
    /// Parameter: viscous damping of the leader joint of coordinate i.
    Damping(usize),
    /// Parameter: proportional gain of the controller, of coordinate i or
    /// (`None`) of every coordinate.
    Kp(Option<usize>),
    /// Parameter: derivative gain of the controller, of coordinate i or
    /// (`None`) of every coordinate.
    Kd(Option<usize>),
    /// Parameter: initial coordinate q₀,ᵢ.
    InitialPosition(usize),
    /// Parameter: internal integration step (s).
    Step,
    /// The independent variable: time (s).
    Time,
    /// Model exchange: the state derivative d qᵢ/dt = q̇ᵢ (`der(c.q)`).
    PositionDerivative(usize),
    /// Model exchange: the state derivative d q̇ᵢ/dt = q̈ᵢ (`der(c.qd)`), the
    /// forward dynamics with the joint stops.
    VelocityDerivative(usize),
    /// Model exchange: the event indicator of one joint stop of coordinate
    /// `coordinate`, qᵢ − lowerᵢ (`c.to_lower`) or upperᵢ − qᵢ
    /// (`c.to_upper`); it crosses 0 when the coordinate reaches the stop.
    StopDistance {
        /// Coordinate index.
        coordinate: usize,
        /// True for the upper stop.
        upper: bool,
    },
}

/// One scalar (Real) variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Unique name.
    pub name: String,
    /// Value reference (its index in the table).
    pub value_reference: u32,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// Unit name (declared in `UnitDefinitions`).
    pub unit: &'static str,
    /// Human-readable description.
    pub description: String,
    /// Start value (inputs and parameters; outputs are calculated).
    pub start: Option<f64>,
    /// What it addresses.
    pub quantity: Quantity,
}

/// Every unit the table uses, with its SI base-unit exponents
/// (kg, m, s, rad) for `UnitDefinitions`.
pub const UNITS: &[(&str, [i32; 4])] = &[
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("N.m", [1, 2, -2, 0]),
    ("m", [0, 1, 0, 0]),
    ("J", [1, 2, -2, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("N.m/rad", [1, 2, -2, -1]),
    ("N.m.s/rad", [1, 2, -1, -1]),
    ("s", [0, 0, 1, 0]),
    ("rad/s2", [0, 0, -2, 1]),
    ("N", [1, 1, -2, 0]),
    ("1/s2", [0, 0, -2, 0]),
    ("1/s", [0, 0, -1, 0]),
];

/// A group of per-fingertip force inputs: name suffix, description, and
/// the quantity of (finger, axis).
type ForceInputs = (&'static str, &'static str, fn(usize, usize) -> Quantity);

/// The ordered variables of one model + settings; value reference k is
/// entry k.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableTable {
    variables: Vec<Variable>,
}

impl VariableTable {
    /// The table of `model` under `settings`. Inputs first: per coordinate
    /// c (named after its leader joint) `c.tau` (N.m) without a controller,
    /// else `c.q_ref` (rad), and with computed torque also every `c.qd_ref`
    /// (rad/s) and `c.qdd_ref` (rad/s2); per finger f the external force
    /// `f.f_ext_x|y|z` (N, world axes, at the fingertip) and, with a
    /// controller, the force set-point `f.f_ref_x|y|z` (N). Then outputs
    /// `c.q` (rad), `c.qd` (rad/s), `c.tau_applied` and `c.tau_ext` (N.m)
    /// per coordinate, `f.tip_x|y|z` (m) per finger, `kinetic_energy` (J);
    /// parameters `gravity_z` (m/s2), `c.damping` (N.m.s/rad), `c.q0` (rad)
    /// (fixed; start value [`crate::engine::start_posture()`], also the start
    /// of `c.q_ref`), with a controller the gains (tunable; N.m/rad and
    /// N.m.s/rad for PD, 1/s2 and 1/s for computed torque): `kp` for
    /// [`crate::Gains::Uniform`] k_p, else `c.kp` per coordinate, the same
    /// for k_d, `step` (s)
    /// (fixed); then the independent `time` (s). An FMU that offers model
    /// exchange ([`crate::Interface`]) appends, as locals, the state
    /// derivatives `der(c.q)` (rad/s) and `der(c.qd)` (rad/s2) per
    /// coordinate and the event indicators `c.to_lower` = q − lower and
    /// `c.to_upper` = upper − q (rad) of every finite joint stop; the
    /// continuous states are `c.q` and `c.qd`.
    pub fn new(model: &Model, settings: &Settings) -> Self {
        let mut table = Self {
            variables: Vec::new(),
        };
        let coordinates = model.coordinates();
        let neutral = crate::engine::start_posture(model);
        let controller = settings.controller;
        for (i, c) in coordinates.iter().enumerate() {
            match controller {
                Controller::None => table.push(
                    format!("{}.tau", c.name),
                    Causality::Input,
                    Variability::Continuous,
                    "N.m",
                    format!("input torque on coordinate {}", c.name),
                    Some(0.0),
                    Quantity::Torque(i),
                ),
                Controller::Pd | Controller::ComputedTorque => table.push(
                    format!("{}.q_ref", c.name),
                    Causality::Input,
                    Variability::Continuous,
                    "rad",
                    format!("set-point of coordinate {}", c.name),
                    Some(neutral[i]),
                    Quantity::Setpoint(i),
                ),
            }
        }
        if controller == Controller::ComputedTorque {
            for (suffix, unit, what, quantity) in [
                (
                    "qd_ref",
                    "rad/s",
                    "reference velocity",
                    Quantity::SetpointVelocity as fn(usize) -> Quantity,
                ),
                (
                    "qdd_ref",
                    "rad/s2",
                    "reference acceleration",
                    Quantity::SetpointAcceleration,
                ),
            ] {
                for (i, c) in coordinates.iter().enumerate() {
                    table.push(
                        format!("{}.{suffix}", c.name),
                        Causality::Input,
                        Variability::Continuous,
                        unit,
                        format!("{what} of coordinate {}", c.name),
                        Some(0.0),
                        quantity(i),
                    );
                }
            }
        }
        let mut forces: Vec<ForceInputs> = vec![(
            "f_ext",
            "external force (world axes) on the",
            |finger, axis| Quantity::ExternalForce { finger, axis },
        )];
        if controller != Controller::None {
            forces.push((
                "f_ref",
                "force set-point (world axes, added as J^T F) of the",
                |finger, axis| Quantity::ForceSetpoint { finger, axis },
            ));
        }
        for (suffix, what, quantity) in forces {
            for (f, finger) in model.fingers().iter().enumerate() {
                for (axis, letter) in ["x", "y", "z"].iter().enumerate() {
                    table.push(
                        format!("{}.{suffix}_{letter}", finger.name),
                        Causality::Input,
                        Variability::Continuous,
                        "N",
                        format!("{letter} {what} {} fingertip", finger.name),
                        Some(0.0),
                        quantity(f, axis),
                    );
                }
            }
        }
        for (i, c) in coordinates.iter().enumerate() {
            let n = &c.name;
            let out = |t: &mut Self, suffix: &str, unit, what: &str, q| {
                t.push(
                    format!("{n}.{suffix}"),
                    Causality::Output,
                    Variability::Continuous,
                    unit,
                    format!("{what} of coordinate {n}"),
                    None,
                    q,
                )
            };
            out(&mut table, "q", "rad", "position", Quantity::Position(i));
            out(&mut table, "qd", "rad/s", "velocity", Quantity::Velocity(i));
            out(
                &mut table,
                "tau_applied",
                "N.m",
                "applied actuator torque",
                Quantity::AppliedTorque(i),
            );
            out(
                &mut table,
                "tau_ext",
                "N.m",
                "generalised torque of the external fingertip forces",
                Quantity::ExternalTorque(i),
            );
        }
        for (f, finger) in model.fingers().iter().enumerate() {
            for (axis, letter) in ["x", "y", "z"].iter().enumerate() {
                table.push(
                    format!("{}.tip_{letter}", finger.name),
                    Causality::Output,
                    Variability::Continuous,
                    "m",
                    format!("world {letter} of the {} fingertip", finger.name),
                    None,
                    Quantity::Tip { finger: f, axis },
                );
            }
        }
        table.push(
            "kinetic_energy".into(),
            Causality::Output,
            Variability::Continuous,
            "J",
            "kinetic energy of the hand".into(),
            None,
            Quantity::KineticEnergy,
        );
        table.push(
            "gravity_z".into(),
            Causality::Parameter,
            Variability::Fixed,
            "m/s2",
            "gravity along the base z axis".into(),
            Some(model.gravity().z),
            Quantity::GravityZ,
        );
        for (i, c) in coordinates.iter().enumerate() {
            table.push(
                format!("{}.damping", c.name),
                Causality::Parameter,
                Variability::Fixed,
                "N.m.s/rad",
                format!("viscous damping of joint {}", c.name),
                Some(model.joints()[c.joint].dynamics.damping),
                Quantity::Damping(i),
            );
        }
        for (i, c) in coordinates.iter().enumerate() {
            table.push(
                format!("{}.q0", c.name),
                Causality::Parameter,
                Variability::Fixed,
                "rad",
                format!("initial position of coordinate {}", c.name),
                Some(neutral[i]),
                Quantity::InitialPosition(i),
            );
        }
        let gains = match controller {
            Controller::None => None,
            Controller::Pd => Some(("N.m/rad", "N.m.s/rad", "PD")),
            Controller::ComputedTorque => Some(("1/s2", "1/s", "computed-torque")),
        };
        if let Some((kp_unit, kd_unit, label)) = gains {
            for (gains, symbol, unit, what, quantity) in [
                (
                    &settings.kp,
                    "kp",
                    kp_unit,
                    "proportional",
                    Quantity::Kp as fn(Option<usize>) -> Quantity,
                ),
                (&settings.kd, "kd", kd_unit, "derivative", Quantity::Kd),
            ] {
                match gains {
                    crate::Gains::Uniform(value) => table.push(
                        symbol.into(),
                        Causality::Parameter,
                        Variability::Tunable,
                        unit,
                        format!("{label} {what} gain"),
                        Some(*value),
                        quantity(None),
                    ),
                    crate::Gains::PerCoordinate(values) => {
                        for (i, c) in coordinates.iter().enumerate() {
                            table.push(
                                format!("{}.{symbol}", c.name),
                                Causality::Parameter,
                                Variability::Tunable,
                                unit,
                                format!("{label} {what} gain of coordinate {}", c.name),
                                values.get(i).copied(),
                                quantity(Some(i)),
                            );
                        }
                    }
                }
            }
        }
        table.push(
            "step".into(),
            Causality::Parameter,
            Variability::Fixed,
            "s",
            match settings.interface {
                Interface::ModelExchange => format!(
                    "internal fixed step of the {} integrator (co-simulation only: unused by \
                     model exchange)",
                    settings.integrator.label()
                ),
                _ => format!(
                    "internal fixed step of the {} integrator",
                    settings.integrator.label()
                ),
            },
            Some(settings.step),
            Quantity::Step,
        );
        table.push(
            "time".into(),
            Causality::Independent,
            Variability::Continuous,
            "s",
            "simulation time".into(),
            None,
            Quantity::Time,
        );
        if settings.interface.model_exchange() {
            table.push_model_exchange(model);
        }
        table
    }

    /// The state derivatives and event indicators of model exchange.
    fn push_model_exchange(&mut self, model: &Model) {
        let coordinates = model.coordinates();
        for (i, c) in coordinates.iter().enumerate() {
            self.push(
                format!("der({}.q)", c.name),
                Causality::Local,
                Variability::Continuous,
                "rad/s",
                format!("state derivative d q/dt of coordinate {}", c.name),
                None,
                Quantity::PositionDerivative(i),
            );
        }
        for (i, c) in coordinates.iter().enumerate() {
            self.push(
                format!("der({}.qd)", c.name),
                Causality::Local,
                Variability::Continuous,
                "rad/s2",
                format!(
                    "state derivative d qd/dt of coordinate {} (forward dynamics with the joint stops)",
                    c.name
                ),
                None,
                Quantity::VelocityDerivative(i),
            );
        }
        for (i, c) in coordinates.iter().enumerate() {
            for (upper, bound, suffix, formula) in [
                (false, c.limits.lower, "to_lower", "q - lower"),
                (true, c.limits.upper, "to_upper", "upper - q"),
            ] {
                if bound.is_finite() {
                    self.push(
                        format!("{}.{suffix}", c.name),
                        Causality::Local,
                        Variability::Continuous,
                        "rad",
                        format!("event indicator {formula} of the joint stop {bound:?} of coordinate {}", c.name),
                        None,
                        Quantity::StopDistance { coordinate: i, upper },
                    );
                }
            }
        }
    }

    /// The value reference of the variable of `quantity`, if the table has one.
    pub fn value_reference_of(&self, quantity: Quantity) -> Option<u32> {
        self.variables
            .iter()
            .find(|v| v.quantity == quantity)
            .map(|v| v.value_reference)
    }

    /// The continuous states of model exchange in their order x = (q, q̇):
    /// the value references of `c.q` for every coordinate, then of `c.qd`.
    pub fn states(&self) -> impl Iterator<Item = &Variable> {
        let positions = self
            .variables
            .iter()
            .filter(|v| matches!(v.quantity, Quantity::Position(_)));
        let velocities = self
            .variables
            .iter()
            .filter(|v| matches!(v.quantity, Quantity::Velocity(_)));
        positions.chain(velocities)
    }

    /// The state derivatives ẋ = (der(q), der(q̇)) in the order of
    /// [`VariableTable::states`] (empty without model exchange).
    pub fn derivatives(&self) -> impl Iterator<Item = &Variable> {
        let positions = self
            .variables
            .iter()
            .filter(|v| matches!(v.quantity, Quantity::PositionDerivative(_)));
        let velocities = self
            .variables
            .iter()
            .filter(|v| matches!(v.quantity, Quantity::VelocityDerivative(_)));
        positions.chain(velocities)
    }

    /// The event indicators, in the order of GetEventIndicators.
    pub fn event_indicators(&self) -> impl Iterator<Item = &Variable> {
        self.variables
            .iter()
            .filter(|v| matches!(v.quantity, Quantity::StopDistance { .. }))
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        causality: Causality,
        variability: Variability,
        unit: &'static str,
        description: String,
        start: Option<f64>,
        quantity: Quantity,
    ) {
        let value_reference = self.variables.len() as u32;
        self.variables.push(Variable {
            name,
            value_reference,
            causality,
            variability,
            unit,
            description,
            start,
            quantity,
        });
    }

    /// All variables, in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Number of variables.
    pub fn len(&self) -> usize {
        self.variables.len()
    }

    /// True without variables (never for a built model).
    pub fn is_empty(&self) -> bool {
        self.variables.is_empty()
    }
}
