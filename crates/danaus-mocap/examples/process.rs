//! Processes one trial: `cargo run -p danaus-mocap --example process -- TRIAL [OUT_DIR]`.
//! Without TRIAL it takes the recorded Monarch flight from `<workspace>/../shared/data/`.
//! Prints the summary table; with OUT_DIR writes `frames.csv` and `kinematics.toml`.

use std::path::PathBuf;

use danaus_mocap::output::write_atomically;
use danaus_mocap::{
    FitOrders, MarkerSet, PipelineOptions, fit_kinematics, frames_csv, process_trial, read_trial,
    summary_table,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let trial_path = args.next().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/data/vicon/monarch_trial_196.csv")
    });
    let trial = read_trial(&trial_path)?;
    let options = PipelineOptions {
        // Paper Table 1: m_B + m_A + 2 m_R.
        total_mass: Some(1.485e-4 + 1.092e-4 + 2.0 * 2.51e-5),
        ..PipelineOptions::default()
    };
    let out = process_trial(&trial, &MarkerSet::monarch(), &options)?;
    let fit = fit_kinematics(&out, &FitOrders::default())?;
    print!("{}", summary_table(&out, Some(&fit)));
    if let Some(dir) = args.next().map(PathBuf::from) {
        std::fs::create_dir_all(&dir)?;
        write_atomically(&dir.join("frames.csv"), &frames_csv(&out))?;
        write_atomically(&dir.join("kinematics.toml"), &fit.to_toml_string()?)?;
        println!("wrote {}/frames.csv and kinematics.toml", dir.display());
    }
    Ok(())
}
