//! The recorded trial 196 (../shared): fit, simulate with model (63) from the trial's own
//! initial velocity, and the abdomen study. Checks the paper's qualitative findings: the
//! model over-predicts forward speed and climb rate (section V.C) but not absurdly, and the
//! measured undulation beats the fixed abdomen, which beats the opposite phase (V.D).

use std::path::PathBuf;

use danaus::kinematics::AbdomenMode;
use danaus::simulate::simulate_resolved;

use danaus::{Duration, Scenario};

/// The scenario `s` run on `insect` and the kinematics `k` fitted once.
fn simulate_with(
    s: &Scenario,
    insect: &danaus::morphology::Insect,
    k: danaus::kinematics::FlightKinematics,
) -> danaus::Trajectory {
    let r = s.resolve_with(insect.clone(), k).unwrap();
    simulate_resolved(&r, &mut |_| {}).unwrap()
}

/// The recorded trial; compiled as a running test only with `cfg(danaus_shared)` (see
/// `build.rs`), so its absence is an error there, not a silent pass.
fn trial() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/vicon/monarch_trial_196.csv");
    assert!(p.exists(), "{} not found", p.display());
    p
}

#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn trial_196_simulation_over_predicts_like_the_paper_and_abdomen_ordering_holds() {
    let path = trial();
    let insect = danaus::morphology::Insect::monarch();
    let fit = danaus::mocap::fit_trial_for(&path, &insect).unwrap();
    let f = &fit.processed.frames;
    let (a, b) = (&f[0], &f[f.len() - 1]);
    let dt = b.time - a.time;
    let measured_forward = (b.x.x - a.x.x) / dt;
    let measured_climb = -(b.x.z - a.x.z) / dt;
    assert!(
        measured_forward > 1.0 && measured_climb > 0.2,
        "{measured_forward} {measured_climb}"
    );

    let mut s = Scenario::monarch_default();
    s.initial.velocity = [a.velocity.x, a.velocity.y, a.velocity.z];
    s.duration = Duration::Seconds(dt);
    let traj = simulate_with(&s, &insect, fit.kinematics.clone());
    let sim = traj.summary();
    let (rf, rc) = (
        sim.forward_speed / measured_forward,
        sim.climb_rate / measured_climb,
    );
    assert!((1.0..2.0).contains(&rf), "forward ratio {rf}");
    assert!((1.0..3.0).contains(&rc), "climb ratio {rc}");

    let mut speeds = Vec::new();
    for mode in [
        AbdomenMode::Measured,
        AbdomenMode::Fixed,
        AbdomenMode::Opposite,
    ] {
        let mut s50 = s.clone();
        s50.duration = Duration::Wingbeats(50.0);
        s50.output.samples_per_wingbeat = 20;
        let t = simulate_with(&s50, &insect, fit.kinematics.with_abdomen(mode));
        speeds.push(t.summary_from(t.end_time() - 10.0 / t.frequency));
    }
    assert!(speeds[0].forward_speed > speeds[1].forward_speed);
    assert!(speeds[1].forward_speed > speeds[2].forward_speed);
    assert!(speeds[0].climb_rate > speeds[1].climb_rate);
    assert!(speeds[1].climb_rate > speeds[2].climb_rate);
}
