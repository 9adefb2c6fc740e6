//! Shards of a sweep: which points a run takes, its CSV result, the parallel run and
//! the merge of shard CSVs.

use super::*;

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
    /// Parameter names, as in the spec (`frequency_hz`; their columns: [`column_of`]).
    pub parameters: Vec<String>,
    /// Output names, as in the spec (`forward_speed`; their columns: [`column_of`]).
    pub outputs: Vec<String>,
    /// `(point index, parameter values, output values)`, by increasing index.
    pub rows: Vec<(usize, Vec<f64>, Vec<f64>)>,
}

impl SweepResult {
    /// The CSV text: a `# danaus sweep, points = N` line, the header
    /// `point_count,<parameter columns>,<output columns>` (names under the
    /// `<quantity>_<unit>` convention, [`column_of`]: `frequency_Hz`,
    /// `abdomen_amplitude_scale_nd`, `forward_speed_mps`, `power_total_W`), one row per
    /// point in point order, the point index `k` as an integer. Numbers are written in
    /// Rust's shortest round-trip form, so the text is deterministic and reads back
    /// exactly.
    pub fn to_csv(&self) -> String {
        let mut s = format!(
            "# danaus sweep, points = {}\n{INDEX_COLUMN}",
            self.total_points
        );
        for c in self.parameters.iter().chain(self.outputs.iter()) {
            s.push(',');
            s.push_str(&column_of(c));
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

    /// Parses [`Self::to_csv`] (column names back to the spec's, [`name_of`]); `name`
    /// identifies the file in errors.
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
        if cols.first() != Some(&INDEX_COLUMN) {
            return Err(err(
                2,
                format!("the header must start with `{INDEX_COLUMN}`"),
            ));
        }
        let np = parameter_count.unwrap_or(0).min(cols.len() - 1);
        let parameters = cols[1..1 + np].iter().map(|c| name_of(c)).collect();
        let outputs = cols[1 + np..].iter().map(|c| name_of(c)).collect();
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
                .map_err(|_| err(line, format!("bad {INDEX_COLUMN} `{}`", f[0])))?;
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
