//! Smooth control updates: the blended kinematics are C1 (indeed C2) across wingbeat
//! starts and their rates are the derivatives of their angles; (62)'s linear momentum
//! does not jump; the blended map's sensitivities are those of whole blended wingbeats;
//! the LQR on the blended map holds the trim.

use std::sync::OnceLock;

use danaus_control::sensitivity::{difference, retract};
use danaus_control::update::{NP2, blended_flow, blended_sensitivities};
use danaus_control::{
    BlendSensitivity, Blended, BlendedLinearisation, BlendedPlant, Feedback, Lqr, Parameter,
    Params, PrescribedWings, Schedule, SmoothController, UpdateOptions, fly_smooth,
    linearise_blended, lqr_blended,
};
use danaus_dynamics::inertia::momentum;
use danaus_dynamics::{JointMotion, ThoraxAttitude};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, WingSide, so3};
use nalgebra::DMatrix;

use super::closed_loop::{CONTROLS, setup};

const EPS: f64 = f64::EPSILON;

/// A parameter vector with every entry a fraction `f` of its upper bound, signs
/// alternating with `flip`.
fn varied(f: f64, flip: bool) -> Params {
    Params::from_fn(|i, _| {
        let s = if (i % 2 == 0) ^ flip { 1.0 } else { -1.0 };
        f * s * Parameter::ALL[i].default_bounds()[1]
    })
}

fn motions(b: &Blended<'_>, t: f64) -> Vec<AttitudeMotion> {
    let mut m = b.joint_motion(t).to_vec();
    m.push(b.thorax_attitude(t).unwrap());
    m
}

/// The largest `|Omega|`, `|Omega_dot|` and `|Omega_ddot|` (by differences of 400
/// samples) over a wingbeat of every joint and the thorax law: the scales of the
/// round-off bound.
fn scales(b: &Blended<'_>, t_end: f64) -> [f64; 3] {
    let n = 400;
    let dt = t_end / n as f64;
    let mut s = [0.0f64; 3];
    let mut last: Option<Vec<AttitudeMotion>> = None;
    for i in 0..=n {
        let m = motions(b, dt * i as f64);
        for x in &m {
            s[0] = s[0].max(x.angular_velocity.norm());
            s[1] = s[1].max(x.angular_acceleration.norm());
        }
        if let Some(l) = &last {
            for (x, y) in m.iter().zip(l) {
                s[2] = s[2].max((x.angular_acceleration - y.angular_acceleration).norm() / dt);
            }
        }
        last = Some(m);
    }
    s
}

/// The jumps of attitude, angular velocity and angular acceleration of every joint and
/// of the thorax law (63) from the end of one wingbeat to the start of the next.
fn jumps(first: &Blended<'_>, next: &Blended<'_>) -> [f64; 3] {
    let t_end = first.schedule().end_time();
    let (a, b) = (motions(first, t_end), motions(next, 0.0));
    let mut j = [0.0f64; 3];
    for (x, y) in a.iter().zip(&b) {
        j[0] = j[0].max(so3::log(&(x.attitude.transpose() * y.attitude)).norm());
        j[1] = j[1].max((x.angular_velocity - y.angular_velocity).norm());
        j[2] = j[2].max((x.angular_acceleration - y.angular_acceleration).norm());
    }
    j
}

