//! A saved FMU state (FMI `FMUstate`) and its byte serialization.

use crate::engine::Mode;
use crate::error::{invalid, Result};

/// Everything that evolves in an instance: mode, time, state, inputs and
/// parameters. Restoring one reproduces the instance bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuState {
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
    /// Inputs (τ or q_ref).
    pub inputs: Vec<f64>,
    /// Parameter: gravity along z.
    pub gravity_z: f64,
    /// Parameter: damping per coordinate.
    pub damping: Vec<f64>,
    /// Parameter: initial posture.
    pub q0: Vec<f64>,
    /// Parameter: k_p.
    pub kp: f64,
    /// Parameter: k_d.
    pub kd: f64,
    /// Parameter: internal step.
    pub step: f64,
}

/// Leading bytes of a serialized state.
const MAGIC: &[u8; 8] = b"DXHFMUS1";

impl FmuState {
    /// Bytes: magic, nq (u32 LE), mode (u8), stop-time flag (u8), then the
    /// f64 LE values time, stop, gravity_z, kp, kd, step, q, q̇, inputs,
    /// damping, q0.
    pub fn serialize(&self) -> Vec<u8> {
        let n = self.q.len();
        let mut out = Vec::with_capacity(Self::serialized_len(n));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.push(self.mode.to_byte());
        out.push(u8::from(self.stop_time.is_some()));
        let scalars = [
            self.time,
            self.stop_time.unwrap_or(0.0),
            self.gravity_z,
            self.kp,
            self.kd,
            self.step,
        ];
        for v in scalars
            .iter()
            .chain(&self.q)
            .chain(&self.qd)
            .chain(&self.inputs)
            .chain(&self.damping)
            .chain(&self.q0)
        {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Length of [`FmuState::serialize`]'s output for nq coordinates.
    pub fn serialized_len(nq: usize) -> usize {
        MAGIC.len() + 4 + 2 + 8 * (6 + 5 * nq)
    }

    /// The state of [`FmuState::serialize`]'s bytes; errors for a wrong
    /// magic, length, coordinate count (`nq` expected) or mode byte.
    pub fn deserialize(bytes: &[u8], nq: usize) -> Result<Self> {
        let what = "serialized FMU state";
        if bytes.len() < MAGIC.len() + 6 || &bytes[..MAGIC.len()] != MAGIC {
            return Err(invalid(what, "not a dexhand FMU state (bad magic)"));
        }
        let mut n_bytes = [0u8; 4];
        n_bytes.copy_from_slice(&bytes[8..12]);
        let n = u32::from_le_bytes(n_bytes) as usize;
        if n != nq {
            return Err(invalid(
                what,
                format!("saved for {n} coordinates, this model has {nq}"),
            ));
        }
        if bytes.len() != Self::serialized_len(n) {
            return Err(invalid(
                what,
                format!(
                    "{} bytes, expected {}",
                    bytes.len(),
                    Self::serialized_len(n)
                ),
            ));
        }
        let mode = Mode::from_byte(bytes[12])
            .ok_or_else(|| invalid(what, format!("unknown mode byte {}", bytes[12])))?;
        let has_stop = bytes[13] != 0;
        let mut values = bytes[14..].chunks_exact(8).map(|c| {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            f64::from_le_bytes(b)
        });
        let mut next = || values.next().unwrap_or(f64::NAN);
        let time = next();
        let stop = next();
        let gravity_z = next();
        let kp = next();
        let kd = next();
        let step = next();
        let mut vector = || (0..n).map(|_| next()).collect::<Vec<f64>>();
        let q = vector();
        let qd = vector();
        let inputs = vector();
        let damping = vector();
        let q0 = vector();
        Ok(Self {
            mode,
            time,
            stop_time: has_stop.then_some(stop),
            q,
            qd,
            inputs,
            gravity_z,
            damping,
            q0,
            kp,
            kd,
            step,
        })
    }
}
