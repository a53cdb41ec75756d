//! `epicyclic`: the command-line front end. Parses arguments, loads models, runs the library and
//! writes tables, CSV and JSON. Exit code 2 means bad input (with a message naming the field);
//! exit code 1 means a failure while running.

mod input;
mod modes;
mod output;
mod run_cmd;

use clap::{Parser, Subcommand};

/// Dynamic load sharing of star gear trains with asymmetric helical teeth.
#[derive(Parser)]
#[command(name = "epicyclic", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Exact periodic steady state and load sharing (default model: the paper's system).
    Run(run_cmd::RunArgs),
    /// List the built-in presets.
    Presets,
    /// Print the fully resolved model as TOML, every default explicit.
    ShowModel(input::ModelArgs),
    /// Natural frequencies, mode classes and the resonance map.
    Modes(modes::ModesArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run_cmd::run(&args),
        Command::Presets => {
            for (name, description) in epicyclic::model::PRESETS {
                println!("{name:<14} {description}");
            }
            Ok(())
        }
        Command::ShowModel(args) => input::show_model(&args),
        Command::Modes(args) => modes::run(&args),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        let code = if err.chain().any(|c| c.is::<input::InputError>()) { 2 } else { 1 };
        std::process::exit(code);
    }
}
