//! The `danaus` command line: simulate scenarios, process motion capture, inspect the
//! morphology. Errors print as one line `error: <cause>` on stderr with exit code 1.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use danaus::{Error, Result};

/// Flight dynamics of flapping-wing flyers (the Monarch butterfly).
#[derive(Debug, Parser)]
#[command(name = "danaus", version, about, long_about = None)]
struct Cli {
    /// Print nothing but errors; no progress bars.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the insect's derived parameters beside the paper's Table 1.
    Morphology {
        /// A morphology TOML file (default: the embedded Monarch).
        file: Option<PathBuf>,
    },
}

/// What every command needs to know about the terminal.
struct Ui {
    quiet: bool,
    progress: bool,
}

impl Ui {
    fn say(&self, text: &str) {
        if !self.quiet {
            println!("{text}");
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let ui = Ui {
        quiet: cli.quiet,
        progress: !cli.quiet && std::io::stderr().is_terminal(),
    };
    let _ = ui.progress;
    match cli.command {
        Command::Morphology { file } => {
            let insect = match file {
                Some(p) => danaus::morphology::Insect::load(&p)?,
                None => danaus::morphology::Insect::monarch(),
            };
            ui.say(&danaus::report::morphology_table(&insect));
            Ok(())
        }
    }
}

/// One line: the error's text with any embedded newlines folded.
fn one_line(e: &Error) -> String {
    let text = e.to_string();
    text.split('\n')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}
