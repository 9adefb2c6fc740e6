//! [`Resolved`]: a [`Scenario`] turned into the inputs every command runs on, in one step:
//! the insect, the kinematics (a motion-capture trial fitted once, and kept), and the
//! options. Scenarios stay data; loading and fitting happen here.

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody, Run};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

use crate::error::{Error, Result};
use crate::mocap::MocapFit;
use crate::scenario::{KinematicsSource, MAX_OUTPUT_SAMPLES, MorphologySource, Scenario};

/// A scenario with its files loaded.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The scenario as read.
    pub scenario: Scenario,
    /// The insect it names.
    pub insect: Insect,
    /// The prescribed kinematics, with the scenario's abdomen override applied.
    pub kinematics: FlightKinematics,
    /// The measured trial and its fit, when the kinematics come from one (figures overlay
    /// it).
    pub measured: Option<MocapFit>,
}

impl Scenario {
    /// Loads the morphology and kinematics the scenario names (fitting a motion-capture
    /// trial once) and checks the output size against [`MAX_OUTPUT_SAMPLES`].
    ///
    /// # Errors
    /// A file that cannot be read or parsed, a trial the pipeline rejects, too many output
    /// samples for the kinematics' frequency.
    pub fn resolve(&self) -> Result<Resolved> {
        let insect = match &self.morphology {
            MorphologySource::Monarch => Insect::monarch(),
            MorphologySource::File(p) => {
                let path = self.resolve_path(p);
                Insect::load(&path).map_err(|e| Error::morphology_file(&path, e))?
            }
        };
        let mut measured = None;
        let k = match &self.kinematics {
            KinematicsSource::MonarchPaper => FlightKinematics::monarch_paper(),
            KinematicsSource::File(p) => FlightKinematics::load(&self.resolve_path(p))?,
            KinematicsSource::Inline(spec) => FlightKinematics::new((**spec).clone())?,
            KinematicsSource::Trial(p) => {
                let fit = crate::mocap::fit_trial_for(&self.resolve_path(p), &insect)?;
                let k = fit.kinematics.clone();
                measured = Some(fit);
                k
            }
        };
        let kinematics = match self.abdomen {
            Some(mode) => k.with_abdomen(mode),
            None => k,
        };
        let resolved = Resolved {
            scenario: self.clone(),
            insect,
            kinematics,
            measured,
        };
        let n = resolved.output_sample_count();
        if n > MAX_OUTPUT_SAMPLES as f64 {
            return Err(Error::Scenario {
                origin: self.display_name().to_string(),
                message: format!(
                    "duration x output.samples_per_wingbeat x f = {n:.0} samples is above \
                     the limit {MAX_OUTPUT_SAMPLES}"
                ),
            });
        }
        Ok(resolved)
    }
}

impl Resolved {
    /// Wingbeat frequency `f` of the kinematics (Hz).
    pub fn frequency(&self) -> f64 {
        self.kinematics.frequency()
    }

    /// The simulated span (s).
    pub fn span(&self) -> f64 {
        self.scenario.duration.seconds(self.frequency())
    }

    fn output_sample_count(&self) -> f64 {
        (self.span() * self.frequency() * f64::from(self.scenario.output.samples_per_wingbeat))
            .round()
            .max(1.0)
    }

    /// The output times: `samples_per_wingbeat` per wingbeat from `t0` to the end, both
    /// included (bounded by [`MAX_OUTPUT_SAMPLES`] when resolved).
    pub fn output_times(&self) -> Vec<f64> {
        let t0 = self.scenario.initial.time;
        let span = self.span();
        let n = self.output_sample_count() as usize;
        (0..=n).map(|k| t0 + span * k as f64 / n as f64).collect()
    }

    /// The scenario's dynamics options (`[dynamics]`).
    pub fn dynamics(&self) -> &DynamicsOptions {
        &self.scenario.dynamics
    }

    /// The scenario's integrator options (`[integrator]`).
    pub fn integrator(&self) -> &IntegratorOptions {
        &self.scenario.integrator
    }

    /// The multibody model of the insect with the scenario's dynamics options.
    ///
    /// # Errors
    /// Options or a morphology the dynamics reject.
    pub fn multibody(&self) -> Result<Multibody> {
        Ok(Multibody::new(
            &self.insect,
            self.scenario.dynamics.clone(),
        )?)
    }

    /// The run of danaus-dynamics for `body` (from [`Self::multibody`]).
    pub fn run<'a>(&'a self, body: &'a Multibody) -> Run<'a> {
        Run {
            kind: self.scenario.model,
            body,
            kinematics: &self.kinematics,
            initial: &self.scenario.initial,
            integrator: &self.scenario.integrator,
        }
    }
}
