//! The written forms of a tethered run: the CSV columns of its series and `loads.json`.

use danaus_lie::Vec3;

use super::{LoadInstant, TetheredRun};
use crate::error::Result;

/// The table of a tethered run's series, as `loads.csv` and the Python package write it.
pub trait LoadsTable {
    /// The CSV columns of [`TetheredRun::series`]: time, then per wing its body-frame
    /// force, moment and power, then the totals in `F_B` and `F_I` (units in the names;
    /// `nd` when non-dimensional).
    fn csv_header(&self) -> Vec<String>;

    /// One CSV row of `s`, in the order of [`Self::csv_header`].
    fn csv_row(&self, s: &LoadInstant) -> Vec<f64>;
}

impl LoadsTable for TetheredRun {
    fn csv_header(&self) -> Vec<String> {
        let nd = self.summary.units != "SI";
        let u = |si: &str| if nd { "nd".to_string() } else { si.to_string() };
        let mut h = vec![format!("t_{}", u("s"))];
        let xyz = ["x", "y", "z"];
        for w in &self.summary.per_wing {
            for a in xyz {
                h.push(format!("f_{}_body_{a}_{}", w.name, u("N")));
            }
            for a in xyz {
                h.push(format!("m_{}_body_{a}_{}", w.name, u("Nm")));
            }
            h.push(format!("power_{}_{}", w.name, u("W")));
        }
        for frame in ["body", "inertial"] {
            for a in xyz {
                h.push(format!("f_{frame}_{a}_{}", u("N")));
            }
        }
        for a in xyz {
            h.push(format!("m_body_{a}_{}", u("Nm")));
        }
        h.push(format!("power_{}", u("W")));
        h
    }

    fn csv_row(&self, s: &LoadInstant) -> Vec<f64> {
        let mut row = vec![s.t];
        let (mut f, mut m, mut p) = (Vec3::zeros(), Vec3::zeros(), 0.0);
        for w in &s.wings {
            row.extend(w.force_body.iter());
            row.extend(w.moment_body.iter());
            row.push(w.power);
            f += w.force_body;
            m += w.moment_body;
            p += w.power;
        }
        row.extend(f.iter());
        row.extend((self.attitude * f).iter());
        row.extend(m.iter());
        row.push(p);
        row
    }
}

/// `loads.json`: the summary, pretty-printed (`danaus loads` and the Python package).
///
/// # Errors
/// [`crate::Error::Invalid`] if a value cannot be written as JSON (a non-finite mean).
pub fn summary_json(run: &TetheredRun) -> Result<String> {
    if !run.series.iter().all(|s| {
        s.wings.iter().all(|w| {
            w.force_body
                .iter()
                .chain(w.moment_body.iter())
                .all(|v| v.is_finite())
                && w.power.is_finite()
        })
    }) {
        return Err(crate::Error::Invalid(format!(
            "scenario {}: the tethered loads are not finite",
            run.summary.scenario
        )));
    }
    serde_json::to_string_pretty(&run.summary)
        .map_err(|e| crate::Error::Invalid(format!("loads.json: {e}")))
}