/// Across a wingbeat start the blended kinematics continue with the attitude, angular
/// velocity and angular acceleration the previous wingbeat ended with, every parameter
/// changing (frequency, phases and the stroke plane included): the jumps are round-off.
/// Bound: the end phase `tau(T_end) = T0` is computed to a few ulps of `T0`, which
/// moves each quantity `q` by `~ eps T0 |q_dot|`: the bound is 100 eps (|q| + T0 |q_dot|)
/// with the largest values over the wingbeat (`|q| = 1` for the attitude). With the jump the same quantities jump by the changes of the
/// parameters: by hundreds of times the bound (asserted) and, for the stroke angle, by
/// the closed form `dk (a(0) - a_m) + do` and its rate by `d(s (1 + k)) a'(0)`.
#[test]
fn blend_makes_the_wing_motion_continuous_across_wingbeat_starts() {
    let k = FlightKinematics::monarch_paper();
    let t0 = k.period();
    let (pa, pb, pc) = (varied(0.3, false), varied(0.5, true), varied(0.2, false));
    let blend = UpdateOptions::default();
    let b1 = Blended::new(&k, Schedule::new(t0, &pa, &pb, &blend).unwrap());
    let b2 = Blended::new(&k, Schedule::new(t0, &pb, &pc, &blend).unwrap());
    let t_end = b1.schedule().end_time();
    let sc = scales(&b1, t_end);
    let bound = [
        100.0 * EPS * (1.0 + t0 * sc[0]),
        100.0 * EPS * (sc[0] + t0 * sc[1]),
        100.0 * EPS * (sc[1] + t0 * sc[2]),
    ];
    let j = jumps(&b1, &b2);
    eprintln!("blend: jumps {j:?}, round-off bounds {bound:?}");
    for i in 0..3 {
        assert!(j[i] <= bound[i], "quantity {i}: {} > {}", j[i], bound[i]);
    }
    let jump = UpdateOptions::JUMP;
    let j1 = Blended::new(&k, Schedule::new(t0, &pa, &pb, &jump).unwrap());
    let j2 = Blended::new(&k, Schedule::new(t0, &pb, &pc, &jump).unwrap());
    let jj = jumps(&j1, &j2);
    eprintln!("jump: jumps {jj:?}");
    for i in 0..3 {
        assert!(
            jj[i] > 100.0 * bound[i],
            "quantity {i}: {} not a jump",
            jj[i]
        );
    }
    // The closed form of the stroke-angle jump of the right wing.
    let (a_end, _) = j1.wing_angles(WingSide::Right, j1.schedule().end_time());
    let (a_start, _) = j2.wing_angles(WingSide::Right, 0.0);
    let base = k.angle(danaus_kinematics::Angle::RightPhi, 0.0);
    let mean = k.mean(danaus_kinematics::Angle::RightPhi);
    let kk = |p: &Params| {
        p[Parameter::StrokeAmplitude.index()]
            + 0.5 * p[Parameter::StrokeAmplitudeDifference.index()]
    };
    let oo = |p: &Params| {
        p[Parameter::MeanStroke.index()] + 0.5 * p[Parameter::MeanStrokeDifference.index()]
    };
    let s = |p: &Params| 1.0 + p[Parameter::Frequency.index()];
    let d_angle = (kk(&pc) - kk(&pb)) * (base.value - mean) + oo(&pc) - oo(&pb);
    let d_rate = (s(&pc) * (1.0 + kk(&pc)) - s(&pb) * (1.0 + kk(&pb))) * base.rate;
    let (got_angle, got_rate) = (a_start[0].phi - a_end[0].phi, a_start[1].phi - a_end[1].phi);
    eprintln!(
        "stroke jump {got_angle:.4e} rad (closed form {d_angle:.4e}), rate {got_rate:.4e} rad/s ({d_rate:.4e})"
    );
    assert!((got_angle - d_angle).abs() <= bound[0] && d_angle.abs() > 1e-3);
    assert!((got_rate - d_rate).abs() <= bound[1] + 100.0 * EPS * d_rate.abs());
}

/// Inside the blend the angular velocities and accelerations of every joint (moving
/// stroke plane, phases and frequency included) and of the thorax law are the time
/// derivatives of the attitudes and angular velocities: central differences of step
/// `h` and `h/2`, bound three times their Richardson estimate plus the rounding floor
/// `eps |q| / h` tenfold.
#[test]
fn blended_rates_are_the_derivatives_of_the_motion() {
    let k = FlightKinematics::monarch_paper();
    let t0 = k.period();
    let (pa, pb) = (varied(0.4, false), varied(0.6, true));
    let b = Blended::new(
        &k,
        Schedule::new(t0, &pa, &pb, &UpdateOptions::default()).unwrap(),
    );
    let d = b.schedule().duration;
    let omega = |q: &dyn Fn(f64) -> Mat3, t: f64, h: f64| {
        so3::vee(&(q(t).transpose() * (q(t + h) - q(t - h)))) / (2.0 * h)
    };
    let mut worst = 0.0f64;
    for t in [0.1 * d, 0.37 * d, 0.5 * d, 0.81 * d] {
        for i in 0..4 {
            let pick = |t: f64| motions(&b, t)[i];
            let q = |t: f64| pick(t).attitude;
            let w = |t: f64| pick(t).angular_velocity;
            let m = pick(t);
            let h = 1e-5 * t0;
            for (got, d1, d2, scale) in [
                (
                    m.angular_velocity,
                    omega(&q, t, h),
                    omega(&q, t, h / 2.0),
                    1.0,
                ),
                (
                    m.angular_acceleration,
                    (w(t + h) - w(t - h)) / (2.0 * h),
                    (w(t + h / 2.0) - w(t - h / 2.0)) / h,
                    m.angular_velocity.norm(),
                ),
            ] {
                let est = (d1 - d2).norm();
                let floor = 10.0 * EPS * scale / (h / 2.0);
                let err = (got - d2).norm();
                worst = worst.max(err / (3.0 * est + floor));
                assert!(
                    err <= 3.0 * est + floor,
                    "joint {i} at t = {t}: {err:.3e} > 3 x {est:.3e} + {floor:.3e}"
                );
            }
        }
    }
    eprintln!("derivatives: worst error / bound {worst:.2}");
}

