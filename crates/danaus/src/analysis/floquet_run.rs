//! `danaus floquet` as a library: the [`FloquetRequest`] (its defaults and limits, which
//! the command line and Python both read), the Floquet problem and integrator of a
//! resolved scenario, the analysis and its files (`floquet.md`, `floquet.json`, figures).

use std::path::{Path, PathBuf};

use danaus_analysis::floquet::{self, FloquetOptions, FloquetProblem};
use danaus_dynamics::JointGains;
use danaus_dynamics::ModelKind;
use danaus_dynamics::integrate::IntegratorOptions;

use crate::error::{Error, Result};
use crate::output::RunDir;
use crate::resolve::Resolved;

/// A Floquet analysis as `danaus floquet` and `danaus.floquet()` ask for it. [`Default`]
/// holds every field's default, which both read; [`Self::validate`] holds the limits both
/// check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetRequest {
    /// The model whose periodic orbit is analysed. Default [`Self::DEFAULT_MODEL`], the
    /// prescribed-thorax model (63) (3x3, fast).
    pub model: ModelKind,
    /// `(rtol, atol)` of the integrator, each finite and above zero. Default `None`: the
    /// scenario's `[integrator]` tightened ([`floquet_integrator`]).
    pub tolerances: Option<(f64, f64)>,
    /// Wingbeats of the forward run that checks the convergence to the orbit (0 skips
    /// it). Default [`Self::DEFAULT_CONVERGENCE_WINGBEATS`].
    pub convergence_wingbeats: usize,
    /// The natural frequency of the full model's joint feedback (Hz, finite, at least
    /// zero; 0 is open-loop torques); `Some` only with [`ModelKind::Full`]. Default
    /// `None`: [`DEFAULT_JOINT_FREQUENCY_HZ`] for (57).
    pub joint_frequency_hz: Option<f64>,
    /// The damping ratio of the full model's joint feedback (finite, at least zero);
    /// `Some` only with [`ModelKind::Full`]. Default `None`: [`DEFAULT_JOINT_DAMPING`].
    pub joint_damping: Option<f64>,
}

impl FloquetRequest {
    /// The default model, (63).
    pub const DEFAULT_MODEL: ModelKind = ModelKind::PrescribedThorax;
    /// The default length of the convergence run (wingbeats).
    pub const DEFAULT_CONVERGENCE_WINGBEATS: usize = 20;

    /// Checks what the types do not hold: positive finite tolerances, finite non-negative
    /// joint options, joint options only with the full model (the others have no joints
    /// to feed back, so a joint option there is an error rather than silently unused).
    /// danaus-analysis checks the convergence run's length against its own bound.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the option and the cause.
    pub fn validate(&self) -> Result<()> {
        if let Some((rtol, atol)) = self.tolerances {
            for (name, x) in [("--rtol", rtol), ("--atol", atol)] {
                if !(x.is_finite() && x > 0.0) {
                    return Err(Error::Invalid(format!(
                        "floquet: {name} {x} is not a finite number > 0"
                    )));
                }
            }
        }
        for (name, x) in [
            ("--joint-frequency", self.joint_frequency_hz),
            ("--joint-damping", self.joint_damping),
        ] {
            if let Some(x) = x
                && !(x.is_finite() && x >= 0.0)
            {
                return Err(Error::Invalid(format!(
                    "floquet: {name} {x} is not a finite number >= 0"
                )));
            }
        }
        self.joint_feedback().map(|_| ())
    }

    /// The joint feedback of the request ([`floquet_joint_feedback`]).
    ///
    /// # Errors
    /// As [`floquet_joint_feedback`].
    pub fn joint_feedback(&self) -> Result<JointGains> {
        floquet_joint_feedback(self.model, self.joint_frequency_hz, self.joint_damping)
    }

    /// The integrator of the request on `resolved` ([`floquet_integrator`]).
    pub fn integrator(&self, resolved: &Resolved) -> IntegratorOptions {
        floquet_integrator(resolved, self.tolerances)
    }

