//! The errata-impact table: how far each of the five choices by which the authors' runs
//! differ from the paper as written (with its errata corrected) moves the trial simulation.
//!
//! The five as-run choices (facts about the authors' published simulation code, see
//! `docs/reliability.md`, "The paper as its authors ran it"):
//!
//! 1. the thorax pitch hand-tuned relative to its fit: `A0 - 3 deg`, `AN, BN x 1.3`;
//! 2. no rotational force (section III.D);
//! 3. eq. (18) as printed (`Q Omega`, erratum 6 not applied);
//! 4. the span integral as a sum over 50 equally spaced stations;
//! 5. Table 1's wing mass centre `nu_Ry` (half the thin plate's, erratum 7).
//!
//! Each is applied alone, then all five together, on the validation's own trial run (the
//! kinematics fitted to the trial, the trial's initial velocity and duration), so the first
//! row is the validation's headline ratio and every other row says how much of its
//! over-prediction that choice explains. A second pair of rows runs the paper's Fig. 12
//! start (`x_dot(0) = [1.0, 0, -0.3]` m/s, the authors' fits, five wingbeats) as written
//! and as run, the latter from `data/scenarios/monarch_paper_asrun.toml`.

use danaus::aero::{SpanQuadrature, VelocityModel};
use danaus::kinematics::{Angle, AngleLaw, FlightKinematics};
use danaus::morphology::WingMassCentre;
use danaus::simulate::{FlightSummary, Trajectory};
use danaus::{Resolved, Scenario};
use rayon::prelude::*;

use crate::error::XtaskError;
use crate::workspace_root;

/// The as-run scenario, relative to the workspace root.
pub const AS_RUN_SCENARIO: &str = "data/scenarios/monarch_paper_asrun.toml";
/// The paper-as-written Fig. 12 scenario, relative to the workspace root.
pub const AS_WRITTEN_SCENARIO: &str = "data/scenarios/monarch_paper_x.toml";

/// Span stations of the authors' equal-station sum.
pub const AS_RUN_STATIONS: usize = 50;
/// The hand-tuned thorax pitch: `A0` lowered by this many degrees ...
pub const PITCH_OFFSET_DEG: f64 = -3.0;
/// ... and the harmonics multiplied by this factor.
pub const PITCH_GAIN: f64 = 1.3;

/// One way the authors' runs differ from the paper as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AsRunChoice {
    /// Thorax pitch `A0 - 3 deg`, `AN, BN x 1.3`.
    PitchTuned,
    /// Rotational force of eqs. (33)-(38) off.
    NoRotationalForce,
    /// Eq. (18) as printed: `Q Omega` in the span term.
    Eq18AsPrinted,
    /// 50 equally spaced span stations instead of Gauss-Legendre.
    EqualStations,
    /// Table 1's `nu_Ry` (half the thin plate's).
    Table1MassCentre,
}

impl AsRunChoice {
    /// The five, in the order of the table.
    pub const ALL: [AsRunChoice; 5] = [
        AsRunChoice::PitchTuned,
        AsRunChoice::NoRotationalForce,
        AsRunChoice::Eq18AsPrinted,
        AsRunChoice::EqualStations,
        AsRunChoice::Table1MassCentre,
    ];

    /// The row label.
    pub fn label(self) -> &'static str {
        match self {
            AsRunChoice::PitchTuned => "thorax pitch hand-tuned (A0 - 3 deg, AN/BN x 1.3)",
            AsRunChoice::NoRotationalForce => "rotational force off (sec. III.D)",
            AsRunChoice::Eq18AsPrinted => "eq. (18) as printed, Q Omega (erratum 6)",
            AsRunChoice::EqualStations => "50 equal span stations (not Gauss-Legendre)",
            AsRunChoice::Table1MassCentre => "Table 1 nu_Ry, half the plate's (erratum 7)",
        }
    }

    /// Applies the choice to a run.
    fn apply(self, run: &mut Resolved) -> Result<(), XtaskError> {
        let aero = &mut run.scenario.dynamics.aero;
        match self {
            AsRunChoice::PitchTuned => run.kinematics = hand_tuned_pitch(&run.kinematics)?,
            AsRunChoice::NoRotationalForce => aero.rotational_force = false,
            AsRunChoice::Eq18AsPrinted => aero.velocity = VelocityModel::FullAsPrinted,
            AsRunChoice::EqualStations => {
                aero.span_quadrature = SpanQuadrature::EqualStations;
                aero.nodes = AS_RUN_STATIONS;
            }
            AsRunChoice::Table1MassCentre => {
                run.insect = run
                    .insect
                    .clone()
                    .with_wing_mass_centre(WingMassCentre::Table1);
            }
        }
        Ok(())
    }
}

