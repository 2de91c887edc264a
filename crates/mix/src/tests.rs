//! Tests of the march against independent answers: the bidisperse exact solutions of
//! segflux-generic and front tracking of segflux-track (N = 2), reductions of ternary
//! mixtures to bidisperse problems, conservation, positivity.
//!
//! Convergence criterion used throughout ([`assert_converges`]): on three grids (h, h/2,
//! h/4) the least-squares slope of log L1 against log h must be at least
//! [`MIN_REFINEMENT_ORDER`], and on the finest grid the error must be within
//! [`FV_REFERENCE_FACTOR`] of segflux-fv's error on the same problem and grid (its exact
//! Godunov flux is the least dissipative first-order flux, so it is the yardstick of what a
//! scheme of this order achieves there). Three grids rather than two: where a shock crosses
//! cell edges differently on two grids, the error of one pair can stall (segflux-fv itself
//! goes from 1.43e-3 to 1.28e-3 between 100 and 200 cells on the three-layer problem).

use segflux_fv::{exact_cell_averages, Config, Grid, Inflow, Layer, Order};
use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous, ExprFlux};

use crate::{simulate, MixConfig, MixInflow, MixLayer, Mixture};

/// Smallest observed L1 order accepted (the least-squares slope over [`GRIDS`]): a monotone
/// scheme converges at least like h^(1/2) in L1 where the solution has shocks (Kuznetsov
/// 1976); the slopes measured here over 100-400 cells were 0.58-0.82 at first order and
/// 0.59-0.99 at second order (segflux-fv's own slope over 50-200 cells on the quartic's
/// graded problem is 0.56: 50 cells are not yet in the asymptotic range); an order below
/// 1/2 means the scheme is not converging to that solution.
const MIN_REFINEMENT_ORDER: f64 = 0.5;
/// Largest ratio of the mixture march's L1 error to segflux-fv's on the same grid (the
/// middle one, 200 cells): the HLL flux is more dissipative than the exact Godunov flux of
/// segflux-fv at first order, and the limiters and the entropy treatment differ at second
/// order; the ratios measured were 0.51-1.57, so 2.5 fails a scheme that converges to the
/// solution at a visibly worse rate.
const FV_REFERENCE_FACTOR: f64 = 2.5;
/// The grids of the default tests (cells): refinement by 2 twice, from where the errors of
/// these problems are in their asymptotic range.
const GRIDS: [usize; 3] = [100, 200, 400];
/// Node spacing of the front-tracking reference: its L1 error is O(delta) ~ 1e-3 at most,
/// below the FV errors it is compared with at 200 cells (> 2e-3) by a factor 2 or more.
const TRACK_DELTA: f64 = 1.0 / 1024.0;
/// Largest mass drift of a run (any species, relative to the total mass 1): a few ulps per
/// step over at most a few thousand steps.
const MASS_DRIFT_TOL: f64 = 1e-13;
/// Largest |sum_k phi_k - 1| of a run: rounding, as for the mass.
const SUM_TOL: f64 = 1e-13;

/// The bidisperse family `family` (cubic or quartic) as a two-species mixture: fines and
/// coarse, g = `law` in phi_s with the rate the family's normalisation A, and the segflux
/// flux it must reproduce.
pub(crate) fn bidisperse(family: &str, law: &str, gamma: f64) -> (Mixture, ExprFlux) {
    let flux = load_flux(family, &[format!("gamma={gamma}")]).unwrap();
    let a = flux.scale();
    let mix = Mixture::from_pairs(
        "bidisperse",
        &["fine", "coarse"],
        &[("coarse", "fine", a, law)],
        &[("gamma", gamma)],
    )
    .unwrap();
    (mix, flux)
}

/// Species k's profile of a cell-major state.
pub(crate) fn species(phi: &[f64], k: usize, n: usize) -> Vec<f64> {
    phi.iter().skip(k).step_by(n).copied().collect()
}

/// A bidisperse inflow both as a segflux-fv inflow of the fines and as layers of the
/// mixture (fines, coarse) with `extra` zero species inserted at `at`.
fn two_species_layers(layers: &[(f64, f64)], extra_at: Option<usize>) -> (Inflow, MixInflow) {
    let fv = Inflow::Layers(
        layers
            .iter()
            .map(|&(top, phi)| Layer { top, phi })
            .collect(),
    );
    let mix = MixInflow::Layers(
        layers
            .iter()
            .map(|&(top, phi)| {
                let mut c = vec![phi, 1.0 - phi];
                if let Some(k) = extra_at {
                    c.insert(k, 0.0);
                }
                MixLayer { top, phi: c }
            })
            .collect(),
    );
    (fv, mix)
}

