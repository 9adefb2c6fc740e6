//! Parameter sweeps (issue 7): a grid or a Latin hypercube over scenario parameters, run
//! in parallel (rayon) with a progress callback, results as CSV; `--shard I/N` runs the
//! points `k` with `k mod N == I`, and [`merge_shards`] joins the shard CSVs back into the
//! single-run CSV, byte for byte.
//!
//! The spec is TOML (unknown keys rejected):
//!
//! ```
//! let spec = danaus_analysis::sweep::SweepSpec::from_toml_str(r#"
//! design = "grid"
//! outputs = ["forward_speed", "climb_rate"]
//! [base]
//! model = "position"
//! wingbeats = 4
//! average_wingbeats = 2
//! [[parameters]]
//! name = "frequency_hz"
//! min = 9.0
//! max = 11.0
//! count = 3
//! "#, "<doc>")?;
//! assert_eq!(spec.points()?.len(), 3);
//! # Ok::<(), danaus_analysis::AnalysisError>(())
//! ```

use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{
    DynamicsOptions, InitialCondition, ModelKind, Multibody, Run, WingbeatAverager, run,
    wingbeat_times,
};
use danaus_kinematics::{Angle, FlightKinematics};
use danaus_morphology::Insect;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::{AnalysisError, Result};

/// How the points are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// The tensor grid of every parameter's `count` equally spaced values (the last
    /// parameter varies fastest).
    #[default]
    Grid,
    /// A Latin hypercube of `points` points from `seed`: each parameter's range is cut
    /// into `points` equal strata and every stratum holds exactly one point.
    LatinHypercube,
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// The name (see [`PARAMETER_NAMES`] and the `<angle>.amplitude_scale`,
    /// `<angle>.phase_deg` forms).
    pub name: String,
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
    /// Grid values (grid design only; `min` alone when 1).
    #[serde(default)]
    pub count: Option<usize>,
}

/// The base case every point modifies (for the built-in evaluator).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaseCase {
    /// The model (default position (63)).
    pub model: ModelKind,
    /// Wingbeats simulated (default 20).
    pub wingbeats: usize,
    /// The last wingbeats averaged over (default 5).
    pub average_wingbeats: usize,
    /// Output samples per wingbeat for the power means (default 16).
    pub samples_per_wingbeat: usize,
    /// The initial condition (the paper's).
    pub initial: InitialCondition,
    /// Integrator options; absent, the evaluator's (the scenario's `[integrator]`, else
    /// [`IntegratorOptions::default`]).
    pub integrator: Option<IntegratorOptions>,
}

impl Default for BaseCase {
    fn default() -> Self {
        Self {
            model: ModelKind::PrescribedThorax,
            wingbeats: 20,
            average_wingbeats: 5,
            samples_per_wingbeat: 16,
            initial: InitialCondition::default(),
            integrator: None,
        }
    }
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Grid or Latin hypercube (default grid).
    #[serde(default)]
    pub design: Design,
    /// Latin hypercube: the number of points.
    #[serde(default)]
    pub points: Option<usize>,
    /// Latin hypercube: the seed of the generator (default 0).
    #[serde(default)]
    pub seed: u64,
    /// The base case.
    #[serde(default)]
    pub base: BaseCase,
    /// The swept parameters.
    pub parameters: Vec<Parameter>,
    /// The output columns wanted, from [`OUTPUT_NAMES`] (or the evaluator's own).
    pub outputs: Vec<String>,
}

/// The built-in parameter names (besides `<angle>.amplitude_scale` and
/// `<angle>.phase_deg` for every kinematics angle name, e.g. `phi.amplitude_scale`).
pub const PARAMETER_NAMES: [&str; 5] = [
    "abdomen_amplitude_scale",
    "abdomen_phase_deg",
    "stroke_plane_deg",
    "frequency_hz",
    "wing_mass_scale",
];

/// The built-in evaluator's outputs: mean forward speed, climb rate (m/s) and joint
/// powers (W) over the last wingbeats.
pub const OUTPUT_NAMES: [&str; 6] = [
    "forward_speed",
    "climb_rate",
    "power_right",
    "power_left",
    "power_abdomen",
    "power_total",
];

