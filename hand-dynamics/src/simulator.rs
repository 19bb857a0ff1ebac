//! A fixed-step simulator of a hand model under torques or a controller,
//! and the trajectory it records (CSV and JSON export, grasp energy).

use std::io::Write;

use hand_kinematics::{KinematicsError, Model};
use serde::{Deserialize, Serialize};

use crate::data::DynamicsData;
use crate::energy::{kinetic_energy, potential_energy, trajectory_energy};
use crate::error::{DynamicsError, Result};
use crate::integrator::{Integrator, IntegratorKind};
use hand_check::{check_positive, check_slice, invalid};

/// Steps one model with a fixed step `dt`: owns the model, its
/// [`DynamicsData`], an [`Integrator`], the state (q, q̇) and the time.
/// [`Simulator::step`] allocates nothing; [`Simulator::run`] allocates only
/// the recorded [`Trajectory`].
///
/// ```
/// use hand_dynamics::{IntegratorKind, Simulator};
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let mut sim = Simulator::new(model, IntegratorKind::Rk4, 1e-3).unwrap();
/// // A PD controller holding the neutral posture against gravity.
/// let traj = sim
///     .run(0.1, |_t, q, qd, tau| {
///         for i in 0..q.len() {
///             tau[i] = -2.0 * q[i] - 0.1 * qd[i];
///         }
///     })
///     .unwrap();
/// assert_eq!(traj.len(), 101);
/// assert!((sim.time() - 0.1).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Simulator {
    model: Model,
    data: DynamicsData,
    integrator: Integrator,
    dt: f64,
    /// Integrator steps per step of `dt` (≥ 1).
    substeps: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    time: f64,
    tau: Vec<f64>,
}

impl Simulator {
    /// A simulator at t = 0 in the neutral posture at rest. Errors for
    /// dt ≤ 0 or not finite.
    pub fn new(model: Model, kind: IntegratorKind, dt: f64) -> Result<Self> {
        check_positive("simulator time step dt", dt)?;
        let n = model.nq();
        Ok(Self {
            data: DynamicsData::new(&model),
            integrator: Integrator::new(&model, kind),
            dt,
            substeps: 1,
            q: model.neutral().as_slice().to_vec(),
            qd: vec![0.0; n],
            time: 0.0,
            tau: vec![0.0; n],
            model,
        })
    }

    /// Sets the state; errors for wrong lengths, NaN/∞, or a q outside the
    /// joint limits (naming the coordinate).
    pub fn set_state(&mut self, q: &[f64], qd: &[f64]) -> Result<()> {
        let n = self.model.nq();
        check_slice("q", n, q)?;
        check_slice("qd", n, qd)?;
        for (c, &value) in self.model.coordinates().iter().zip(q) {
            if value < c.limits.lower || value > c.limits.upper {
                return Err(invalid(
                    format!("q of coordinate `{}`", c.name),
                    format!(
                        "{value} is outside the limits [{}, {}]",
                        c.limits.lower, c.limits.upper
                    ),
                )
                .into());
            }
        }
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        Ok(())
    }

    /// Passes a PD law's gains to the integrator as its linear feedback
    /// ([`Integrator::set_linear_feedback`]): the implicit step then treats
    /// τ = … − K_p q − K_d q̇ implicitly. Errors name a bad gain.
    pub fn set_linear_feedback(&mut self, kp: &[f64], kd: &[f64]) -> Result<()> {
        self.integrator.set_linear_feedback(kp, kd)
    }

    /// Splits every step of `dt` into `substeps` integrator steps of
    /// dt / substeps (for an explicit scheme above its stable step, see
    /// [`crate::stable_step`]): [`Simulator::step`] holds its torque over
    /// them, [`Simulator::run`] evaluates the controller at every sub-step
    /// and records once per `dt`. Errors for `substeps` = 0.
    pub fn set_substeps(&mut self, substeps: usize) -> Result<()> {
        if substeps == 0 {
            return Err(invalid("simulator sub-steps", "0: at least one is needed").into());
        }
        self.substeps = substeps;
        Ok(())
    }

