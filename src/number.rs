//! Settings files written by people put `2` where a float is meant (`c1 = 2`):
//! a serde helper that reads a TOML integer or float into an `f64`.

use std::fmt;

use serde::Deserializer;
use serde::de::{self, Visitor};

/// Deserialize an `f64` from an integer or a float
/// (`#[serde(deserialize_with = "crate::number::any_f64")]`).
pub fn any_f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    struct V;
    impl Visitor<'_> for V {
        type Value = f64;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a number")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
    }
    d.deserialize_any(V)
}

/// Check that a setting is a finite number within `lo..=hi`.
pub fn check_range(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if !v.is_finite() || v < lo || v > hi {
        return Err(format!("{name} must be a number in {lo}..={hi}, got {v}"));
    }
    Ok(())
}

/// Check that a count that depends on another setting is at most that
/// setting's value, naming both as the user wrote them.
pub fn check_at_most(name: &str, v: usize, other: &str, limit: usize) -> Result<(), String> {
    if v > limit {
        return Err(format!(
            "{name} = {v} is more than {other} = {limit}; {name} must be at most {other}"
        ));
    }
    Ok(())
}

/// Check that a count is within `lo..=hi`.
pub fn check_count(name: &str, v: usize, lo: usize, hi: usize) -> Result<(), String> {
    if v < lo || v > hi {
        return Err(format!("{name} must be in {lo}..={hi}, got {v}"));
    }
    Ok(())
}
