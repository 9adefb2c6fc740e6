//! [`Scenario`]: everything one simulation run needs, as a TOML file (unknown keys are
//! rejected so that a misspelt option is an error, not a silent default).
//!
//! ```toml
//! name = "monarch_paper_x"
//! morphology = "monarch"                 # or { file = "my_insect.toml" }
//! # wing_mass_centre = "table1"          # the Monarch's nu_Ry as Table 1 prints it (as run);
//! #                                      # default "thin-plate" (erratum 7)
//! # wing_mass_centre_offset_m = 0.002    # the wings' mass centre moved along the span (m)
//! kinematics = "monarch-paper"           # or { file = ".." } / { trial = "..csv" } / [kinematics.inline]
//! abdomen = "measured"                   # or "fixed" / "opposite" (paper Fig. 13)
//! model = "prescribed-thorax"            # eq. (63); "prescribed-wings" (62); "full" (57)
//!
//! [initial]                              # danaus-dynamics' InitialCondition; each key optional
//! position = [0.0, 0.0, 0.0]             # m, NED
//! velocity = [1.0, 0.0, -0.3]            # m/s, NED
//! # thorax_pitch_deg = 30.0              # models (62), (57); default: the thorax law at t0
//! # induced_velocity = [[-0.02, 0.0, 0.13]]  # the wake's start per pair (F_B), induced flow on
//!
//! [dynamics]                             # danaus-dynamics' DynamicsOptions; each key optional
//! gravity = true
//! aerodynamics = true
//! wind = [0.0, 0.0, 0.0]                 # m/s, NED
//! # [dynamics.aero]                      # danaus-aero's AeroOptions; over a species
//! #                                      # file's [aero] table key by key
//!
//! [duration]
//! wingbeats = 5                          # or seconds = 0.5
//!
//! [integrator]                           # danaus-dynamics' IntegratorOptions (these are the defaults)
//! method = "dopri5"                      # or "rkmk4" with a fixed step h = 2.5e-4 (s)
//! rtol = 1e-8
//! atol = 1e-10
//!
//! [output]
//! samples_per_wingbeat = 100
//!
//! # [control.update]                   # danaus fly: mode = "jump" (default) or "blend"
//! # [control.estimation]               # danaus fly on a Kalman estimate ([`control`])
//! ```
//!
//! Relative paths inside a scenario file are relative to the directory of that file.
//!
//! A morphology file with an `[aero]` table (the species files) sets the aerodynamic
//! options of every scenario that uses it; the scenario's `[dynamics.aero]` keys override
//! it key by key (`[dynamics.aero.coefficients]` as a whole, since its keys belong to its
//! `model`), see [`Scenario::resolve`].

use std::path::{Path, PathBuf};

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, InitialCondition, ModelKind};
use danaus_kinematics::{AbdomenMode, KinematicsSpec};
use danaus_morphology::WingMassCentre;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

pub mod control;
pub mod overrides;

pub use control::ControlOptions;

/// The embedded default scenario: the paper's Fig. 12 run (`monarch_paper_x.toml` of this crate,
/// byte-identical to the workspace's `data/scenarios/monarch_paper_x.toml`).
pub const MONARCH_PAPER_X_TOML: &str = include_str!("../monarch_paper_x.toml");

/// The largest `[duration] wingbeats`: 1e5 wingbeats are 2.8 hours of flight at 10 Hz and
/// minutes of computation (about 2 ms per wingbeat of (63)); beyond that a typo, not a run.
pub const MAX_WINGBEATS: f64 = 1e5;
/// The largest `[duration] seconds` (1e5 wingbeats at 10 Hz).
pub const MAX_SECONDS: f64 = 1e4;
/// The largest `[output] samples_per_wingbeat` (a wingbeat takes some 200 adaptive steps,
/// so more samples than this only interpolate).
pub const MAX_SAMPLES_PER_WINGBEAT: u32 = 10_000;
/// The largest number of output samples of one run (about 0.5 GB as a whole trajectory in
/// memory).
pub const MAX_OUTPUT_SAMPLES: usize = 1_000_000;

