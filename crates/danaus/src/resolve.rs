//! [`Resolved`]: a [`Scenario`] turned into the inputs every command runs on, in one step:
//! the insect, the kinematics (a motion-capture trial fitted once, and kept), and the
//! options. Scenarios stay data; loading and fitting happen here.

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody, Run};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

use danaus_dynamics::tethered::HeldInsect;
use danaus_dynamics::wake::Wake;
use danaus_lie::Vec3;

use crate::error::{Error, Result};
use crate::mocap::MocapFit;
use crate::scenario::{KinematicsSource, MAX_OUTPUT_SAMPLES, MorphologySource, Scenario};

/// The steps per wingbeat a long run's default step limit allows: 1000, five times what
/// Dormand-Prince takes per Monarch wingbeat at the default tolerances (about 200) and 2.5
/// times RKMK4's at its usual `h = 2.5e-4` s (391 at 10.2 Hz).
pub const STEPS_PER_WINGBEAT: f64 = 1000.0;

/// The integrator of a run of `wingbeats` wingbeats: `options` as given, except that the
/// default `max_steps` (1e6, [`IntegratorOptions::default`], which allows some 5000
/// wingbeats) is raised to [`STEPS_PER_WINGBEAT`] per wingbeat for longer runs, up to
/// [`danaus_dynamics::integrate::MAX_STEPS_LIMIT`] (1e8, reached at the longest scenario,
/// 1e5 wingbeats). Any other `max_steps` is the user's choice and kept.
///
/// ```
/// use danaus::dynamics::integrate::IntegratorOptions;
/// let o = danaus::resolve::integrator_for(&IntegratorOptions::default(), 1e5);
/// assert_eq!(o.max_steps, 100_000_000);
/// let mine = IntegratorOptions { max_steps: 5000, ..Default::default() };
/// assert_eq!(danaus::resolve::integrator_for(&mine, 1e5).max_steps, 5000);
/// ```
pub fn integrator_for(options: &IntegratorOptions, wingbeats: f64) -> IntegratorOptions {
    let default = IntegratorOptions::default().max_steps;
    let mut o = *options;
    if o.max_steps == default && wingbeats.is_finite() {
        let budget = (STEPS_PER_WINGBEAT * wingbeats.max(0.0)).ceil();
        let limit = danaus_dynamics::integrate::MAX_STEPS_LIMIT as f64;
        o.max_steps = budget.clamp(default as f64, limit) as usize;
    }
    o
}

