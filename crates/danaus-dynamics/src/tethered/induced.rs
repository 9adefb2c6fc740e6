//! The induced flow of a tethered insect: the momentum (actuator-disc) downwash of every
//! wing pair as a fixed point of the blade-element wingbeat
//! ([`danaus_aero::induced::momentum_inflow`]; `docs/aerodynamics.md`).
//!
//! Per pair, in the order of [`danaus_morphology::Insect::wing_pairs`] (fore first):
//!
//! 1. the disc is the area the pair sweeps, `A = Phi R^2`
//!    ([`danaus_aero::induced::ActuatorDisc::swept`]): `R` the pair's span, `Phi` the
//!    peak-to-peak flapping amplitude of its right wing over the averaging instants; its
//!    normal is the flapping axis `exp(beta e2^) e1` of eq. (3) turned into `F_I` by the
//!    held attitude (the normal of the stroke plane the span sweeps when `psi = 0`, the
//!    mean stroke plane otherwise). The balance itself does not use the normal (the wake
//!    leaves opposite to the force), the tandem geometry does;
//! 2. starting from `v_i = 0`, run one wingbeat with `v_i` (and, for a hind pair, the fore
//!    pair's wake) added to the wind every blade element of the pair sees (the wind enters
//!    [`danaus_aero::QuasiSteadyModel::wing_load`] in `F_I` as the air's velocity, so the
//!    induced velocity is the air's velocity at the disc, uniform over it), take the pair's
//!    cycle-mean force `F` in `F_I` and solve the momentum balance for the disc with the
//!    free stream `wind + wake - x_dot`;
//! 3. repeat (Anderson mixing of depth one, i.e. the secant method along the residual)
//!    until the momentum solution `G(v_i)` differs from `v_i` by at most
//!    `tol max(|G(v_i)|, 1e-9 m/s)`, `tol` the `[dynamics.aero.induced] tolerance` but at
//!    least [`FIXED_POINT_FLOOR`] ([`fixed_point_tolerance`]), at most
//!    `max_iterations` wingbeats; `v_i` is reported and run. A fixed point that does not
//!    converge is [`TetheredError::InducedFlow`] naming those keys.
//!
//! Tandem pairs (`tandem_interaction`): the hind disc sees the fore pair's converged wake
//! [`danaus_aero::induced::tandem_wake`], the overlap and separation from
//! [`danaus_aero::induced::tandem_geometry`] with the disc centres at the pairs' hinge
//! midpoints (`(mu_x, 0, mu_z)`, in `F_I`) and the wake along the fore induced velocity.
//! The fore pair does not see the hind pair's flow (the upstream influence is neglected).

use danaus_aero::induced::{
    ActuatorDisc, InducedFlowOptions, InflowSolution, induced_power, momentum_inflow,
    tandem_geometry, tandem_wake,
};
use danaus_lie::so3::{self, Axis};
use danaus_lie::{Mat3, Vec3};
use serde::Serialize;

use super::held::wing_instant_si;
use super::{TetheredError, TetheredWing};

/// The converged induced flow of one wing pair, as `loads.json` reports it (SI units and
/// `F_I` always: the induced velocity has no non-dimensional form here).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct PairInflow {
    /// The pair's name (`fore`, `hind`, ... from the species file).
    pub pair: String,
    /// Disc area `A = Phi R^2` (m^2).
    pub disc_area_m2: f64,
    /// Peak-to-peak flapping amplitude `Phi` (deg).
    pub stroke_amplitude_deg: f64,
    /// Disc normal (the flapping axis) in `F_I`.
    pub disc_normal_inertial: [f64; 3],
    /// The pair's induced velocity `v_i` in `F_I` (m/s, the air's velocity at the disc).
    pub induced_velocity_mps: [f64; 3],
    /// The fore pair's wake at this disc in `F_I` (m/s; zero for the fore pair).
    pub fore_wake_mps: [f64; 3],
    /// The fraction of this disc in the fore wake (0 for the fore pair).
    pub overlap: f64,
    /// The pair's cycle-mean force magnitude `T = |F|` at the fixed point (N).
    pub thrust_N: f64,
    /// `k T |v_i|`, the induced power with the induced-power factor `k` (W).
    pub induced_power_W: f64,
    /// `-F . v_i`, the work rate of the pair's mean force on the induced flow (W): the
    /// share of the blade-element power that the wake adds at fixed forces (equal to
    /// `T |v_i|` at the exact fixed point, where `v_i` is opposite to `F`).
    pub wake_work_W: f64,
    /// Fixed-point iterations (blade-element wingbeats) taken.
    pub iterations: usize,
    /// The fixed point's residual `|G(v_i) - v_i|` at the reported `v_i` (m/s).
    pub residual_mps: f64,
    /// The momentum balance's own relative residual at the last solve.
    pub momentum_residual: f64,
}

