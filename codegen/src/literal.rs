//! Float literals: the shortest text that reads back to the same value in the target
//! precision, shared by every backend.

use crate::error::CodegenError;
use crate::options::Precision;

/// A literal as text: shortest round trip in the target precision, exponent form for very small
/// or large magnitudes (Rust's `{:?}`).
pub fn literal_text(v: f64, precision: Precision) -> Result<String, CodegenError> {
    let text = match precision {
        Precision::F64 => format!("{v:?}"),
        Precision::F32 => format!("{:?}", v as f32),
    };
    let back = match precision {
        Precision::F64 => v,
        Precision::F32 => f64::from(v as f32),
    };
    if back.is_finite() {
        Ok(text)
    } else {
        Err(CodegenError::NonFinite(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_round_trip_in_their_precision() {
        for v in [0.1, -2.5, 1e-300, 6.02e23, 1.0 / 3.0, -0.0, 5e-324] {
            let text = literal_text(v, Precision::F64).unwrap();
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v}: {text}"
            );
            let text = literal_text(v, Precision::F32).unwrap();
            assert_eq!(
                text.parse::<f32>().unwrap().to_bits(),
                (v as f32).to_bits(),
                "{text}"
            );
        }
    }

    #[test]
    fn literals_are_shortest_and_always_have_a_point_or_exponent() {
        assert_eq!(literal_text(0.1, Precision::F64).unwrap(), "0.1");
        assert_eq!(literal_text(0.1, Precision::F32).unwrap(), "0.1");
        assert_eq!(
            literal_text(1.0 / 3.0, Precision::F32).unwrap(),
            "0.33333334"
        );
        assert_eq!(literal_text(2.0, Precision::F64).unwrap(), "2.0");
        assert_eq!(literal_text(1e-7, Precision::F64).unwrap(), "1e-7");
        assert_eq!(literal_text(1e20, Precision::F64).unwrap(), "1e20");
    }

    #[test]
    fn values_without_a_finite_literal_are_refused() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(matches!(
                literal_text(v, Precision::F64),
                Err(CodegenError::NonFinite(_))
            ));
        }
        // Finite in f64, infinite once rounded to f32.
        assert!(matches!(
            literal_text(1e39, Precision::F32),
            Err(CodegenError::NonFinite(_))
        ));
        assert!(literal_text(1e39, Precision::F64).is_ok());
    }
}
