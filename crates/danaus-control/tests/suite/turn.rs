//! The coordinated turn of the (62) Monarch: a trim periodic in the frame rotating about
//! the vertical (`danaus_control::trim::turn`), its Jacobian, the flown circle, the
//! mirror symmetry of left and right turns, and the straight trim at a vanishing rate.

use std::sync::OnceLock;

use danaus_control::manoeuvre::{turn_state, yaw};
use danaus_control::sensitivity::{difference, retract, sensitivities};
use danaus_control::trim::turn::{TURN_FREE, chord_velocity, linearise_turn, residual};
use danaus_control::{
    Controller, FLY_CONTROLS, Leg, NP, OuterLoop, Parameter, Params, Plant, PrescribedWings,
    Sensitivity, Trim, TrimFamily, TrimGrid, TrimSpec, WindSensing, flow, fly_profile, lqr,
    trim_prescribed_wings,
};
use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_lie::Vec3;
use nalgebra::DMatrix;

use super::fixture::{START_VELOCITY, for_wings, forward_free, monarch, wings_start};

/// The forward speed of the turns (m/s, level).
const SPEED: f64 = 1.6;
/// The turn rate (rad/s): 10 deg/s, 0.98 deg per 0.098 s wingbeat, a radius of 9.2 m
/// (at 20 deg/s the trim needs the mean-stroke difference at its 10 deg bound, and the
/// LQR saturates it).
const RATE: f64 = 10.0 * std::f64::consts::PI / 180.0;
const MA: usize = 9 + 144 + 12 * NP;

struct Setup {
    body: danaus_dynamics::Multibody,
    k: danaus_kinematics::FlightKinematics,
    straight: Trim<1, 9>,
    spec: TrimSpec,
    right: Trim<1, 9>,
    left: Trim<1, 9>,
}

/// The straight level trim at 1.6 m/s (the forward free set), and from it the turns at
/// +-20 deg/s with the turn free set.
fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let (body, k) = monarch();
        let plant = PrescribedWings::new(&body, &k);
        let v = Vec3::new(SPEED, 0.0, 0.0);
        let straight_spec = for_wings(TrimSpec::new(forward_free(), v));
        let straight = trim_prescribed_wings(
            &plant,
            &wings_start(&k, &START_VELOCITY),
            &Params::zeros(),
            &straight_spec,
        )
        .unwrap();
        let mut spec = for_wings(TrimSpec::new(TURN_FREE.to_vec(), v));
        spec.turn_rate = RATE;
        let right =
            trim_prescribed_wings(&plant, &straight.start, &straight.params, &spec).unwrap();
        let mut mirrored = spec.clone();
        mirrored.turn_rate = -RATE;
        let left =
            trim_prescribed_wings(&plant, &straight.start, &straight.params, &mirrored).unwrap();
        for (name, t) in [("straight", &straight), ("right", &right), ("left", &left)] {
            let [roll, pitch, yaw] = danaus_lie::euler::euler_321(&t.start.rotations[0]);
            eprintln!(
                "{name}: residual {:.2e}, {} iterations, {:.2} s; roll {:.4} deg, pitch {:.3} \
                 deg, yaw {:.1e} deg; differences {:.4e} {:.4e} {:.4e}; mean power {:.5e} W",
                t.residual,
                t.iterations,
                t.wall_time_s,
                roll.to_degrees(),
                pitch.to_degrees(),
                yaw.to_degrees(),
                t.params[Parameter::StrokeAmplitudeDifference.index()],
                t.params[Parameter::MeanStrokeDifference.index()],
                t.params[Parameter::PitchOffsetDifference.index()],
                t.optimality.map_or(f64::NAN, |o| o.mean_power),
            );
        }
        Setup {
            body,
            k,
            straight,
            spec,
            right,
            left,
        }
    })
}

fn position(y: &State<1, 9>) -> Vec3 {
    Vec3::new(y.vector[0], y.vector[1], y.vector[2])
}

