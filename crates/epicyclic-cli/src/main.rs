//! `epicyclic`: the command-line front end. Parses arguments, loads models, runs the library and
//! writes tables, CSV and JSON. Exit code 2 means bad input (with a message naming the field);
//! exit code 1 means a failure while running.

mod export;
mod history_plot;
mod input;
mod modes;
mod output;
mod paper;
mod planetary_cmd;
mod plot;
mod run_cmd;
mod simulate_cmd;
mod sweep;
mod sweep_plot;
mod verify;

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
    /// Time integration (HHT-α or Dormand–Prince) with nonlinear mesh laws, ramps and
    /// time-varying stiffness.
    Simulate(simulate_cmd::SimulateArgs),
    /// Parameter study over a grid of model fields, in parallel, resumable.
    Sweep(sweep::SweepArgs),
    /// Verify the lumped model against the independent tooth-contact multibody model.
    Verify(verify::VerifyArgs),
    /// Run every study of the paper and write data, plots and REPORT.md.
    Paper(paper::PaperArgs),
    /// Natural frequencies, mode classes and the resonance map.
    Modes(modes::ModesArgs),
    /// Write M, C, K, the mesh vectors and the excitation terms as JSON (for cross-checks).
    ExportSystem(export::ExportArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run_cmd::run(&args),
        Command::Presets => {
            let list: String =
                epicyclic::model::PRESETS.iter().map(|(name, d)| format!("{name:<14} {d}\n")).collect();
            let list = list
                + &epicyclic::model::TOPOLOGY_PRESETS
                    .iter()
                    .map(|(name, d)| format!("{name:<14} {d}\n"))
                    .collect::<String>();
            output::print_stdout(&list)
        }
        Command::ShowModel(args) => input::show_model(&args),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Paper(args) => paper::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::ExportSystem(args) => export::run(&args),
    };
    if let Err(err) = result {
        // `epicyclic run | head` closes the pipe early: that is not an error of ours
        let broken_pipe = err.chain().any(|c| {
            c.downcast_ref::<std::io::Error>().is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
        });
        if broken_pipe {
            std::process::exit(0);
        }
        eprintln!("error: {err:#}");
        let code = if err.chain().any(|c| c.is::<input::InputError>()) { 2 } else { 1 };
        std::process::exit(code);
    }
}
