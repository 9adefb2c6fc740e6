//! `danaus trim` with the `extended` profile's wake (issue 20): the trim of (63) carries
//! the wake's fixed point, reports it in `trim.json`, and differs from the trim without
//! the induced flow (the fixed point that cannot converge: danaus-control's
//! `wake_trim_that_does_not_converge_names_the_key`); its `trimmed.toml` starts in the
//! trim's wake (`[initial] induced_velocity`) and so flies the trim's own orbit.

use danaus::control::{TrimRequest, trim_scenario};
use danaus::species::with_profile;
use danaus::{ModelKind, Scenario};

fn extended() -> Scenario {
    let mut s = Scenario::monarch_default();
    s.dynamics.aero = with_profile(&s, "extended").unwrap();
    s
}

#[test]
fn the_extended_trim_carries_the_wake_fixed_point() {
    let request = TrimRequest::forward(ModelKind::PrescribedThorax);
    let s = extended();
    let resolved = s.resolve().unwrap();
    let start = danaus::pairs::frozen_inflow(&resolved).unwrap()[0];
    let t = trim_scenario(&resolved, &request).unwrap();
    let w = t.report.wake.expect("the wake's report");
    let v = t.induced_flow().unwrap();
    eprintln!(
        "extended (63) trim: {} outer iterations, |G(v) - v| = {:.2e} m/s, v = {:?} m/s \
         (start wake {:?}), p = {:?}, residual {:.2e}, {:.1} s",
        w.iterations,
        w.residual_mps,
        v.as_slice(),
        start.as_slice(),
        t.params().as_slice(),
        t.report.residual,
        t.report.wall_time_s
    );
    assert!(w.residual_mps <= w.tolerance * v.norm());
    assert!(t.report.residual < t.spec.tolerance);
    assert!(
        (v - start).norm() > 1e-4,
        "the fixed point is the start wake"
    );
    let json = serde_json::to_value(&t.report).unwrap();
    assert_eq!(json["wake"]["iterations"], w.iterations);
    assert_eq!(json["aero_profile"], "extended");

    let mut dry = s.clone();
    dry.dynamics.aero.induced.enabled = false;
    let plain = trim_scenario(&dry.resolve().unwrap(), &request).unwrap();
    assert!(plain.report.wake.is_none());
    let dp = (t.params() - plain.params()).norm();
    eprintln!(
        "no-wake trim p = {:?}: |p - p_no_wake| = {dp:.3e}",
        plain.params().as_slice()
    );
    assert!(dp > 1e-3, "{dp}");

    // The open-loop scenario of the trim, flown by `simulate`: with the trim's wake written
    // as its start (`[initial] induced_velocity`) one wingbeat returns to the trimmed
    // velocity within the trim's residual (the same equations, state and integrator);
    // from the tethered start wake instead (the key removed) it does not.
    let dir = tempfile::tempdir().unwrap();
    let kinematics = dir.path().join("kinematics.toml");
    std::fs::write(&kinematics, t.kinematics.to_toml_string()).unwrap();
    let trimmed = t.scenario(&resolved, kinematics.to_str().unwrap()).unwrap();
    let written = trimmed
        .initial
        .induced_velocity
        .clone()
        .expect("the wake's start");
    assert_eq!(written, vec![[v.x, v.y, v.z]]);
    let text = trimmed.to_toml_string().unwrap();
    let back = Scenario::from_toml_str(&text, "trimmed.toml").unwrap();
    assert_eq!(back.initial.induced_velocity, Some(written));
    let periodicity = |s: &Scenario| {
        let run = danaus::simulate::simulate(s).unwrap();
        let (first, last) = (&run.samples[0], run.samples.last().unwrap());
        (last.velocity - first.velocity).norm()
    };
    let own = periodicity(&back);
    let mut tethered = back.clone();
    tethered.initial.induced_velocity = None;
    let other = periodicity(&tethered);
    eprintln!(
        "trimmed.toml: |v(T) - v(0)| = {own:.2e} m/s in the trim's wake, {other:.2e} in the tethered start's"
    );
    assert!(own <= t.report.residual.max(t.spec.tolerance), "{own:e}");
    assert!(other > 1e3 * own, "{other:e} vs {own:e}");
}

