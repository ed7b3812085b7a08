//! `stiction`: the command-line program. See `stiction --help`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use stiction::{
    cycle_cmd, figures, film2d_cmd, film_cmd, hbc_cmd, run_cmd, squeeze_cmd, study, validate_cmd,
};

/// Suction-valve stiction with the oil film resolved as a radial
/// finite-element Reynolds problem (SI units throughout, pressures absolute).
#[derive(Debug, Parser)]
#[command(name = "stiction", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulates one suction stroke (the main job): film, valve and
    /// cylinder from TDC; writes timeseries.csv, profiles.csv, summary.json.
    Run(run_cmd::RunArgs),
    /// The compressor cycle at periodic steady state: both valves on their
    /// films, cycles from TDC until the state repeats; writes summary.json,
    /// cycles.csv, and timeseries.csv and profiles.csv of the last cycle.
    Cycle(cycle_cmd::CycleArgs),
    /// A parameter study: the product of --vary values, run in parallel, one
    /// row per case in sweep.csv.
    Sweep(study::sweep::SweepArgs),
    /// A Monte Carlo study: case keys drawn from distributions, one row per
    /// sample in samples.csv, with stats.json and the distributions of the
    /// delay, the peak velocity and the volumetric efficiency.
    Montecarlo(study::montecarlo::MonteCarloArgs),
    /// Regenerates the paper's figures (PNG, SVG and the CSV behind each)
    /// from the embedded default case.
    Figures(figures::FiguresArgs),
    /// Merges shard tables of a sweep or a Monte Carlo back together in case order.
    Merge(study::merge::MergeArgs),
    /// Statistics of every numeric column of a study table over the rows that
    /// succeeded: n, mean, sd (n - 1), standard error, 5/50/95 % quantiles.
    Stats(study::stats::StatsArgs),
    /// Prints the case (default: docs/model.md, the representative case) as TOML, with any --set applied.
    Case(run_cmd::ShowCaseArgs),
    /// One quasi-static film solve (full film, or reynolds cavitation):
    /// pressures, forces, damping, the cavity.
    Film(film_cmd::FilmArgs),
    /// The film under a tilting valve: Reynolds on the whole annular land
    /// (flat seat, full film), loads, moments and the 3 x 3 damping matrix.
    Film2d(film2d_cmd::Film2dArgs),
    /// A prescribed gap motion (ramp or sinusoid) with fixed pressures:
    /// the film's force, cavity and oil volume over time, as CSV.
    Squeeze(squeeze_cmd::SqueezeArgs),
    /// The helical blade compressor chamber (docs/model.md, the helical blade chamber): V1, V2 and
    /// the pressure along the rotation, with P-theta and P-V plots.
    Hbc(hbc_cmd::HbcArgs),
    /// Runs the validation suite and prints the convergence table; exits 1
    /// if any case misses its tolerance or order.
    Validate(validate_cmd::ValidateArgs),
}

fn main() -> ExitCode {
    // A closed pipe on stdout (`stiction film2d | head`) ends the process
    // as it ends any Unix tool, instead of a panic in println!.
    #[cfg(unix)]
    // SAFETY: resetting a signal to its default action at start-up, before
    // any thread exists, has no memory-safety requirement.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run_cmd::run(&args),
        Command::Cycle(args) => cycle_cmd::run(&args),
        Command::Case(args) => run_cmd::show(&args),
        Command::Sweep(args) => study::sweep::run(&args),
        Command::Montecarlo(args) => study::montecarlo::run(&args),
        Command::Merge(args) => study::merge::merge(&args),
        Command::Stats(args) => study::stats::run(&args),
        Command::Figures(args) => figures::run(&args),
        Command::Film(args) => film_cmd::run(&args),
        Command::Film2d(args) => film2d_cmd::run(&args),
        Command::Squeeze(args) => squeeze_cmd::run(&args),
        Command::Hbc(args) => hbc_cmd::run(&args),
        Command::Validate(args) => validate_cmd::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
