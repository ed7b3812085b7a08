//! Keys that were removed, and what replaced them: a case that still sets
//! one (in its file or with `--set`) is refused with this, not with
//! "unknown key".

use crate::SolverError;

/// `(table, key, what replaced it)`.
const REMOVED_KEYS: &[(&str, &str, &str)] = &[(
    "run",
    "jfo_rtol",
    "the jfo film's time error is now under the integrator's control at run.rtol \
     (its BDF2 step's error estimate joins the integrator's); delete the key, and set \
     run.rtol for the accuracy you want",
)];

/// The refusal of `table.key` if it was removed.
pub(crate) fn refuse(table: &str, key: &str) -> Result<(), SolverError> {
    match REMOVED_KEYS
        .iter()
        .find(|(t, k, _)| *t == table && *k == key)
    {
        Some((t, k, why)) => Err(SolverError::Case(format!("{t}.{k} was removed: {why}"))),
        None => Ok(()),
    }
}

/// The refusal of the first removed key a parsed case file sets.
pub(crate) fn refuse_any(tree: &toml::Table) -> Result<(), SolverError> {
    for (table, key, _) in REMOVED_KEYS {
        if tree.get(*table).and_then(|t| t.get(*key)).is_some() {
            refuse(table, key)?;
        }
    }
    Ok(())
}
