//! Momentum (actuator-disc) induced flow of a wing pair: the wake's mean downwash.
//!
//! Not in the paper, whose blade elements see the free stream only. A wing pair that
//! produces a cycle-mean force `F` on the insect pushes the air the other way; momentum
//! theory spreads that momentum flux over the area the pair sweeps, the *actuator disc*,
//! and gives the mean induced velocity `v_i` that every blade element should add to its
//! relative velocity (the wiring into the loads is the facade's).
//!
//! - [`ActuatorDisc`]: the disc, in particular [`ActuatorDisc::swept`], the two sectors
//!   a pair sweeps (Ellington 1984);
//! - [`momentum_inflow`]: Glauert's momentum balance `|v_i| = T / (2 rho A |V + v_i|)`,
//!   `v_i` opposite to the force, solved by a safeguarded Newton iteration
//!   ([`InflowSolution`] reports the residual and the iterations);
//! - [`induced_power`]: `P_i = k T |v_i|` with Ellington's induced-power factor `k`;
//! - [`tandem_wake`], [`tandem_geometry`]: the fore pair's wake at the hind disc;
//! - [`DynamicInflow`]: the first-order inflow state of rotorcraft flight dynamics (Pitt &
//!   Peters 1981), whose fixed point is the momentum solution.
//!
//! Equations, sources and validity: `docs/aerodynamics.md` of the workspace.

mod dynamic;
mod tandem;

pub use dynamic::DynamicInflow;
pub use tandem::{circle_overlap_fraction, tandem_geometry, tandem_wake, wake_development};

use danaus_lie::Vec3;
use serde::{Deserialize, Serialize};

use crate::AeroError;

/// Ellington's (1984, Phil. Trans. R. Soc. Lond. B 305, part V) induced-power factor
/// `k = 1.2`: the induced power of a real flapping wake over the ideal `T v_i` of a
/// uniform, steady one, for its non-uniform downwash, tip losses and pulsed (temporal)
/// variation. Nabawy & Crowther (2014, J. R. Soc. Interface 11: 20131196) derive about
/// 1.07 for the spanwise non-uniformity alone, so 1.2 is the whole-wake value.
pub const DEFAULT_INDUCED_POWER_FACTOR: f64 = 1.2;

/// Default iteration cap of the momentum balance; the safeguarded Newton iteration
/// converges quadratically, in well under ten steps for the cases of the tests.
pub const DEFAULT_MAX_ITERATIONS: usize = 50;

/// Default relative residual of the momentum balance, `|2 rho A |V + v_i| v_i - T| / T`.
pub const DEFAULT_TOLERANCE: f64 = 1e-12;

/// An actuator disc: the area `A` a wing pair sweeps and the unit normal of its (mean
/// stroke) plane.
///
/// ```
/// use danaus_aero::induced::ActuatorDisc;
/// use danaus_aero::Vec3;
/// // A pair of wings of length 61 mm sweeping 120 deg each: two sectors, A = Phi R^2.
/// let disc = ActuatorDisc::swept(0.061, 120f64.to_radians(), Vec3::new(0.0, 0.0, -1.0))?;
/// assert!((disc.area - 120f64.to_radians() * 0.061 * 0.061).abs() < 1e-15);
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActuatorDisc {
    /// Disc area `A` (m^2), positive.
    pub area: f64,
    /// Unit normal of the disc (the mean stroke-plane normal), in the frame of the forces
    /// and velocities handed to [`momentum_inflow`].
    pub normal: Vec3,
}

