//! Prints the Floquet analysis of the Monarch for models (63) and (62) and the abdomen
//! study (the numbers in docs/equations/danaus-analysis.md):
//! `cargo run --release -p danaus-analysis --example floquet_monarch`.

use danaus_analysis::abdomen::{AbdomenStudyInput, study};
use danaus_analysis::floquet::{FloquetOptions, FloquetProblem, analyse};

fn main() {
    for model in danaus_analysis::abdomen::DEFAULT_MODELS {
        match analyse(&FloquetProblem::monarch(model), &FloquetOptions::default()) {
            Ok(r) => println!("{}", r.render_table()),
            Err(e) => println!("{model}: {e}"),
        }
    }
    match study(&AbdomenStudyInput::monarch()) {
        Ok(r) => println!("{}", r.render_table()),
        Err(e) => println!("abdomen study: {e}"),
    }
}
