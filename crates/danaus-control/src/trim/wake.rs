//! Trim with the wake (`docs/control.md`, "Trim with the wake"; not in the paper): the
//! trim of (57), (62) or (63) whose wing pair flies in its own momentum wake, as an outer
//! fixed point around the trims of each model ([`crate::trim_prescribed_thorax`],
//! [`crate::trim_prescribed_wings`], [`crate::trim_full`]).
//!
//! The one-pair model holds the pair's induced velocity `v` fixed in `F_B`
//! (`Multibody::with_induced_flow`). For a given `v` the ordinary trim gives a periodic
//! wingbeat; over that wingbeat the pair's mean aerodynamic force on the insect `F` and
//! the mean free stream `V = R^T (wind - x_dot)` (both in `F_B`, the periodic trapezoid
//! rule at [`WAKE_AVERAGING_INSTANTS`] instants, as the free flight's wake averages them)
//! give the momentum solution `G(v)` of Glauert's balance
//! ([`danaus_aero::induced::momentum_inflow`]) on the disc the trimmed pair sweeps
//! ([`trimmed_disc`]). The trim with the wake is `v = G(v)`:
//!
//! 1. `v_0` is the caller's (the start of the free flight's wake, the tethered momentum
//!    solution at the scenario's start);
//! 2. trim at `v_k` (warm-started from the trim at `v_{k-1}`), compute `G(v_k)`;
//! 3. stop when `|G(v_k) - v_k| <= tol max(|G(v_k)|, 1e-9 m/s)` ([`WakeSpec::tolerance`]);
//!    the trim at `v_k` is the result: a periodic orbit of the flight with the induced
//!    velocity `v_k` held, which is the momentum solution of its own wingbeat to `tol`,
//!    so also a periodic orbit of the free flight whose wake updates per wingbeat (the
//!    dynamic inflow relaxes to that solution, `danaus_dynamics::wake`);
//! 4. else `v_{k+1}` by Anderson mixing of depth one (the secant method along the
//!    residual `G(v) - v`, as the tethered fixed point), at most
//!    [`WakeSpec::max_iterations`] trims; then [`ControlError::NoConvergence`] naming
//!    `[dynamics.aero.induced] max_iterations`.
//!
//! The loop is generic over the plant: [`trim_in_wake`] takes the trim at a given `v` as
//! a closure and [`wingbeat_inflow`] computes `G` for any [`Plant`].

use danaus_aero::induced::{ActuatorDisc, InducedFlowOptions, momentum_inflow};
use danaus_dynamics::Multibody;
use danaus_dynamics::integrate::{IntegratorOptions, State, integrate};
use danaus_dynamics::wake::WAKE_AVERAGING_INSTANTS;
use danaus_kinematics::FlightKinematics;
use danaus_lie::so3::{self, Axis};
use danaus_lie::{Vec3, WingSide};

use crate::error::{ControlError, Result};
use crate::params::{Modulated, Params};
use crate::plant::{AtParams, FullPlant, Plant, PrescribedThorax, PrescribedWings};
use crate::trim::{Trim, TrimSpec, trim_full, trim_prescribed_thorax, trim_prescribed_wings};

/// The loosest relative tolerance of the fixed point `v = G(v)`: the inner trims converge
/// to a residual of 1e-8 ((63)) or 1e-7 ((62), (57)) in the state, which determines the
/// wingbeat's mean force, and so `G`, to about that; 1e-6 leaves a decade of margin.
/// [`WakeSpec::tolerance`] is `[dynamics.aero.induced] tolerance` but at least this.
pub const WAKE_TRIM_FLOOR: f64 = 1e-6;

/// The smallest `|v|` the relative tolerance is taken of (m/s): below it the test is
/// absolute (`1e-9 tol` m/s), so that a vanishing wake (vacuum, no force) converges.
pub const WAKE_SCALE_FLOOR_MPS: f64 = 1e-9;

/// Instants per wingbeat at which the trimmed pair's flapping angle is sampled for the
/// peak-to-peak amplitude of its disc ([`trimmed_disc`]).
pub const DISC_SAMPLES: usize = 720;

