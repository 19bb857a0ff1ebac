//! Minimum-jerk trajectories: the rest-to-rest quintic and the quintic
//! spline through via points at fixed times.

use nalgebra::DMatrix;

use super::polynomial::{self, Poly};
use crate::error::{check_len, check_slice, invalid, ControlError, Result};

/// A minimum-jerk trajectory x(t) ∈ ℝᵈ through waypoints x₀ … x_N at fixed
/// knot times t₀ < … < t_N: the path that minimises ∫ ‖x⃛(t)‖² dt with
/// those positions at those times and the given velocities and
/// accelerations at both ends.
///
/// On each segment `[t_k, t_{k+1}]` the path is a quintic in τ = t − t_k
/// (the Euler–Lagrange equation of the cost is x⁽⁶⁾ = 0); position,
/// velocity, acceleration, jerk and snap are continuous at interior knots
/// (C⁴, the natural conditions of a free interior state). With one segment
/// from rest to rest it is the classic
/// x(s) = x₀ + (x₁ − x₀)(10 s³ − 15 s⁴ + 6 s⁵), s = (t − t₀)/T.
///
/// The 6N coefficients per dimension solve one linear system whose matrix
/// depends only on the knot times: it is LU-factored once and solved for
/// every dimension. Each dimension is independent (d = nq for a joint-space
/// path, 3 for a fingertip).
///
/// ```
/// use hand_control::trajectory::MinimumJerk;
///
/// // 0.3 rad in 0.5 s from rest to rest.
/// let traj = MinimumJerk::rest_to_rest(&[0.0], &[0.3], 0.0, 0.5)?;
/// let (mut x, mut v, mut a) = ([0.0], [0.0], [0.0]);
/// traj.sample(0.25, &mut x, &mut v, &mut a)?;
/// assert!((x[0] - 0.15).abs() < 1e-12);
/// assert!((v[0] - 15.0 / 8.0 * 0.3 / 0.5).abs() < 1e-12); // peak speed
///
/// // Through a via point at fixed times, from rest to rest.
/// let spline = MinimumJerk::through_waypoints(&[0.0, 0.4, 1.0], &[[0.0], [0.5], [0.2]])?;
/// spline.sample(0.4, &mut x, &mut v, &mut a)?;
/// assert!((x[0] - 0.5).abs() < 1e-12);
/// # Ok::<(), hand_control::ControlError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MinimumJerk {
    dimension: usize,
    /// Knot times t₀ < … < t_N.
    times: Vec<f64>,
    /// Coefficients in τ = t − t_k (seconds) of segment k, dimension i at
    /// `k * dimension + i`.
    coefficients: Vec<Poly>,
}

/// Position, velocity and acceleration prescribed at one end of a
/// trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndState<'a> {
    /// Velocity ẋ at the end (length d).
    pub velocity: &'a [f64],
    /// Acceleration ẍ at the end (length d).
    pub acceleration: &'a [f64],
}

impl MinimumJerk {
    /// The rest-to-rest quintic from `start` at `t0` to `goal` at
    /// `t0 + duration`: x(s) = x₀ + (x₁ − x₀)(10 s³ − 15 s⁴ + 6 s⁵),
    /// s = (t − t₀)/T; peak speed 15/8 · |x₁ − x₀|/T at s = ½, peak
    /// acceleration 10/√3 · |x₁ − x₀|/T² at s = ½ ∓ √3/6.
    pub fn rest_to_rest(start: &[f64], goal: &[f64], t0: f64, duration: f64) -> Result<Self> {
        crate::error::check_positive("trajectory duration", duration)?;
        let times = [t0, t0 + duration];
        validate(&times, &[start, goal])?;
        let coefficients = start
            .iter()
            .zip(goal)
            .map(|(&x0, &x1)| {
                let d = x1 - x0;
                let t = duration;
                [
                    x0,
                    0.0,
                    0.0,
                    10.0 * d / t.powi(3),
                    -15.0 * d / t.powi(4),
                    6.0 * d / t.powi(5),
                ]
            })
            .collect();
        Ok(Self {
            dimension: start.len(),
            times: times.to_vec(),
            coefficients,
        })
    }

