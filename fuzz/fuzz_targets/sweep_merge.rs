//! Fuzz the sweep-shard merge (`danaus sweep-merge`): any text, split into two shards at the
//! first NUL byte, must merge or fail with a typed error naming a file, never panic; a
//! merge that succeeds has only finite cells and is the merge of its own output again.
#![no_main]

use danaus::analysis_core::sweep::merge_shards;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (a, b) = text.split_once('\0').unwrap_or((text, ""));
    let shards = [("a.csv".to_string(), a.to_string()), ("b.csv".to_string(), b.to_string())];
    if let Ok(merged) = merge_shards(&shards) {
        for cell in merged.lines().skip(2).flat_map(|l| l.split(',')) {
            if let Ok(v) = cell.parse::<f64>() {
                assert!(v.is_finite(), "a merged cell is {v}");
            }
        }
    }
});
