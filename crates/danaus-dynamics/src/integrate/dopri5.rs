//! Adaptive Dormand-Prince 5(4) in Munthe-Kaas form, with step-size control and dense
//! output.
//!
//! The tableau is RK5(4)7M of Dormand & Prince (1980, J. Comput. Appl. Math. 6, 19-26),
//! applied to the algebra coordinates of [`super::rk`]: seven stages, FSAL (the last stage
//! is evaluated at the new state, and its raw right-hand-side value is the first stage of
//! the next step, where `u = 0` and `J_r^{-1} = I`). The continuous extension is the
//! fourth-order one of Shampine (1986) as given by Hairer, Norsett & Wanner (1993,
//! sec. II.6), evaluated on `u(theta)` and mapped by `R_0 exp(u(theta))`.

use super::fixed::finish;
use super::options::{IntegratorOptions, Observer, Stats};
use super::rk::{MAX_STAGE_ANGLE, check_state, combine, dexp_inv, eval_checked, stages};
use super::{IntegrationError, LieOde, State, Tangent};

/// Nodes `c` of Dormand-Prince RK5(4)7M.
pub const DP5_C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
/// Coefficients `a_ij` of Dormand-Prince RK5(4)7M (the last row equals [`DP5_B`]: FSAL).
pub const DP5_A: [[f64; 7]; 7] = [
    [0.0; 7],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
];
/// Weights `b` of the fifth-order solution (propagated, "local extrapolation").
pub const DP5_B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Weights `b_hat` of the embedded fourth-order solution.
pub const DP5_B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];
/// The error weights `b - b_hat`.
pub const DP5_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Coefficients of the fourth-order continuous extension (Hairer, Norsett & Wanner 1993,
/// after Shampine 1986): the `theta^2 (1 - theta)^2` term is `h sum_i d_i k_i`.
pub const DP5_DENSE_D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The result of one Dormand-Prince step.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Step<const K: usize, const M: usize> {
    /// The fifth-order solution at `t + h`.
    pub state: State<K, M>,
    /// The local error estimate: the difference of the fifth- and fourth-order increments
    /// in algebra coordinates, `h sum_i (b_i - b_hat_i) k_i`.
    pub error: Tangent<K, M>,
}

/// One step of Dormand-Prince 5(4) in Munthe-Kaas form with a given `h` (no error
/// control): seven right-hand-side evaluations.
///
/// # Errors
/// [`IntegrationError::StepTooLarge`] if a stage turns an attitude by `pi` or more; the
/// right-hand side's error ([`IntegrationError::Rhs`]) or [`IntegrationError::NonFinite`]
/// otherwise.
pub fn dopri5_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t: f64,
    y: &State<K, M>,
    h: f64,
    stats: &mut Stats,
) -> Result<Dopri5Step<K, M>, IntegrationError> {
    // The last stage only feeds the error estimate here; it is evaluated for it.
    let st = stages(ode, t, y, h, &DP5_A, &DP5_C, None, stats)?
        .map_err(|angle| IntegrationError::StepTooLarge { t, h, angle })?;
    let u = combine(h, &DP5_B, &st.k);
    Ok(Dopri5Step {
        state: finish(t, h, y, &u)?,
        error: combine(h, &DP5_E, &st.k),
    })
}

/// The continuous extension over one accepted step, in algebra coordinates:
/// `u(theta) = theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) r4)))`.
struct Dense<const K: usize, const M: usize> {
    t: f64,
    h: f64,
    y0: State<K, M>,
    r: [Tangent<K, M>; 4],
}

impl<const K: usize, const M: usize> Dense<K, M> {
    fn new(t: f64, h: f64, y0: &State<K, M>, u1: &Tangent<K, M>, k: &[Tangent<K, M>; 7]) -> Self {
        let r1 = *u1;
        let mut r2 = k[0] * h;
        r2.axpy(-1.0, u1);
        let mut r3 = *u1;
        r3.axpy(-h, &k[6]);
        r3.axpy(-1.0, &r2);
        let r4 = combine(h, &DP5_DENSE_D, k);
        Self {
            t,
            h,
            y0: *y0,
            r: [r1, r2, r3, r4],
        }
    }

