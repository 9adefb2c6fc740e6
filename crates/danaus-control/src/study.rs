//! Studies built on the trim and the LQR: the paper's abdomen study (section V.D,
//! Fig. 13) flown closed loop with the free thorax (62), and the wingbeat means of a
//! trimmed orbit (mean aerodynamic force and power).
//!
//! Fig. 13 compares open-loop flights with the measured, fixed and opposite abdomen
//! motion. Open loop, model (62) tumbles within a few wingbeats (its trimmed orbit has
//! multipliers up to 2.6, `docs/control.md`), so [`closed_loop_abdomen_study`] trims each
//! abdomen mode for one commanded mean velocity, designs the per-wingbeat LQR around that
//! mode's own trim and flies it from a common start: the comparison is then in what each
//! mode needs (the trimmed kinematic parameters, the mean aerodynamic power) and how
//! readily it is held (the closed-loop multipliers), not in where it drifts.

use danaus_dynamics::integrate::{IntegratorOptions, State, integrate};
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::{AbdomenMode, FlightKinematics};
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

use crate::error::{ControlError, Result};
use crate::flight::Controller;
use crate::lqr::{linearise, lqr};
use crate::params::{Bounds, NP, Parameter, Params};
use crate::plant::{AtParams, Plant, PrescribedWings};
use crate::sensitivity::{flow, retract};
use crate::trim::{TrimSpec, trim};

/// Means over one wingbeat of a trimmed (or any) orbit.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct WingbeatMean {
    /// The mean aerodynamic force of both wings, F_I (N).
    pub aerodynamic_force: [f64; 3],
    /// The mean power the wings deliver to the air, `-xi . f_a` (W, positive;
    /// danaus-dynamics' `DerivedOutputs::aerodynamic_power` with its sign flipped).
    pub aerodynamic_power: f64,
    /// The mean total joint power (eq. 61 torques times joint rates, W).
    pub joint_power: f64,
    /// The quadrature estimate: the change of the mean force between `n / 2` and `n`
    /// samples (N).
    pub quadrature_error: f64,
}

/// The wingbeat means of the orbit from `start` at `p` by the trapezoid rule on `n`
/// equally spaced samples (`n` even, at least 8; the integrand is periodic on a periodic
/// orbit, so the rule converges geometrically and the change from `n / 2` samples
/// estimates the error).
///
/// # Errors
/// `n` odd or below 8, or a failing integration or evaluation.
pub fn wingbeat_mean<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    start: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    n: usize,
) -> Result<WingbeatMean> {
    if n < 8 || !n.is_multiple_of(2) {
        return Err(ControlError::invalid(
            "samples",
            format!("{n} must be even and at least 8"),
        ));
    }
    let period = plant.period(p);
    let times: Vec<f64> = (1..n).map(|i| period * i as f64 / n as f64).collect();
    let ode = AtParams { plant, p: *p };
    let sol = integrate(&ode, 0.0, start, &times, integrator)
        .map_err(|e| ControlError::dynamics("wingbeat means", e.into()))?;
    let body = plant.multibody();
    let mut sums = [(Vec3::zeros(), 0.0, 0.0); 2];
    for i in 0..n {
        let (t, y) = if i == 0 {
            (0.0, start)
        } else {
            (times[i - 1], &sol.states[i - 1])
        };
        let e = plant
            .evaluate(t, y, p)
            .map_err(|e| ControlError::dynamics(format!("wingbeat means at t = {t}"), e))?;
        let o = body.outputs(&e);
        let f = o.wing_force_inertial[0] + o.wing_force_inertial[1];
        for (level, s) in sums.iter_mut().enumerate() {
            if level == 0 || i % 2 == 0 {
                s.0 += f;
                s.1 -= o.aerodynamic_power;
                s.2 += o.total_joint_power();
            }
        }
    }
    let fine = sums[0].0 / n as f64;
    let coarse = sums[1].0 / (n / 2) as f64;
    Ok(WingbeatMean {
        aerodynamic_force: [fine.x, fine.y, fine.z],
        aerodynamic_power: sums[0].1 / n as f64,
        joint_power: sums[0].2 / n as f64,
        quadrature_error: (fine - coarse).norm(),
    })
}

/// One abdomen mode of [`closed_loop_abdomen_study`].
#[derive(Debug, Clone, Serialize)]
pub struct AbdomenCase {
    /// `measured`, `fixed` or `opposite`.
    pub mode: String,
    /// The trim residual and iterations.
    pub trim_residual: f64,
    /// Trim iterations.
    pub trim_iterations: usize,
    /// The trimmed parameters (name -> value).
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// The means over the trimmed wingbeat.
    pub trimmed_means: WingbeatMean,
    /// The largest open-loop multiplier modulus at the trim.
    pub open_loop_max_modulus: f64,
    /// The largest closed-loop multiplier modulus (`A - B K`).
    pub closed_loop_max_modulus: f64,
    /// The mean velocity over the last ten wingbeats of the flight (m/s, F_I, NED).
    pub mean_velocity_last10: [f64; 3],
    /// The mean forward speed (`+x`) and climb rate (`-z`) over the last ten wingbeats.
    pub forward_speed_mps: f64,
    /// The climb rate (`-z`, m/s).
    pub climb_rate_mps: f64,
    /// `|x_dot - x_dot*|` at the start of the last wingbeat (m/s).
    pub final_velocity_error: f64,
    /// Closed loop stable and the final velocity error below the threshold.
    pub steady: bool,
}