/// (62) has no impulse on the thorax at a wingbeat start, so its whole-body linear
/// momentum must not jump there: with the blend the momentum of the same state evaluated
/// at the end of one wingbeat and at the start of the next agrees to round-off (the
/// jumps of the wing motion above times the wing masses and arms); with the jump it
/// changes by the wing masses times the jump of their velocities, hundreds of times more.
#[test]
fn blend_keeps_the_linear_momentum_of_62_continuous() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let t0 = s.k.period();
    let (pa, pb, pc) = (
        s.trim.params + varied(0.1, false),
        s.trim.params + varied(0.2, true),
        s.trim.params + varied(0.1, true),
    );
    let y = s.trim.start;
    let p = |sch: &Schedule, t: f64| {
        let e = plant.evaluate_blended(t, &y, sch).unwrap();
        momentum(s.body.mass_model(), &e.configuration, &e.velocity).0
    };
    let mut out = [0.0; 2];
    for (i, update) in [UpdateOptions::default(), UpdateOptions::JUMP]
        .iter()
        .enumerate()
    {
        let s1 = Schedule::new(t0, &pa, &pb, update).unwrap();
        let s2 = Schedule::new(t0, &pb, &pc, update).unwrap();
        out[i] = (p(&s1, s1.end_time()) - p(&s2, 0.0)).norm();
    }
    let scale = p(
        &Schedule::new(t0, &pa, &pa, &UpdateOptions::JUMP).unwrap(),
        0.0,
    )
    .norm();
    eprintln!(
        "linear momentum jump: blend {:.2e}, jump {:.2e} (|p| {scale:.2e} kg m/s)",
        out[0], out[1]
    );
    // Round-off: the wing-motion jumps are ~1e-13 relative (test above), times |p|
    // tenfold for the products of the momentum.
    assert!(out[0] <= 1e-11 * scale, "{}", out[0]);
    assert!(out[1] > 100.0 * 1e-11 * scale, "{}", out[1]);
}

/// The blended design: sensitivities at the trim, the blended map, its LQR and law.
pub struct Blend {
    pub sens: BlendSensitivity<1, 9>,
    pub lin: BlendedLinearisation,
    pub lqr: Lqr,
    pub ctrl: SmoothController<1, 9>,
}

/// The blended design at the shared trim (once per test binary).
pub fn blend() -> &'static Blend {
    static B: OnceLock<Blend> = OnceLock::new();
    B.get_or_init(|| {
        let s = setup();
        let plant = PrescribedWings::new(&s.body, &s.k);
        let update = UpdateOptions::default();
        let sens = blended_sensitivities::<_, 1, 9, 12, { 9 + 144 + 12 * NP2 }>(
            &plant,
            &s.trim.start,
            &s.trim.params,
            &s.trim.params,
            &update,
            &CONTROLS,
            1.0,
            &s.spec.integrator,
            1e-6,
        )
        .unwrap();
        let lin = linearise_blended(&sens, &CONTROLS).unwrap();
        let lqr = lqr_blended(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(6, 6)).unwrap();
        let ctrl = SmoothController::new(
            s.trim.start,
            s.trim.params,
            CONTROLS.to_vec(),
            &lqr.gain,
            s.ctrl.bounds,
            update,
        )
        .unwrap();
        eprintln!(
            "blended LQR: closed loop |mu| {:?}",
            lqr.closed_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect::<Vec<_>>()
        );
        Blend {
            sens,
            lin,
            lqr,
            ctrl,
        }
    })
}

