//! Range checks shared by the settings of every solver, with messages that
//! name the setting as the user wrote it.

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
