//! The hyperbolicity map of a mixture: its wave speeds over the simplex, each composition
//! classed strictly hyperbolic, non-strictly hyperbolic or elliptic ([`crate::speeds()`]).
//!
//! Gray & Ancey (2011, J. Fluid Mech. 678, section 4) show that constant pairwise rates
//! that increase with the size ratio give a hyperbolic ternary system, and that rates that
//! do not can give regions where the wave speeds are complex. This module measures that for
//! any mixture:
//!
//! * **the lattice**: the compositions k / M (k in N^N, sum k = M), boundary included,
//!   each classed; their counts, the range of the wave speeds, and the most elliptic
//!   composition (largest |Im lambda|, the growth rate per unit wavenumber of the
//!   Hadamard instability);
//! * **the elliptic fraction**: the fraction of the simplex's area (volume for N > 3) with
//!   complex speeds, estimated by the midpoint rule on a partition into equal sub-simplices:
//!   for N = 3 all (M + 1)^2 triangles of the simplex cut in M + 1 along each edge (the
//!   centroids (k + 1/3) / (M + 1), sum k = M, of the upright ones and (k + 2/3) / (M + 1),
//!   sum k = M - 1, of the inverted ones); for N > 3 the upright sub-simplices only, whose
//!   centroids (k + 1/N) / (M + 1) sample the simplex uniformly. The error is O(1/M) along
//!   the boundary of the elliptic region;
//! * **umbilic points**: compositions where two wave speeds coincide at an isolated point
//!   (not along the boundary curve of an elliptic region, where they also coincide). For
//!   N = 3 they are searched on the edges of the simplex, where the speeds are always real
//!   (the edge's own binary speed and the absent species' velocity, Phi_m = phi_m h_m
//!   giving the eigenvalue h_m), by locating every sign change of their difference on a
//!   grid of [`EDGE_SAMPLES`] points and bisecting it to rounding; and in the interior as
//!   lattice points classed non-strict whose lattice neighbours are all strictly
//!   hyperbolic. Each is reported with whether the Jacobian is a multiple of the identity
//!   there (an umbilic point proper) or a Jordan block (the eigenvectors coincide too).
//!   For N > 3 only the interior lattice criterion is applied.

use faer::c64;
use serde::{Deserialize, Serialize};

use crate::error::{composition_text, Result};
use crate::law::{for_each_lattice_point, lattice_divisions};
use crate::mixture::{reduce, Mixture};
use crate::speeds::{classify, eigenvalues, Class, REPEATED_RTOL_2X2};

/// Lattice divisions M used by default: N = 3 takes M = 200 (20 301 compositions and 40 401
/// triangles, milliseconds with the closed-form eigenvalues); larger N the largest M with at
/// most [`DEFAULT_POINTS`] compositions (faer's eigenvalues cost ~1 us each).
pub fn default_divisions(n: usize) -> usize {
    if n <= 3 {
        200
    } else {
        lattice_divisions(n, DEFAULT_POINTS)
    }
}

/// Most lattice compositions of the default map beyond three species.
pub const DEFAULT_POINTS: usize = 20_000;
/// Grid points per edge in the search for coinciding speeds (N = 3): finer than any lattice
/// of the map, so a coincidence between two lattice points is not missed unless the
/// difference of the speeds changes sign twice within 1/4096.
pub const EDGE_SAMPLES: usize = 4096;
/// Bisection steps on an edge: 60 halvings of 1/4096 reach below 1e-20, past rounding.
const BISECTION_STEPS: usize = 60;
/// Two umbilic points closer than this (in every concentration) are one (the edge search
/// and the lattice can find the same point; two edges meet at a vertex).
const UMBILIC_MERGE: f64 = 1e-9;

/// One classed composition of the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// The composition.
    pub composition: Vec<f64>,
    /// Its class.
    pub class: Class,
    /// Eigenvalues (real, imaginary), real parts ascending, times S_r = 1.
    pub speeds: Vec<(f64, f64)>,
}

/// An isolated composition where two wave speeds coincide.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Umbilic {
    /// The composition.
    pub composition: Vec<f64>,
    /// The repeated speed (times S_r = 1).
    pub speed: f64,
    /// Whether the reduced Jacobian is a multiple of the identity there (every direction
    /// an eigenvector); otherwise it is a Jordan block.
    pub diagonalisable: bool,
    /// Where it was found: `edge` (root of the speed difference on an edge of the simplex)
    /// or `lattice` (an isolated non-strict lattice point).
    pub found_on: String,
}

