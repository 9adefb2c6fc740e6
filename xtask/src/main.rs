//! `cargo xtask`: project automation.
//!
//! - `cargo xtask validate [--trial PATH]`: the paper's validation end to end (section V),
//!   see [`validate`].
//! - `cargo xtask bench`: runs `cargo bench --workspace` and collects criterion's estimates
//!   into `target/bench/summary.md` and `.json`, see [`bench`](mod@bench).
//! - `cargo xtask synthetic-trial`: regenerates `data/trials/monarch_synthetic.csv`.

mod bench;
mod error;
mod validate;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Danaus project automation.
#[derive(Debug, Parser)]
#[command(name = "xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Process the recorded trial, fit kinematics, simulate it with the (63) model, compare
    /// with the measured thorax motion, run the abdomen study; write target/validate/.
    Validate {
        /// A VICON CSV trial (default: ../shared/data/vicon/monarch_trial_196.csv, else the
        /// synthetic trial in data/trials/).
        #[arg(long)]
        trial: Option<PathBuf>,
        /// Output directory (default: `<workspace>/target/validate`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the criterion benches of the workspace and summarise them in target/bench/.
    Bench {
        /// Only collect the estimates already under target/criterion (no `cargo bench`).
        #[arg(long)]
        collect_only: bool,
        /// Extra arguments passed to the bench binaries after `--` (e.g. `--quick`).
        #[arg(last = true)]
        args: Vec<String>,
    },
    /// Regenerate the synthetic stand-in trial data/trials/monarch_synthetic.csv.
    SyntheticTrial,
}

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate { trial, out } => validate::run(trial, out),
        Command::Bench { collect_only, args } => bench::run(&args, collect_only),
        Command::SyntheticTrial => {
            let p = workspace_root().join(validate::SYNTHETIC_TRIAL);
            danaus::output::mocap_run::write_synthetic_trial(&p)
                .map(|p| {
                    println!("wrote {}", p.display());
                    true
                })
                .map_err(error::XtaskError::from)
        }
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {}", e.to_string().replace('\n', "; "));
            ExitCode::FAILURE
        }
    }
}
