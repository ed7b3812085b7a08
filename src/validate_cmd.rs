use std::process::ExitCode;

use clap::Args;
use stiction_validation::convergence::table;
use stiction_validation::suite;

use crate::CliError;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print the report as one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &ValidateArgs) -> Result<ExitCode, CliError> {
    let report = suite::run()?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report.series));
        let failed = report.series.iter().filter(|s| !s.passed).count();
        println!(
            "\n{} series, {} passed, {} failed",
            report.series.len(),
            report.series.len() - failed,
            failed
        );
    }
    Ok(if report.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
