//! The concentration colour map: YlGnBu-like, with luminance falling monotonically from
//! phi = 0 to phi = 1 (so it survives greyscale printing), stopping short of dark blue so
//! black waves and characteristics read on every band, and stretched near phi = 0 so a
//! small inflow concentration (figure 7(a), phi0 = 0.08) is told from pure large grains.
//! The pure states phi = 0 (white) and phi = 1 (a deeper blue) have colours of their own,
//! so a mixture near 1 (the non-centred fan DEFD) is told from the pure layer below it.

use crate::scene::Rgba;

/// Stops of the map on the stretched scale.
const STOPS: [(f64, [f64; 3]); 6] = [
    (0.0, [255.0, 255.0, 217.0]),
    (0.15, [237.0, 248.0, 177.0]),
    (0.35, [199.0, 233.0, 180.0]),
    (0.55, [127.0, 205.0, 187.0]),
    (0.75, [65.0, 182.0, 196.0]),
    (1.0, [55.0, 150.0, 192.0]),
];
/// The colour of pure large particles, phi = 0.
pub const PURE_LARGE: Rgba = Rgba::rgb(255, 255, 255);
/// The colour of pure small particles, phi = 1 (luminance 0.38: black lines still read).
pub const PURE_SMALL: Rgba = Rgba::rgb(35, 95, 170);
/// Concentrations this close to 0 or 1 are the pure states (far below any band width,
/// far above the rounding of the exact solutions' constant states).
pub const PURE_TOL: f64 = 1e-9;

/// The colour class of a constant state: 0 pure large, 1 + band for mixtures,
/// `levels + 1` pure small.
pub fn class(phi: f64, levels: usize) -> usize {
    if phi <= PURE_TOL {
        0
    } else if phi >= 1.0 - PURE_TOL {
        levels + 1
    } else {
        1 + band(phi, levels)
    }
}

/// The colour of a class (see [`class`]).
pub fn class_color(k: usize, levels: usize) -> Rgba {
    if k == 0 {
        PURE_LARGE
    } else if k > levels {
        PURE_SMALL
    } else {
        concentration_color((k as f64 - 0.5) / levels as f64, levels)
    }
}
/// The stretch v -> v^STRETCH spreads the low concentrations over more colours.
const STRETCH: f64 = 0.75;

/// The colour at a point of the continuous map, `v` in [0, 1].
pub fn map_color(v: f64) -> Rgba {
    let v = v.clamp(0.0, 1.0).powf(STRETCH);
    let i = STOPS
        .iter()
        .rposition(|s| s.0 <= v)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let t = (v - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + t * (b.1[k] - a.1[k])).round() as u8;
    Rgba::rgb(c(0), c(1), c(2))
}

/// The band of `phi` among `levels` equal bands of [0, 1].
pub fn band(phi: f64, levels: usize) -> usize {
    let n = levels.max(1);
    ((phi * n as f64).floor().max(0.0) as usize).min(n - 1)
}

/// The colour of the band containing `phi` (the filled contour's colour).
pub fn concentration_color(phi: f64, levels: usize) -> Rgba {
    let n = levels.max(1);
    map_color((band(phi, n) as f64 + 0.5) / n as f64)
}

/// Relative luminance (ITU-R BT.709 on the sRGB values), for the greyscale check.
pub fn luminance(c: Rgba) -> f64 {
    (0.2126 * c.r as f64 + 0.7152 * c.g as f64 + 0.0722 * c.b as f64) / 255.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Adjacent bands must differ in grey by at least this (1 % of the range: visible on
    /// print; the bands of pure and 0.08 concentration are three bands apart).
    const MIN_GREY_STEP: f64 = 0.01;

    #[test]
    fn greyscale_falls_monotonically() {
        let g: Vec<f64> = (0..20)
            .map(|k| luminance(concentration_color((k as f64 + 0.5) / 20.0, 20)))
            .collect();
        for w in g.windows(2) {
            assert!(w[0] - w[1] > MIN_GREY_STEP, "{g:?}");
        }
        // Dark end light enough for black lines (luminance above 0.4), and the pure
        // states distinct in grey from the bands next to them.
        assert!(g[19] > 0.4);
        assert!(g[19] - luminance(PURE_SMALL) > 0.05);
        assert!(luminance(PURE_LARGE) - g[0] > 0.02);
    }
}
