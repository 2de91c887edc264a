//! Checks of the finite-volume solver against independent references: the exact
//! non-diffuse solutions of segflux-generic (sections 5 and 6), the method of
//! characteristics for a smooth inflow, and the fully developed diffusive balance.

use segflux_fv::{
    exact_cell_averages, fully_developed, fully_developed_with, l1_error, simulate, Config,
    Diffusivity, Error, Grid, Inflow, Layer, Limiter, Order, Run,
};
use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous, ExprFlux, Flux};

/// The bound on the relative change of the mass in one step. Each step rounds
/// every cell update once (~1e-16 relative), so the sum moves by ~sqrt(cells) x 1e-16,
/// ~1e-14 at 10^4 cells: 1e-12 has a margin of 100 and still catches any leak at a wall.
const MASS_STEP_RTOL: f64 = 1e-12;
/// phi may leave [0, 1] only by rounding of the conservative update (a few ulps of 1).
const PHI_BOUND_SLACK: f64 = 1e-14;
/// Lower bounds on the observed L1 order under refinement for solutions with shocks,
/// semi-shocks and fans. The L1 order of any scheme is at most 1 with discontinuities;
/// a semi-shock is characteristic on one side and smears like a contact, for which the
/// orders are 1/2 (first order) and 2/3 (second order) (Harten 1989, "ENO schemes with
/// subcell resolution"; Tang & Teng 1997). Measured: 0.63-0.90 first order, 0.72-1.0
/// second order (see the report in the crate's closing note).
const MIN_ORDER_FIRST: f64 = 0.5;
/// See [`MIN_ORDER_FIRST`].
const MIN_ORDER_SECOND: f64 = 0.65;
/// Smooth solutions: second order in space and xi, measured 1.97-2.0; first order 0.98.
const MIN_ORDER_SMOOTH_SECOND: f64 = 1.8;
/// See [`MIN_ORDER_SMOOTH_SECOND`].
const MIN_ORDER_SMOOTH_FIRST: f64 = 0.9;
/// Refinement levels of the convergence studies (kept small for the test budget).
const CELLS: [usize; 3] = [200, 400, 800];
/// The segregation number of the paper's figures 7-11.
const SR: f64 = 0.5;

fn cubic(gamma: f64) -> ExprFlux {
    load_flux("cubic", &[format!("gamma={gamma}")]).unwrap()
}

fn check_run(run: &Run, what: &str) {
    let s = &run.stats;
    assert!(
        s.max_step_mass_change < MASS_STEP_RTOL,
        "{what}: mass changed by {:e} in one step",
        s.max_step_mass_change
    );
    assert!(
        s.phi_min >= -PHI_BOUND_SLACK && s.phi_max <= 1.0 + PHI_BOUND_SLACK,
        "{what}: phi in [{}, {}]",
        s.phi_min,
        s.phi_max
    );
}

