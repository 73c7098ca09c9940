//! The points of a sweep or a basin: `--vary key=start:stop:count` axes (their cartesian
//! grid) or a `--list points.csv` of rows, over parameters (checked against the model's
//! table) and initial-state components (by state name, or `initial.NAME`).
//!
//! ```text
//!   axis k:   value(j) = start + (stop - start) j / (count - 1),  j = 0 .. count-1
//!             (the last value is exactly stop; count 1 gives start)
//!   grid:     point index i = Σ j_k Π_{m > k} count_m   (the last --vary varies fastest)
//! ```
//!
//! ```
//! let a = moit_cli::grid::parse_range("--vary", "slope=0:0.1:3").unwrap();
//! assert_eq!((a.key.as_str(), a.value(1), a.value(2)), ("slope", 0.05, 0.1));
//! assert!(moit_cli::grid::parse_range("--vary", "slope=0:0.1").is_err());
//! ```

use std::path::Path;

use anyhow::{Context, bail};
use moit_core::prelude::*;

/// What a key sets, and the scenario at a point: moit-core's, shared with `moit basin`.
pub use moit_core::basin_plan::{Target, apply};

/// One `key=start:stop:count` range.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// The key as given.
    pub key: String,
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (at least 1).
    pub count: usize,
}

impl Range {
    /// The `j`-th value (the last one is exactly `stop`).
    pub fn value(&self, j: usize) -> f64 {
        if self.count <= 1 || j == 0 {
            self.start
        } else if j + 1 >= self.count {
            self.stop
        } else {
            self.start + (self.stop - self.start) * j as f64 / (self.count - 1) as f64
        }
    }
}

/// Parse `key=start:stop:count`; errors name the flag and show the expected form.
pub fn parse_range(flag: &str, text: &str) -> anyhow::Result<Range> {
    let form = "expected KEY=START:STOP:COUNT, e.g. slope=0:0.1:11";
    let Some((key, range)) = text.split_once('=') else {
        bail!("{flag} {text}: {form}");
    };
    let key = key.trim();
    if key.is_empty() {
        bail!("{flag} {text}: empty key ({form})");
    }
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let [start, stop, count] = parts[..] else {
        bail!(
            "{flag} {text}: {form} (got {} part{})",
            parts.len(),
            if parts.len() == 1 { "" } else { "s" }
        );
    };
    let number = |what: &str, s: &str| -> anyhow::Result<f64> {
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => bail!("{flag} {text}: {what} '{s}' is not a finite number ({form})"),
        }
    };
    let start = number("START", start)?;
    let stop = number("STOP", stop)?;
    let count: usize = match count.parse::<usize>() {
        Ok(0) => bail!("{flag} {text}: COUNT must be at least 1"),
        Ok(n) => n,
        Err(_) => bail!("{flag} {text}: COUNT '{count}' is not a whole number >= 1 ({form})"),
    };
    Ok(Range {
        key: key.to_string(),
        start,
        stop,
        count,
    })
}

/// Resolve a key against the scenario's model: a parameter, a state name, or
/// `initial.NAME`. The error lists both.
pub fn resolve(flag: &str, key: &str, scenario: &Scenario) -> anyhow::Result<Target> {
    let model = scenario.build()?;
    let names: Vec<String> = (0..model.dim())
        .map(|i| model.state_name(i).into_owned())
        .collect();
    let state = |name: &str| {
        names
            .iter()
            .position(|n| n == name)
            .map(|i| Target::State(i, name.to_string()))
    };
    if let Some(name) = key.strip_prefix("initial.") {
        return state(name).with_context(|| {
            format!(
                "{flag} {key}: no state component '{name}' (allowed: {})",
                names.join(", ")
            )
        });
    }
    if let Some(spec) = scenario.params.specs().iter().find(|s| s.key == key) {
        return Ok(Target::Param(*spec));
    }
    state(key).with_context(|| {
        format!(
            "{flag} {key}: unknown key (parameters: {}; initial state: {})",
            scenario.params.allowed(),
            names.join(", ")
        )
    })
}

/// Check a value a key will take: parameters against their range.
pub fn check_value(flag: &str, target: &Target, value: f64) -> anyhow::Result<()> {
    if let Target::Param(spec) = target {
        spec.check(value).with_context(|| flag.to_string())?;
    }
    Ok(())
}

/// Where the points come from.
#[derive(Debug, Clone, PartialEq)]
enum Source {
    /// The cartesian grid of ranges (the last varies fastest).
    Grid(Vec<Range>),
    /// Explicit rows, in file order.
    List(Vec<Vec<f64>>),
}

/// The points of a sweep: keys, what they set, and the values of point `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    /// The keys, in column order.
    pub keys: Vec<String>,
    /// What each key sets.
    pub targets: Vec<Target>,
    source: Source,
    len: usize,
}