/// A scenario with its files loaded. Built by [`Scenario::resolve`] or
/// [`Scenario::resolve_with`] only (`non_exhaustive`: no struct literal outside the
/// crate), so that every `Resolved` has passed their checks.
#[derive(Debug, Clone)]
#[non_exhaustive]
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
    /// Loads the morphology (the embedded Monarch with the scenario's `wing_mass_centre`,
    /// or a file) and kinematics the scenario names (fitting a motion-capture trial once) and checks the output size against [`MAX_OUTPUT_SAMPLES`]. The integrator's
    /// `max_steps` follows the duration ([`integrator_for`]), and a fixed step `h` (or
    /// `h_max`) that needs more steps than that is refused. A morphology
    /// file with an `[aero]` table (a species file) sets the aerodynamic options, the
    /// scenario's `[dynamics.aero]` keys overriding it key by key; the resolved scenario's
    /// `dynamics.aero` holds the options as run (see [`crate::species::species_aero`]).
    ///
    /// # Errors
    /// A file that cannot be read or parsed, a species `[aero]` table with an unknown,
    /// mistyped or out-of-range key (naming the file and key), a trial the pipeline
    /// rejects, too many output samples for the kinematics' frequency, a step size that
    /// needs more than `integrator.max_steps` steps (naming `integrator.h` or `h_max`).
    pub fn resolve(&self) -> Result<Resolved> {
        let mut scenario = self.clone();
        let insect = match &self.morphology {
            MorphologySource::Monarch => match self.wing_mass_centre {
                Some(choice) => Insect::monarch().with_wing_mass_centre(choice),
                None => Insect::monarch(),
            },
            MorphologySource::File(p) => {
                let path = self.resolve_path(p);
                let insect = Insect::load(&path).map_err(|e| Error::morphology_file(&path, e))?;
                if let Some(aero) = crate::species::species_aero(self, &insect, &path)? {
                    scenario.dynamics.aero = aero;
                }
                insect
            }
        };
        let (k, measured) = self.load_kinematics(&self.kinematics, &insect)?;
        let kinematics = match self.abdomen {
            Some(mode) => k.with_abdomen(mode),
            None => k,
        };
        Self::checked(Resolved {
            scenario,
            insect,
            kinematics,
            measured,
        })
    }

    /// [`Self::resolve`] on an insect and kinematics already at hand instead of the ones
    /// the scenario names (a trial fitted once and flown under several scenarios, as the
    /// validation does): the same checks of the integrator's span, the output size and
    /// the wing mass-centre offset; the scenario's abdomen override is applied.
    ///
    /// ```
    /// use danaus::Scenario;
    /// use danaus::kinematics::FlightKinematics;
    /// use danaus::morphology::Insect;
    /// let s = Scenario::monarch_default();
    /// let r = s.resolve_with(Insect::monarch(), FlightKinematics::monarch_paper_as_run())?;
    /// assert_eq!(r.kinematics.frequency(), FlightKinematics::monarch_paper_as_run().frequency());
    /// # Ok::<(), danaus::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Self::resolve`] after the loading.
    pub fn resolve_with(&self, insect: Insect, kinematics: FlightKinematics) -> Result<Resolved> {
        let kinematics = match self.abdomen {
            Some(mode) => kinematics.with_abdomen(mode),
            None => kinematics,
        };
        Self::checked(Resolved {
            scenario: self.clone(),
            insect,
            kinematics,
            measured: None,
        })
    }

    /// The checks of a resolved scenario, its integrator's step limit set.
    fn checked(mut resolved: Resolved) -> Result<Resolved> {
        let origin = resolved.scenario.display_name().to_string();
        // The step limit follows the duration, and a step size that cannot reach the end
        // within it is refused now rather than after max_steps steps.
        let wingbeats = resolved.span() * resolved.frequency();
        let integrator = integrator_for(resolved.integrator(), wingbeats);
        integrator
            .check_span(resolved.span())
            .map_err(|e| Error::Scenario {
                origin: origin.clone(),
                message: format!("integrator: {e}"),
            })?;
        resolved.scenario.integrator = integrator;
        let n = resolved.output_sample_count();
        if n > MAX_OUTPUT_SAMPLES as f64 {
            return Err(Error::Scenario {
                origin,
                message: format!(
                    "duration x output.samples_per_wingbeat x f = {n:.0} samples is above \
                     the limit {MAX_OUTPUT_SAMPLES}"
                ),
            });
        }
        resolved.check_wing_mass_centre_offset()?;
        Ok(resolved)
    }
}

impl Scenario {
    /// The kinematics a source names (a trial fitted with the pipeline, its fit returned).
    fn load_kinematics(
        &self,
        source: &KinematicsSource,
        insect: &Insect,
    ) -> Result<(FlightKinematics, Option<MocapFit>)> {
        Ok(match source {
            KinematicsSource::MonarchPaper => (FlightKinematics::monarch_paper(), None),
            KinematicsSource::File(p) => (FlightKinematics::load(&self.resolve_path(p))?, None),
            KinematicsSource::Inline(spec) => (FlightKinematics::new((**spec).clone())?, None),
            KinematicsSource::Trial(p) => {
                let fit = crate::mocap::fit_trial_for(&self.resolve_path(p), insect)?;
                (fit.kinematics.clone(), Some(fit))
            }
        })
    }
}

