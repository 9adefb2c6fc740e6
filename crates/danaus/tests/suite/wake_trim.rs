//! `danaus trim` with the `extended` profile's wake (issue 20): the trim of (63) carries
//! the wake's fixed point, reports it in `trim.json`, and differs from the trim without
//! the induced flow (the fixed point that cannot converge: danaus-control's
//! `wake_trim_that_does_not_converge_names_the_key`).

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
}