/// The largest `|[initial] position|` component (m): 1e6 (1000 km, beyond any flight a
/// scenario models). The mean forward speed and climb rate are differences of positions
/// over a wingbeat (about 0.1 m for the Monarch); the spacing of `f64` at 1e6 is 1.2e-10
/// m, nine orders below it, while at 1e20 it is 1.6e4 m and the speed rounds to 0.
pub const MAX_POSITION: f64 = 1e6;

/// Where the insect's morphology (Table 1, planform, masses) comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum MorphologySource {
    /// The embedded Monarch of the paper's Table 1 (`Insect::monarch`).
    #[default]
    Monarch,
    /// A morphology TOML file in danaus-morphology's format.
    File(PathBuf),
}

/// Where the prescribed kinematics (wing angles, thorax and abdomen pitch) come from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum KinematicsSource {
    /// The authors' Fourier fits to trial 196 (`FlightKinematics::monarch_paper`).
    #[default]
    MonarchPaper,
    /// A kinematics TOML file in danaus-kinematics' format.
    File(PathBuf),
    /// Kinematics written into the scenario itself.
    Inline(Box<KinematicsSpec>),
    /// Fitted from a motion-capture trial (VICON CSV) with danaus-mocap's pipeline.
    Trial(PathBuf),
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
    /// The embedded Monarch's spanwise wing mass centre `nu_Ry` (TOML key
    /// `wing_mass_centre`, `"thin-plate"` or `"table1"`; omitted, the thin plate of section
    /// V.A, erratum 7): `"table1"` is Table 1's printed value, half the plate's, as the
    /// authors ran it (danaus-morphology's `WingMassCentre`). Only with `morphology =
    /// "monarch"`: a morphology file chooses with its own `[wing] mass_centre` key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wing_mass_centre: Option<WingMassCentre>,
    /// The wings' mass centre moved along their span (m, TOML key
    /// `wing_mass_centre_offset_m`; omitted, 0): the right wing's `nu_R` (eq. 43) by this
    /// much along `e2` of `F_R`, the left wing's by its mirror, each wing's inertia about
    /// its own mass centre kept (eq. 44 by the parallel-axis theorem), over the morphology's
    /// mass centre. What `danaus identify`'s `wing_mass_centre` estimates and its
    /// `identified.toml` writes. Flown by the multibody models (57), (62), (63) of one wing
    /// pair ([`crate::resolve::Resolved::multibody`]); the centre must stay on the wing
    /// ([`Scenario::resolve`] checks it against the wing length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wing_mass_centre_offset_m: Option<f64>,
    /// The prescribed kinematics.
    #[serde(default)]
    pub kinematics: KinematicsSource,
    /// The kinematics of the insect's further wing pairs (`[[wing_pairs]]` of its
    /// morphology file), by pair name (`[pair_kinematics] hind = { file = ".." }`); a pair
    /// not named here flaps with `kinematics`. Used by the tethered loads (the models (57),
    /// (62), (63) carry the first pair only).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub pair_kinematics: std::collections::BTreeMap<String, KinematicsSource>,
    /// Override of the kinematics' abdomen mode (the abdomen study of Fig. 13).
    #[serde(default)]
    pub abdomen: Option<AbdomenMode>,
    /// The equations of motion.
    #[serde(default)]
    pub model: ModelKind,
    /// The initial condition (every key optional, each with its own default).
    #[serde(default)]
    pub initial: InitialCondition,
    /// The equations of motion's options: gravity, aerodynamics, wind, acceleration
    /// coupling, and the aerodynamic model's options as `[dynamics.aero]`.
    #[serde(default)]
    pub dynamics: DynamicsOptions,
    /// How long to simulate.
    #[serde(default)]
    pub duration: Duration,
    /// The integrator: danaus-dynamics' options (`method = "dopri5"` with `rtol`/`atol`,
    /// or a fixed-step `"rkmk4"` with step `h` in seconds); omitted, the documented
    /// default `IntegratorOptions::default()` (Dormand-Prince, 1e-8 / 1e-10).
    #[serde(default)]
    pub integrator: IntegratorOptions,
    /// The output sampling.
    #[serde(default)]
    pub output: OutputOptions,
    /// `[control]`: how `danaus fly` updates the parameters (`[control.update]`) and
    /// whether it flies on a filter's estimates (`[control.estimation]`); omitted, the
    /// jump on the true state ([`control`]).
    #[serde(default, skip_serializing_if = "ControlOptions::is_default")]
    pub control: ControlOptions,
    /// Directory that relative paths are resolved against (the scenario file's directory);
    /// not part of the file.
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// The `[dynamics.aero]` table exactly as the file writes it (set by
    /// [`Scenario::from_toml_str`]): with the keys of `dynamics.aero` that differ from
    /// danaus-aero's defaults, the keys that override a species file's `[aero]` table when
    /// the scenario is resolved ([`overrides::aero_overrides`]). `None` for a scenario
    /// built in code. Not part of the file: [`Scenario::to_toml_string`] writes those
    /// overrides as the file's `[dynamics.aero]`.
    #[serde(skip)]
    pub aero_keys: Option<toml::Table>,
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

