//! Robustness that a paper can quote: the law is designed on the nominal insect and flown
//! on a perturbed one ([`Mismatch`]: `--mismatch`, the scenario's `[control.robustness]`),
//! success is judged on the velocity, the attitude and the rates together
//! ([`danaus_control::SuccessTolerances`]), and the region of attraction is the success rate of Monte
//! Carlo batches at growing perturbation sizes with a Wilson interval
//! ([`region_of_attraction`], `danaus fly --region-of-attraction`).
//!
//! What a mismatch perturbs, each a factor on the nominal value (1 = nominal):
//!
//! - `mass`: every mass of the insect (thorax, abdomen, each wing), the geometry kept, so
//!   every inertia scales with it (a denser insect of the same shape);
//! - `wing_area`: the chord of the first wing pair at every span station (the span kept),
//!   so the wing area, the translational loads and the wing's own inertia about its span
//!   change with it;
//! - `aero`: every aerodynamic load (translational, rotational, added mass), applied as
//!   the air density, which the quasi-steady loads are proportional to;
//! - `wind_x, wind_y, wind_z`: a constant wind (m/s, F_I NED) that the flight meets and
//!   the design did not (added to the scenario's `[dynamics] wind` and any gust).
//!
//! The nominal mismatch flies the nominal insect itself: the flight is bit for bit the one
//! without a mismatch.

use danaus_analysis::sweep::Shard;
use serde::{Deserialize, Serialize};

use crate::control::fly::FlyRequest;
use crate::control::monte_carlo::{MonteCarloSettings, monte_carlo_shard, settings};
use crate::control::trim::Trimmed;
use crate::error::{Error, Result};
use crate::output::csv::{Cell, CsvTable};
use crate::resolve::Resolved;

pub mod merge;

pub use crate::control::mismatch::{MAX_MISMATCH_WIND, Mismatch, SCALE_RANGE};

