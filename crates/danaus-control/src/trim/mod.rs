//! Trim: the start state and the free parameters for which one wingbeat returns to its
//! start (a fixed point of the stroke-to-stroke map) with a commanded mean velocity and,
//! for (62), a level attitude at the wingbeat start (no roll, no yaw).
//!
//! Unknowns `u = (z, p_free)` with `z` the start state without the position (which
//! nothing depends on). Residual
//!
//! ```text
//! r = [ y(T) - y(0)           (periodicity; log(R0^T R(T)) for the attitude)
//!       x(T) / T - v_cmd      (mean velocity over the wingbeat, x(0) = 0)
//!       roll(R0), yaw(R0) ]   (level start, model 62 only)
//! ```
//!
//! The problem is underdetermined (more free parameters than needed), and (62) has a
//! neutral heading: the steps are minimum-norm Levenberg-Marquardt steps
//! `du = -V diag(s / (s^2 + lambda)) U^T r` from the SVD of the Jacobian (assembled from
//! `Phi` and `Psi` of [`crate::sensitivity`]), so the trim stays close to the starting
//! kinematics. The bounds are an active set (a parameter at a bound whose step points
//! outward is held and the step recomputed) and each step is scaled into a trust region
//! of [`MAX_STEP_FRACTION`] of every bound interval; see `docs/control.md` for the free
//! sets and bounds that make hover trimmable.
//!
//! That is the cost [`Cost::Change`]. With [`Cost::Power`], [`trim_with_cost`] goes on
//! from the minimum-change trim to the feasible point of least mean aerodynamic power
//! (the `power` module).
//!
//! With a nonzero [`TrimSpec::turn_rate`] `r` the trim is a coordinated turn of (62) or
//! (57): a periodic orbit in the frame rotating about the vertical at `r`, the residual
//! of the [`turn`] module (the end state turned back by `r T`, the chord of the arc for
//! the mean velocity, the yaw of the start as the only level condition: the bank is
//! free).

mod change;
mod models;
mod power;
pub mod turn;
pub mod wake;

use std::time::Instant;

use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_lie::Vec3;

use crate::error::{ControlError, Result};
use crate::params::{Bounds, Parameter, Params};
use crate::plant::Plant;
use crate::sensitivity::{RHS_STEP, Sensitivity, Variational, power_sensitivities, sensitivities};

pub use change::{LOOSEST_STAGE_RTOL, MAX_STEP_FRACTION};
pub use models::{AnyTrim, trim_full, trim_prescribed_thorax, trim_prescribed_wings};
pub use power::{AT_BOUND, Optimality, Projection, project_gradient};

use change::{Evaluated, assemble_straight, restore};

/// What the underdetermined trim minimises among the trims of a spec.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cost {
    /// The change from the starting kinematics and state: minimum-norm steps.
    #[default]
    Change,
    /// The mean aerodynamic power over the wingbeat
    /// ([`crate::sensitivity::aerodynamic_power`]), from the minimum-change trim on.
    Power,
}

impl Cost {
    /// `change` or `power`.
    pub fn name(self) -> &'static str {
        match self {
            Cost::Change => "change",
            Cost::Power => "power",
        }
    }
}

/// The default [`TrimSpec::kkt_tolerance`]: the projected power gradient relative to the
/// gradient. The gradient is exact to the integration error (about 1e-9 relative at
/// `rtol = 1e-10`), so 1e-6 leaves three decades of margin.
pub const KKT_TOLERANCE: f64 = 1e-6;

/// What to trim for.
#[derive(Debug, Clone)]
pub struct TrimSpec {
    /// The parameters the trim may change (the others stay at the starting values).
    pub free: Vec<Parameter>,
    /// The commanded mean velocity over a wingbeat, F_I (m/s, NED: `z` down). Hover: zero.
    /// In a turn ([`Self::turn_rate`] nonzero) the velocity at the wingbeat start along
    /// the circle: the mean over the wingbeat is its chord ([`turn::chord_velocity`]).
    pub velocity: Vec3,
    /// The turn rate `r` about the inertial vertical (rad/s, positive to the right: `x`
    /// towards `y` in F_I NED), within [`turn::MAX_TURN_RATE`]. Zero (the default): the
    /// straight trim, bit for bit as without the field. Nonzero: the coordinated turn
    /// of the [`turn`] module (a periodic orbit in the frame rotating at `r`; models
    /// with a free thorax attitude only, (62) and (57)).
    pub turn_rate: f64,
    /// Bounds of the parameters.
    pub bounds: Bounds,
    /// Convergence when the residual norm is below this.
    pub tolerance: f64,
    /// Iteration limit (accepted plus rejected steps).
    pub max_iterations: usize,
    /// Integrator of the wingbeats and variational equations.
    pub integrator: IntegratorOptions,
    /// Step of the central differences of the right-hand side.
    pub rhs_step: f64,
    /// What the trim minimises (default [`Cost::Change`]).
    pub cost: Cost,
    /// For [`Cost::Power`]: convergence when the projected power gradient
    /// ([`project_gradient`]) relative to the gradient is below this.
    pub kkt_tolerance: f64,
}

