//! Orbits that several tests of this binary analyse, found once per test run.

use std::sync::OnceLock;

use danaus_analysis::{FloquetOptions, FloquetProblem, FloquetReport, analyse};
use danaus_dynamics::ModelKind;

/// The options of [`monarch_62`]: the defaults (with the cross-check monodromy), no
/// convergence run.
pub(super) fn monarch_62_options() -> FloquetOptions {
    FloquetOptions {
        convergence_wingbeats: 0,
        ..FloquetOptions::default()
    }
}

/// The Floquet analysis of the Monarch's (62) orbit from the paper's initial condition
/// (Newton from it stalls, so `analyse` retries from the (63) orbit's velocity), computed
/// once and shared by the tests that need the orbit.
pub(super) fn monarch_62() -> &'static FloquetReport {
    static REPORT: OnceLock<FloquetReport> = OnceLock::new();
    REPORT.get_or_init(|| {
        let problem = FloquetProblem::monarch(ModelKind::PrescribedWings);
        analyse(&problem, &monarch_62_options()).expect("the (62) orbit of the Monarch")
    })
}
