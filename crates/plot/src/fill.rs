//! The filled contour of an exact solution as polygons bounded by its waves.
//!
//! The domain is cut into vertical strips at stations that include every key point, so
//! the sequence of pieces of the exact profile (constant states, centred and non-centred
//! fans, `segflux_generic::Profile`) is the same at both ends of a strip; where it is not
//! (a wave leaving through the base or the surface between stations), the strip is halved
//! until it is. In each strip every piece becomes one quadrilateral per concentration
//! band: its corners are the exact break points of the profile (points on the waves) and,
//! inside fans, the exact positions of the band levels (on a centred fan the level phi is
//! the straight characteristic psi = psi_c - S_r F'(phi)(xi - xi_c), (5.7), (6.2)). All
//! quadrilaterals of a band are drawn as one path, so there are no seams or cell steps:
//! the only approximation is a chord between neighbouring stations, far below a line
//! width at the default station count.

use segflux_generic::{Field, Flux, Law, Profile, VelocityProfile};

use crate::palette::{class, class_color};
use crate::scene::Item;

/// Stations across a panel (besides the key points): a chord of a wave between two
/// stations departs from the wave by far less than the width of the wave's line.
pub const STATIONS: usize = 160;
/// Halvings of a strip whose two ends have different piece sequences.
const MAX_SPLIT: usize = 6;
/// Bisection steps locating a band level inside a fan without a closed form.
const LEVEL_BISECT: usize = 40;
/// Relative inset of a strip's end stations from its ends (the profile at a key point
/// itself is degenerate).
const INSET: f64 = 1e-7;

/// One column: for each piece, the psi interval of each band (empty bands have equal
/// ends), and the piece's kind.
struct Column {
    xi: f64,
    pieces: Vec<(u8, Vec<(f64, f64)>)>,
}

fn law_kind(l: &Law) -> u8 {
    match l {
        Law::Constant { .. } => 0,
        Law::CentredFan { .. } => 1,
        _ => 2,
    }
}

fn column<S: Field, F: Flux + ?Sized>(sol: &S, flux: &F, xi: f64, levels: usize) -> Option<Column> {
    let p: Profile = sol.profile_at(flux, xi).ok()?;
    let mut pieces = Vec::with_capacity(p.pieces.len());
    for q in &p.pieces {
        let (lo, hi) = (q.psi_lo, q.psi_hi);
        // Classes: 0 pure large, 1..=levels the bands, levels + 1 pure small.
        let mut bands = vec![(lo, lo); levels + 2];
        match &q.law {
            Law::Constant { phi } => {
                bands[class(*phi, levels)] = (lo, hi);
            }
            law => {
                if hi <= lo {
                    pieces.push((law_kind(law), bands));
                    continue;
                }
                let a = sol.eval_law(flux, law, xi, lo).ok()?;
                let b = sol.eval_law(flux, law, xi, hi).ok()?;
                let (pmin, pmax) = (a.min(b), a.max(b));
                let rising = b >= a;
                // psi of the level `l` in the piece (phi monotone across the piece).
                let at = |l: f64| -> f64 {
                    if l <= pmin {
                        return if rising { lo } else { hi };
                    }
                    if l >= pmax {
                        return if rising { hi } else { lo };
                    }
                    if let Law::CentredFan { centre, .. } = law {
                        let y = centre.psi - sol.sr() * flux.df(l) * (xi - centre.xi);
                        return y.clamp(lo, hi);
                    }
                    let (mut u, mut v) = (lo, hi);
                    for _ in 0..LEVEL_BISECT {
                        let m = 0.5 * (u + v);
                        let phi = sol.eval_law(flux, law, xi, m).unwrap_or(f64::NAN);
                        if (phi < l) == rising {
                            u = m;
                        } else {
                            v = m;
                        }
                    }
                    0.5 * (u + v)
                };
                let cuts: Vec<f64> = (0..=levels).map(|k| at(k as f64 / levels as f64)).collect();
                for (k, bnd) in bands[1..=levels].iter_mut().enumerate() {
                    let (u, v) = (cuts[k], cuts[k + 1]);
                    *bnd = (u.min(v), u.max(v));
                }
            }
        }
        pieces.push((law_kind(&q.law), bands));
    }
    Some(Column { xi, pieces })
}

