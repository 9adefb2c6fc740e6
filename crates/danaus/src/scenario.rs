//! [`Scenario`]: everything one simulation run needs, as a TOML file (unknown keys are
//! rejected so that a misspelt option is an error, not a silent default).
//!
//! ```toml
//! name = "monarch_paper_x"
//! morphology = "monarch"                 # or { file = "my_insect.toml" }
//! kinematics = "monarch-paper"           # or { file = ".." } / { trial = "..csv" } / [kinematics.inline]
//! abdomen = "measured"                   # or "fixed" / "opposite" (paper Fig. 13)
//! model = "prescribed-thorax"            # eq. (63); "prescribed-wings" (62); "full" (57)
//! wind = [0.0, 0.0, 0.0]                 # m/s, NED
//!
//! [initial]
//! position = [0.0, 0.0, 0.0]             # m, NED
//! velocity = [1.0, 0.0, -0.3]            # m/s, NED
//!
//! [duration]
//! wingbeats = 5                          # or seconds = 0.5
//!
//! [integrator]                         # danaus-dynamics' IntegratorOptions
//! method = "dopri5"                      # or "rkmk4" with a fixed step h = 2.5e-4 (s)
//! rtol = 1e-8
//! atol = 1e-10
//!
//! [output]
//! samples_per_wingbeat = 100
//! ```
//!
//! Relative paths inside a scenario file are relative to the directory of that file.

use std::path::{Path, PathBuf};

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_kinematics::{AbdomenMode, FlightKinematics, KinematicsSpec};
use danaus_morphology::Insect;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The embedded default scenario: the paper's Fig. 12 run (`data/scenarios/monarch_paper_x.toml`).
pub const MONARCH_PAPER_X_TOML: &str = include_str!("../../../data/scenarios/monarch_paper_x.toml");

/// Where the insect's morphology (Table 1, planform, masses) comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum MorphologySource {
    /// The embedded Monarch of the paper's Table 1 ([`Insect::monarch`]).
    #[default]
    Monarch,
    /// A morphology TOML file in danaus-morphology's format.
    File(PathBuf),
}

/// Where the prescribed kinematics (wing angles, thorax and abdomen pitch) come from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum KinematicsSource {
    /// The authors' Fourier fits to trial 196 ([`FlightKinematics::monarch_paper`]).
    #[default]
    MonarchPaper,
    /// A kinematics TOML file in danaus-kinematics' format.
    File(PathBuf),
    /// Kinematics written into the scenario itself.
    Inline(Box<KinematicsSpec>),
    /// Fitted from a motion-capture trial (VICON CSV) with danaus-mocap's pipeline.
    Trial(PathBuf),
}

/// Which equations of motion are integrated (paper section IV).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// The full multibody model, eq. (57): thorax, both wings and abdomen are free.
    Full,
    /// Prescribed wing and abdomen kinematics, free thorax position and attitude, eq. (62).
    PrescribedWings,
    /// Prescribed wings, abdomen and thorax attitude; free thorax position, eq. (63).
    #[default]
    PrescribedThorax,
}

impl Model {
    /// The paper's equation number of the model.
    pub fn equation(self) -> &'static str {
        match self {
            Model::Full => "(57)",
            Model::PrescribedWings => "(62)",
            Model::PrescribedThorax => "(63)",
        }
    }
}

/// The initial state of the thorax. Attitude and angular velocity matter only for the
/// models (62) and (57); by default they are taken from the prescribed thorax pitch law at
/// t = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// Initial time `t0` (s); the kinematics laws are evaluated from there.
    #[serde(default)]
    pub time: f64,
    /// Thorax mass-centre position `x(t0)` in F_I (m, NED).
    #[serde(default)]
    pub position: [f64; 3],
    /// Thorax velocity `x_dot(t0)` in F_I (m/s, NED).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial thorax pitch (deg), overriding the kinematics' `theta_B(t0)` (models 62, 57).
    #[serde(default)]
    pub thorax_pitch_deg: Option<f64>,
    /// Initial thorax angular velocity `Omega(t0)` in F_B (rad/s), overriding the
    /// kinematics' `theta_B_dot(t0) e2` (models 62, 57).
    #[serde(default)]
    pub angular_velocity: Option<[f64; 3]>,
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            time: 0.0,
            position: [0.0; 3],
            velocity: [1.0, 0.0, -0.3],
            thorax_pitch_deg: None,
            angular_velocity: None,
        }
    }
}