/// The problems of the bidisperse reductions: (label, layers (top, phi_fines)).
const PROBLEMS: [(&str, &[(f64, f64)]); 3] = [
    ("homogeneous phi0 = 0.5", &[(1.0, 0.5)]),
    ("graded psi_A = 0.5", &[(0.5, 0.0), (1.0, 1.0)]),
    ("three layers", &[(0.25, 0.3), (0.6, 0.9), (1.0, 0.1)]),
];

const SR: f64 = 0.5;
const XI: f64 = 1.0;

/// The exact (or front-tracking) solution of a problem of [`PROBLEMS`], solved once.
pub(crate) enum Reference {
    /// Section 5.
    Homogeneous(segflux_generic::HomogeneousSolution),
    /// Section 6.
    Graded(segflux_generic::GradedSolution),
    /// Front tracking at [`TRACK_DELTA`].
    Track(Box<segflux_track::TrackSolution>),
}

impl Reference {
    /// Solve the problem with the exact engines (one layer: homogeneous; two layers 0 | 1:
    /// graded) or by front tracking.
    #[allow(clippy::float_cmp)] // the graded inflow is exactly 0 below, 1 above
    pub(crate) fn new(flux: &ExprFlux, layers: &[(f64, f64)]) -> Reference {
        let a = analyse(flux).unwrap();
        match layers {
            [(_, phi0)] => Reference::Homogeneous(solve_homogeneous(flux, &a, *phi0, SR).unwrap()),
            [(psi_a, lo), (_, hi)] if *lo == 0.0 && *hi == 1.0 => {
                Reference::Graded(solve_graded(flux, &a, *psi_a, SR).unwrap())
            }
            _ => {
                let (fv, _) = two_species_layers(layers, None);
                Reference::Track(Box::new(
                    segflux_track::solve(flux, SR, &fv, TRACK_DELTA, XI).unwrap(),
                ))
            }
        }
    }

    /// The fines' cell averages at [`XI`].
    pub(crate) fn cells(&self, flux: &ExprFlux, grid: &Grid) -> Vec<f64> {
        match self {
            Reference::Homogeneous(s) => exact_cell_averages(s, flux, grid, XI).unwrap(),
            Reference::Graded(s) => exact_cell_averages(s, flux, grid, XI).unwrap(),
            Reference::Track(t) => t.cell_averages(XI, grid.psi_edges()).unwrap(),
        }
    }
}

/// segflux-fv's L1 error for the same problem.
fn fv_error(
    flux: &ExprFlux,
    reference: &Reference,
    layers: &[(f64, f64)],
    order: Order,
    cells: usize,
) -> f64 {
    let grid = Grid::uniform(cells).unwrap();
    let (fv, _) = two_species_layers(layers, None);
    let run = segflux_fv::simulate(
        flux,
        grid.clone(),
        &fv,
        Config::new(SR).order(order),
        XI,
        &[],
        &mut |_| {},
    )
    .unwrap();
    grid.l1_distance(&run.last().phi, &reference.cells(flux, &grid))
}

