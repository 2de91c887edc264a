//! Convergence table: L1 errors against the exact solutions of segflux-generic, cubic flux
//! gamma = 0.35, 0.65, 0.9, homogeneous and graded inflow, first and second order.
//!
//! `cargo run --release -p segflux-fv --example convergence [-- cells...]`

use segflux_fv::{l1_error, simulate, Config, Grid, Inflow, Limiter, Order};
use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous};

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let cells = if args.is_empty() {
        vec![100, 200, 400, 800, 1600]
    } else {
        args
    };
    let sr = 0.5;
    for gamma in [0.35, 0.65, 0.9] {
        let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
        let a = analyse(&flux).unwrap();
        for (name, inflow) in [
            ("homogeneous phi0=0.5", Inflow::Homogeneous { phi0: 0.5 }),
            ("graded psi_a=0.5", Inflow::Graded { psi_a: 0.5 }),
        ] {
            let (xi_ref, stations): (f64, Vec<f64>) = match &inflow {
                Inflow::Homogeneous { phi0 } => {
                    let s = solve_homogeneous(&flux, &a, *phi0, sr).unwrap();
                    (s.xi_f, vec![0.25 * s.xi_f, 0.5 * s.xi_f, 1.2 * s.xi_f])
                }
                Inflow::Graded { psi_a } => {
                    let s = solve_graded(&flux, &a, *psi_a, sr).unwrap();
                    (s.f.xi, vec![0.25 * s.f.xi, 0.5 * s.f.xi, 1.2 * s.f.xi])
                }
                _ => unreachable!(),
            };
            for (order, lim) in [
                (Order::First, Limiter::VanLeer),
                (Order::Second, Limiter::Minmod),
                (Order::Second, Limiter::VanLeer),
                (Order::Second, Limiter::MonotonisedCentral),
            ] {
                println!("gamma {gamma} {name} (xi_F = {xi_ref:.4}) {order:?} {lim:?}");
                let mut prev: Option<Vec<f64>> = None;
                for &n in &cells {
                    let cfg = Config::new(sr).order(order).limiter(lim);
                    let t = std::time::Instant::now();
                    let run = simulate(
                        &flux,
                        Grid::uniform(n).unwrap(),
                        &inflow,
                        cfg,
                        *stations.last().unwrap(),
                        &stations,
                        &mut |_| {},
                    )
                    .unwrap();
                    let errs: Vec<f64> = run
                        .stations
                        .iter()
                        .map(|st| match &inflow {
                            Inflow::Homogeneous { phi0 } => {
                                let s = solve_homogeneous(&flux, &a, *phi0, sr).unwrap();
                                l1_error(&s, &flux, &run.grid, st.xi, &st.phi).unwrap()
                            }
                            Inflow::Graded { psi_a } => {
                                let s = solve_graded(&flux, &a, *psi_a, sr).unwrap();
                                l1_error(&s, &flux, &run.grid, st.xi, &st.phi).unwrap()
                            }
                            _ => unreachable!(),
                        })
                        .collect();
                    let orders = prev.as_ref().map(|p| {
                        p.iter()
                            .zip(&errs)
                            .map(|(a, b)| format!("{:.2}", (a / b).log2()))
                            .collect::<Vec<_>>()
                            .join(" ")
                    });
                    println!(
                        "  N {n:5}  L1 {}  order {}  drift {:.1e}  phi [{:.1e}, 1{:+.1e}]  {:.2}s",
                        errs.iter()
                            .map(|e| format!("{e:.3e}"))
                            .collect::<Vec<_>>()
                            .join(" "),
                        orders.unwrap_or_else(|| "-".into()),
                        run.stats.mass_drift,
                        run.stats.phi_min,
                        run.stats.phi_max - 1.0,
                        t.elapsed().as_secs_f64()
                    );
                    prev = Some(errs);
                }
            }
        }
    }
}