/// What the fixed point of the wake runs with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeSpec {
    /// Relative tolerance of `|G(v) - v|` (module documentation).
    pub tolerance: f64,
    /// The most trims (outer iterations) it takes.
    pub max_iterations: usize,
    /// The momentum balance's options (its own Newton tolerance and cap).
    pub induced: InducedFlowOptions,
    /// The pair's wing length `R` (m), the radius of its disc.
    pub span: f64,
    /// Air density (kg/m^3).
    pub air_density: f64,
}

impl WakeSpec {
    /// The spec of `[dynamics.aero.induced]` `options` for a pair of wing length `span` in
    /// air of density `air_density`: its `max_iterations`, its `tolerance` but at least
    /// [`WAKE_TRIM_FLOOR`].
    pub fn new(options: &InducedFlowOptions, span: f64, air_density: f64) -> Self {
        Self {
            tolerance: options.tolerance.max(WAKE_TRIM_FLOOR),
            max_iterations: options.max_iterations,
            induced: *options,
            span,
            air_density,
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`ControlError::InvalidInput`] naming the first bad field.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(ControlError::invalid(
                "[dynamics.aero.induced] tolerance",
                format!("{} must be positive", self.tolerance),
            ));
        }
        if self.max_iterations == 0 {
            return Err(ControlError::invalid(
                "[dynamics.aero.induced] max_iterations",
                "must be at least 1",
            ));
        }
        if !(self.span > 0.0 && self.span.is_finite()) {
            return Err(ControlError::invalid("span", "must be positive"));
        }
        if !(self.air_density >= 0.0 && self.air_density.is_finite()) {
            return Err(ControlError::invalid("air_density", "must be non-negative"));
        }
        Ok(())
    }
}

/// The momentum balance of one trimmed wingbeat ([`wingbeat_inflow`]), all in `F_B`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingbeatInflow {
    /// The pair's mean aerodynamic force on the insect (N).
    pub mean_force: Vec3,
    /// The mean free stream `R^T (wind - x_dot)` (m/s).
    pub mean_free_stream: Vec3,
    /// The disc the trimmed pair sweeps.
    pub disc: ActuatorDisc,
    /// The momentum solution `G(v)` of that force and free stream on the disc (m/s, the
    /// air's velocity at the disc).
    pub induced: Vec3,
}

/// The disc the pair sweeps on the kinematics of `plant` at `p`: `A = Phi R^2`
/// ([`ActuatorDisc::swept`], `Phi` the peak-to-peak flapping angle of the right wing over
/// [`DISC_SAMPLES`] instants of the wingbeat, `R` the wing length) with the normal
/// `exp(beta e2^) e1` of eq. (3) in `F_B`, as the free flight's wake takes it.
///
/// # Errors
/// [`ControlError::Aero`] for a disc the aerodynamics refuse (a pair that does not flap).
pub fn trimmed_disc<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    p: &Params,
    span: f64,
) -> Result<ActuatorDisc> {
    let k = Modulated::new(plant.kinematics(), *p);
    let period = k.period();
    let (lo, hi) = (0..DISC_SAMPLES)
        .map(|j| k.wing_angles(WingSide::Right, period * j as f64 / DISC_SAMPLES as f64)[0].phi)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let normal = so3::exp_axis(Axis::Y, k.stroke_plane_angle()) * Vec3::x();
    ActuatorDisc::swept(span, hi - lo, normal).map_err(|source| ControlError::Aero {
        context: "the trimmed pair's disc".into(),
        source,
    })
}