impl SweepSpec {
    /// Parses and validates a sweep TOML text; `origin` names it in errors.
    ///
    /// # Errors
    /// TOML syntax, unknown keys, bad values.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        let spec: SweepSpec = toml::from_str(text).map_err(|e| AnalysisError::SweepSpec {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        spec.validate().map_err(|e| AnalysisError::SweepSpec {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        Ok(spec)
    }

    /// Reads [`Self::from_toml_str`] from a file.
    ///
    /// # Errors
    /// I/O, then as `from_toml_str`.
    pub fn load(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| AnalysisError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Checks the spec, naming the first bad field.
    ///
    /// # Errors
    /// The first problem.
    pub fn validate(&self) -> Result<()> {
        if self.parameters.is_empty() {
            return Err(AnalysisError::invalid(
                "parameters",
                "no parameter to sweep",
            ));
        }
        if self.outputs.is_empty() {
            return Err(AnalysisError::invalid("outputs", "no output wanted"));
        }
        if self.base.model == ModelKind::Full {
            return Err(AnalysisError::invalid(
                "base.model",
                "sweeps run (63) or (62), not the full model (57) (its torques come from one \
                 (62) orbit)",
            ));
        }
        for (i, p) in self.parameters.iter().enumerate() {
            if !(p.min.is_finite() && p.max.is_finite() && p.max >= p.min) {
                return Err(AnalysisError::invalid(
                    format!("parameters[{i}] ({})", p.name),
                    format!("need finite min <= max, got [{}, {}]", p.min, p.max),
                ));
            }
            if self.parameters[..i].iter().any(|q| q.name == p.name) {
                return Err(AnalysisError::invalid(
                    format!("parameters[{i}]"),
                    format!("`{}` is listed twice", p.name),
                ));
            }
            if self.design == Design::Grid && !matches!(p.count, Some(c) if c >= 1) {
                return Err(AnalysisError::invalid(
                    format!("parameters[{i}].count"),
                    "a grid needs count >= 1 for every parameter",
                ));
            }
        }
        if self.design == Design::LatinHypercube && !matches!(self.points, Some(n) if n >= 1) {
            return Err(AnalysisError::invalid(
                "points",
                "a Latin hypercube needs points >= 1",
            ));
        }
        if self.total_points() > 10_000_000 {
            return Err(AnalysisError::invalid(
                "parameters",
                "more than 10 million points",
            ));
        }
        Ok(())
    }

    /// The number of points.
    pub fn total_points(&self) -> usize {
        match self.design {
            Design::Grid => self
                .parameters
                .iter()
                .map(|p| p.count.unwrap_or(0))
                .fold(1usize, |a, c| a.saturating_mul(c)),
            Design::LatinHypercube => self.points.unwrap_or(0),
        }
    }

    /// Every point, in order: `(name, value)` per parameter.
    ///
    /// # Errors
    /// An invalid spec.
    pub fn points(&self) -> Result<Vec<Vec<(String, f64)>>> {
        self.validate()?;
        let names: Vec<String> = self.parameters.iter().map(|p| p.name.clone()).collect();
        let values: Vec<Vec<f64>> = match self.design {
            Design::Grid => {
                let n = self.total_points();
                (0..n)
                    .map(|mut k| {
                        let mut v = vec![0.0; self.parameters.len()];
                        for (j, p) in self.parameters.iter().enumerate().rev() {
                            let c = p.count.unwrap_or(1);
                            let i = k % c;
                            k /= c;
                            v[j] = if c == 1 {
                                p.min
                            } else {
                                p.min + (p.max - p.min) * i as f64 / (c - 1) as f64
                            };
                        }
                        v
                    })
                    .collect()
            }
            Design::LatinHypercube => {
                let n = self.points.unwrap_or(0);
                let ranges: Vec<(f64, f64)> =
                    self.parameters.iter().map(|p| (p.min, p.max)).collect();
                latin_hypercube(n, &ranges, self.seed)
            }
        };
        Ok(values
            .into_iter()
            .map(|v| names.iter().cloned().zip(v).collect())
            .collect())
    }
}

/// The splitmix64 generator (Steele, Lea and Flood 2014): small, fast, deterministic.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` (53 bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform integer in `0..n` (`n > 0`), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}

/// A Latin hypercube of `n` points in the box `ranges`: in every dimension the range is
/// cut into `n` equal strata and each holds exactly one point, placed uniformly inside it;
/// the strata are matched across dimensions by independent random permutations
/// (Fisher-Yates with [`SplitMix64`] from `seed`).
pub fn latin_hypercube(n: usize, ranges: &[(f64, f64)], seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut out = vec![vec![0.0; ranges.len()]; n];
    for (j, (lo, hi)) in ranges.iter().enumerate() {
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let k = rng.below(i as u64 + 1) as usize;
            perm.swap(i, k);
        }
        for (i, row) in out.iter_mut().enumerate() {
            let u = rng.next_f64();
            row[j] = lo + (hi - lo) * (perm[i] as f64 + u) / n as f64;
        }
    }
    out
}

