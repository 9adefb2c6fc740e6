//! Plain-text tables for the terminal: the morphology beside Table 1, run summaries.

use std::fmt::Write as _;

use danaus_morphology::{Insect, table1_comparison};

use crate::scenario::Scenario;
use crate::trajectory::Trajectory;

/// Formats a number in engineering-friendly scientific notation (5 significant digits).
pub fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-2..1e4).contains(&x.abs()) {
        format!("{x:.5}")
    } else {
        format!("{x:.4e}")
    }
}

/// [`sci`] of an optional value, `-` when absent.
pub fn opt(x: Option<f64>) -> String {
    x.map(sci).unwrap_or_else(|| "-".into())
}

/// A simple left/right aligned text table.
#[derive(Debug, Clone, Default)]
pub struct TextTable {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl TextTable {
    /// A table with the given column headings.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (missing cells are left empty).
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(cells.into_iter().map(Into::into).collect());
    }

    /// The table as aligned text; the first column is left-aligned, the rest right-aligned.
    pub fn render(&self) -> String {
        let n = self.header.len();
        let mut width = vec![0usize; n];
        for r in std::iter::once(&self.header).chain(&self.rows) {
            for (i, c) in r.iter().enumerate().take(n) {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let mut out = String::new();
        let line = |out: &mut String, r: &[String]| {
            for (i, w) in width.iter().enumerate() {
                let c = r.get(i).map(String::as_str).unwrap_or("");
                if i == 0 {
                    let _ = write!(out, "{c:<w$}");
                } else {
                    let _ = write!(out, "  {c:>w$}");
                }
            }
            out.push('\n');
        };
        line(&mut out, &self.header);
        let total: usize = width.iter().sum::<usize>() + 2 * n.saturating_sub(1);
        out.push_str(&"-".repeat(total));
        out.push('\n');
        for r in &self.rows {
            line(&mut out, r);
        }
        out
    }

    /// The table as a GitHub-flavoured Markdown table.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "| {} |", self.header.join(" | "));
        let _ = writeln!(
            out,
            "|{}|",
            self.header
                .iter()
                .map(|_| "---")
                .collect::<Vec<_>>()
                .join("|")
        );
        for r in &self.rows {
            let _ = writeln!(out, "| {} |", r.join(" | "));
        }
        out
    }
}

/// Whether `insect` is the paper's Monarch: the embedded one, or one whose values equal it
/// (any name, either wing mass-centre choice), so that the comparison with Table 1 means
/// something.
pub fn is_monarch(insect: &Insect) -> bool {
    let mut spec = insect.to_spec();
    let monarch = Insect::monarch().to_spec();
    spec.name.clone_from(&monarch.name);
    spec.wing.mass_centre = monarch.wing.mass_centre;
    spec == monarch
}

/// The section III.A parameters (eqs. 10-17, `WingPlanform::parameters`), the mass, hinge
/// and thin-plate mass centre (section V.A) of every wing pair (`Insect::wing_pairs`), one
/// column per pair named as the pair.
pub fn wing_pairs_table(insect: &Insect) -> String {
    let pairs = insect.wing_pairs();
    let params: Vec<_> = pairs.iter().map(|p| p.planform.parameters()).collect();
    let mut header = vec!["quantity".to_string(), "symbol".into(), "unit".into()];
    header.extend(pairs.iter().map(|p| p.name.clone()));
    let mut t = TextTable::new(header);
    let mut add = |name: &str, sym: &str, unit: &str, v: &dyn Fn(usize) -> f64| {
        let mut r = vec![name.to_string(), sym.to_string(), unit.to_string()];
        r.extend((0..pairs.len()).map(|k| sci(v(k))));
        t.row(r);
    };
    add("wing mass (each)", "m_R", "kg", &|k| pairs[k].right.mass);
    add("hinge x", "mu_Rx", "m", &|k| pairs[k].right.joint.x);
    add("hinge y", "mu_Ry", "m", &|k| pairs[k].right.joint.y);
    add("hinge z", "mu_Rz", "m", &|k| pairs[k].right.joint.z);
    add("span (10)", "l", "m", &|k| params[k].span);
    add("area (10)", "S", "m^2", &|k| params[k].area);
    add("aspect ratio (11)", "AR", "", &|k| params[k].aspect_ratio);
    add("mean chord (12)", "c_bar", "m", &|k| params[k].mean_chord);
    add("area moment 1 (14)", "S_1", "m^3", &|k| {
        params[k].area_moments[0]
    });
    add("area moment 2 (14)", "S_2", "m^4", &|k| {
        params[k].area_moments[1]
    });
    add("area moment 3 (14)", "S_3", "m^5", &|k| {
        params[k].area_moments[2]
    });
    add("radius 1 (15)", "r~_1", "", &|k| params[k].r[0]);
    add("radius 2 (15)", "r~_2", "", &|k| params[k].r[1]);
    add("radius 3 (15)", "r~_3", "", &|k| params[k].r[2]);
    add("virtual mass (16)", "v~", "", &|k| params[k].virtual_mass);
    add("virtual radius 1 (17)", "r~_1(v)", "", &|k| {
        params[k].r_virtual[0]
    });
    add("virtual radius 2 (17)", "r~_2(v)", "", &|k| {
        params[k].r_virtual[1]
    });
    add("centre of pressure S_3/S_2", "r_cp", "m", &|k| {
        params[k].centre_of_pressure
    });
    add("Table 1's r_cp, l r~_3/r~_2", "r_cp,T1", "m", &|k| {
        params[k].paper_centre_of_pressure
    });
    add("wing mass centre x (43)", "nu_Rx", "m", &|k| {
        pairs[k].right.centre_of_mass.x
    });
    add("wing mass centre y (43)", "nu_Ry", "m", &|k| {
        pairs[k].right.centre_of_mass.y
    });
    t.render()
}

/// The `danaus morphology` report: for the Monarch ([`is_monarch`]) its derived parameters
/// beside the paper's Table 1 (danaus-morphology's `table1_comparison`), for any other
/// species a line saying it is not compared; then every wing pair ([`wing_pairs_table`]),
/// the mass model the dynamics uses (the first pair) and the total mass of the insect
/// (`Insect::total_mass`, every wing).
pub fn morphology_table(insect: &Insect) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "Morphology of {}\n", insect.name);
    if is_monarch(insect) {
        out.push_str(&table1_table(insect));
    } else {
        out.push_str(
            "Not compared with the paper's Table 1: it describes the Monarch, and this \
             species is not the Monarch.\n\n",
        );
    }
    let _ = writeln!(
        out,
        "Wing pairs ({}; the dynamics uses the first)\n",
        insect.wing_pair_count()
    );
    out.push_str(&wing_pairs_table(insect));
    out.push('\n');
    out.push_str(&mass_model_table(insect));
    out
}