    /// The interpolated state at time `s` in `[t, t + h]`.
    fn at(&self, s: f64) -> State<K, M> {
        let theta = (s - self.t) / self.h;
        let theta1 = 1.0 - theta;
        let mut u = self.r[3] * theta1;
        u.axpy(1.0, &self.r[2]);
        u.scale_mut(theta);
        u.axpy(1.0, &self.r[1]);
        u.scale_mut(theta1);
        u.axpy(1.0, &self.r[0]);
        u.scale_mut(theta);
        self.y0.retract(&u)
    }
}

/// The weighted RMS norm of an increment `e` (Hairer, Norsett & Wanner 1993, eq. II.4.11):
/// `sqrt(1/n sum (e_i / sc_i)^2)` over the `3K + M` components, with
/// `sc_i = atol + rtol max(|v0_i|, |v1_i|)` for the vector part and
/// `sc = atol + rtol` for the attitude coordinates (an attitude's natural size is one
/// radian, the size of the entries of a rotation matrix).
fn error_norm<const K: usize, const M: usize>(
    e: &Tangent<K, M>,
    y0: &State<K, M>,
    y1: &State<K, M>,
    options: &IntegratorOptions,
) -> f64 {
    let n = 3 * K + M;
    if n == 0 {
        return 0.0;
    }
    let sc_rot = options.atol + options.rtol;
    let mut sum = 0.0;
    for w in &e.rotations {
        sum += (w / sc_rot).norm_squared();
    }
    for i in 0..M {
        let sc = options.atol + options.rtol * y0.vector[i].abs().max(y1.vector[i].abs());
        let q = e.vector[i] / sc;
        sum += q * q;
    }
    (sum / n as f64).sqrt()
}

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// The smallest ratio `h_new / h`.
const FAC_MIN: f64 = 0.2;
/// The largest ratio `h_new / h`.
const FAC_MAX: f64 = 10.0;
/// Exponents of the PI controller `h_new = h SAFETY err^-ALPHA err_prev^BETA`
/// (Gustafsson 1991; the values of Hairer's DOPRI5).
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// See [`ALPHA`].
const BETA: f64 = 0.04;

/// Hairer, Norsett & Wanner (1993) sec. II.4 starting step: balances `h |f|` and
/// `h^5 |f'|` against the tolerance, with one explicit Euler trial (one RHS evaluation).
#[allow(clippy::too_many_arguments)]
fn initial_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t0: f64,
    y0: &State<K, M>,
    f0: &Tangent<K, M>,
    h_limit: f64,
    options: &IntegratorOptions,
    stats: &mut Stats,
) -> Result<f64, IntegrationError> {
    let n = (3 * K + M).max(1) as f64;
    let sc_rot = options.atol + options.rtol;
    // |y0| with attitudes counted as size one.
    let mut d0 = 0.0;
    let mut d1 = 0.0;
    for w in &f0.rotations {
        d0 += 3.0 * (1.0 / sc_rot).powi(2);
        d1 += (w / sc_rot).norm_squared();
    }
    for i in 0..M {
        let sc = options.atol + options.rtol * y0.vector[i].abs();
        d0 += (y0.vector[i] / sc).powi(2);
        d1 += (f0.vector[i] / sc).powi(2);
    }
    let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(h_limit);
    // Keep the Euler trial within the Munthe-Kaas chart.
    let rate = f0.max_angle();
    if rate * h0 > 0.5 {
        h0 = 0.5 / rate;
    }
    let mut u = *f0;
    u.scale_mut(h0);
    let y1 = y0.retract(&u);
    let f1 = eval_checked(ode, t0 + h0, &y1, stats)?;
    let k1 = dexp_inv(&u, &f1);
    let mut d2 = 0.0;
    for (a, b) in k1.rotations.iter().zip(f0.rotations.iter()) {
        d2 += ((a - b) / sc_rot).norm_squared();
    }
    for i in 0..M {
        let sc = options.atol + options.rtol * y0.vector[i].abs();
        d2 += ((k1.vector[i] - f0.vector[i]) / sc).powi(2);
    }
    let d2 = (d2 / n).sqrt() / h0;
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(h_limit))
}

