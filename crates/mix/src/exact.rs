//! The exact non-diffuse ternary solution for a homogeneous inflow with constant pair
//! rates (g = 1: the linear theory of Gray & Ancey 2011).
//!
//! # The system
//! Species 1 (fine), 2 (medium), 3 (coarse) with rates a = r_21, b = r_31, c = r_32 > 0
//! (pair (large i, small j) has flux r_ij phi_i phi_j). The fluxes are Phi_k = phi_k v_k
//! with the species velocities
//!
//! ```text
//! v_1 = -(a phi_2 + b phi_3),   v_2 = a phi_1 - c phi_3,   v_3 = b phi_1 + c phi_2,
//! ```
//!
//! and d phi_k / d xi + S_r d Phi_k / d psi = 0 with Phi_k = 0 at psi = 0 and 1. The
//! inflow is the constant composition U0 = (u_1, u_2, u_3), every u_k > 0. Below, speeds
//! are d psi / d xi and carry the factor S_r.
//!
//! # Structure (derived here; it is the structure Gray & Ancey describe: three species
//! separating into three layers through shocks)
//! Two facts make every state of the solution either U0 or a state with a species absent:
//! (i) a front across which species k vanishes moves at v_k of the side where k is present
//! (the jump condition of species k with phi_k = 0 on one side: s phi_k = phi_k v_k); (ii)
//! the edges of the simplex (one species absent) are invariant, and on an edge the system
//! is the bidisperse one with the quadratic flux r phi (1 - phi), whose waves between a
//! lower state richer in the smaller species and an upper one are single shocks.
//!
//! 1. **Base, xi > 0.** The wall needs a zero-flux state below: pure fines F. Between F and
//!    U0 two shocks: AB from A = (0, 0), with coarse-free I = (i_1, 1 - i_1, 0) above it,
//!    at the speed s_a = v_2(I) = a i_1 at which the medium leaves the base; and the
//!    coarse-depletion front above I at s_b = v_3(U0) (fact (i)). The jump condition of
//!    the fines across it, s_b (u_1 - i_1) = Phi_1(U0) + a i_1 (1 - i_1), is the quadratic
//!
//!    ```text
//!    a i_1^2 - (a + s_b) i_1 + u_1 (v_3 - v_1)(U0) = 0,
//!    ```
//!
//!    of which the root below (a + s_b) / (2 a) is taken (the one that tends to
//!    u_1 / (u_1 + u_2) as u_3 -> 0, where the front vanishes).
//! 2. **Surface.** Pure coarse C above; the fines-depletion front below it at
//!    s_c = v_1(U0) < 0, with the fines-free J = (0, 1 - j_3, j_3) above it:
//!    c j_3^2 - (c - s_c) j_3 + u_3 (v_3 - v_1)(U0) = 0, the root below (c - s_c) / (2 c);
//!    and the shock J | C at s_d = v_2(J) = -c j_3.
//! 3. **The first interaction**: the two depletion fronts meet at
//!    xi_1 = 1 / (s_b - s_c), psi_1 = s_b xi_1, where U0 ends. The Riemann problem I | J
//!    (fines and medium below, medium and coarse above) is solved by pure medium M between
//!    two edge shocks: I | M at s_e = v_1(I) = -a (1 - i_1) and M | J at
//!    s_f = v_3(J) = c (1 - j_3).
//! 4. **The final layers**: AB and I | M merge at xi_2 = (psi_1 - s_e xi_1) / (s_a - s_e)
//!    into the stationary interface F | M at psi = u_1 (mass conservation of the fines; the
//!    code checks it), and M | J and J | C merge at xi_3 = (1 - psi_1 + s_f xi_1) /
//!    (s_f - s_d) into M | C at psi = 1 - u_3. The fines' layer is pure from xi_2, the
//!    coarse one's from xi_3, the medium's from max(xi_2, xi_3).
//!
//! Eight shocks, no expansion wave: with a homogeneous inflow every jump the walls create is
//! compressive. Expansion waves appear only where a jump is not admissible as a shock.
//!
//! # Where it holds
//! The construction is accepted only where every step is consistent: both quadratics have
//! real roots in (0, 1), the waves are ordered (s_a < s_b, s_c < s_d, s_e < s_f, with
//! AB and I | M converging and M | J and J | C converging, xi_2 and xi_3 after xi_1), and
//! every shock satisfies Lax's entropy conditions with the sorted eigenvalues of its two
//! states (a 1-shock: lambda_1(above) <= s <= lambda_1(below) and s <= lambda_2(above); a
//! 2-shock: lambda_2(above) <= s <= lambda_2(below) and lambda_1(below) <= s; AB, U0 | J and
//! I | M are 1-shocks, the others 2-shocks), within [`LAX_TOL`]. Elsewhere
//! [`Error::ExactUnavailable`] names the condition that fails.
//!
//! For additive rates b = a + c (r_ij = sigma_i - sigma_j) every condition is proven: the
//! system is then of Temple class, with Riemann invariants mu_1 in [sigma_1, sigma_2] and
//! mu_2 in [sigma_2, sigma_3], the roots of sum_k phi_k / (sigma_k - mu) = 0, in which
//! phi_k = (sigma_k - mu_1)(sigma_k - mu_2) / prod_{j != k} (sigma_j - sigma_k) is bilinear
//! and the speeds are linear, lambda_1 = 2 mu_1 + mu_2 - S and lambda_2 = mu_1 + 2 mu_2 - S
//! (S = sigma_1 + sigma_2 + sigma_3). Every wave moves one invariant at a fixed other, it
//! is a shock exactly when that invariant decreases upwards, and its speed is the mean of
//! the characteristic speeds on its two sides; in these coordinates F = (sigma_2, sigma_3),
//! C = (sigma_1, sigma_2), M = (sigma_1, sigma_3), I = (mu_1^0, sigma_3), J = (sigma_1,
//! mu_2^0), each wave above decreases its invariant, and the positions come out as stated
//! (psi_2 = u_1 and psi_3 = 1 - u_3 follow from the bilinear formula). The unit tests check
//! the general construction against these closed forms. Monotone rates off the additive
//! line are accepted where the checks pass (the tests map which); non-monotone rates fail
//! Lax's conditions at a pure phase (the transverse speeds there come in the other order)
//! and give the typed error.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::mixture::Mixture;
use crate::speeds::eigenvalues;