/// The least-squares slope of log(error) against log(1 / cells): the observed order.
pub(crate) fn observed_order(cells: &[usize], errors: &[f64]) -> f64 {
    let x: Vec<f64> = cells.iter().map(|&c| (c as f64).ln()).collect();
    let y: Vec<f64> = errors.iter().map(|e| -e.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Check the criterion of the module docs for errors on [`GRIDS`].
fn assert_converges(what: &str, errors: [f64; 3], fv_fine: f64) {
    let order = observed_order(&GRIDS, &errors);
    assert!(
        order >= MIN_REFINEMENT_ORDER,
        "{what}: L1 {errors:?} on {GRIDS:?} cells, observed order {order:.2}"
    );
    assert!(
        errors[1] <= FV_REFERENCE_FACTOR * fv_fine,
        "{what}: L1 {:.3e} at {} cells vs segflux-fv {fv_fine:.3e}",
        errors[1],
        GRIDS[1]
    );
}

/// March `mix` on `inflow` and return the fines' profile (`fines` lists the species whose
/// sum is compared) with the checks every run must pass.
fn march(
    mix: &Mixture,
    inflow: &MixInflow,
    order: Order,
    cells: usize,
    fines: &[usize],
) -> (Grid, Vec<f64>) {
    let grid = Grid::uniform(cells).unwrap();
    let run = simulate(
        mix,
        grid.clone(),
        inflow,
        MixConfig::new(SR).order(order),
        XI,
        &[],
        &mut |_| {},
    )
    .unwrap();
    let s = &run.stats;
    assert!(
        s.mass_drift < MASS_DRIFT_TOL,
        "mass drift {:e}",
        s.mass_drift
    );
    assert!(s.sum_error < SUM_TOL, "sum error {:e}", s.sum_error);
    assert!(s.phi_min >= 0.0, "phi_min {:e}", s.phi_min);
    let n = mix.len();
    let last = &run.last().phi;
    let profile = (0..cells)
        .map(|i| fines.iter().map(|&k| last[i * n + k]).sum())
        .collect();
    (grid, profile)
}

/// N = 2 with the cubic at gamma = 0.35 (convex) and 0.9 (non-convex: semi-shocks), and the
/// quartic at 0.8: the march converges to the exact homogeneous (section 5) and graded
/// (section 6) solutions of segflux-generic and to front tracking for a three-layer inflow,
/// at first and second order.
#[test]
fn bidisperse_reproduces_exact_solutions_and_tracking() {
    let cases = [
        ("cubic", "1 - gamma * phi_s", 0.35),
        ("cubic", "1 - gamma * phi_s", 0.9),
        ("quartic", "(1 - gamma * phi_s)^2", 0.8),
    ];
    for (family, law, gamma) in cases {
        let (mix, flux) = bidisperse(family, law, gamma);
        for (label, layers) in PROBLEMS {
            let (_, inflow) = two_species_layers(layers, None);
            let reference = Reference::new(&flux, layers);
            for order in [Order::First, Order::Second] {
                let errors = GRIDS.map(|cells| {
                    let (grid, fines) = march(&mix, &inflow, order, cells, &[0]);
                    grid.l1_distance(&fines, &reference.cells(&flux, &grid))
                });
                let what = format!("{family} gamma = {gamma}, {label}, {order:?}");
                let fv = fv_error(&flux, &reference, layers, order, GRIDS[1]);
                assert_converges(&what, errors, fv);
            }
        }
    }
}

/// A ternary mixture whose middle species is absent everywhere is the bidisperse problem of
/// the other two: the absent species stays exactly zero (every term of its update carries
/// its concentration), and the other two converge to the bidisperse solution.
#[test]
#[allow(clippy::float_cmp)] // the absent species must stay exactly zero
fn ternary_with_an_absent_species_is_bidisperse() {
    let gamma = 0.9;
    let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
    let a = flux.scale();
    let mix = Mixture::from_pairs(
        "ternary",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 0.7, "1 + phi_coarse"),
            ("coarse", "fine", a, "1 - gamma * phi_s"),
            ("coarse", "medium", 1.3, "1"),
        ],
        &[("gamma", gamma)],
    )
    .unwrap();
    // The graded and three-layer problems (fans, semi-shocks, interactions); the
    // homogeneous one adds nothing here that the bidisperse test does not check.
    for (label, layers) in &PROBLEMS[1..] {
        let (label, layers) = (*label, *layers);
        let (_, inflow) = two_species_layers(layers, Some(1));
        let reference = Reference::new(&flux, layers);
        for order in [Order::First, Order::Second] {
            let errors = GRIDS.map(|cells| {
                let grid = Grid::uniform(cells).unwrap();
                let run = simulate(
                    &mix,
                    grid.clone(),
                    &inflow,
                    MixConfig::new(SR).order(order),
                    XI,
                    &[],
                    &mut |_| {},
                )
                .unwrap();
                let last = &run.last().phi;
                assert!(species(last, 1, 3).iter().all(|&p| p == 0.0));
                grid.l1_distance(&species(last, 0, 3), &reference.cells(&flux, &grid))
            });
            assert_converges(
                &format!("absent medium, {label}, {order:?}"),
                errors,
                fv_error(&flux, &reference, layers, order, GRIDS[1]),
            );
        }
    }
}

