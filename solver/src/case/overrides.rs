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
    let tables: Vec<String> = tree.keys().cloned().collect();
    let section = tree
        .get_mut(table)
        .and_then(|t| t.as_table_mut())
        .ok_or_else(|| {
            SolverError::Case(format!(
                "unknown table [{table}] in --set {assignment:?}{}",
                suggestion(table, tables.iter(), "")
            ))
        })?;
    super::removed::refuse(table, key)?;
    if !section.contains_key(key) {
        return Err(SolverError::Case(format!(
            "unknown key {table}.{key} in --set {assignment:?}{}",
            suggestion(key, section.keys(), &format!("{table}."))
        )));
    }
    let value = match (section.get(key), value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        // 1e2 is the whole number 100; 100.5 is refused by name.
        (Some(toml::Value::Integer(_)), toml::Value::Float(f)) => {
            if f.fract() != 0.0 || f.abs() >= 2f64.powi(53) {
                return Err(SolverError::Case(format!(
                    "{table}.{key} takes a whole number, got {} in --set {assignment:?}",
                    crate::decimal(f)
                )));
            }
            toml::Value::Integer(f as i64)
        }
        (_, v) => v,
    };
    section.insert(key.into(), value);
    *doc = toml::Value::Table(tree)
        .try_into()
        .map_err(|e: toml::de::Error| SolverError::Case(format!("--set {assignment}: {e}")))?;
    Ok(())
}

/// Whether `table.key` of `doc` holds a whole number (an integer key).
pub fn holds_integer<T: Serialize>(doc: &T, path: &str) -> bool {
    let Some((table, key)) = path.trim().split_once('.') else {
        return false;
    };
    toml::Table::try_from(doc).is_ok_and(|tree| {
        matches!(
            tree.get(table).and_then(|t| t.get(key)),
            Some(toml::Value::Integer(_))
        )
    })
}

/// ", did you mean film.viscosity_cst?" for the known name nearest to
/// `name` by edit distance, if it is within a third of the name's length
/// (at least 1); else nothing.
fn suggestion<'a>(name: &str, known: impl Iterator<Item = &'a String>, prefix: &str) -> String {
    let limit = (name.chars().count() / 3).max(1);
    known
        .map(|k| (edit_distance(name, k), k))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map_or(String::new(), |(_, k)| {
            format!(", did you mean {prefix}{k}?")
        })
}

/// Levenshtein distance between two names, by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_name_is_suggested_when_near_enough() {
        assert_eq!(edit_distance("viscosty", "viscosity"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        let known = ["viscosity_cst".to_string(), "elements".to_string()];
        assert_eq!(
            suggestion("viscosty_cst", known.iter(), "film."),
            ", did you mean film.viscosity_cst?"
        );
        assert_eq!(suggestion("nonsense", known.iter(), "film."), "");
    }
}
