//! `--set table.key=value` overrides for any TOML-backed case structure.

use serde::{de::DeserializeOwned, Serialize};

use crate::SolverError;

/// Sets `table.key` in `doc` to `value`, a TOML value; a bare word that is
/// not valid TOML is taken as a string (`film.model=fem` and
/// `film.model="fem"` agree). Unknown tables and keys are errors; an
/// integer where the key holds a float is taken as that float.
pub fn set<T: Serialize + DeserializeOwned>(
    doc: &mut T,
    assignment: &str,
) -> Result<(), SolverError> {
    let bad = || SolverError::Case(format!("--set expects table.key=value, got {assignment:?}"));
    let (path, raw) = assignment.split_once('=').ok_or_else(bad)?;
    let (table, key) = path.trim().split_once('.').ok_or_else(bad)?;
    let raw = raw.trim();
    let value: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(raw.into())),
        Err(_) => toml::Value::String(raw.into()),
    };
    let mut tree = toml::Table::try_from(&*doc).map_err(|e| SolverError::Case(e.to_string()))?;
    let section = tree
        .get_mut(table)
        .and_then(|t| t.as_table_mut())
        .ok_or_else(|| {
            SolverError::Case(format!("unknown table [{table}] in --set {assignment:?}"))
        })?;
    if !section.contains_key(key) {
        return Err(SolverError::Case(format!(
            "unknown key {table}.{key} in --set {assignment:?}"
        )));
    }
    let value = match (section.get(key), value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (_, v) => v,
    };
    section.insert(key.into(), value);
    *doc = toml::Value::Table(tree)
        .try_into()
        .map_err(|e: toml::de::Error| SolverError::Case(format!("--set {assignment}: {e}")))?;
    Ok(())
}