impl ActuatorDisc {
    /// A disc of area `area` (m^2) and normal `normal` (normalised here).
    ///
    /// # Errors
    /// [`AeroError::InvalidDisc`] for an area that is not positive and finite, or a normal
    /// that is zero or not finite.
    pub fn new(area: f64, normal: Vec3) -> Result<Self, AeroError> {
        if !(area.is_finite() && area > 0.0) {
            return Err(AeroError::InvalidDisc {
                field: "disc.area",
                value: area,
                reason: "must be positive and finite (m^2)",
            });
        }
        let n = normal.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(AeroError::InvalidDisc {
                field: "disc.normal",
                value: n,
                reason: "must be a finite non-zero vector",
            });
        }
        Ok(Self {
            area,
            normal: normal / n,
        })
    }

    /// The area a mirror pair of wings of length `span` = R (m) sweeps in its stroke plane
    /// with the peak-to-peak stroke amplitude `stroke_amplitude` = Phi (rad): two sectors of
    /// radius R and angle Phi, `A = 2 (Phi / 2) R^2 = Phi R^2`. This is Ellington's (1984,
    /// part V) disc for "normal hovering": the wake is fed only where the wings pass, so a
    /// pair with a partial stroke loads a partial disc, not the full circle `pi R^2` of
    /// Weis-Fogh (1973) (the two agree at `Phi = pi`). The radius is the wing length from
    /// the hinge; the hinges' offset from the body axis (half the thorax width) is
    /// neglected, as in Ellington's disc.
    ///
    /// # Errors
    /// [`AeroError::InvalidDisc`] for a span that is not positive and finite, or an
    /// amplitude outside `(0, pi]` (beyond `pi` the two sectors overlap), and the errors
    /// of [`Self::new`].
    pub fn swept(span: f64, stroke_amplitude: f64, normal: Vec3) -> Result<Self, AeroError> {
        if !(span.is_finite() && span > 0.0) {
            return Err(AeroError::InvalidDisc {
                field: "disc.span",
                value: span,
                reason: "must be positive and finite (m)",
            });
        }
        if !(stroke_amplitude.is_finite()
            && stroke_amplitude > 0.0
            && stroke_amplitude <= std::f64::consts::PI)
        {
            return Err(AeroError::InvalidDisc {
                field: "disc.stroke_amplitude",
                value: stroke_amplitude,
                reason: "must lie in (0, pi] rad (peak to peak; beyond pi the sectors overlap)",
            });
        }
        Self::new(stroke_amplitude * span * span, normal)
    }

    /// The radius of the circle of the same area, `sqrt(A / pi)` (m), used where a formula
    /// needs a circular disc (the apparent mass, the tandem overlap).
    pub fn equivalent_radius(&self) -> f64 {
        (self.area / std::f64::consts::PI).sqrt()
    }

    /// The hover induced velocity `v_h = sqrt(T / (2 rho A))` (m/s) of a thrust `T >= 0`
    /// (N) in air of density `rho >= 0`; zero when either is zero.
    pub fn hover_velocity(&self, thrust: f64, rho: f64) -> f64 {
        if thrust <= 0.0 || rho <= 0.0 {
            0.0
        } else {
            (thrust / (2.0 * rho * self.area)).sqrt()
        }
    }
}

/// Options of the induced flow (TOML table `[aero.induced]`); every field has a default
/// and unknown keys are rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InducedFlowOptions {
    /// Add the momentum-theory induced velocity of each wing pair to its blade elements'
    /// relative velocity (default `false`: the paper's model; the `extended` profile turns
    /// it on).
    pub enabled: bool,
    /// Induced-power factor `k` of `P_i = k T v_i` (default
    /// [`DEFAULT_INDUCED_POWER_FACTOR`] = 1.2, Ellington 1984); at least 1 (the ideal,
    /// uniform wake).
    pub induced_power_factor: f64,
    /// Let the hind pair of a tandem (four-winged) insect see the fore pair's wake where
    /// their discs overlap ([`tandem_wake`]; default `true`, used only when `enabled`).
    pub tandem_interaction: bool,
    /// Iteration cap of the momentum balance (default [`DEFAULT_MAX_ITERATIONS`]).
    pub max_iterations: usize,
    /// Relative residual at which the momentum balance stops (default
    /// [`DEFAULT_TOLERANCE`]), in `(0, 1e-3]`.
    pub tolerance: f64,
    /// How a free flight's wake follows the insect (default [`FreeFlightWake::Wingbeat`]).
    pub free_flight: FreeFlightWake,
}