impl TrimSpec {
    /// Trim for `velocity` with `free` parameters, default bounds, tolerance `1e-8`
    /// (about a hundred times the integrator's `rtol = 1e-10`), 40 iterations.
    pub fn new(free: Vec<Parameter>, velocity: Vec3) -> Self {
        Self {
            free,
            velocity,
            turn_rate: 0.0,
            bounds: Bounds::default(),
            tolerance: 1e-8,
            max_iterations: 40,
            integrator: IntegratorOptions::adaptive(1e-10, 1e-12),
            rhs_step: RHS_STEP,
            cost: Cost::Change,
            kkt_tolerance: KKT_TOLERANCE,
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// Names the first bad field.
    pub fn validate(&self) -> Result<()> {
        self.bounds.validate()?;
        for (i, p) in self.free.iter().enumerate() {
            if self.free[..i].contains(p) {
                return Err(ControlError::invalid(
                    format!("free[{i}]"),
                    format!("{p} is listed twice"),
                ));
            }
        }
        if !self.velocity.iter().all(|v| v.is_finite()) {
            return Err(ControlError::invalid("velocity", "must be finite"));
        }
        turn::validate_turn_rate(self.turn_rate)?;
        if !(self.kkt_tolerance > 0.0 && self.kkt_tolerance.is_finite()) {
            return Err(ControlError::invalid(
                "kkt_tolerance",
                format!("{} must be positive", self.kkt_tolerance),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(ControlError::invalid(
                "tolerance",
                format!("{} must be positive", self.tolerance),
            ));
        }
        self.integrator
            .validate()
            .map_err(|e| ControlError::invalid("integrator", e.to_string()))
    }
}

/// A converged trim.
#[derive(Debug, Clone)]
pub struct Trim<const K: usize, const M: usize> {
    /// The start state `y*(0)` (position zero).
    pub start: State<K, M>,
    /// The trimmed parameters `p*`.
    pub params: Params,
    /// The final residual norm.
    pub residual: f64,
    /// Iterations taken (accepted plus rejected).
    pub iterations: usize,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// The mean velocity over the trimmed wingbeat, F_I (m/s); in a turn the chord of
    /// the arc over the period.
    pub mean_velocity: Vec3,
    /// The sensitivities at the trim (for the linearisation).
    pub sensitivity: Sensitivity<K, M>,
    /// The cost the trim minimised.
    pub cost: Cost,
    /// The mean aerodynamic power and its projected gradient at the trim
    /// ([`trim_with_cost`], for either cost); `None` from [`trim()`].
    pub optimality: Option<Optimality>,
}

/// Trims `plant` from the start state `y_guess` (its position is set to zero) and the
/// parameters `p_guess` (clamped into the bounds) for `spec` with [`Cost::Change`].
/// `N = M + 3K` and `MA = M + N^2 + N NP` as for [`sensitivities`]. [`trim_with_cost`]
/// also takes [`Cost::Power`] and reports the mean power.
///
/// ```
/// use danaus_control::{NP, Parameter, Params, PrescribedThorax, TrimSpec, flow, trim};
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::{DynamicsOptions, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let plant = PrescribedThorax::new(&body, &k);
/// let target = Vec3::new(1.2, 0.0, -0.3);
/// let free = vec![Parameter::StrokeAmplitude, Parameter::MeanStroke, Parameter::PitchOffset];
/// let mut spec = TrimSpec::new(free, target);
/// spec.integrator = IntegratorOptions::adaptive(1e-8, 1e-10); // quick, for the example
/// spec.tolerance = 1e-6;
/// let y0 = PrescribedThorax::state(&Vec3::zeros(), &target);
/// // (63): K = 0, M = N = 6.
/// let t = trim::<_, 0, 6, 6, { 6 + 36 + 6 * NP }>(&plant, &y0, &Params::zeros(), &spec)?;
/// // Flown again with a tighter integrator, the trimmed wingbeat ends at the velocity it
/// // starts with, and its mean velocity is the target.
/// let end = flow(&plant, &t.start, &t.params, &IntegratorOptions::adaptive(1e-11, 1e-13))?;
/// let dv = (end.vector.fixed_rows::<3>(3) - t.start.vector.fixed_rows::<3>(3)).norm();
/// assert!(dv < 1e-4 && (t.mean_velocity - target).norm() < 1e-4, "{dv}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// An invalid spec or [`Cost::Power`] (which needs the quadrature size of
/// [`trim_with_cost`]), failing integrations, or no convergence within the iteration
/// limit ([`ControlError::NoConvergence`] with the last residual).
pub fn trim<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y_guess: &State<K, M>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> Result<Trim<K, M>> {
    spec.validate()?;
    refuse_turn_without_attitude::<K>(spec)?;
    if spec.cost != Cost::Change {
        return Err(ControlError::invalid(
            "cost",
            "trim() minimises the change only; the power cost is trim_with_cost()",
        ));
    }
    let clock = Instant::now();
    let (y, p) = start(y_guess, p_guess, spec);
    let (y, p, norm, iterations) = restore::<P, K, M, N, MA>(plant, &y, &p, spec)?;
    // The iterations integrate only the free parameters' columns, by forward differences;
    // the linearisation at the trim gets every column, by central differences.
    let s = sensitivities::<P, K, M, N, MA>(plant, &y, &p, &spec.integrator, spec.rhs_step)?;
    Ok(Trim {
        start: y,
        params: p,
        residual: norm,
        iterations,
        wall_time_s: clock.elapsed().as_secs_f64(),
        mean_velocity: s.mean_velocity(),
        sensitivity: s,
        cost: Cost::Change,
        optimality: None,
    })
}

/// Trims `plant` for `spec` with its cost: [`Cost::Change`] as [`trim()`]; [`Cost::Power`]
/// from that trim on to a local minimum of the mean aerodynamic power over the trims of
/// the spec (the `power` module). Either way the result carries the mean power and its
/// projected gradient ([`Trim::optimality`]). `MA` as for [`trim()`], `MQ` =
/// [`crate::sensitivity::power_augmented_len`]`(M, N)`.
///
/// ```
/// use danaus_control::{Cost, NP, Parameter, Params, PrescribedThorax, TrimSpec, trim_with_cost};
/// use danaus_control::sensitivity::power_augmented_len;
/// use danaus_dynamics::{DynamicsOptions, Multibody};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let plant = PrescribedThorax::new(&body, &k);
/// let mut spec = TrimSpec::new(
///     vec![
///         Parameter::StrokeAmplitude,
///         Parameter::MeanStroke,
///         Parameter::PitchOffset,
///         Parameter::Frequency,
///     ],
///     Vec3::new(1.30, 0.0, -0.38),
/// );
/// // A quick spec for the example (the tests use the defaults: rtol 1e-10, 1e-8, 1e-6).
/// spec.integrator = danaus_dynamics::integrate::IntegratorOptions::adaptive(1e-8, 1e-10);
/// spec.tolerance = 1e-6;
/// spec.kkt_tolerance = 1e-4;
/// let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
/// // (63): K = 0, M = N = 6.
/// const MA: usize = 6 + 36 + 6 * NP;
/// const MQ: usize = power_augmented_len(6, 6);
/// let change = trim_with_cost::<_, 0, 6, 6, MA, MQ>(&plant, &y0, &Params::zeros(), &spec)?;
/// spec.cost = Cost::Power;
/// let power = trim_with_cost::<_, 0, 6, 6, MA, MQ>(&plant, &y0, &Params::zeros(), &spec)?;
/// let (pc, pp) = (change.optimality.unwrap(), power.optimality.unwrap());
/// assert!(power.residual < spec.tolerance && pp.projected_gradient < spec.kkt_tolerance);
/// assert!(pp.mean_power <= pc.mean_power);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`trim()`]; for [`Cost::Power`] also [`ControlError::NoConvergence`] when the
/// projected gradient does not fall below [`TrimSpec::kkt_tolerance`] within
/// [`TrimSpec::max_iterations`] outer iterations, or a restoration fails.
pub fn trim_with_cost<
    P: Plant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
    const MQ: usize,
>(
    plant: &P,
    y_guess: &State<K, M>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> Result<Trim<K, M>> {
    spec.validate()?;
    refuse_turn_without_attitude::<K>(spec)?;
    let clock = Instant::now();
    let (y, p) = start(y_guess, p_guess, spec);
    let (mut y, mut p, mut norm, mut iterations) = restore::<P, K, M, N, MA>(plant, &y, &p, spec)?;
    let mut outer = 0;
    if spec.cost == Cost::Power {
        let m = power::minimise::<P, K, M, N, MA, MQ>(plant, &y, &p, norm, spec)?;
        (y, p, norm) = (m.start, m.params, m.residual);
        iterations += m.iterations;
        outer = m.outer_iterations;
    }
    let ps = power_sensitivities::<P, K, M, N, MQ>(
        plant,
        &y,
        &p,
        &spec.integrator,
        spec.rhs_step,
        &Variational::FULL,
    )?;
    let e = assemble::<K, M, N>(&ps.sensitivity, &y, &p, spec);
    let gradient = power::free_gradient::<K, M, N>(&ps, spec);
    let optimality = Optimality {
        mean_power: ps.mean_power,
        projected_gradient: project_gradient(&e.jacobian, &gradient, &p, spec).norm,
        outer_iterations: outer,
    };
    let s = ps.sensitivity;
    Ok(Trim {
        start: y,
        params: p,
        residual: norm,
        iterations,
        wall_time_s: clock.elapsed().as_secs_f64(),
        mean_velocity: s.mean_velocity(),
        sensitivity: s,
        cost: spec.cost,
        optimality: Some(optimality),
    })
}

/// A turn needs a free thorax attitude: (63) (`K = 0`) holds the prescribed one.
fn refuse_turn_without_attitude<const K: usize>(spec: &TrimSpec) -> Result<()> {
    if K == 0 && spec.turn_rate != 0.0 {
        return Err(ControlError::invalid(
            "turn_rate",
            format!(
                "{} rad/s: a coordinated turn needs the free thorax attitude of (62) or (57); \
                 (63) prescribes it",
                spec.turn_rate
            ),
        ));
    }
    Ok(())
}

/// The start of a trim: the guess with its position zero and its parameters clamped.
fn start<const K: usize, const M: usize>(
    y_guess: &State<K, M>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> (State<K, M>, Params) {
    let mut y = *y_guess;
    y.vector[0] = 0.0;
    y.vector[1] = 0.0;
    y.vector[2] = 0.0;
    (y, spec.bounds.clamp(p_guess).0)
}

/// The summary the facade writes as `trim.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrimReport {
    /// The final residual norm.
    pub residual: f64,
    /// Iterations.
    pub iterations: usize,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// Every parameter, name -> value (rad or relative, see [`Parameter`]).
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// The mean velocity over the trimmed wingbeat, F_I (m/s, NED).
    pub mean_velocity: [f64; 3],
    /// Moduli of the open-loop multipliers, decreasing.
    pub open_loop_multipliers: Vec<f64>,
    /// What the trim minimised: `change` or `power`.
    pub cost: Cost,
    /// The mean aerodynamic power over the trimmed wingbeat (W, the wings' work on the
    /// air); `null` from [`trim()`].
    #[serde(rename = "mean_power_W")]
    pub mean_power_w: Option<f64>,
    /// The projected power gradient relative to the gradient ([`Optimality`]).
    pub projected_power_gradient: Option<f64>,
    /// Outer iterations of the power minimisation.
    pub power_iterations: Option<usize>,
}

impl<const K: usize, const M: usize> Trim<K, M> {
    /// The report of this trim with the open-loop multipliers' moduli.
    pub fn report(&self, open_loop_moduli: Vec<f64>) -> TrimReport {
        TrimReport {
            residual: self.residual,
            iterations: self.iterations,
            wall_time_s: self.wall_time_s,
            parameters: Parameter::ALL
                .iter()
                .map(|p| (p.name().to_string(), self.params[p.index()]))
                .collect(),
            mean_velocity: [
                self.mean_velocity.x,
                self.mean_velocity.y,
                self.mean_velocity.z,
            ],
            open_loop_multipliers: open_loop_moduli,
            cost: self.cost,
            mean_power_w: self.optimality.map(|o| o.mean_power),
            projected_power_gradient: self.optimality.map(|o| o.projected_gradient),
            power_iterations: self.optimality.map(|o| o.outer_iterations),
        }
    }
}

/// The trim's residual and its Jacobian in `u = (z, p_free)` from one wingbeat's
/// sensitivities: the straight trim's ([`change`]) with a zero turn rate, the rotating
/// frame's ([`turn`]) otherwise.
fn assemble<const K: usize, const M: usize, const N: usize>(
    s: &crate::sensitivity::Sensitivity<K, M>,
    y0: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
) -> Evaluated {
    if spec.turn_rate != 0.0 && K > 0 {
        turn::assemble_turn::<K, M, N>(s, y0, p, spec)
    } else {
        assemble_straight::<K, M, N>(s, y0, p, spec)
    }
}
