//! A trim family over forward speed, climb rate and turn rate, with the per-wingbeat LQR
//! gains scheduled over it.
//!
//! Each member is a trim of the free model ((62) or (57)) for the commanded velocity
//! `(u, 0, -c)` (F_I, NED: `u` the forward speed, `c` the climb rate) at the turn rate
//! `r` (a coordinated turn, [`crate::trim::turn`], when `r` is not zero), warm-started
//! from its neighbour on the grid, and the discrete LQR of its wingbeat map
//! `e_{k+1} = A e_k + B u_k` in the rotating frame ([`crate::trim::turn::linearise_turn`],
//! [`crate::lqr()`]). The schedule interpolates trilinearly in `(u, c, r)` the trimmed
//! parameters `p*`, the trimmed start `z*` (in the tangent space of the nearest-corner
//! member: `z* = z_0 (+) sum w_i (z_i (-) z_0)`) and the gain `K`, then turns the result
//! to a heading `psi` about the inertial vertical.
//!
//! The turn is exact: the models' dynamics do not depend on the position or on the
//! heading (gravity is vertical, the air is still or uniform), so the trimmed orbit
//! rotated by `R_z(psi)` (position, velocity and thorax attitude; the body rates and
//! the joint coordinates are body-relative) is again an orbit with the mean velocity
//! rotated, and the law `p = sat(p* - K e)` carries over with the velocity columns of
//! `K` times `R_z(psi)^T` (the velocity error is in F_I, the attitude error
//! `log(R*^T R)` and the rates in F_B).

use std::time::Instant;

use danaus_dynamics::integrate::State;
use danaus_lie::{Mat3, Vec3};
use nalgebra::DMatrix;

use crate::error::{ControlError, Result};
use crate::flight::{Controller, WindSensing};
use crate::lqr::lqr;
use crate::params::{Bounds, Parameter, Params};
use crate::sensitivity::{difference, retract};
use crate::trim::turn::{MAX_TURN_RATE, TURN_FREE, linearise_turn};
use crate::trim::{Trim, TrimSpec};

/// The grid of a trim family: forward speeds `u` (m/s), climb rates `c` (m/s, up
/// positive) and turn rates `r` (rad/s, positive to the right), each strictly
/// increasing; the members are the trims for the velocity `(u, 0, -c)` (F_I, NED) at
/// the turn rate `r` (straight for `r = 0`, a coordinated turn otherwise).
#[derive(Debug, Clone, PartialEq)]
pub struct TrimGrid {
    /// Forward speeds (m/s), strictly increasing, at least one.
    pub forward_speeds: Vec<f64>,
    /// Climb rates (m/s, up positive), strictly increasing, at least one.
    pub climb_rates: Vec<f64>,
    /// Turn rates (rad/s about the inertial vertical, positive to the right), strictly
    /// increasing, at least one, each within [`MAX_TURN_RATE`]; `[0.0]` (straight trims
    /// only) by [`TrimGrid::new`].
    pub turn_rates: Vec<f64>,
}

impl TrimGrid {
    /// The straight grid of `forward_speeds` by `climb_rates` (turn rates `[0.0]`).
    pub fn new(forward_speeds: Vec<f64>, climb_rates: Vec<f64>) -> Self {
        Self {
            forward_speeds,
            climb_rates,
            turn_rates: vec![0.0],
        }
    }

    /// The largest speed a grid value may have (m/s), the facade's trim limit.
    pub const MAX_SPEED_MPS: f64 = 10.0;
    /// The most trims a grid may ask for (each a few seconds): 64, e.g. 8 speeds by 8
    /// climb rates, or 4 by 4 by 4 turn rates.
    pub const MAX_TRIMS: usize = 64;