/// The Wilson score interval of `successes` in `runs` at the normal quantile `z` (1.96
/// for 95 %): `(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`, `p` the
/// observed rate. It stays in `[0, 1]` and is not empty at 0 or `n` successes, unlike the
/// normal interval. `(0, 1)` for zero runs.
pub fn wilson_interval(successes: usize, runs: usize, z: f64) -> (f64, f64) {
    if runs == 0 {
        return (0.0, 1.0);
    }
    let n = runs as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let centre = p + z2 / (2.0 * n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let d = 1.0 + z2 / n;
    // At 0 or n successes one end is 0 or 1 exactly (round-off would leave 1 - 2e-16).
    let lower = if successes == 0 {
        0.0
    } else {
        ((centre - half) / d).max(0.0)
    };
    let upper = if successes >= runs {
        1.0
    } else {
        ((centre + half) / d).min(1.0)
    };
    (lower, upper)
}

/// The normal quantile of the region of attraction's two-sided 95 % Wilson intervals.
pub const WILSON_Z95: f64 = 1.959_963_984_540_054;

/// The largest number of scales of a region of attraction.
pub const MAX_SCALES: usize = 32;

/// `--region-of-attraction SCALES`: comma-separated factors on the `--perturb`
/// amplitudes, each finite in `(0, 16]`, increasing.
///
/// # Errors
/// [`Error::Invalid`] naming `--region-of-attraction` and the bad entry.
pub fn parse_scales(s: &str) -> Result<Vec<f64>> {
    let bad = |m: String| Error::Invalid(format!("--region-of-attraction `{s}`: {m}"));
    let mut out: Vec<f64> = Vec::new();
    for item in s.split(',') {
        let v: f64 = item
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{item}` is not a number")))?;
        if !(v.is_finite() && v > 0.0 && v <= 16.0) {
            return Err(bad(format!("scale {v} is not in (0, 16]")));
        }
        if out.last().is_some_and(|l| *l >= v) {
            return Err(bad(format!("scale {v} does not increase")));
        }
        out.push(v);
    }
    if out.len() > MAX_SCALES {
        return Err(bad(format!("more than {MAX_SCALES} scales")));
    }
    Ok(out)
}

/// One perturbation scale of a region of attraction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegionRow {
    /// The factor on the `--perturb` amplitudes.
    pub scale: f64,
    /// Runs flown at it.
    pub runs: usize,
    /// Successful runs.
    pub successes: usize,
    /// `successes / runs`.
    pub success_rate: f64,
    /// The 95 % Wilson interval's lower end.
    pub wilson_lower: f64,
    /// Its upper end.
    pub wilson_upper: f64,
}

impl RegionRow {
    /// The row of `successes` in `runs` at `scale`, its rate and 95 % Wilson interval.
    pub fn of(scale: f64, runs: usize, successes: usize) -> Self {
        let (wilson_lower, wilson_upper) = wilson_interval(successes, runs, WILSON_Z95);
        Self {
            scale,
            runs,
            successes,
            success_rate: if runs == 0 {
                0.0
            } else {
                successes as f64 / runs as f64
            },
            wilson_lower,
            wilson_upper,
        }
    }
}

/// `region_of_attraction.json`: the Monte Carlo settings (at scale 1) and one row per
/// scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegionOfAttraction {
    /// The settings of each batch, at scale 1 (the `--perturb` amplitudes).
    pub settings: MonteCarloSettings,
    /// The mismatch flown.
    pub mismatch: Mismatch,
    /// The shard `I` of `I/N` these rows count (0 unsharded).
    pub shard_index: usize,
    /// The `N` of `I/N` (1 unsharded).
    pub shard_count: usize,
    /// One row per scale, increasing.
    pub rows: Vec<RegionRow>,
}

/// The columns of `region_of_attraction.csv`.
pub const REGION_COLUMNS: [&str; 6] = [
    "scale_nd",
    "runs_count",
    "successes_count",
    "success_rate_nd",
    "wilson_lower_nd",
    "wilson_upper_nd",
];

/// The region of attraction of the law about `trimmed`: at each scale `s`, a Monte Carlo
/// of `runs` runs ([`monte_carlo_shard`]) from the starts perturbed by `s` times the
/// `request.perturbation` amplitudes, the same draws at every scale (run `r` at scale `s`
/// starts at `s` times run `r`'s perturbation at scale 1), so the rates differ by the size
/// of the perturbation alone. Only the runs of `shard` are flown and counted
/// ([`merge::merge_regions`] adds the shards up). `progress` is called after each run.
///
/// # Errors
/// Scales that [`parse_scales`] would refuse; the errors of [`monte_carlo_shard`].
pub fn region_of_attraction(
    resolved: &Resolved,
    trimmed: &Trimmed,
    request: &FlyRequest,
    runs: usize,
    scales: &[f64],
    shard: Shard,
    progress: &(dyn Fn() + Sync),
) -> Result<RegionOfAttraction> {
    if scales.is_empty() || scales.windows(2).any(|w| w[0] >= w[1]) {
        return Err(Error::Invalid(
            "--region-of-attraction: the scales must be given, increasing".into(),
        ));
    }
    let mut rows = Vec::with_capacity(scales.len());
    for &scale in scales {
        let scaled = FlyRequest {
            perturbation: request.perturbation.scaled(&[scale; 9]),
            ..request.clone()
        };
        let table = monte_carlo_shard(resolved, trimmed, &scaled, runs, shard, progress)?;
        let s = table.summary();
        rows.push(RegionRow::of(scale, s.rows, s.successes));
    }
    Ok(RegionOfAttraction {
        settings: settings(request, runs),
        mismatch: request.mismatch,
        shard_index: shard.index,
        shard_count: shard.count,
        rows,
    })
}

impl RegionOfAttraction {
    /// The CSV text ([`REGION_COLUMNS`]).
    ///
    /// # Errors
    /// A non-finite value (named by line and column).
    pub fn to_csv(&self) -> Result<String> {
        let name = "region_of_attraction.csv";
        let mut t = CsvTable::new(Vec::new(), name.as_ref(), &REGION_COLUMNS)?;
        for r in &self.rows {
            t.write_row(&[
                Cell::Real(r.scale),
                Cell::Int(r.runs as i64),
                Cell::Int(r.successes as i64),
                Cell::Real(r.success_rate),
                Cell::Real(r.wilson_lower),
                Cell::Real(r.wilson_upper),
            ])?;
        }
        let bytes = t.finish()?;
        String::from_utf8(bytes).map_err(|e| Error::Invalid(format!("{name}: {e}")))
    }

    /// The pretty JSON text.
    ///
    /// # Errors
    /// [`Error::Invalid`] if it cannot be serialised (a non-finite number).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self)
            .map(|s| s + "\n")
            .map_err(|e| Error::Invalid(format!("region_of_attraction.json: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use std::borrow::Cow;

    use danaus_morphology::Insect;

    use super::*;

    /// Keys land in their fields; bad input names the key and the cause on one line.
    #[test]
    fn mismatches_parse_or_name_the_key() {
        let m: Mismatch = "mass=1.1, wind_x=0.2,aero=0.9".parse().unwrap();
        assert_eq!((m.mass, m.aero, m.wing_area), (1.1, 0.9, 1.0));
        assert_eq!(m.wind, [0.2, 0.0, 0.0]);
        assert!("none".parse::<Mismatch>().unwrap().is_nominal());
        for (text, named) in [
            ("mas=1", "`mas`"),
            ("mass=heavy", "mass"),
            ("mass=1,mass=2", "twice"),
            ("mass=0", "mass"),
            ("wing_area=5", "wing_area"),
            ("aero=NaN", "aero"),
            ("wind_z=30", "wind_z"),
            ("mass", "KEY=VALUE"),
        ] {
            let e = text.parse::<Mismatch>().unwrap_err().to_string();
            assert!(
                e.contains(named) && e.contains("--mismatch") && !e.contains('\n'),
                "{text}: {e}"
            );
        }
    }

    /// A mass factor scales every mass and keeps the geometry; a chord factor scales the
    /// wing area; the aero factor the air density; nominal is the insect itself.
    #[test]
    fn the_flown_insect_is_the_nominal_one_scaled() {
        let nominal = Insect::monarch();
        assert!(matches!(
            Mismatch::default().flown_insect(&nominal).unwrap(),
            Cow::Borrowed(_)
        ));
        let m = Mismatch {
            mass: 1.2,
            wing_area: 0.8,
            aero: 1.5,
            ..Mismatch::default()
        };
        let flown = m.flown_insect(&nominal).unwrap();
        let (a, b) = (nominal.mass_model(), flown.mass_model());
        assert!((b.total_mass() / a.total_mass() - 1.2).abs() < 1e-12);
        assert!((flown.air_density / nominal.air_density - 1.5).abs() < 1e-15);
        assert_eq!(flown.thorax_length(), nominal.thorax_length());
        let area = |i: &Insect| i.wing().area();
        assert!((area(&flown) / area(&nominal) - 0.8).abs() < 1e-9);
    }

    /// The Wilson interval at known counts (closed form worked by hand): 0 of 10 is
    /// `[0, z^2/(n+z^2)]`, n of n its mirror, 5 of 10 symmetric about 1/2.
    #[test]
    fn wilson_interval_closed_form() {
        let z = WILSON_Z95;
        let (lo, hi) = wilson_interval(0, 10, z);
        assert_eq!(lo, 0.0);
        assert!((hi - z * z / (10.0 + z * z)).abs() < 1e-15, "{hi}");
        let (lo, hi) = wilson_interval(10, 10, z);
        assert!((lo - 10.0 / (10.0 + z * z)).abs() < 1e-15 && hi == 1.0);
        let (lo, hi) = wilson_interval(5, 10, z);
        assert!((lo + hi - 1.0).abs() < 1e-15);
        // Half-width z sqrt(1/40 + z^2/400) / (1 + z^2/10) at p = 1/2.
        let half = z * (0.025 + z * z / 400.0).sqrt() / (1.0 + z * z / 10.0);
        assert!((hi - lo - 2.0 * half).abs() < 1e-15);
        assert_eq!(wilson_interval(0, 0, z), (0.0, 1.0));
        // The textbook value of 5 of 10 at 95 %: [0.2366, 0.7634].
        assert!((lo - 0.2366).abs() < 1e-4 && (hi - 0.7634).abs() < 1e-4);
    }

    /// Scales parse increasing or name the bad entry.
    #[test]
    fn scales_parse_or_name_the_entry() {
        assert_eq!(parse_scales("0.5, 1,2").unwrap(), vec![0.5, 1.0, 2.0]);
        for (text, named) in [
            ("1,x", "`x`"),
            ("0", "0"),
            ("2,1", "increase"),
            ("20", "20"),
        ] {
            let e = parse_scales(text).unwrap_err().to_string();
            assert!(
                e.contains(named) && e.contains("--region-of-attraction"),
                "{e}"
            );
        }
    }
}
