//! `cargo xtask bench`: runs `cargo bench --workspace` and collects criterion's
//! `target/criterion/**/new/estimates.json` into `target/bench/summary.md` and `.json`,
//! with the measured means set against the project's speed targets ([`TARGETS`]).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{Value, json};

use crate::error::XtaskError;
use crate::workspace_root;

/// One benchmark's estimates (nanoseconds).
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchEstimate {
    /// Criterion's benchmark id (the directory path under `target/criterion`).
    pub id: String,
    /// Mean time per iteration (ns).
    pub mean_ns: f64,
    /// Median time per iteration (ns).
    pub median_ns: f64,
    /// Standard deviation (ns).
    pub std_dev_ns: f64,
}

/// The speed targets (`docs/control.md`, on one core): the criterion id of the bench and
/// the time its mean must stay under (s).
pub const TARGETS: [(&str, f64); 3] = [
    ("control/trim_62_hover", 10.0),
    ("control/trim_62_forward", 10.0),
    ("control/closed_loop_200_wingbeats_62", 1.0),
];

/// One line per speed target: `name: mean = ratio x the target`, or that it was not
/// measured. A ratio below 1 meets the target.
pub fn target_lines(all: &[BenchEstimate]) -> Vec<String> {
    TARGETS
        .iter()
        .map(|&(id, target_s)| {
            let name = id.rsplit('/').next().unwrap_or(id);
            match all.iter().find(|b| b.id == id) {
                Some(b) => {
                    let mean_s = b.mean_ns / 1e9;
                    let ratio = mean_s / target_s;
                    let verdict = if ratio <= 1.0 { "met" } else { "missed" };
                    format!(
                        "{name}: {mean_s:.3} s = {ratio:.2}x the {target_s} s target ({verdict})"
                    )
                }
                None => format!("{name}: not measured (target {target_s} s)"),
            }
        })
        .collect()
}

fn point(v: &Value, key: &str) -> f64 {
    v[key]["point_estimate"].as_f64().unwrap_or(f64::NAN)
}

fn collect(dir: &Path, root: &Path, out: &mut Vec<BenchEstimate>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "new") {
                let est = p.join("estimates.json");
                if let Ok(text) = fs::read_to_string(&est)
                    && let Ok(v) = serde_json::from_str::<Value>(&text)
                {
                    let id = p
                        .parent()
                        .and_then(|q| q.strip_prefix(root).ok())
                        .map(|q| q.display().to_string())
                        .unwrap_or_default();
                    out.push(BenchEstimate {
                        id,
                        mean_ns: point(&v, "mean"),
                        median_ns: point(&v, "median"),
                        std_dev_ns: point(&v, "std_dev"),
                    });
                }
            } else if p.file_name().is_none_or(|n| n != "base" && n != "report") {
                collect(&p, root, out);
            }
        }
    }
}

/// Human-readable duration.
fn human(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} us", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.3} s", ns / 1e9)
    }
}

/// Collects the estimates under `criterion` and writes the summaries into `out`.
///
/// # Errors
/// An output that cannot be written.
pub fn summarise(criterion: &Path, out: &Path) -> Result<Vec<BenchEstimate>, XtaskError> {
    let mut all = Vec::new();
    collect(criterion, criterion, &mut all);
    all.sort_by(|a, b| a.id.cmp(&b.id));
    fs::create_dir_all(out).map_err(|source| XtaskError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let mut md = String::from(
        "# Benchmark summary\n\nCollected from criterion's `new/estimates.json`.\n\n| benchmark | mean | median | std dev | per second |\n|---|---|---|---|---|\n",
    );
    for b in &all {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {:.3e} |\n",
            b.id,
            human(b.mean_ns),
            human(b.median_ns),
            human(b.std_dev_ns),
            1e9 / b.mean_ns
        ));
    }
    let targets = target_lines(&all);
    md.push_str("\n## Speed targets\n\nOne core; a ratio below 1 meets the target.\n\n");
    for line in &targets {
        md.push_str(&format!("- {line}\n"));
    }
    let target_json: Vec<Value> = TARGETS
        .iter()
        .map(|&(id, target_s)| {
            let mean_s = all.iter().find(|b| b.id == id).map(|b| b.mean_ns / 1e9);
            json!({
                "id": id,
                "target_s": target_s,
                "mean_s": mean_s,
                "ratio": mean_s.map(|m| m / target_s),
            })
        })
        .collect();
    let json = json!({ "benchmarks": all, "targets": target_json });
    write(&out.join("summary.md"), &md)?;
    write(
        &out.join("summary.json"),
        &serde_json::to_string_pretty(&json)?,
    )?;
    print!("{md}");
    Ok(all)
}

