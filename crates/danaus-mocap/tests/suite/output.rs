//! Outputs: the per-frame table parses back to the records, the summary names the
//! stroke plane, files are written whole.

use danaus_mocap::output::write_atomically;
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{
    MarkerSet, PipelineOptions, fit_kinematics, frames_csv, process_trial, summary_table,
};

#[test]
fn frames_csv_round_trips_the_records() {
    let trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
    let options = PipelineOptions {
        total_mass: Some(3.079e-4),
        ..PipelineOptions::default()
    };
    let out = process_trial(&trial, &MarkerSet::monarch(), &options).unwrap();
    let text = frames_csv(&out);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 61);
    // Every column is `<quantity>_<unit>` with one of the units of docs/outputs.md.
    for h in &header {
        let unit = h.rsplit_once('_').map(|(_, u)| u);
        assert!(
            matches!(
                unit,
                Some("count" | "s" | "m" | "nd" | "deg" | "mps" | "mps2" | "N")
            ),
            "{h}"
        );
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (line, f) in lines.zip(&out.frames) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells.len(), header.len());
        assert_eq!(cells[0] as i64, f.frame);
        assert!((cells[col("q_r_23_nd")] - f.q_r[(1, 2)]).abs() < 1e-12);
        assert!((cells[col("phi_mean_deg")] - f.mean.phi.to_degrees()).abs() < 1e-8);
        assert!((cells[col("theta_a_deg")] - f.theta_a.to_degrees()).abs() < 1e-8);
        let force = f.force.unwrap();
        assert!((cells[col("fz_N")] - force.z).abs() < 1e-12 * (1.0 + force.z.abs()));
        // m a - m g e3.
        assert!((force.z - 3.079e-4 * (f.acceleration.z - 9.81)).abs() < 1e-15);
    }
    let fit = fit_kinematics(&out, &Default::default()).unwrap();
    let summary = summary_table(&out, Some(&fit));
    assert!(
        summary.contains("yaw offset") && summary.contains("-7.770 deg"),
        "{summary}"
    );
    assert!(summary.contains("abdomen_pitch"));
}

#[test]
fn files_are_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frames.csv");
    write_atomically(&path, "a,b\n1,2\n").unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,2\n");
    assert!(!dir.path().join("frames.csv.partial").exists());
    let missing = dir.path().join("no/such/dir/frames.csv");
    assert!(write_atomically(&missing, "x").is_err());
    assert!(!missing.exists());
}
