//! Checks of single values that name the key and the value.

use crate::error::SpecError;

/// `v` is finite.
pub(crate) fn finite(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite"))
    }
}

pub(crate) fn positive(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite and > 0"))
    }
}

pub(crate) fn non_negative(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be finite and >= 0"))
    }
}

pub(crate) fn unit_interval(key: &str, v: f64) -> Result<(), SpecError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be in [0, 1]"))
    }
}

pub(crate) fn poisson(key: &str, v: f64) -> Result<(), SpecError> {
    if v.is_finite() && v > -1.0 && v <= 0.5 {
        Ok(())
    } else {
        Err(SpecError::invalid(
            key,
            v,
            "a Poisson ratio must be in (-1, 0.5]",
        ))
    }
}