    /// Checks the grid.
    ///
    /// # Errors
    /// [`ControlError::InvalidInput`] naming `forward_speeds`, `climb_rates` or
    /// `turn_rates`: empty, not finite, beyond [`Self::MAX_SPEED_MPS`] (the rates beyond
    /// [`MAX_TURN_RATE`]) or not strictly increasing; more than [`Self::MAX_TRIMS`]
    /// points.
    pub fn validate(&self) -> Result<()> {
        for (name, axis, limit, unit) in [
            (
                "forward_speeds",
                &self.forward_speeds,
                Self::MAX_SPEED_MPS,
                "m/s",
            ),
            ("climb_rates", &self.climb_rates, Self::MAX_SPEED_MPS, "m/s"),
            ("turn_rates", &self.turn_rates, MAX_TURN_RATE, "rad/s"),
        ] {
            if axis.is_empty() {
                return Err(ControlError::invalid(name, "needs at least one value"));
            }
            for (i, v) in axis.iter().enumerate() {
                if !(v.is_finite() && v.abs() <= limit) {
                    return Err(ControlError::invalid(
                        format!("{name}[{i}]"),
                        format!("{v} is not a number within +-{limit} {unit}"),
                    ));
                }
                if i > 0 && *v <= axis[i - 1] {
                    return Err(ControlError::invalid(
                        format!("{name}[{i}]"),
                        format!("{v} does not increase on {}", axis[i - 1]),
                    ));
                }
            }
        }
        // Each axis is at most MAX_TRIMS long here or the product check below fails; the
        // product of three such lengths cannot overflow.
        let trims = self.forward_speeds.len().min(Self::MAX_TRIMS + 1)
            * self.climb_rates.len().min(Self::MAX_TRIMS + 1)
            * self.turn_rates.len().min(Self::MAX_TRIMS + 1);
        if trims > Self::MAX_TRIMS {
            return Err(ControlError::invalid(
                "forward_speeds",
                format!(
                    "{trims} grid points (speeds times climb rates times turn rates) are more \
                     than the {} trims a family holds",
                    Self::MAX_TRIMS
                ),
            ));
        }
        Ok(())
    }

    /// The commanded mean velocity of the grid point `(u, c)`: `(u, 0, -c)` (F_I, NED).
    pub fn velocity(forward_speed: f64, climb_rate: f64) -> Vec3 {
        Vec3::new(forward_speed, 0.0, -climb_rate)
    }

    /// The number of grid points (members).
    pub fn len(&self) -> usize {
        self.forward_speeds.len() * self.climb_rates.len() * self.turn_rates.len()
    }

    /// Whether the grid has no point (an invalid grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The member index of the grid point `(i, j, l)` (speed `i`, climb `j`, turn rate
    /// `l`): speeds fastest, so a straight grid (`l = 0` only) keeps its order.
    pub fn index(&self, (i, j, l): GridPoint) -> usize {
        (l * self.climb_rates.len() + j) * self.forward_speeds.len() + i
    }

    /// The members in the order they are trimmed, each with the member it is
    /// warm-started from: a breadth-first walk of the grid from the point nearest
    /// `from` (F_I, NED, m/s) and the turn rate `rate` (rad/s) (warm-started from the
    /// caller's guess, `None`), each next point from its grid neighbour already trimmed.
    pub fn walk(&self, from: &Vec3, rate: f64) -> Vec<(GridPoint, Option<GridPoint>)> {
        let dims = [
            self.forward_speeds.len(),
            self.climb_rates.len(),
            self.turn_rates.len(),
        ];
        let nearest = |axis: &[f64], v: f64| {
            (0..axis.len())
                .min_by(|a, b| (axis[*a] - v).abs().total_cmp(&(axis[*b] - v).abs()))
                .unwrap_or(0)
        };
        let start = (
            nearest(&self.forward_speeds, from.x.hypot(from.y)),
            nearest(&self.climb_rates, -from.z),
            nearest(&self.turn_rates, rate),
        );
        let mut seen = vec![false; self.len()];
        seen[self.index(start)] = true;
        let mut order = vec![(start, None)];
        let mut next = 0;
        while next < order.len() {
            let (point, _) = order[next];
            let (i, j, l) = point;
            next += 1;
            let neighbours = [
                (i.wrapping_sub(1), j, l),
                (i + 1, j, l),
                (i, j.wrapping_sub(1), l),
                (i, j + 1, l),
                (i, j, l.wrapping_sub(1)),
                (i, j, l + 1),
            ];
            for n in neighbours {
                if n.0 < dims[0] && n.1 < dims[1] && n.2 < dims[2] && !seen[self.index(n)] {
                    seen[self.index(n)] = true;
                    order.push((n, Some(point)));
                }
            }
        }
        order
    }
}

/// A grid point `(i, j, l)`: forward speed `i`, climb rate `j`, turn rate `l`.
pub type GridPoint = (usize, usize, usize);