/// The most elliptic composition of the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MostElliptic {
    /// The composition.
    pub composition: Vec<f64>,
    /// Largest |Im lambda| there (times S_r = 1).
    pub imaginary: f64,
}

/// The hyperbolicity map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hyperbolicity {
    /// Lattice divisions M.
    pub divisions: usize,
    /// Lattice compositions classed strictly hyperbolic, non-strictly, elliptic.
    pub counts: [usize; 3],
    /// No composition sampled (lattice and centroids) has complex speeds.
    pub hyperbolic: bool,
    /// Area fraction of the simplex with complex speeds (the midpoint rule of the module
    /// docs).
    pub elliptic_fraction: f64,
    /// The composition with the largest |Im lambda|, if any is elliptic.
    pub most_elliptic: Option<MostElliptic>,
    /// Isolated coincidences of two speeds.
    pub umbilic: Vec<Umbilic>,
    /// Segments of the simplex's edges along which two speeds coincide (N = 3), as their
    /// end compositions: equal rates make a whole edge non-strictly hyperbolic.
    pub coincident_segments: Vec<(Vec<f64>, Vec<f64>)>,
    /// Smallest and largest real part of a wave speed over the lattice (times S_r = 1).
    pub speed_range: (f64, f64),
    /// Every lattice composition with its class and speeds (for the figures).
    pub samples: Vec<Sample>,
}

/// The speeds of `mix` at `phi` (the reduced Jacobian's eigenvalues), classed.
fn classed(mix: &Mixture, phi: &[f64]) -> Result<crate::speeds::Speeds> {
    let n = mix.len();
    let j = reduce(&mix.jacobian(phi), n);
    let ev = eigenvalues(&j, n - 1, || composition_text(mix.species(), phi))?;
    Ok(classify(ev, n - 1))
}

/// Largest lattice divisions [`analyse_checked`] accepts: 2000 gives two million
/// compositions for three species (a few seconds), far finer than any feature the map
/// shows.
pub const MAX_DIVISIONS: usize = 2000;

/// Bytes a lattice composition of one species costs in the map (its composition, class
/// and speeds).
const BYTES_PER_SAMPLE_SPECIES: u128 = 64;

/// The hyperbolicity map of `mix` on the lattice of `divisions` ([`default_divisions`]
/// when `None`), after checking the request: divisions in [1, [`MAX_DIVISIONS`]] and a
/// lattice that fits in memory. The one entry point of the command line and Python.
///
/// # Errors
/// [`crate::Error::Generic`] with `BadArgument` (field `divisions`) or `TooLarge`; those of
/// [`analyse`].
pub fn analyse_checked(mix: &Mixture, divisions: Option<usize>) -> Result<Hyperbolicity> {
    let divisions = match divisions {
        Some(d) if !(1..=MAX_DIVISIONS).contains(&d) => {
            return Err(segflux_generic::Error::BadArgument {
                field: "divisions".into(),
                text: d.to_string(),
                reason: format!("it must lie in [1, {MAX_DIVISIONS}]"),
            }
            .into())
        }
        Some(d) => d,
        None => default_divisions(mix.len()),
    };
    let points = crate::law::lattice_points(mix.len(), divisions);
    segflux_generic::input::check_memory(
        "divisions",
        points,
        BYTES_PER_SAMPLE_SPECIES * mix.len() as u128,
    )?;
    analyse(mix, divisions)
}

