//! `PATH=VALUE` overrides of any model field, by dotted path through the TOML tree
//! (`stage1.drive_pressure_angle_deg=26`, `errors.small_star.eccentricity_um=[6,0,0]`,
//! `star_angles_deg[1]=125`). The value is read as a TOML value, or as a string when that fails
//! (so `anchor=PaperCompat` works unquoted). The result is re-read with the same strict parser, so
//! a misspelt path is an error that names it.

use super::{ModelError, TrainSpec};
use serde::{de::DeserializeOwned, Serialize};
use toml::{Table, Value};

impl TrainSpec {
    /// Returns a copy with the field at `path` set to `value` (TOML syntax).
    pub fn with_override(&self, path: &str, value: &str) -> Result<Self, ModelError> {
        override_serde(self, path, value)
    }

    /// Applies `PATH=VALUE` assignments in order.
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Self, ModelError> {
        assignments.iter().try_fold(self.clone(), |spec, a| {
            let (path, value) = split_assignment(a.as_ref())?;
            spec.with_override(path, value)
        })
    }
}

/// `PATH=VALUE` split at the first `=`, both sides trimmed.
pub(crate) fn split_assignment(a: &str) -> Result<(&str, &str), ModelError> {
    let (path, value) = a.split_once('=').ok_or_else(|| ModelError::Override {
        assignment: a.to_string(),
        reason: "expected PATH=VALUE".to_string(),
    })?;
    Ok((path.trim(), value.trim()))
}

/// A copy of any model spec with the field at `path` set to `value`, through the TOML tree and
/// back through the strict parser (the star spec and the topology spec share it).
pub(crate) fn override_serde<T: Serialize + DeserializeOwned>(
    spec: &T,
    path: &str,
    value: &str,
) -> Result<T, ModelError> {
    override_serde_checked(spec, path, value, |_| None)
}

/// [`override_serde`] with `check` run on the edited tree before it is re-read: a mistake the
/// strict parser would only report tersely (a member given two roles) gets `check`'s error.
pub(crate) fn override_serde_checked<T: Serialize + DeserializeOwned>(
    spec: &T,
    path: &str,
    value: &str,
    check: impl Fn(&Table) -> Option<ModelError>,
) -> Result<T, ModelError> {
    let fail = |reason: String| ModelError::Override { assignment: format!("{path}={value}"), reason };
    let text = toml::to_string(spec).map_err(|e| ModelError::Parse(e.to_string()))?;
    let mut root: Table = toml::from_str(&text).map_err(|e| fail(e.to_string()))?;
    let new_value = parse_value(value);
    set_path(&mut root, path, new_value).map_err(fail)?;
    if let Some(e) = check(&root) {
        return Err(e);
    }
    Value::Table(root).try_into().map_err(|e: toml::de::Error| fail(e.to_string()))
}

fn parse_value(text: &str) -> Value {
    match toml::from_str::<Table>(&format!("v = {text}")) {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| Value::String(text.to_string())),
        Err(_) => Value::String(text.to_string()),
    }
}

/// One step of a path: a key, optionally followed by an array index (`name[3]`).
fn split_segment(segment: &str) -> Result<(&str, Option<usize>), String> {
    match segment.split_once('[') {
        None => Ok((segment, None)),
        Some((key, rest)) => {
            let index = rest
                .strip_suffix(']')
                .and_then(|i| i.parse().ok())
                .ok_or_else(|| format!("bad index in path segment `{segment}`"))?;
            Ok((key, Some(index)))
        }
    }
}

fn set_path(root: &mut Table, path: &str, value: Value) -> Result<(), String> {
    if path.is_empty() {
        return Err("empty path".to_string());
    }
    let segments: Vec<&str> = path.split('.').collect();
    let mut table = root;
    for (depth, segment) in segments.iter().enumerate() {
        let (key, index) = split_segment(segment)?;
        let last = depth + 1 == segments.len();
        if last && index.is_none() {
            table.insert(key.to_string(), value);
            return Ok(());
        }
        let entry = table.entry(key.to_string()).or_insert_with(|| Value::Table(Table::new()));
        let slot = match index {
            None => entry,
            Some(i) => {
                let array = match entry {
                    Value::Array(a) => a,
                    // a per-star scalar becomes a list when one element is set
                    _ => {
                        return Err(format!("`{key}` is not a list; give the whole list, e.g. {key}=[1,2,3]"))
                    }
                };
                let len = array.len();
                array
                    .get_mut(i)
                    .ok_or_else(|| format!("index {i} out of range for `{key}` (length {len})"))?
            }
        };
        if last {
            *slot = value;
            return Ok(());
        }
        table = match slot {
            Value::Table(t) => t,
            _ => return Err(format!("`{key}` is a value, not a table")),
        };
    }
    Ok(())
}