    /// The minimum-jerk spline through `waypoints[k]` at `times[k]`, at rest
    /// (zero velocity and acceleration) at both ends.
    ///
    /// Errors name the item: `time k` (not finite, or not after time k − 1),
    /// `waypoint k` (length differs from waypoint 0), `waypoint k[i]` (not
    /// finite); fewer than two waypoints or lengths of `times` and
    /// `waypoints` that differ are refused too.
    pub fn through_waypoints<W: AsRef<[f64]>>(times: &[f64], waypoints: &[W]) -> Result<Self> {
        let d = waypoints.first().map_or(0, |w| w.as_ref().len());
        let zeros = vec![0.0; d];
        let rest = EndState {
            velocity: &zeros,
            acceleration: &zeros,
        };
        Self::with_end_states(times, waypoints, rest, rest)
    }

    /// The minimum-jerk spline through `waypoints[k]` at `times[k]` that
    /// leaves `waypoints[0]` with velocity `start_velocity` and reaches the
    /// last waypoint with `end_velocity`, with zero acceleration at both
    /// ends.
    pub fn with_end_velocities<W: AsRef<[f64]>>(
        times: &[f64],
        waypoints: &[W],
        start_velocity: &[f64],
        end_velocity: &[f64],
    ) -> Result<Self> {
        let zeros = vec![0.0; start_velocity.len()];
        Self::with_end_states(
            times,
            waypoints,
            EndState {
                velocity: start_velocity,
                acceleration: &zeros,
            },
            EndState {
                velocity: end_velocity,
                acceleration: &zeros,
            },
        )
    }

    /// The minimum-jerk spline through `waypoints[k]` at `times[k]` with the
    /// given velocity and acceleration at the first and last waypoint.
    ///
    /// The unknowns are the six coefficients of each of the N segments, in
    /// the normalised variable s = τ/h_k; the 6N equations are the two
    /// positions of each segment, the start and end velocity and
    /// acceleration, and continuity of the 1st to 4th derivative at each
    /// interior knot. The matrix depends only on the times; it is factored
    /// once and solved with one right-hand side per dimension.
    pub fn with_end_states<W: AsRef<[f64]>>(
        times: &[f64],
        waypoints: &[W],
        start: EndState<'_>,
        end: EndState<'_>,
    ) -> Result<Self> {
        let points: Vec<&[f64]> = waypoints.iter().map(AsRef::as_ref).collect();
        validate(times, &points)?;
        let d = points[0].len();
        check_slice("start velocity", d, start.velocity)?;
        check_slice("start acceleration", d, start.acceleration)?;
        check_slice("end velocity", d, end.velocity)?;
        check_slice("end acceleration", d, end.acceleration)?;

        let n = times.len() - 1;
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let matrix = spline_matrix(&h);
        let mut rhs = DMatrix::<f64>::zeros(6 * n, d);
        for i in 0..d {
            let mut row = 0;
            for k in 0..n {
                rhs[(row, i)] = points[k][i];
                rhs[(row + 1, i)] = points[k + 1][i];
                row += 2;
            }
            rhs[(row, i)] = h[0] * start.velocity[i];
            rhs[(row + 1, i)] = h[0] * h[0] * start.acceleration[i];
            rhs[(row + 2, i)] = h[n - 1] * end.velocity[i];
            rhs[(row + 3, i)] = h[n - 1] * h[n - 1] * end.acceleration[i];
        }
        let solution = matrix.lu().solve(&rhs).ok_or_else(|| {
            ControlError::Infeasible(
                "the minimum-jerk spline system is singular for these knot times".into(),
            )
        })?;
        let mut coefficients = Vec::with_capacity(n * d);
        for (k, &hk) in h.iter().enumerate() {
            for i in 0..d {
                let mut c = [0.0; 6];
                for (m, cm) in c.iter_mut().enumerate() {
                    *cm = solution[(6 * k + m, i)] / hk.powi(m as i32);
                }
                coefficients.push(c);
            }
        }
        if let Some(bad) = coefficients
            .iter()
            .position(|c| c.iter().any(|v| !v.is_finite()))
        {
            return Err(ControlError::Infeasible(format!(
                "the minimum-jerk spline of segment {} is not finite (knot times too uneven)",
                bad / d
            )));
        }
        Ok(Self {
            dimension: d,
            times: times.to_vec(),
            coefficients,
        })
    }

