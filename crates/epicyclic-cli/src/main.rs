//! `epicyclic`: the command-line front end. Parses arguments, loads models, runs the library and
//! writes tables, CSV and JSON. Exit codes: [`exit`] (0 success, 2 unusable input or model,
//! 1 internal or numerical failure).

mod exit;
mod export;
mod history_plot;
mod input;
mod mc;
mod mc_design;
mod mc_missing;
#[cfg(feature = "parquet")]
mod mc_parquet;
mod mc_plot;
mod mc_report;
mod mc_store;
mod mc_summary_pass;
mod modes;
mod output;
mod paper;
mod planetary_cmd;
mod plot;
mod run_cmd;
mod simulate_cmd;
mod stiffness_cmd;
mod sweep;
mod sweep_plot;
mod verify;

use clap::{Parser, Subcommand};

/// Dynamic load sharing of star gear trains with asymmetric helical teeth.
#[derive(Parser)]
#[command(name = "epicyclic", version, about, long_about = None, after_help = exit::HELP)]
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
    /// Mesh stiffness from geometry: ISO 6336-1 Method B and the potential-energy k(τ), per flank,
    /// for the model's meshes or one gear pair (--pair FILE).
    Stiffness(stiffness_cmd::StiffnessArgs),
    /// Write M, C, K, the mesh vectors and the excitation terms as JSON (for cross-checks).
    ExportSystem(export::ExportArgs),
    /// Tolerance Monte Carlo: the LSC distribution over built gearboxes, against K_γ.
    Mc(mc::McArgs),
    /// Inverse design: the loosest ISO 1328 class per gear kind meeting a target quantile.
    McDesign(mc_design::DesignArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run_cmd::run(&args),
        Command::Presets => {
            let list: String =
                epicyclic::model::all_presets().map(|(name, d)| format!("{name:<14} {d}\n")).collect();
            output::print_stdout(&list)
        }
        Command::ShowModel(args) => input::show_model(&args),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Paper(args) => paper::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::ExportSystem(args) => export::run(&args),
        Command::Mc(args) => mc::run(&args),
        Command::McDesign(args) => mc_design::run(&args),
        Command::Stiffness(args) => stiffness_cmd::run(&args),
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
        std::process::exit(exit::code(&err));
    }
}
