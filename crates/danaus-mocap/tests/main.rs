//! danaus-mocap's tests, one binary. The tests that need the recorded trial are
//! `#[cfg_attr(not(danaus_shared), ignore = ..)]`: `build.rs` sets the cfg when the trial
//! is present (or `DANAUS_REQUIRE_SHARED=1`), so without it they show as ignored.

mod suite {
    mod c3d_reader;
    mod csv_reader;
    mod formats;
    mod fuzz_corpus;
    mod hostile;
    mod numerics;
    mod output;
    mod recorded_trial;
    mod reliability;
    mod round_trip;
    mod xlsx_reader;
}