    /// Dimension d of x.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Total duration t_N − t₀ (s).
    pub fn duration(&self) -> f64 {
        self.end_time() - self.start_time()
    }

    /// The first knot time t₀ (s).
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// The last knot time t_N (s).
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The knot times t₀ … t_N.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Number of segments N.
    pub fn segment_count(&self) -> usize {
        self.times.len() - 1
    }

    /// The coefficients `[c₀, …, c₅]` of x_i(t) = Σ c_m (t − t_k)ᵐ on
    /// segment k; `None` when `segment` or `dimension` is out of range.
    pub fn coefficients(&self, segment: usize, dimension: usize) -> Option<[f64; 6]> {
        if segment < self.segment_count() && dimension < self.dimension {
            Some(self.coefficients[segment * self.dimension + dimension])
        } else {
            None
        }
    }

    /// Position x(t), velocity ẋ(t) and acceleration ẍ(t) into the caller's
    /// slices (each of length d), without allocating. Times before t₀ or
    /// after t_N are clamped to the end states (at rest for a rest-to-rest
    /// trajectory).
    pub fn sample(
        &self,
        t: f64,
        position: &mut [f64],
        velocity: &mut [f64],
        acceleration: &mut [f64],
    ) -> Result<()> {
        check_len("trajectory position", self.dimension, position.len())?;
        check_len("trajectory velocity", self.dimension, velocity.len())?;
        check_len(
            "trajectory acceleration",
            self.dimension,
            acceleration.len(),
        )?;
        let (segment, tau) = self.locate(t)?;
        let rows = &self.coefficients[segment * self.dimension..(segment + 1) * self.dimension];
        for (i, c) in rows.iter().enumerate() {
            let [_, c1, c2, c3, c4, c5] = *c;
            position[i] = polynomial::eval(c, tau);
            velocity[i] =
                c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)));
            acceleration[i] = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5));
        }
        Ok(())
    }

    /// The `order`-th time derivative of x at t (0 = position, 3 = jerk,
    /// 4 = snap; orders above 5 are 0) into `out` (length d), without
    /// allocating; t is clamped into [t₀, t_N], and on a knot the segment
    /// that starts there is used (the last one at t_N).
    pub fn derivative(&self, t: f64, order: usize, out: &mut [f64]) -> Result<()> {
        check_len("trajectory derivative", self.dimension, out.len())?;
        let (segment, tau) = self.locate(t)?;
        self.segment_derivative(segment, tau, order, out);
        Ok(())
    }

    /// The `order`-th derivative of segment `segment` at local time τ
    /// (which may be the segment's end, to read left limits at a knot).
    pub(crate) fn segment_derivative(
        &self,
        segment: usize,
        tau: f64,
        order: usize,
        out: &mut [f64],
    ) {
        let rows = &self.coefficients[segment * self.dimension..(segment + 1) * self.dimension];
        for (o, c) in out.iter_mut().zip(rows) {
            *o = if order > 5 {
                0.0
            } else {
                polynomial::eval(&polynomial::nth_derivative(c, order), tau)
            };
        }
    }

    /// The jerk cost J = Σᵢ ∫ x⃛ᵢ(t)² dt over [t₀, t_N], exactly from the
    /// coefficients (x⃛ is a quadratic on each segment).
    pub fn jerk_cost(&self) -> f64 {
        self.jerk_costs().iter().sum()
    }

    /// Per dimension, Jᵢ = ∫ x⃛ᵢ(t)² dt over [t₀, t_N], exactly.
    pub fn jerk_costs(&self) -> Vec<f64> {
        let mut costs = vec![0.0; self.dimension];
        for (index, c) in self.coefficients.iter().enumerate() {
            let h = self.segment_length(index / self.dimension);
            costs[index % self.dimension] +=
                polynomial::integral_of_square(&polynomial::nth_derivative(c, 3), h);
        }
        costs
    }

    /// Length h_k = t_{k+1} − t_k of segment k.
    pub(crate) fn segment_length(&self, segment: usize) -> f64 {
        self.times[segment + 1] - self.times[segment]
    }

    /// The coefficient rows of segment k (one per dimension).
    pub(crate) fn segment(&self, segment: usize) -> &[Poly] {
        &self.coefficients[segment * self.dimension..(segment + 1) * self.dimension]
    }

    /// The segment holding t (clamped into [t₀, t_N]) and τ = t − t_k.
    fn locate(&self, t: f64) -> Result<(usize, f64)> {
        if t.is_nan() {
            return Err(invalid("trajectory sample time", "NaN is not a time").into());
        }
        let t = t.clamp(self.start_time(), self.end_time());
        let segment = self
            .times
            .partition_point(|&tk| tk <= t)
            .saturating_sub(1)
            .min(self.segment_count() - 1);
        Ok((segment, t - self.times[segment]))
    }
}