/// Slack in Lax's inequalities and the ordering checks, relative to the largest rate:
/// speeds are computed from the rates and the roots to a few ulps, and at a pure phase a
/// shock speed can equal a characteristic speed exactly (the medium-free edge's shock into
/// F moves at a i_1 while lambda_1(F) = a only for i_1 = 1); 1e-12 admits rounding only.
pub const LAX_TOL: f64 = 1e-12;

/// One shock of the exact solution: a straight line psi = psi0 + speed (xi - xi0) for xi
/// in [xi_start, xi_end].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExactShock {
    /// Name: the states below and above, e.g. `F|I`.
    pub name: String,
    /// Characteristic family (1 or 2).
    pub family: u8,
    /// Speed d psi / d xi.
    pub speed: f64,
    /// Start (xi, psi).
    pub start: (f64, f64),
    /// End station (infinity for the final interfaces).
    pub xi_end: f64,
}

/// The exact solution; see the [module docs](self).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TernaryExact {
    /// S_r.
    pub sr: f64,
    /// The inflow U0.
    pub u0: [f64; 3],
    /// The coarse-free state I.
    pub i: [f64; 3],
    /// The fines-free state J.
    pub j: [f64; 3],
    /// Where the depletion fronts meet (xi_1, psi_1).
    pub meet: (f64, f64),
    /// Where the fines' layer becomes pure (xi_2, psi = u_1).
    pub fines_pure: (f64, f64),
    /// Where the coarse layer becomes pure (xi_3, psi = 1 - u_3).
    pub coarse_pure: (f64, f64),
    /// The shocks.
    pub shocks: Vec<ExactShock>,
}