    /// Integrator steps per step of `dt`.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Sets the clock (s); errors when not finite.
    pub fn set_time(&mut self, time: f64) -> Result<()> {
        hand_check::check_finite_value("simulator time", time)?;
        self.time = time;
        Ok(())
    }

    /// One step of `dt` under the torque `tau` (length nq), held over the
    /// step. Errors (state unchanged) name a wrong length or NaN in `tau`.
    /// With sub-steps ([`Simulator::set_substeps`]) τ is held over all of
    /// them; an error in a later sub-step leaves the state of the earlier ones.
    pub fn step(&mut self, tau: &[f64]) -> Result<()> {
        for _ in 0..self.substeps {
            self.substep(tau)?;
        }
        Ok(())
    }

    /// One integrator step of dt / substeps.
    fn substep(&mut self, tau: &[f64]) -> Result<()> {
        let h = self.dt / self.substeps as f64;
        self.integrator.step(
            &self.model,
            &mut self.data,
            &mut self.q,
            &mut self.qd,
            tau,
            h,
        )?;
        self.time += h;
        Ok(())
    }

    /// Runs for `duration` (rounded to a whole number n ≥ 1 of steps) with
    /// τₖ = controller(tₖ, qₖ, q̇ₖ) (the torque slice starts at zero on
    /// every call; with sub-steps it is called at every sub-step), and records the n + 1 samples k = 0 … n: time, q, q̇,
    /// τ, kinetic and potential energy. The last sample's τ is the
    /// controller's answer at the final state (not applied). Errors for a
    /// duration ≤ 0, not finite, or shorter than dt / 2, and for a torque
    /// with NaN (the trajectory so far is lost).
    pub fn run<F>(&mut self, duration: f64, mut controller: F) -> Result<Trajectory>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        self.try_run(duration, |t, q, qd, tau| {
            controller(t, q, qd, tau);
            Ok::<(), DynamicsError>(())
        })
    }

    /// [`Simulator::run`] with a controller that can fail: its first error
    /// ends the run and is returned (a controller error type `E` takes the
    /// simulator's own errors through `From<DynamicsError>`).
    pub fn try_run<F, E>(
        &mut self,
        duration: f64,
        mut controller: F,
    ) -> std::result::Result<Trajectory, E>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> std::result::Result<(), E>,
        E: From<DynamicsError>,
    {
        check_positive("simulation duration", duration).map_err(DynamicsError::from)?;
        let steps = (duration / self.dt).round();
        if steps < 1.0 {
            return Err(DynamicsError::from(invalid(
                "simulation duration",
                format!(
                    "{duration} s is shorter than half a step (dt = {} s)",
                    self.dt
                ),
            ))
            .into());
        }
        let steps = steps as usize;
        let mut trajectory = Trajectory::with_capacity(&self.model, steps + 1);
        for k in 0..=steps {
            self.tau.iter_mut().for_each(|t| *t = 0.0);
            controller(self.time, &self.q, &self.qd, &mut self.tau)?;
            self.record(&mut trajectory)?;
            if k < steps {
                for sub in 0..self.substeps {
                    if sub > 0 {
                        self.tau.iter_mut().for_each(|t| *t = 0.0);
                        controller(self.time, &self.q, &self.qd, &mut self.tau)?;
                        check_slice("controller torque tau", self.model.nq(), &self.tau)
                            .map_err(DynamicsError::from)?;
                    }
                    let tau = std::mem::take(&mut self.tau);
                    let result = self.substep(&tau);
                    self.tau = tau;
                    result?;
                }
            }
        }
        Ok(trajectory)
    }

    /// Appends the current state, `self.tau` and the energies.
    fn record(&mut self, trajectory: &mut Trajectory) -> Result<()> {
        check_slice("controller torque tau", self.model.nq(), &self.tau)
            .map_err(DynamicsError::from)?;
        let kinetic = kinetic_energy(&self.model, &mut self.data, &self.q, &self.qd)?;
        let potential = potential_energy(&self.model, &mut self.data, &self.q)?;
        trajectory.time.push(self.time);
        trajectory.q.push(self.q.clone());
        trajectory.qd.push(self.qd.clone());
        trajectory.tau.push(self.tau.clone());
        trajectory.kinetic.push(kinetic);
        trajectory.potential.push(potential);
        Ok(())
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The dynamics buffers (last forward dynamics in `qdd`).
    pub fn data(&self) -> &DynamicsData {
        &self.data
    }

    /// The scheme.
    pub fn integrator_kind(&self) -> IntegratorKind {
        self.integrator.kind()
    }

    /// The step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The coordinates q.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The velocities q̇.
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }
}

