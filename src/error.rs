use stiction_solver::SolverError;
use thiserror::Error;

/// Errors of the command-line program.
#[derive(Debug, Error)]
pub enum CliError {
    #[error(transparent)]
    Solver(#[from] SolverError),
    #[error("{0}")]
    Input(String),
    #[error("cannot write {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot write CSV {path}: {source}")]
    Csv { path: String, source: csv::Error },
    #[error("JSON output: {0}")]
    Json(#[from] serde_json::Error),
}
