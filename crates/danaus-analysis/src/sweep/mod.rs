//! Parameter sweeps: a grid or a Latin hypercube over scenario parameters, run
//! in parallel (rayon) with a progress callback, results as CSV; `--shard I/N` runs the
//! points `k` with `k mod N == I`, and [`merge_shards`] joins the shard CSVs back into the
//! single-run CSV, byte for byte. The CSV's columns follow the `<quantity>_<unit>`
//! convention ([`column_of`]: `frequency_hz` -> `frequency_Hz`, `forward_speed` ->
//! `forward_speed_mps`).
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

/// The largest `[base] wingbeats`: 1e5, the limit of a scenario's `[duration]
/// wingbeats` (the facade's `scenario::MAX_WINGBEATS`).
pub const MAX_BASE_WINGBEATS: usize = 100_000;
/// The largest `[base] samples_per_wingbeat`: 10 000, a scenario's limit.
pub const MAX_BASE_SAMPLES_PER_WINGBEAT: usize = 10_000;
/// The largest `wingbeats x samples_per_wingbeat` of the base case: 1e6 output samples,
/// a scenario's limit (the output times of one point are allocated at once).
pub const MAX_BASE_OUTPUT_SAMPLES: usize = 1_000_000;
/// The largest `|[base] initial.position|` component (m): 1e6, a scenario's limit (the
/// facade's `scenario::MAX_POSITION`: beyond it the round-off of `x` swamps a wingbeat's
/// displacement in the mean speeds).
pub const MAX_BASE_POSITION: f64 = 1e6;
/// The largest sweep file [`SweepSpec::load`] reads (bytes): 4 MiB.
pub const MAX_SPEC_BYTES: u64 = 4 << 20;