impl PairInflow {
    /// The report of a pair at rest in still air: no disc, no induced flow.
    fn at_rest(pair: &str) -> Self {
        Self {
            pair: pair.to_string(),
            disc_area_m2: 0.0,
            stroke_amplitude_deg: 0.0,
            disc_normal_inertial: [0.0; 3],
            induced_velocity_mps: [0.0; 3],
            fore_wake_mps: [0.0; 3],
            overlap: 0.0,
            thrust_N: 0.0,
            induced_power_W: 0.0,
            wake_work_W: 0.0,
            iterations: 0,
            residual_mps: 0.0,
            momentum_residual: 0.0,
        }
    }
}

/// A wing pair's geometry for its disc: the indices of its two wings in the wing list,
/// its span, stroke-plane angle `beta` and right-wing flapping law.
pub struct PairGeometry<'a> {
    /// The pair's name.
    pub name: String,
    /// Indices of its wings in the list handed to [`solve_inflow`].
    pub wings: [usize; 2],
    /// Wing length `R` (m).
    pub span: f64,
    /// Stroke-plane angle `beta` (rad).
    pub beta: f64,
    /// The flapping angle `phi(t)` of its right wing (rad).
    pub phi: Box<dyn Fn(f64) -> f64 + 'a>,
}

/// The held state the fixed point runs in.
pub struct InflowSetting<'a> {
    /// Attitude `R` (`F_B -> F_I`).
    pub attitude: &'a Mat3,
    /// Held velocity `x_dot` (`F_I`).
    pub velocity: &'a Vec3,
    /// Wind (`F_I`).
    pub wind: &'a Vec3,
    /// Air density (kg/m^3).
    pub air_density: f64,
    /// The averaging instants (s).
    pub times: &'a [f64],
}