/// The hyperbolicity map of `mix` on the lattice of `divisions` (see the module docs).
pub fn analyse(mix: &Mixture, divisions: usize) -> Result<Hyperbolicity> {
    let n = mix.len();
    let m = divisions.max(1);
    let mut samples = Vec::new();
    let mut err = None;
    for_each_lattice_point(n, m, |phi| {
        if err.is_some() {
            return;
        }
        match classed(mix, phi) {
            Ok(sp) => samples.push(Sample {
                composition: phi.to_vec(),
                class: sp.class,
                speeds: sp.eigenvalues.iter().map(|z| (z.re, z.im)).collect(),
            }),
            Err(e) => err = Some(e),
        }
    });
    if let Some(e) = err {
        return Err(e);
    }
    let mut counts = [0usize; 3];
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut most: Option<MostElliptic> = None;
    let mut consider = |phi: &[f64], class: Class, speeds: &[(f64, f64)]| {
        if class == Class::Elliptic {
            let im = speeds.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
            if most.as_ref().is_none_or(|m| im > m.imaginary) {
                most = Some(MostElliptic {
                    composition: phi.to_vec(),
                    imaginary: im,
                });
            }
        }
    };
    for s in &samples {
        counts[match s.class {
            Class::Strict => 0,
            Class::NonStrict => 1,
            Class::Elliptic => 2,
        }] += 1;
        for &(re, _) in &s.speeds {
            range = (range.0.min(re), range.1.max(re));
        }
        consider(&s.composition, s.class, &s.speeds);
    }
    // The elliptic fraction from the centroids of equal sub-simplices.
    let (mut total, mut elliptic) = (0usize, 0usize);
    let mut centroid = |shift: f64, sum: usize| -> Result<()> {
        let mut err = None;
        for_each_lattice_point(n, sum.max(1), |k| {
            if err.is_some() {
                return;
            }
            // k here is a lattice composition of `sum`: scale back to integers.
            let phi: Vec<f64> = k
                .iter()
                .map(|&x| (x * sum as f64 + shift) / (m + 1) as f64)
                .collect();
            match classed(mix, &phi) {
                Ok(sp) => {
                    total += 1;
                    if sp.class == Class::Elliptic {
                        elliptic += 1;
                        let speeds: Vec<(f64, f64)> =
                            sp.eigenvalues.iter().map(|z| (z.re, z.im)).collect();
                        consider(&phi, sp.class, &speeds);
                    }
                }
                Err(e) => err = Some(e),
            }
        });
        err.map_or(Ok(()), Err)
    };
    centroid(1.0 / n as f64, m)?;
    if n == 3 && m >= 1 {
        centroid(2.0 / 3.0, m - 1)?;
    }
    let elliptic_fraction = if total > 0 {
        elliptic as f64 / total as f64
    } else {
        0.0
    };
    let mut umbilic = Vec::new();
    let mut coincident_segments = Vec::new();
    if n == 3 {
        edge_umbilics(mix, &mut umbilic, &mut coincident_segments)?;
    }
    lattice_umbilics(mix, n, m, &samples, &mut umbilic)?;
    Ok(Hyperbolicity {
        divisions: m,
        counts,
        hyperbolic: counts[2] == 0 && elliptic == 0,
        elliptic_fraction,
        most_elliptic: most,
        umbilic,
        coincident_segments,
        speed_range: range,
        samples,
    })
}

/// Whether the m x m matrix `j` is `speed` times the identity, within the tolerance of a
/// repeated eigenvalue relative to `scale`.
fn is_multiple_of_identity(j: &[f64], m: usize, speed: f64, scale: f64) -> bool {
    let tol = REPEATED_RTOL_2X2 * scale.max(f64::MIN_POSITIVE);
    (0..m).all(|r| {
        (0..m).all(|c| {
            let want = if r == c { speed } else { 0.0 };
            (j[r * m + c] - want).abs() <= tol
        })
    })
}

fn push_umbilic(out: &mut Vec<Umbilic>, u: Umbilic) {
    if !out.iter().any(|v| {
        v.composition
            .iter()
            .zip(&u.composition)
            .all(|(a, b)| (a - b).abs() <= UMBILIC_MERGE)
    }) {
        out.push(u);
    }
}