/// One trim of the family with its LQR.
#[derive(Debug, Clone)]
pub struct FamilyMember<const K: usize, const M: usize> {
    /// The forward speed (m/s).
    pub forward_speed: f64,
    /// The climb rate (m/s, up positive).
    pub climb_rate: f64,
    /// The turn rate (rad/s, positive to the right; 0 straight).
    pub turn_rate: f64,
    /// The trim for `(u, 0, -c)` at the turn rate.
    pub trim: Trim<K, M>,
    /// The LQR gain at the trim (`m x (N - 3)`), designed on the map in the rotating
    /// frame of the turn.
    pub gain: DMatrix<f64>,
    /// The moduli of the closed-loop multipliers `eig(A - B K)`, decreasing.
    pub closed_loop_moduli: Vec<f64>,
}

/// A trim family: the members on a [`TrimGrid`], the controls and bounds of their law.
#[derive(Debug, Clone)]
pub struct TrimFamily<const K: usize, const M: usize> {
    /// The grid.
    pub grid: TrimGrid,
    /// The members, [`TrimGrid::index`] order.
    pub members: Vec<FamilyMember<K, M>>,
    /// The LQR's control parameters.
    pub controls: Vec<Parameter>,
    /// The saturation bounds of the law (the trim spec's).
    pub bounds: Bounds,
    /// Wall time of the trims and designs (s).
    pub wall_time_s: f64,
}

/// The law scheduled at a commanded velocity ([`TrimFamily::schedule`]).
#[derive(Debug, Clone)]
pub struct Scheduled<const K: usize, const M: usize> {
    /// The interpolated, turned law `p = sat(p* - K e)`.
    pub controller: Controller<K, M>,
    /// The interpolated trims' mean velocity, turned (F_I, m/s).
    pub mean_velocity: Vec3,
    /// Whether the forward speed, the climb rate or the turn rate was clamped to the
    /// grid.
    pub clamped: bool,
    /// The interpolated turn rate (rad/s; the command's clamped to the grid): the
    /// scheduled trim's heading advances by it times the period each wingbeat.
    pub turn_rate: f64,
}

/// The trim of one grid point: `trim_at(y_guess, p_guess, spec)` with the spec's velocity
/// set to the point's.
pub type TrimAt<'a, const K: usize, const M: usize> =
    dyn FnMut(&State<K, M>, &Params, &TrimSpec) -> Result<Trim<K, M>> + 'a;