impl Resolved {
    /// The kinematics of every wing pair of the insect, the first pair's (the scenario's
    /// `kinematics`, with its abdomen override) first, then each further pair's from
    /// `[pair_kinematics]` or, when not named there, the first pair's.
    ///
    /// # Errors
    /// A `[pair_kinematics]` name that is not a further pair of the insect; the errors of
    /// loading the named kinematics.
    pub fn pair_kinematics(&self) -> Result<Vec<FlightKinematics>> {
        let pairs = self.insect.wing_pairs();
        if let Some(name) = self
            .scenario
            .pair_kinematics
            .keys()
            .find(|n| !pairs.iter().skip(1).any(|p| &p.name == *n))
        {
            return Err(Error::Scenario {
                origin: self.scenario.display_name().to_string(),
                message: format!(
                    "pair_kinematics.{name}: the insect has no further wing pair `{name}` \
                     (its pairs: {})",
                    pairs
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
        let mut out = vec![self.kinematics.clone()];
        for p in pairs.iter().skip(1) {
            out.push(match self.scenario.pair_kinematics.get(&p.name) {
                Some(source) => self.scenario.load_kinematics(source, &self.insect)?.0,
                None => self.kinematics.clone(),
            });
        }
        Ok(out)
    }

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

    /// The insect held at its scenario's start: the `[initial]` velocity, the thorax
    /// attitude at `t0` (`thorax_pitch_deg`, else the thorax law), the `[dynamics]` wind
    /// and aerodynamic options, each pair on `pair_kinematics` ([`Self::pair_kinematics`]).
    /// The one construction of the tethered loads ([`crate::loads::tethered_loads`]) and
    /// of the start of a free flight's wake ([`Self::start_wake`]).
    ///
    /// # Errors
    /// The thorax kinematics' errors at `t0`.
    pub(crate) fn held_insect<'a>(
        &'a self,
        pair_kinematics: &'a [FlightKinematics],
    ) -> Result<HeldInsect<'a>> {
        let scenario = &self.scenario;
        let (attitude, _) = scenario.initial.thorax_start(&self.kinematics)?;
        Ok(HeldInsect {
            name: scenario.display_name(),
            insect: &self.insect,
            pair_kinematics,
            aero: &scenario.dynamics.aero,
            attitude,
            velocity: Vec3::from(scenario.initial.velocity),
            wind: Vec3::from(scenario.dynamics.wind),
            t0: scenario.initial.time,
        })
    }

    /// The wake a free flight starts in when the scenario's aerodynamics have the induced
    /// flow on, `None` otherwise: [`Self::tethered_wake`], each pair's own velocity replaced
    /// by `[initial] induced_velocity` when the scenario gives it.
    ///
    /// # Errors
    /// As [`Self::tethered_wake`].
    pub fn start_wake(&self) -> Result<Option<Wake>> {
        let d = &self.scenario.dynamics;
        if !(d.aerodynamics && d.aero.induced.enabled) {
            return Ok(None);
        }
        let wake = self.tethered_wake()?;
        Ok(Some(match &self.scenario.initial.induced_velocity {
            Some(own) => {
                let own: Vec<Vec3> = own.iter().copied().map(Vec3::from).collect();
                wake.with_own(&own).map_err(|e| Error::Scenario {
                    origin: self.scenario.display_name().to_string(),
                    message: e.to_string(),
                })?
            }
            None => wake,
        }))
    }

    /// The wake of the insect held at the scenario's start, whatever its induced-flow key:
    /// [`Wake::start`] of the insect held at the start in its wind, one tethered wingbeat at
    /// `[output] samples_per_wingbeat` instants (as [`crate::loads::tethered_loads`]
    /// samples it).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming `[output] samples_per_wingbeat` below 2 or
    /// `[dynamics.aero.induced]` for a fixed point that does not converge; the errors of
    /// the aerodynamics and of the thorax kinematics at `t0`.
    pub fn tethered_wake(&self) -> Result<Wake> {
        let samples = tethered_samples(&self.scenario)?;
        let pair_kinematics = self.pair_kinematics()?;
        let held = self.held_insect(&pair_kinematics)?;
        Wake::start(&held, samples).map_err(|e| Error::tethered(self.scenario.display_name(), e))
    }

    /// The multibody model of the insect with the scenario's dynamics options.
    ///
    /// [`Multibody::for_flight`]: the wing model's options are resolved against the wing
    /// ([`danaus_dynamics::pair_models`]), and with `[dynamics.aero.body] enabled` the
    /// thorax and abdomen carry their own loads ([`Multibody::with_body_aerodynamics`]), in
    /// (57) and in every analysis built on this model.
    ///
    /// With `[dynamics.aero.induced] enabled` (the `extended` profile) this is an error
    /// naming the key: the analyses built on this model (the closed loop, the command
    /// profiles, identify, the learning environment) do not fly the wake, and a wake held
    /// at its start would calibrate, trim or control another model than the one `simulate`
    /// and `trim` fly. Those two carry it ([`Self::multibody_in_start_wake`],
    /// [`Self::multibody_in_wake`]).
    ///
    /// # Errors
    /// Options or a morphology the dynamics reject; an insect with several wing pairs
    /// ([`crate::resolve::require_one_pair`]: [`crate::pairs`] runs those);
    /// [`Error::Scenario`] naming `[dynamics.aero.induced] enabled`.
    pub fn multibody(&self) -> Result<Multibody> {
        require_one_pair(self, "the multibody model (57)/(62)/(63)")?;
        let d = &self.scenario.dynamics;
        if d.aerodynamics && d.aero.induced.enabled {
            return Err(Error::Scenario {
                origin: self.scenario.display_name().to_string(),
                message: "[dynamics.aero.induced] enabled (the `extended` profile's wake): \
                          `simulate` and `trim` fly the wake, this analysis does not yet; set \
                          it to false to run it with the rest of the profile"
                    .into(),
            });
        }
        self.build_multibody(None)
    }

    /// The multibody model with the wing pair's induced velocity **held** at the start of
    /// the free flight's wake ([`Self::start_wake`], [`danaus_dynamics::wake::Wake::start`]:
    /// the momentum fixed point of the tethered wingbeat at the `[initial]` velocity and
    /// attitude, fixed in `F_B`); [`Self::multibody`] without the induced flow. What
    /// starts from it: `simulate` of (57), which advances the wake at every wingbeat end as
    /// the linked runner does ([`danaus_dynamics::run::run_in_wake`]), and the trim, which
    /// replaces it by its own fixed point ([`crate::control::trim_scenario`]).
    ///
    /// # Errors
    /// As [`Self::multibody`] but the induced flow; the start wake's errors
    /// ([`Self::start_wake`]: a fixed point that does not converge names
    /// `[dynamics.aero.induced]`).
    pub fn multibody_in_start_wake(&self) -> Result<Multibody> {
        require_one_pair(self, "the multibody model (57)/(62)/(63)")?;
        let induced = match self.start_wake()? {
            Some(wake) => wake.induced().first().copied(),
            None => None,
        };
        self.build_multibody(induced)
    }

    /// [`Self::multibody`] with the wing pair's induced velocity held at `induced` (`F_B`,
    /// m/s) instead of the start wake's ([`Multibody::for_flight_in_wake`]): what the trim
    /// with the wake flies at each of its outer iterations. With the induced flow off the
    /// velocity is still held as given (zero is [`Self::multibody`] bit for bit).
    ///
    /// # Errors
    /// As [`Self::multibody`] but the induced flow.
    pub fn multibody_in_wake(&self, induced: danaus_lie::Vec3) -> Result<Multibody> {
        require_one_pair(self, "the multibody model (57)/(62)/(63)")?;
        self.build_multibody(Some(induced))
    }

    /// The multibody model, its induced velocity held at `induced` when given.
    fn build_multibody(&self, induced: Option<danaus_lie::Vec3>) -> Result<Multibody> {
        let dynamics = &self.scenario.dynamics;
        let body = match induced {
            Some(v) => {
                Multibody::for_flight_in_wake(&self.insect, &self.kinematics, dynamics.clone(), v)?
            }
            None => Multibody::for_flight(&self.insect, &self.kinematics, dynamics.clone())?,
        };
        Ok(match self.scenario.wing_mass_centre_offset_m {
            Some(delta) if delta != 0.0 => {
                let moved =
                    danaus_analysis::identify::moved_wing_mass_centres(body.mass_model(), delta);
                body.with_mass_model(moved)
            }
            _ => body,
        })
    }

    /// Checks `wing_mass_centre_offset_m`: the moved mass centre stays on the wing
    /// (`0 < nu_Ry + delta < l`, `l` the wing length), and the scenario flies the multibody
    /// model that carries it (one wing pair; neither the bodies' loads nor the induced flow,
    /// which `simulate` flies on the linked body of [`crate::pairs`]).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming `wing_mass_centre_offset_m` and the cause.
    fn check_wing_mass_centre_offset(&self) -> Result<()> {
        let Some(delta) = self
            .scenario
            .wing_mass_centre_offset_m
            .filter(|d| *d != 0.0)
        else {
            return Ok(());
        };
        let bad = |message: String| Error::Scenario {
            origin: self.scenario.display_name().to_string(),
            message: format!("wing_mass_centre_offset_m = {delta}: {message}"),
        };
        let pairs = self.insect.wing_pairs().len();
        if pairs > 1 {
            return Err(bad(format!(
                "the offset is flown by the one-pair multibody model, but the insect has \
                 {pairs} wing pairs"
            )));
        }
        if let Some(keys) = self.linked_only_terms() {
            return Err(bad(format!(
                "with {keys} `simulate` flies the linked body, which does not carry the \
                 offset; remove the key or turn those terms off"
            )));
        }
        let centre = self.insect.right_wing().centre_of_mass.y + delta;
        let length = self.insect.wing().span();
        if !(centre > 0.0 && centre < length) {
            return Err(bad(format!(
                "the wing mass centre would lie at {centre:.6} m along the span, off the wing \
                 (0, {length:.6}) m"
            )));
        }
        Ok(())
    }

    /// The keys of the aerodynamic terms beyond the paper's that `simulate` flies on the
    /// linked (62)/(63) of [`crate::pairs`] (which reports each body's load), when any is
    /// on: `[dynamics.aero.body] enabled`, `[dynamics.aero.induced] enabled`.
    pub fn linked_only_terms(&self) -> Option<String> {
        let d = &self.scenario.dynamics;
        let keys: Vec<&str> = [
            (d.aero.body.enabled, "[dynamics.aero.body] enabled"),
            (d.aero.induced.enabled, "[dynamics.aero.induced] enabled"),
        ]
        .into_iter()
        .filter(|(on, _)| d.aerodynamics && *on)
        .map(|(_, k)| k)
        .collect();
        (!keys.is_empty()).then(|| keys.join(" and "))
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

/// The names of the insect's wing pairs, `fore, hind`.
fn pair_names(resolved: &Resolved) -> String {
    let pairs = resolved.insect.wing_pairs();
    let names: Vec<&str> = pairs.iter().map(|p| p.name.as_str()).collect();
    names.join(", ")
}

/// The typed error of model (57) on an insect with `pairs` wing pairs, naming why.
pub fn full_model_error(resolved: &Resolved) -> Error {
    let pairs = resolved.insect.wing_pairs();
    Error::Scenario {
        origin: resolved.scenario.display_name().to_string(),
        message: format!(
            "model full (57) carries one wing pair, but the insect has {} ({}): the state of \
             (57) is R^3 x SO(3)^4 (thorax, two wings, abdomen) with a fixed 15x15 mass \
             matrix; run model prescribed-wings (62) or prescribed-thorax (63), which carry \
             every pair",
            pairs.len(),
            pair_names(resolved)
        ),
    }
}

/// Checks that the insect of `resolved` has one wing pair, for `what`: the analyses built
/// on the one-pair [`danaus_dynamics::Multibody`] (Floquet, the abdomen study, sweeps, trim
/// and free flight) would otherwise carry the first pair only, silently.
///
/// # Errors
/// [`Error::Scenario`] naming the pairs and what carries them all (`simulate` and `loads`
/// with the models (62) and (63)).
pub fn require_one_pair(resolved: &Resolved, what: &str) -> Result<()> {
    let pairs = resolved.insect.wing_pairs();
    if pairs.len() <= 1 {
        return Ok(());
    }
    Err(Error::Scenario {
        origin: resolved.scenario.display_name().to_string(),
        message: format!(
            "{what} carries one wing pair, but the insect has {} ({}); `simulate` (models \
             prescribed-wings (62) and prescribed-thorax (63)) and `loads` carry every pair",
            pairs.len(),
            pair_names(resolved)
        ),
    })
}

/// The instants per wingbeat of a scenario's tethered runs (its loads, the start of its
/// wake): `[output] samples_per_wingbeat`.
///
/// # Errors
/// [`Error::Scenario`] naming the key when it is below 2.
pub(crate) fn tethered_samples(scenario: &Scenario) -> Result<usize> {
    let n = scenario.output.samples_per_wingbeat;
    if n < 2 {
        return Err(Error::Scenario {
            origin: scenario.display_name().to_string(),
            message: format!(
                "[output] samples_per_wingbeat = {n}: tethered loads need at least 2 \
                 instants per wingbeat"
            ),
        });
    }
    Ok(n as usize)
}