/// `G(v)` of the wingbeat of `plant` (which holds the induced velocity `v`) from `start`
/// at `p`: the pair's mean force and the mean free stream over the wingbeat (module
/// documentation) and their momentum solution on [`trimmed_disc`]. Models (57), (62),
/// (63): the force is the two wings' `Q_i F_i`, the pair's share of eq. (52).
///
/// # Errors
/// The integration's or an evaluation's error, the disc's, the momentum solve's.
pub fn wingbeat_inflow<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    start: &State<K, M>,
    p: &Params,
    integrator: &IntegratorOptions,
    spec: &WakeSpec,
) -> Result<WingbeatInflow> {
    let period = plant.period(p);
    let n = WAKE_AVERAGING_INSTANTS;
    let times: Vec<f64> = (1..=n).map(|j| period * j as f64 / n as f64).collect();
    let ode = AtParams { plant, p: *p };
    let sol = integrate(&ode, 0.0, start, &times, integrator)
        .map_err(|e| ControlError::dynamics("the trimmed wingbeat in its wake", e.into()))?;
    let body = plant.multibody();
    let wind = Vec3::from(body.options().wind);
    let (mut force, mut free_stream) = (Vec3::zeros(), Vec3::zeros());
    for (t, y) in times.iter().zip(&sol.states) {
        let e = plant
            .evaluate(*t, y, p)
            .map_err(|e| ControlError::dynamics("the trimmed wingbeat in its wake", e))?;
        let o = body.outputs(&e);
        force += o.wing_force_body[0] + o.wing_force_body[1];
        free_stream += e.configuration.r.tr_mul(&(wind - e.velocity.x_dot));
    }
    let (mean_force, mean_free_stream) = (force / n as f64, free_stream / n as f64);
    let disc = trimmed_disc(plant, p, spec.span)?;
    let solution = momentum_inflow(
        &disc,
        &mean_force,
        &mean_free_stream,
        spec.air_density,
        &spec.induced,
    )
    .map_err(|source| ControlError::Aero {
        context: "the trimmed wingbeat's momentum balance".into(),
        source,
    })?;
    Ok(WingbeatInflow {
        mean_force,
        mean_free_stream,
        disc,
        induced: solution.velocity,
    })
}

/// A trim with the wake at its fixed point ([`trim_in_wake`]).
#[derive(Debug, Clone)]
pub struct WakeTrim<T> {
    /// The trim at the fixed point's induced velocity.
    pub trim: T,
    /// The fixed point `v` (`F_B`, m/s): the induced velocity the trim flies in.
    pub induced: Vec3,
    /// The momentum balance of the trimmed wingbeat, `G(v)` in [`WingbeatInflow::induced`].
    pub inflow: WingbeatInflow,
    /// `|G(v) - v|` at the fixed point (m/s).
    pub residual: f64,
    /// The relative tolerance it met.
    pub tolerance: f64,
    /// Outer iterations (trims) taken.
    pub iterations: usize,
}

/// The summary of a [`WakeTrim`] (`trim.json`'s `wake`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WakeReport {
    /// The fixed point's induced velocity (`F_B`, m/s).
    pub induced_velocity_body_mps: [f64; 3],
    /// `|G(v) - v|` at the fixed point (m/s).
    pub residual_mps: f64,
    /// The relative tolerance it met.
    pub tolerance: f64,
    /// Outer iterations (trims) taken.
    pub iterations: usize,
    /// The pair's mean aerodynamic force on the insect over the trimmed wingbeat (`F_B`, N).
    #[serde(rename = "mean_pair_force_body_N")]
    pub mean_pair_force_body_n: [f64; 3],
    /// The disc area `Phi R^2` of the trimmed pair (m^2).
    pub disc_area_m2: f64,
    /// What the trim held: `"fixed point"` (the induced velocity, in `F_B`, is the
    /// momentum solution of the trimmed wingbeat).
    pub held: &'static str,
}

impl<T> WakeTrim<T> {
    /// Its [`WakeReport`].
    pub fn report(&self) -> WakeReport {
        WakeReport {
            induced_velocity_body_mps: self.induced.into(),
            residual_mps: self.residual,
            tolerance: self.tolerance,
            iterations: self.iterations,
            mean_pair_force_body_n: self.inflow.mean_force.into(),
            disc_area_m2: self.inflow.disc.area,
            held: "fixed point",
        }
    }
}

/// The trim at a held induced velocity `v` (warm-started from the previous outer
/// iteration's trim when there is one), with `G(v)`: what [`trim_in_wake`] iterates.
pub type TrimAt<'a, T> = dyn FnMut(&Vec3, Option<&T>) -> Result<(T, WingbeatInflow)> + 'a;

