//! The trim family of the (62) Monarch over forward speed and climb rate, its scheduled
//! LQR, and the outer loop of the command profiles (velocity legs, waypoints).

use std::sync::OnceLock;

use danaus_control::manoeuvre::{turn_state, yaw};
use danaus_control::sensitivity::{difference, retract};
use danaus_control::{
    FLY_CONTROLS, Leg, OuterLoop, Params, Plant, PrescribedWings, TrimFamily, TrimGrid, TrimSpec,
    flow, fly_plant, fly_profile, trim_prescribed_wings,
};
use danaus_dynamics::DynamicsOptions;
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;

use super::fixture::{
    RECORDED, START_VELOCITY, assert_reflown_periodic, for_wings, forward_free, monarch,
    wings_start,
};

/// The family shared by the tests: speeds 1.5 and 1.8 m/s, climbs 0 and 0.4 m/s,
/// `Q = I_9`, `R = I_6` as `danaus fly`, walked from the recorded flight's trim (1.30 m/s
/// forward, 0.38 m/s up; level flight at 1.0 m/s does not trim with the forward free set
/// and the default bounds, so the grid starts at 1.5 m/s).
struct Setup {
    body: danaus_dynamics::Multibody,
    k: danaus_kinematics::FlightKinematics,
    spec: TrimSpec,
    family: TrimFamily<1, 9>,
}

fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let (body, k) = monarch();
        let spec = for_wings(TrimSpec::new(forward_free(), RECORDED));
        let grid = TrimGrid::new(vec![1.5, 1.8], vec![0.0, 0.4]);
        let family = {
            let plant = PrescribedWings::new(&body, &k);
            TrimFamily::build(
                &grid,
                &spec,
                &wings_start(&k, &START_VELOCITY),
                &Params::zeros(),
                &FLY_CONTROLS,
                &DMatrix::identity(9, 9),
                &DMatrix::identity(6, 6),
                &mut |y, p, s| trim_prescribed_wings(&plant, y, p, s),
            )
            .unwrap()
        };
        eprintln!(
            "family of {} trims in {:.2} s; iterations {:?}; worst closed-loop |mu| {:.3}",
            family.members.len(),
            family.wall_time_s,
            family
                .members
                .iter()
                .map(|m| m.trim.iterations)
                .collect::<Vec<_>>(),
            family.worst_closed_loop_modulus()
        );
        Setup {
            body,
            k,
            spec,
            family,
        }
    })
}

/// Each member, flown again one wingbeat at an integrator a hundred times tighter, ends
/// where it starts and moves at its grid point's mean velocity (the fixture's bound:
/// the trim tolerance plus 1e3 rtol).
#[test]
fn each_trim_of_the_family_is_periodic() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    for m in &s.family.members {
        let mut spec = s.spec.clone();
        spec.velocity = TrimGrid::velocity(m.forward_speed, m.climb_rate);
        let name = format!("u {} c {}", m.forward_speed, m.climb_rate);
        assert_reflown_periodic(&name, &plant, &m.trim, &spec);
        assert!(
            m.closed_loop_moduli[0] < 1.0,
            "{name}: {:?}",
            m.closed_loop_moduli
        );
    }
}

/// The trimmed orbit turned by a heading is an orbit (the dynamics do not see the
/// heading): flown one wingbeat it ends on itself turned, at the mean velocity turned.
/// Bound as the periodicity test's.
#[test]
fn a_turned_trim_is_periodic() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let m = s.family.member((1, 1, 0));
    let psi = 40f64.to_radians();
    let sched = s.family.schedule(m.forward_speed, m.climb_rate, psi);
    let tight = IntegratorOptions::adaptive(1e-11, 1e-13);
    let y0 = sched.controller.start;
    assert!((y0.vector - turn_state(&m.trim.start, psi).vector).norm() < 1e-14);
    let end = flow(&plant, &y0, &sched.controller.params, &tight).unwrap();
    let d = difference(&y0, &end);
    let periodic = d.rows(3, 9).norm();
    let mean =
        Vec3::new(end.vector[0], end.vector[1], end.vector[2]) / plant.period(&m.trim.params);
    let want = yaw(psi) * TrimGrid::velocity(m.forward_speed, m.climb_rate);
    let bound = s.spec.tolerance + 1e3 * s.spec.integrator.rtol;
    eprintln!("turned 40 deg: periodicity {periodic:.2e}, mean {mean:?} (want {want:?})");
    assert!(periodic < bound, "{periodic:.3e}");
    assert!((mean - want).norm() < bound, "{mean:?}");
}