/// How the induced flow evolves in a free flight (TOML `free_flight`, kebab-case); both
/// start from the momentum fixed point of the tethered start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FreeFlightWake {
    /// Held at the start's solution, fixed in the body frame.
    Frozen,
    /// Updated at every wingbeat end: the [`DynamicInflow`] state advanced over the
    /// wingbeat with the pair's mean force and the mean free stream of that wingbeat, so
    /// that in a periodic flight it relaxes to the momentum solution of the wingbeat
    /// (default).
    #[default]
    Wingbeat,
}

impl Default for InducedFlowOptions {
    fn default() -> Self {
        Self {
            enabled: false,
            induced_power_factor: DEFAULT_INDUCED_POWER_FACTOR,
            tandem_interaction: true,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            tolerance: DEFAULT_TOLERANCE,
            free_flight: FreeFlightWake::default(),
        }
    }
}

impl InducedFlowOptions {
    /// Check every field.
    ///
    /// # Errors
    /// [`AeroError::InvalidOption`] naming the field (`induced.*`).
    pub fn validate(&self) -> Result<(), AeroError> {
        if !(self.induced_power_factor.is_finite()
            && (1.0..=3.0).contains(&self.induced_power_factor))
        {
            return Err(AeroError::InvalidOption {
                field: "induced.induced_power_factor",
                value: self.induced_power_factor,
                reason: "must lie in [1, 3] (1 is the ideal uniform wake)",
            });
        }
        if self.max_iterations == 0 || self.max_iterations > 10_000 {
            return Err(AeroError::InvalidOption {
                field: "induced.max_iterations",
                value: self.max_iterations as f64,
                reason: "must lie in 1..=10000",
            });
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance <= 1e-3) {
            return Err(AeroError::InvalidOption {
                field: "induced.tolerance",
                value: self.tolerance,
                reason: "must lie in (0, 1e-3]",
            });
        }
        Ok(())
    }
}

/// The converged momentum balance of [`momentum_inflow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InflowSolution {
    /// The mean induced velocity of the air at the disc, `v_i` (m/s), opposite to the
    /// force, in the frame of the inputs.
    pub velocity: Vec3,
    /// Iterations the safeguarded Newton iteration took (0 for the trivial cases).
    pub iterations: usize,
    /// The relative residual `|2 rho A |V + v_i| |v_i| - T| / T` at the solution (0 for
    /// the trivial cases).
    pub residual: f64,
}

impl InflowSolution {
    /// No induced flow (zero force or vacuum).
    pub const ZERO: InflowSolution = InflowSolution {
        velocity: Vec3::new(0.0, 0.0, 0.0),
        iterations: 0,
        residual: 0.0,
    };

    /// `|v_i|` (m/s).
    pub fn magnitude(&self) -> f64 {
        self.velocity.norm()
    }
}

fn finite_vector(field: &'static str, v: &Vec3) -> Result<(), AeroError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(AeroError::InvalidDisc {
            field,
            value: v.norm(),
            reason: "must be finite",
        })
    }
}

