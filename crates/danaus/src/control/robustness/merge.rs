//! The shards of a region of attraction (`danaus fly --monte-carlo N
//! --region-of-attraction S --shard I/N`) read back and added up into the unsharded
//! result (`danaus fly-merge`), byte for byte.

use danaus_analysis::sweep::Shard;

use super::{RegionOfAttraction, RegionRow};
use crate::error::{Error, Result};

/// The file stem of a region of attraction: `region_of_attraction`, or
/// `region_of_attraction-shard-I-of-N`.
pub fn region_stem(shard: Shard) -> String {
    if shard.count == 1 {
        "region_of_attraction".into()
    } else {
        format!(
            "region_of_attraction-shard-{}-of-{}",
            shard.index, shard.count
        )
    }
}

impl RegionOfAttraction {
    /// Reads `region_of_attraction.json` (or a shard's); `name` names the file in errors.
    /// Every row must be the row of its counts ([`RegionRow::of`]: rate and interval),
    /// so a file edited by hand is refused rather than merged.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the file: malformed JSON, a shard index not below its
    /// count, a row whose rate or interval is not that of its counts.
    pub fn parse(name: &str, json: &str) -> Result<Self> {
        let bad = |m: String| Error::Invalid(format!("{name}: {m}"));
        let roa: Self = serde_json::from_str(json).map_err(|e| bad(e.to_string()))?;
        if roa.shard_index >= roa.shard_count {
            return Err(bad(format!(
                "shard {}/{} is not a shard",
                roa.shard_index, roa.shard_count
            )));
        }
        for (i, r) in roa.rows.iter().enumerate() {
            if *r != RegionRow::of(r.scale, r.runs, r.successes) || r.successes > r.runs {
                return Err(bad(format!(
                    "row {} (scale {}): the rate or interval is not that of {} successes in \
                     {} runs",
                    i + 1,
                    r.scale,
                    r.successes,
                    r.runs
                )));
            }
        }
        Ok(roa)
    }
}

/// Adds the shards `0..N` of one region of attraction up into the unsharded one: the
/// same settings, mismatch and scales, every shard exactly once.
///
/// # Errors
/// [`Error::Invalid`] naming the shard that differs, is given twice or is missing.
pub fn merge_regions(shards: &[(String, RegionOfAttraction)]) -> Result<RegionOfAttraction> {
    let Some((_, first)) = shards.first() else {
        return Err(Error::Invalid("fly-merge: no shards".into()));
    };
    let count = first.shard_count;
    let scales: Vec<f64> = first.rows.iter().map(|r| r.scale).collect();
    let mut seen = vec![false; count];
    let mut counts = vec![(0usize, 0usize); scales.len()];
    for (name, roa) in shards {
        let same_scales = roa.rows.iter().map(|r| r.scale).eq(scales.iter().copied());
        if roa.settings != first.settings
            || roa.mismatch != first.mismatch
            || roa.shard_count != count
            || !same_scales
        {
            return Err(Error::Invalid(format!(
                "fly-merge: {name} is another region of attraction (settings, mismatch, \
                 scales or shard count differ from the first shard's)"
            )));
        }
        if std::mem::replace(&mut seen[roa.shard_index], true) {
            return Err(Error::Invalid(format!(
                "fly-merge: {name}: shard {}/{count} is given twice",
                roa.shard_index
            )));
        }
        for (c, r) in counts.iter_mut().zip(&roa.rows) {
            c.0 += r.runs;
            c.1 += r.successes;
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(Error::Invalid(format!(
            "fly-merge: shard {missing}/{count} of the region of attraction is missing"
        )));
    }
    Ok(RegionOfAttraction {
        settings: first.settings.clone(),
        mismatch: first.mismatch,
        shard_index: 0,
        shard_count: 1,
        rows: scales
            .iter()
            .zip(counts)
            .map(|(s, (runs, successes))| RegionRow::of(*s, runs, successes))
            .collect(),
    })
}
