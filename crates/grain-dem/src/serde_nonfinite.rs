//! Serde for f64 fields that may be infinite (a rigid grain's K_s, an unlimited merge radius):
//! JSON has no infinity, so non-finite values are written as the strings "inf", "-inf" and
//! "nan"; finite ones stay numbers and round-trip exactly.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serializer};

/// Writes `value` as a number, or as "inf", "-inf" or "nan".
pub(crate) fn serialize<S: Serializer>(value: &f64, s: S) -> Result<S::Ok, S::Error> {
    if value.is_finite() {
        s.serialize_f64(*value)
    } else if value.is_nan() {
        s.serialize_str("nan")
    } else if *value > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_str("-inf")
    }
}

/// Reads what [`serialize`] wrote.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Number {
        Finite(f64),
        Named(String),
    }
    match Number::deserialize(d)? {
        Number::Finite(v) => Ok(v),
        Number::Named(name) => match name.as_str() {
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            "nan" => Ok(f64::NAN),
            other => Err(D::Error::custom(format!("`{other}` is not a number, inf, -inf or nan"))),
        },
    }
}