/// The turn trim flown again one wingbeat with an integrator a hundred times tighter
/// ends on its start turned by `psi = r T` about the vertical (everything but the
/// position: velocity, rates, attitude) and advances by the chord of the arc. Bound as
/// the straight trims' (`assert_reflown_periodic`): the trim tolerance plus 1e3 rtol.
/// The same wingbeat compared with its unturned start misses by about
/// `psi |x_dot| = 0.055 m/s`: the orbit is periodic only in the rotating frame.
#[test]
fn the_turn_trim_is_periodic_in_its_rotating_frame() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let t = &s.right;
    let tight = IntegratorOptions::adaptive(1e-11, 1e-13);
    let end = flow(&plant, &t.start, &t.params, &tight).unwrap();
    let period = plant.period(&t.params);
    let psi = RATE * period;
    let turned = turn_state(&t.start, psi);
    let periodic = difference(&turned, &end).rows(3, 9).norm();
    let unturned = difference(&t.start, &end).rows(3, 9).norm();
    let mean = (position(&end) - position(&t.start)) / period;
    let chord = chord_velocity(&s.spec.velocity, psi);
    let bound = s.spec.tolerance + 1e3 * s.spec.integrator.rtol;
    eprintln!(
        "turn {:.1} deg/s: periodicity in the rotating frame {periodic:.2e} (unturned \
         {unturned:.2e}), mean {mean:?} vs chord {chord:?}, bound {bound:.1e}",
        RATE.to_degrees()
    );
    assert!(periodic < bound, "{periodic:.3e}");
    assert!((mean - chord).norm() < bound, "{mean:?} vs {chord:?}");
    assert!(unturned > 0.5 * psi * SPEED, "{unturned:.3e}");
}

/// The Jacobian the trim iterates on, at a start off the orbit (0.01 rad in each
/// attitude axis, 0.01 m/s and 0.05 rad/s off, so the logarithm's Jacobian is not the
/// identity), against central differences of the residual in every coordinate of the
/// start and every free parameter (the frequency too, which moves the turn angle). The
/// differences are of flights at rtol 1e-11 with the step 1e-5: rounding and the
/// integrator's error make about 1e-11 / 1e-5 = 1e-6 of each entry, the truncation
/// `h^2` 1e-10; bound 2e-5 of the largest entry. A Jacobian without the turn `G` (or
/// with the identity for the logarithm's) is off by `psi = 0.034` (0.01) of its entries.
#[test]
fn the_turn_jacobian_is_the_difference_quotient_of_its_residual() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let mut spec = s.spec.clone();
    spec.free.push(Parameter::Frequency);
    let tight = IntegratorOptions::adaptive(1e-11, 1e-13);
    let mut off = [0.0; 12];
    off[3] = 0.01;
    off[7] = 0.05;
    off[9] = 0.01;
    off[10] = -0.01;
    off[11] = 0.01;
    let y = retract(&s.right.start, &off);
    let mut p = s.right.params;
    p[Parameter::Frequency.index()] = 0.02;
    let sens = sensitivities::<_, 1, 9, 12, MA>(&plant, &y, &p, &tight, 1e-6).unwrap();
    let (r0, j) = residual::<1, 9, 12>(&sens, &y, &p, &spec);
    let at = |y: &State<1, 9>, p: &Params| {
        let end = flow(&plant, y, p, &tight).unwrap();
        let flown = Sensitivity {
            start: *y,
            end,
            period: plant.period(p),
            phi: DMatrix::zeros(12, 12),
            psi: DMatrix::zeros(12, NP),
        };
        residual::<1, 9, 12>(&flown, y, p, &spec).0
    };
    assert!(
        (at(&y, &p) - &r0).norm() < 1e-9,
        "the residual is the flown one"
    );
    let h = 1e-5;
    let mut fd = DMatrix::zeros(j.nrows(), j.ncols());
    for c in 0..9 {
        let mut d = [0.0; 12];
        d[3 + c] = h;
        let plus = at(&retract(&y, &d), &p);
        d[3 + c] = -h;
        let minus = at(&retract(&y, &d), &p);
        fd.set_column(c, &((plus - minus) / (2.0 * h)));
    }
    for (c, f) in spec.free.iter().enumerate() {
        let (mut pp, mut pm) = (p, p);
        pp[f.index()] += h;
        pm[f.index()] -= h;
        fd.set_column(9 + c, &((at(&y, &pp) - at(&y, &pm)) / (2.0 * h)));
    }
    let err = (&j - &fd).abs().max();
    let largest = j.abs().max();
    let attitude_rows = (&j - &fd).rows(6, 3).abs().max();
    eprintln!(
        "turn Jacobian {}x{}: largest entry {largest:.3e}, worst difference {err:.2e} \
         (attitude rows {attitude_rows:.2e}), residual {:.2e}",
        j.nrows(),
        j.ncols(),
        r0.norm()
    );
    assert!(err < 2e-5 * largest, "{err:.3e} vs {largest:.3e}");
}

