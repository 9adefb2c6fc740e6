//! Periodic joint torques for the full model (57) (issue 7): the torques of eq. (61)
//! recovered along a periodic orbit of model (62), tabulated over one period and
//! interpolated periodically ([`PeriodicTorques`], a function of time only), and an optional
//! proportional-derivative joint feedback about the prescribed kinematics
//! ([`JointGains`], [`FeedbackTorques`]): the "muscle stiffness" that the orbit may need
//! to be stable.
//!
//! Driving [`danaus_dynamics::FullModel`] with the exact (61) torques from a state on the
//! (62) orbit reproduces that orbit (the wings and the abdomen follow their kinematics);
//! with the interpolated torques it does so up to the interpolation error, which
//! [`PeriodicTorques::tabulate`] measures.

use danaus_dynamics::integrate::{IntegratorOptions, State, integrate};
use danaus_dynamics::{
    Configuration, JointGains, JointMotion, JointTorques, Model, PrescribedWingsModel, Velocity,
};
use danaus_lie::{Mat3, Vec3, so3};
use danaus_morphology::MassModel;

use crate::error::{AnalysisError, Result};

/// The torques `[tau_R, tau_L, tau_A]` (F_B) of eq. (61) as a `T`-periodic function of
/// time: a periodic cubic spline (twice continuously differentiable, the end conditions
/// being periodicity) through `n` equally spaced samples of one period. Evaluation is
/// `O(1)` and allocation-free.
///
/// For a smooth torque the spline's error is at most `5/384 h^4 max|tau''''|`
/// (`h = T / n`); [`Self::interpolation_error`] is the error *measured* at the midpoints
/// of a spline on every other node (`h' = 2h`), an estimate that exceeds the error of
/// this spline by a factor of about 16 where the torque is smooth.
#[derive(Debug, Clone)]
pub struct PeriodicTorques {
    t0: f64,
    period: f64,
    values: Vec<[f64; 9]>,
    second: Vec<[f64; 9]>,
    interpolation_error: f64,
    scale: f64,
}

/// The second derivatives `M` of the periodic cubic spline through `y` on a uniform grid of
/// step `h`: `M_(i-1) + 4 M_i + M_(i+1) = 6 (y_(i+1) - 2 y_i + y_(i-1)) / h^2`, cyclic.
/// The matrix is strictly diagonally dominant (4 against 1 + 1), so Gauss-Seidel contracts
/// the error by at least 1/2 per sweep; 80 sweeps reach `2^-80`, far below rounding.
fn spline_second_derivatives(y: &[[f64; 9]], h: f64) -> Vec<[f64; 9]> {
    let n = y.len();
    let rhs: Vec<[f64; 9]> = (0..n)
        .map(|i| {
            let (a, b, c) = (&y[(i + n - 1) % n], &y[i], &y[(i + 1) % n]);
            std::array::from_fn(|k| 6.0 * (c[k] - 2.0 * b[k] + a[k]) / (h * h))
        })
        .collect();
    let mut m = vec![[0.0; 9]; n];
    for _ in 0..80 {
        for i in 0..n {
            let (a, c) = (m[(i + n - 1) % n], m[(i + 1) % n]);
            for k in 0..9 {
                m[i][k] = (rhs[i][k] - a[k] - c[k]) / 4.0;
            }
        }
    }
    m
}

fn spline_eval(values: &[[f64; 9]], second: &[[f64; 9]], h: f64, u: f64) -> [f64; 9] {
    // u: the time in units of h from the first node, any real.
    let n = values.len();
    let u = u.rem_euclid(n as f64);
    let i = (u.floor() as usize).min(n - 1);
    let s = (u - i as f64).clamp(0.0, 1.0);
    let j = (i + 1) % n;
    let r = 1.0 - s;
    let (ca, cb) = (h * h / 6.0 * (r * r * r - r), h * h / 6.0 * (s * s * s - s));
    std::array::from_fn(|k| {
        r * values[i][k] + s * values[j][k] + ca * second[i][k] + cb * second[j][k]
    })
}