/// At the trim the blended wingbeat is the trimmed wingbeat, so the blended map's `A` is
/// the monodromy and `B_from + B_to` the jump map's `B` (an identity of the maps:
/// `P_blend(z, p, p) = P(z, p)`); and `B_from`, `B_to` are the derivatives of whole
/// blended wingbeats, the frequency (whose end time moves) and the stroke amplitude by
/// central differences of `blended_flow`. Bounds: the two variational integrations agree
/// to their tolerance times the growth of the flow (1e-6 of the largest entry, the
/// trim's rtol 1e-9 times |Phi| ~ 1e2 tenfold); the differences to three times their
/// Richardson estimate plus the integration floor 100 rtol / h.
#[test]
fn the_blended_map_is_linearised_on_the_blended_plant() {
    let s = setup();
    let b = blend();
    let scale = s.lin.a.abs().max().max(s.lin.b.abs().max());
    let da = (&b.lin.a - &s.lin.a).abs().max();
    let db = (&b.lin.b_from + &b.lin.b_to - &s.lin.b).abs().max();
    eprintln!(
        "blended vs jump map: |dA| {da:.2e}, |B_from + B_to - B| {db:.2e} (scale {scale:.2e})"
    );
    assert!(da <= 1e-6 * scale && db <= 1e-6 * scale);
    assert!(
        b.lin.b_from.abs().max() > 1e-2 * scale,
        "the blend must matter"
    );
    let plant = PrescribedWings::new(&s.body, &s.k);
    let update = UpdateOptions::default();
    let end = |from: &Params, to: &Params| {
        blended_flow(
            &plant,
            &s.trim.start,
            from,
            to,
            &update,
            &[1.0],
            &s.spec.integrator,
        )
        .unwrap()
        .0[0]
    };
    let z = end(&s.trim.params, &s.trim.params);
    for (c, own) in [
        (Parameter::StrokeAmplitude, false),
        (Parameter::Frequency, true),
    ] {
        // The frequency is not a control: its columns from sensitivities of their own.
        let sens = own.then(|| {
            blended_sensitivities::<_, 1, 9, 12, { 9 + 144 + 12 * NP2 }>(
                &plant,
                &s.trim.start,
                &s.trim.params,
                &s.trim.params,
                &update,
                &[c],
                1.0,
                &s.spec.integrator,
                1e-6,
            )
            .unwrap()
        });
        let sens = sens.as_ref().unwrap_or(&b.sens);
        for side in [0, 1] {
            let column = |h: f64| {
                let mut plus = [s.trim.params; 2];
                let mut minus = [s.trim.params; 2];
                plus[side][c.index()] += h;
                minus[side][c.index()] -= h;
                (difference(&z, &end(&plus[0], &plus[1]))
                    - difference(&z, &end(&minus[0], &minus[1])))
                    / (2.0 * h)
            };
            let h = 1e-4;
            let (c1, c2) = (column(h), column(h / 2.0));
            let psi = if side == 0 {
                &sens.psi_from
            } else {
                &sens.psi_to
            };
            let got = psi.column(c.index()).into_owned();
            let est = (&c1 - &c2).norm();
            let floor = 100.0 * 1e-9 * (1.0 + z.vector.norm()) / (h / 2.0);
            let err = (&got - &c2).norm();
            eprintln!(
                "{c} ({}): |psi - fd| {err:.2e} (estimate {est:.2e}, floor {floor:.1e}, |psi| {:.2e})",
                ["from", "to"][side],
                got.norm()
            );
            assert!(err <= 3.0 * est + floor);
        }
    }
}

/// The jump option designs the LQR of `crate::lqr`: `B_from = 0`, `K_u = 0`, and `K_e`
/// the jump design's gain to the accuracy of the two linearisations (their difference
/// relative to the gain's size, tenfold); the blended LQR stabilises the blended map.
#[test]
fn the_jump_option_is_the_jump_design() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let sens = blended_sensitivities::<_, 1, 9, 12, { 9 + 144 + 12 * NP2 }>(
        &plant,
        &s.trim.start,
        &s.trim.params,
        &s.trim.params,
        &UpdateOptions::JUMP,
        &CONTROLS,
        1.0,
        &s.spec.integrator,
        1e-6,
    )
    .unwrap();
    let lin = linearise_blended(&sens, &CONTROLS).unwrap();
    assert_eq!(lin.b_from.abs().max(), 0.0);
    let l = lqr_blended(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(6, 6)).unwrap();
    let k_e = l.gain.columns(0, 9).into_owned();
    let k_u = l.gain.columns(9, 6).into_owned();
    let rel_lin = ((&lin.a - &s.lin.a).norm() + (&lin.b_to - &s.lin.b).norm())
        / (s.lin.a.norm() + s.lin.b.norm());
    let rel_gain = (&k_e - &s.lqr.gain).norm() / s.lqr.gain.norm();
    eprintln!(
        "jump design: |K_u| {:.1e}, |K_e - K| / |K| {rel_gain:.2e} (linearisations {rel_lin:.2e})",
        k_u.norm()
    );
    assert!(k_u.norm() <= 1e-12 * k_e.norm());
    // The gain is a smooth function of (A, B); its sensitivity is bounded by the
    // condition of the Riccati solution: 1e4 x the relative change of the data.
    assert!(rel_gain <= 1e4 * rel_lin.max(EPS));
    let b = blend();
    assert!(b.lqr.closed_loop_multipliers[0].modulus() < 1.0);
}