/// The law at wingbeat `k` of a turn: the trim turned by `k psi`, the velocity columns
/// of the gain turned with it (the velocity error is in F_I).
fn turned_law(t: &Trim<1, 9>, gain: &DMatrix<f64>, spec: &TrimSpec, h: f64) -> Controller<1, 9> {
    let mut gain = gain.clone();
    let kv = gain.columns(0, 3) * yaw(h).transpose();
    gain.columns_mut(0, 3).copy_from(&kv);
    Controller {
        start: turn_state(&t.start, h),
        params: t.params,
        controls: FLY_CONTROLS.to_vec(),
        gain,
        bounds: spec.bounds,
        sensing: WindSensing::Ground,
    }
}

/// The turn flown under the LQR designed on its map in the rotating frame
/// ([`linearise_turn`]), each wingbeat's law the trim turned by `k psi`.
///
/// From the trim itself, for ten wingbeats: the heading of the wingbeat starts
/// advances by `psi = r T` per wingbeat and the starts lie on a circle whose fitted
/// radius is `u / r` (the chord relation `|x_{k+1} - x_k| = 2 (u / r) sin(psi / 2)`)
/// with the height level. Bounds: 1e-4 deg and 1e-5 of the radius, far above the trim's
/// 1e-7 residual and far below a straight trim turned by hand (which does not circle)
/// or a radius off by the sinc (1e-4 at psi = 0.034).
///
/// From a start 0.01 m/s and 0.2 deg of yaw off, for twenty: the error to the turned
/// trim falls below 5 |mu|^20 of the start's (the slowest closed-loop multiplier's decay
/// with a margin of five for the non-normal transient, as the straight family's test).
/// The map in the rotating frame keeps a multiplier at one, the neutral heading.
#[test]
fn the_turn_flown_circles_at_radius_u_over_r() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let t = &s.right;
    let period = plant.period(&t.params);
    let psi = RATE * period;
    let lin = linearise_turn(&t.sensitivity, &FLY_CONTROLS, psi).unwrap();
    let open: Vec<f64> = lin
        .open_loop_multipliers
        .iter()
        .map(|m| m.modulus())
        .collect();
    let design = lqr(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(6, 6)).unwrap();
    let mu = design.closed_loop_multipliers[0].modulus();
    eprintln!("turn map multipliers {open:.4?}; closed loop largest {mu:.4}");
    assert!(mu < 1.0);
    assert!(open.iter().any(|m| (m - 1.0).abs() < 1e-4), "{open:?}");
    let fly = |y0: &State<1, 9>, n: usize| {
        let mut y = *y0;
        let mut ys = vec![y];
        for k in 0..n {
            let law = turned_law(t, &design.gain, &s.spec, k as f64 * psi);
            let (p, saturated) = law.command(&y);
            assert!(!saturated);
            y = flow(&plant, &y, &p, &s.spec.integrator).unwrap();
            ys.push(y);
        }
        ys
    };
    let n = 10;
    let ys = fly(&t.start, n);
    let starts: Vec<Vec3> = ys.iter().map(position).collect();
    let headings: Vec<f64> = ys
        .iter()
        .map(|y| danaus_lie::euler::euler_321(&y.rotations[0])[2])
        .collect();
    let worst_step = headings
        .windows(2)
        .map(|w| (w[1] - w[0] - psi).abs())
        .fold(0.0, f64::max)
        .to_degrees();
    let (centre, radius) = fit_circle(&starts);
    let want = SPEED / RATE;
    let level = starts.iter().map(|x| x.z.abs()).fold(0.0, f64::max);
    eprintln!(
        "{n} wingbeats: heading step psi {:.4} deg, worst deviation {worst_step:.2e} deg; \
         circle radius {radius:.7} m vs u/r {want:.7} m, centre {centre:?}; largest |z| \
         {level:.2e} m",
        psi.to_degrees()
    );
    assert!(worst_step < 1e-4, "{worst_step:.3e}");
    assert!((radius - want).abs() < 1e-5 * want, "{radius} vs {want}");
    // A right turn (r > 0) circles a centre on the right (+y) of the start heading.
    assert!(
        (centre - Vec3::new(0.0, want, 0.0)).norm() < 1e-3 * want,
        "{centre:?}"
    );
    assert!(level < 1e-5, "{level}");

    let mut off = [0.0; 12];
    off[3] = 0.01;
    off[11] = 0.2f64.to_radians();
    let m = 20;
    let ys = fly(&retract(&t.start, &off), m);
    let error = |k: usize| {
        turned_law(t, &design.gain, &s.spec, k as f64 * psi)
            .error(&ys[k])
            .norm()
    };
    let (e0, e_end) = (error(0), error(m));
    let bound = 5.0 * mu.powi(m as i32) * e0;
    eprintln!("perturbed: error {e0:.3e} -> {e_end:.3e} in {m} wingbeats (bound {bound:.2e})");
    assert!(e_end < bound, "{e_end:.3e} vs {bound:.3e}");
}