/// The scheduled law at each grid point (and at one turned by 30 deg) holds the trim:
/// from a start 0.02 m/s off in forward speed and 0.01 m/s in climb, 0.3 deg off in
/// pitch and yaw, the velocity error to the trim after 40 wingbeats is below 5 |mu|^40 of the
/// start's (the slowest closed-loop multiplier's decay with a margin of five for the
/// transient of the non-normal `A - BK`).
#[test]
fn the_scheduled_controller_holds_each_trim() {
    let s = setup();
    let n = 40;
    for (m, psi) in s
        .family
        .members
        .iter()
        .map(|m| (m, 0.0))
        .chain([(s.family.member((0, 1, 0)), 30f64.to_radians())])
    {
        let law = s
            .family
            .schedule(m.forward_speed, m.climb_rate, psi)
            .controller;
        let mut d = [0.0; 12];
        d[3] = 0.02 * psi.cos();
        d[4] = 0.02 * psi.sin();
        d[5] = -0.01;
        d[10] = 0.3f64.to_radians();
        d[11] = 0.3f64.to_radians();
        let y0 = retract(&law.start, &d);
        let flown = fly_plant(
            &Insect::monarch(),
            &DynamicsOptions::default(),
            &s.k,
            &|b, k| Box::new(PrescribedWings::new(b, k)),
            &law,
            &y0,
            n,
            &|_, _| Vec3::zeros(),
            &s.spec.integrator,
            &mut (),
        )
        .unwrap();
        let saturated = flown.log.iter().filter(|l| l.saturated).count();
        assert_eq!(saturated, 0);
        let e0 = law.error(&y0).fixed_rows::<3>(0).norm();
        let e_end = law.error(&flown.end).fixed_rows::<3>(0).norm();
        let bound = 5.0 * m.closed_loop_moduli[0].powi(n as i32) * e0;
        eprintln!(
            "u {} c {} psi {:.0} deg: velocity error {e0:.3e} -> {e_end:.3e} m/s (bound {bound:.2e})",
            m.forward_speed,
            m.climb_rate,
            psi.to_degrees()
        );
        assert!(e_end < bound, "{e_end:.3e} vs {bound:.3e}");
    }
}

/// The mean velocity over the last wingbeat of `t` against `v` (m/s).
fn final_error(t: &danaus_control::Tracked, v: &Vec3) -> f64 {
    (Vec3::from(t.records.last().unwrap().mean_velocity) - v).norm()
}

/// Between the grid trims (1.65 m/s forward, 0.2 m/s climb, the centre of the cell) the
/// interpolated schedule alone (no position loop) converges to within a twentieth of the
/// nearest grid trim's distance to the command (0.25 m/s: what scheduling by the nearest
/// trim would leave), and with the position loop, whose reference integrates the command,
/// the offset is removed: the final error is below a tenth of the schedule's alone.
#[test]
fn the_interpolated_schedule_converges_between_grid_trims() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let v = TrimGrid::velocity(1.65, 0.2);
    let y0 = s.family.schedule(1.65, 0.2, 0.0).controller.start;
    let legs = [Leg::Velocity {
        velocity: [v.x, v.y, v.z],
        wingbeats: 80,
    }];
    let fly = |outer: &OuterLoop| {
        fly_profile(&s.family, &plant, &legs, outer, &y0, &s.spec.integrator).unwrap()
    };
    let alone = fly(&OuterLoop {
        max_correction: 0.0,
        ..OuterLoop::DEFAULT
    });
    let looped = fly(&OuterLoop::DEFAULT);
    let (ea, eb) = (final_error(&alone, &v), final_error(&looped, &v));
    let nearest = (TrimGrid::velocity(1.5, 0.0) - v).norm();
    eprintln!(
        "interpolated: schedule alone {ea:.3e} m/s, with the position loop {eb:.3e} m/s \
         (nearest trim {nearest:.3} m/s); position error {:.3e} m",
        looped.legs[0].final_position_error
    );
    assert!(alone.diverged.is_none() && looped.diverged.is_none());
    assert!(ea < nearest / 20.0, "{ea:.3e}");
    assert!(eb < ea / 10.0, "{eb:.3e} vs {ea:.3e}");
}

