//! JSON helpers: numbers as plain JSON numbers, infinite distances as the string
//! "infinity", absent quantities as null, and never NaN.

use serde_json::Value;

/// A number for the JSON contract: finite as a number, +inf as "infinity".
pub fn num(x: f64) -> Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else if x == f64::INFINITY {
        Value::String("infinity".into())
    } else {
        // NaN or -inf never reaches the output: the library returns errors instead.
        Value::Null
    }
}

/// An optional number.
pub fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

/// The identity of a flux in every command's JSON: `{"family": NAME, "parameters": {..}}`.
pub fn flux_json(flux: &segflux_generic::ExprFlux) -> Value {
    let params: serde_json::Map<String, Value> = flux
        .parameters()
        .iter()
        .map(|(k, v)| (k.clone(), num(*v)))
        .collect();
    serde_json::json!({ "family": flux.family(), "parameters": params })
}

/// A number for text output: shortest round-trip digits, in scientific form when very
/// small or very large (no `0.000000000000` for 1e-31, no 300-digit decimals).
pub fn text(x: f64) -> String {
    segflux_generic::error::Num(x).to_string()
}