/// The algebraic (Kasa) least-squares circle through the horizontal positions: `x^2 +
/// y^2 + D x + E y + F = 0`, centre `(-D/2, -E/2)`, radius `sqrt(D^2/4 + E^2/4 - F)`.
fn fit_circle(points: &[Vec3]) -> (Vec3, f64) {
    let a = DMatrix::from_fn(points.len(), 3, |i, c| match c {
        0 => points[i].x,
        1 => points[i].y,
        _ => 1.0,
    });
    let b = nalgebra::DVector::from_fn(points.len(), |i, _| {
        -(points[i].x * points[i].x + points[i].y * points[i].y)
    });
    let x = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let (d, e, f) = (x[0], x[1], x[2]);
    (
        Vec3::new(-d / 2.0, -e / 2.0, 0.0),
        (d * d / 4.0 + e * e / 4.0 - f).sqrt(),
    )
}

/// The Monarch and its kinematics are left-right symmetric, so the left turn is the
/// mirror image of the right one (the mirror `y -> -y` of F_I and F_B): the symmetric
/// parameters equal, the left-right differences of opposite sign, the roll, the lateral
/// velocity and the roll and yaw rates of opposite sign, the pitch and the rest equal.
/// Both trims start from the same straight trim, so the minimum-norm iteration (whose
/// steps commute with the mirror) ends on mirrored points up to the trim tolerance:
/// bound 1e-5 (a hundred trim tolerances, the iteration's error amplified by the
/// Jacobian's pseudo-inverse), against differences and a bank of order 1e-2.
#[test]
fn the_left_turn_is_the_mirror_image_of_the_right_turn() {
    let s = setup();
    let (r, l) = (&s.right, &s.left);
    let mut worst: f64 = 0.0;
    for f in Parameter::ALL {
        let sign = match f {
            Parameter::StrokeAmplitudeDifference
            | Parameter::MeanStrokeDifference
            | Parameter::PitchOffsetDifference => -1.0,
            _ => 1.0,
        };
        worst = worst.max((l.params[f.index()] - sign * r.params[f.index()]).abs());
    }
    let [rr, rp, _] = danaus_lie::euler::euler_321(&r.start.rotations[0]);
    let [lr, lp, _] = danaus_lie::euler::euler_321(&l.start.rotations[0]);
    // (x, y, z, vx, vy, vz, p, q, r): mirrored signs.
    let signs = [1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    let mut state: f64 = 0.0;
    for (i, sg) in signs.iter().enumerate() {
        state = state.max((l.start.vector[i] - sg * r.start.vector[i]).abs());
    }
    let asym = r.params[Parameter::MeanStrokeDifference.index()]
        .abs()
        .max(r.params[Parameter::PitchOffsetDifference.index()].abs())
        .max(r.params[Parameter::StrokeAmplitudeDifference.index()].abs());
    eprintln!(
        "mirror: parameters {worst:.2e}, state {state:.2e}, roll {:.4} / {:.4} deg, pitch \
         {:.4} / {:.4} deg, largest difference {asym:.3e}",
        rr.to_degrees(),
        lr.to_degrees(),
        rp.to_degrees(),
        lp.to_degrees()
    );
    assert!(
        rr.abs() > 1e-3 && asym > 1e-3,
        "the turn banks and is asymmetric"
    );
    assert!(worst < 1e-5, "{worst:.3e}");
    assert!(state < 1e-5, "{state:.3e}");
    assert!((rr + lr).abs() < 1e-5 && (rp - lp).abs() < 1e-5);
    // A right turn banks right (NED: roll positive, the right wing down).
    assert!(rr > 0.0, "{rr}");
}

/// At a vanishing turn rate the rotating frame's residual is the straight trim's: at the
/// straight trim, the residual at `r = 1e-300 rad/s` equals the straight residual's rows
/// (periodicity, mean velocity, yaw) to rounding, and its Jacobian equals the straight
/// one's columns to the logarithm's Jacobian at the trim's tiny attitude residual (the
/// straight trim uses the identity for it); the straight trim itself (turn rate 0, the
/// default) is the trim without the field, a turn of 0 being no turn.
#[test]
fn a_vanishing_turn_rate_gives_the_straight_residual() {
    let s = setup();
    let t = &s.straight;
    let mut spec = for_wings(TrimSpec::new(
        TURN_FREE.to_vec(),
        Vec3::new(SPEED, 0.0, 0.0),
    ));
    assert_eq!(spec.turn_rate, 0.0);
    let (rs, js) = residual::<1, 9, 12>(&t.sensitivity, &t.start, &t.params, &spec);
    spec.turn_rate = 1e-300;
    let (rt, jt) = residual::<1, 9, 12>(&t.sensitivity, &t.start, &t.params, &spec);
    // Straight rows: 9 periodicity, 3 velocity, roll, yaw; turn rows: the same without
    // the roll.
    assert_eq!((rs.len(), rt.len()), (14, 13));
    let rows_equal = (rs.rows(0, 12) - rt.rows(0, 12)).abs().max();
    let yaw_equal = (rs[13] - rt[12]).abs();
    let jac = (js.rows(0, 12) - jt.rows(0, 12)).abs().max();
    let yaw_row = (js.row(13) - jt.row(12)).abs().max();
    eprintln!(
        "r -> 0: residual rows {rows_equal:.1e}, yaw {yaw_equal:.1e}; Jacobian {jac:.1e}, \
         yaw row {yaw_row:.1e} (straight residual {:.1e})",
        rs.norm()
    );
    assert!(rows_equal < 1e-15 && yaw_equal == 0.0);
    assert!(jac < 1e-6 && yaw_row < 1e-8, "{jac:.3e} {yaw_row:.3e}");
}

/// The family over the turn rate: 1.6 m/s level at 0 and 10 deg/s (the straight member
/// with the forward free set, the turn with the left-right differences added), built
/// from the straight trim's start.
fn turn_family() -> &'static TrimFamily<1, 9> {
    static F: OnceLock<TrimFamily<1, 9>> = OnceLock::new();
    F.get_or_init(|| {
        let s = setup();
        let plant = PrescribedWings::new(&s.body, &s.k);
        let grid = TrimGrid {
            forward_speeds: vec![SPEED],
            climb_rates: vec![0.0],
            turn_rates: vec![0.0, RATE],
        };
        let spec = for_wings(TrimSpec::new(forward_free(), Vec3::new(SPEED, 0.0, 0.0)));
        TrimFamily::build(
            &grid,
            &spec,
            &s.straight.start,
            &s.straight.params,
            &FLY_CONTROLS,
            &DMatrix::identity(9, 9),
            &DMatrix::identity(6, 6),
            &mut |y, p, sp| trim_prescribed_wings(&plant, y, p, sp),
        )
        .unwrap()
    })
}