/// Times finite and strictly increasing, at least two waypoints, one per
/// time, all of the first waypoint's dimension (≥ 1) and finite.
fn validate(times: &[f64], waypoints: &[&[f64]]) -> Result<()> {
    if waypoints.len() < 2 {
        return Err(invalid(
            "trajectory waypoints",
            format!("{} given, at least 2 needed", waypoints.len()),
        )
        .into());
    }
    check_len("trajectory times", waypoints.len(), times.len())?;
    for (k, &t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(invalid(format!("time {k}"), format!("{t} is not finite")).into());
        }
        if k > 0 && t <= times[k - 1] {
            return Err(invalid(
                format!("time {k}"),
                format!("{t} is not after time {} = {}", k - 1, times[k - 1]),
            )
            .into());
        }
    }
    let d = waypoints[0].len();
    if d == 0 {
        return Err(invalid("waypoint 0", "has no entries (dimension 0)").into());
    }
    for (k, w) in waypoints.iter().enumerate() {
        check_slice(&format!("waypoint {k}"), d, w)?;
    }
    Ok(())
}

/// The 6N × 6N matrix of the spline conditions for segment lengths `h`, in
/// the normalised variable s = τ/h_k (column 6k + m is the coefficient of
/// sᵐ on segment k). Rows: x_k(0), x_k(1) per segment; start velocity and
/// acceleration; end velocity and acceleration; then, per interior knot
/// and r = 1…4, x_{k−1}⁽ʳ⁾(1) − (h_{k−1}/h_k)ʳ x_k⁽ʳ⁾(0) = 0 (the r-th
/// time derivative scaled by h_{k−1}ʳ).
fn spline_matrix(h: &[f64]) -> DMatrix<f64> {
    let n = h.len();
    let mut a = DMatrix::<f64>::zeros(6 * n, 6 * n);
    // d^r/ds^r sᵐ at s = 1: m!/(m−r)!.
    let falling = |m: usize, r: usize| -> f64 { (0..r).map(|j| (m - j) as f64).product() };
    let mut row = 0;
    for k in 0..n {
        a[(row, 6 * k)] = 1.0;
        for m in 0..6 {
            a[(row + 1, 6 * k + m)] = 1.0;
        }
        row += 2;
    }
    a[(row, 1)] = 1.0;
    a[(row + 1, 2)] = 2.0;
    let last = 6 * (n - 1);
    for m in 1..6 {
        a[(row + 2, last + m)] = m as f64;
        a[(row + 3, last + m)] = falling(m, 2);
    }
    row += 4;
    for k in 1..n {
        let ratio = h[k - 1] / h[k];
        for r in 1..=4 {
            for m in r..6 {
                a[(row, 6 * (k - 1) + m)] = falling(m, r);
            }
            a[(row, 6 * k + r)] = -ratio.powi(r as i32) * falling(r, r);
            row += 1;
        }
    }
    a
}
