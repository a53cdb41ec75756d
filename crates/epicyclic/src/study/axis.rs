//! One axis of a grid: a model field path and the TOML value texts it takes.

use super::StudyError;
use serde::Serialize;

/// How the values of an axis were given.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum AxisSource {
    /// COUNT evenly spaced floats from START to STOP, both included.
    Linspace {
        /// First value.
        start: f64,
        /// Last value.
        stop: f64,
        /// Number of values (≥ 1).
        count: usize,
    },
    /// An explicit list of TOML values.
    List,
}

/// What kind of TOML values an axis holds (used to type table columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ValueKind {
    /// Every value is a TOML integer.
    Integer,
    /// Every value is a TOML integer or float, at least one a float.
    Float,
    /// Anything else (lists, tables, strings, enum names, booleans).
    Text,
}

/// A model field and the values it takes in a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Dotted path of the field, as in `PATH=VALUE` overrides (`stage1.drive_pressure_angle_deg`,
    /// `star_angles_deg[1]`).
    pub path: String,
    /// The values, as TOML value texts, in grid order.
    pub values: Vec<String>,
    /// How the values were given.
    pub source: AxisSource,
}

/// `count` evenly spaced values from `start` to `stop`, both ends included exactly: value `i` is
/// `start + i (stop − start)/(count − 1)` and the last one is `stop` itself (numpy's `linspace`).
/// One value gives `[start]`; zero gives none.
pub fn linspace(start: f64, stop: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![start],
        n => {
            let step = (stop - start) / (n - 1) as f64;
            (0..n).map(|i| if i + 1 == n { stop } else { start + i as f64 * step }).collect()
        }
    }
}

impl Axis {
    /// COUNT evenly spaced floats from `start` to `stop` on the field at `path` (see [`linspace`]).
    pub fn linspace(path: &str, start: f64, stop: f64, count: usize) -> Result<Self, StudyError> {
        let text = format!("{path}={start}:{stop}:{count}");
        let bad = |reason: &str| StudyError::BadAxis { text: text.clone(), reason: reason.to_string() };
        check_path(path).map_err(|r| bad(&r))?;
        if !start.is_finite() || !stop.is_finite() {
            return Err(bad("START and STOP must be finite numbers"));
        }
        if count == 0 {
            return Err(bad("COUNT must be at least 1"));
        }
        if count == 1 && start != stop {
            return Err(bad("COUNT = 1 needs START = STOP (both ends are included)"));
        }
        let values = linspace(start, stop, count).into_iter().map(format_toml_float).collect();
        Ok(Self { path: path.to_string(), values, source: AxisSource::Linspace { start, stop, count } })
    }

    /// An explicit list of TOML value texts on the field at `path`.
    pub fn list<S: AsRef<str>>(path: &str, values: &[S]) -> Result<Self, StudyError> {
        let bad = |reason: String| StudyError::BadAxis { text: path.to_string(), reason };
        check_path(path).map_err(bad)?;
        let values: Vec<String> = values.iter().map(|v| v.as_ref().trim().to_string()).collect();
        if values.is_empty() {
            return Err(bad("no values".to_string()));
        }
        if values.iter().any(String::is_empty) {
            return Err(bad("empty value in the list".to_string()));
        }
        if values.iter().any(|v| v.contains(['\n', '\r'])) {
            return Err(bad("values must not contain line breaks".to_string()));
        }
        Ok(Self { path: path.to_string(), values, source: AxisSource::List })
    }