/// The family's turn member is the turn trim of the same spec (its free set the forward
/// one plus the differences, [`TURN_FREE`]): periodic in its rotating frame when flown
/// again (bound as the straight trims'), and its scheduled law at the grid point is the
/// member's (the trilinear weights are one on it).
#[test]
fn the_family_over_the_turn_rate_holds_turn_trims() {
    let s = setup();
    let f = turn_family();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let m = f.member((0, 0, 1));
    assert_eq!(m.turn_rate, RATE);
    let tight = IntegratorOptions::adaptive(1e-11, 1e-13);
    let end = flow(&plant, &m.trim.start, &m.trim.params, &tight).unwrap();
    let psi = RATE * plant.period(&m.trim.params);
    let periodic = difference(&turn_state(&m.trim.start, psi), &end)
        .rows(3, 9)
        .norm();
    let bound = s.spec.tolerance + 1e3 * s.spec.integrator.rtol;
    let bank = danaus_lie::euler::euler_321(&m.trim.start.rotations[0])[0].to_degrees();
    eprintln!(
        "family turn member: residual {:.2e}, {} iterations, bank {bank:.4} deg, closed loop \
         {:.4}; reflown periodicity {periodic:.2e}",
        m.trim.residual, m.trim.iterations, m.closed_loop_moduli[0]
    );
    assert!(periodic < bound, "{periodic:.3e}");
    assert!(m.closed_loop_moduli[0] < 1.0);
    let law = f.schedule_turn(SPEED, 0.0, RATE, 0.0);
    assert!(!law.clamped && law.turn_rate == RATE);
    assert_eq!(law.controller.params, m.trim.params);
    assert_eq!(law.controller.gain, m.gain);
}