/// The momentum-theory induced velocity of a disc carrying the mean force
/// `mean_force_on_insect` = F (N) in the free stream `air_velocity_at_disc` = V (m/s, the
/// wind minus the body's velocity: the air's velocity relative to the disc, in the same
/// frame as the force), in air of density `rho` (kg/m^3).
///
/// The air is pushed opposite to the force: `v_i = -|v_i| F / T`, `T = |F|`, and Glauert's
/// (1926, ARC R&M 1111) momentum balance through the disc reads
/// `T = 2 rho A |V + v_i| |v_i|`, the mass flow `rho A |V + v_i|` given twice the induced
/// velocity in the far wake. In hover (`V = 0`) it is `|v_i| = v_h = sqrt(T / (2 rho A))`;
/// in axial climb at speed `V_c` it is `|v_i| = -V_c / 2 + sqrt(V_c^2 / 4 + v_h^2)`; at high
/// advance ratio `|v_i| -> T / (2 rho A |V|)`. The scalar balance
/// `h(v) = 2 rho A v |V - v F/T| - T` is solved for `v >= 0` by Newton's method safeguarded
/// by bisection on a bracket `[0, max(V.F/T, 0) + v_h]` that always holds a root (there
/// `|V - v F/T| >= v_h`); the start is the Glauert estimate `v_h^2 / sqrt(v_h^2 + |V|^2)`.
/// In the vortex-ring state (descent along the force slower than about `2 v_h`) momentum
/// theory does not hold and the root found is merely the one the iteration reaches.
///
/// Zero force or zero density give [`InflowSolution::ZERO`]. Never allocates.
///
/// ```
/// use danaus_aero::induced::{ActuatorDisc, InducedFlowOptions, momentum_inflow};
/// use danaus_aero::Vec3;
/// let disc = ActuatorDisc::new(0.01, Vec3::new(0.0, 0.0, -1.0))?;
/// let up = Vec3::new(0.0, 0.0, -1e-3); // 1 mN upward (NED)
/// let hover = momentum_inflow(&disc, &up, &Vec3::zeros(), 1.225, &InducedFlowOptions::default())?;
/// let v_h = (1e-3 / (2.0 * 1.225 * 0.01f64)).sqrt();
/// assert!((hover.velocity.z - v_h).abs() < 1e-12 * v_h); // downwash, +e3
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
///
/// # Errors
/// [`AeroError::InvalidDensity`] for a negative or non-finite density,
/// [`AeroError::InvalidDisc`] for a non-finite force or velocity, the errors of
/// [`InducedFlowOptions::validate`], and [`AeroError::InflowNotConverged`] when the
/// residual is still above `options.tolerance` after `options.max_iterations`.
pub fn momentum_inflow(
    disc: &ActuatorDisc,
    mean_force_on_insect: &Vec3,
    air_velocity_at_disc: &Vec3,
    rho: f64,
    options: &InducedFlowOptions,
) -> Result<InflowSolution, AeroError> {
    options.validate()?;
    if !(rho.is_finite() && rho >= 0.0) {
        return Err(AeroError::InvalidDensity { density: rho });
    }
    finite_vector("force", mean_force_on_insect)?;
    finite_vector("air_velocity", air_velocity_at_disc)?;
    let thrust = mean_force_on_insect.norm();
    if thrust == 0.0 || rho == 0.0 {
        return Ok(InflowSolution::ZERO);
    }
    let along = mean_force_on_insect / thrust;
    let a = air_velocity_at_disc.dot(&along);
    let speed2 = air_velocity_at_disc.norm_squared();
    let c = 2.0 * rho * disc.area;
    let v_h = (thrust / c).sqrt();
    // |V - v f| for the magnitude v along -f.
    let g = |v: f64| (speed2 - 2.0 * a * v + v * v).max(0.0).sqrt();
    let h = |v: f64| c * v * g(v) - thrust;
    let (mut lo, mut hi) = (0.0, a.max(0.0) + v_h);
    let mut v = (v_h * v_h / (v_h * v_h + speed2).sqrt()).clamp(lo, hi);
    let mut residual = f64::INFINITY;
    for iteration in 0..=options.max_iterations {
        let hv = h(v);
        residual = hv.abs() / thrust;
        if residual <= options.tolerance {
            return Ok(InflowSolution {
                velocity: -v * along,
                iterations: iteration,
                residual,
            });
        }
        if iteration == options.max_iterations {
            break;
        }
        if hv < 0.0 {
            lo = v;
        } else {
            hi = v;
        }
        let gv = g(v);
        let slope = if gv > 0.0 {
            c * (gv + v * (v - a) / gv)
        } else {
            0.0
        };
        let newton = v - hv / slope;
        v = if slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    Err(AeroError::InflowNotConverged {
        iterations: options.max_iterations,
        residual,
        tolerance: options.tolerance,
    })
}

/// The induced power `P_i = k T |v_i|` (W) of a disc carrying the thrust `thrust` = T (N)
/// with the induced velocity `v_i`; `k` the induced-power factor
/// ([`InducedFlowOptions::induced_power_factor`]). With `k = 1` it is the kinetic-energy
/// flux momentum theory puts into the wake beyond the work done on the free stream.
pub fn induced_power(k: f64, thrust: f64, v_i: &Vec3) -> f64 {
    k * thrust * v_i.norm()
}