/// N = 3: coincidences of the edge speed and the absent species' velocity on each edge.
fn edge_umbilics(
    mix: &Mixture,
    out: &mut Vec<Umbilic>,
    segments: &mut Vec<(Vec<f64>, Vec<f64>)>,
) -> Result<()> {
    let n = 3;
    for (i, j, absent) in [(0usize, 1usize, 2usize), (0, 2, 1), (1, 2, 0)] {
        let at = |t: f64| {
            let mut phi = vec![0.0; n];
            phi[i] = t;
            phi[j] = 1.0 - t;
            phi
        };
        // D(t) = (edge speed) - (velocity of the absent species); the edge speed is
        // J_ii - J_ij (the edge direction e_i - e_j is an eigenvector: the edge is
        // invariant).
        let d = |t: f64| {
            let phi = at(t);
            let jac = mix.jacobian(&phi);
            let v = mix.velocities(&phi);
            let edge = jac[i * n + i] - jac[i * n + j];
            (edge - v[absent], edge.abs().max(v[absent].abs()))
        };
        // Samples where the two speeds agree within the tolerance of a repeated eigenvalue
        // are zeros; a run of two or more is a segment along which the speeds coincide
        // (equal rates make a whole edge degenerate): it is reported as a segment, not as
        // umbilic points. Isolated zeros and sign changes between non-zero samples
        // (bisected) are the coincidence points.
        let ts: Vec<f64> = (0..=EDGE_SAMPLES)
            .map(|s| s as f64 / EDGE_SAMPLES as f64)
            .collect();
        let vals: Vec<(f64, bool)> = ts
            .iter()
            .map(|&t| {
                let (dv, scale) = d(t);
                (dv, dv.abs() <= REPEATED_RTOL_2X2 * scale)
            })
            .collect();
        let mut roots = Vec::new();
        let mut s = 0;
        while s < vals.len() {
            if vals[s].1 {
                let start = s;
                while s + 1 < vals.len() && vals[s + 1].1 {
                    s += 1;
                }
                if s > start {
                    segments.push((at(ts[start]), at(ts[s])));
                } else {
                    roots.push(ts[s]);
                }
                s += 1;
                continue;
            }
            if s + 1 < vals.len() && !vals[s + 1].1 && (vals[s].0 < 0.0) != (vals[s + 1].0 < 0.0) {
                let (mut a, mut b, mut fa) = (ts[s], ts[s + 1], vals[s].0);
                for _ in 0..BISECTION_STEPS {
                    let mid = 0.5 * (a + b);
                    let fm = d(mid).0;
                    if fm == 0.0 {
                        a = mid;
                        b = mid;
                        break;
                    }
                    if (fm < 0.0) == (fa < 0.0) {
                        a = mid;
                        fa = fm;
                    } else {
                        b = mid;
                    }
                }
                roots.push(0.5 * (a + b));
            }
            s += 1;
        }
        for t in roots {
            let phi = at(t);
            if touches_elliptic(mix, &phi)? {
                continue; // where an elliptic region meets the edge, not an isolated point
            }
            let jr = reduce(&mix.jacobian(&phi), n);
            let ev = eigenvalues(&jr, 2, || composition_text(mix.species(), &phi))?;
            let speed = 0.5 * (ev[0].re + ev[1].re);
            let scale = ev.iter().map(|z: &c64| z.norm()).fold(0.0, f64::max);
            push_umbilic(
                out,
                Umbilic {
                    composition: phi,
                    speed,
                    diagonalisable: is_multiple_of_identity(&jr, 2, speed, scale),
                    found_on: "edge".into(),
                },
            );
        }
    }
    Ok(())
}

/// Fractions of the way from a point towards the centroid probed by [`touches_elliptic`]:
/// an elliptic region that meets an edge at a point covers a neighbourhood of it inside, so
/// one of these finds it unless the region is thinner than 1e-3 there.
const ELLIPTIC_PROBES: [f64; 3] = [1e-3, 1e-2, 5e-2];

/// Whether compositions just inside the simplex from `phi` are elliptic.
fn touches_elliptic(mix: &Mixture, phi: &[f64]) -> Result<bool> {
    let n = phi.len();
    for d in ELLIPTIC_PROBES {
        let q: Vec<f64> = phi.iter().map(|&p| p + d * (1.0 / n as f64 - p)).collect();
        if classed(mix, &q)?.class == Class::Elliptic {
            return Ok(true);
        }
    }
    Ok(false)
}