/// Evaluates one point of a sweep: the facade implements it for its scenarios; the crate
/// has [`BuiltinEvaluator`].
pub trait SweepEvaluator: Sync {
    /// The outputs `(name, value)` at the parameter values `params` (in spec order),
    /// including at least the spec's `outputs`.
    ///
    /// # Errors
    /// The cause (unknown parameter, failed simulation); [`run_sweep`] adds the point.
    fn evaluate(&self, params: &[(String, f64)]) -> Result<Vec<(String, f64)>>;
}

/// Which slice of a sweep to run: the points `k` with `k mod count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `I`, `0 <= I < N`.
    pub index: usize,
    /// `N >= 1`.
    pub count: usize,
}

impl Shard {
    /// The whole sweep (`0/1`).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (as in `--shard 3/16`).
    ///
    /// # Errors
    /// Not `I/N` with `0 <= I < N`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || AnalysisError::invalid("shard", format!("`{s}` is not I/N with 0 <= I < N"));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Whether point `k` belongs to this shard.
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

/// The results of a sweep (or of one shard).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The number of points of the whole sweep.
    pub total_points: usize,
    /// Parameter column names.
    pub parameters: Vec<String>,
    /// Output column names.
    pub outputs: Vec<String>,
    /// `(point index, parameter values, output values)`, by increasing index.
    pub rows: Vec<(usize, Vec<f64>, Vec<f64>)>,
}

impl SweepResult {
    /// The CSV text: a `# danaus sweep, points = N` line, the header
    /// `index,<parameters>,<outputs>`, one row per point in point order. Numbers are
    /// written in Rust's shortest round-trip form, so the text is deterministic and reads
    /// back exactly.
    pub fn to_csv(&self) -> String {
        let mut s = format!("# danaus sweep, points = {}\nindex", self.total_points);
        for c in self.parameters.iter().chain(self.outputs.iter()) {
            s.push(',');
            s.push_str(c);
        }
        s.push('\n');
        for (k, p, o) in &self.rows {
            s.push_str(&k.to_string());
            for v in p.iter().chain(o.iter()) {
                s.push(',');
                s.push_str(&format!("{v:?}"));
            }
            s.push('\n');
        }
        s
    }

    /// Parses [`Self::to_csv`]; `name` identifies the file in errors.
    ///
    /// # Errors
    /// A malformed line (named by number).
    pub fn from_csv(text: &str, name: &str, parameter_count: Option<usize>) -> Result<Self> {
        let err = |line: usize, message: String| AnalysisError::Shard {
            file: name.to_string(),
            line,
            message,
        };
        let mut lines = text.lines();
        let first = lines.next().ok_or_else(|| err(0, "empty file".into()))?;
        let total_points: usize = first
            .strip_prefix("# danaus sweep, points = ")
            .and_then(|n| n.trim().parse().ok())
            .ok_or_else(|| {
                err(
                    1,
                    format!("expected `# danaus sweep, points = N`, got `{first}`"),
                )
            })?;
        let header = lines
            .next()
            .ok_or_else(|| err(2, "missing header".into()))?;
        let cols: Vec<&str> = header.split(',').collect();
        if cols.first() != Some(&"index") {
            return Err(err(2, "the header must start with `index`".into()));
        }
        let np = parameter_count.unwrap_or(0).min(cols.len() - 1);
        let parameters = cols[1..1 + np].iter().map(|s| s.to_string()).collect();
        let outputs = cols[1 + np..].iter().map(|s| s.to_string()).collect();
        let mut rows = Vec::new();
        for (i, l) in lines.enumerate() {
            let line = i + 3;
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != cols.len() {
                return Err(err(
                    line,
                    format!("{} fields, the header has {}", f.len(), cols.len()),
                ));
            }
            let k: usize = f[0]
                .parse()
                .map_err(|_| err(line, format!("bad index `{}`", f[0])))?;
            let vals: Vec<f64> = f[1..]
                .iter()
                .map(|v| {
                    v.parse::<f64>()
                        .map_err(|_| err(line, format!("bad number `{v}`")))
                })
                .collect::<Result<_>>()?;
            rows.push((k, vals[..np].to_vec(), vals[np..].to_vec()));
        }
        Ok(Self {
            total_points,
            parameters,
            outputs,
            rows,
        })
    }
}