/// How long to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Duration {
    /// A number of wingbeats of the kinematics' frequency `f`.
    Wingbeats(f64),
    /// A time span (s).
    Seconds(f64),
}

impl Default for Duration {
    fn default() -> Self {
        Duration::Wingbeats(5.0)
    }
}

impl Duration {
    /// The span in seconds for wingbeat frequency `frequency` (Hz).
    pub fn seconds(self, frequency: f64) -> f64 {
        match self {
            Duration::Wingbeats(n) => n / frequency,
            Duration::Seconds(s) => s,
        }
    }
}

fn default_samples_per_wingbeat() -> u32 {
    100
}

/// Output sampling of the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputOptions {
    /// Trajectory samples per wingbeat (the first at `t0`, the last at the end).
    #[serde(default = "default_samples_per_wingbeat")]
    pub samples_per_wingbeat: u32,
}

impl Default for OutputOptions {
    fn default() -> Self {
        Self {
            samples_per_wingbeat: default_samples_per_wingbeat(),
        }
    }
}

/// One simulation run, as read from a scenario TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name (used in figure titles and file names).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// The morphology.
    #[serde(default)]
    pub morphology: MorphologySource,
    /// The prescribed kinematics.
    #[serde(default)]
    pub kinematics: KinematicsSource,
    /// Override of the kinematics' abdomen mode (the abdomen study of Fig. 13).
    #[serde(default)]
    pub abdomen: Option<AbdomenMode>,
    /// The equations of motion.
    #[serde(default)]
    pub model: Model,
    /// The aerodynamic model's options (danaus-aero's `AeroOptions`).
    #[serde(default)]
    pub aero: danaus_aero::AeroOptions,
    /// A uniform wind velocity in F_I (m/s, NED).
    #[serde(default)]
    pub wind: [f64; 3],
    /// The initial state.
    #[serde(default)]
    pub initial: InitialState,
    /// How long to simulate.
    #[serde(default)]
    pub duration: Duration,
    /// The integrator: danaus-dynamics' options (`method = "dopri5"` with `rtol`/`atol`,
    /// or a fixed-step `"rkmk4"` with step `h` in seconds).
    #[serde(default)]
    pub integrator: IntegratorOptions,
    /// The output sampling.
    #[serde(default)]
    pub output: OutputOptions,
    /// Directory that relative paths are resolved against (the scenario file's directory);
    /// not part of the file.
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
}

/// Turns a TOML parse error into one line naming the line and column.
pub(crate) fn toml_error_line(text: &str, err: &toml::de::Error) -> String {
    let msg = err.message().trim().replace('\n', " ");
    match err.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            format!("line {line}, column {col}: {msg}")
        }
        None => msg,
    }
}