/// Least-squares slope of log2(error) against log2(cells).
fn observed_order(errors: &[f64]) -> f64 {
    let xs: Vec<f64> = CELLS.iter().map(|&n| (n as f64).log2()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.log2()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// The L1 error of a station's profile against an exact solution.
type L1Fn<'a> = dyn Fn(&Run, f64, &[f64]) -> f64 + 'a;

/// L1 errors at 0.25 and 0.5 xi_F for each refinement level.
fn errors(
    flux: &ExprFlux,
    inflow: &Inflow,
    order: Order,
    limiter: Limiter,
    cfl: f64,
    cells: &[usize],
) -> Vec<[f64; 2]> {
    let a = analyse(flux).unwrap();
    cells
        .iter()
        .map(|&n| {
            let cfg = Config::new(SR).order(order).limiter(limiter).cfl(cfl);
            let grid = Grid::uniform(n).unwrap();
            let (xi_f, l1): (f64, Box<L1Fn>) = match *inflow {
                Inflow::Homogeneous { phi0 } => {
                    let s = solve_homogeneous(flux, &a, phi0, SR).unwrap();
                    (
                        s.xi_f,
                        Box::new(move |r: &Run, xi, phi: &[f64]| {
                            l1_error(&s, flux, &r.grid, xi, phi).unwrap()
                        }),
                    )
                }
                Inflow::Graded { psi_a } => {
                    let s = solve_graded(flux, &a, psi_a, SR).unwrap();
                    (
                        s.f.xi,
                        Box::new(move |r: &Run, xi, phi: &[f64]| {
                            l1_error(&s, flux, &r.grid, xi, phi).unwrap()
                        }),
                    )
                }
                _ => unreachable!(),
            };
            let st = [0.25 * xi_f, 0.5 * xi_f];
            let run = simulate(flux, grid, inflow, cfg, st[1], &st, &mut |_| {}).unwrap();
            check_run(&run, &format!("{inflow:?} {order:?} N {n}"));
            [
                l1(&run, st[0], &run.stations[0].phi),
                l1(&run, st[1], &run.stations[1].phi),
            ]
        })
        .collect()
}

fn converges(gamma: f64) {
    let flux = cubic(gamma);
    for inflow in [
        Inflow::Homogeneous { phi0: 0.5 },
        Inflow::Graded { psi_a: 0.5 },
    ] {
        let first = errors(&flux, &inflow, Order::First, Limiter::VanLeer, 0.9, &CELLS);
        let second = errors(&flux, &inflow, Order::Second, Limiter::VanLeer, 0.9, &CELLS);
        for k in 0..2 {
            let e1: Vec<f64> = first.iter().map(|e| e[k]).collect();
            let e2: Vec<f64> = second.iter().map(|e| e[k]).collect();
            let what = format!("gamma {gamma} {inflow:?} station {k}: first {e1:?} second {e2:?}");
            for e in [&e1, &e2] {
                assert!(e.windows(2).all(|w| w[1] < w[0]), "{what}: not decreasing");
            }
            assert!(observed_order(&e1) >= MIN_ORDER_FIRST, "{what}");
            assert!(observed_order(&e2) >= MIN_ORDER_SECOND, "{what}");
            assert!(e2[2] < e1[2], "{what}: second order is not more accurate");
        }
    }
}

#[test]
fn converges_to_exact_solutions_convex_gamma_035() {
    converges(0.35);
}

#[test]
fn converges_to_exact_solutions_non_convex_gamma_065() {
    converges(0.65);
}

#[test]
fn converges_to_exact_solutions_non_convex_gamma_09() {
    converges(0.9);
}

/// Above this the L1 error would not be the smearing of a correct wave structure but a
/// wrong one: a non-classical shock in place of the semi-shock and fan moves an O(1) jump
/// across O(xi) of depth. Measured 1.1e-3 to 2.8e-3 at 400 cells.
const ENTROPY_L1_MAX: f64 = 5e-3;

fn entropy_solution(inflow: Inflow) {
    // gamma = 0.9: semi-shock AE with a fan (homogeneous, phi0 in (phi_D, phi_inf)), and
    // the graded problem with its semi-shock, non-centred fan and curved shocks (figure 10).
    // The most compressive limiter at the largest step is the usual way to provoke
    // non-classical shocks in high-resolution schemes.
    let flux = cubic(0.9);
    for lim in [
        Limiter::Minmod,
        Limiter::VanLeer,
        Limiter::MonotonisedCentral,
    ] {
        let e = errors(&flux, &inflow, Order::Second, lim, 1.0, &[100, 400]);
        for k in 0..2 {
            // Two doublings at order >= 0.6 at least.
            assert!(
                e[1][k] < ENTROPY_L1_MAX && e[1][k] < e[0][k] / 2.0_f64.powf(2.0 * 0.6),
                "{inflow:?} {lim:?} station {k}: {e:?}"
            );
        }
    }
}

#[test]
fn entropy_solution_homogeneous_semi_shock_gamma_09() {
    entropy_solution(Inflow::Homogeneous { phi0: 0.5 });
}

#[test]
fn entropy_solution_graded_semi_shock_gamma_09() {
    entropy_solution(Inflow::Graded { psi_a: 0.5 });
}

/// Far beyond xi_F the exact solution is two pure layers; the numerical one reaches them
/// to rounding (the residual decays geometrically with distance behind the last wave).
const SEGREGATED_L1_MAX: f64 = 1e-10;

#[test]
fn fully_segregated_far_field() {
    let flux = cubic(0.65);
    let a = analyse(&flux).unwrap();
    let sol = solve_homogeneous(&flux, &a, 0.3, SR).unwrap();
    for order in [Order::First, Order::Second] {
        let xi = 1.5 * sol.xi_f;
        let inflow = Inflow::Homogeneous { phi0: 0.3 };
        let run = simulate(
            &flux,
            Grid::uniform(200).unwrap(),
            &inflow,
            Config::new(SR).order(order),
            xi,
            &[],
            &mut |_| {},
        )
        .unwrap();
        check_run(&run, "segregated");
        let e = l1_error(&sol, &flux, &run.grid, xi, &run.last().phi).unwrap();
        assert!(e < SEGREGATED_L1_MAX, "{order:?}: {e}");
    }
}

/// Smooth inflow, monotone from phi ~ 1 at the base to ~ 0 at the surface, marched to
/// half the breaking distance: the solution is smooth, phi constant on characteristics
/// psi = psi0 + c(phi0(psi0)) xi (4.7), so the formal order shows.
#[test]
fn smooth_solution_converges_at_the_formal_order() {
    let flux = cubic(0.9);
    let sr = 1.0;
    // phi0 = (1 - tanh((psi - 1/2)/0.05))/2 is 1 - 2e-9 at the base: the wall layers this
    // creates move mass by ~1e-9, below the errors measured here (> 1e-7).
    let text = "0.5 - 0.5 * tanh((psi - 0.5) / 0.05)";
    let phi0 = |psi: f64| 0.5 - 0.5 * ((psi - 0.5) / 0.05).tanh();
    let dphi0 = |psi: f64| -0.5 / 0.05 / ((psi - 0.5) / 0.05).cosh().powi(2);
    let c = |phi: f64| -sr * flux.df(phi);
    // Breaking distance: 1 / max over psi0 of -d c(phi0(psi0)) / d psi0.
    let rate = (0..=10_000)
        .map(|i| {
            let p = i as f64 / 10_000.0;
            sr * flux.d2f(phi0(p)) * dphi0(p)
        })
        .fold(0.0f64, f64::max);
    let xi = 0.5 / rate;
    let exact = |psi: f64| {
        // psi0 + c(phi0(psi0)) xi = psi, monotone in psi0 before breaking: bisection.
        let (mut lo, mut hi) = (-1.0, 2.0);
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if m + c(phi0(m)) * xi < psi {
                lo = m;
            } else {
                hi = m;
            }
        }
        phi0(0.5 * (lo + hi))
    };
    for (order, min) in [
        (Order::First, MIN_ORDER_SMOOTH_FIRST),
        (Order::Second, MIN_ORDER_SMOOTH_SECOND),
    ] {
        let mut errs = Vec::new();
        for &n in &CELLS {
            let grid = Grid::uniform(n).unwrap();
            let run = simulate(
                &flux,
                grid,
                &Inflow::Formula(text.into()),
                Config::new(sr).order(order),
                xi,
                &[],
                &mut |_| {},
            )
            .unwrap();
            check_run(&run, "smooth");
            let e = run.grid.psi_edges();
            let ex: Vec<f64> = (0..n)
                .map(|i| {
                    // 5-point Gauss-Legendre on the cell.
                    let g = [
                        (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
                        (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
                        (0.5, 0.284_444_444_444_444_45),
                        (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
                        (0.953_089_922_969_332, 0.118_463_442_528_094_54),
                    ];
                    g.iter()
                        .map(|&(x, w)| w * exact(e[i] + (e[i + 1] - e[i]) * x))
                        .sum()
                })
                .collect();
            errs.push(run.grid.l1_distance(&run.last().phi, &ex));
        }
        let p = observed_order(&errs);
        assert!(p >= min, "{order:?}: errors {errs:?}, order {p}");
    }
}

/// The fully developed profile: phi at two stations far downstream differ (in L1) by less
/// than this, so the march has reached it (the approach is exponential in xi). It is
/// 1e-3 of the smallest discretisation error measured against the balance (~1e-5).
const STEADY_TOL: f64 = 1e-8;
/// Far-field errors against the balance ODE; the discrete steady state does not depend on
/// the step (IMEX stages), so these measure the depth discretisation alone.
/// Second-order observed order, measured 2.0; first order measured 1.0.
const MIN_ORDER_BALANCE_SECOND: f64 = 1.8;
/// See [`MIN_ORDER_BALANCE_SECOND`].
const MIN_ORDER_BALANCE_FIRST: f64 = 0.9;

fn far_field_converges<F: Flux>(flux: &F, sr: f64, d: Diffusivity, inflow: Inflow, xi: f64) {
    let mass = inflow.mass().unwrap();
    let balance = fully_developed(flux, sr, &d, mass).unwrap();
    for (order, min) in [
        (Order::First, MIN_ORDER_BALANCE_FIRST),
        (Order::Second, MIN_ORDER_BALANCE_SECOND),
    ] {
        let mut errs = Vec::new();
        for &n in &[50, 100, 200] {
            let cfg = Config::new(sr).order(order).diffusivity(d.clone());
            let run = simulate(
                flux,
                Grid::uniform(n).unwrap(),
                &inflow,
                cfg,
                xi,
                &[0.8 * xi],
                &mut |_| {},
            )
            .unwrap();
            check_run(&run, "diffusive");
            let change = run.grid.l1_distance(&run.stations[0].phi, &run.last().phi);
            assert!(
                change < STEADY_TOL,
                "{order:?} N {n}: still changing by {change:e}"
            );
            errs.push(
                run.grid
                    .l1_distance(&run.last().phi, &balance.cell_averages(&run.grid)),
            );
        }
        let p = (errs[0] / errs[2]).log2() / 2.0;
        assert!(p >= min, "{order:?}: errors {errs:?}, order {p}");
    }
}

#[test]
fn diffusive_far_field_is_the_logistic_balance_for_the_quadratic() {
    // Pe = S_r / D_r = 10, the value measured in experiments (section 2.3).
    let flux = load_flux("quadratic", &[]).unwrap();
    far_field_converges(
        &flux,
        1.0,
        Diffusivity::Constant(0.1),
        Inflow::Graded { psi_a: 0.4 },
        12.0,
    );
}

#[test]
fn diffusive_far_field_balance_for_the_non_convex_cubic_and_a_variable_diffusivity() {
    let flux = cubic(0.9);
    far_field_converges(
        &flux,
        1.0,
        Diffusivity::Constant(0.1),
        Inflow::Homogeneous { phi0: 0.3 },
        12.0,
    );
    let d = Diffusivity::formula("0.05 * (1 + phi)").unwrap();
    far_field_converges(&flux, 1.0, d, Inflow::Graded { psi_a: 0.5 }, 12.0);
}

/// Bagnold flow, u proportional to 1 - (1 - z)^(3/2) (6.34): the stream function
/// psi(z) = (z - 0.4 (1 - (1 - z)^(5/2))) / 0.6, u(0) = 0, psi(1) = 1.
fn bagnold_psi(z: f64) -> f64 {
    (z - 0.4 * (1.0 - (1.0 - z).powf(2.5))) / 0.6
}

/// Bagnold velocity u(z) = (5/3)(1 - (1 - z)^(3/2)) (6.34), scaled to unit volume flux.
fn bagnold_u(z: f64) -> f64 {
    (1.0 - (1.0 - z).powf(1.5)) / 0.6
}

#[test]
fn physical_grid_with_bagnold_flow() {
    // D_r = 0: cells uniform in z are cells of varying width in psi; the error against
    // the exact mapped solution, on the same psi cells, decreases under refinement.
    // u(0) = 0 makes the base cell ~h^2 thin in psi, and that cell sets the CFL step:
    // physical grids cost ~cells/3 times more steps than mapped ones for Bagnold flow.
    let flux = cubic(0.65);
    let a = analyse(&flux).unwrap();
    let sol = solve_graded(&flux, &a, 0.5, SR).unwrap();
    let xi = 0.5 * sol.f.xi;
    let mut errs = Vec::new();
    for &n in &[40, 80, 160] {
        let grid = Grid::physical(n, bagnold_psi).unwrap();
        let run = simulate(
            &flux,
            grid,
            &Inflow::Graded { psi_a: 0.5 },
            Config::new(SR).order(Order::Second),
            xi,
            &[],
            &mut |_| {},
        )
        .unwrap();
        check_run(&run, "bagnold");
        errs.push(l1_error(&sol, &flux, &run.grid, xi, &run.last().phi).unwrap());
    }
    assert!(errs[1] < errs[0] && errs[2] < errs[1], "{errs:?}");
    // D_r > 0: the far field solves S_r F = -D_r dphi/dz in z whatever u is, with the
    // mass integral of u phi dz; the cells average phi weighted by u (their psi width), so
    // the reference is weighted the same way.
    let d = Diffusivity::Constant(0.1);
    let balance = fully_developed_with(&flux, 1.0, &d, 0.5, &bagnold_u).unwrap();
    let mut errs = Vec::new();
    for &n in &[40, 80] {
        let grid = Grid::physical(n, bagnold_psi).unwrap();
        let run = simulate(
            &flux,
            grid,
            &Inflow::Graded { psi_a: 0.5 },
            Config::new(1.0).diffusivity(d.clone()),
            14.0,
            &[10.0],
            &mut |_| {},
        )
        .unwrap();
        check_run(&run, "bagnold diffusive");
        let change = run.grid.l1_distance(&run.stations[0].phi, &run.last().phi);
        assert!(change < STEADY_TOL, "N {n}: still changing by {change:e}");
        let z = run.grid.z_edges();
        let reference: Vec<f64> = (0..run.grid.cells())
            .map(|i| {
                let (lo, hi) = (z[i], z[i + 1]);
                let m = 64;
                let (mut num, mut den) = (0.0, 0.0);
                for k in 0..m {
                    let zz = lo + (hi - lo) * (k as f64 + 0.5) / m as f64;
                    num += bagnold_u(zz) * balance.phi(zz);
                    den += bagnold_u(zz);
                }
                num / den
            })
            .collect();
        errs.push(run.grid.l1_distance(&run.last().phi, &reference));
    }
    let p = (errs[0] / errs[1]).log2();
    assert!(
        p >= MIN_ORDER_BALANCE_FIRST,
        "Bagnold far field: errors {errs:?}, order {p}"
    );
}

/// The inverse of [`bagnold_psi`] by bisection (independent of the library's inverse).
fn bagnold_z(psi: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if bagnold_psi(mid) < psi {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The far-field reference of the diffusive Bagnold run on a grid's cells: the balance
/// S_r F = -D_r dphi/dz averaged over each cell with the weight u (the cells' psi width).
fn bagnold_reference(grid: &Grid, balance: &segflux_fv::Balance) -> Vec<f64> {
    let z = grid.z_edges();
    (0..grid.cells())
        .map(|i| {
            let (lo, hi) = (z[i], z[i + 1]);
            let m = 256;
            let (mut num, mut den) = (0.0, 0.0);
            for k in 0..m {
                let zz = lo + (hi - lo) * (k as f64 + 0.5) / m as f64;
                num += bagnold_u(zz) * balance.phi(zz);
                den += bagnold_u(zz);
            }
            num / den
        })
        .collect()
}

#[test]
fn mapped_grid_with_bagnold_flow() {
    // Cells uniform in psi, placed in z by the inverse map: D_r = 0 is then exactly the
    // plug-flow march in (xi, psi) (4.3), with its CFL step; the error against the exact
    // solution is no larger than on the physical grid of the same cell count, at a
    // fraction of the steps.
    let flux = cubic(0.65);
    let a = analyse(&flux).unwrap();
    let sol = solve_graded(&flux, &a, 0.5, SR).unwrap();
    let xi = 0.5 * sol.f.xi;
    let run_on = |grid: Grid| {
        simulate(
            &flux,
            grid,
            &Inflow::Graded { psi_a: 0.5 },
            Config::new(SR).order(Order::Second),
            xi,
            &[],
            &mut |_| {},
        )
        .unwrap()
    };
    for n in [40, 80] {
        let mapped = run_on(Grid::mapped(n, bagnold_z).unwrap());
        let physical = run_on(Grid::physical(n, bagnold_psi).unwrap());
        check_run(&mapped, "bagnold mapped");
        let e_m = l1_error(&sol, &flux, &mapped.grid, xi, &mapped.last().phi).unwrap();
        let e_p = l1_error(&sol, &flux, &physical.grid, xi, &physical.last().phi).unwrap();
        assert!(e_m <= e_p, "N {n}: mapped {e_m:e} vs physical {e_p:e}");
        assert!(
            mapped.stats.steps * 5 < physical.stats.steps,
            "N {n}: steps {} vs {}",
            mapped.stats.steps,
            physical.stats.steps
        );
    }
    // D_r > 0: the diffusive flux carried through the map, D dphi/dz with z distances
    // between z(psi centres); the far field converges to the balance S_r F = -D_r dphi/dz
    // (an ODE in z solved independently), at least as accurately as on the physical grid.
    let d = Diffusivity::Constant(0.1);
    let balance = fully_developed_with(&flux, 1.0, &d, 0.5, &bagnold_u).unwrap();
    let mut errs = Vec::new();
    for &n in &[40, 80] {
        let mut e = [0.0; 2];
        for (k, grid) in [
            Grid::mapped(n, bagnold_z).unwrap(),
            Grid::physical(n, bagnold_psi).unwrap(),
        ]
        .into_iter()
        .enumerate()
        {
            let run = simulate(
                &flux,
                grid,
                &Inflow::Graded { psi_a: 0.5 },
                Config::new(1.0).diffusivity(d.clone()),
                14.0,
                &[10.0],
                &mut |_| {},
            )
            .unwrap();
            check_run(&run, "bagnold diffusive");
            let change = run.grid.l1_distance(&run.stations[0].phi, &run.last().phi);
            assert!(change < STEADY_TOL, "N {n}: still changing by {change:e}");
            let reference = bagnold_reference(&run.grid, &balance);
            e[k] = run.grid.l1_distance(&run.last().phi, &reference);
        }
        eprintln!(
            "N {n}: far-field L1 error mapped {:e}, physical {:e}",
            e[0], e[1]
        );
        // The same first-order accuracy: within a factor 1.5 of the physical grid's.
        assert!(
            e[0] < 1.5 * e[1],
            "N {n}: mapped {:e} vs physical {:e}",
            e[0],
            e[1]
        );
        errs.push(e[0]);
    }
    let p = (errs[0] / errs[1]).log2();
    assert!(
        p >= MIN_ORDER_BALANCE_FIRST,
        "mapped far field: errors {errs:?}, order {p}"
    );
}

#[test]
fn exact_cell_averages_conserve_mass() {
    let flux = cubic(0.9);
    let a = analyse(&flux).unwrap();
    let sol = solve_graded(&flux, &a, 0.5, SR).unwrap();
    let grid = Grid::uniform(300).unwrap();
    for xi in [0.1, 0.3 * sol.f.xi, 0.8 * sol.f.xi] {
        let avg = exact_cell_averages(&sol, &flux, &grid, xi).unwrap();
        // Gauss on fan pieces with the sqrt branch at DE: 1e-7 absolute.
        assert!((grid.integrate(&avg) - 0.5).abs() < 1e-7, "xi {xi}");
    }
}

#[test]
fn layered_inflow_conserves_mass_and_bounds() {
    let flux = cubic(0.9);
    let inflow = Inflow::Layers(vec![
        Layer { top: 0.2, phi: 0.0 },
        Layer { top: 0.5, phi: 1.0 },
        Layer { top: 0.8, phi: 0.3 },
        Layer { top: 1.0, phi: 0.9 },
    ]);
    for order in [Order::First, Order::Second] {
        let run = simulate(
            &flux,
            Grid::uniform(300).unwrap(),
            &inflow,
            Config::new(SR)
                .order(order)
                .diffusivity(Diffusivity::Constant(0.01)),
            3.0,
            &[],
            &mut |_| {},
        )
        .unwrap();
        check_run(&run, "layers");
        assert!((run.stats.mass - inflow.mass().unwrap()).abs() < 1e-12);
    }
}

/// With a very strong remixing the profile is fully mixed: phi equals its depth average
/// (the mass, psi spanning [0, 1]) in every cell, to the rounding of the solve.
const MIXED_TOL: f64 = 1e-12;

/// The implicit diffusion step keeps phi in [0, 1] exactly, and the mass to rounding, for
/// any D_r (D_r = 1e15 gave phi from -10.3 to 16.8); at 1e15 the profile is fully mixed.
#[test]
fn any_diffusivity_keeps_phi_in_bounds() {
    let flux = cubic(0.9);
    let inflows = [
        Inflow::Homogeneous { phi0: 0.5 },
        Inflow::Graded { psi_a: 0.3 },
        Inflow::Layers(vec![
            Layer { top: 0.2, phi: 1.0 },
            Layer { top: 0.6, phi: 0.0 },
            Layer { top: 1.0, phi: 0.8 },
        ]),
    ];
    let grids = || {
        [
            Grid::uniform(80).unwrap(),
            Grid::physical(80, bagnold_psi).unwrap(),
        ]
    };
    let formula = Diffusivity::parse("1e15 * (1 + phi)").unwrap();
    for d in [1e-3, 1.0, 1e3, 1e15]
        .map(Diffusivity::Constant)
        .into_iter()
        .chain([formula])
    {
        for inflow in &inflows {
            for grid in grids() {
                for order in [Order::First, Order::Second] {
                    let what = format!("D_r {} {inflow:?} {order:?}", d.describe());
                    let cfg = Config::new(SR).order(order).diffusivity(d.clone());
                    let run =
                        simulate(&flux, grid.clone(), inflow, cfg, 0.3, &[], &mut |_| {}).unwrap();
                    check_run(&run, &what);
                    let s = &run.stats;
                    assert!(s.phi_min >= 0.0 && s.phi_max <= 1.0, "{what}: {s:?}");
                    let mass = inflow.mass().unwrap();
                    assert!(s.mass_drift < MASS_STEP_RTOL, "{what}: {s:?}");
                    if d.at(0.5) >= 1e15 {
                        let worst = run
                            .last()
                            .phi
                            .iter()
                            .map(|p| (p - mass).abs())
                            .fold(0.0, f64::max);
                        assert!(worst < MIXED_TOL, "{what}: {worst:e} from {mass}");
                    }
                }
            }
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let flux = cubic(0.9);
    let g = || Grid::uniform(50).unwrap();
    let h = Inflow::Homogeneous { phi0: 0.5 };
    let run =
        |grid, inflow: &Inflow, cfg, xi| simulate(&flux, grid, inflow, cfg, xi, &[], &mut |_| {});
    let is_param = |r: Result<Run, Error>, name: &str| match r {
        Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
        Err(e) => panic!("{name}: wrong error {e}"),
        Ok(_) => panic!("{name}: accepted"),
    };
    is_param(run(g(), &h, Config::new(0.0), 1.0), "S_r");
    is_param(run(g(), &h, Config::new(f64::NAN), 1.0), "S_r");
    is_param(run(g(), &h, Config::new(0.5).cfl(1.5), 1.0), "cfl");
    is_param(run(g(), &h, Config::new(0.5), -1.0), "xi_end");
    is_param(run(g(), &h, Config::new(0.5), f64::INFINITY), "xi_end");
    assert!(matches!(
        Grid::uniform(1),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        Diffusivity::constant(-0.1),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        run(
            g(),
            &Inflow::Homogeneous { phi0: 1.5 },
            Config::new(0.5),
            1.0
        ),
        Err(Error::Generic(segflux_generic::Error::BadInflow { .. }))
    ));
    let mut cfg = Config::new(0.5);
    cfg.max_steps = 10;
    assert!(matches!(
        run(g(), &h, cfg, 100.0),
        Err(Error::TooManySteps { .. })
    ));
    // A flux that violates (2.13) is refused by the analysis.
    let bad = load_flux("cubic", &["gamma=1.5".to_string()]);
    assert!(bad.is_err());
}

/// The pinched graded structure below psi_A* (not in the paper): second-order FV converges
/// to the exact field at stations between G and H (lens below small particles) and between
/// H and F (lens below the large particles), and the exact field conserves mass there.
#[test]
fn converges_to_the_pinched_graded_structure() {
    /// The L1 order required by the issue for this structure; the full study (400-3200
    /// cells, five fluxes) measured 0.77-1.08 (README, notes on the paper).
    const MIN_ORDER_PINCHED: f64 = 0.7;
    /// Refinement levels (the study's first three).
    const PINCHED_CELLS: [usize; 3] = [400, 800, 1600];
    let flux = cubic(0.9);
    let a = analyse(&flux).unwrap();
    let psi_a = 0.03;
    let sol = solve_graded(&flux, &a, psi_a, SR).unwrap();
    let (g, h) = (sol.g().unwrap(), sol.h().unwrap());
    let st = [0.5 * (g.xi + h.xi), 0.5 * (h.xi + sol.f.xi)];
    let inflow = Inflow::Graded { psi_a };
    let mut errs = vec![[0.0; 2]; PINCHED_CELLS.len()];
    for (k, &n) in PINCHED_CELLS.iter().enumerate() {
        let cfg = Config::new(SR)
            .order(Order::Second)
            .limiter(Limiter::VanLeer);
        let run = simulate(
            &flux,
            Grid::uniform(n).unwrap(),
            &inflow,
            cfg,
            st[1],
            &st,
            &mut |_| {},
        )
        .unwrap();
        check_run(&run, &format!("pinched N {n}"));
        for j in 0..2 {
            errs[k][j] = l1_error(&sol, &flux, &run.grid, st[j], &run.stations[j].phi).unwrap();
        }
    }
    for j in 0..2 {
        let e: Vec<f64> = errs.iter().map(|e| e[j]).collect();
        assert!(e.windows(2).all(|w| w[1] < w[0]), "station {j}: {e:?}");
        let xs: Vec<f64> = PINCHED_CELLS.iter().map(|&n| (n as f64).log2()).collect();
        let slope = -(e[2].log2() - e[0].log2()) / (xs[2] - xs[0]);
        assert!(
            slope >= MIN_ORDER_PINCHED,
            "station {j}: {e:?}, order {slope}"
        );
    }
}