impl PeriodicTorques {
    /// A spline through equally spaced samples `values[i] = tau(t0 + i T / n)` (each the
    /// nine components `[tau_R, tau_L, tau_A]`), `n >= 4`. The interpolation error is
    /// unknown (reported as NaN).
    ///
    /// # Errors
    /// Fewer than four samples, a bad period, non-finite samples.
    pub fn from_samples(t0: f64, period: f64, values: Vec<[Vec3; 3]>) -> Result<Self> {
        if !(period.is_finite() && period > 0.0 && t0.is_finite()) {
            return Err(AnalysisError::invalid(
                "period",
                format!("period {period} from t0 = {t0} must be positive and finite"),
            ));
        }
        if values.len() < 4 {
            return Err(AnalysisError::invalid(
                "torque_nodes",
                format!("{} samples: need at least 4", values.len()),
            ));
        }
        let flat: Vec<[f64; 9]> = values
            .iter()
            .map(|v| std::array::from_fn(|k| v[k / 3][k % 3]))
            .collect();
        if flat.iter().flatten().any(|x| !x.is_finite()) {
            return Err(AnalysisError::NonFinite {
                what: "joint torque samples".into(),
            });
        }
        let h = period / flat.len() as f64;
        let second = spline_second_derivatives(&flat, h);
        let scale = flat.iter().flatten().fold(0.0_f64, |a, x| a.max(x.abs()));
        Ok(Self {
            t0,
            period,
            values: flat,
            second,
            interpolation_error: f64::NAN,
            scale,
        })
    }

    /// The eq. (61) torques along the solution of `model` (62) from `start` at `t0` over
    /// one `period` (a periodic orbit: the Newton fixed point), sampled at `2 n` equally
    /// spaced times, each state the end point of its own integration (no dense-output
    /// error). The spline uses all `2 n` samples; the spline on the even samples alone
    /// is compared with the odd ones to give [`Self::interpolation_error`].
    ///
    /// # Errors
    /// `n < 4`, a failing integration or evaluation.
    pub fn tabulate<P: JointMotion>(
        model: &PrescribedWingsModel<P>,
        start: &State<1, 9>,
        t0: f64,
        period: f64,
        n: usize,
        integrator: &IntegratorOptions,
    ) -> Result<Self> {
        if n < 4 {
            return Err(AnalysisError::invalid(
                "torque_nodes",
                format!("{n}: need at least 4"),
            ));
        }
        let total = 2 * n;
        let h = period / total as f64;
        let mut y = *start;
        let mut samples = Vec::with_capacity(total);
        for i in 0..total {
            let t = t0 + i as f64 * h;
            if i > 0 {
                let sol = integrate(model, t - h, &y, &[t], integrator).map_err(|e| {
                    AnalysisError::dynamics("tabulating the (61) torques", e.into())
                })?;
                y = sol.states[0];
            }
            let e = model
                .evaluate(t, &y)
                .map_err(|e| AnalysisError::dynamics("tabulating the (61) torques", e))?;
            samples.push(model.multibody().joint_torques(&e));
        }
        let coarse = Self::from_samples(t0, period, samples.iter().step_by(2).copied().collect())?;
        let mut err = 0.0_f64;
        for (i, s) in samples.iter().enumerate().skip(1).step_by(2) {
            let c = coarse.torques_at(t0 + i as f64 * h);
            for l in 0..3 {
                err = err.max((c[l] - s[l]).amax());
            }
        }
        let mut out = Self::from_samples(t0, period, samples)?;
        out.interpolation_error = err;
        Ok(out)
    }

