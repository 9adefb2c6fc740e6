//! The column names of `sweep.csv`, under the facade's CSV convention `<quantity>_<unit>`
//! (the unit is the last `_`-separated token: `deg`, `Hz`, `mps`, `W`, `nd` for a
//! dimensionless real, `count` for an integer index). The sweep spec keeps its own short
//! names (`frequency_hz`, `phi.amplitude_scale`, `forward_speed`); this table is the one
//! place that maps them to columns and back.

use danaus_kinematics::Angle;

/// The first column: the point's index `k`, an integer.
pub const INDEX_COLUMN: &str = "point_count";

/// Built-in parameter and output names and their columns.
const COLUMNS: [(&str, &str); 11] = [
    ("abdomen_amplitude_scale", "abdomen_amplitude_scale_nd"),
    ("abdomen_phase_deg", "abdomen_phase_deg"),
    ("stroke_plane_deg", "stroke_plane_deg"),
    ("frequency_hz", "frequency_Hz"),
    ("wing_mass_scale", "wing_mass_scale_nd"),
    ("forward_speed", "forward_speed_mps"),
    ("climb_rate", "climb_rate_mps"),
    ("power_right", "power_right_W"),
    ("power_left", "power_left_W"),
    ("power_abdomen", "power_abdomen_W"),
    ("power_total", "power_total_W"),
];

/// The per-angle parameter forms `<angle>.<what>` and their column suffixes.
const ANGLE_FORMS: [(&str, &str); 2] = [
    ("amplitude_scale", "_amplitude_scale_nd"),
    ("phase_deg", "_phase_deg"),
];

/// The `sweep.csv` column of a spec's parameter or output `name`: the table above, the
/// angle forms with `.` replaced by `_` (`right.phi.amplitude_scale` ->
/// `right_phi_amplitude_scale_nd`, `phi.phase_deg` -> `phi_phase_deg`), and any other name
/// (an evaluator's own output, which names its unit itself) unchanged.
pub fn column_of(name: &str) -> String {
    if let Some((_, c)) = COLUMNS.iter().find(|(n, _)| *n == name) {
        return (*c).to_string();
    }
    if let Some((angle, what)) = name.rsplit_once('.')
        && angle.parse::<Angle>().is_ok()
        && let Some((_, suffix)) = ANGLE_FORMS.iter().find(|(w, _)| *w == what)
    {
        return format!("{}{suffix}", angle.replace('.', "_"));
    }
    name.to_string()
}

/// The inverse of [`column_of`]: the spec's name of a `sweep.csv` column.
pub fn name_of(column: &str) -> String {
    if let Some((n, _)) = COLUMNS.iter().find(|(_, c)| *c == column) {
        return (*n).to_string();
    }
    for (what, suffix) in ANGLE_FORMS {
        if let Some(stem) = column.strip_suffix(suffix)
            && let Some(angle) = Angle::ALL
                .into_iter()
                .find(|a| a.name().replace('.', "_") == stem)
        {
            return format!("{}.{what}", angle.name());
        }
    }
    column.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{OUTPUT_NAMES, PARAMETER_NAMES};

    /// The facade's unit suffixes (`danaus::output::csv::Unit::suffix`) a sweep column may
    /// end in.
    const UNITS: [&str; 6] = ["deg", "Hz", "mps", "W", "nd", "count"];

    fn unit(column: &str) -> &str {
        column.rsplit_once('_').map_or("", |(_, u)| u)
    }

    #[test]
    fn every_builtin_column_has_a_unit_and_maps_back() {
        let angles = Angle::ALL.map(|a| a.name());
        let forms = angles
            .iter()
            .flat_map(|a| ANGLE_FORMS.iter().map(move |(w, _)| format!("{a}.{w}")));
        let names: Vec<String> = PARAMETER_NAMES
            .iter()
            .chain(OUTPUT_NAMES.iter())
            .map(|s| s.to_string())
            .chain(forms)
            .collect();
        let mut columns = vec![INDEX_COLUMN.to_string()];
        for n in &names {
            let c = column_of(n);
            assert!(UNITS.contains(&unit(&c)), "{n} -> {c}");
            assert!(!c.contains('.'), "{c}");
            assert_eq!(name_of(&c), *n);
            columns.push(c);
        }
        assert_eq!(column_of("forward_speed"), "forward_speed_mps");
        assert_eq!(column_of("frequency_hz"), "frequency_Hz");
        assert_eq!(
            column_of("right.phi.amplitude_scale"),
            "right_phi_amplitude_scale_nd"
        );
        assert_eq!(unit(INDEX_COLUMN), "count");
        let mut unique = columns.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), columns.len(), "two names share a column");
    }

    #[test]
    fn other_names_pass_through() {
        assert_eq!(column_of("lift_N"), "lift_N");
        assert_eq!(name_of("lift_N"), "lift_N");
        assert_eq!(column_of("nosuch.phase_deg"), "nosuch.phase_deg");
    }
}