    /// Runs the analysis the request asks for on `resolved`: [`Self::validate`], then
    /// [`run_floquet`] with [`Self::integrator`] and [`Self::joint_feedback`].
    ///
    /// ```
    /// use danaus::Scenario;
    /// use danaus::analysis::FloquetRequest;
    /// let resolved = Scenario::monarch_default().resolve()?;
    /// let report = FloquetRequest::default().run(&resolved)?;
    /// // (63): three multipliers, one per velocity component.
    /// assert_eq!(report.multipliers.len(), 3);
    /// # Ok::<(), danaus::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Self::validate`] and [`run_floquet`].
    pub fn run(&self, resolved: &Resolved) -> Result<floquet::FloquetReport> {
        self.validate()?;
        run_floquet(
            resolved,
            self.model,
            self.convergence_wingbeats,
            self.joint_feedback()?,
            self.integrator(resolved),
        )
    }
}

impl Default for FloquetRequest {
    fn default() -> Self {
        Self {
            model: Self::DEFAULT_MODEL,
            tolerances: None,
            convergence_wingbeats: Self::DEFAULT_CONVERGENCE_WINGBEATS,
            joint_frequency_hz: None,
            joint_damping: None,
        }
    }
}

/// The Floquet problem of a resolved scenario: its insect, kinematics (with the abdomen
/// override), `[dynamics]` options and `[initial]` condition, for `model`.
pub fn floquet_problem(resolved: &Resolved, model: ModelKind) -> FloquetProblem {
    FloquetProblem {
        insect: resolved.insect.clone(),
        kinematics: resolved.kinematics.clone(),
        dynamics: resolved.dynamics().clone(),
        model,
        initial: resolved.scenario.initial.clone(),
    }
}

/// The integrator of the Floquet analysis: `tolerances` (`--rtol`, `--atol`) when given,
/// else the scenario's `[integrator]` tightened to
/// [`floquet::tightened_integrator`]'s limits (Newton's differences of the Poincare map
/// amplify the integration noise, so it needs `rtol <= 1e-10`, `atol <= 1e-12`).
pub fn floquet_integrator(
    resolved: &Resolved,
    tolerances: Option<(f64, f64)>,
) -> IntegratorOptions {
    match tolerances {
        Some((rtol, atol)) => IntegratorOptions {
            rtol,
            atol,
            ..*resolved.integrator()
        },
        None => floquet::tightened_integrator(resolved.integrator()),
    }
}

/// The JSON summary written as `floquet.json`: the whole [`floquet::FloquetReport`]
/// (multipliers, verdict, decay time, fixed point, Newton history, convergence) plus the
/// moduli of the multipliers for convenience. Non-finite numbers are written as `null`.
pub fn floquet_json(report: &floquet::FloquetReport) -> Result<String> {
    let mut value = serde_json::to_value(report)
        .map_err(|e| Error::Invalid(format!("floquet report to JSON: {e}")))?;
    if let Some(obj) = value.as_object_mut() {
        let moduli: Vec<f64> = report.multipliers.iter().map(|m| m.modulus()).collect();
        obj.insert("moduli".into(), serde_json::json!(moduli));
    }
    serde_json::to_string_pretty(&value)
        .map_err(|e| Error::Invalid(format!("floquet report to JSON: {e}")))
}

/// Writes `floquet.md`, `floquet.json` and the two figures as the run directory `out`
/// ([`add_floquet`]); figure failures go to `warn`. Returns the files published, the
/// manifest last.
///
/// # Errors
/// As [`RunDir::create`] (e.g. `out` holds files that are not a `floquet` run's) and
/// [`RunDir::commit`].
pub fn write_floquet(
    out: &Path,
    report: &floquet::FloquetReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut run = RunDir::create(out, "floquet")?;
    add_floquet(&mut run, report, figures, warn)?;
    run.commit()
}

/// Adds `floquet.md`, `floquet.json` and (if `figures`) the multipliers and convergence
/// figures to `run`; figure failures go to `warn`.
///
/// # Errors
/// A file that cannot be written into the run.
#[cfg_attr(not(feature = "figures"), allow(unused_variables, unused_mut))]
pub fn add_floquet(
    run: &mut RunDir,
    report: &floquet::FloquetReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    let table = format!("```text\n{}```\n", report.render_table());
    run.write_bytes("floquet.md", table.as_bytes())?;
    run.write_bytes("floquet.json", floquet_json(report)?.as_bytes())?;
    #[cfg(feature = "figures")]
    if figures {
        let figs = [
            (
                "floquet_multipliers",
                crate::figures::multipliers_figure(report),
            ),
            (
                "floquet_convergence",
                crate::figures::convergence_figure(report),
            ),
        ];
        crate::output::add_figures(run, &figs, warn)?;
    }
    Ok(())
}