/// The fixed point `v = G(v)` of the wake (module documentation) from `v0`: `trim_at(v,
/// previous)` trims the plant holding the induced velocity `v` (warm-started from the
/// previous trim when there is one) and returns the trim with `G(v)`
/// ([`wingbeat_inflow`]).
///
/// ```
/// use danaus_aero::induced::InducedFlowOptions;
/// use danaus_control::trim::wake::{WakeSpec, WingbeatInflow, trim_in_wake};
/// use danaus_aero::induced::ActuatorDisc;
/// use danaus_lie::Vec3;
/// // A contraction G(v) = v / 2 + (0, 0, 1) standing in for the trims: v* = (0, 0, 2).
/// let spec = WakeSpec::new(&InducedFlowOptions::default(), 0.05, 1.225);
/// let disc = ActuatorDisc::new(1.0, Vec3::x())?;
/// let fixed = trim_in_wake(Vec3::zeros(), &spec, &mut |v: &Vec3, _: Option<&()>| {
///     let g = v / 2.0 + Vec3::z();
///     Ok(((), WingbeatInflow { mean_force: Vec3::zeros(), mean_free_stream: Vec3::zeros(),
///                              disc, induced: g }))
/// })?;
/// assert!((fixed.induced - Vec3::new(0.0, 0.0, 2.0)).norm() < 1e-5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// An invalid spec; `trim_at`'s errors (naming the outer iteration);
/// [`ControlError::NoConvergence`] naming `[dynamics.aero.induced] max_iterations` when
/// the fixed point does not converge within [`WakeSpec::max_iterations`] trims.
pub fn trim_in_wake<T>(
    v0: Vec3,
    spec: &WakeSpec,
    trim_at: &mut TrimAt<'_, T>,
) -> Result<WakeTrim<T>> {
    spec.validate()?;
    let mut v = v0;
    let mut previous: Option<T> = None;
    let mut mixing: Option<(Vec3, Vec3)> = None; // (G(v_prev), residual_prev)
    let mut change = f64::INFINITY;
    for iteration in 1..=spec.max_iterations {
        let (trim, inflow) = trim_at(&v, previous.as_ref())
            .map_err(|e| e.within(format!("trim with the wake, outer iteration {iteration}")))?;
        let g = inflow.induced;
        let residual = g - v;
        change = residual.norm();
        if !change.is_finite() {
            return Err(ControlError::NonFinite {
                what: format!("the wake's induced velocity at outer iteration {iteration}"),
            });
        }
        if change <= spec.tolerance * g.norm().max(WAKE_SCALE_FLOOR_MPS) {
            return Ok(WakeTrim {
                trim,
                induced: v,
                inflow,
                residual: change,
                tolerance: spec.tolerance,
                iterations: iteration,
            });
        }
        let next = match mixing {
            Some((g_prev, r_prev)) => {
                let dr = residual - r_prev;
                let d2 = dr.norm_squared();
                if d2 > 0.0 {
                    g - residual.dot(&dr) / d2 * (g - g_prev)
                } else {
                    g
                }
            }
            None => g,
        };
        mixing = Some((g, residual));
        previous = Some(trim);
        v = next;
    }
    Err(ControlError::NoConvergence {
        iterations: spec.max_iterations,
        residual: change,
        tolerance: spec.tolerance,
        reason: format!(
            "the wake's fixed point v = G(v) (|G(v) - v| in m/s, relative tolerance) did not \
             converge within [dynamics.aero.induced] max_iterations = {}; raise it or \
             `tolerance`",
            spec.max_iterations
        ),
    })
}

/// One outer iteration's trim on the body holding the iterate's induced velocity, from the
/// previous iteration's trim (`None` at the first).
type HeldTrim<'a, const K: usize, const M: usize> =
    dyn Fn(&Multibody, Option<&Trim<K, M>>) -> Result<(Trim<K, M>, WingbeatInflow)> + 'a;