/// A level leg at 1.5 m/s then a climb at 1.7 m/s forward and 0.38 m/s up: each leg's
/// last wingbeat flies its velocity within 0.01 m/s. The tolerance: the reference ramps
/// by 0.01 m/s per wingbeat (`OuterLoop::max_velocity_step`) and the scheduled trim
/// moves with it, so the inner loop trails a ramp of 0.01 m/s per wingbeat; a loop with
/// the slowest multiplier 0.876 lags it by at most 0.01 x 0.876 / (1 - 0.876) = 0.07 m/s,
/// and after the ramp ends (38 wingbeats for the climb) 22 wingbeats of decay leave
/// 0.876^22 = 5 % of that, 0.0035 m/s: 0.01 m/s is that bound with a margin of three.
#[test]
fn a_command_profile_reaches_its_segment_velocities() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let y0 = s.family.member((0, 0, 0)).trim.start;
    let (v1, v2) = (Vec3::new(1.5, 0.0, 0.0), Vec3::new(1.7, 0.0, -0.38));
    let legs = [
        Leg::Velocity {
            velocity: [v1.x, v1.y, v1.z],
            wingbeats: 30,
        },
        Leg::Velocity {
            velocity: [v2.x, v2.y, v2.z],
            wingbeats: 60,
        },
    ];
    let t = fly_profile(
        &s.family,
        &plant,
        &legs,
        &OuterLoop::DEFAULT,
        &y0,
        &s.spec.integrator,
    )
    .unwrap();
    assert!(t.diverged.is_none(), "{:?}", t.diverged);
    for l in &t.legs {
        eprintln!(
            "leg {}: rms {:.3e} max {:.3e} final {:.3e} m/s, position error {:.3e} m",
            l.leg,
            l.rms_velocity_error,
            l.max_velocity_error,
            l.final_velocity_error,
            l.final_position_error
        );
        assert!(l.final_velocity_error < 0.01, "{l:?}");
    }
}

/// Two waypoints, the second 6.7 deg to the right of the first leg (a heading change
/// regulated through the scheduled trim's yaw): each is reached within its radius of
/// 0.2 m (one wingbeat of travel at 1.6 m/s is 0.16 m, so the path cannot step over
/// it) within its wingbeat budget (40 and 150: the straight-line times, 19 and 109
/// wingbeats, with 100 % and 40 % to spare).
#[test]
fn waypoints_are_reached_within_the_reach_radius() {
    let s = setup();
    let plant = PrescribedWings::new(&s.body, &s.k);
    let y0 = s.family.schedule(1.6, 0.0, 0.0).controller.start;
    let legs = [
        Leg::Waypoint {
            position: [3.0, 0.0, -0.3],
            speed: 1.6,
            reach_radius: 0.2,
            max_wingbeats: 40,
        },
        Leg::Waypoint {
            position: [20.0, 2.0, -0.3],
            speed: 1.6,
            reach_radius: 0.2,
            max_wingbeats: 150,
        },
    ];
    let t = fly_profile(
        &s.family,
        &plant,
        &legs,
        &OuterLoop::DEFAULT,
        &y0,
        &s.spec.integrator,
    )
    .unwrap();
    assert!(t.diverged.is_none(), "{:?}", t.diverged);
    let worst_attitude = t
        .records
        .iter()
        .map(|r| r.attitude_error_deg)
        .fold(0.0, f64::max);
    for l in &t.legs {
        eprintln!(
            "waypoint {}: {} wingbeats, distance {:.3} m, reached {:?}; worst attitude error {worst_attitude:.2} deg, last heading {:.1} deg",
            l.leg,
            l.wingbeats,
            l.final_position_error,
            l.reached,
            t.records.last().unwrap().heading_deg
        );
        assert_eq!(l.reached, Some(true), "{l:?}");
    }
}