/// The authors' hand tuning of a Fourier thorax pitch: `A0 + PITCH_OFFSET_DEG`, every
/// `AN`, `BN` times `PITCH_GAIN`, i.e. `theta_B' = 1.3 theta_B - 0.3 A0 - 3 deg`.
///
/// # Errors
/// [`XtaskError::Missing`] when the thorax pitch is not a Fourier series; the kinematics'
/// validation errors.
pub fn hand_tuned_pitch(k: &FlightKinematics) -> Result<FlightKinematics, XtaskError> {
    let AngleLaw::Fourier {
        a0_deg,
        an_deg,
        bn_deg,
        harmonic,
        fitted_frequency_hz,
    } = &k.spec().thorax_pitch
    else {
        return Err(XtaskError::Missing(
            "a Fourier thorax pitch to hand-tune (the as-run choice 1)".into(),
        ));
    };
    let law = AngleLaw::Fourier {
        a0_deg: a0_deg + PITCH_OFFSET_DEG,
        an_deg: an_deg.iter().map(|a| a * PITCH_GAIN).collect(),
        bn_deg: bn_deg.iter().map(|b| b * PITCH_GAIN).collect(),
        harmonic: *harmonic,
        fitted_frequency_hz: *fitted_frequency_hz,
    };
    k.with_law(Angle::ThoraxPitch, law)
        .map_err(|e| XtaskError::Danaus(e.into()))
}

/// One row of the table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ErrataRow {
    /// What was changed.
    pub case: String,
    /// Final position `x(T)` relative to the start (m, NED).
    pub x_end_m: [f64; 3],
    /// Final velocity `v(T)` (m/s, NED).
    pub v_end_mps: [f64; 3],
    /// Mean forward speed (m/s).
    pub forward_speed_mps: f64,
    /// Mean climb rate (m/s).
    pub climb_rate_mps: f64,
    /// Simulated / measured forward speed.
    pub forward_speed_ratio: f64,
    /// Simulated / measured climb rate.
    pub climb_rate_ratio: f64,
    /// Share of the first row's forward-speed excess `r0 - 1` this case removes,
    /// `(r0 - r) / (r0 - 1)`.
    pub forward_excess_explained: f64,
    /// The same for the climb rate.
    pub climb_excess_explained: f64,
}

/// The whole errata-impact study.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ErrataImpact {
    /// On the validation's trial run: Danaus, each choice alone, all five.
    pub trial: Vec<ErrataRow>,
    /// The Fig. 12 start: the paper as written, as run.
    pub fig12: Vec<ErrataRow>,
}

fn row(
    case: &str,
    traj: &Trajectory,
    measured: &FlightSummary,
    base: Option<(f64, f64)>,
) -> ErrataRow {
    let (a, b) = (&traj.samples[0], &traj.samples[traj.samples.len() - 1]);
    let s = traj.summary();
    let fr = s.forward_speed / measured.forward_speed;
    let cr = s.climb_rate / measured.climb_rate;
    let (f0, c0) = base.unwrap_or((fr, cr));
    let d = b.position - a.position;
    ErrataRow {
        case: case.to_string(),
        x_end_m: [d.x, d.y, d.z],
        v_end_mps: [b.velocity.x, b.velocity.y, b.velocity.z],
        forward_speed_mps: s.forward_speed,
        climb_rate_mps: s.climb_rate,
        forward_speed_ratio: fr,
        climb_rate_ratio: cr,
        forward_excess_explained: (f0 - fr) / (f0 - 1.0),
        climb_excess_explained: (c0 - cr) / (c0 - 1.0),
    }
}

/// Runs the table: `base` is the validation's trial run (resolved), `measured` the
/// measured mean speeds it is compared with. The runs go in parallel (rayon).
///
/// # Errors
/// A failing simulation, an as-run scenario file that cannot be read, a thorax pitch that
/// is not a Fourier series.
pub fn errata_impact(
    base: &Resolved,
    measured: &FlightSummary,
) -> Result<ErrataImpact, XtaskError> {
    let mut cases: Vec<(String, Resolved)> = vec![(
        "Danaus: the paper with its errata, rotational force on".into(),
        base.clone(),
    )];
    for c in AsRunChoice::ALL {
        let mut r = base.clone();
        c.apply(&mut r)?;
        cases.push((format!("only: {}", c.label()), r));
    }
    let mut all = base.clone();
    for c in AsRunChoice::ALL {
        c.apply(&mut all)?;
    }
    cases.push(("all five: the paper as its authors ran it".into(), all));

    let root = workspace_root();
    let written = Scenario::load(&root.join(AS_WRITTEN_SCENARIO))?.resolve()?;
    // The scenario sets all five choices, Table 1's nu_Ry by its `wing_mass_centre` key.
    let as_run = Scenario::load(&root.join(AS_RUN_SCENARIO))?.resolve()?;
    cases.push((
        format!("Fig. 12 start, as written ({AS_WRITTEN_SCENARIO})"),
        written,
    ));
    cases.push((format!("Fig. 12 start, as run ({AS_RUN_SCENARIO})"), as_run));

    let n_trial = AsRunChoice::ALL.len() + 2;
    let trial = relative_rows(&cases[..n_trial], measured)?;
    let fig12 = relative_rows(&cases[n_trial..], measured)?;
    Ok(ErrataImpact { trial, fig12 })
}