/// A recorded run: sample k holds the time tₖ, the state (qₖ, q̇ₖ), the
/// torque τₖ applied from tₖ on, the kinetic energy T(qₖ, q̇ₖ) and the
/// potential energy V(qₖ) (J).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Names of the coordinates, the column order of q, q̇ and τ.
    pub coordinates: Vec<String>,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Coordinates per sample.
    pub q: Vec<Vec<f64>>,
    /// Velocities per sample.
    pub qd: Vec<Vec<f64>>,
    /// Torques per sample.
    pub tau: Vec<Vec<f64>>,
    /// Kinetic energy per sample.
    pub kinetic: Vec<f64>,
    /// Potential energy per sample.
    pub potential: Vec<f64>,
}

impl Trajectory {
    /// An empty trajectory for `model`'s coordinates with room for
    /// `samples`.
    pub fn with_capacity(model: &Model, samples: usize) -> Self {
        Self {
            coordinates: model.coordinates().iter().map(|c| c.name.clone()).collect(),
            time: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples),
            qd: Vec::with_capacity(samples),
            tau: Vec::with_capacity(samples),
            kinetic: Vec::with_capacity(samples),
            potential: Vec::with_capacity(samples),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Checks that every series has one entry per sample and every row one
    /// value per coordinate; errors name the series and sample.
    pub fn check(&self) -> Result<()> {
        let n = self.time.len();
        let check = hand_check::check_len;
        check("trajectory q samples", n, self.q.len())?;
        check("trajectory qd samples", n, self.qd.len())?;
        check("trajectory tau samples", n, self.tau.len())?;
        check("trajectory kinetic samples", n, self.kinetic.len())?;
        check("trajectory potential samples", n, self.potential.len())?;
        let width = self.coordinates.len();
        for (series, rows) in [("q", &self.q), ("qd", &self.qd), ("tau", &self.tau)] {
            for (k, row) in rows.iter().enumerate() {
                check(&format!("trajectory {series}[{k}]"), width, row.len())?;
            }
        }
        Ok(())
    }

    /// Writes CSV: the header `time,q_<name>…,qd_<name>…,tau_<name>…,
    /// kinetic,potential`, then one row per sample (values in SI, full
    /// precision).
    pub fn to_csv<W: Write>(&self, mut writer: W) -> Result<()> {
        self.check()?;
        let io = |source: std::io::Error| {
            DynamicsError::Kinematics(KinematicsError::Io {
                what: "trajectory CSV".into(),
                path: "writer".into(),
                source,
            })
        };
        let mut header = String::from("time");
        for prefix in ["q", "qd", "tau"] {
            for name in &self.coordinates {
                header.push_str(&format!(",{prefix}_{name}"));
            }
        }
        header.push_str(",kinetic,potential");
        writeln!(writer, "{header}").map_err(io)?;
        for k in 0..self.len() {
            let mut line = format!("{}", self.time[k]);
            for row in [&self.q[k], &self.qd[k], &self.tau[k]] {
                for v in row {
                    line.push_str(&format!(",{v}"));
                }
            }
            line.push_str(&format!(",{},{}", self.kinetic[k], self.potential[k]));
            writeln!(writer, "{line}").map_err(io)?;
        }
        writer.flush().map_err(io)
    }

    /// A trajectory read back from [`Trajectory::to_csv`]'s output, checked
    /// with [`Trajectory::check`]. `source_name` names the file in errors,
    /// which also give the line (and column) at fault: a header that is not
    /// `time`, then `q_`, `qd_`, `tau_` columns of the same names, then
    /// `kinetic,potential`; a row of another width; a value that is not a
    /// number.
    pub fn from_csv(text: &str, source_name: &str) -> Result<Self> {
        let bad = |line: usize, message: String| {
            DynamicsError::Kinematics(KinematicsError::Parse {
                source_name: source_name.to_string(),
                message: format!("line {line}: {message}"),
            })
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| bad(1, "no header".into()))?;
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        let n = columns.len().saturating_sub(3) / 3;
        let names: Vec<String> = columns
            .get(1..=n)
            .unwrap_or_default()
            .iter()
            .map(|c| c.strip_prefix("q_").unwrap_or(c).to_string())
            .collect();
        let mut expected = vec!["time".to_string()];
        for prefix in ["q", "qd", "tau"] {
            expected.extend(names.iter().map(|name| format!("{prefix}_{name}")));
        }
        expected.extend(["kinetic".to_string(), "potential".to_string()]);
        if columns != expected {
            return Err(bad(
                1,
                format!(
                    "header `{header}` is not `time,q_<name>…,qd_<name>…,tau_<name>…,kinetic,potential`"
                ),
            ));
        }
        let mut trajectory = Self {
            coordinates: names,
            time: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            tau: Vec::new(),
            kinetic: Vec::new(),
            potential: Vec::new(),
        };
        for (index, line) in lines {
            let values = line
                .split(',')
                .enumerate()
                .map(|(column, v)| {
                    v.trim().parse::<f64>().map_err(|_| {
                        bad(
                            index + 1,
                            format!("column {} `{}` is not a number", column + 1, v.trim()),
                        )
                    })
                })
                .collect::<Result<Vec<f64>>>()?;
            if values.len() != expected.len() {
                return Err(bad(
                    index + 1,
                    format!("{} values, the header has {}", values.len(), expected.len()),
                ));
            }
            trajectory.time.push(values[0]);
            trajectory.q.push(values[1..=n].to_vec());
            trajectory.qd.push(values[n + 1..=2 * n].to_vec());
            trajectory.tau.push(values[2 * n + 1..=3 * n].to_vec());
            trajectory.kinetic.push(values[3 * n + 1]);
            trajectory.potential.push(values[3 * n + 2]);
        }
        trajectory.check()?;
        Ok(trajectory)
    }

    /// The trajectory as JSON (the fields of [`Trajectory`]).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| {
            DynamicsError::Kinematics(KinematicsError::Syntax {
                source_name: "trajectory (to JSON)".into(),
                source: Box::new(e),
            })
        })
    }

    /// A trajectory read back from [`Trajectory::to_json`]'s output,
    /// checked with [`Trajectory::check`].
    pub fn from_json(text: &str) -> Result<Self> {
        let trajectory: Self = serde_json::from_str(text).map_err(|e| {
            DynamicsError::Kinematics(KinematicsError::Syntax {
                source_name: "trajectory JSON".into(),
                source: Box::new(e),
            })
        })?;
        trajectory.check()?;
        Ok(trajectory)
    }

    /// Grasp energy E = Σᵢ ∫ τᵢ q̇ᵢ dt over the samples by the trapezoidal
    /// rule ([`trajectory_energy`]), as for measured samples. On a run of
    /// [`Simulator::run`] with a torque that changes between steps it is
    /// first order in dt (the held τₖ is paired with τₖ₊₁ at the interval's
    /// end); [`Trajectory::applied_work`] is the exact work of the held
    /// torques.
    pub fn grasp_energy(&self, model: &Model) -> Result<f64> {
        self.check()?;
        trajectory_energy(model, &self.time, &self.qd, &self.tau)
    }

    /// Work of the torques as [`Simulator::run`] applies them, held over
    /// each step: W = Σₖ τₖ · (qₖ₊₁ − qₖ). Without joint stops and passive
    /// torques it equals the change of T + V up to the integrator's error.
    pub fn applied_work(&self) -> Result<f64> {
        self.check()?;
        Ok(self
            .q
            .windows(2)
            .zip(&self.tau)
            .map(|(q, tau)| {
                tau.iter()
                    .zip(q[1].iter().zip(&q[0]))
                    .map(|(t, (b, a))| t * (b - a))
                    .sum::<f64>()
            })
            .sum())
    }
}