impl BaseCase {
    /// Checks the base case against the limits of a scenario: `1 <= average_wingbeats <=
    /// wingbeats <=` [`MAX_BASE_WINGBEATS`], `1 <= samples_per_wingbeat <=`
    /// [`MAX_BASE_SAMPLES_PER_WINGBEAT`], their product at most
    /// [`MAX_BASE_OUTPUT_SAMPLES`], the initial condition (finite, `|time|` bounded,
    /// position within [`MAX_BASE_POSITION`]) and the integrator options.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidInput`] naming the first bad key (`base.wingbeats`, ...).
    pub fn validate(&self) -> Result<()> {
        let (n, spw) = (self.wingbeats, self.samples_per_wingbeat);
        if !(1..=MAX_BASE_WINGBEATS).contains(&n) {
            return Err(AnalysisError::invalid(
                "base.wingbeats",
                format!("{n} is outside [1, {MAX_BASE_WINGBEATS}]"),
            ));
        }
        if !(1..=n).contains(&self.average_wingbeats) {
            return Err(AnalysisError::invalid(
                "base.average_wingbeats",
                format!("{} is outside [1, wingbeats = {n}]", self.average_wingbeats),
            ));
        }
        if !(1..=MAX_BASE_SAMPLES_PER_WINGBEAT).contains(&spw) {
            return Err(AnalysisError::invalid(
                "base.samples_per_wingbeat",
                format!("{spw} is outside [1, {MAX_BASE_SAMPLES_PER_WINGBEAT}]"),
            ));
        }
        if n.saturating_mul(spw) > MAX_BASE_OUTPUT_SAMPLES {
            return Err(AnalysisError::invalid(
                "base.wingbeats",
                format!(
                    "wingbeats x samples_per_wingbeat = {} output samples is above the limit \
                     {MAX_BASE_OUTPUT_SAMPLES}",
                    n.saturating_mul(spw)
                ),
            ));
        }
        self.initial
            .validate()
            .map_err(|e| AnalysisError::invalid("base", e.to_string()))?;
        if let Some(x) = self
            .initial
            .position
            .iter()
            .find(|x| x.abs() > MAX_BASE_POSITION)
        {
            return Err(AnalysisError::invalid(
                "base.initial.position",
                format!("{x} m is outside [-{MAX_BASE_POSITION:e}, {MAX_BASE_POSITION:e}] m"),
            ));
        }
        if let Some(i) = &self.integrator {
            i.validate()
                .map_err(|e| AnalysisError::invalid("base.integrator", e.to_string()))?;
        }
        Ok(())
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
        let bad = |message: String| AnalysisError::SweepSpec {
            origin: origin.to_string(),
            message,
        };
        // The parser's position and reason only: its `Display` quotes the source line,
        // and the text may be any file a path pointed at.
        let spec: SweepSpec = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or(String::new(), |s| {
                let before = &text[..s.start.min(text.len())];
                let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                format!(
                    "line {}, column {column}: ",
                    before.matches('\n').count() + 1
                )
            });
            bad(format!("{at}{}", e.message().trim().replace('\n', " ")))
        })?;
        // serde reads a fixed-size array `[f64; 3]` from the first three elements of a
        // longer one: every array written must have the length it is read as.
        if let (Ok(raw), Ok(read)) = (
            toml::from_str::<toml::Table>(text),
            toml::Table::try_from(&spec),
        ) && let Some(m) = array_length_mismatch(&raw, &read, "")
        {
            return Err(bad(m));
        }
        spec.validate().map_err(|e| AnalysisError::SweepSpec {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        Ok(spec)
    }

    /// Reads [`Self::from_toml_str`] from a file: only a regular file of at most
    /// [`MAX_SPEC_BYTES`] (a device such as `/dev/zero` never ends, a FIFO blocks).
    ///
    /// # Errors
    /// I/O (not a regular file, too large, not UTF-8), then as `from_toml_str`.
    pub fn load(path: &std::path::Path) -> Result<Self> {
        use std::io::{Error, ErrorKind, Read};
        let io = |source| AnalysisError::Io {
            path: path.display().to_string(),
            source,
        };
        let check = |m: std::fs::Metadata| match (m.is_file(), m.len() > MAX_SPEC_BYTES) {
            (false, _) => Err(io(Error::new(
                ErrorKind::InvalidInput,
                "not a regular file",
            ))),
            (true, true) => Err(io(Error::new(
                ErrorKind::FileTooLarge,
                format!("larger than the limit of {MAX_SPEC_BYTES} bytes"),
            ))),
            _ => Ok(()),
        };
        check(std::fs::metadata(path).map_err(io)?)?;
        let file = std::fs::File::open(path).map_err(io)?;
        check(file.metadata().map_err(io)?)?;
        let mut text = String::new();
        file.take(MAX_SPEC_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(io)?;
        if text.len() as u64 > MAX_SPEC_BYTES {
            return Err(io(Error::new(
                ErrorKind::FileTooLarge,
                format!("larger than the limit of {MAX_SPEC_BYTES} bytes"),
            )));
        }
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
        self.base.validate()?;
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
        let names: Vec<String> = self.parameters.iter().map(|p| p.name.clone()).collect();
        Ok(self
            .shard_points(shard::Shard::ALL)?
            .into_iter()
            .map(|(_, v)| names.iter().cloned().zip(v).collect())
            .collect())
    }

    /// The points `k` of `shard` (`k mod N == I`), in order: `(k, values in spec order)`.
    /// Only the shard's points are built: a grid point is computed from its index, a Latin
    /// hypercube keeps one permutation of `u32` per parameter at a time (4 bytes per point
    /// of the whole sweep) and the shard's rows, so one point of a 10-million-point sweep
    /// costs about 40 MB, not the whole design. The values are those of [`Self::points`].
    ///
    /// # Errors
    /// An invalid spec or shard.
    pub fn shard_points(&self, shard: shard::Shard) -> Result<Vec<(usize, Vec<f64>)>> {
        self.validate()?;
        if shard.count == 0 || shard.index >= shard.count {
            return Err(AnalysisError::invalid(
                "shard",
                format!("{}/{} is not a shard", shard.index, shard.count),
            ));
        }
        let n = self.total_points();
        let mine = (shard.index..n).step_by(shard.count);
        Ok(match self.design {
            Design::Grid => mine.map(|k| (k, self.grid_point(k))).collect(),
            Design::LatinHypercube => {
                let ranges: Vec<(f64, f64)> =
                    self.parameters.iter().map(|p| (p.min, p.max)).collect();
                let kept: Vec<usize> = mine.collect();
                let rows = latin_hypercube_rows(n, &ranges, self.seed, &kept);
                kept.into_iter().zip(rows).collect()
            }
        })
    }

    /// The grid point `k` (the last parameter varies fastest).
    fn grid_point(&self, mut k: usize) -> Vec<f64> {
        let mut v = vec![0.0; self.parameters.len()];
        for (j, p) in self.parameters.iter().enumerate().rev() {
            let c = p.count.unwrap_or(1).max(1);
            let i = k % c;
            k /= c;
            v[j] = if c == 1 {
                p.min
            } else {
                p.min + (p.max - p.min) * i as f64 / (c - 1) as f64
            };
        }
        v
    }

    /// A 64-bit FNV-1a hash (Fowler, Noll and Vo) of the parsed spec (every field, the
    /// defaults filled in; the file's layout and comments do not count), as 16 hex digits.
    /// Every shard file carries it and [`merge_shards`] joins only shards of one spec. It
    /// tells sweeps apart; it is not a cryptographic signature.
    pub fn spec_hash(&self) -> String {
        let text = format!("{self:?}");
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

/// The first array of `raw` (the text as written) whose length differs from the array at
/// the same key of `read` (the parsed value written back), as a message naming the key:
/// serde reads a fixed-size `[f64; 3]` from the first three elements of a longer array, so
/// `velocity = [9, 8, 7, 6, 5]` would run as `[9, 8, 7]`. Used for sweep specs and, by the
/// facade, for scenarios.
pub fn array_length_mismatch(
    raw: &toml::Table,
    read: &toml::Table,
    prefix: &str,
) -> Option<String> {
    raw.iter().find_map(|(key, value)| {
        let path = format!("{prefix}{key}");
        match (value, read.get(key)?) {
            (toml::Value::Table(a), toml::Value::Table(b)) => {
                array_length_mismatch(a, b, &format!("{path}."))
            }
            (toml::Value::Array(a), toml::Value::Array(b)) if a.len() != b.len() => Some(format!(
                "{path} has {} elements, expected exactly {}",
                a.len(),
                b.len()
            )),
            (toml::Value::Array(a), toml::Value::Array(b)) => {
                a.iter()
                    .zip(b)
                    .enumerate()
                    .find_map(|(i, pair)| match pair {
                        (toml::Value::Table(x), toml::Value::Table(y)) => {
                            array_length_mismatch(x, y, &format!("{path}[{i}]."))
                        }
                        _ => None,
                    })
            }
            _ => None,
        }
    })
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
    let all: Vec<usize> = (0..n).collect();
    latin_hypercube_rows(n, ranges, seed, &all)
}

/// The rows `kept` (increasing indices below `n`) of [`latin_hypercube`]`(n, ranges,
/// seed)`, drawing the same random sequence but storing only those rows: memory is one
/// `u32` permutation of `n` plus the kept rows.
fn latin_hypercube_rows(
    n: usize,
    ranges: &[(f64, f64)],
    seed: u64,
    kept: &[usize],
) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut out = vec![vec![0.0; ranges.len()]; kept.len()];
    // `validate` caps n at 10 million, far below u32::MAX.
    let mut perm: Vec<u32> = Vec::with_capacity(n);
    for (j, (lo, hi)) in ranges.iter().enumerate() {
        perm.clear();
        perm.extend((0..n).map(|i| i as u32));
        for i in (1..n).rev() {
            let k = rng.below(i as u64 + 1) as usize;
            perm.swap(i, k);
        }
        let mut next = 0;
        for (i, p) in perm.iter().enumerate() {
            let u = rng.next_f64();
            if kept.get(next) == Some(&i) {
                out[next][j] = lo + (hi - lo) * (f64::from(*p) + u) / n as f64;
                next += 1;
            }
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

mod builtin;
mod columns;
mod shard;

pub use builtin::BuiltinEvaluator;
pub use columns::{INDEX_COLUMN, column_of, name_of};
pub use shard::{Shard, SweepResult, merge_shards, run_sweep};

#[cfg(test)]
mod tests;