/// Table 1's rows beside Danaus's values (`table1_comparison`), as text.
fn table1_table(insect: &Insect) -> String {
    let mut out = String::new();
    let rows = table1_comparison(insect);
    let mut t = TextTable::new([
        "quantity",
        "symbol",
        "unit",
        "Danaus",
        "Table 1",
        "expected",
        "rel. diff",
        "note",
    ]);
    for r in &rows {
        t.row([
            r.name.to_string(),
            r.symbol.to_string(),
            r.unit.to_string(),
            opt(r.danaus),
            opt(r.table1),
            opt(r.expected),
            r.relative_difference
                .map(|d| format!("{d:+.2e}"))
                .unwrap_or_else(|| "-".into()),
            r.note.to_string(),
        ]);
    }
    out.push_str("Derived parameters beside the paper's Table 1\n\n");
    out.push_str(&t.render());
    out.push('\n');
    out
}

/// The mass model of the equations of motion (section V.A, first wing pair) and the
/// insect's total mass.
fn mass_model_table(insect: &Insect) -> String {
    let mut out = String::new();
    let mm = insect.mass_model();
    let mut t = TextTable::new(["quantity", "symbol", "unit", "value"]);
    let mut add = |name: &str, sym: &str, unit: &str, v: f64| {
        t.row([name.to_string(), sym.to_string(), unit.to_string(), sci(v)]);
    };
    add("thorax mass", "m_B", "kg", mm.thorax_mass);
    add("abdomen mass", "m_A", "kg", mm.abdomen.mass);
    add("mass of the model (eq. 50)", "m", "kg", mm.total_mass());
    add("total mass, every wing", "m_tot", "kg", insect.total_mass());
    add("thorax length", "h_B", "m", insect.thorax_length());
    add("thorax width", "w_B", "m", insect.thorax_width());
    add("abdomen length", "h_A", "m", insect.abdomen_length());
    add("abdomen width", "w_A", "m", insect.abdomen_width());
    add("J_B xx", "J_Bxx", "kg m^2", mm.thorax_inertia[(0, 0)]);
    add("J_B yy", "J_Byy", "kg m^2", mm.thorax_inertia[(1, 1)]);
    add(
        "J_A yy (about joint)",
        "J_Ayy",
        "kg m^2",
        mm.abdomen.inertia[(1, 1)],
    );
    add(
        "J_R xx (about root)",
        "J_Rxx",
        "kg m^2",
        mm.right_wing.inertia[(0, 0)],
    );
    add("J_R xy", "J_Rxy", "kg m^2", mm.right_wing.inertia[(0, 1)]);
    add("J_R yy", "J_Ryy", "kg m^2", mm.right_wing.inertia[(1, 1)]);
    add("J_R zz", "J_Rzz", "kg m^2", mm.right_wing.inertia[(2, 2)]);
    add("gravity", "g", "m/s^2", mm.gravity);
    add("air density", "rho", "kg/m^3", insect.air_density);
    out.push_str(
        "Mass model used by the dynamics (the first wing pair; its J_R about the hinge)\n\n",
    );
    out.push_str(&t.render());
    out
}

