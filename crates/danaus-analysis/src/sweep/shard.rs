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
    /// [`SweepSpec::spec_hash`] of the sweep the rows belong to (`None`: unknown, e.g. a
    /// file written before the hash was carried; [`merge_shards`] refuses such a shard).
    pub spec_hash: Option<String>,
}

/// The first line of a sweep file: `# danaus sweep, points = N, spec = HASH`.
const FIRST_LINE: &str = "# danaus sweep, points = ";
/// The spec hash's part of the first line.
const SPEC_PART: &str = ", spec = ";

impl SweepResult {
    /// The CSV text: a `# danaus sweep, points = N, spec = HASH` line ([`SweepSpec::spec_hash`],
    /// omitted when unknown), the header
    /// `point_count,<parameter columns>,<output columns>` (names under the
    /// `<quantity>_<unit>` convention, [`column_of`]: `frequency_Hz`,
    /// `abdomen_amplitude_scale_nd`, `forward_speed_mps`, `power_total_W`), one row per
    /// point in point order, the point index `k` as an integer. Numbers are written in
    /// Rust's shortest round-trip form, so the text is deterministic and reads back
    /// exactly.
    pub fn to_csv(&self) -> String {
        let mut s = format!("{FIRST_LINE}{}", self.total_points);
        if let Some(h) = &self.spec_hash {
            s.push_str(SPEC_PART);
            s.push_str(h);
        }
        s.push('\n');
        s.push_str(INDEX_COLUMN);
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
    /// A malformed line (named by number), a non-finite cell (`NaN`, `inf`: the writer
    /// never writes one, so the file was edited or is not a sweep's).
    pub fn from_csv(text: &str, name: &str, parameter_count: Option<usize>) -> Result<Self> {
        let err = |line: usize, message: String| AnalysisError::Shard {
            file: name.to_string(),
            line,
            message,
        };
        let mut lines = text.lines();
        let first = lines.next().ok_or_else(|| err(0, "empty file".into()))?;
        let bad_first = || {
            err(
                1,
                format!("expected `{FIRST_LINE}N{SPEC_PART}HASH`, got `{first}`"),
            )
        };
        let rest = first.strip_prefix(FIRST_LINE).ok_or_else(bad_first)?;
        let (count, spec_hash) = match rest.split_once(SPEC_PART) {
            Some((n, h)) => {
                let h = h.trim();
                if h.len() != 16 || !h.bytes().all(|b| b.is_ascii_hexdigit()) {
                    return Err(bad_first());
                }
                (n, Some(h.to_string()))
            }
            None => (rest, None),
        };
        let total_points: usize = count.trim().parse().map_err(|_| bad_first())?;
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
                .enumerate()
                .map(|(c, v)| match v.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(x),
                    Ok(_) => Err(err(
                        line,
                        format!("column {}: `{v}` is not a finite number", cols[1 + c]),
                    )),
                    Err(_) => Err(err(line, format!("bad number `{v}`"))),
                })
                .collect::<Result<_>>()?;
            rows.push((k, vals[..np].to_vec(), vals[np..].to_vec()));
        }
        Ok(Self {
            total_points,
            parameters,
            outputs,
            rows,
            spec_hash,
        })
    }
}

/// Runs the points of `spec` that belong to `shard` with `evaluator`, in parallel
/// (rayon); `progress(done, total)` is called after each point (from worker threads).
///
/// Only the shard's points are built ([`SweepSpec::shard_points`]).
///
/// # Errors
/// An invalid spec, a failing point (named with its parameters), a missing or non-finite
/// output (a sweep file never holds a non-finite cell).
pub fn run_sweep(
    spec: &SweepSpec,
    shard: Shard,
    evaluator: &dyn SweepEvaluator,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult> {
    let mine = spec.shard_points(shard)?;
    let names: Vec<&str> = spec.parameters.iter().map(|p| p.name.as_str()).collect();
    let done = AtomicUsize::new(0);
    let total = mine.len();
    let rows: Vec<(usize, Vec<f64>, Vec<f64>)> = mine
        .into_par_iter()
        .map(|(k, values)| {
            let params: Vec<(String, f64)> = names
                .iter()
                .map(|n| n.to_string())
                .zip(values.iter().copied())
                .collect();
            let params = &params;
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
                    let why = match out.iter().find(|(n, _)| n == name) {
                        Some((_, v)) if v.is_finite() => return Ok(*v),
                        Some((_, v)) => format!("the evaluator gave `{name}` = {v}, not finite"),
                        None => format!("the evaluator gave no output `{name}`"),
                    };
                    Err(AnalysisError::SweepPoint {
                        index: k,
                        params: describe(),
                        source: Box::new(AnalysisError::invalid("outputs", why)),
                    })
                })
                .collect::<Result<Vec<f64>>>()?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok((k, params.iter().map(|(_, v)| *v).collect(), values))
        })
        .collect::<Result<_>>()?;
    Ok(SweepResult {
        total_points: spec.total_points(),
        parameters: spec.parameters.iter().map(|p| p.name.clone()).collect(),
        outputs: spec.outputs.clone(),
        rows,
        spec_hash: Some(spec.spec_hash()),
    })
}

/// Joins shard CSVs `(name, text)` into the CSV of the whole sweep: the same spec hash
/// ([`SweepSpec::spec_hash`]), header and point count in all, no index twice, every index
/// `0..N` present, every cell finite; rows in point order. The result equals the single
/// run's [`SweepResult::to_csv`] byte for byte.
///
/// # Errors
/// [`AnalysisError::Shard`] naming the file and line: a malformed shard, a shard without
/// a spec hash or of another spec, a different header or count, a non-finite cell,
/// duplicates, missing points.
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
    let mut first_hash = None;
    for (name, text) in shards {
        let parsed = SweepResult::from_csv(text, name, None)?;
        let Some(hash) = parsed.spec_hash else {
            return Err(AnalysisError::Shard {
                file: name.clone(),
                line: 1,
                message: "no spec hash on the first line (a shard written before shards \
                          carried one): rerun it"
                    .into(),
            });
        };
        let first = first_hash.get_or_insert_with(|| hash.clone());
        if *first != hash {
            return Err(AnalysisError::Shard {
                file: name.clone(),
                line: 1,
                message: format!(
                    "a shard of another sweep (spec hash {hash}, {first_name} has {first})"
                ),
            });
        }
        if head(text) != reference {
            return Err(AnalysisError::Shard {
                file: name.clone(),
                line: 1,
                message: format!("header differs from {first_name}"),
            });
        }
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
