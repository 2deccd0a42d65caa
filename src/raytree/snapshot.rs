//! A stable, rounded form of a ray tree for snapshot tests.

use super::RayTree;
use serde_json::Value;

/// Significant digits kept by [`RayTree::snapshot`].
pub const SNAPSHOT_DIGITS: i32 = 6;

impl RayTree {
    /// The tree as JSON with every float rounded to [`SNAPSHOT_DIGITS`] significant digits
    /// (and `-0` written as `0`), so that snapshots survive last-bit differences between
    /// compilers and platforms. Use it with `insta::assert_json_snapshot!`.
    #[must_use]
    pub fn snapshot(&self) -> Value {
        let mut value = serde_json::to_value(self).unwrap_or(Value::Null);
        round_floats(&mut value, SNAPSHOT_DIGITS);
        value
    }
}

/// Rounds `x` to `digits` significant digits (through its decimal form, so that the
/// printed value carries no binary noise).
#[must_use]
pub fn round_significant(x: f64, digits: i32) -> f64 {
    if !x.is_finite() {
        return x;
    }
    let text = format!("{:.*e}", (digits - 1).max(0) as usize, x);
    let r: f64 = text.parse().unwrap_or(x);
    if r == 0.0 { 0.0 } else { r }
}

pub(super) fn round_floats(value: &mut Value, digits: i32) {
    match value {
        Value::Number(n) if n.is_f64() => {
            if let Some(x) = n.as_f64().map(|x| round_significant(x, digits))
                && let Some(r) = serde_json::Number::from_f64(x)
            {
                *n = r;
            }
        }
        Value::Array(items) => items.iter_mut().for_each(|v| round_floats(v, digits)),
        Value::Object(map) => map.values_mut().for_each(|v| round_floats(v, digits)),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::round_significant;

    #[test]
    fn rounds_to_significant_digits() {
        assert_eq!(round_significant(0.123456789, 6), 0.123457);
        assert_eq!(round_significant(123456.789, 6), 123457.0);
        assert_eq!(round_significant(-1.0e-9 * 1.23456789, 3), -1.23e-9);
        assert_eq!(round_significant(-0.0, 6).to_bits(), 0.0f64.to_bits());
        assert_eq!(round_significant(0.1 + 0.2, 6), 0.3);
    }
}
