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
    #[error("cannot read CSV {path}: {source}")]
    CsvRead { path: String, source: csv::Error },
    #[error("JSON output: {0}")]
    Json(#[from] serde_json::Error),
}

/// Creates the output folder `dir` (and its parents); a path that names a
/// file is refused as such, not reported as "File exists".
pub fn create_out_dir(dir: &std::path::Path) -> Result<(), CliError> {
    if dir.is_file() {
        return Err(CliError::Input(format!(
            "--out {} is a file; it names the folder the outputs go to",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })
}
