//! Range checks shared by the settings of every solver, with errors that
//! name the setting as the user wrote it.

/// A setting out of its range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingError {
    #[error("{name} must be a number in {}..={}, got {}", crate::text::number(*lo), crate::text::number(*hi), crate::text::number(*got))]
    Range {
        name: &'static str,
        lo: f64,
        hi: f64,
        got: f64,
    },
    #[error("{name} must be in {lo}..={hi}, got {got}")]
    Count {
        name: &'static str,
        lo: usize,
        hi: usize,
        got: usize,
    },
    #[error("{name} must be a number {within}, got {}", crate::text::number(*got))]
    Within {
        name: &'static str,
        within: &'static str,
        got: f64,
    },
    #[error("{name} = {got} is more than {other} = {limit}; {name} must be at most {other}")]
    AtMost {
        name: &'static str,
        got: usize,
        other: &'static str,
        limit: usize,
    },
}

/// Check that a setting is a finite number within `lo..=hi`.
pub fn check_range(name: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), SettingError> {
    if !v.is_finite() || v < lo || v > hi {
        return Err(SettingError::Range {
            name,
            lo,
            hi,
            got: v,
        });
    }
    Ok(())
}

/// Check that a count that depends on another setting is at most that
/// setting's value, naming both as the user wrote them.
pub fn check_at_most(
    name: &'static str,
    v: usize,
    other: &'static str,
    limit: usize,
) -> Result<(), SettingError> {
    if v > limit {
        return Err(SettingError::AtMost {
            name,
            got: v,
            other,
            limit,
        });
    }
    Ok(())
}

/// Check that a count is within `lo..=hi`.
pub fn check_count(name: &'static str, v: usize, lo: usize, hi: usize) -> Result<(), SettingError> {
    if v < lo || v > hi {
        return Err(SettingError::Count {
            name,
            lo,
            hi,
            got: v,
        });
    }
    Ok(())
}