/// [`trim_in_wake`] with each outer iteration's trim `trim_at(b, previous)` run on a clone
/// `b` of `body` holding the iterate's induced velocity (`F_B`); the result's `iterations`
/// and `wall_time_s` are the sums over the outer iterations' trims.
fn in_wake<const K: usize, const M: usize>(
    body: &Multibody,
    wake: &WakeSpec,
    v0: Vec3,
    trim_at: &HeldTrim<'_, K, M>,
) -> Result<WakeTrim<Trim<K, M>>> {
    let mut total = (0, 0.0);
    let mut w = trim_in_wake(v0, wake, &mut |v, previous: Option<&Trim<K, M>>| {
        let b = body
            .clone()
            .with_induced_flow(*v)
            .map_err(|e| ControlError::dynamics("the held induced flow", e))?;
        let (t, inflow) = trim_at(&b, previous)?;
        total.0 += t.iterations;
        total.1 += t.wall_time_s;
        Ok((t, inflow))
    })?;
    (w.trim.iterations, w.trim.wall_time_s) = total;
    Ok(w)
}

/// [`trim_prescribed_thorax`] of (63) with the wake at its fixed point from `v0`
/// ([`trim_in_wake`]): each outer iteration trims `body` holding `v` (warm-started from
/// the previous trim; for a free set with more unknowns than conditions the
/// minimum-change trim is the one nearest the previous iteration's). The result's
/// `iterations` and `wall_time_s` are the sums over the outer iterations' trims.
///
/// # Errors
/// As [`trim_in_wake`] and [`trim_prescribed_thorax`].
pub fn trim_prescribed_thorax_in_wake(
    body: &Multibody,
    kinematics: &FlightKinematics,
    y_guess: &State<0, 6>,
    p_guess: &Params,
    spec: &TrimSpec,
    wake: &WakeSpec,
    v0: Vec3,
) -> Result<WakeTrim<Trim<0, 6>>> {
    in_wake(body, wake, v0, &|b, previous| {
        let (y, p) = previous.map_or((*y_guess, *p_guess), |t| (t.start, t.params));
        let plant = PrescribedThorax::new(b, kinematics);
        let t = trim_prescribed_thorax(&plant, &y, &p, spec)?;
        let inflow = wingbeat_inflow(&plant, &t.start, &t.params, &spec.integrator, wake)?;
        Ok((t, inflow))
    })
}

/// [`trim_prescribed_wings`] of (62) with the wake at its fixed point from `v0`, as
/// [`trim_prescribed_thorax_in_wake`].
///
/// # Errors
/// As [`trim_in_wake`] and [`trim_prescribed_wings`].
pub fn trim_prescribed_wings_in_wake(
    body: &Multibody,
    kinematics: &FlightKinematics,
    y_guess: &State<1, 9>,
    p_guess: &Params,
    spec: &TrimSpec,
    wake: &WakeSpec,
    v0: Vec3,
) -> Result<WakeTrim<Trim<1, 9>>> {
    in_wake(body, wake, v0, &|b, previous| {
        let (y, p) = previous.map_or((*y_guess, *p_guess), |t| (t.start, t.params));
        let plant = PrescribedWings::new(b, kinematics);
        let t = trim_prescribed_wings(&plant, &y, &p, spec)?;
        let inflow = wingbeat_inflow(&plant, &t.start, &t.params, &spec.integrator, wake)?;
        Ok((t, inflow))
    })
}

/// [`trim_full`] of (57) with the wake at its fixed point from `v0`, as
/// [`trim_prescribed_thorax_in_wake`] (`y_guess` the (62) start; a warm start takes the
/// previous trim's thorax state, [`FullPlant::thorax`]).
///
/// # Errors
/// As [`trim_in_wake`] and [`trim_full`].
pub fn trim_full_in_wake(
    body: &Multibody,
    kinematics: &FlightKinematics,
    y_guess: &State<1, 9>,
    p_guess: &Params,
    spec: &TrimSpec,
    wake: &WakeSpec,
    v0: Vec3,
) -> Result<WakeTrim<Trim<4, 18>>> {
    in_wake(body, wake, v0, &|b, previous| {
        let (y, p) = previous.map_or((*y_guess, *p_guess), |t| {
            (FullPlant::thorax(&t.start), t.params)
        });
        let plant = FullPlant::new(b, kinematics);
        let t = trim_full(&plant, &y, &p, spec)?;
        let inflow = wingbeat_inflow(&plant, &t.start, &t.params, &spec.integrator, wake)?;
        Ok((t, inflow))
    })
}