/// The pure phases and the inflow as compositions.
const F: [f64; 3] = [1.0, 0.0, 0.0];
const M: [f64; 3] = [0.0, 1.0, 0.0];
const C: [f64; 3] = [0.0, 0.0, 1.0];

fn unavailable(reason: impl Into<String>) -> Error {
    Error::ExactUnavailable {
        reason: reason.into(),
    }
}

/// The smaller root of q2 x^2 - q1 x + q0 = 0 (q2, q1 > 0), or `None` if not real.
fn smaller_root(q2: f64, q1: f64, q0: f64) -> Option<f64> {
    let disc = q1 * q1 - 4.0 * q2 * q0;
    if disc < 0.0 {
        return None;
    }
    // Written to avoid cancellation: x = 2 q0 / (q1 + sqrt(disc)).
    Some(2.0 * q0 / (q1 + disc.sqrt()))
}

impl TernaryExact {
    /// Build the solution for `mix` (three species, constant laws) from the uniform inflow
    /// `u0` at segregation number `sr`, or say which condition fails.
    pub fn new(mix: &Mixture, u0: &[f64], sr: f64) -> Result<TernaryExact> {
        if mix.len() != 3 {
            return Err(unavailable(format!(
                "the construction is for three species, the mixture has {}",
                mix.len()
            )));
        }
        crate::error::positive("S_r", sr)?;
        let r = mix.constant_rates().ok_or_else(|| {
            unavailable("the construction is for constant pair laws (g a number for every pair)")
        })?;
        let (a, b, c) = (r[3], r[6], r[7]); // R[1][0], R[2][0], R[2][1]
        if !(a > 0.0 && b > 0.0 && c > 0.0) {
            return Err(unavailable(format!(
                "every pair must segregate (effective rates r_21 = {a}, r_31 = {b}, r_32 = {c})"
            )));
        }
        if u0.len() != 3 || u0.iter().any(|&u| u.is_nan() || u <= 0.0) {
            return Err(unavailable(format!(
                "the inflow must hold all three species ({u0:?}); with one absent the problem is bidisperse"
            )));
        }
        let s: f64 = u0.iter().sum();
        let u = [u0[0] / s, u0[1] / s, u0[2] / s];
        let scale = a.max(b).max(c) * sr;
        let tol = LAX_TOL * scale;
        let vel = |p: &[f64; 3]| {
            [
                -(a * p[1] + b * p[2]),
                a * p[0] - c * p[2],
                b * p[0] + c * p[1],
            ]
        };
        let v0 = vel(&u);
        // 1. Base: s_b = v_3(U0), I from the fines' jump condition.
        let sb = sr * v0[2];
        let i1 = smaller_root(a, a + v0[2], u[0] * (v0[2] - v0[0]))
            .filter(|x| *x > 0.0 && *x < 1.0)
            .ok_or_else(|| unavailable("the coarse-free state I below the coarse-depletion front has no real root in (0, 1)"))?;
        let i = [i1, 1.0 - i1, 0.0];
        let sa = sr * a * i1;
        // 2. Surface: s_c = v_1(U0), J from the coarse's jump condition.
        let sc = sr * v0[0];
        let j3 = smaller_root(c, c - v0[0], u[2] * (v0[2] - v0[0]))
            .filter(|x| *x > 0.0 && *x < 1.0)
            .ok_or_else(|| unavailable("the fines-free state J above the fines-depletion front has no real root in (0, 1)"))?;
        let j = [0.0, 1.0 - j3, j3];
        let sd = -sr * c * j3;
        // 3. The depletion fronts meet; pure medium between I | M and M | J.
        let se = -sr * a * (1.0 - i1);
        let sf = sr * c * (1.0 - j3);
        let order = [
            (
                sa < sb - tol,
                "the shock into the fines (F|I) is not slower than the coarse-depletion front",
            ),
            (
                sc < sd - tol,
                "the fines-depletion front is not below the shock into the coarse (J|C)",
            ),
            (
                sb > sc + tol,
                "the depletion fronts do not approach each other",
            ),
            (
                se < sf - tol,
                "the two edges of the pure medium do not separate",
            ),
            (sa > se + tol, "the shocks F|I and I|M do not converge"),
            (sf > sd + tol, "the shocks M|J and J|C do not converge"),
        ];
        if let Some((_, why)) = order.iter().find(|(ok, _)| !ok) {
            return Err(unavailable(format!("the wave order fails: {why}")));
        }
        let xi1 = 1.0 / (sb - sc);
        let psi1 = sb * xi1;
        let xi2 = (psi1 - se * xi1) / (sa - se);
        let xi3 = (1.0 - psi1 + sf * xi1) / (sf - sd);
        if !(xi2 > xi1 && xi3 > xi1) {
            return Err(unavailable(
                "a final interface would form before the depletion fronts meet",
            ));
        }
        // Lax's conditions with the eigenvalues of both states (speeds times S_r).
        let lambdas = |p: &[f64; 3]| -> Result<[f64; 2]> {
            let jr = crate::mixture::reduce(&mix.jacobian(p), 3);
            let ev = eigenvalues(&jr, 2, || crate::error::composition_text(mix.species(), p))?;
            if ev.iter().any(|z| z.im != 0.0) {
                return Err(unavailable(format!(
                    "the state {p:?} has complex wave speeds"
                )));
            }
            Ok([sr * ev[0].re, sr * ev[1].re])
        };
        type Spec<'a> = (&'a str, u8, [f64; 3], [f64; 3], f64);
        let shocks_spec: [Spec; 8] = [
            ("F|I", 1, F, i, sa),
            ("I|U0", 2, i, u, sb),
            ("U0|J", 1, u, j, sc),
            ("J|C", 2, j, C, sd),
            ("I|M", 1, i, M, se),
            ("M|J", 2, M, j, sf),
            ("F|M", 1, F, M, 0.0),
            ("M|C", 2, M, C, 0.0),
        ];
        for (name, family, below, above, s) in shocks_spec {
            let (lb, la) = (lambdas(&below)?, lambdas(&above)?);
            let ok = if family == 1 {
                la[0] <= s + tol && s <= lb[0] + tol && s <= la[1] + tol
            } else {
                la[1] <= s + tol && s <= lb[1] + tol && lb[0] <= s + tol
            };
            if !ok {
                return Err(unavailable(format!(
                    "the shock {name} (speed {s}) violates Lax's entropy conditions: speeds below {lb:?}, above {la:?}"
                )));
            }
        }
        let shocks = vec![
            ExactShock {
                name: "F|I".into(),
                family: 1,
                speed: sa,
                start: (0.0, 0.0),
                xi_end: xi2,
            },
            ExactShock {
                name: "I|U0".into(),
                family: 2,
                speed: sb,
                start: (0.0, 0.0),
                xi_end: xi1,
            },
            ExactShock {
                name: "U0|J".into(),
                family: 1,
                speed: sc,
                start: (0.0, 1.0),
                xi_end: xi1,
            },
            ExactShock {
                name: "J|C".into(),
                family: 2,
                speed: sd,
                start: (0.0, 1.0),
                xi_end: xi3,
            },
            ExactShock {
                name: "I|M".into(),
                family: 1,
                speed: se,
                start: (xi1, psi1),
                xi_end: xi2,
            },
            ExactShock {
                name: "M|J".into(),
                family: 2,
                speed: sf,
                start: (xi1, psi1),
                xi_end: xi3,
            },
            ExactShock {
                name: "F|M".into(),
                family: 1,
                speed: 0.0,
                start: (xi2, sa * xi2),
                xi_end: f64::INFINITY,
            },
            ExactShock {
                name: "M|C".into(),
                family: 2,
                speed: 0.0,
                start: (xi3, 1.0 + sd * xi3),
                xi_end: f64::INFINITY,
            },
        ];
        Ok(TernaryExact {
            sr,
            u0: u,
            i,
            j,
            meet: (xi1, psi1),
            fines_pure: (xi2, sa * xi2),
            coarse_pure: (xi3, 1.0 + sd * xi3),
            shocks,
        })
    }

    /// The piecewise-constant profile at station `xi` >= 0: (psi_lo, psi_hi, composition)
    /// from the base up.
    pub fn profile_at(&self, xi: f64) -> Vec<(f64, f64, [f64; 3])> {
        let sp = |name: &str| {
            self.shocks
                .iter()
                .find(|s| s.name == name)
                .expect("the eight shocks are built together")
        };
        let at = |name: &str| {
            let s = sp(name);
            s.start.1 + s.speed * (xi - s.start.0)
        };
        let (xi1, _) = self.meet;
        let (xi2, psi2) = self.fines_pure;
        let (xi3, psi3) = self.coarse_pure;
        let mut out = Vec::new();
        if xi < xi1 {
            let p = [0.0, at("F|I"), at("I|U0"), at("U0|J"), at("J|C"), 1.0];
            let states = [F, self.i, self.u0, self.j, C];
            for k in 0..5 {
                out.push((p[k], p[k + 1], states[k]));
            }
        } else {
            let low = if xi < xi2 {
                out.push((0.0, at("F|I"), F));
                out.push((at("F|I"), at("I|M"), self.i));
                at("I|M")
            } else {
                out.push((0.0, psi2, F));
                psi2
            };
            let high = if xi < xi3 { at("M|J") } else { psi3 };
            out.push((low, high, M));
            if xi < xi3 {
                out.push((high, at("J|C"), self.j));
                out.push((at("J|C"), 1.0, C));
            } else {
                out.push((psi3, 1.0, C));
            }
        }
        out.retain(|(lo, hi, _)| hi > lo);
        out
    }

    /// Exact cell averages at `xi` on cells with the given psi edges, cell-major.
    pub fn cell_averages(&self, xi: f64, edges: &[f64]) -> Vec<f64> {
        let prof = self.profile_at(xi);
        let cells = edges.len() - 1;
        let mut out = vec![0.0; cells * 3];
        for i in 0..cells {
            let (a, b) = (edges[i], edges[i + 1]);
            for (lo, hi, phi) in &prof {
                let overlap = b.min(*hi) - a.max(*lo);
                if overlap > 0.0 {
                    for k in 0..3 {
                        out[i * 3 + k] += overlap * phi[k];
                    }
                }
            }
            for k in 0..3 {
                out[i * 3 + k] /= b - a;
            }
        }
        out
    }

    /// The purity distance of each species (fines, medium, coarse).
    pub fn purity_distances(&self) -> [f64; 3] {
        let (x2, x3) = (self.fines_pure.0, self.coarse_pure.0);
        [x2, x2.max(x3), x3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Agreement of the construction with the closed forms of the additive case, and mass
    /// conservation of the positions: rounding of a handful of operations on O(1) values.
    const CLOSED_FORM_TOL: f64 = 1e-13;

    fn constant(a: f64, b: f64, c: f64) -> Mixture {
        Mixture::from_pairs(
            "t",
            &["fine", "medium", "coarse"],
            &[
                ("medium", "fine", a, "1"),
                ("coarse", "fine", b, "1"),
                ("coarse", "medium", c, "1"),
            ],
            &[],
        )
        .unwrap()
    }

    #[test]
    fn additive_rates_match_the_riemann_invariant_closed_forms() {
        let sigma = [0.0, 1.0, 2.5];
        let mix = constant(
            sigma[1] - sigma[0],
            sigma[2] - sigma[0],
            sigma[2] - sigma[1],
        );
        let sum: f64 = sigma.iter().sum();
        for u in [
            [0.2, 0.3, 0.5],
            [0.6, 0.3, 0.1],
            [0.1, 0.8, 0.1],
            [0.3333, 0.3333, 0.3334],
        ] {
            let sr = 0.7;
            let ex = TernaryExact::new(&mix, &u, sr).unwrap();
            // Riemann invariants of U0: the roots of the secular numerator.
            let bq = -(u[0] * (sigma[1] + sigma[2])
                + u[1] * (sigma[0] + sigma[2])
                + u[2] * (sigma[0] + sigma[1]));
            let cq = u[0] * sigma[1] * sigma[2]
                + u[1] * sigma[0] * sigma[2]
                + u[2] * sigma[0] * sigma[1];
            let d = (bq * bq - 4.0 * cq).sqrt();
            let (mu1, mu2) = ((-bq - d) / 2.0, (-bq + d) / 2.0);
            let close = |x: f64, y: f64, what: &str| {
                assert!((x - y).abs() < CLOSED_FORM_TOL, "{u:?} {what}: {x} vs {y}");
            };
            close(ex.i[0], (mu1 - sigma[0]) / (sigma[1] - sigma[0]), "i_1");
            close(ex.j[2], (sigma[2] - mu2) / (sigma[2] - sigma[1]), "j_3");
            close(ex.meet.0, 1.0 / (sr * (sigma[2] - sigma[0])), "xi_1");
            // Speeds: the means of the characteristic speeds on both sides.
            let sp = |n: &str| ex.shocks.iter().find(|s| s.name == n).unwrap().speed;
            close(sp("F|I"), sr * (mu1 - sigma[0]), "s_a");
            close(sp("I|U0"), sr * (mu1 + sigma[2] + mu2 - sum), "s_b");
            close(sp("U0|J"), sr * (mu1 + sigma[0] + mu2 - sum), "s_c");
            close(sp("J|C"), sr * (mu2 - sigma[2]), "s_d");
            // Positions of the final interfaces: the inflow masses.
            close(ex.fines_pure.1, u[0], "psi_2");
            close(ex.coarse_pure.1, 1.0 - u[2], "psi_3");
            close(
                ex.fines_pure.0,
                (mu2 - sigma[0]) / (sr * (sigma[1] - sigma[0]) * (sigma[2] - sigma[0])),
                "xi_2",
            );
            close(
                ex.coarse_pure.0,
                (sigma[2] - mu1) / (sr * (sigma[2] - sigma[0]) * (sigma[2] - sigma[1])),
                "xi_3",
            );
            // Mass of every species at every station.
            for xi in [0.1, 0.5, ex.meet.0 * 1.01, ex.fines_pure.0 * 1.01, 10.0] {
                let mut m = [0.0; 3];
                for (lo, hi, phi) in ex.profile_at(xi) {
                    for k in 0..3 {
                        m[k] += (hi - lo) * phi[k];
                    }
                }
                for k in 0..3 {
                    close(m[k], u[k], "mass");
                }
            }
        }
    }

    #[test]
    fn non_additive_rates_are_checked() {
        // Monotone, off the additive line: accepted, masses consistent.
        let ex = TernaryExact::new(&constant(1.0, 1.5, 0.8), &[0.3, 0.3, 0.4], 1.0).unwrap();
        assert!((ex.fines_pure.1 - 0.3).abs() < CLOSED_FORM_TOL);
        assert!((ex.coarse_pure.1 - 0.6).abs() < CLOSED_FORM_TOL);
        // Non-monotone: refused with a reason.
        let e = TernaryExact::new(&constant(1.0, 0.2, 1.0), &[0.3, 0.3, 0.4], 1.0).unwrap_err();
        assert!(e.to_string().starts_with("no exact solution: "), "{e}");
        // Not constant, not three species, a species absent.
        let g = Mixture::from_pairs(
            "t",
            &["fine", "medium", "coarse"],
            &[("medium", "fine", 1.0, "1 - 0.5 * phi_s")],
            &[],
        )
        .unwrap();
        assert!(TernaryExact::new(&g, &[0.3, 0.3, 0.4], 1.0).is_err());
        assert!(TernaryExact::new(&constant(1.0, 2.0, 1.0), &[0.5, 0.0, 0.5], 1.0).is_err());
    }
}