/// The adaptive driver; see [`super::integrate`]. Inputs are already validated.
pub(crate) fn integrate_adaptive<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t0: f64,
    y0: &State<K, M>,
    output_times: &[f64],
    options: &IntegratorOptions,
    observer: &mut dyn Observer<K, M>,
) -> Result<Stats, IntegrationError> {
    let mut stats = Stats::default();
    let mut next_out = 0;
    while next_out < output_times.len() && output_times[next_out] <= t0 {
        observer.observe(output_times[next_out], y0);
        next_out += 1;
    }
    let Some(&t_end) = output_times.last() else {
        return Ok(stats);
    };
    if next_out == output_times.len() {
        return Ok(stats);
    }
    let h_max = options.h_max.unwrap_or(f64::INFINITY);
    let mut t = t0;
    let mut y = *y0;
    let mut f = eval_checked(ode, t, &y, &mut stats)?;
    let mut h = match options.h {
        Some(h) => h.min(h_max),
        None => initial_step(ode, t, &y, &f, h_max.min(t_end - t0), options, &mut stats)?,
    };
    let mut err_prev: f64 = 1e-4;
    let mut rejected_last = false;
    loop {
        let remaining = t_end - t;
        let last = h >= remaining;
        if last {
            h = remaining;
        }
        // The round-off floor: steps below a few ulps of t do not advance t.
        let h_floor = options
            .h_min
            .max(16.0 * f64::EPSILON * t.abs().max(t_end.abs()));
        if h < h_floor && !(last && h > 0.0) {
            return Err(IntegrationError::StepSizeUnderflow { t, h });
        }
        if stats.accepted_steps + stats.rejected_steps >= options.max_steps {
            return Err(IntegrationError::MaxStepsExceeded {
                t,
                max_steps: options.max_steps,
            });
        }
        let st = match stages(ode, t, &y, h, &DP5_A, &DP5_C, Some(&f), &mut stats)? {
            Ok(st) => st,
            Err(_angle) => {
                // A stage left the chart: the step is far too large.
                stats.rejected_steps += 1;
                rejected_last = true;
                h *= 0.25;
                continue;
            }
        };
        let u1 = combine(h, &DP5_B, &st.k);
        if u1.max_angle() >= MAX_STAGE_ANGLE {
            stats.rejected_steps += 1;
            rejected_last = true;
            h *= 0.25;
            continue;
        }
        let y1 = y.retract(&u1);
        let e = combine(h, &DP5_E, &st.k);
        let err = error_norm(&e, &y, &y1, options);
        if !err.is_finite() {
            return Err(IntegrationError::NonFinite {
                t,
                what: format!("local error estimate of a step of size h = {h:e}"),
            });
        }
        if err <= 1.0 {
            // Accept.
            let t1 = if last { t_end } else { t + h };
            check_state(t1, &y1, "state after step")?;
            stats.accepted_steps += 1;
            let mut dense: Option<Dense<K, M>> = None;
            while next_out < output_times.len() && output_times[next_out] <= t1 {
                let s = output_times[next_out];
                if s == t1 {
                    observer.observe(s, &y1);
                } else {
                    let d = dense.get_or_insert_with(|| Dense::new(t, h, &y, &u1, &st.k));
                    observer.observe(s, &d.at(s));
                }
                next_out += 1;
            }
            if next_out == output_times.len() {
                return Ok(stats);
            }
            let mut fac = SAFETY * err.max(1e-10).powf(-ALPHA) * err_prev.powf(BETA);
            fac = fac.clamp(FAC_MIN, if rejected_last { 1.0 } else { FAC_MAX });
            err_prev = err.max(1e-4);
            t = t1;
            y = y1;
            f = st.last_raw;
            h = (h * fac).min(h_max);
            rejected_last = false;
        } else {
            stats.rejected_steps += 1;
            let fac = (SAFETY * err.powf(-ALPHA)).clamp(FAC_MIN, 1.0);
            h *= fac;
            rejected_last = true;
        }
    }
}
