//! The one closed-loop loop `fly_loop`: the jump flown from plants at fixed parameters
//! (`fly_plant`) and from plants along a schedule is the same flight bit for bit; the
//! observer sees each blended wingbeat's schedule from the previous command to the new
//! one and the wing motion continuous across the starts; a blend needs plants that follow
//! a schedule.

use std::ops::ControlFlow;

use danaus_control::sensitivity::retract;
use danaus_control::{
    Blended, Feedback, FlightObserver, FlightSample, PlantSource, PrescribedWings, Schedule,
    SmoothController, UpdateOptions, fly_loop, fly_plant,
};
use danaus_dynamics::integrate::State;
use danaus_lie::{Vec3, WingAngles, WingSide};
use nalgebra::DMatrix;

use super::closed_loop::setup;
use super::update::blend;

/// What the observer keeps of each sample.
#[derive(Debug, Clone, PartialEq)]
struct Seen {
    wingbeat: usize,
    local_time: f64,
    state: State<1, 9>,
    schedule: Schedule,
    right: [WingAngles; 3],
}

/// Keeps every sample (`n` per wingbeat).
struct Keep(usize, Vec<Seen>);

impl FlightObserver<1, 9> for Keep {
    fn samples_per_wingbeat(&self) -> usize {
        self.0
    }

    fn sample(&mut self, s: &FlightSample<'_, 1, 9>) -> ControlFlow<()> {
        s.evaluate().unwrap();
        self.1.push(Seen {
            wingbeat: s.wingbeat,
            local_time: s.local_time,
            state: *s.state,
            schedule: *s.schedule,
            right: s.wing_angles(WingSide::Right).0,
        });
        ControlFlow::Continue(())
    }
}

/// The perturbed start of `the_blended_loop_holds_the_trim`.
fn start() -> State<1, 9> {
    let mut d = [0.0; 12];
    d[3] = 0.05;
    d[7] = 0.5;
    d[10] = 1f64.to_radians();
    retract(&setup().trim.start, &d)
}

/// `fly_plant` (plants at `p_k`) and `fly_loop` on plants along a schedule with the jump
/// and `K_u = 0` fly the same commands, samples and end state, bit for bit.
#[test]
fn the_jump_is_the_same_flight_from_either_plant_source() {
    let s = setup();
    let (n, w) = (6, 3);
    let mut fixed = Keep(n, Vec::new());
    let a = fly_plant(
        &s.insect,
        &s.options,
        &s.k,
        &|b, k| Box::new(PrescribedWings::new(b, k)),
        &s.ctrl,
        &start(),
        w,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
        &mut fixed,
    )
    .unwrap();
    let m = s.ctrl.controls.len();
    let law = SmoothController {
        law: s.ctrl.clone(),
        previous_gain: DMatrix::zeros(m, m),
        update: UpdateOptions::JUMP,
    };
    let mut scheduled = Keep(n, Vec::new());
    let b = fly_loop(
        &s.insect,
        &s.options,
        &s.k,
        PlantSource::Blended(&|b, k| Box::new(PrescribedWings::new(b, k))),
        &law,
        Feedback::State,
        &start(),
        w,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
        &mut scheduled,
    )
    .unwrap();
    assert_eq!(fixed.1.len(), n * w + 1);
    assert_eq!(fixed.1, scheduled.1);
    assert_eq!(a.end.vector, b.end.vector);
    assert_eq!(a.end.rotations, b.end.rotations);
    assert_eq!(a.time, b.time);
    for (x, y) in a.log.iter().zip(&b.log) {
        assert_eq!(x.params, y.params);
    }
}

/// With the blend each wingbeat's schedule runs from the previous wingbeat's command
/// (the trim before the first) to its own, and the observed wing angles, rates and
/// accelerations at a wingbeat start are those the previous schedule ends with (to the
/// round-off of the phase: 1e-9 of the accelerations' 1e3 rad/s^2 scale).
#[test]
fn the_observer_sees_each_blend_from_the_previous_command() {
    let s = setup();
    let b = blend();
    let (n, w) = (4, 3);
    let mut keep = Keep(n, Vec::new());
    let f = fly_loop(
        &s.insect,
        &s.options,
        &s.k,
        PlantSource::Blended(&|b, k| Box::new(PrescribedWings::new(b, k))),
        &b.ctrl,
        Feedback::State,
        &start(),
        w,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
        &mut keep,
    )
    .unwrap();
    assert_eq!(keep.1.len(), n * w + 1);
    for k in 0..w {
        let first = &keep.1[k * n];
        assert_eq!((first.wingbeat, first.local_time), (k, 0.0));
        assert!(!first.schedule.is_jump());
        assert_eq!(first.schedule.to.as_slice(), f.log[k].params.as_slice());
        if k == 0 {
            assert_eq!(first.schedule.from, s.trim.params);
            continue;
        }
        let prev = &keep.1[k * n - 1].schedule;
        assert_eq!(first.schedule.from, prev.to);
        let (end, _) = Blended::new(&s.k, *prev).wing_angles(WingSide::Right, prev.end_time());
        for (i, tol) in [1e-12, 1e-10, 1e-6].into_iter().enumerate() {
            let (x, y) = (end[i], first.right[i]);
            let d = (x.phi - y.phi).abs() + (x.theta - y.theta).abs() + (x.psi - y.psi).abs();
            assert!(d <= tol, "wingbeat {k}, derivative {i}: {d:.2e}");
        }
    }
}

/// A blend asked of plants at fixed parameters is a typed error naming `update.mode`.
#[test]
fn a_blend_needs_plants_that_follow_a_schedule() {
    let s = setup();
    let e = fly_loop(
        &s.insect,
        &s.options,
        &s.k,
        PlantSource::Fixed(&|b, k| Box::new(PrescribedWings::new(b, k))),
        &blend().ctrl,
        Feedback::State,
        &start(),
        1,
        &|_, _| Vec3::zeros(),
        &s.spec.integrator,
        &mut (),
    )
    .unwrap_err();
    assert!(e.to_string().contains("update.mode"), "{e}");
}