    /// The torques `[tau_R, tau_L, tau_A]` (F_B, N m) at `t` (periodic in `t`).
    pub fn torques_at(&self, t: f64) -> [Vec3; 3] {
        let h = self.period / self.values.len() as f64;
        let v = spline_eval(&self.values, &self.second, h, (t - self.t0) / h);
        [
            Vec3::new(v[0], v[1], v[2]),
            Vec3::new(v[3], v[4], v[5]),
            Vec3::new(v[6], v[7], v[8]),
        ]
    }

    /// The number of nodes of the spline.
    pub fn nodes(&self) -> usize {
        self.values.len()
    }

    /// The period `T` (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The largest torque component over the nodes (N m).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The measured interpolation error (N m, largest component; see the type's
    /// documentation), NaN when built from samples alone.
    pub fn interpolation_error(&self) -> f64 {
        self.interpolation_error
    }
}

impl JointTorques for PeriodicTorques {
    fn torques(&self, t: f64, _g: &Configuration, _xi: &Velocity) -> [Vec3; 3] {
        self.torques_at(t)
    }
}

/// Joint torques `base(t, g, xi)` plus proportional-derivative joint feedback ("muscle
/// stiffness") about the prescribed joint motion `reference`: what drives the full model
/// (57) in the Floquet analysis of [`danaus_dynamics::ModelKind::Full`]. The gains are the
/// dynamics' [`JointGains`], the one gain type (and default) of every (57) joint driver.
/// With `Q_i = Q_i* exp(e_i)` (the prescribed `Q_i*`, `Omega_i*` of eqs. 3-9) the torque
/// on link `i` adds, in F_i, `u_i = -K_i e_i - C_i (Omega_i - exp(-e_i^) Omega_i*)`, i.e.
/// `tau_i += Q_i u_i` in F_B (the generalised force of eq. 53 on link `i` is
/// `Q_i^T tau_i`), with `K_i = w^2 J_i`, `C_i = 2 zeta w J_i`
/// ([`JointGains::torque_gains`]), so that an isolated link on a fixed thorax would
/// oscillate about its kinematics at `frequency_hz` with damping ratio `zeta` about every
/// axis. The default is [`JointGains::DEFAULT_FREQUENCY_HZ`] (120 Hz) and zeta 0.7;
/// [`JointGains::NONE`] (`frequency_hz = 0`) is no feedback. Allocation-free.
#[derive(Debug, Clone)]
pub struct FeedbackTorques<T: JointTorques, P: JointMotion> {
    base: T,
    reference: P,
    gains: [(Mat3, Mat3); 3],
    active: bool,
}

impl<T: JointTorques, P: JointMotion> FeedbackTorques<T, P> {
    /// `base` plus the feedback of `feedback` (gains from `mass`) about `reference`.
    pub fn new(base: T, reference: P, feedback: &JointGains, mass: &MassModel) -> Self {
        Self {
            base,
            reference,
            gains: feedback.torque_gains(mass),
            active: !feedback.is_open_loop(),
        }
    }

    /// The feed-forward torque source.
    pub fn base(&self) -> &T {
        &self.base
    }

    /// The stiffness and damping matrices per joint (F_i).
    pub fn gains(&self) -> &[(Mat3, Mat3); 3] {
        &self.gains
    }
}

impl<T: JointTorques, P: JointMotion> JointTorques for FeedbackTorques<T, P> {
    fn torques(&self, t: f64, g: &Configuration, xi: &Velocity) -> [Vec3; 3] {
        let mut tau = self.base.torques(t, g, xi);
        if !self.active {
            return tau;
        }
        let m = self.reference.joint_motion(t);
        for i in 0..3 {
            let q = &g.q[i];
            let rel = m[i].attitude.transpose() * q;
            let e = so3::log(&rel);
            let de = xi.omega_links[i] - rel.transpose() * m[i].angular_velocity;
            let (k, c) = &self.gains[i];
            tau[i] += q * (-(k * e) - c * de);
        }
        tau
    }
}