/// The `[dynamics.aero]` table of a scenario text that parsed (`None` without one).
fn written_aero_table(text: &str) -> Option<toml::Table> {
    let table: toml::Table = toml::from_str(text).ok()?;
    match table.get("dynamics")?.get("aero")? {
        toml::Value::Table(t) => Some(t.clone()),
        _ => None,
    }
}

/// `text` (a pretty-printed TOML document) with its `[dynamics.aero]` and
/// `[dynamics.aero.*]` sections replaced by `aero` at the place of the first.
fn splice_aero_sections(text: &str, aero: &str) -> String {
    let header = |line: &str| line.starts_with('[');
    let is_aero = |line: &str| {
        let name = line.trim_start_matches('[');
        name.starts_with("dynamics.aero]") || name.starts_with("dynamics.aero.")
    };
    let (mut out, mut in_aero, mut inserted) = (String::new(), false, false);
    for line in text.lines() {
        if header(line) {
            in_aero = is_aero(line);
            if in_aero && !inserted {
                out.push_str(aero);
                if !aero.is_empty() && !aero.ends_with("\n\n") {
                    out.push('\n');
                }
                inserted = true;
            }
        }
        if !in_aero {
            out.push_str(line);
            out.push('\n');
        }
    }
    if !inserted {
        out.push_str(aero);
    }
    out
}

