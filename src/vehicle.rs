//! The vehicles the CLI knows.

use clap::ValueEnum;

/// A vehicle model, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VehicleKind {
    /// NPS AUV II (Healey and Lienard 1993), MSS npsauv.m: 17 states, 5 commands.
    #[value(name = "nps-auv2")]
    NpsAuv2,
    /// REMUS 100, MSS remus100.m: 12 states, 3 commands.
    #[value(name = "remus100")]
    Remus100,
}