impl Points {
    /// The grid of `--vary` ranges; keys must be distinct and parameter values in range.
    pub fn grid(flag: &str, ranges: Vec<Range>, scenario: &Scenario) -> anyhow::Result<Self> {
        let mut targets = Vec::new();
        let mut len: usize = 1;
        for (k, r) in ranges.iter().enumerate() {
            if ranges[..k].iter().any(|o| o.key == r.key) {
                bail!("{flag} {}: the key is varied twice", r.key);
            }
            let t = resolve(flag, &r.key, scenario)?;
            let shown = format!("{flag} {}={}:{}:{}", r.key, r.start, r.stop, r.count);
            check_value(&shown, &t, r.start)?;
            check_value(&shown, &t, r.stop)?;
            targets.push(t);
            len = len
                .checked_mul(r.count)
                .with_context(|| format!("{flag}: the grid has too many points"))?;
        }
        Ok(Self {
            keys: ranges.iter().map(|r| r.key.clone()).collect(),
            targets,
            source: Source::Grid(ranges),
            len,
        })
    }

    /// The rows of a CSV file whose header names the keys.
    pub fn list(path: &Path, scenario: &Scenario) -> anyhow::Result<Self> {
        let shown = path.display();
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .with_context(|| format!("--list {shown}"))?;
        let keys: Vec<String> = reader
            .headers()
            .with_context(|| format!("--list {shown}: no header row"))?
            .iter()
            .map(str::to_string)
            .collect();
        if keys.is_empty() || keys.iter().any(String::is_empty) {
            bail!("--list {shown}: the header must name the keys, e.g. slope,theta_dot");
        }
        let flag = format!("--list {shown}");
        let mut targets = Vec::new();
        for (k, key) in keys.iter().enumerate() {
            if keys[..k].contains(key) {
                bail!("{flag}: column {key} appears twice");
            }
            targets.push(resolve(&flag, key, scenario)?);
        }
        let mut rows = Vec::new();
        for (n, record) in reader.records().enumerate() {
            let line = n + 2;
            let record = record.with_context(|| format!("{flag} line {line}"))?;
            if record.len() != keys.len() {
                bail!(
                    "{flag} line {line}: {} values, the header has {}",
                    record.len(),
                    keys.len()
                );
            }
            let mut row = Vec::with_capacity(keys.len());
            for ((field, key), t) in record.iter().zip(&keys).zip(&targets) {
                let v: f64 = match field.parse() {
                    Ok(v) if f64::is_finite(v) => v,
                    _ => bail!("{flag} line {line}: {key} '{field}' is not a finite number"),
                };
                check_value(&format!("{flag} line {line}"), t, v)?;
                row.push(v);
            }
            rows.push(row);
        }
        if rows.is_empty() {
            bail!("--list {shown}: no points (one row per point after the header)");
        }
        Ok(Self {
            keys,
            targets,
            len: rows.len(),
            source: Source::List(rows),
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The values of point `i`, in key order.
    pub fn values(&self, i: usize) -> Vec<f64> {
        match &self.source {
            Source::List(rows) => rows[i].clone(),
            Source::Grid(ranges) => {
                let mut rest = i;
                let mut values = vec![0.0; ranges.len()];
                for (k, r) in ranges.iter().enumerate().rev() {
                    values[k] = r.value(rest % r.count);
                    rest /= r.count;
                }
                values
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_axis_varies_fastest_and_ends_exactly() {
        let s = Scenario::builtin("rimless-wheel").unwrap();
        let ranges = vec![
            parse_range("--vary", "slope=0.05:0.1:2").unwrap(),
            parse_range("--vary", "theta_dot=1:2:3").unwrap(),
        ];
        let p = Points::grid("--vary", ranges, &s).unwrap();
        assert_eq!(p.len(), 6);
        assert_eq!(p.values(0), [0.05, 1.0]);
        assert_eq!(p.values(1), [0.05, 1.5]);
        assert_eq!(p.values(5), [0.1, 2.0]);
        let r = parse_range("--vary", "slope=0:0.3:4").unwrap();
        assert_eq!(r.value(3), 0.3);
    }

    #[test]
    fn malformed_ranges_say_what_is_allowed() {
        for (text, needle) in [
            ("slope=0:0.1", "KEY=START:STOP:COUNT"),
            ("slope", "KEY=START:STOP:COUNT"),
            ("slope=0:x:3", "STOP 'x'"),
            ("slope=0:0.1:0", "at least 1"),
            ("slope=0:0.1:2.5", "whole number"),
        ] {
            let e = parse_range("--vary", text).unwrap_err().to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }
}
