//! The `fathom` command-line interface.
//!
//! Exit codes: 0 success, 1 a run that failed, 2 bad input (arguments, files, values).

/// `print!` to standard output through [`failure::out`], as a `Result`.
macro_rules! out {
    ($($arg:tt)*) => { $crate::failure::out(format_args!($($arg)*)) };
}

/// `println!` to standard output through [`failure::out`], as a `Result`.
macro_rules! outln {
    ($($arg:tt)*) => { $crate::failure::out(format_args!("{}\n", format_args!($($arg)*))) };
}

mod check_vehicle;
mod eval;
mod failure;
mod figures;
mod gnc;
mod linearize;
mod run;
mod sweep;
mod validate;
mod vehicle;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::failure::Failure;

/// fathom: a 6-DOF underwater-vehicle simulator that agrees with Fossen's MSS to round-off.
#[derive(Debug, Parser)]
#[command(name = "fathom", version, about, long_about = None)]
#[command(after_help = "Examples:\n  \
    fathom run scenes/demo.toml            (writes out/demo.rrd; open with `rerun out/demo.rrd`)\n  \
    fathom scenes\n  \
    fathom eval --vehicle nps-auv2 --input tests/reference/npsauv_xdot.csv > xdot.csv\n  \
    fathom eval --vehicle remus100 --input states.csv --corrected\n  \
    fathom gnc wave-spectrum --input tests/reference/wave_spectrum_latest.csv > mine.csv\n  \
    fathom linearize --vehicle nps-auv2 --speed 1.2 --json\n  \
    fathom validate --vehicle nps-auv2 --speed 0.8,1.2,1.8 --plots plots/\n  \
    fathom check-vehicle --vehicle remus100\n  \
    fathom sweep scenes/missions/paper_full_vehicle.toml --seeds 20 --uncertainty 0,20,40\n\n\
    Exit codes: 0 success, 1 the run failed, 2 bad input.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Run(run::RunArgs),
    Scenes(run::ScenesArgs),
    Eval(eval::EvalArgs),
    Gnc(gnc::GncArgs),
    Linearize(linearize::LinearizeArgs),
    Validate(validate::ValidateArgs),
    CheckVehicle(check_vehicle::CheckVehicleArgs),
    Sweep(sweep::SweepArgs),
    Merge(sweep::MergeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: Result<(), Failure> = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Scenes(args) => run::scenes(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Gnc(args) => gnc::run(&args),
        Command::Linearize(args) => linearize::run(&args),
        Command::Validate(args) => validate::run(&args),
        Command::CheckVehicle(args) => check_vehicle::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Merge(args) => sweep::merge(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {:#}", failure.error);
            ExitCode::from(failure.code)
        }
    }
}
