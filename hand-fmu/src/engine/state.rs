//! A saved FMU state (FMI `FMUstate`) and its byte serialization.

use crate::engine::Mode;
use crate::error::{invalid, Result};

/// Everything that evolves in an instance: mode, time, state, inputs and
/// parameters. Restoring one reproduces the instance bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuState {
    /// The identity of the FMU that saved it ([`crate::Package::identity`]).
    pub fmu: u64,
    /// State-machine mode.
    pub mode: Mode,
    /// Current time (s).
    pub time: f64,
    /// Stop time of the experiment, if defined.
    pub stop_time: Option<f64>,
    /// Coordinates q.
    pub q: Vec<f64>,
    /// Velocities q̇.
    pub qd: Vec<f64>,
    /// Per-coordinate inputs (τ or q_ref).
    pub inputs: Vec<f64>,
    /// Reference velocities q̇_ref (computed torque; zeros otherwise).
    pub qd_ref: Vec<f64>,
    /// Reference accelerations q̈_ref (computed torque; zeros otherwise).
    pub qdd_ref: Vec<f64>,
    /// External fingertip forces, x, y, z per finger (N).
    pub f_ext: Vec<f64>,
    /// Fingertip force set-points, x, y, z per finger (N; zeros without a
    /// controller).
    pub f_ref: Vec<f64>,
    /// Parameter: gravity along z.
    pub gravity_z: f64,
    /// Parameter: damping per coordinate.
    pub damping: Vec<f64>,
    /// Parameter: initial posture.
    pub q0: Vec<f64>,
    /// Parameter: k_p per coordinate.
    pub kp: Vec<f64>,
    /// Parameter: k_d per coordinate.
    pub kd: Vec<f64>,
    /// Parameter: internal step.
    pub step: f64,
}

impl FmuState {
    /// Writes this state into `target`, reusing its buffers: no allocation
    /// when `target` is a state of the same model.
    pub fn copy_into(&self, target: &mut FmuState) {
        // Field by field: a derived clone_from would reallocate the vectors.
        target.fmu = self.fmu;
        target.mode = self.mode;
        target.time = self.time;
        target.stop_time = self.stop_time;
        target.q.clone_from(&self.q);
        target.qd.clone_from(&self.qd);
        target.inputs.clone_from(&self.inputs);
        target.qd_ref.clone_from(&self.qd_ref);
        target.qdd_ref.clone_from(&self.qdd_ref);
        target.f_ext.clone_from(&self.f_ext);
        target.f_ref.clone_from(&self.f_ref);
        target.gravity_z = self.gravity_z;
        target.damping.clone_from(&self.damping);
        target.q0.clone_from(&self.q0);
        target.kp.clone_from(&self.kp);
        target.kd.clone_from(&self.kd);
        target.step = self.step;
    }
}

/// Leading bytes of a serialized state.
const MAGIC: &[u8; 8] = b"DXHFMUS4";