/// Interior lattice points classed non-strict whose lattice neighbours are all strict.
fn lattice_umbilics(
    mix: &Mixture,
    n: usize,
    m: usize,
    samples: &[Sample],
    out: &mut Vec<Umbilic>,
) -> Result<()> {
    let key = |phi: &[f64]| -> Vec<usize> {
        phi.iter()
            .map(|&p| (p * m as f64).round() as usize)
            .collect()
    };
    let index: std::collections::HashMap<Vec<usize>, usize> = samples
        .iter()
        .enumerate()
        .map(|(i, s)| (key(&s.composition), i))
        .collect();
    for s in samples {
        if s.class != Class::NonStrict || s.composition.contains(&0.0) {
            continue;
        }
        let k = key(&s.composition);
        let mut isolated = true;
        // Neighbours: move one unit from species a to species b.
        'outer: for a in 0..n {
            for b in 0..n {
                if a == b || k[a] == 0 {
                    continue;
                }
                let mut nb = k.clone();
                nb[a] -= 1;
                nb[b] += 1;
                if let Some(&idx) = index.get(&nb) {
                    if samples[idx].class != Class::Strict {
                        isolated = false;
                        break 'outer;
                    }
                }
            }
        }
        if isolated {
            let jr = reduce(&mix.jacobian(&s.composition), n);
            let speed = s.speeds.iter().map(|z| z.0).sum::<f64>() / s.speeds.len() as f64;
            let scale = s.speeds.iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max);
            push_umbilic(
                out,
                Umbilic {
                    composition: s.composition.clone(),
                    speed,
                    diagonalisable: is_multiple_of_identity(&jr, n - 1, speed, scale),
                    found_on: "lattice".into(),
                },
            );
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact zeros (an empty region, a species absent) are the claims
mod tests {
    use super::*;

    /// Agreement of two eigenvalue computations of the same matrix (closed form, faer, the
    /// quadratic formula): rounding of O(1) values, a few ulps.
    const EIGEN_TOL: f64 = 1e-12;
    /// Difference of the elliptic-fraction estimates at M = 100 and 200: the midpoint rule
    /// errs by O(1/M) along the region's boundary (measured 0.004); 0.02 fails an estimate
    /// that has not settled.
    const FRACTION_SETTLED: f64 = 0.02;
    /// The secular function at faer's eigenvalue: its derivative is O(1) to O(10) here, so
    /// an eigenvalue accurate to 1e-13 leaves a residual below 1e-11; 1e-9 is generous.
    const SECULAR_TOL: f64 = 1e-9;

    fn constant(rates: [f64; 3]) -> Mixture {
        Mixture::from_pairs(
            "t",
            &["fine", "medium", "coarse"],
            &[
                ("medium", "fine", rates[0], "1"),
                ("coarse", "fine", rates[1], "1"),
                ("coarse", "medium", rates[2], "1"),
            ],
            &[],
        )
        .unwrap()
    }

    #[test]
    fn a_checked_request_is_the_map_of_its_divisions() {
        let m = constant([1.0, 0.2, 1.0]);
        assert_eq!(
            analyse_checked(&m, Some(40)).unwrap(),
            analyse(&m, 40).unwrap()
        );
        let d = analyse_checked(&m, None).unwrap().divisions;
        assert_eq!(d, default_divisions(3));
        for bad in [0, MAX_DIVISIONS + 1] {
            let e = analyse_checked(&m, Some(bad)).unwrap_err().to_string();
            assert!(e.contains(&format!("divisions `{bad}`")), "{e}");
        }
    }

    /// Constant rates that increase with the size ratio (r_31 >= r_21, r_32) give a
    /// hyperbolic system (Gray & Ancey 2011, section 4); rates with r_31 below the others
    /// give an elliptic region.
    #[test]
    fn monotone_rates_are_hyperbolic_and_non_monotone_ones_are_not() {
        for rates in [
            [1.0, 2.0, 1.0],
            [1.0, 1.5, 0.8],
            [1.0, 3.0, 0.5],
            [0.2, 1.0, 1.0],
        ] {
            let h = analyse(&constant(rates), 100).unwrap();
            assert!(h.hyperbolic, "{rates:?}: {:?}", h.counts);
            assert_eq!(h.elliptic_fraction, 0.0);
            assert!(h.most_elliptic.is_none());
        }
        for rates in [[1.0, 0.2, 1.0], [1.0, 0.5, 1.0]] {
            let coarse = analyse(&constant(rates), 100).unwrap();
            let fine = analyse(&constant(rates), 200).unwrap();
            assert!(
                !fine.hyperbolic && fine.elliptic_fraction > 0.3,
                "{rates:?}"
            );
            // The midpoint estimate converges: O(1/M) along the region's boundary.
            assert!(
                (coarse.elliptic_fraction - fine.elliptic_fraction).abs() < FRACTION_SETTLED,
                "{} {}",
                coarse.elliptic_fraction,
                fine.elliptic_fraction
            );
            let most = fine.most_elliptic.unwrap();
            let sp = crate::speeds(&constant(rates), &most.composition).unwrap();
            assert_eq!(sp.class, Class::Elliptic);
            assert!((sp.imaginary - most.imaginary).abs() < EIGEN_TOL);
        }
    }

    /// Additive rates r_ij = sigma_i - sigma_j: Phi_k = phi_k (sigma_k - sigma_bar), whose
    /// wave speeds are mu_i - sigma_bar with mu_i the roots of sum_k phi_k / (sigma_k - mu)
    /// = 0 (a closed form independent of the Jacobian code), coinciding only at the point of
    /// the medium-free edge where mu_1 = mu_2 = sigma_2: phi_fine = (sigma_2 - sigma_1) /
    /// (sigma_3 - sigma_1), a Jordan block.
    #[test]
    fn additive_rates_match_the_secular_equation() {
        let sigma = [0.0, 1.0, 2.5];
        let mix = constant([
            sigma[1] - sigma[0],
            sigma[2] - sigma[0],
            sigma[2] - sigma[1],
        ]);
        for phi in [[0.2, 0.3, 0.5], [0.6, 0.3, 0.1], [0.05, 0.9, 0.05]] {
            let sbar: f64 = phi.iter().zip(&sigma).map(|(p, s)| p * s).sum();
            // The quadratic numerator of sum_k phi_k / (sigma_k - mu).
            let (a, b, c) = (
                1.0,
                -(phi[0] * (sigma[1] + sigma[2])
                    + phi[1] * (sigma[0] + sigma[2])
                    + phi[2] * (sigma[0] + sigma[1])),
                phi[0] * sigma[1] * sigma[2]
                    + phi[1] * sigma[0] * sigma[2]
                    + phi[2] * sigma[0] * sigma[1],
            );
            let disc: f64 = b * b - 4.0 * a * c;
            let mu = [(-b - disc.sqrt()) / 2.0, (-b + disc.sqrt()) / 2.0];
            let sp = crate::speeds(&mix, &phi).unwrap();
            for (z, m) in sp.eigenvalues.iter().zip(mu) {
                assert!(
                    (z.re - (m - sbar)).abs() < EIGEN_TOL && z.im == 0.0,
                    "{phi:?}"
                );
            }
        }
        let h = analyse(&mix, 120).unwrap();
        assert!(h.hyperbolic);
        assert_eq!(h.umbilic.len(), 1, "{:?}", h.umbilic);
        let u = &h.umbilic[0];
        let want = (sigma[1] - sigma[0]) / (sigma[2] - sigma[0]);
        assert!((u.composition[0] - want).abs() < EIGEN_TOL && u.composition[1] == 0.0);
        assert!(!u.diagonalisable);
    }

    /// Equal rates make the medium-free edge degenerate along its whole length, and the
    /// pure phases of fine and coarse true umbilic points (both absent species move at the
    /// same speed: the Jacobian is a multiple of the identity).
    #[test]
    fn equal_rates_give_a_degenerate_edge() {
        let h = analyse(&constant([1.0, 1.0, 1.0]), 100).unwrap();
        assert_eq!(h.coincident_segments.len(), 1);
        let (a, b) = &h.coincident_segments[0];
        assert!(a[1] == 0.0 && b[1] == 0.0);
        assert!(h.umbilic.iter().all(|u| u.diagonalisable));
    }

    /// Four and five species with additive rates: the 3 x 3 closed form and faer's
    /// eigenvalues, real and interlacing the sigma's (mu_i in (sigma_i, sigma_i+1)) in the
    /// interior, each a root of the secular equation.
    #[test]
    fn four_and_five_species_stay_hyperbolic() {
        for sigma in [&[0.0, 1.0, 1.7, 3.0][..], &[0.0, 0.6, 1.0, 1.7, 3.0][..]] {
            let names = ["a", "b", "c", "d", "e"];
            let n = sigma.len();
            let mut pairs = Vec::new();
            for l in 1..n {
                for s in 0..l {
                    pairs.push((names[l], names[s], sigma[l] - sigma[s], "1"));
                }
            }
            let mix = Mixture::from_pairs("many", &names[..n], &pairs, &[]).unwrap();
            let phi: Vec<f64> = (1..=n)
                .map(|k| k as f64 / (n * (n + 1) / 2) as f64)
                .collect();
            let sbar: f64 = phi.iter().zip(sigma).map(|(p, s)| p * s).sum();
            let sp = crate::speeds(&mix, &phi).unwrap();
            assert_eq!(sp.class, Class::Strict);
            for (i, z) in sp.eigenvalues.iter().enumerate() {
                let mu = z.re + sbar;
                assert!(mu > sigma[i] && mu < sigma[i + 1], "{mu} {i}");
                let secular: f64 = phi.iter().zip(sigma).map(|(p, s)| p / (s - mu)).sum();
                assert!(secular.abs() < SECULAR_TOL, "{secular}");
            }
            let h = analyse(&mix, if n == 4 { 12 } else { 6 }).unwrap();
            assert!(h.hyperbolic && h.counts[2] == 0);
        }
    }
}