impl Scenario {
    /// Parses a scenario from TOML text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| Error::Scenario {
            origin: origin.to_string(),
            message: toml_error_line(text, &e),
        })?;
        scenario.validate(origin)?;
        Ok(scenario)
    }

    /// Reads a scenario file; relative paths in it resolve against its directory.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let mut s = Self::from_toml_str(&text, &path.display().to_string())?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        Ok(s)
    }

    /// The embedded default: the paper's Fig. 12 run (prescribed thorax (63), the authors'
    /// fits, `x(0) = 0`, `x_dot(0) = [1.0, 0, -0.3]` m/s NED, 5 wingbeats).
    pub fn monarch_default() -> Self {
        Self::from_toml_str(MONARCH_PAPER_X_TOML, "<embedded monarch_paper_x.toml>")
            .expect("the embedded scenario is valid")
    }

    /// The scenario as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks the values serde cannot: positive duration and sampling, finite numbers.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let bad = |message: String| Error::Scenario {
            origin: origin.to_string(),
            message,
        };
        let span = match self.duration {
            Duration::Wingbeats(n) => ("duration.wingbeats", n),
            Duration::Seconds(s) => ("duration.seconds", s),
        };
        if !(span.1.is_finite() && span.1 > 0.0) {
            return Err(bad(format!(
                "{} must be a positive number, got {}",
                span.0, span.1
            )));
        }
        self.integrator
            .validate()
            .map_err(|e| bad(format!("integrator: {e}")))?;
        if self.output.samples_per_wingbeat < 1 {
            return Err(bad("output.samples_per_wingbeat must be at least 1".into()));
        }
        let vectors = [
            ("initial.position", self.initial.position),
            ("initial.velocity", self.initial.velocity),
            ("wind", self.wind),
        ];
        for (field, v) in vectors {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(bad(format!("{field} must be finite, got {v:?}")));
            }
        }
        if !self.initial.time.is_finite() {
            return Err(bad("initial.time must be finite".into()));
        }
        Ok(())
    }

    /// Resolves a path from the scenario against its directory.
    pub fn resolve(&self, path: &Path) -> PathBuf {
        match &self.base_dir {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        }
    }

    /// Loads the insect the scenario names.
    pub fn insect(&self) -> Result<Insect> {
        match &self.morphology {
            MorphologySource::Monarch => Ok(Insect::monarch()),
            MorphologySource::File(p) => Ok(Insect::load(&self.resolve(p))?),
        }
    }

    /// Loads the kinematics the scenario names, with the abdomen override applied.
    pub fn flight_kinematics(&self) -> Result<FlightKinematics> {
        let k = match &self.kinematics {
            KinematicsSource::MonarchPaper => FlightKinematics::monarch_paper(),
            KinematicsSource::File(p) => FlightKinematics::load(&self.resolve(p))?,
            KinematicsSource::Inline(spec) => FlightKinematics::new((**spec).clone())?,
            KinematicsSource::Trial(p) => crate::mocap::fit_trial(&self.resolve(p))?.kinematics,
        };
        Ok(match self.abdomen {
            Some(mode) => k.with_abdomen(mode),
            None => k,
        })
    }

    /// A display name: the `name` field or `"scenario"`.
    pub fn display_name(&self) -> &str {
        self.name.as_deref().unwrap_or("scenario")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_default_is_the_fig12_run() {
        let s = Scenario::monarch_default();
        assert_eq!(s.model, Model::PrescribedThorax);
        assert_eq!(s.kinematics, KinematicsSource::MonarchPaper);
        assert_eq!(s.initial.position, [0.0; 3]);
        assert_eq!(s.initial.velocity, [1.0, 0.0, -0.3]);
        assert_eq!(s.duration, Duration::Wingbeats(5.0));
    }

    #[test]
    fn unknown_keys_are_rejected_with_their_line() {
        let text = "model = \"prescribed-thorax\"\n[initial]\nvelocty = [1.0, 0.0, 0.0]\n";
        let err = Scenario::from_toml_str(text, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("velocty"), "{err}");
        assert!(err.contains("line 3"), "{err}");
        assert!(!err.contains('\n'), "{err}");
    }

    #[test]
    fn unknown_model_is_rejected() {
        let err = Scenario::from_toml_str("model = \"rigid\"\n", "t.toml").unwrap_err();
        assert!(err.to_string().contains("rigid"), "{err}");
    }

    #[test]
    fn non_positive_duration_is_rejected() {
        let err = Scenario::from_toml_str("[duration]\nseconds = -1.0\n", "t.toml").unwrap_err();
        assert!(err.to_string().contains("duration.seconds"), "{err}");
    }

    #[test]
    fn round_trip_through_toml() {
        let mut s = Scenario::monarch_default();
        s.abdomen = Some(AbdomenMode::Opposite);
        s.duration = Duration::Seconds(0.25);
        s.kinematics = KinematicsSource::File("k.toml".into());
        let back = Scenario::from_toml_str(&s.to_toml_string(), "rt").unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn relative_paths_resolve_against_the_file() {
        let mut s = Scenario::monarch_default();
        s.base_dir = Some(PathBuf::from("/a/b"));
        assert_eq!(s.resolve(Path::new("k.toml")), PathBuf::from("/a/b/k.toml"));
        assert_eq!(s.resolve(Path::new("/k.toml")), PathBuf::from("/k.toml"));
    }
}
