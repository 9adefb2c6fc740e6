//! The data this crate embeds lives in the crate (so that it is packaged and published
//! with it); the workspace keeps a copy under `data/` for the README's commands. The two
//! must be the same bytes.

use std::path::Path;

#[test]
fn embedded_default_scenario_is_the_workspace_copy() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let workspace_copy = crate_dir.join("../../data/scenarios/monarch_paper_x.toml");
    let text = std::fs::read_to_string(&workspace_copy)
        .unwrap_or_else(|e| panic!("{}: {e}", workspace_copy.display()));
    assert_eq!(
        text,
        danaus::scenario::MONARCH_PAPER_X_TOML,
        "data/scenarios/monarch_paper_x.toml and crates/danaus/monarch_paper_x.toml differ: \
         edit one, copy it over the other"
    );
}