/// Solves the induced flow of every pair (see the [module documentation](self)); returns
/// per wing the air velocity to add to the wind (`F_I`) and per pair its report.
///
/// # Errors
/// [`TetheredError::InducedFlow`] naming `[dynamics.aero.induced]` `max_iterations` /
/// `tolerance` when a fixed point does not converge; [`TetheredError::Aero`] for a disc
/// the aerodynamics refuses (a zero stroke amplitude: `disc.stroke_amplitude`) or a failed
/// momentum solve.
pub fn solve_inflow(
    wings: &[TetheredWing<'_>],
    pairs: &[PairGeometry<'_>],
    setting: &InflowSetting<'_>,
    options: &InducedFlowOptions,
) -> Result<(Vec<Vec3>, Vec<PairInflow>), TetheredError> {
    let mut extra = vec![Vec3::zeros(); wings.len()];
    let mut reports = Vec::with_capacity(pairs.len());
    let mut fore: Option<(ActuatorDisc, Vec3, InflowSolution)> = None;
    let r = setting.attitude;
    for pair in pairs {
        let (lo, hi) = setting
            .times
            .iter()
            .map(|&t| (pair.phi)(t))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p), b.max(p))
            });
        let amplitude = hi - lo;
        let normal = r * (so3::exp_axis(Axis::Y, pair.beta) * Vec3::x());
        if amplitude == 0.0 {
            // A pair that does not flap sweeps no disc. At rest in still air it has no
            // force and induces nothing; with a force the disc is undefined and
            // `ActuatorDisc::swept` refuses it (naming `disc.stroke_amplitude`).
            let still = setting.wind - setting.velocity;
            let force = pair_mean_force(wings, &pair.wings, setting, setting.wind);
            if force == Vec3::zeros() && still == Vec3::zeros() {
                reports.push(PairInflow::at_rest(&pair.name));
                continue;
            }
        }
        let disc = ActuatorDisc::swept(pair.span, amplitude, normal)?;
        let root = wings[pair.wings[0]].root;
        let centre = r * Vec3::new(root.x, 0.0, root.z);
        let (wake, overlap) = match (&fore, options.tandem_interaction) {
            (Some((fore_disc, fore_centre, fore_solution)), true)
                if fore_solution.magnitude() > 0.0 =>
            {
                let (overlap, separation) = tandem_geometry(
                    fore_disc,
                    fore_centre,
                    &disc,
                    &centre,
                    &fore_solution.velocity,
                )?;
                (
                    tandem_wake(fore_solution, overlap, separation, fore_disc)?,
                    overlap,
                )
            }
            _ => (Vec3::zeros(), 0.0),
        };
        let free_stream = setting.wind + wake - setting.velocity;
        // The fixed point v = G(v), G the momentum solution of the pair's mean force at
        // v, by Anderson mixing of depth one (the secant method along the residual; plain
        // iteration contracts only by about 0.6 per wingbeat here). It stops when the
        // plain step's change |G(v) - v| is within the tolerance; v (whose force was
        // computed) is the one reported and run.
        let mut v = Vec3::zeros();
        let mut previous: Option<(Vec3, Vec3)> = None; // (G(v_prev), residual_prev)
        let mut outcome = None;
        let (mut change, mut solution) = (f64::INFINITY, InflowSolution::ZERO);
        for iteration in 1..=options.max_iterations {
            let air = setting.wind + wake + v;
            let force = pair_mean_force(wings, &pair.wings, setting, &air);
            solution = momentum_inflow(&disc, &force, &free_stream, setting.air_density, options)?;
            let g = solution.velocity;
            let residual = g - v;
            change = residual.norm();
            if change <= fixed_point_tolerance(options) * g.norm().max(1e-9) {
                outcome = Some((iteration, force));
                break;
            }
            let next = match previous {
                Some((g_prev, r_prev)) => {
                    let dr = residual - r_prev;
                    let d2 = dr.norm_squared();
                    if d2 > 0.0 {
                        let theta = residual.dot(&dr) / d2;
                        g - theta * (g - g_prev)
                    } else {
                        g
                    }
                }
                None => g,
            };
            previous = Some((g, residual));
            v = next;
        }
        let Some((iterations, force)) = outcome else {
            return Err(TetheredError::InducedFlow {
                pair: pair.name.clone(),
                max_iterations: options.max_iterations,
                change,
                tolerance: fixed_point_tolerance(options),
            });
        };
        let thrust = force.norm();
        for &w in &pair.wings {
            extra[w] = wake + v;
        }
        reports.push(PairInflow {
            pair: pair.name.clone(),
            disc_area_m2: disc.area,
            stroke_amplitude_deg: amplitude.to_degrees(),
            disc_normal_inertial: disc.normal.into(),
            induced_velocity_mps: v.into(),
            fore_wake_mps: wake.into(),
            overlap,
            thrust_N: thrust,
            induced_power_W: induced_power(options.induced_power_factor, thrust, &v),
            wake_work_W: -force.dot(&v),
            iterations,
            residual_mps: change,
            momentum_residual: solution.residual,
        });
        if fore.is_none() {
            fore = Some((disc, centre, solution));
        }
    }
    Ok((extra, reports))
}

/// The lowest relative change the wingbeat fixed point is asked for: the momentum solve
/// stops at its own relative residual (`tolerance`, 1e-12 by default), so `G` is known
/// only to about that, and the secant step divides differences of `G`; below 1e-9 the
/// iteration would chase that noise.
pub const FIXED_POINT_FLOOR: f64 = 1e-9;

/// The fixed point's relative tolerance: `[dynamics.aero.induced] tolerance`, at least
/// [`FIXED_POINT_FLOOR`].
pub fn fixed_point_tolerance(options: &InducedFlowOptions) -> f64 {
    options.tolerance.max(FIXED_POINT_FLOOR)
}

/// The cycle-mean force (N, `F_I`) of the wings `pair` over the instants of `setting`, the
/// blade elements seeing the air velocity `air` (`F_I`).
fn pair_mean_force(
    wings: &[TetheredWing<'_>],
    pair: &[usize; 2],
    setting: &InflowSetting<'_>,
    air: &Vec3,
) -> Vec3 {
    let mut f = Vec3::zeros();
    for &t in setting.times {
        for &w in pair {
            f += wing_instant_si(&wings[w], setting.attitude, setting.velocity, air, t);
        }
    }
    setting.attitude * f / setting.times.len() as f64
}
