//! Outputs: the per-frame table (CSV), a VICON-layout CSV writer for (synthetic) trials and
//! the summary table. Files are written to a temporary sibling and renamed, so a failure
//! never leaves half a file.

use std::fmt::Write as _;
use std::path::Path;

use crate::kinematics_fit::KinematicsFit;
use crate::pipeline::ProcessedTrial;
use crate::{Mat3, MocapError, Result, Trial};

/// The trial in the VICON Trajectories CSV layout (millimetres, 6 decimals, gaps empty),
/// which [`crate::parse_vicon_csv`] reads back.
pub fn write_vicon_csv(trial: &Trial) -> String {
    let n = trial.markers.len();
    let mut s = String::new();
    let pad = |s: &mut String, k: usize| s.push_str(&",".repeat(k));
    s.push_str("Trajectories");
    pad(&mut s, 1 + 3 * n);
    s.push_str("\r\n");
    let _ = write!(s, "{},Hz", trial.rate);
    pad(&mut s, 3 * n);
    s.push_str("\r\n,");
    for m in &trial.markers {
        match &trial.subject {
            Some(subject) => {
                let _ = write!(s, ",{subject}:{m},,");
            }
            None => {
                let _ = write!(s, ",{m},,");
            }
        }
    }
    s.push_str("\r\nFrame,Sub Frame");
    for _ in 0..n {
        s.push_str(",X,Y,Z");
    }
    s.push_str("\r\n,");
    for _ in 0..3 * n {
        s.push_str(",mm");
    }
    s.push_str("\r\n");
    for k in 0..trial.n_frames() {
        let _ = write!(s, "{},0", trial.frame_number(k));
        for column in &trial.positions {
            match column[k] {
                Some(p) => {
                    let _ = write!(s, ",{:.6},{:.6},{:.6}", p.x * 1e3, p.y * 1e3, p.z * 1e3);
                }
                None => s.push_str(",,,"),
            }
        }
        s.push_str("\r\n");
    }
    s
}

fn matrix_cells(s: &mut String, m: &Mat3) {
    for i in 0..3 {
        for j in 0..3 {
            let _ = write!(s, ",{:.12e}", m[(i, j)]);
        }
    }
}

/// The columns of [`frames_csv`], in order (61 names). They follow the facade's CSV
/// convention `<quantity>_<unit>` (the unit is the last `_` token: count, s, m, nd, deg,
/// mps, mps2, N), documented in `docs/outputs.md`.
pub fn frame_columns() -> Vec<String> {
    let mut c: Vec<String> = ["frame_count", "t_s", "x_m", "y_m", "z_m"]
        .map(String::from)
        .to_vec();
    for name in ["r", "q_r", "q_l", "q_a"] {
        for i in 1..=3 {
            for j in 1..=3 {
                c.push(format!("{name}_{i}{j}_nd"));
            }
        }
    }
    for wing in ["r", "l", "mean"] {
        for a in ["phi", "theta", "psi"] {
            c.push(format!("{a}_{wing}_deg"));
        }
    }
    c.extend(
        [
            "theta_b_deg",
            "theta_a_deg",
            "vx_mps",
            "vy_mps",
            "vz_mps",
            "ax_mps2",
            "ay_mps2",
            "az_mps2",
            "fx_N",
            "fy_N",
            "fz_N",
        ]
        .map(String::from),
    );
    c
}

/// The per-frame table as CSV: frame, time, `x`, `R`, `Q_R`, `Q_L` (after the yaw
/// correction, as the angles use them), `Q_A` (row-major, `_ij` suffixes), the wing angles
/// of each wing and their mean, `theta_B`, `theta_A` (degrees), velocity, acceleration and
/// the measured force (empty without a mass). SI units otherwise.
pub fn frames_csv(trial: &ProcessedTrial) -> String {
    let mut s = frame_columns().join(",");
    s.push('\n');
    for f in &trial.frames {
        let _ = write!(
            s,
            "{},{:.6},{:.9e},{:.9e},{:.9e}",
            f.frame, f.time, f.x.x, f.x.y, f.x.z
        );
        for m in [&f.r, &f.q_r, &f.q_l, &f.q_a] {
            matrix_cells(&mut s, m);
        }
        for a in [f.right, f.left, f.mean] {
            let _ = write!(
                s,
                ",{:.9},{:.9},{:.9}",
                a.phi.to_degrees(),
                a.theta.to_degrees(),
                a.psi.to_degrees()
            );
        }
        let _ = write!(
            s,
            ",{:.9},{:.9}",
            f.theta_b.to_degrees(),
            f.theta_a.to_degrees()
        );
        for v in [&f.velocity, &f.acceleration] {
            let _ = write!(s, ",{:.9e},{:.9e},{:.9e}", v.x, v.y, v.z);
        }
        match f.force {
            Some(force) => {
                let _ = write!(s, ",{:.9e},{:.9e},{:.9e}", force.x, force.y, force.z);
            }
            None => s.push_str(",,,"),
        }
        s.push('\n');
    }
    s
}

