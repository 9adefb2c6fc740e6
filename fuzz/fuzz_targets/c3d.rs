//! Fuzz the C3D reader: any bytes must give a trial or a typed error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(trial) = danaus_mocap::parse_c3d(data, "fuzz.c3d") {
        assert_eq!(trial.markers.len(), trial.positions.len());
    }
});