impl Scenario {
    /// Parses a scenario from TOML text; `origin` names it in errors. Omitted tables take
    /// their defaults (the embedded Monarch, the paper's model (63) and fits).
    ///
    /// ```
    /// use danaus::Scenario;
    /// let s = Scenario::from_toml_str("[initial]\nvelocity = [1.2, 0.0, -0.3]\n", "inline")?;
    /// assert_eq!(s.initial.velocity, [1.2, 0.0, -0.3]);
    /// // A misspelt key is refused, naming the origin and the line.
    /// let e = Scenario::from_toml_str("[initial]\nvelocty = [1.2, 0.0, -0.3]\n", "inline");
    /// assert!(e.unwrap_err().to_string().contains("inline"));
    /// # Ok::<(), danaus::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Scenario`] naming `origin`: TOML that does not parse or names an unknown
    /// key (with its line), parallel arrays of different lengths, and the errors of
    /// [`Self::validate`].
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| Error::Scenario {
            origin: origin.to_string(),
            message: toml_error_line(text, &e),
        })?;
        if let (Ok(raw), Ok(read)) = (
            toml::from_str::<toml::Table>(text),
            toml::Table::try_from(&scenario),
        ) && let Some(message) = danaus_analysis::sweep::array_length_mismatch(&raw, &read, "")
        {
            return Err(Error::Scenario {
                origin: origin.to_string(),
                message,
            });
        }
        scenario.validate(origin)?;
        let mut scenario = scenario;
        scenario.aero_keys = written_aero_table(text);
        Ok(scenario)
    }

    /// Reads a scenario file (a regular file of at most [`crate::files::MAX_TOML_BYTES`]);
    /// relative paths in it resolve against its directory.
    ///
    /// ```
    /// use danaus::Scenario;
    /// let s = Scenario::load("../../data/scenarios/monarch_paper_x.toml".as_ref())?;
    /// assert_eq!(s.duration, danaus::Duration::Wingbeats(5.0));
    /// # Ok::<(), danaus::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Read`] naming the file (missing, not a regular file, too large, not
    /// UTF-8); the errors of [`Self::from_toml_str`].
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::files::read_text(path, crate::files::MAX_TOML_BYTES)?;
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

    /// The scenario as TOML text. Its `[dynamics.aero]` holds only the keys that override
    /// a species file's `[aero]` ([`overrides::aero_overrides`]: the keys the scenario's
    /// own file wrote and those that differ from danaus-aero's defaults), so that reading
    /// the text back resolves to the same aerodynamic options; the other keys are the
    /// defaults a reader fills in.
    ///
    /// # Errors
    /// [`Error::Scenario`] when a value has no TOML form (a non-finite number cannot be in a
    /// validated scenario, so this names a programming error rather than bad input).
    pub fn to_toml_string(&self) -> Result<String> {
        let bad = |e: &dyn std::fmt::Display| Error::Scenario {
            origin: self.display_name().to_string(),
            message: format!("cannot be written as TOML: {e}"),
        };
        let overrides = overrides::aero_overrides(&self.dynamics.aero, self.aero_keys.as_ref())?;
        // The expected document: the scenario with [dynamics.aero] cut to the overrides.
        let mut expected = toml::Table::try_from(self).map_err(|e| bad(&e))?;
        if let Some(toml::Value::Table(dynamics)) = expected.get_mut("dynamics") {
            if overrides.is_empty() {
                dynamics.remove("aero");
            } else {
                dynamics.insert("aero".into(), toml::Value::Table(overrides.clone()));
            }
        }
        // Written in the struct's field order: the full text with its [dynamics.aero]
        // sections replaced; checked against the expected document (a table written in
        // key order if the splice did not reproduce it).
        let full = toml::to_string_pretty(self).map_err(|e| bad(&e))?;
        let aero = if overrides.is_empty() {
            String::new()
        } else {
            let wrap = |key: &str, t: toml::Table| {
                toml::Table::from_iter([(key.to_string(), toml::Value::Table(t))])
            };
            toml::to_string_pretty(&wrap("dynamics", wrap("aero", overrides)))
                .map_err(|e| bad(&e))?
        };
        let text = splice_aero_sections(&full, aero.trim_start_matches("[dynamics]\n"));
        match toml::from_str::<toml::Table>(&text) {
            Ok(parsed) if parsed == expected => Ok(text),
            _ => toml::to_string_pretty(&expected).map_err(|e| bad(&e)),
        }
    }

    /// Checks the values serde cannot: positive duration and sampling, finite numbers.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming `origin` and the key whose value is out of range.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let bad = |message: String| Error::Scenario {
            origin: origin.to_string(),
            message,
        };
        if let (Some(_), MorphologySource::File(p)) = (self.wing_mass_centre, &self.morphology) {
            return Err(bad(format!(
                "wing_mass_centre applies to the embedded Monarch only; the morphology file \
                 {} chooses with its own `[wing] mass_centre` key",
                p.display()
            )));
        }
        if let Some(d) = self.wing_mass_centre_offset_m
            && !d.is_finite()
        {
            return Err(bad(format!(
                "wing_mass_centre_offset_m must be a finite number of metres, got {d}"
            )));
        }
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
        let limit = match self.duration {
            Duration::Wingbeats(_) => MAX_WINGBEATS,
            Duration::Seconds(_) => MAX_SECONDS,
        };
        if span.1 > limit {
            return Err(bad(format!(
                "{} = {} is above the limit {limit:e}",
                span.0, span.1
            )));
        }
        self.integrator
            .validate()
            .map_err(|e| bad(format!("integrator: {e}")))?;
        let spw = self.output.samples_per_wingbeat;
        if !(1..=MAX_SAMPLES_PER_WINGBEAT).contains(&spw) {
            return Err(bad(format!(
                "output.samples_per_wingbeat = {spw} is outside [1, {MAX_SAMPLES_PER_WINGBEAT}]"
            )));
        }
        if let Duration::Wingbeats(n) = self.duration
            && n * f64::from(spw) > MAX_OUTPUT_SAMPLES as f64
        {
            return Err(bad(format!(
                "duration.wingbeats x output.samples_per_wingbeat = {} samples is above the \
                 limit {MAX_OUTPUT_SAMPLES}",
                n * f64::from(spw)
            )));
        }
        if self.integrator.method == danaus_dynamics::integrate::Method::Dopri5
            && self.integrator.atol == 0.0
        {
            return Err(bad(
                "integrator.atol = 0 leaves only the relative tolerance, which vanishes where \
                 a state component is zero (the lateral velocity of a symmetric flight is \
                 exactly 0, the vertical velocity changes sign every half-stroke), so the \
                 step size underflows; give atol > 0 (default 1e-10)"
                    .to_string(),
            ));
        }
        self.initial.validate().map_err(|e| bad(e.to_string()))?;
        if self.initial.induced_velocity.is_some()
            && !(self.dynamics.aerodynamics && self.dynamics.aero.induced.enabled)
        {
            return Err(bad(
                "initial.induced_velocity is the start of the wake: it needs the induced flow \
                 on ([dynamics.aero.induced] enabled = true, or profile = \"extended\")"
                    .to_string(),
            ));
        }
        if let Some(x) = self
            .initial
            .position
            .iter()
            .find(|x| x.abs() > MAX_POSITION)
        {
            return Err(bad(format!(
                "initial.position component {x} m is outside [-{MAX_POSITION:e}, \
                 {MAX_POSITION:e}] m (beyond it round-off swamps a wingbeat's displacement)"
            )));
        }
        self.dynamics
            .validate()
            .map_err(|e| bad(format!("dynamics: {e}")))?;
        self.control.validate().map_err(bad)?;
        Ok(())
    }

    /// Resolves a path from the scenario against its directory.
    pub fn resolve_path(&self, path: &Path) -> PathBuf {
        match &self.base_dir {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        }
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
        assert_eq!(s.model, ModelKind::PrescribedThorax);
        assert_eq!(s.integrator, IntegratorOptions::default());
        assert_eq!(s.dynamics, DynamicsOptions::default());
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
        s.initial.thorax_pitch = Some(0.5);
        s.dynamics.gravity = false;
        let back = Scenario::from_toml_str(&s.to_toml_string().unwrap(), "rt").unwrap();
        assert!((back.initial.thorax_pitch.unwrap() - 0.5).abs() < 1e-15);
        s.initial.thorax_pitch = back.initial.thorax_pitch;
        // Default aerodynamics: the embedded scenario names only its profile in
        // [dynamics.aero], and so does the written file.
        let keys = |t: &Option<toml::Table>| {
            let mut k: Vec<String> = t.iter().flat_map(|t| t.keys().cloned()).collect();
            k.sort();
            k
        };
        assert_eq!(keys(&s.aero_keys), ["profile"]);
        assert_eq!(keys(&back.aero_keys), ["profile"]);
        assert_eq!(back, s);
        // A changed key is written, and only it.
        s.dynamics.aero.nodes = 17;
        let text = s.to_toml_string().unwrap();
        let back = Scenario::from_toml_str(&text, "rt").unwrap();
        assert_eq!(keys(&back.aero_keys), ["nodes", "profile"], "{text}");
        assert_eq!(back.dynamics, s.dynamics);
        // The file keeps the struct's order: the name first, as written.
        assert!(text.starts_with("name = "), "{text}");
        // And a second round trip writes the same text.
        assert_eq!(back.to_toml_string().unwrap(), text);
    }

    #[test]
    fn relative_paths_resolve_against_the_file() {
        let mut s = Scenario::monarch_default();
        s.base_dir = Some(PathBuf::from("/a/b"));
        assert_eq!(
            s.resolve_path(Path::new("k.toml")),
            PathBuf::from("/a/b/k.toml")
        );
        assert_eq!(
            s.resolve_path(Path::new("/k.toml")),
            PathBuf::from("/k.toml")
        );
    }
}