/// Writes `text` to `path` through a temporary sibling and a rename.
///
/// # Errors
/// [`MocapError::Output`] naming the path when writing or renaming fails (the target
/// is then untouched).
pub fn write_atomically(path: &Path, text: &str) -> Result<()> {
    let err = |e: std::io::Error| MocapError::Output {
        what: path.display().to_string(),
        reason: e.to_string(),
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text).map_err(err)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}

/// A plain-text summary: stroke plane, gaps, frequency and every fitted series.
pub fn summary_table(trial: &ProcessedTrial, fit: Option<&KinematicsFit>) -> String {
    let sp = &trial.stroke_plane;
    let mut s = String::new();
    let _ = writeln!(s, "trial                  {}", trial.source);
    let _ = writeln!(
        s,
        "frames                 {} ({} .. {}) at {} Hz",
        trial.frames.len(),
        trial.frames.first().map_or(0, |f| f.frame),
        trial.frames.last().map_or(0, |f| f.frame),
        trial.rate
    );
    let _ = writeln!(
        s,
        "stroke-plane normal    [{:.4}, {:.4}, {:.4}] (F_B, before the yaw correction)",
        sp.normal.x, sp.normal.y, sp.normal.z
    );
    let _ = writeln!(
        s,
        "yaw offset             {:.3} deg",
        sp.yaw_offset.to_degrees()
    );
    let _ = writeln!(s, "stroke-plane angle     {:.3} deg", sp.beta.to_degrees());
    if trial.angle_beta != sp.beta {
        let _ = writeln!(
            s,
            "angles extracted at    {:.3} deg (the authors' first-fit beta)",
            trial.angle_beta.to_degrees()
        );
    }
    let warnings = trial
        .warnings
        .iter()
        .chain(fit.iter().flat_map(|f| &f.warnings));
    for w in warnings {
        let _ = writeln!(s, "warning                {w}");
    }
    let filled = trial.gaps.gaps.iter().filter(|g| g.filled).count();
    let _ = writeln!(
        s,
        "gaps                   {filled} filled, {} left",
        trial.gaps.gaps.len() - filled
    );
    for g in trial.gaps.unfilled() {
        let _ = writeln!(
            s,
            "  unfilled             {} frames {}..={}",
            g.marker, g.first_frame, g.last_frame
        );
    }
    if let Some(fit) = fit {
        let _ = writeln!(
            s,
            "frequency              {:.4} Hz (periodogram {:.3} Hz)",
            fit.frequency, fit.periodogram_frequency
        );
        let _ = writeln!(
            s,
            "{:<15} {:>9} {:>4} {:>10} {:>8} {:>9}  AN / BN (deg)",
            "series", "own f Hz", "N", "A0 deg", "R^2", "rms deg"
        );
        for (x, own) in fit.fits().iter().zip(fit.own_frequency) {
            let an: Vec<String> = x.series.an.iter().map(|v| format!("{v:.4}")).collect();
            let bn: Vec<String> = x.series.bn.iter().map(|v| format!("{v:.4}")).collect();
            let _ = writeln!(
                s,
                "{:<15} {:>9.4} {:>4} {:>10.4} {:>8.4} {:>9.4}  [{}] / [{}]",
                x.name,
                own,
                x.series.order(),
                x.series.a0,
                x.r_squared,
                x.rms_residual,
                an.join(", "),
                bn.join(", ")
            );
        }
    }
    s
}