/// A level segment at 1.6 m/s, then a coordinated turn at 10 deg/s for 60 wingbeats
/// (the reference turn rate reaching it at 2 deg/s per wingbeat), flown by the schedule
/// alone (no position correction, `max_correction = 0`, as the straight family's
/// interpolation test): the commanded velocity is then the reference chord, so the
/// scheduled heading is the reference's, the integral of its turn rate (to rounding),
/// and once the rate has reached the grid's 10 deg/s (wingbeat 15) the scheduled law is
/// the grid's turn trim turned to it. From then on the velocity error decays with the
/// closed loop of the turn trim: after the 55 wingbeats left it is below
/// `5 |mu|^55` of its largest (the non-normal transient's margin of five as the
/// straight family's test), `mu` the slowest closed-loop multiplier in the rotating
/// frame. A law designed on the unturned map, or a turn flown as straight trims, leaves
/// the error at the ramp's size.
#[test]
fn a_turn_leg_flies_the_coordinated_turn() {
    let s = setup();
    let f = turn_family();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let legs = [
        Leg::Velocity {
            velocity: [SPEED, 0.0, 0.0],
            wingbeats: 10,
        },
        Leg::Turn {
            speed: SPEED,
            climb: 0.0,
            turn_rate: RATE,
            wingbeats: 60,
        },
    ];
    let outer = OuterLoop {
        max_correction: 0.0,
        ..OuterLoop::DEFAULT
    };
    let y0 = f.schedule(SPEED, 0.0, 0.0).controller.start;
    let t = fly_profile(f, &plant, &legs, &outer, &y0, &s.spec.integrator).unwrap();
    assert!(t.diverged.is_none(), "{:?}", t.diverged);
    let turn = f.member((0, 0, 1));
    let period = plant.period(&turn.trim.params);
    let last = t.records.last().unwrap();
    // The reference rate: 2, 4, 6, 8 deg/s, then 10 for the remaining 56 wingbeats;
    // the last record's heading is before its own wingbeat's turn.
    let turned = (2.0 + 4.0 + 6.0 + 8.0 + 55.0 * 10.0) * period;
    let saturated = t.records.iter().filter(|r| r.saturated).count();
    let worst_attitude = t
        .records
        .iter()
        .map(|r| r.attitude_error_deg)
        .fold(0.0, f64::max);
    let l = &t.legs[1];
    let mu = turn.closed_loop_moduli[0];
    let bound = 5.0 * mu.powi(55) * l.max_velocity_error;
    eprintln!(
        "turn leg (schedule alone): rms {:.3e} max {:.3e} final {:.3e} m/s (bound \
         {bound:.2e}), position error {:.3e} m; heading {:.4} deg vs {turned:.4} deg; worst \
         attitude error {worst_attitude:.3} deg, {saturated} saturated",
        l.rms_velocity_error,
        l.max_velocity_error,
        l.final_velocity_error,
        l.final_position_error,
        last.heading_deg
    );
    assert!(
        (last.heading_deg - turned).abs() < 1e-9,
        "{}",
        last.heading_deg
    );
    assert!(l.final_velocity_error < bound, "{l:?}");
    assert_eq!(saturated, 0);
}