/// The closed-loop abdomen study.
#[derive(Debug, Clone, Serialize)]
pub struct AbdomenStudy {
    /// The commanded mean velocity (m/s, F_I, NED).
    pub velocity: [f64; 3],
    /// The free parameters of the trims.
    pub free: Vec<String>,
    /// The LQR's controls.
    pub controls: Vec<String>,
    /// Wingbeats flown per mode.
    pub wingbeats: usize,
    /// The steadiness threshold on the final velocity error (m/s).
    pub steady_threshold_mps: f64,
    /// Measured, fixed, opposite.
    pub cases: Vec<AbdomenCase>,
}

/// The abdomen modes of the study, in its order.
pub const ABDOMEN_MODES: [(AbdomenMode, &str); 3] = [
    (AbdomenMode::Measured, "measured"),
    (AbdomenMode::Fixed, "fixed"),
    (AbdomenMode::Opposite, "opposite"),
];

/// The paper's Fig. 13 cases for the free thorax (62), each trimmed for `spec` (from the
/// kinematics' thorax motion and the commanded velocity, `p = 0`), stabilised by the LQR
/// on `controls` (`Q = I`, `R = I`, default bounds) around its own trim, and flown for
/// `wingbeats` wingbeats from that trim perturbed by `perturbation` (the full tangent of
/// [`retract`], 12 entries: position, velocity, angular velocity, attitude). A case is
/// steady when its closed loop is stable and its final velocity error is below
/// `steady_threshold_mps`. The modes run in parallel (rayon).
///
/// # Errors
/// Invalid inputs, a trim that does not converge or a failing design or flight (named by
/// the mode).
#[allow(clippy::too_many_arguments)]
pub fn closed_loop_abdomen_study(
    insect: &Insect,
    options: &DynamicsOptions,
    kinematics: &FlightKinematics,
    spec: &TrimSpec,
    controls: &[Parameter],
    wingbeats: usize,
    perturbation: &[f64; 12],
    steady_threshold_mps: f64,
) -> Result<AbdomenStudy> {
    if wingbeats < 10 {
        return Err(ControlError::invalid(
            "wingbeats",
            format!("{wingbeats} must be at least 10 (the means use the last ten)"),
        ));
    }
    if perturbation.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::invalid("perturbation", "must be finite"));
    }
    let body = Multibody::new(insect, options.clone())
        .map_err(|e| ControlError::dynamics("abdomen study: the multibody model", e))?;
    let cases = ABDOMEN_MODES
        .par_iter()
        .map(|(mode, name)| {
            let k = kinematics.with_abdomen(*mode);
            abdomen_case(
                &body,
                &k,
                name,
                spec,
                controls,
                wingbeats,
                perturbation,
                steady_threshold_mps,
            )
            .map_err(|e| e.within(format!("abdomen mode {name}")))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(AbdomenStudy {
        velocity: [spec.velocity.x, spec.velocity.y, spec.velocity.z],
        free: spec.free.iter().map(|p| p.name().to_string()).collect(),
        controls: controls.iter().map(|c| c.name().to_string()).collect(),
        wingbeats,
        steady_threshold_mps,
        cases,
    })
}

#[allow(clippy::too_many_arguments)]
fn abdomen_case(
    body: &Multibody,
    k: &FlightKinematics,
    name: &str,
    spec: &TrimSpec,
    controls: &[Parameter],
    wingbeats: usize,
    perturbation: &[f64; 12],
    threshold: f64,
) -> Result<AbdomenCase> {
    let plant = PrescribedWings::new(body, k);
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &spec.velocity,
        &th.angular_velocity,
    );
    let t = trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &Params::zeros(), spec)?;
    let lin = linearise(&t.sensitivity, controls)?;
    let m = controls.len();
    let design = lqr(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(m, m))?;
    let ctrl = Controller {
        start: t.start,
        params: t.params,
        controls: controls.to_vec(),
        gain: design.gain.clone(),
        bounds: Bounds::default(),
        sensing: crate::flight::WindSensing::Ground,
    };
    let means = wingbeat_mean(&plant, &t.start, &t.params, &spec.integrator, 400)?;
    let mut y = retract(&t.start, perturbation);
    let mut last = Vec::with_capacity(10);
    let mut final_error = f64::INFINITY;
    for beat in 0..wingbeats {
        y.vector[0] = 0.0;
        y.vector[1] = 0.0;
        y.vector[2] = 0.0;
        final_error = ctrl.error(&y).rows(0, 3).norm();
        let (p, _) = ctrl.command(&y);
        let end = flow(&plant, &y, &p, &spec.integrator)
            .map_err(|e| e.within(format!("closed-loop wingbeat {beat}")))?;
        if beat + 10 >= wingbeats {
            last.push(Vec3::new(end.vector[0], end.vector[1], end.vector[2]) / plant.period(&p));
        }
        y = end;
    }
    let mean = last.iter().sum::<Vec3>() / last.len() as f64;
    let open = lin
        .open_loop_multipliers
        .first()
        .map_or(0.0, |m| m.modulus());
    let closed = design
        .closed_loop_multipliers
        .first()
        .map_or(0.0, |m| m.modulus());
    Ok(AbdomenCase {
        mode: name.into(),
        trim_residual: t.residual,
        trim_iterations: t.iterations,
        parameters: Parameter::ALL
            .iter()
            .map(|q| (q.name().to_string(), t.params[q.index()]))
            .collect(),
        trimmed_means: means,
        open_loop_max_modulus: open,
        closed_loop_max_modulus: closed,
        mean_velocity_last10: [mean.x, mean.y, mean.z],
        forward_speed_mps: mean.x,
        climb_rate_mps: -mean.z,
        final_velocity_error: final_error,
        steady: closed < 1.0 && final_error < threshold,
    })
}