/// Runs the cases in parallel (rayon) and gives their rows, the excess explained relative
/// to the first case's.
///
/// # Errors
/// A failing simulation.
pub(super) fn relative_rows(
    cases: &[(String, Resolved)],
    measured: &FlightSummary,
) -> Result<Vec<ErrataRow>, XtaskError> {
    let trajectories: Vec<Trajectory> = cases
        .par_iter()
        .map(|(_, r)| danaus::simulate::simulate_resolved(r, &mut |_| {}))
        .collect::<danaus::Result<_>>()?;
    let mut rows: Vec<ErrataRow> = Vec::with_capacity(cases.len());
    for ((case, _), t) in cases.iter().zip(&trajectories) {
        let base = rows
            .first()
            .map(|f| (f.forward_speed_ratio, f.climb_rate_ratio));
        rows.push(row(case, t, measured, base));
    }
    Ok(rows)
}

/// The table as printed and in the report.
pub fn errata_table(rows: &[ErrataRow]) -> danaus::report::TextTable {
    let mut t = danaus::report::TextTable::new([
        "case",
        "x(T) (m)",
        "v(T) (m/s)",
        "fwd ratio",
        "climb ratio",
        "fwd excess explained",
        "climb excess explained",
    ]);
    let v3 = |v: &[f64; 3]| format!("[{:.4}, {:.4}, {:.4}]", v[0], v[1], v[2]);
    let pct = |x: f64| {
        if x.is_finite() {
            format!("{:.0}%", 100.0 * x)
        } else {
            "-".into()
        }
    };
    for (i, r) in rows.iter().enumerate() {
        t.row([
            r.case.clone(),
            v3(&r.x_end_m),
            v3(&r.v_end_mps),
            format!("{:.3}", r.forward_speed_ratio),
            format!("{:.3}", r.climb_rate_ratio),
            if i == 0 {
                "-".into()
            } else {
                pct(r.forward_excess_explained)
            },
            if i == 0 {
                "-".into()
            } else {
                pct(r.climb_excess_explained)
            },
        ]);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand tuning applied to the authors' fit of the thorax pitch is exactly the
    /// shipped as-run kinematics (which carries the numbers written out by hand).
    #[test]
    fn hand_tuning_the_authors_fit_gives_the_as_run_kinematics() {
        let tuned = hand_tuned_pitch(&FlightKinematics::monarch_paper()).unwrap();
        let as_run = FlightKinematics::monarch_paper_as_run();
        for i in 0..200 {
            let t = i as f64 * 1e-3;
            let (a, b) = (
                tuned.angle(Angle::ThoraxPitch, t),
                as_run.angle(Angle::ThoraxPitch, t),
            );
            // Both are the same three-term series; only rounding of the printed
            // coefficients (15-16 digits) separates them.
            assert!((a.value - b.value).abs() < 1e-12, "t = {t}");
            assert!((a.rate - b.rate).abs() < 1e-9, "t = {t}");
        }
    }

    /// The shipped as-run scenario sets exactly choices 2-4 and the tuned pitch.
    #[test]
    fn the_as_run_scenario_sets_the_as_run_options() {
        let s = Scenario::load(&workspace_root().join(AS_RUN_SCENARIO)).unwrap();
        let a = &s.dynamics.aero;
        assert!(!a.rotational_force);
        assert_eq!(a.velocity, VelocityModel::FullAsPrinted);
        assert_eq!(a.span_quadrature, SpanQuadrature::EqualStations);
        assert_eq!(a.nodes, AS_RUN_STATIONS);
        let written = Scenario::load(&workspace_root().join(AS_WRITTEN_SCENARIO)).unwrap();
        assert_eq!(s.initial, written.initial);
        assert_eq!(s.duration, written.duration);
        let r = s.resolve().unwrap();
        assert_eq!(
            r.kinematics.spec(),
            FlightKinematics::monarch_paper_as_run().spec()
        );
    }
}
