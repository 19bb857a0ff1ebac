//! The scalar PID step shared by the joint [`crate::Pid`] and the motor
//! current loop of [`crate::current_feedback::CurrentFeedbackGrasp`]: one
//! copy of the law (clamped integral, conditional integration under output
//! saturation, first-order filtered derivative, clamped output).

/// Gains and limits of one scalar PID channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScalarPidGains {
    /// Proportional gain K_p.
    pub kp: f64,
    /// Integral gain K_i.
    pub ki: f64,
    /// Derivative gain K_d.
    pub kd: f64,
    /// Bound I_max of the integral state, |I| ≤ I_max (≥ 0 or +∞).
    pub integral_limit: f64,
    /// Bound u_max of the output, |u| ≤ u_max (> 0 or +∞).
    pub output_limit: f64,
}

/// State of one scalar PID channel: the integral I and the filtered error
/// rate ė_f.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ScalarPidState {
    /// Integral of the error I.
    pub integral: f64,
    /// Filtered error rate ė_f.
    pub filtered_rate: f64,
}

/// The blend 1 − e^{−Δt/T_f} of the exact first-order filter step for a
/// rate held over Δt; 1 on the first call or without a filter (T_f = 0).
#[inline]
pub(crate) fn derivative_blend(first: bool, dt: f64, time_constant: f64) -> f64 {
    if first || time_constant == 0.0 {
        1.0
    } else {
        -(-dt / time_constant).exp_m1()
    }
}

/// One PID step over Δt with error e, error rate ė, a bias b added to the
/// output (gravity, feed-forward) and the filter `blend`
/// ([`derivative_blend`]):
///
/// ė_f ← ė_f + blend (ė − ė_f),
/// I' = clamp(I + Δt e, −I_max, I_max),
/// u = clamp(b + K_p e + K_d ė_f + K_i I, −u_max, u_max),
///
/// where I ← I' unless b + K_p e + K_d ė_f + K_i I' is saturated beyond
/// ±u_max in the direction of e (conditional integration). Returns u.
#[inline]
pub(crate) fn pid_step(
    gains: &ScalarPidGains,
    state: &mut ScalarPidState,
    bias: f64,
    error: f64,
    rate: f64,
    dt: f64,
    blend: f64,
) -> f64 {
    state.filtered_rate += blend * (rate - state.filtered_rate);
    let limit = gains.integral_limit;
    let integral = (state.integral + dt * error).clamp(-limit, limit);
    let unsaturated = bias + gains.kp * error + gains.kd * state.filtered_rate;
    let with_integral = unsaturated + gains.ki * integral;
    let max = gains.output_limit;
    let pushes_further =
        (with_integral > max && error > 0.0) || (with_integral < -max && error < 0.0);
    if !pushes_further {
        state.integral = integral;
    }
    (unsaturated + gains.ki * state.integral).clamp(-max, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_winds_only_when_not_saturated_in_the_error_direction() {
        let gains = ScalarPidGains {
            kp: 1.0,
            ki: 10.0,
            kd: 0.0,
            integral_limit: f64::INFINITY,
            output_limit: 2.0,
        };
        let mut s = ScalarPidState::default();
        // 1 + 10 · 0.05 = 1.5 < 2: integrates.
        let u = pid_step(&gains, &mut s, 0.0, 1.0, 0.0, 0.05, 1.0);
        assert!((u - 1.5).abs() < 1e-15 && (s.integral - 0.05).abs() < 1e-15);
        // 1 + 10 · 0.15 = 2.5 > 2 with e > 0: I held at 0.05, u = 1.5.
        let u = pid_step(&gains, &mut s, 0.0, 1.0, 0.0, 0.1, 1.0);
        assert!((u - 1.5).abs() < 1e-15);
        // A bias beyond the limit clamps the output.
        let mut t = ScalarPidState::default();
        assert_eq!(pid_step(&gains, &mut t, 5.0, 0.0, 0.0, 0.01, 1.0), 2.0);
        assert!((s.integral - 0.05).abs() < 1e-15);
        // A negative error unwinds at once.
        pid_step(&gains, &mut s, 0.0, -1.0, 0.0, 0.01, 1.0);
        assert!((s.integral - 0.04).abs() < 1e-15);
    }
}