/// Runs the points of `spec` that belong to `shard` with `evaluator`, in parallel
/// (rayon); `progress(done, total)` is called after each point (from worker threads).
///
/// # Errors
/// An invalid spec, a failing point (named with its parameters), a missing output.
pub fn run_sweep(
    spec: &SweepSpec,
    shard: Shard,
    evaluator: &dyn SweepEvaluator,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult> {
    let points = spec.points()?;
    if shard.count == 0 || shard.index >= shard.count {
        return Err(AnalysisError::invalid(
            "shard",
            format!("{}/{} is not a shard", shard.index, shard.count),
        ));
    }
    let mine: Vec<usize> = (0..points.len()).filter(|k| shard.contains(*k)).collect();
    let done = AtomicUsize::new(0);
    let total = mine.len();
    let rows: Vec<(usize, Vec<f64>, Vec<f64>)> = mine
        .par_iter()
        .map(|&k| {
            let params = &points[k];
            let describe = || {
                params
                    .iter()
                    .map(|(n, v)| format!("{n}={v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let out = evaluator
                .evaluate(params)
                .map_err(|source| AnalysisError::SweepPoint {
                    index: k,
                    params: describe(),
                    source: Box::new(source),
                })?;
            let values = spec
                .outputs
                .iter()
                .map(|name| {
                    out.iter()
                        .find(|(n, _)| n == name)
                        .map(|(_, v)| *v)
                        .ok_or_else(|| AnalysisError::SweepPoint {
                            index: k,
                            params: describe(),
                            source: Box::new(AnalysisError::invalid(
                                "outputs",
                                format!("the evaluator gave no output `{name}`"),
                            )),
                        })
                })
                .collect::<Result<Vec<f64>>>()?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok((k, params.iter().map(|(_, v)| *v).collect(), values))
        })
        .collect::<Result<_>>()?;
    Ok(SweepResult {
        total_points: points.len(),
        parameters: spec.parameters.iter().map(|p| p.name.clone()).collect(),
        outputs: spec.outputs.clone(),
        rows,
    })
}

/// Joins shard CSVs `(name, text)` into the CSV of the whole sweep: same header and point
/// count in all, no index twice, every index `0..N` present; rows in point order. The
/// result equals the single run's [`SweepResult::to_csv`] byte for byte.
///
/// # Errors
/// Malformed shards, different headers or counts, duplicates, missing points.
pub fn merge_shards(shards: &[(String, String)]) -> Result<String> {
    let Some((first_name, first_text)) = shards.first() else {
        return Err(AnalysisError::Shard {
            file: "<none>".into(),
            line: 0,
            message: "no shard given".into(),
        });
    };
    let head = |t: &str| t.lines().take(2).collect::<Vec<_>>().join("\n");
    let reference = head(first_text);
    let mut rows: Vec<(usize, String)> = Vec::new();
    let mut total = 0;
    for (name, text) in shards {
        if head(text) != reference {
            return Err(AnalysisError::Shard {
                file: name.clone(),
                line: 1,
                message: format!("header differs from {first_name}"),
            });
        }
        let parsed = SweepResult::from_csv(text, name, None)?;
        total = parsed.total_points;
        for (i, l) in text.lines().skip(2).enumerate() {
            let k: usize = l
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| AnalysisError::Shard {
                    file: name.clone(),
                    line: i + 3,
                    message: "bad index".into(),
                })?;
            rows.push((k, l.to_string()));
        }
    }
    rows.sort_by_key(|r| r.0);
    for w in rows.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(AnalysisError::Shard {
                file: "<merged>".into(),
                line: 0,
                message: format!("point {} appears twice", w[0].0),
            });
        }
    }
    if let Some(missing) = (0..total).find(|k| rows.get(*k).map(|r| r.0) != Some(*k)) {
        return Err(AnalysisError::Shard {
            file: "<merged>".into(),
            line: 0,
            message: format!("point {missing} is missing (the sweep has {total} points)"),
        });
    }
    if rows.len() != total {
        return Err(AnalysisError::Shard {
            file: "<merged>".into(),
            line: 0,
            message: format!("{} rows for {total} points", rows.len()),
        });
    }
    let mut out = reference;
    out.push('\n');
    for (_, l) in rows {
        out.push_str(&l);
        out.push('\n');
    }
    Ok(out)
}

/// The built-in evaluator: the insect and kinematics modified by the point's parameters,
/// simulated with the base case's model; outputs [`OUTPUT_NAMES`].
#[derive(Debug, Clone)]
pub struct BuiltinEvaluator {
    /// The insect.
    pub insect: Insect,
    /// The kinematics.
    pub kinematics: FlightKinematics,
    /// Options of the equations of motion.
    pub dynamics: DynamicsOptions,
    /// The integrator when the base case names none.
    pub integrator: IntegratorOptions,
    /// The base case.
    pub base: BaseCase,
}

impl BuiltinEvaluator {
    /// The embedded Monarch and the paper's kinematics with `base`.
    pub fn monarch(base: BaseCase) -> Self {
        Self {
            insect: Insect::monarch(),
            kinematics: FlightKinematics::monarch_paper(),
            dynamics: DynamicsOptions::default(),
            integrator: IntegratorOptions::default(),
            base,
        }
    }

    /// The insect and kinematics of one point.
    ///
    /// # Errors
    /// An unknown parameter name or a value the kinematics or morphology reject.
    pub fn configure(&self, params: &[(String, f64)]) -> Result<(Insect, FlightKinematics)> {
        let mut insect = self.insect.clone();
        let mut k = self.kinematics.clone();
        for (name, v) in params {
            let kin = |source: danaus_kinematics::KinematicsError| AnalysisError::Kinematics {
                context: format!("{name} = {v}"),
                source,
            };
            k = match name.as_str() {
                "abdomen_amplitude_scale" => {
                    k.scale_amplitude(Angle::AbdomenPitch, *v).map_err(kin)?
                }
                "abdomen_phase_deg" => k
                    .shift_phase(Angle::AbdomenPitch, v.to_radians())
                    .map_err(kin)?,
                "stroke_plane_deg" => k.with_stroke_plane_angle(v.to_radians()).map_err(kin)?,
                "frequency_hz" => k.with_frequency(*v).map_err(kin)?,
                "wing_mass_scale" => {
                    let mut spec = insect.to_spec();
                    spec.wing.mass *= v;
                    insect =
                        Insect::from_spec(&spec).map_err(|source| AnalysisError::Morphology {
                            context: format!("{name} = {v}"),
                            source,
                        })?;
                    k
                }
                other => {
                    let (angle, what) = other.rsplit_once('.').ok_or_else(|| unknown(other))?;
                    let angle: Angle = angle.parse().map_err(|_| unknown(other))?;
                    match what {
                        "amplitude_scale" => k.scale_amplitude(angle, *v).map_err(kin)?,
                        "phase_deg" => k.shift_phase(angle, v.to_radians()).map_err(kin)?,
                        _ => return Err(unknown(other)),
                    }
                }
            };
        }
        Ok((insect, k))
    }
}

fn unknown(name: &str) -> AnalysisError {
    AnalysisError::invalid(
        "parameter",
        format!(
            "unknown parameter `{name}` (expected one of {}, or <angle>.amplitude_scale / \
             <angle>.phase_deg)",
            PARAMETER_NAMES.join(", ")
        ),
    )
}

impl SweepEvaluator for BuiltinEvaluator {
    fn evaluate(&self, params: &[(String, f64)]) -> Result<Vec<(String, f64)>> {
        let (insect, k) = self.configure(params)?;
        let b = &self.base;
        if b.wingbeats == 0
            || b.average_wingbeats == 0
            || b.average_wingbeats > b.wingbeats
            || b.samples_per_wingbeat == 0
        {
            return Err(AnalysisError::invalid(
                "base",
                "need 0 < average_wingbeats <= wingbeats and samples_per_wingbeat > 0",
            ));
        }
        if b.model == ModelKind::Full {
            return Err(AnalysisError::invalid(
                "base.model",
                "sweeps run (63) or (62), not the full model (57) (its torques come from one \
                 (62) orbit)",
            ));
        }
        let body = Multibody::new(&insect, self.dynamics.clone())
            .map_err(|e| AnalysisError::dynamics("building the model", e))?;
        let t0 = b.initial.time;
        let period = k.period();
        let times = wingbeat_times(t0, period, b.wingbeats, b.samples_per_wingbeat);
        let integrator = b.integrator.unwrap_or(self.integrator);
        let spec = Run {
            kind: b.model,
            body: &body,
            kinematics: &k,
            initial: &b.initial,
            integrator: &integrator,
        };
        let mut averager =
            WingbeatAverager::last_wingbeats(t0, period, b.wingbeats, b.average_wingbeats);
        run(&spec, &times, &mut |s| averager.observe(s))
            .map_err(|e| AnalysisError::dynamics("the simulation", e))?;
        let m = averager.finish().ok_or_else(|| AnalysisError::NonFinite {
            what: "the wingbeat means".into(),
        })?;
        let p = m.joint_power;
        Ok(vec![
            ("forward_speed".into(), m.forward_speed),
            ("climb_rate".into(), m.climb_rate),
            ("power_right".into(), p[0]),
            ("power_left".into(), p[1]),
            ("power_abdomen".into(), p[2]),
            ("power_total".into(), m.total_joint_power()),
        ])
    }
}