/// The summary of a run: what `danaus simulate` prints, as text ([`run_summary`]) or,
/// with `--json`, as this struct serialised.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    /// The scenario's name.
    pub scenario: String,
    /// The aerodynamic profile (`paper`, `as-run`, `extended`).
    pub aero_profile: String,
    /// The model, kebab-case (`prescribed-thorax`, ...).
    pub model: String,
    /// Its equation in the paper, e.g. `(63)`.
    pub equation: String,
    /// Simulated span (s).
    pub duration_s: f64,
    /// Wingbeat frequency `f` (Hz).
    pub frequency_hz: f64,
    /// Mean forward speed (m/s), [`crate::FlightSummary`].
    pub forward_speed_mps: f64,
    /// Mean climb rate (m/s).
    pub climb_rate_mps: f64,
    /// Mean aerodynamic power of both wings over the samples (W).
    pub mean_aero_power_w: f64,
    /// Mean joint power of eq. (61) over the samples (W).
    pub mean_joint_power_w: f64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Accepted integrator steps.
    pub accepted_steps: usize,
    /// Rejected integrator steps.
    pub rejected_steps: usize,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
}

impl RunSummary {
    /// The summary of `trajectory`, a run of `scenario`.
    pub fn new(scenario: &Scenario, trajectory: &Trajectory) -> Self {
        let s = trajectory.summary();
        let n = trajectory.samples.len().max(1) as f64;
        let mean =
            |f: &dyn Fn(&crate::Sample) -> f64| trajectory.samples.iter().map(f).sum::<f64>() / n;
        RunSummary {
            scenario: scenario.display_name().to_string(),
            aero_profile: scenario.dynamics.aero.profile.name().to_string(),
            model: trajectory.model.name().to_string(),
            equation: trajectory.model.equation().to_string(),
            duration_s: s.duration,
            frequency_hz: trajectory.frequency,
            forward_speed_mps: s.forward_speed,
            climb_rate_mps: s.climb_rate,
            mean_aero_power_w: mean(&|s| s.right_aero_power + s.left_aero_power),
            mean_joint_power_w: mean(&|s| s.joint_power.iter().sum::<f64>()),
            rhs_evaluations: trajectory.stats.rhs_evaluations,
            accepted_steps: trajectory.stats.accepted_steps,
            rejected_steps: trajectory.stats.rejected_steps,
            wall_time_s: trajectory.wall_time,
        }
    }

    /// The summary as an aligned text table.
    pub fn render(&self) -> String {
        let mut t = TextTable::new(["quantity", "value"]);
        t.row(["scenario".to_string(), self.scenario.clone()]);
        t.row(["aero profile".to_string(), self.aero_profile.clone()]);
        t.row([
            "model".to_string(),
            format!("{} {}", self.model, self.equation),
        ]);
        t.row([
            "simulated".to_string(),
            format!(
                "{:.4} s ({:.2} wingbeats at {:.4} Hz)",
                self.duration_s,
                self.duration_s * self.frequency_hz,
                self.frequency_hz
            ),
        ]);
        t.row([
            "mean forward speed".to_string(),
            format!("{:.4} m/s", self.forward_speed_mps),
        ]);
        t.row([
            "mean climb rate".to_string(),
            format!("{:.4} m/s", self.climb_rate_mps),
        ]);
        t.row([
            "mean aerodynamic power (both wings)".to_string(),
            format!("{:.4e} W", self.mean_aero_power_w),
        ]);
        t.row([
            "mean joint power (eq. 61)".to_string(),
            format!("{:.4e} W", self.mean_joint_power_w),
        ]);
        t.row([
            "RHS evaluations".to_string(),
            self.rhs_evaluations.to_string(),
        ]);
        t.row([
            "steps (accepted/rejected)".to_string(),
            format!("{}/{}", self.accepted_steps, self.rejected_steps),
        ]);
        t.row([
            "wall time".to_string(),
            format!("{:.3} s", self.wall_time_s),
        ]);
        t.render()
    }
}

/// The summary printed after a run: mean forward speed, climb rate, work and wall time
/// ([`RunSummary::render`]).
pub fn run_summary(scenario: &Scenario, trajectory: &Trajectory) -> String {
    RunSummary::new(scenario, trajectory).render()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_aligns_columns() {
        let mut t = TextTable::new(["a", "bb"]);
        t.row(["xxx", "1"]);
        let s = t.render();
        let lines: Vec<_> = s.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0].len(), lines[2].len());
    }

    #[test]
    fn morphology_table_names_the_monarch_mass() {
        let s = morphology_table(&Insect::monarch());
        assert!(s.contains("total mass"));
        assert!(s.contains("m_B"));
    }
}