/// The blended loop holds the trim: from 0.05 m/s, 1 deg and 0.5 rad/s off the trim the
/// errors contract like the largest closed-loop multiplier of the blended design: after
/// `n` wingbeats within `|mu|^n` of the start tenfold (the transient of a non-normal map)
/// plus 1e-6 (the flown map's fixed point is the trim to the trim's tolerance 1e-7, times
/// the closed loop's gain `|(I - A_cl)^-1|` of a few: tenfold), and below the success
/// threshold 1e-4 m/s of the jump loop.
#[test]
fn the_blended_loop_holds_the_trim() {
    let s = setup();
    let b = blend();
    let mut d = [0.0; 12];
    d[3] = 0.05;
    d[7] = 0.5;
    d[10] = 1f64.to_radians();
    let y0 = retract(&s.trim.start, &d);
    let n = 80;
    let flight = s.spec.integrator;
    let f = fly_smooth(
        &s.insect,
        &s.options,
        &s.k,
        &|body, k| Box::new(PrescribedWings::new(body, k)),
        &b.ctrl,
        Feedback::State,
        &y0,
        n,
        &|_, _| Vec3::zeros(),
        &flight,
    )
    .unwrap();
    let mu = b.lqr.closed_loop_multipliers[0].modulus();
    for k in (0..n).step_by(10) {
        eprintln!("  wingbeat {k}: |e| {:.3e}", f.errors[k].norm());
    }
    let e0 = f.errors[0].norm();
    let last = f.errors[n - 1].norm();
    let bound = 10.0 * mu.powi(n as i32 - 1) * e0 + 1e-6;
    eprintln!(
        "blended loop: |e_0| {e0:.2e}, |e_{}| {last:.2e} (bound {bound:.2e}, |mu| {mu:.3}), final velocity error {:.2e} m/s, saturated {}",
        n - 1,
        f.log[n - 1].velocity_error,
        f.log.iter().filter(|l| l.saturated).count()
    );
    assert!(last <= bound);
    assert!(f.log[n - 1].velocity_error < 1e-4);
}

/// Every blended plant ((62), (63), (57)) is its plant when nothing changes: bit for bit
/// with the jump, and with a blend from `p` to `p` to the rounding of the chain rule
/// (the rates are formed as `(1 + k) a' s` instead of `a' (s (1 + k))`: a few ulps,
/// bound 1e-12 relative to the right-hand side).
#[test]
fn blended_plants_are_the_plants_without_a_change() {
    use danaus_control::{FullPlant, Plant, PrescribedThorax};
    let s = setup();
    let t0 = s.k.period();
    let p = s.trim.params + varied(0.2, false);
    let jump = Schedule::new(t0, &Params::zeros(), &p, &UpdateOptions::JUMP).unwrap();
    let same = Schedule::new(t0, &p, &p, &UpdateOptions::default()).unwrap();
    let close = |a: &nalgebra::DVector<f64>, b: &nalgebra::DVector<f64>| {
        (a - b).norm() <= 1e-12 * (1.0 + b.norm())
    };
    let wings = PrescribedWings::new(&s.body, &s.k);
    let thorax = PrescribedThorax::new(&s.body, &s.k);
    let full = FullPlant::new(&s.body, &s.k);
    let yw = s.trim.start;
    let yt = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.3, 0.0, -0.38));
    let yf = full.from_thorax(&p, &yw);
    for t in [0.0, 0.1 * same.duration, 0.6 * same.duration, 0.5 * t0] {
        let w = wings.rhs(t, &yw, &p).unwrap().to_flat();
        assert_eq!(wings.rhs_blended(t, &yw, &jump).unwrap().to_flat(), w);
        assert!(
            close(&wings.rhs_blended(t, &yw, &same).unwrap().to_flat(), &w),
            "(62) at {t}"
        );
        let th = thorax.rhs(t, &yt, &p).unwrap().to_flat();
        assert_eq!(thorax.rhs_blended(t, &yt, &jump).unwrap().to_flat(), th);
        assert!(
            close(&thorax.rhs_blended(t, &yt, &same).unwrap().to_flat(), &th),
            "(63) at {t}"
        );
        let f = full.rhs(t, &yf, &p).unwrap().to_flat();
        assert_eq!(full.rhs_blended(t, &yf, &jump).unwrap().to_flat(), f);
        assert!(
            close(&full.rhs_blended(t, &yf, &same).unwrap().to_flat(), &f),
            "(57) at {t}"
        );
    }
}