fn same_shape(a: &Column, b: &Column) -> bool {
    a.pieces.len() == b.pieces.len() && a.pieces.iter().zip(&b.pieces).all(|(p, q)| p.0 == q.0)
}

/// The band polygons of an exact solution over [x0, x1] x [0, 1], in (xi, psi) or,
/// through `velocity`, in (x, z); `stops` are stations that must be strip ends (the
/// key points).
pub fn bands<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    (x0, x1): (f64, f64),
    stops: &[f64],
    levels: usize,
    velocity: Option<&VelocityProfile>,
) -> Vec<Item> {
    let span = x1 - x0;
    let mut xs: Vec<f64> = (0..=STATIONS)
        .map(|i| x0 + span * i as f64 / STATIONS as f64)
        .collect();
    xs.extend(stops.iter().copied().filter(|x| *x > x0 && *x < x1));
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * span.max(1.0));
    let y = |psi: f64| match velocity {
        Some(v) => v.z(psi.clamp(0.0, 1.0)).unwrap_or(f64::NAN),
        None => psi,
    };
    let mut polys: Vec<Vec<Vec<(f64, f64)>>> = vec![Vec::new(); levels + 2];
    let mut emit = |a: &Column, b: &Column| {
        for (pa, pb) in a.pieces.iter().zip(&b.pieces) {
            for (k, (ba, bb)) in pa.1.iter().zip(&pb.1).enumerate() {
                if ba.1 - ba.0 <= 0.0 && bb.1 - bb.0 <= 0.0 {
                    continue;
                }
                let quad = vec![
                    (a.xi, y(ba.0)),
                    (b.xi, y(bb.0)),
                    (b.xi, y(bb.1)),
                    (a.xi, y(ba.1)),
                ];
                if quad.iter().all(|p| p.1.is_finite()) {
                    polys[k].push(quad);
                }
            }
        }
    };
    for w in xs.windows(2) {
        strip(sol, flux, w[0], w[1], levels, 0, &mut emit);
    }
    polys
        .into_iter()
        .enumerate()
        .filter(|(_, p)| !p.is_empty())
        .map(|(k, p)| Item::Fill {
            polys: p,
            fill: class_color(k, levels),
            hatch: None,
        })
        .collect()
}

fn strip<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    a: f64,
    b: f64,
    levels: usize,
    depth: usize,
    emit: &mut impl FnMut(&Column, &Column),
) {
    let d = INSET * (b - a);
    let (Some(ca), Some(cb)) = (
        column(sol, flux, a + d, levels),
        column(sol, flux, b - d, levels),
    ) else {
        return;
    };
    if same_shape(&ca, &cb) {
        // Stretch the inset stations back to the strip's ends.
        let ca = Column { xi: a, ..ca };
        let cb = Column { xi: b, ..cb };
        emit(&ca, &cb);
        return;
    }
    if depth >= MAX_SPLIT {
        // Two half-strips, each with its own end's profile (a step far below a line
        // width after this many halvings).
        let m = 0.5 * (a + b);
        let left = Column {
            xi: a,
            pieces: ca.pieces.clone(),
        };
        emit(&left, &Column { xi: m, ..ca });
        let mid = Column {
            xi: m,
            pieces: cb.pieces.clone(),
        };
        emit(&mid, &Column { xi: b, ..cb });
        return;
    }
    let m = 0.5 * (a + b);
    strip(sol, flux, a, m, levels, depth + 1, emit);
    strip(sol, flux, m, b, levels, depth + 1, emit);
}