/// Two species with identical behaviour (no segregation between them, the same law and
/// rate with the third) merge into the bidisperse problem of their sum. The law is written
/// in phi_l = 1 - (phi_a + phi_b), so that it is the cubic's 1 - gamma phi_s of the sum.
/// The two are given different inflow profiles: only their sum is bidisperse.
#[test]
fn identical_species_merge_into_their_sum() {
    let gamma = 0.9;
    let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
    let a = flux.scale();
    let mix = Mixture::from_pairs(
        "two colours of fines",
        &["fine_a", "fine_b", "coarse"],
        &[
            ("coarse", "fine_a", a, "1 - gamma * (1 - phi_l)"),
            ("coarse", "fine_b", a, "1 - gamma * (1 - phi_l)"),
        ],
        &[("gamma", gamma)],
    )
    .unwrap();
    for (label, layers) in &PROBLEMS[1..] {
        let (label, layers) = (*label, *layers);
        // Colour a is 30 % of the fines in the lower half of the depth, 80 % in the upper.
        let split = |top: f64| if top <= 0.5 { 0.3 } else { 0.8 };
        let mut pieces: Vec<(f64, f64)> = Vec::new();
        let mut below = 0.0;
        for &(top, phi) in layers {
            if below < 0.5 && top > 0.5 {
                pieces.push((0.5, phi));
            }
            pieces.push((top, phi));
            below = top;
        }
        let inflow = MixInflow::Layers(
            pieces
                .iter()
                .map(|&(top, phi)| MixLayer {
                    top,
                    phi: vec![split(top) * phi, (1.0 - split(top)) * phi, 1.0 - phi],
                })
                .collect(),
        );
        let reference = Reference::new(&flux, layers);
        for order in [Order::First, Order::Second] {
            let errors = GRIDS.map(|cells| {
                let (grid, sum) = march(&mix, &inflow, order, cells, &[0, 1]);
                grid.l1_distance(&sum, &reference.cells(&flux, &grid))
            });
            assert_converges(
                &format!("merged fines, {label}, {order:?}"),
                errors,
                fv_error(&flux, &reference, layers, order, GRIDS[1]),
            );
        }
    }
}

/// Refinement tables of the bidisperse reduction (run with `cargo test -p segflux-mix
/// --release -- --ignored --nocapture refinement_tables_bidisperse`).
#[test]
#[ignore]
fn refinement_tables_bidisperse() {
    for (family, law, gamma) in [
        ("cubic", "1 - gamma * phi_s", 0.35),
        ("cubic", "1 - gamma * phi_s", 0.9),
    ] {
        let (mix, flux) = bidisperse(family, law, gamma);
        for (label, layers) in PROBLEMS {
            let (_, inflow) = two_species_layers(layers, None);
            let reference = Reference::new(&flux, layers);
            for order in [Order::First, Order::Second] {
                println!("\n{family} gamma = {gamma}, {label}, {order:?}, S_r = {SR}, xi = {XI}");
                println!("| cells | L1 mix | order | L1 segflux-fv | mass drift |");
                println!("|---|---|---|---|---|");
                let mut prev: Option<f64> = None;
                let grids = [100, 200, 400, 800, 1600];
                let mut all = Vec::new();
                for cells in grids {
                    let grid = Grid::uniform(cells).unwrap();
                    let run = simulate(
                        &mix,
                        grid.clone(),
                        &inflow,
                        MixConfig::new(SR).order(order),
                        XI,
                        &[],
                        &mut |_| {},
                    )
                    .unwrap();
                    let l1 = grid.l1_distance(
                        &species(&run.last().phi, 0, 2),
                        &reference.cells(&flux, &grid),
                    );
                    let o = prev.map_or("".to_string(), |p| format!("{:.2}", (p / l1).log2()));
                    println!(
                        "| {cells} | {l1:.3e} | {o} | {:.3e} | {:.1e} |",
                        fv_error(&flux, &reference, layers, order, cells),
                        run.stats.mass_drift
                    );
                    prev = Some(l1);
                    all.push(l1);
                }
                println!(
                    "least-squares order over {grids:?}: {:.2}",
                    observed_order(&grids, &all)
                );
            }
        }
    }
}

/// Constant rates with r_31 below r_21 and r_32 (non-monotone in the size ratio): an
/// elliptic region around the middle of the simplex (analysis::tests).
fn non_monotone() -> Mixture {
    Mixture::from_pairs(
        "non-monotone",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 1.0, "1"),
            ("coarse", "fine", 0.2, "1"),
            ("coarse", "medium", 1.0, "1"),
        ],
        &[],
    )
    .unwrap()
}

/// How much later (as a factor of the station) the diffusive second-order march may first
/// meet the elliptic region than the non-diffuse first-order one: diffusion and the sharper
/// scheme move the first elliptic cell by a few steps, not by a factor 2.
const ELLIPTIC_XI_FACTOR: f64 = 2.0;
/// How many cells apart the two marches may first meet it (the region is met at the
/// surface, where the fines-free layer forms; 5 cells of 100 is the width of that front).
const ELLIPTIC_CELLS_APART: usize = 5;

