//! Convergence of front tracking in delta against the exact solutions of sections 5 and 6
//! (segflux-generic's `solve_graded` and `solve_homogeneous`), printed as Markdown tables.
//!
//! ```sh
//! cargo run --release -p segflux-track --example convergence            # 1/64 .. 1/4096
//! cargo run --release -p segflux-track --example convergence -- 1024     # 1/64 .. 1/1024
//! ```
//! For each case and delta: the fronts and interactions, the relative mass drift, the L1
//! error of the field in psi at xi = 0.25, 0.5 and 0.75 times a reference length (xi_F where
//! it is finite, else twice the larger of xi_B, xi_C), and the error in the positions of the key points that tracking
//! identifies without looking at the exact solution: graded B (first collision at the base
//! wall), C (first at the surface), F (the event that creates the fully segregated front
//! 1 | 0); homogeneous F. "order" is log2(e(2 delta) / e(delta)), the observed order between
//! successive rows (a factor 2 in delta).

use segflux_generic::Inflow;
use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous, ExprFlux, Field};
use segflux_track::{solve, TrackSolution};

/// Midpoint points of the L1 quadrature: the rule's error is at most about (total
/// variation) / M, ~1e-5 here, a tenth of the finest tracking error (~1e-4 at 1/4096).
const L1_POINTS: usize = 250_000;
/// Distance to a wall within which a collision counts as being at the wall.
const WALL_TOL: f64 = 1e-9;

fn l1<S: Field>(s: &TrackSolution, exact: &S, f: &ExprFlux, xi: f64) -> f64 {
    // Where the exact construction cannot evaluate the field, the entry is NaN (printed).
    let Ok(prof) = exact.profile_at(f, xi) else {
        return f64::NAN;
    };
    let track = s.profile_at(xi).unwrap();
    let mut j = 0;
    let mut e = 0.0;
    for i in 0..L1_POINTS {
        let psi = (i as f64 + 0.5) / L1_POINTS as f64;
        while j + 1 < track.len() && psi >= track[j].psi_hi {
            j += 1;
        }
        match exact.phi_in_profile(f, &prof, psi) {
            Ok(v) => e += (track[j].phi - v).abs(),
            Err(_) => return f64::NAN,
        }
    }
    e / L1_POINTS as f64
}

/// xi of the first interaction at psi = wall.
fn first_wall_event(s: &TrackSolution, wall: f64) -> Option<f64> {
    s.events
        .iter()
        .filter(|e| e.fronts_in > 0 && (e.psi - wall).abs() < WALL_TOL)
        .map(|e| e.xi)
        .next()
}

/// xi of the event that creates the front 1 | 0 inside the layer (full segregation, F).
fn segregated(s: &TrackSolution) -> Option<f64> {
    s.fronts
        .iter()
        .filter(|f| f.xi0 > 0.0 && f.below == 1.0 && f.above == 0.0)
        .map(|f| f.xi0)
        .next()
}

fn order(prev: Option<f64>, e: f64) -> String {
    match prev {
        Some(p) if p > 0.0 && e > 0.0 => format!("{:.2}", (p / e).log2()),
        _ => "".into(),
    }
}

fn main() {
    let finest: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4096);
    let sr = 0.5;
    let cases: Vec<(&str, &str, Option<f64>)> = vec![
        ("cubic", "gamma=0.35", None),
        ("cubic", "gamma=0.65", None),
        ("cubic", "gamma=0.9", None),
        ("cubic", "gamma=1", None),
        ("quartic", "gamma=0.8", None),
        ("logarithmic", "eps=0.1", None),
    ];
    for (name, set, _) in &cases {
        let f = load_flux(name, &[set.to_string()]).unwrap();
        let a = analyse(&f).unwrap();
        for graded in [true, false] {
            let (title, xi_ref, exact_pts): (String, f64, Vec<(&str, f64)>) = if graded {
                let g = solve_graded(&f, &a, 0.5, sr).unwrap();
                let r = if g.f.xi.is_finite() {
                    g.f.xi
                } else {
                    2.0 * g.c.xi.max(g.b.xi)
                };
                let mut pts = vec![("B", g.b.xi), ("C", g.c.xi)];
                if g.f.xi.is_finite() {
                    pts.push(("F", g.f.xi));
                }
                (
                    format!(
                        "{name} {set}, graded psi_A = 0.5, S_r = {sr} ({})",
                        g.regime.as_str()
                    ),
                    r,
                    pts,
                )
            } else {
                let h = solve_homogeneous(&f, &a, 0.5, sr).unwrap();
                let r = if h.xi_f.is_finite() { h.xi_f } else { 2.0 };
                let pts = if h.xi_f.is_finite() {
                    vec![("F", h.xi_f)]
                } else {
                    vec![]
                };
                (
                    format!(
                        "{name} {set}, homogeneous phi0 = 0.5, S_r = {sr} ({})",
                        h.regime.as_str()
                    ),
                    r,
                    pts,
                )
            };
            println!("\n### {title}\n");
            print!("| 1/delta | fronts | interactions | mass drift | L1 at 0.25 xi_ref | order | L1 at 0.5 | order | L1 at 0.75 | order |");
            for (p, _) in &exact_pts {
                print!(" {p} error | order |");
            }
            println!();
            print!("|---|---|---|---|---|---|---|---|---|---|");
            for _ in &exact_pts {
                print!("---|---|");
            }
            println!();
            let stations = [0.25 * xi_ref, 0.5 * xi_ref, 0.75 * xi_ref];
            let mut prev: Vec<Option<f64>> = vec![None; 3 + exact_pts.len()];
            let mut n = 64;
            while n <= finest {
                let inflow = if graded {
                    Inflow::Graded { psi_a: 0.5 }
                } else {
                    Inflow::Homogeneous { phi0: 0.5 }
                };
                let xi_end = 1.05 * xi_ref;
                let s = solve(&f, sr, &inflow, 1.0 / n as f64, xi_end).unwrap();
                let drift = s
                    .mass_drift(&[0.0, stations[0], stations[1], stations[2], xi_end])
                    .unwrap();
                print!(
                    "| {n} | {} | {} | {:.1e} |",
                    s.fronts.len(),
                    s.interactions,
                    drift
                );
                let mut row = Vec::new();
                for &xi in &stations {
                    row.push(if graded {
                        l1(&s, &solve_graded(&f, &a, 0.5, sr).unwrap(), &f, xi)
                    } else {
                        l1(&s, &solve_homogeneous(&f, &a, 0.5, sr).unwrap(), &f, xi)
                    });
                }
                for (p, want) in &exact_pts {
                    let got = match *p {
                        "B" => first_wall_event(&s, 0.0),
                        "C" => first_wall_event(&s, 1.0),
                        _ => segregated(&s),
                    };
                    row.push(got.map_or(f64::NAN, |g| (g - want).abs()));
                }
                for (k, e) in row.iter().enumerate() {
                    print!(" {e:.3e} | {} |", order(prev[k], *e));
                    prev[k] = Some(*e);
                }
                println!();
                n *= 2;
            }
        }
    }
}