    /// Reads `PATH=START:STOP:COUNT` or `PATH=V1,V2,...` (see the [module docs](super)).
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let bad = |reason: &str| StudyError::BadAxis { text: text.to_string(), reason: reason.to_string() };
        let (path, rhs) =
            text.split_once('=').ok_or_else(|| bad("expected PATH=START:STOP:COUNT or PATH=V1,V2,..."))?;
        let (path, rhs) = (path.trim(), rhs.trim());
        if rhs.is_empty() {
            return Err(bad("no values after `=`"));
        }
        let items = split_top_level(rhs, ',').map_err(|r| bad(&r))?;
        let colon_parts = split_top_level(rhs, ':').map_err(|r| bad(&r))?;
        if items.len() == 1 && colon_parts.len() > 1 {
            let [start, stop, count] = colon_parts[..] else {
                return Err(bad("a range is written START:STOP:COUNT, e.g. 20:34:8"));
            };
            let number = |s: &str, what: &str| {
                s.trim().parse::<f64>().map_err(|_| bad(&format!("{what} `{}` is not a number", s.trim())))
            };
            let count = count
                .trim()
                .parse::<usize>()
                .map_err(|_| bad(&format!("COUNT `{}` is not a whole number", count.trim())))?;
            return Self::linspace(path, number(start, "START")?, number(stop, "STOP")?, count)
                .map_err(|e| retext(e, text));
        }
        Self::list(path, &items).map_err(|e| retext(e, text))
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// True when the axis has no values (never for a constructed axis).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The kind of values: integers, numbers, or anything else.
    pub fn value_kind(&self) -> ValueKind {
        if matches!(self.source, AxisSource::Linspace { .. }) {
            return ValueKind::Float;
        }
        let mut kind = ValueKind::Integer;
        for v in &self.values {
            match parse_toml_value(v) {
                Some(toml::Value::Integer(_)) => {}
                Some(toml::Value::Float(_)) => kind = ValueKind::Float,
                _ => return ValueKind::Text,
            }
        }
        kind
    }
}

/// Replaces the text of a `BadAxis` error with the whole axis as given.
fn retext(e: StudyError, text: &str) -> StudyError {
    match e {
        StudyError::BadAxis { reason, .. } => StudyError::BadAxis { text: text.to_string(), reason },
        other => other,
    }
}

/// A float as a TOML float literal that reads back to the same bits (`20.0`, `1e-5`).
fn format_toml_float(v: f64) -> String {
    // Debug formatting is the shortest round-trip text and always marks a float ("20.0", "1e20")
    format!("{v:?}")
}

/// A TOML value text read as TOML, or `None` when it is not valid TOML (an unquoted string).
pub(crate) fn parse_toml_value(text: &str) -> Option<toml::Value> {
    toml::from_str::<toml::Table>(&format!("v = {text}")).ok().and_then(|mut t| t.remove("v"))
}

fn check_path(path: &str) -> Result<(), String> {
    if path.is_empty() {
        return Err("empty path before `=`".to_string());
    }
    if let Some(c) = path.chars().find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '[' | ']')))
    {
        return Err(format!("`{c}` cannot appear in a field path"));
    }
    Ok(())
}

/// Splits `text` at `sep` where it is outside brackets, braces and quotes.
fn split_top_level(text: &str, sep: char) -> Result<Vec<&str>, String> {
    let mut parts = Vec::new();
    let mut depth: i32 = 0;
    let mut quote: Option<char> = None;
    let mut start = 0;
    let mut escaped = false;
    for (i, c) in text.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' && q == '"' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' => depth += 1,
            ']' | '}' => {
                depth -= 1;
                if depth < 0 {
                    return Err(format!("unbalanced `{c}`"));
                }
            }
            c if c == sep && depth == 0 => {
                parts.push(&text[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    if quote.is_some() {
        return Err("unterminated quote".to_string());
    }
    if depth != 0 {
        return Err("unbalanced brackets".to_string());
    }
    parts.push(&text[start..]);
    Ok(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commas_inside_brackets_braces_and_quotes_do_not_split() {
        let parts = split_top_level(r#"[6,0,0],{a=1,b="x,y"},'p,q',3"#, ',').expect("split");
        assert_eq!(parts, vec!["[6,0,0]", r#"{a=1,b="x,y"}"#, "'p,q'", "3"]);
    }

    #[test]
    fn unbalanced_brackets_are_errors() {
        assert!(split_top_level("[1,2", ',').is_err());
        assert!(split_top_level("1]", ',').is_err());
        assert!(split_top_level("\"abc", ',').is_err());
    }
}
