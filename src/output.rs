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

/// A NumPy `.npy` file (format version 1.0) holding `data`, little-endian f64 in C order,
/// with the given `shape`: the magic string, the header dictionary padded with spaces to a
/// multiple of 64 bytes and ended by a newline, then the values
/// (<https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>).
pub fn npy(shape: &[usize], data: &[f64]) -> Vec<u8> {
    debug_assert_eq!(shape.iter().product::<usize>(), data.len());
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let dims = if dims.len() == 1 {
        format!("{},", dims[0])
    } else {
        dims.join(", ")
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({dims}), }}");
    // magic (6) + version (2) + header length (2) + header + '\n', to a multiple of 64.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 8 * data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    let len = u16::try_from(header.len()).expect("a header of a few dimensions fits in u16");
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for x in data {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}

/// The style of a march's progress bar (`simulate`, `mixture simulate`), whose position
/// counts thousandths of the way to `xi_end`: the label, the bar, the percentage and the
/// station it is heading for, and the time left.
pub fn march_style(bar: &indicatif::ProgressBar, label: &str, xi_end: f64) {
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix} {bar:40} {percent}% of the march to xi = {msg} ({eta} left)",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_prefix(label.to_string());
    bar.set_message(xi_end.to_string());
}
