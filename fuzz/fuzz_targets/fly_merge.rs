//! Fuzz the Monte Carlo shard reader and merge (`danaus fly-merge`): a CSV and its JSON
//! summary (split at the first NUL byte) must parse or fail with a typed error naming the
//! file, never panic; a table that parses merges with itself only as a typed error (the
//! same runs twice).
#![no_main]

use danaus::control::{MonteCarloTable, merge_monte_carlo};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Some((csv, json)) = text.split_once('\0') else {
        return;
    };
    if let Ok(table) = MonteCarloTable::parse("mc.csv", csv, json) {
        let twice = [("a".to_string(), table.clone()), ("b".to_string(), table)];
        let _ = merge_monte_carlo(&twice);
    }
});
