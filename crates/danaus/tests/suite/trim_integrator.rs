//! The trim's integrator: the per-model tolerances Newton needs, or the scenario's
//! `[integrator]` where it is tighter, said in `trim.json`; a flight about the trim
//! integrates with the same tolerances.

use danaus::Scenario;
use danaus::control::trim::honour_scenario_tolerances;
use danaus::control::{TrimRequest, trim_scenario};
use danaus::dynamics::ModelKind;
use danaus::dynamics::integrate::IntegratorOptions;

/// Each tolerance is the smaller of the trim's and the scenario's; the source says
/// whether the scenario tightened either.
#[test]
fn the_tighter_tolerance_wins_each_on_its_own() {
    let trim = IntegratorOptions::adaptive(1e-9, 1e-11);
    for (scenario, rtol, atol, source) in [
        ((1e-8, 1e-10), 1e-9, 1e-11, "trim"),
        ((1e-9, 1e-11), 1e-9, 1e-11, "trim"),
        ((1e-12, 1e-10), 1e-12, 1e-11, "scenario"),
        ((1e-8, 1e-14), 1e-9, 1e-14, "scenario"),
    ] {
        let s = IntegratorOptions::adaptive(scenario.0, scenario.1);
        let (o, used) = honour_scenario_tolerances(&trim, &s);
        assert_eq!((o.rtol, o.atol, used.source), (rtol, atol, source));
        assert_eq!((used.rtol, used.atol), (o.rtol, o.atol));
        // Only the tolerances come from the scenario.
        assert_eq!((o.method, o.max_steps), (trim.method, trim.max_steps));
    }
}

/// The embedded Monarch's `[integrator]` (rtol 1e-8) is looser than the (63) trim's
/// 1e-10: the trim keeps its own. A scenario at rtol 1e-12 is tighter: the trim runs
/// with it, says so, and finds the same trim.
#[test]
fn a_tighter_scenario_integrator_reaches_the_trim_and_is_named() {
    let request = TrimRequest::forward(ModelKind::PrescribedThorax);
    let nominal = trim_scenario(&Scenario::monarch_default().resolve().unwrap(), &request).unwrap();
    assert_eq!(nominal.report.integrator.source, "trim");
    assert_eq!(nominal.spec.integrator.rtol, 1e-10);
    let mut tight = Scenario::monarch_default();
    tight.integrator.rtol = 1e-12;
    tight.integrator.atol = 1e-14;
    let tight = trim_scenario(&tight.resolve().unwrap(), &request).unwrap();
    let used = tight.report.integrator;
    assert_eq!(
        (used.rtol, used.atol, used.source),
        (1e-12, 1e-14, "scenario")
    );
    assert_eq!(
        (tight.spec.integrator.rtol, tight.spec.integrator.atol),
        (1e-12, 1e-14)
    );
    let json: serde_json::Value =
        serde_json::to_value(&tight.report).expect("trim.json serialises");
    assert_eq!(json["integrator"]["source"], "scenario");
    // The two trims solve the same conditions, so they are the same trim up to the looser
    // one's error: its residual below 1e-8 m/s, with the mean velocity moving by order
    // 1 m/s per radian of a free parameter, is 1e-8 rad; 1e-6 leaves a factor 100.
    for (k, a) in &nominal.report.parameters {
        let b = tight.report.parameters[k];
        assert!((a - b).abs() < 1e-6, "{k}: {a} vs {b}");
    }
}
