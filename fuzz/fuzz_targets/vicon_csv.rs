//! Fuzz the VICON CSV reader: any bytes must give a trial or a typed error, never a panic,
//! and a trial it returns must satisfy the trial invariants and survive a write/read cycle.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(trial) = danaus_mocap::parse_vicon_csv(&text, "fuzz.csv") {
        assert_eq!(trial.markers.len(), trial.positions.len());
        assert!(trial.rate > 0.0 && trial.rate.is_finite());
        for p in trial.positions.iter().flatten().flatten() {
            assert!(p.iter().all(|c| c.is_finite()));
        }
        let again = danaus_mocap::parse_vicon_csv(&danaus_mocap::write_vicon_csv(&trial), "again.csv");
        assert!(again.is_ok() || trial.positions.iter().flatten().flatten().any(|p| p.amax() > 1e300));
    }
});