/// An inflow inside the elliptic region is refused at xi = 0; a hyperbolic inflow whose
/// march enters it is stopped there, with the station, the cell and the composition; with
/// D_r > 0 and the policy `Proceed` the march continues, records where it first met the
/// region, and keeps positivity, the sums and the masses.
#[test]
fn elliptic_states_are_refused_or_recorded() {
    use crate::{EllipticPolicy, Error};
    let mix = non_monotone();
    let grid = Grid::uniform(100).unwrap();
    let run = |inflow: &MixInflow, cfg: MixConfig| {
        simulate(&mix, grid.clone(), inflow, cfg, 1.0, &[], &mut |_| {})
    };
    let inside = MixInflow::Uniform(vec![0.45, 0.1, 0.45]);
    match run(&inside, MixConfig::new(1.0)) {
        Err(Error::Elliptic { xi, .. }) => assert!(xi <= 0.0, "{xi}"),
        other => panic!("{other:?}"),
    }
    let outside = MixInflow::Uniform(vec![0.8, 0.1, 0.1]);
    assert_eq!(
        crate::speeds(&mix, &[0.8, 0.1, 0.1]).unwrap().class,
        crate::Class::Strict
    );
    let (xi_met, cell_met) = match run(&outside, MixConfig::new(1.0)) {
        Err(e @ Error::Elliptic { .. }) => {
            let text = e.to_string();
            assert!(text.contains("has complex wave speeds"), "{text}");
            let Error::Elliptic { xi, cell, .. } = e else {
                unreachable!()
            };
            assert!(xi > 0.0 && xi < 1.0, "{xi}");
            (xi, cell)
        }
        other => panic!("{other:?}"),
    };
    match run(
        &outside,
        MixConfig::new(1.0).elliptic(EllipticPolicy::Proceed),
    ) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "D_r"),
        other => panic!("{other:?}"),
    }
    let ok = run(
        &outside,
        MixConfig::new(1.0)
            .dr(0.01)
            .order(Order::Second)
            .elliptic(EllipticPolicy::Proceed),
    )
    .unwrap();
    let ev = ok.elliptic.expect("the march meets the elliptic region");
    assert!(
        ev.xi > 0.0 && ev.xi <= ELLIPTIC_XI_FACTOR * xi_met,
        "{} vs {xi_met}",
        ev.xi
    );
    assert!(
        ev.cell.abs_diff(cell_met) <= ELLIPTIC_CELLS_APART,
        "{} vs {cell_met}",
        ev.cell
    );
    assert!(ok.stats.elliptic_steps > 0);
    assert!(ok.stats.phi_min >= 0.0 && ok.stats.mass_drift < MASS_DRIFT_TOL);
    assert!(ok.stats.sum_error < SUM_TOL);
}

/// The ternary mixture of the exact-solution tests: additive rates sigma = (0, 1, 2.5).
pub(crate) fn ternary_additive() -> Mixture {
    Mixture::from_pairs(
        "ternary",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 1.0, "1"),
            ("coarse", "fine", 2.5, "1"),
            ("coarse", "medium", 1.5, "1"),
        ],
        &[],
    )
    .unwrap()
}

/// Smallest L1 order of the ternary march against the exact solution: the solution is
/// made of shocks and constant states only, whose L1 error is O(h) for a monotone scheme
/// and for the limited second-order one alike; measured 0.93-1.26 over 100-400 cells.
const TERNARY_MIN_ORDER: f64 = 0.8;
/// Largest error of the march's purity distances at 400 cells: the threshold of
/// [`crate::observables::PURITY_CELLS`] cell widths is crossed that many cells' travel
/// before the exact merge (measured 0.007-0.010 at 400 cells, halving with the cells).
const PURITY_XI_TOL: f64 = 0.02;

