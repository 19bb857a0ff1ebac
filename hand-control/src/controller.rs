//! The controller interface: a law that maps the model, the measured state
//! and a [`Reference`] to joint torques in a caller's buffer.

use hand_dynamics::DynamicsData;
use hand_kinematics::Model;

use crate::error::{check_len, check_slice, invalid, Result};
use crate::reference::Reference;

/// The measured state a controller sees at one control instant: the time t
/// (s), the independent coordinates q and their velocities q̇ (length nq).
#[derive(Debug, Clone, Copy)]
pub struct State<'a> {
    /// Time t (s).
    pub time: f64,
    /// Coordinates q (rad or m).
    pub q: &'a [f64],
    /// Velocities q̇ (rad/s or m/s).
    pub qd: &'a [f64],
}

impl<'a> State<'a> {
    /// The state (t, q, q̇).
    pub fn new(time: f64, q: &'a [f64], qd: &'a [f64]) -> Self {
        Self { time, q, qd }
    }
}

/// A control law τ = u(model, t, q, q̇, reference).
///
/// [`Controller::torque`] writes the nq joint torques (N·m or N) into `tau`
/// and allocates nothing; gains are validated when the controller is built.
/// The caller owns the [`DynamicsData`] (shared with its simulator or FMU),
/// so a controller's own buffers hold only what its law needs.
///
/// Stateful laws (the PID's integral and derivative filter, the adaptive
/// weights of the RBF controller) advance their state by the time elapsed
/// since the previous call; a call at the same time returns the same torque
/// and leaves the state as it was, so a controller may be evaluated again at
/// one instant (an FMU's output update). A time earlier than the previous
/// call is an error until [`Controller::reset`].
///
/// ```
/// use hand_control::{Controller, Pid, Reference, State};
/// use hand_dynamics::DynamicsData;
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let mut data = DynamicsData::new(&model);
/// let mut pd = Pid::pd_gravity(&model, &[0.5; 4], &[0.01; 4]).unwrap();
/// let mut reference = Reference::new(&model);
/// reference.q.copy_from_slice(&[0.0, 0.4, 0.3, 0.2]);
/// let (q, qd) = ([0.0, 0.3, 0.3, 0.2], [0.0; 4]);
/// let mut tau = [0.0; 4];
/// pd.torque(&model, &mut data, &State::new(0.0, &q, &qd), &reference, &mut tau)
///     .unwrap();
/// let g = hand_dynamics::gravity(&model, &mut data, &q).unwrap();
/// assert!((tau[1] - (0.5 * 0.1 + g[1])).abs() < 1e-12);
/// ```
pub trait Controller {
    /// Writes the torque τ of the law at `state` into `tau` (length nq).
    ///
    /// Errors name the bad input: a state or reference of the wrong length
    /// or not finite, a model with another number of coordinates than the
    /// controller was built for, a time earlier than the previous call, or a
    /// failed dynamics computation (a singular task Jacobian, say).
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()>;

    /// Forgets the internal state (integrals, filters, adapted weights).
    fn reset(&mut self) {}

    /// A short name of the law (`pid`, `computed-torque`, …).
    fn name(&self) -> &'static str;
}

/// The time a stateful law advances by at `time`: 0 on the first call
/// (`last` = None), t − t_last after it; an error naming `what` when the
/// time went back (the caller must reset the law first).
pub(crate) fn elapsed(what: &str, last: Option<f64>, time: f64) -> Result<f64> {
    match last {
        None => Ok(0.0),
        Some(last) if time >= last => Ok(time - last),
        Some(last) => Err(invalid(
            format!("{what} time"),
            format!("{time} is earlier than the previous call at {last}; reset it first"),
        )
        .into()),
    }
}

/// Checks the common inputs of [`Controller::torque`]: the controller was
/// built for `nq` coordinates, the model has `nq`, q and q̇ are finite of
/// length nq, `tau` has length nq and the reference is finite and sized for
/// the model.
/// The passing test is a few compares; errors are built out of line.
#[inline]
pub(crate) fn check_call(
    controller: &str,
    nq: usize,
    model: &Model,
    state: &State<'_>,
    reference: &Reference,
    tau: &[f64],
) -> Result<()> {
    let sizes_ok = model.nq() == nq
        && state.q.len() == nq
        && state.qd.len() == nq
        && tau.len() == nq
        && reference.fits(model);
    let finite = state.time.is_finite()
        && state.q.iter().all(|v| v.is_finite())
        && state.qd.iter().all(|v| v.is_finite())
        && reference.is_finite();
    if sizes_ok && finite {
        return Ok(());
    }
    report_bad_call(controller, nq, model, state, reference, tau)
}

#[cold]
#[inline(never)]
fn report_bad_call(
    controller: &str,
    nq: usize,
    model: &Model,
    state: &State<'_>,
    reference: &Reference,
    tau: &[f64],
) -> Result<()> {
    if model.nq() != nq {
        return Err(invalid(
            format!(
                "model `{}` given to the {controller} controller",
                model.name
            ),
            format!(
                "it has {} coordinates; the controller was built for {nq}",
                model.nq()
            ),
        )
        .into());
    }
    if !state.time.is_finite() {
        return Err(invalid("state time", format!("{} is not finite", state.time)).into());
    }
    check_slice("state q", nq, state.q)?;
    check_slice("state qd", nq, state.qd)?;
    check_len("torque buffer tau", nq, tau.len())?;
    reference.check(model)
}