/// The yaw rotation `R_z(psi)` about the inertial vertical (F_I NED, `z` down: a
/// positive `psi` turns `x` towards `y`, to the right).
pub fn yaw(psi: f64) -> Mat3 {
    let (s, c) = psi.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The state `y` turned by `psi` about the inertial vertical: position, velocity and the
/// first (thorax) attitude; the rest (body rates, joint coordinates) is body-relative.
pub fn turn_state<const K: usize, const M: usize>(y: &State<K, M>, psi: f64) -> State<K, M> {
    let q = yaw(psi);
    let mut out = *y;
    for a in [0, 3] {
        let v = q * Vec3::new(y.vector[a], y.vector[a + 1], y.vector[a + 2]);
        out.vector[a] = v.x;
        out.vector[a + 1] = v.y;
        out.vector[a + 2] = v.z;
    }
    if K > 0 {
        out.rotations[0] = q * y.rotations[0];
    }
    out
}

/// A point of the continuation: the commanded velocity and the turn rate.
type Target = (Vec3, f64);

/// The spec of a family member at `(velocity, rate)`: `spec` with them, and for a turn
/// the left-right differences ([`TURN_FREE`]) added to its free set (a straight member
/// keeps the spec's free set, so a straight family is the one without turn rates).
fn member_spec(spec: &TrimSpec, (velocity, rate): Target) -> TrimSpec {
    let mut s = spec.clone();
    s.velocity = velocity;
    s.turn_rate = rate;
    if rate != 0.0 {
        for f in TURN_FREE {
            if !s.free.contains(&f) {
                s.free.push(f);
            }
        }
    }
    s
}

/// The trim for `target` from `(y, p)`, a trim for `from`: directly, and if that fails by
/// way of the midpoint velocity and turn rate (a continuation step halved, up to three
/// times).
fn trim_continued<const K: usize, const M: usize>(
    y: &State<K, M>,
    p: &Params,
    from: Target,
    target: Target,
    spec: &TrimSpec,
    trim_at: &mut TrimAt<'_, K, M>,
) -> Result<Trim<K, M>> {
    fn go<const K: usize, const M: usize>(
        y: &State<K, M>,
        p: &Params,
        from: Target,
        target: Target,
        spec: &TrimSpec,
        trim_at: &mut TrimAt<'_, K, M>,
        halvings: usize,
    ) -> Result<Trim<K, M>> {
        // The free set of the target's kind throughout (a turn's from a straight trim).
        let s = member_spec(spec, target);
        match trim_at(y, p, &s) {
            Ok(t) => Ok(t),
            Err(e) if halvings == 0 => Err(e),
            Err(_) => {
                let mid = ((from.0 + target.0) / 2.0, (from.1 + target.1) / 2.0);
                let m = go(y, p, from, mid, spec, trim_at, halvings - 1)?;
                go(
                    &m.start,
                    &m.params,
                    mid,
                    target,
                    spec,
                    trim_at,
                    halvings - 1,
                )
            }
        }
    }
    go(y, p, from, target, spec, trim_at, 3)
}

/// The bilinear weights of `v` on the increasing `axis` (clamped to its ends): up to two
/// `(index, weight)` and whether it was clamped.
fn weights(axis: &[f64], v: f64) -> ([(usize, f64); 2], bool) {
    let n = axis.len();
    if n == 1 {
        return ([(0, 1.0), (0, 0.0)], v != axis[0]);
    }
    let clamped = v < axis[0] || v > axis[n - 1];
    let x = v.clamp(axis[0], axis[n - 1]);
    let i = axis.partition_point(|a| *a <= x).clamp(1, n - 1) - 1;
    let w = (x - axis[i]) / (axis[i + 1] - axis[i]);
    ([(i, 1.0 - w), (i + 1, w)], clamped)
}

impl<const K: usize, const M: usize> TrimFamily<K, M> {
    /// Trims every grid point ([`TrimGrid::walk`] from the point nearest `spec.velocity`
    /// and `spec.turn_rate`, that one from `y_guess`, `p_guess` (a start for the spec),
    /// each next from its neighbour's trim, by halved continuation steps where a direct
    /// one fails) with `spec` (its velocity and turn rate replaced by the point's; a
    /// turn's free set also gets the left-right differences of [`TURN_FREE`]) and designs
    /// the LQR on `controls` with the weights `q` (`(N - 3)` square) and `r` (`m`
    /// square) at each, on the map in the rotating frame of its turn.
    ///
    /// # Errors
    /// A bad grid; the trim's or the design's error naming the grid point.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        grid: &TrimGrid,
        spec: &TrimSpec,
        y_guess: &State<K, M>,
        p_guess: &Params,
        controls: &[Parameter],
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        trim_at: &mut TrimAt<'_, K, M>,
    ) -> Result<Self> {
        grid.validate()?;
        let clock = Instant::now();
        let mut slots: Vec<Option<FamilyMember<K, M>>> = vec![None; grid.len()];
        for (point, from) in grid.walk(&spec.velocity, spec.turn_rate) {
            let (i, j, l) = point;
            let (u, c, rate) = (
                grid.forward_speeds[i],
                grid.climb_rates[j],
                grid.turn_rates[l],
            );
            let at = if rate == 0.0 {
                format!("trim family at forward speed {u} m/s, climb rate {c} m/s")
            } else {
                format!(
                    "trim family at forward speed {u} m/s, climb rate {c} m/s, turn rate \
                     {rate} rad/s"
                )
            };
            let (y, p, v_from) = match from {
                None => (*y_guess, *p_guess, (spec.velocity, spec.turn_rate)),
                Some(n) => {
                    let m = slots[grid.index(n)].as_ref().expect("walked before");
                    (
                        m.trim.start,
                        m.trim.params,
                        (
                            TrimGrid::velocity(m.forward_speed, m.climb_rate),
                            m.turn_rate,
                        ),
                    )
                }
            };
            let target = (TrimGrid::velocity(u, c), rate);
            let t = trim_continued(&y, &p, v_from, target, spec, trim_at)
                .map_err(|e| e.within(at.clone()))?;
            let psi = rate * t.sensitivity.period;
            let lin =
                linearise_turn(&t.sensitivity, controls, psi).map_err(|e| e.within(at.clone()))?;
            let d = lqr(&lin, q, r).map_err(|e| e.within(at.clone()))?;
            slots[grid.index(point)] = Some(FamilyMember {
                forward_speed: u,
                climb_rate: c,
                turn_rate: rate,
                trim: t,
                gain: d.gain,
                closed_loop_moduli: d
                    .closed_loop_multipliers
                    .iter()
                    .map(|m| m.modulus())
                    .collect(),
            });
        }
        Ok(Self {
            grid: grid.clone(),
            members: slots
                .into_iter()
                .map(|m| m.expect("the walk visits all"))
                .collect(),
            controls: controls.to_vec(),
            bounds: spec.bounds,
            wall_time_s: clock.elapsed().as_secs_f64(),
        })
    }

    /// The member at the grid point `(i, j, l)`.
    pub fn member(&self, point: GridPoint) -> &FamilyMember<K, M> {
        &self.members[self.grid.index(point)]
    }

    /// The largest closed-loop multiplier modulus over the members.
    pub fn worst_closed_loop_modulus(&self) -> f64 {
        self.members
            .iter()
            .flat_map(|m| m.closed_loop_moduli.first().copied())
            .fold(0.0, f64::max)
    }

    /// The straight law ([`Self::schedule_turn`] at the turn rate 0) at the forward speed
    /// `u` (m/s, along the heading), the climb rate `c` (m/s, up) and the heading `psi`
    /// (rad, about the inertial vertical; 0 along `x`).
    pub fn schedule(&self, forward_speed: f64, climb_rate: f64, psi: f64) -> Scheduled<K, M> {
        self.schedule_turn(forward_speed, climb_rate, 0.0, psi)
    }

    /// The law scheduled at the forward speed `u` (m/s, along the heading at the
    /// wingbeat start), the climb rate `c` (m/s, up), the turn rate `r` (rad/s) and the
    /// heading `psi` (rad, about the inertial vertical; 0 along `x`): trilinear in
    /// `(u, c, r)` (clamped to the grid, flagged), turned by `psi`. On a straight grid
    /// (turn rates `[0.0]`) at `r = 0` it is the bilinear schedule in `(u, c)`.
    pub fn schedule_turn(
        &self,
        forward_speed: f64,
        climb_rate: f64,
        turn_rate: f64,
        psi: f64,
    ) -> Scheduled<K, M> {
        let (wu, cu) = weights(&self.grid.forward_speeds, forward_speed);
        let (wc, cc) = weights(&self.grid.climb_rates, climb_rate);
        let (wr, cr) = weights(&self.grid.turn_rates, turn_rate);
        let mut corners: Vec<(usize, f64)> = Vec::with_capacity(8);
        for (l, g) in wr {
            for (j, b) in wc {
                for (i, a) in wu {
                    if a * b * g > 0.0 {
                        corners.push((self.grid.index((i, j, l)), a * b * g));
                    }
                }
            }
        }
        corners.sort_by(|x, y| y.1.total_cmp(&x.1));
        let base = &self.members[corners[0].0];
        let mut params = Params::zeros();
        let mut gain = DMatrix::zeros(base.gain.nrows(), base.gain.ncols());
        let mut tangent = difference(&base.trim.start, &base.trim.start) * 0.0;
        let mut mean = Vec3::zeros();
        let mut rate = 0.0;
        for &(m, w) in &corners {
            let member = &self.members[m];
            for (a, b) in params.iter_mut().zip(member.trim.params.iter()) {
                *a += w * b;
            }
            gain += &member.gain * w;
            tangent += difference(&base.trim.start, &member.trim.start) * w;
            mean += member.trim.mean_velocity * w;
            rate += member.turn_rate * w;
        }
        let start = turn_state(&retract(&base.trim.start, tangent.as_slice()), psi);
        let q = yaw(psi);
        // The velocity error is the first three rows of e (F_I): K_v -> K_v R_z^T.
        let kv = gain.columns(0, 3) * q.transpose();
        gain.columns_mut(0, 3).copy_from(&kv);
        Scheduled {
            controller: Controller {
                start,
                params,
                controls: self.controls.clone(),
                gain,
                bounds: self.bounds,
                sensing: WindSensing::Ground,
            },
            mean_velocity: q * mean,
            clamped: cu || cc || cr,
            turn_rate: rate,
        }
    }
}