/// The ternary march against the exact homogeneous solution (crate::exact) for additive
/// and non-additive monotone rates: L1 over all species at three stations (before the
/// depletion fronts meet, between, after the final layers formed) at the order of a
/// shock-only solution, and the purity distances.
#[test]
fn ternary_march_converges_to_the_exact_solution() {
    use crate::TernaryExact;
    let non_additive = Mixture::from_pairs(
        "ternary",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 1.0, "1"),
            ("coarse", "fine", 1.5, "1"),
            ("coarse", "medium", 0.8, "1"),
        ],
        &[],
    )
    .unwrap();
    for (mix, u) in [
        (ternary_additive(), [0.3, 0.3, 0.4]),
        (non_additive, [0.5, 0.2, 0.3]),
    ] {
        let sr = 1.0;
        let ex = TernaryExact::new(&mix, &u, sr).unwrap();
        let xi_pure = ex.purity_distances();
        let stations = [
            0.5 * ex.meet.0,
            0.5 * (ex.meet.0 + xi_pure[0].min(xi_pure[2])),
        ];
        let xi_end = 1.2 * xi_pure[1];
        for order in [Order::First, Order::Second] {
            let mut errors = vec![[0.0; 3]; GRIDS.len()];
            let mut purity = Vec::new();
            for (g, &cells) in GRIDS.iter().enumerate() {
                let grid = Grid::uniform(cells).unwrap();
                let run = simulate(
                    &mix,
                    grid.clone(),
                    &MixInflow::Uniform(u.to_vec()),
                    MixConfig::new(sr).order(order),
                    xi_end,
                    &stations,
                    &mut |_| {},
                )
                .unwrap();
                assert!(run.stats.mass_drift < MASS_DRIFT_TOL);
                assert!(run.stats.sum_error < SUM_TOL && run.stats.phi_min >= 0.0);
                for (s, st) in run.stations.iter().enumerate() {
                    let exact = ex.cell_averages(st.xi, grid.psi_edges());
                    errors[g][s] = st
                        .phi
                        .iter()
                        .zip(&exact)
                        .enumerate()
                        .map(|(idx, (a, b))| grid.widths()[idx / 3] * (a - b).abs())
                        .sum();
                }
                purity.push(run.observables.purity_distance.clone());
                assert_eq!(run.observables.order, vec![0, 1, 2]);
            }
            for s in 0..3 {
                let e: Vec<f64> = errors.iter().map(|x| x[s]).collect();
                let o = observed_order(&GRIDS, &e);
                assert!(
                    o >= TERNARY_MIN_ORDER,
                    "{u:?} {order:?} station {s}: L1 {e:?}, order {o:.2}"
                );
            }
            let fine = purity.last().unwrap();
            for k in 0..3 {
                let got = fine[k].expect("every layer is pure by xi_end");
                assert!(
                    (got - xi_pure[k]).abs() <= PURITY_XI_TOL,
                    "{u:?} {order:?} species {k}: {got} vs exact {}",
                    xi_pure[k]
                );
            }
        }
    }
}

/// Refinement tables of the ternary march against the exact solution (run with
/// `cargo test -p segflux-mix -- --ignored --nocapture refinement_tables_ternary`).
#[test]
#[ignore]
fn refinement_tables_ternary() {
    use crate::TernaryExact;
    let mix = ternary_additive();
    let u = [0.3, 0.3, 0.4];
    let sr = 1.0;
    let ex = TernaryExact::new(&mix, &u, sr).unwrap();
    let xi_pure = ex.purity_distances();
    let stations = [
        0.5 * ex.meet.0,
        0.5 * (ex.meet.0 + xi_pure[0].min(xi_pure[2])),
    ];
    let xi_end = 1.2 * xi_pure[1];
    println!(
        "exact: meet {:?}, fines pure {:?}, coarse pure {:?}",
        ex.meet, ex.fines_pure, ex.coarse_pure
    );
    for order in [Order::First, Order::Second] {
        println!("\nternary additive rates (1, 2.5, 1.5), U0 = {u:?}, S_r = {sr}, {order:?}");
        println!("| cells | L1 xi = {:.3} | order | L1 xi = {:.3} | order | L1 xi = {:.3} | order | purity fine / medium / coarse | mass drift | sum error |", stations[0], stations[1], xi_end);
        println!("|---|---|---|---|---|---|---|---|---|---|");
        let mut prev: Option<[f64; 3]> = None;
        let grids = [50, 100, 200, 400, 800, 1600];
        let mut all = Vec::new();
        for cells in grids {
            let grid = Grid::uniform(cells).unwrap();
            let run = simulate(
                &mix,
                grid.clone(),
                &MixInflow::Uniform(u.to_vec()),
                MixConfig::new(sr).order(order),
                xi_end,
                &stations,
                &mut |_| {},
            )
            .unwrap();
            let mut e = [0.0; 3];
            for (s, st) in run.stations.iter().enumerate() {
                let exact = ex.cell_averages(st.xi, grid.psi_edges());
                e[s] = st
                    .phi
                    .iter()
                    .zip(&exact)
                    .enumerate()
                    .map(|(idx, (a, b))| grid.widths()[idx / 3] * (a - b).abs())
                    .sum();
            }
            let o =
                |s: usize| prev.map_or(String::new(), |p| format!("{:.2}", (p[s] / e[s]).log2()));
            let p: Vec<String> = run
                .observables
                .purity_distance
                .iter()
                .map(|x| x.map_or("-".into(), |v| format!("{v:.4}")))
                .collect();
            println!(
                "| {cells} | {:.3e} | {} | {:.3e} | {} | {:.3e} | {} | {} | {:.1e} | {:.1e} |",
                e[0],
                o(0),
                e[1],
                o(1),
                e[2],
                o(2),
                p.join(" / "),
                run.stats.mass_drift,
                run.stats.sum_error
            );
            prev = Some(e);
            all.push(e);
        }
        let ls: Vec<String> = (0..3)
            .map(|s| {
                let e: Vec<f64> = all.iter().map(|x| x[s]).collect();
                format!("{:.2}", observed_order(&grids, &e))
            })
            .collect();
        println!("least-squares orders over {grids:?}: {}", ls.join(" / "));
        println!(
            "exact purity: {:.4} / {:.4} / {:.4}",
            xi_pure[0], xi_pure[1], xi_pure[2]
        );
    }
}