/// Model (62) with the `extended` profile: with the forward free set it finds no trim
/// (the lifting-line coefficients give more force than the stroke's three parameters can
/// take off within their bounds); with the pitch amplitude, stroke plane, pitch phase and
/// frequency free too it trims in the wake, at a lower frequency, and its `trimmed.toml`
/// flies the orbit (the wake's start and the Reynolds number pinned).
#[test]
fn the_extended_thorax_trim_needs_the_pitch_and_frequency_free() {
    let mut s = extended();
    s.model = ModelKind::PrescribedWings;
    let resolved = s.resolve().unwrap();
    let free: Vec<danaus_control::Parameter> = [
        "stroke_amplitude",
        "mean_stroke",
        "pitch_offset",
        "stroke_plane",
        "pitch_phase",
        "pitch_amplitude",
        "frequency",
    ]
    .iter()
    .map(|n| n.parse().unwrap())
    .collect();
    let request = TrimRequest {
        free: Some(free),
        ..TrimRequest::forward(ModelKind::PrescribedWings)
    };
    let t = trim_scenario(&resolved, &request).unwrap();
    let w = t.report.wake.expect("the wake's report");
    let p = t.params();
    eprintln!(
        "extended (62) trim: residual {:.2e}, {} iterations; wake {} outer iterations, \
         |G(v) - v| = {:.2e} m/s, v = {:?}; p = {:?}; open-loop multipliers {:?}; {:.1} s",
        t.report.residual,
        t.report.iterations,
        w.iterations,
        w.residual_mps,
        t.induced_flow().unwrap().as_slice(),
        p.as_slice(),
        &t.report.open_loop_multipliers[..3],
        t.report.wall_time_s
    );
    // Less force is needed than the recorded kinematics make: the frequency goes down.
    assert!(p[danaus_control::Parameter::Frequency.index()] < -0.05);
    let dir = tempfile::tempdir().unwrap();
    let kinematics = dir.path().join("kinematics.toml");
    std::fs::write(&kinematics, t.kinematics.to_toml_string()).unwrap();
    let trimmed = t.scenario(&resolved, kinematics.to_str().unwrap()).unwrap();
    let run = danaus::simulate::simulate(&trimmed).unwrap();
    let (first, last) = (&run.samples[0], run.samples.last().unwrap());
    let dv = (last.velocity - first.velocity).norm();
    let dw = (last.angular_velocity - first.angular_velocity).norm();
    eprintln!(
        "its trimmed.toml: |v(T) - v(0)| = {dv:.2e} m/s, |Omega(T) - Omega(0)| = {dw:.2e} rad/s"
    );
    // The residual (below the tolerance) bounds the trim's own periodicity; the flight
    // integrates the same equations from the same state at the trim's rtol.
    assert!(
        dv <= t.spec.tolerance && dw <= t.spec.tolerance,
        "{dv:e} {dw:e}"
    );
}

#[test]
fn a_start_wake_without_the_induced_flow_or_per_pair_is_named() {
    // The key without the induced flow would be silently ignored: it is refused, naming it.
    let text = "[initial]\ninduced_velocity = [[0.0, 0.0, 0.1]]\n";
    let e = Scenario::from_toml_str(text, "wake.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("initial.induced_velocity") && e.contains("[dynamics.aero.induced]"),
        "{e}"
    );
    // Two pairs' velocities for the one-pair Monarch.
    let mut s = extended();
    s.initial.induced_velocity = Some(vec![[0.0, 0.0, 0.1]; 2]);
    let e = s.resolve().unwrap().start_wake().unwrap_err().to_string();
    assert!(
        e.contains("initial.induced_velocity") && e.contains("1 pairs"),
        "{e}"
    );
}