impl FmuState {
    /// Bytes: magic, the FMU's identity (u64 LE), nq and the finger count
    /// nf (u32 LE each), mode (u8),
    /// stop-time flag (u8), then the f64 LE values time, stop, gravity_z,
    /// step, q, q̇, inputs, q̇_ref, q̈_ref, damping, q0, kp, kd (nq each),
    /// F_ext, F_d (3 nf each).
    pub fn serialize(&self) -> Vec<u8> {
        let n = self.q.len();
        let fingers = self.f_ext.len() / 3;
        let mut out = Vec::with_capacity(Self::serialized_len(n, fingers));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&self.fmu.to_le_bytes());
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.extend_from_slice(&(fingers as u32).to_le_bytes());
        out.push(self.mode.to_byte());
        out.push(u8::from(self.stop_time.is_some()));
        let scalars = [
            self.time,
            self.stop_time.unwrap_or(0.0),
            self.gravity_z,
            self.step,
        ];
        for v in scalars
            .iter()
            .chain(&self.q)
            .chain(&self.qd)
            .chain(&self.inputs)
            .chain(&self.qd_ref)
            .chain(&self.qdd_ref)
            .chain(&self.damping)
            .chain(&self.q0)
            .chain(&self.kp)
            .chain(&self.kd)
            .chain(&self.f_ext)
            .chain(&self.f_ref)
        {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Length of [`FmuState::serialize`]'s output for nq coordinates and
    /// nf fingers.
    pub fn serialized_len(nq: usize, fingers: usize) -> usize {
        MAGIC.len() + 8 + 8 + 2 + 8 * (4 + 9 * nq + 6 * fingers)
    }

    /// The serialized length of this state.
    pub fn byte_len(&self) -> usize {
        Self::serialized_len(self.q.len(), self.f_ext.len() / 3)
    }

    /// The state of [`FmuState::serialize`]'s bytes; errors for a wrong
    /// magic, a state saved by another FMU (identity other than `fmu`),
    /// a wrong length, coordinate count (`nq` expected), finger count
    /// (`fingers` expected) or mode byte.
    pub fn deserialize(bytes: &[u8], fmu: u64, nq: usize, fingers: usize) -> Result<Self> {
        let what = "serialized FMU state";
        let header = MAGIC.len() + 18;
        if bytes.len() < header || &bytes[..MAGIC.len()] != MAGIC {
            return Err(invalid(what, "not a dexhand FMU state (bad magic)").into());
        }
        let mut id = [0u8; 8];
        id.copy_from_slice(&bytes[8..16]);
        let saved_by = u64::from_le_bytes(id);
        if saved_by != fmu {
            return Err(another_fmu(what, saved_by, fmu));
        }
        let count = |at: usize| {
            let mut b = [0u8; 4];
            b.copy_from_slice(&bytes[at..at + 4]);
            u32::from_le_bytes(b) as usize
        };
        let (n, nf) = (count(16), count(20));
        if n != nq || nf != fingers {
            return Err(invalid(
                what,
                format!(
                    "saved for {n} coordinates and {nf} fingers, this model has {nq} and {fingers}"
                ),
            )
            .into());
        }
        if bytes.len() != Self::serialized_len(n, nf) {
            return Err(invalid(
                what,
                format!(
                    "{} bytes, expected {}",
                    bytes.len(),
                    Self::serialized_len(n, nf)
                ),
            )
            .into());
        }
        let mode = Mode::from_byte(bytes[24])
            .ok_or_else(|| invalid(what, format!("unknown mode byte {}", bytes[24])))?;
        let has_stop = bytes[25] != 0;
        let mut values = bytes[header..].chunks_exact(8).map(|c| {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            f64::from_le_bytes(b)
        });
        let mut next = || values.next().unwrap_or(f64::NAN);
        let time = next();
        let stop = next();
        let gravity_z = next();
        let step = next();
        let mut vector = |len: usize| (0..len).map(|_| next()).collect::<Vec<f64>>();
        let q = vector(n);
        let qd = vector(n);
        let inputs = vector(n);
        let qd_ref = vector(n);
        let qdd_ref = vector(n);
        let damping = vector(n);
        let q0 = vector(n);
        let kp = vector(n);
        let kd = vector(n);
        let f_ext = vector(3 * nf);
        let f_ref = vector(3 * nf);
        Ok(Self {
            fmu,
            mode,
            time,
            stop_time: has_stop.then_some(stop),
            q,
            qd,
            inputs,
            qd_ref,
            qdd_ref,
            f_ext,
            f_ref,
            gravity_z,
            damping,
            q0,
            kp,
            kd,
            step,
        })
    }
}

/// The error for a state that FMU `saved_by` saved, given to FMU `this`.
pub(crate) fn another_fmu(what: &str, saved_by: u64, this: u64) -> crate::FmuError {
    invalid(
        what,
        format!(
            "saved by another FMU (identity {saved_by:016x}; this FMU's model and settings \
             are {this:016x}): a state restores only into the FMU that saved it"
        ),
    )
    .into()
}