/// Smallest L1 order towards the fully developed balance with diffusion: the profile is
/// smooth, so the first-order scheme converges like h and the second-order one like h^2
/// (measured 0.98-1.0 and 2.01-2.02 over 50-200 cells).
const BALANCE_MIN_ORDER: [f64; 2] = [0.9, 1.8];
/// Largest ratio to segflux-fv's distance to the same balance on the same grid (measured
/// 1.20 at first order, 0.99-1.0 at second).
const BALANCE_FV_FACTOR: f64 = 1.5;

/// With diffusion, two species reach the fully developed balance S_r F = -D_r dphi/dz of
/// segflux-fv (integrated by its ODE solver, independent of both marches), at first and
/// second order in the cells.
#[test]
fn bidisperse_with_diffusion_reaches_the_balance() {
    let (mix, flux) = bidisperse("cubic", "1 - gamma * phi_s", 0.9);
    let (sr, dr, xi) = (1.0, 0.1, 8.0);
    let d = segflux_fv::Diffusivity::constant(dr).unwrap();
    let bal = segflux_fv::fully_developed(&flux, sr, &d, 0.5).unwrap();
    for (o, order) in [Order::First, Order::Second].into_iter().enumerate() {
        let cells = [50, 100, 200];
        let mut errors = Vec::new();
        for &c in &cells {
            let grid = Grid::uniform(c).unwrap();
            let run = simulate(
                &mix,
                grid.clone(),
                &MixInflow::Uniform(vec![0.5, 0.5]),
                MixConfig::new(sr).order(order).dr(dr),
                xi,
                &[],
                &mut |_| {},
            )
            .unwrap();
            assert!(run.stats.mass_drift < MASS_DRIFT_TOL && run.stats.sum_error < SUM_TOL);
            let b = bal.cell_averages(&grid);
            errors.push(grid.l1_distance(&species(&run.last().phi, 0, 2), &b));
            if c == 200 {
                let fv = segflux_fv::simulate(
                    &flux,
                    grid.clone(),
                    &Inflow::Homogeneous { phi0: 0.5 },
                    Config::new(sr).order(order).diffusivity(d.clone()),
                    xi,
                    &[],
                    &mut |_| {},
                )
                .unwrap();
                let e_fv = grid.l1_distance(&fv.last().phi, &b);
                assert!(
                    errors[2] <= BALANCE_FV_FACTOR * e_fv,
                    "{order:?}: {} vs segflux-fv {e_fv}",
                    errors[2]
                );
            }
        }
        let got = observed_order(&cells, &errors);
        assert!(
            got >= BALANCE_MIN_ORDER[o],
            "{order:?}: L1 {errors:?}, order {got:.2}"
        );
    }
}

/// Largest mean relative error of the log-ratio slopes of the ternary balance at 200
/// cells, second order: the profile is smooth, so the slopes are second order in the cells
/// (measured mean 6.8e-4 at 100 cells, 1.8e-4 at 200, 4.5e-5 at 400).
const BOLTZMANN_MEAN_RTOL: f64 = 5e-4;
/// Largest relative error of a single slope: the wall cells are reconstructed as
/// constants (no ghost data beyond a no-flux wall), first order there (measured 3.0e-2 at
/// 100 cells, 1.5e-2 at 200, 7.7e-3 at 400).
const BOLTZMANN_WALL_RTOL: f64 = 3e-2;

