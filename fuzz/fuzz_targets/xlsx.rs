//! Fuzz the .xlsx reader: any bytes must give a trial or a typed error, never a panic, in
//! time and memory bounded by the reader's limits (`danaus_mocap::xlsx::MAX_*`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(trial) = danaus_mocap::parse_vicon_xlsx(data, "fuzz.xlsx", None) {
        assert_eq!(trial.markers.len(), trial.positions.len());
    }
    // Whatever the content, format detection and dispatch never panic either.
    let _ = danaus_mocap::parse_trial(data, "fuzz.bin");
});
