//! The `danaus` command line; see [`danaus::cli`] for the commands.

fn main() -> std::process::ExitCode {
    danaus::cli::main_entry()
}