/// Three species with additive rates (v_k = sigma_k - sigma_bar) and diffusion: the fully
/// developed state has zero net flux of every species, phi_k v_k S_r = D_r d phi_k / dz,
/// so d ln(phi_k / phi_j) / dz = S_r (sigma_k - sigma_j) / D_r exactly: a closed form
/// independent of the march.
#[test]
fn ternary_with_diffusion_reaches_the_boltzmann_balance() {
    let mix = ternary_additive();
    let sigma = [0.0, 1.0, 2.5];
    let (sr, dr) = (1.0, 0.5);
    let cells = 200;
    let grid = Grid::uniform(cells).unwrap();
    let run = simulate(
        &mix,
        grid.clone(),
        &MixInflow::Uniform(vec![0.3, 0.3, 0.4]),
        MixConfig::new(sr).order(Order::Second).dr(dr),
        6.0,
        &[],
        &mut |_| {},
    )
    .unwrap();
    let phi = &run.last().phi;
    let z = grid.z_centres();
    let (mut worst, mut mean) = (0.0f64, 0.0f64);
    for (k, j) in [(1usize, 0usize), (2, 0), (2, 1)] {
        let want = sr * (sigma[k] - sigma[j]) / dr;
        for i in 0..cells - 1 {
            let r0 = (phi[i * 3 + k] / phi[i * 3 + j]).ln();
            let r1 = (phi[(i + 1) * 3 + k] / phi[(i + 1) * 3 + j]).ln();
            let slope = (r1 - r0) / (z[i + 1] - z[i]);
            let e = (slope - want).abs() / want;
            worst = worst.max(e);
            mean += e / (3 * (cells - 1)) as f64;
        }
    }
    assert!(
        mean < BOLTZMANN_MEAN_RTOL,
        "mean relative slope error {mean:e}"
    );
    assert!(
        worst < BOLTZMANN_WALL_RTOL,
        "largest relative slope error {worst:e}"
    );
    assert!(run.stats.mass_drift < MASS_DRIFT_TOL && run.stats.sum_error < SUM_TOL);
}

/// Station of the four-species test: beyond the last purity distance.
const XI_FOUR: f64 = 8.0;

/// Four species with additive rates (the 3 x 3 closed-form eigenvalues in the flux and the
/// hyperbolicity check): positivity, sums, masses, and the final layering in
/// size order with sharp interfaces.
#[test]
fn four_species_segregate_in_size_order() {
    let sigma = [0.0, 1.0, 1.7, 3.0];
    let names = ["a", "b", "c", "d"];
    let mut pairs = Vec::new();
    for l in 1..4 {
        for s in 0..l {
            pairs.push((names[l], names[s], sigma[l] - sigma[s], "1"));
        }
    }
    let mix = Mixture::from_pairs("four", &names, &pairs, &[]).unwrap();
    let run = simulate(
        &mix,
        Grid::uniform(100).unwrap(),
        &MixInflow::Uniform(vec![0.1, 0.2, 0.3, 0.4]),
        MixConfig::new(1.0).order(Order::Second),
        XI_FOUR,
        &[],
        &mut |_| {},
    )
    .unwrap();
    let s = &run.stats;
    assert!(s.mass_drift < MASS_DRIFT_TOL && s.sum_error < SUM_TOL && s.phi_min >= 0.0);
    assert_eq!(run.observables.order, vec![0, 1, 2, 3]);
    assert!(
        run.observables.purity_distance.iter().all(Option::is_some),
        "{:?}",
        run.observables.deviation
    );
}

/// Most steps per cell a bidisperse march to xi = 1 at S_r = 0.5 may take: the CFL step is
/// about w / (2 S_r max speed), so ~0.66 steps per cell were measured at 1600 cells; a
/// collapsed step (the Roe quotient across a jump of 1e-300 once made it 1e-7) takes
/// tens of thousands.
const STEPS_PER_CELL: f64 = 2.0;

/// Regression: ahead of a front the upwind scheme leaves values like 1e-300, and a chord
/// speed computed as a quotient of rounding noise by such a jump must not collapse the step.
#[test]
fn tiny_jumps_do_not_collapse_the_step() {
    let (mix, _) = bidisperse("cubic", "1 - gamma * phi_s", 0.35);
    let (_, inflow) = two_species_layers(&[(0.5, 0.0), (1.0, 1.0)], None);
    let cells = 1600;
    let run = simulate(
        &mix,
        Grid::uniform(cells).unwrap(),
        &inflow,
        MixConfig::new(SR),
        XI,
        &[],
        &mut |_| {},
    )
    .unwrap();
    assert!(
        (run.stats.steps as f64) <= STEPS_PER_CELL * cells as f64,
        "{} steps",
        run.stats.steps
    );
}