/// The default natural frequency of the full model's joint feedback (Hz): the one joint
/// driver's default, [`danaus_dynamics::JointGains::DEFAULT_FREQUENCY_HZ`].
pub const DEFAULT_JOINT_FREQUENCY_HZ: f64 = danaus_dynamics::JointGains::DEFAULT_FREQUENCY_HZ;

/// The default damping ratio `zeta` of the full model's joint feedback,
/// [`danaus_dynamics::JointGains::DEFAULT_DAMPING_RATIO`].
pub const DEFAULT_JOINT_DAMPING: f64 = danaus_dynamics::JointGains::DEFAULT_DAMPING_RATIO;

/// The joint feedback of the Floquet analysis of `model` from the options given
/// (`--joint-frequency`, `--joint-damping`; `None`: not given): for the full model (57)
/// each defaults to [`DEFAULT_JOINT_FREQUENCY_HZ`], [`DEFAULT_JOINT_DAMPING`]; the other
/// models have no joints to feed back, so either option given with them is an error
/// rather than silently unused.
///
/// ```
/// use danaus::ModelKind;
/// use danaus::analysis::floquet_joint_feedback;
/// let f = floquet_joint_feedback(ModelKind::Full, None, Some(0.5))?;
/// assert_eq!((f.frequency_hz, f.damping_ratio), (120.0, 0.5));
/// assert!(floquet_joint_feedback(ModelKind::PrescribedThorax, None, Some(0.5)).is_err());
/// assert!(floquet_joint_feedback(ModelKind::PrescribedThorax, None, None)?.is_open_loop());
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// [`Error::Invalid`] naming the option for a model other than `full`.
pub fn floquet_joint_feedback(
    model: ModelKind,
    frequency_hz: Option<f64>,
    damping_ratio: Option<f64>,
) -> Result<JointGains> {
    if model != ModelKind::Full {
        let given = [
            ("--joint-frequency", frequency_hz.is_some()),
            ("--joint-damping", damping_ratio.is_some()),
        ];
        if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
            return Err(Error::Invalid(format!(
                "{name} applies to --model full only (got --model {model}, which has no \
                 joint feedback)"
            )));
        }
        return Ok(JointGains {
            frequency_hz: 0.0,
            damping_ratio: DEFAULT_JOINT_DAMPING,
        });
    }
    Ok(JointGains {
        frequency_hz: frequency_hz.unwrap_or(DEFAULT_JOINT_FREQUENCY_HZ),
        damping_ratio: damping_ratio.unwrap_or(DEFAULT_JOINT_DAMPING),
    })
}

/// Runs the Floquet analysis of a resolved scenario with `integrator` (see
/// [`floquet_integrator`]; `joint_feedback`: the full model's joint feedback, ignored by
/// the other models; a non-default one with another model is an error rather than
/// silently unused).
///
/// # Errors
/// Feedback with a model other than (57), invalid options (e.g. too many convergence
/// wingbeats), a failing analysis.
pub fn run_floquet(
    resolved: &Resolved,
    model: ModelKind,
    convergence_wingbeats: usize,
    joint_feedback: JointGains,
    integrator: IntegratorOptions,
) -> Result<floquet::FloquetReport> {
    if model != ModelKind::Full && !joint_feedback.is_open_loop() {
        return Err(Error::Invalid(format!(
            "--joint-frequency applies to --model full only (got --model {model})"
        )));
    }
    crate::resolve::require_one_pair(resolved, "the Floquet analysis")?;
    let problem = floquet_problem(resolved, model);
    let options = FloquetOptions {
        integrator: crate::resolve::integrator_for(&integrator, convergence_wingbeats as f64),
        convergence_wingbeats,
        joint_feedback,
        ..FloquetOptions::default()
    };
    Ok(floquet::analyse(&problem, &options)?)
}