fn write(path: &PathBuf, text: &str) -> Result<(), XtaskError> {
    let io = |source| XtaskError::Io {
        path: path.clone(),
        source,
    };
    let tmp = path.with_extension("partial");
    fs::write(&tmp, text).map_err(io)?;
    fs::rename(&tmp, path).map_err(io)
}

/// Runs the benches (unless `collect_only`) and summarises them.
///
/// # Errors
/// `cargo bench` cannot be run or fails; a summary cannot be written.
pub fn run(args: &[String], collect_only: bool) -> Result<bool, XtaskError> {
    let root = workspace_root();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    if !collect_only {
        let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        cmd.current_dir(&root).args(["bench", "--workspace"]);
        if !args.is_empty() {
            cmd.arg("--").args(args);
        }
        let status = cmd
            .status()
            .map_err(|e| XtaskError::Bench(format!("cannot run cargo bench: {e}")))?;
        if !status.success() {
            return Err(XtaskError::Bench(format!("cargo bench failed: {status}")));
        }
    }
    let all = summarise(
        &target.join("criterion"),
        &root.join("target").join("bench"),
    )?;
    println!(
        "{} benchmarks summarised in target/bench/summary.md",
        all.len()
    );
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collects_estimates_from_a_criterion_tree() {
        let dir = std::env::temp_dir().join(format!("xtask-bench-{}", std::process::id()));
        let new = dir.join("group").join("case").join("new");
        fs::create_dir_all(&new).unwrap();
        fs::create_dir_all(dir.join("group").join("case").join("base")).unwrap();
        let est = json!({"mean": {"point_estimate": 2000.0}, "median": {"point_estimate": 1900.0},
                         "std_dev": {"point_estimate": 10.0}});
        fs::write(new.join("estimates.json"), est.to_string()).unwrap();
        fs::write(dir.join("group/case/base/estimates.json"), est.to_string()).unwrap();
        let out = dir.join("out");
        let all = summarise(&dir, &out).unwrap();
        assert_eq!(all.len(), 1);
        assert_eq!(all[0].id, "group/case");
        assert_eq!(all[0].mean_ns, 2000.0);
        let md = fs::read_to_string(out.join("summary.md")).unwrap();
        assert!(md.contains("| group/case | 2.00 us |"));
        assert!(md.contains("closed_loop_200_wingbeats_62: not measured (target 1 s)"));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn target_ratios_are_mean_over_target() {
        let est = |id: &str, mean_ns: f64| BenchEstimate {
            id: id.to_string(),
            mean_ns,
            median_ns: mean_ns,
            std_dev_ns: 0.0,
        };
        let all = [
            est("control/closed_loop_200_wingbeats_62", 0.83e9),
            est("control/trim_62_hover", 12.5e9),
        ];
        let lines = target_lines(&all);
        assert_eq!(lines.len(), TARGETS.len());
        assert!(lines.contains(
            &"closed_loop_200_wingbeats_62: 0.830 s = 0.83x the 1 s target (met)".to_string()
        ));
        assert!(
            lines.contains(&"trim_62_hover: 12.500 s = 1.25x the 10 s target (missed)".to_string())
        );
        assert!(lines.contains(&"trim_62_forward: not measured (target 10 s)".to_string()));
    }
}
