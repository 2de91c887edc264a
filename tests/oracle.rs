//! The cross-engine oracle: random fluxes (one to five inflection points, validated and
//! normalised by the family machinery) and random inflows, and every pair of engines that
//! answers the same question, compared at their stated orders:
//!
//! | pair | question | stated order |
//! |---|---|---|
//! | exact (sections 5-6, pinched, mirrored) vs track | phi(xi, psi) of the graded and homogeneous problems | track O(delta) in L1 |
//! | track vs FV order 1 and order 2 | any flux, any inflow | FV O(h^(1/2)) to O(h) in L1 at shocks |
//! | riemann vs track | one jump, before its waves reach a wall | track O(delta) |
//! | mass | every engine | conserved to rounding |
//!
//! The default cases run in `cargo test` (a few seconds each test); `cargo test --test lib
//! oracle -- --ignored --nocapture` runs ten times as many and prints the worst disagreement
//! of each pair. A failure prints its case as command lines (with the flux and inflow written
//! to files) that reproduce it with the `segflux` binary.

use segflux_fv::{simulate, Config, Grid, Inflow, Layer, Order};
use segflux_generic::{analyse, ExprFlux, Flux, FluxFamily, Graded, Homogeneous, Model, Problem};

/// SplitMix64: reproducible draws without a random-number dependency.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A flux drawn by the oracle, with the RON text that defines it.
struct DrawnFlux {
    ron: String,
    flux: ExprFlux,
    inflections: usize,
}

/// Formulas of the random many-inflection fluxes: F > 0 on (0, 1) for |a| < 1, and the
/// number of inflection points grows with k (about k / pi of them).
const WIGGLES: [&str; 2] = [
    "phi * (1 - phi) * (1 + a * sin(k * phi + c))",
    "phi * (1 - phi) * (1 + a * cos(k * phi + c))",
];

fn family_ron(name: &str, formula: &str, params: &[(&str, f64)]) -> String {
    let p: Vec<String> = params
        .iter()
        .map(|(n, v)| format!("\"{n}\": (default: {v:?})"))
        .collect();
    format!(
        "(name: \"{name}\", formula: \"{formula}\", parameters: {{ {} }})",
        p.join(", ")
    )
}

fn build(ron: String) -> Option<DrawnFlux> {
    let family = FluxFamily::from_ron(&ron, "oracle").ok()?;
    let flux = family.instantiate(&[]).ok()?;
    let inflections = analyse(&flux).ok()?.inflections.len();
    Some(DrawnFlux {
        ron,
        flux,
        inflections,
    })
}

/// A random flux with between `lo` and `hi` inflection points.
fn many_inflection_flux(rng: &mut Rng, lo: usize, hi: usize) -> DrawnFlux {
    loop {
        let formula = WIGGLES[rng.below(WIGGLES.len())];
        let params = [
            ("a", rng.range(0.3, 0.9)),
            ("k", rng.range(4.0, 16.0)),
            ("c", rng.range(0.0, std::f64::consts::TAU)),
        ];
        if let Some(d) = build(family_ron("wiggle", formula, &params)) {
            if (lo..=hi).contains(&d.inflections) {
                return d;
            }
        }
    }
}

/// A random flux of the exact engines' class: the cubic (3.4) at any gamma in [0, 1], or
/// its mirror F(1 - phi) (inflection below the maximum).
fn class_flux(rng: &mut Rng) -> DrawnFlux {
    let gamma = rng.range(0.0, 1.0);
    let formula = if rng.below(2) == 0 {
        "phi * (1 - phi) * (1 - gamma * phi)"
    } else {
        "phi * (1 - phi) * (1 - gamma * (1 - phi))"
    };
    build(family_ron("cubic-or-mirror", formula, &[("gamma", gamma)]))
        .expect("the cubic and its mirror are valid fluxes for gamma in [0, 1)")
}

/// A random inflow: two to four layers, or a cosine profile.
fn random_inflow(rng: &mut Rng) -> Inflow {
    if rng.below(4) == 0 {
        let p0 = rng.range(0.2, 0.8);
        let amp = rng.range(-1.0, 1.0) * p0.min(1.0 - p0);
        let m = 1 + rng.below(3);
        return Inflow::Formula(format!("{p0:?} + {amp:?} * cos(pi * {m} * psi)"));
    }
    let n = 2 + rng.below(3);
    let mut tops: Vec<f64> = (0..n - 1).map(|_| rng.range(0.1, 0.9)).collect();
    tops.sort_by(f64::total_cmp);
    tops.dedup_by(|a, b| (*a - *b).abs() < 0.05);
    tops.push(1.0);
    Inflow::Layers(
        tops.into_iter()
            .map(|top| Layer {
                top,
                phi: rng.range(0.0, 1.0),
            })
            .collect(),
    )
}

fn inflow_ron(inflow: &Inflow) -> String {
    match inflow {
        Inflow::Homogeneous { phi0 } => format!("Homogeneous(phi0: {phi0:?})"),
        Inflow::Graded { psi_a } => format!("Graded(psi_a: {psi_a:?})"),
        Inflow::Layers(l) => {
            let l: Vec<String> = l
                .iter()
                .map(|l| format!("(top: {:?}, phi: {:?})", l.top, l.phi))
                .collect();
            format!("Layers([{}])", l.join(", "))
        }
        Inflow::Formula(f) => format!("Formula(\"{f}\")"),
        other => format!("{other:?}"),
    }
}

/// Write the case's flux and inflow to files and return command lines that reproduce it.
fn reproduce(tag: &str, flux_ron: &str, sr: f64, inflow: &Inflow, tail: &[String]) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-oracle-{tag}"));
    let _ = std::fs::create_dir_all(&dir);
    let f = dir.join("flux.ron");
    let i = dir.join("inflow.ron");
    let _ = std::fs::write(&f, flux_ron);
    let _ = std::fs::write(&i, inflow_ron(inflow));
    tail.iter()
        .map(|t| {
            format!(
                "segflux {t} --flux {} --sr {sr:?} --inflow {}",
                f.display(),
                i.display()
            )
        })
        .collect::<Vec<_>>()
        .join("\n    ")
}

/// The worst value of a measure over the cases, with the case that gave it.
struct Worst {
    what: &'static str,
    cases: usize,
    value: f64,
    case: String,
}

impl Worst {
    fn new(what: &'static str) -> Self {
        Worst {
            what,
            cases: 0,
            value: 0.0,
            case: String::new(),
        }
    }
    fn see(&mut self, value: f64, case: impl FnOnce() -> String) {
        self.cases += 1;
        if value > self.value {
            self.value = value;
            self.case = case();
        }
    }
    fn report(&self) {
        println!(
            "oracle: {:<44} {:>4} cases, worst {:.3e}  {}",
            self.what, self.cases, self.value, self.case
        );
    }
}

// ---------------------------------------------------------------------------------------
// Track vs finite volumes, on many-inflection fluxes.

/// The grids of the refinement, in cells.
const FV_CELLS: [usize; 3] = [100, 200, 400];
/// Node spacing of the reference front tracking: its L1 error is O(delta) (Lucier 1986),
/// ~1e-4 here, two orders below the FV errors compared with it.
const FV_REF_DELTA: f64 = 1.0 / 4096.0;
/// The FV L1 error must fall by at least this factor from 100 to 400 cells. A scheme
/// converging to the entropy solution at the L1 order 1/2 of a discontinuous solution
/// (the worst case of a monotone scheme) falls by 2; a scheme converging to another weak
/// solution does not fall at all (the unguarded scheme: 0.57 to 1.17 in five of the 20
/// default cases). Measured with the guard: at least 1.66 over the 200 cases of the long
/// run.
const FV_MIN_REDUCTION: f64 = 1.5;
/// Largest L1 distance from the tracked entropy solution at 400 cells. Smeared shocks cost
/// a few cells of O(1) jump each: ~3 x 0.5 / 400 ~ 4e-3 per shock; three waves give ~1e-2.
const FV_MAX_L1: f64 = 2e-2;
/// The order-2 error at 400 cells may exceed the order-1 error by at most this factor.
/// At shocks both are O(h); at a composite wave the guard makes the wave's own cells first
/// order while their second-order neighbours feed them steeper data, which costs up to
/// 1.52x (200 cases of the long run). The unguarded scheme reached 3.9x.
const FV_ORDER2_VS_ORDER1: f64 = 2.0;
/// Mass conservation of both engines, relative: rounding of O(10^4) steps of sums of O(1)
/// terms.
const MASS_TOL: f64 = 1e-11;

struct FvReport {
    err1: Worst,
    err2: Worst,
    reduction: Worst,
    ratio: Worst,
    mass: Worst,
    rows: Vec<String>,
}

fn fv_vs_track(seed: u64, cases: usize) -> FvReport {
    let mut rng = Rng::new(seed);
    let mut rep = FvReport {
        err1: Worst::new("track vs FV order 1, L1 at 400 cells"),
        err2: Worst::new("track vs FV order 2, L1 at 400 cells"),
        reduction: Worst::new("FV order 2, 1 / (L1 reduction 100 -> 400)"),
        ratio: Worst::new("FV order 2 L1 / order 1 L1 at 400 cells"),
        mass: Worst::new("mass drift, FV and track"),
        rows: Vec::new(),
    };
    let mut failures = Vec::new();
    for case in 0..cases {
        let d = many_inflection_flux(&mut rng, 2, 5);
        let inflow = random_inflow(&mut rng);
        let sr = rng.range(0.3, 1.0);
        let xi_end = rng.range(0.3, 1.5);
        let tag = format!("fv-{seed}-{case}");
        let cmd = || {
            reproduce(
                &tag,
                &d.ron,
                sr,
                &inflow,
                &[
                    format!("simulate --cells 400 --xi-end {xi_end:?} --json"),
                    format!("track --delta {FV_REF_DELTA:?} --xi-end {xi_end:?} --json"),
                ],
            )
        };
        let track = segflux_track::solve(&d.flux, sr, &inflow, FV_REF_DELTA, xi_end)
            .unwrap_or_else(|e| panic!("track failed: {e}\n    {}", cmd()));
        let track_mass = track.mass_drift(&[0.0, xi_end]).unwrap();
        let mut errs = [[0.0; FV_CELLS.len()]; 2];
        let mut fv_mass = 0.0f64;
        for (k, &n) in FV_CELLS.iter().enumerate() {
            let grid = Grid::uniform(n).unwrap();
            let reference = track.cell_averages(xi_end, grid.psi_edges()).unwrap();
            for (o, order) in [Order::First, Order::Second].into_iter().enumerate() {
                let run = simulate(
                    &d.flux,
                    grid.clone(),
                    &inflow,
                    Config::new(sr).order(order),
                    xi_end,
                    &[],
                    &mut |_| {},
                )
                .unwrap_or_else(|e| panic!("simulate failed: {e}\n    {}", cmd()));
                errs[o][k] = grid.l1_distance(&run.last().phi, &reference);
                fv_mass = fv_mass.max(run.stats.mass_drift);
            }
        }
        let last = FV_CELLS.len() - 1;
        let (e1, e2) = (errs[0][last], errs[1][last]);
        let reduction = errs[1][0] / e2.max(f64::MIN_POSITIVE);
        rep.rows.push(format!(
            "{case:>3} {:>2} infl  o1 {:.2e} {:.2e} {:.2e}  o2 {:.2e} {:.2e} {:.2e}",
            d.inflections, errs[0][0], errs[0][1], errs[0][2], errs[1][0], errs[1][1], errs[1][2]
        ));
        rep.err1.see(e1, cmd);
        rep.err2.see(e2, cmd);

        rep.mass.see(fv_mass.max(track_mass), cmd);
        // A case already at the reference's own accuracy cannot show a reduction.
        let resolved = errs[1][0] < FV_RESOLVED;
        rep.ratio.see(
            if resolved {
                0.0
            } else {
                e2 / e1.max(f64::MIN_POSITIVE)
            },
            cmd,
        );
        rep.reduction
            .see(if resolved { 0.0 } else { 1.0 / reduction }, cmd);
        let mut why = Vec::new();
        if e2 > FV_MAX_L1 {
            why.push(format!("order-2 L1 {e2:.3e} > {FV_MAX_L1:e}"));
        }
        if !resolved && reduction < FV_MIN_REDUCTION {
            why.push(format!(
                "order-2 L1 fell only by {reduction:.2} from 100 to 400 cells ({:.3e} -> {e2:.3e})",
                errs[1][0]
            ));
        }
        if !resolved && e2 > FV_ORDER2_VS_ORDER1 * e1 {
            why.push(format!("order-2 L1 {e2:.3e} vs order-1 {e1:.3e}"));
        }
        if fv_mass > MASS_TOL || track_mass > MASS_TOL {
            why.push(format!("mass drift FV {fv_mass:e}, track {track_mass:e}"));
        }
        if !why.is_empty() {
            failures.push(format!("case {case}: {}\n    {}", why.join("; "), cmd()));
        }
    }
    if !failures.is_empty() {
        print_fv(&rep);
        panic!("{}", failures.join("\n"));
    }
    rep
}

/// Below this L1 error at 100 cells a case is resolved to the reference's accuracy
/// (~delta) already, and refinement cannot show a reduction.
const FV_RESOLVED: f64 = 1e-3;

fn print_fv(rep: &FvReport) {
    for r in &rep.rows {
        println!("oracle fv: {r}");
    }
    for w in [&rep.err1, &rep.err2, &rep.reduction, &rep.ratio, &rep.mass] {
        w.report();
    }
}

#[test]
fn fv_order_two_converges_to_the_tracked_entropy_solution() {
    let rep = fv_vs_track(20, 20);
    print_fv(&rep);
}

#[test]
#[ignore = "the long oracle: cargo test --test lib oracle -- --ignored --nocapture"]
fn fv_vs_track_long() {
    let rep = fv_vs_track(2020, 200);
    print_fv(&rep);
}

#[test]
fn issue_case_wiggle_two_layers() {
    // The reproducer of the non-entropic second-order solution: a = 0.9, k = 12, two
    // layers 0.9 | 0.1; the entropy solution has a plateau near 0.388 above psi = 0.5.
    let d = build(family_ron(
        "wiggle",
        "phi * (1 - phi) * (1 + a * sin(k * phi))",
        &[("a", 0.9), ("k", 12.0)],
    ))
    .unwrap();
    let inflow = Inflow::Layers(vec![
        Layer { top: 0.5, phi: 0.9 },
        Layer { top: 1.0, phi: 0.1 },
    ]);
    let grid = Grid::uniform(800).unwrap();
    let track = segflux_track::solve(&d.flux, 0.5, &inflow, FV_REF_DELTA, 1.0).unwrap();
    let reference = track.cell_averages(1.0, grid.psi_edges()).unwrap();
    let run = simulate(
        &d.flux,
        grid.clone(),
        &inflow,
        Config::new(0.5).order(Order::Second),
        1.0,
        &[],
        &mut |_| {},
    )
    .unwrap();
    let at = |psi: f64| run.last().phi[(psi * 800.0) as usize];
    assert!((at(0.5627) - 0.385).abs() < 0.01, "{}", at(0.5627));
    let l1 = grid.l1_distance(&run.last().phi, &reference);
    // 0.043 before the entropy guard; a few smeared cells after it.
    assert!(l1 < 5e-3, "{l1}");
}

// ---------------------------------------------------------------------------------------
// Second order where the solution is smooth, on many-inflection fluxes.

/// Grids of the smooth refinement, in cells.
const SMOOTH_CELLS: [usize; 3] = [100, 200, 400];
/// Smallest observed L1 order of FV order 2 on the smooth interior, 100 -> 400 cells. The
/// scheme is second order there; the entropy guard drops the slope in the O(1) cells whose
/// stencil spans a large jump across an inflection value (none on a smooth profile once
/// the grid is fine enough, see `ENTROPY_GUARD_JUMP`). Measured on seed 77 at 100 -> 400
/// cells: 1.56 to 2.39, the same as without the guard (the steepening of the profile
/// towards its breaking point keeps some cases pre-asymptotic).
const SMOOTH_MIN_ORDER: f64 = 1.5;

/// The smooth solution by characteristics: phi(xi, psi) = phi0(psi0) with
/// psi = psi0 - S_r F'(phi0(psi0)) xi, the speed of (4.7), found by bisection in psi0
/// (monotone before the characteristics cross).
fn characteristic_phi(
    flux: &ExprFlux,
    sr: f64,
    phi0: &dyn Fn(f64) -> f64,
    xi: f64,
    psi: f64,
    reach: f64,
) -> f64 {
    let foot = |p0: f64| p0 - sr * flux.df(phi0(p0)) * xi - psi;
    let (mut lo, mut hi) = (psi - reach, psi + reach);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if foot(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-16 * (1.0 + psi.abs()) {
            break;
        }
    }
    phi0(0.5 * (lo + hi))
}

#[test]
fn fv_order_two_is_second_order_where_the_solution_is_smooth() {
    let mut rng = Rng::new(77);
    let mut orders = Worst::new("1 / observed order of FV 2 on smooth parts");
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    let mut case = 0;
    while case < 20 {
        let d = many_inflection_flux(&mut rng, 1, 5);
        let infl = analyse(&d.flux).unwrap().inflections;
        let p0 = rng.range(0.25, 0.75);
        let amp = rng.range(0.6, 1.0) * p0.min(1.0 - p0);
        let phi0 = move |psi: f64| p0 + amp * (std::f64::consts::PI * psi).cos();
        // Only inflows whose range straddles an inflection value test the guard.
        if !infl.iter().any(|&x| x > p0 - amp && x < p0 + amp) {
            continue;
        }
        let sr = rng.range(0.3, 1.0);
        let smax = (0..=2000)
            .map(|i| d.flux.df(i as f64 / 2000.0).abs())
            .fold(0.0, f64::max);
        // Breaking: d psi / d psi0 = 1 - S_r F''(phi0) phi0' xi must stay positive.
        let steep = (0..=2000)
            .map(|i| {
                let s = i as f64 / 2000.0;
                let dphi0 = -amp * std::f64::consts::PI * (std::f64::consts::PI * s).sin();
                sr * d.flux.d2f(phi0(s)) * dphi0
            })
            .fold(0.0, f64::max);
        let xi = (0.5 / steep.max(1e-300)).min(0.2 / (sr * smax));
        // Cells the wall waves can have reached, plus three cells of stencil.
        let reach = sr * smax * xi;
        let inflow = Inflow::Formula(format!("{p0:?} + {amp:?} * cos(pi * psi)"));
        let mut errs = [0.0; SMOOTH_CELLS.len()];
        for (k, &n) in SMOOTH_CELLS.iter().enumerate() {
            let grid = Grid::uniform(n).unwrap();
            let run = simulate(
                &d.flux,
                grid.clone(),
                &inflow,
                Config::new(sr).order(Order::Second),
                xi,
                &[],
                &mut |_| {},
            )
            .unwrap();
            let e = grid.psi_edges();
            let margin = reach + 3.0 / n as f64;
            let mut l1 = 0.0;
            for i in 0..n {
                if e[i] < margin || e[i + 1] > 1.0 - margin {
                    continue;
                }
                // 5-point Gauss-Legendre average of the exact point values.
                let (a, b) = (e[i], e[i + 1]);
                let exact = gauss5(a, b, |psi| {
                    characteristic_phi(&d.flux, sr, &phi0, xi, psi, reach + 1e-9)
                });
                l1 += (b - a) * (run.last().phi[i] - exact).abs();
            }
            errs[k] = l1;
        }
        let order = (errs[0] / errs[2]).log2() / 2.0;
        rows.push(format!(
            "{case:>3} {} infl  L1 {:.2e} {:.2e} {:.2e}  order {order:.2}",
            d.inflections, errs[0], errs[1], errs[2]
        ));
        let cmd = || {
            reproduce(
                &format!("smooth-{case}"),
                &d.ron,
                sr,
                &inflow,
                &[format!("simulate --cells 400 --xi-end {xi:?} --json")],
            )
        };
        orders.see(1.0 / order, cmd);
        if order.is_nan() || order < SMOOTH_MIN_ORDER {
            failures.push(format!("case {case}: order {order:.2}\n    {}", cmd()));
        }
        case += 1;
    }
    for r in &rows {
        println!("oracle smooth: {r}");
    }
    orders.report();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// 5-point Gauss-Legendre average of f over [a, b] (exact for degree 9).
fn gauss5(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    0.5 * X.iter().zip(W).map(|(x, w)| w * f(m + h * x)).sum::<f64>()
}

// ---------------------------------------------------------------------------------------
// Exact (sections 5-6, pinched, mirrored) vs track; riemann vs track.

/// Midpoint samples per cell for the cell averages of an exact (discontinuous) profile:
/// a jump inside a cell costs at most |jump| w / 64 of L1, ~1e-4 w here.
const SAMPLES_PER_CELL: usize = 64;

/// Cell averages of a point-value function on a uniform grid by the midpoint rule.
fn sampled_averages(cells: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
    (0..cells)
        .map(|i| {
            (0..SAMPLES_PER_CELL)
                .map(|j| f((i as f64 + (j as f64 + 0.5) / SAMPLES_PER_CELL as f64) / cells as f64))
                .sum::<f64>()
                / SAMPLES_PER_CELL as f64
        })
        .collect()
}

/// Cells of the comparison grids of exact and Riemann solutions with track.
const CMP_CELLS: usize = 100;
/// The two node spacings of track in the exact and Riemann comparisons.
const TRACK_DELTAS: [f64; 2] = [1.0 / 256.0, 1.0 / 1024.0];
/// L1 distance allowed per unit delta. Track's error is O(delta) in L1 (Lucier 1986): a
/// fan is a staircase of steps delta (L1 ~ delta / 4 over its width) and a shock between
/// projected states moves by O(delta) / O(jump) times its O(1) jump. Measured at
/// delta = 1/1024: at most 0.53 (exact, 240 cases) and 0.27 (riemann, 300 cases).
const TRACK_L1_PER_DELTA: f64 = 1.0;
/// Smallest reduction of the mean L1 distance over the cases from delta = 1/256 to 1/1024
/// (first order: 4). Per case it can be ~1: track projects a state between two nodes onto
/// sub-layers of both, an L1 error 2 t (1 - t) delta per unit depth with t the state's
/// position between the nodes, which changes at random with delta; over many cases it
/// averages out.
const TRACK_MIN_MEAN_REDUCTION: f64 = 2.5;

struct PairReport {
    err: Worst,
    mass: Worst,
    /// Sums of the L1 distances at the two deltas.
    sums: [f64; 2],
}

impl PairReport {
    fn new(err: &'static str, mass: &'static str) -> Self {
        PairReport {
            err: Worst::new(err),
            mass: Worst::new(mass),
            sums: [0.0; 2],
        }
    }
    fn reduction(&self) -> f64 {
        self.sums[0] / self.sums[1]
    }
    fn report(&self) {
        self.err.report();
        self.mass.report();
        println!(
            "oracle: {:<44} {:>4} cases, {:.2}",
            "  mean L1 reduction 1/256 -> 1/1024",
            self.err.cases,
            self.reduction()
        );
    }
    /// Record one case; returns what is wrong with it, if anything.
    fn see(&mut self, errs: [f64; 2], drift: f64, cmd: impl Fn() -> String) -> Option<String> {
        let per = errs[1] / TRACK_DELTAS[1];
        self.sums[0] += errs[0];
        self.sums[1] += errs[1];
        self.err.see(per, &cmd);
        self.mass.see(drift, &cmd);
        let mut why = Vec::new();
        if per > TRACK_L1_PER_DELTA {
            why.push(format!(
                "L1 {:.3e} at delta {:e} ({:.3e} at {:e})",
                errs[1], TRACK_DELTAS[1], errs[0], TRACK_DELTAS[0]
            ));
        }
        if drift > MASS_TOL {
            why.push(format!("mass drift {drift:.1e}"));
        }
        (!why.is_empty()).then(|| why.join("; "))
    }
    /// The verdict over all cases.
    fn finish(self, mut failures: Vec<String>) -> Self {
        if self.reduction() < TRACK_MIN_MEAN_REDUCTION {
            failures.push(format!(
                "the mean L1 distance fell only by {:.2} from delta {:e} to {:e}",
                self.reduction(),
                TRACK_DELTAS[0],
                TRACK_DELTAS[1]
            ));
        }
        if !failures.is_empty() {
            self.report();
            panic!("{}", failures.join("\n"));
        }
        self
    }
}

fn exact_vs_track(seed: u64, cases: usize) -> PairReport {
    let mut rng = Rng::new(seed);
    let mut rep = PairReport::new(
        "exact vs track, L1 / delta at delta = 1/1024",
        "mass drift, exact and track",
    );
    let mut failures = Vec::new();
    for case in 0..cases {
        let d = class_flux(&mut rng);
        let sr = rng.range(0.2, 1.5);
        let model = Model::new(d.flux.clone()).unwrap();
        let (problem, inflow, mass): (Problem, Inflow, f64) = if rng.below(3) == 0 {
            let phi0 = rng.range(0.02, 0.98);
            (
                Homogeneous::new(phi0, sr).unwrap().into(),
                Inflow::Homogeneous { phi0 },
                phi0,
            )
        } else {
            // psi_A down to 0.02 reaches the pinched structure below psi_A*.
            let psi_a = rng.range(0.02, 0.98);
            (
                Graded::new(psi_a, sr).unwrap().into(),
                Inflow::Graded { psi_a },
                1.0 - psi_a,
            )
        };
        let sol = model.solve(problem).unwrap();
        let xi = rng.range(0.1, 1.0) * sol.xi_extent();
        let profile = sol.profile_at(xi).unwrap();
        let exact = sampled_averages(CMP_CELLS, |psi| sol.phi_in_profile(&profile, psi).unwrap());
        let grid = Grid::uniform(CMP_CELLS).unwrap();
        let cmd = || {
            reproduce(
                &format!("exact-{seed}-{case}"),
                &d.ron,
                sr,
                &inflow,
                &[
                    format!("track --delta {:?} --xi-end {xi:?} --json", TRACK_DELTAS[1]),
                    format!("field --engine exact --nx 2 --nz {CMP_CELLS} --out exact.csv"),
                ],
            )
        };
        let mut errs = [0.0; 2];
        let mut drift = (sol.mass_at(xi).unwrap() - mass).abs();
        for (k, &delta) in TRACK_DELTAS.iter().enumerate() {
            let t = segflux_track::solve(&d.flux, sr, &inflow, delta, xi)
                .unwrap_or_else(|e| panic!("track failed: {e}\n    {}", cmd()));
            let avg = t.cell_averages(xi, grid.psi_edges()).unwrap();
            errs[k] = grid.l1_distance(&avg, &exact);
            drift = drift.max(t.mass_drift(&[0.0, xi]).unwrap());
        }
        if let Some(why) = rep.see(errs, drift, cmd) {
            failures.push(format!(
                "case {case} ({problem:?}, regime {}): {why}\n    {}",
                sol.regime().as_str(),
                cmd()
            ));
        }
    }
    rep.finish(failures)
}

#[test]
fn exact_solutions_agree_with_tracking() {
    let rep = exact_vs_track(5, 100);
    rep.report();
}

#[test]
#[ignore = "the long oracle: cargo test --test lib oracle -- --ignored --nocapture"]
fn exact_vs_track_long() {
    let rep = exact_vs_track(5005, 1000);
    rep.report();
}

fn riemann_vs_track(seed: u64, cases: usize) -> PairReport {
    let mut rng = Rng::new(seed);
    let mut rep = PairReport::new(
        "riemann vs track, L1 / delta at delta = 1/1024",
        "mass drift, track on one jump",
    );
    let mut failures = Vec::new();
    for case in 0..cases {
        let d = if rng.below(2) == 0 {
            class_flux(&mut rng)
        } else {
            many_inflection_flux(&mut rng, 1, 5)
        };
        let sr = rng.range(0.2, 1.5);
        let left = rng.range(0.0, 1.0);
        // Jumps of every size from O(1) down to 1e-12 of the range, and one ulp.
        let size = match rng.below(8) {
            0 => f64::EPSILON * left.max(0.5),
            _ => 10f64.powf(-rng.range(0.0, 12.0)),
        };
        let right = if rng.below(2) == 0 {
            (left + size).min(1.0)
        } else {
            (left - size).max(0.0)
        };
        let smax = (0..=4000)
            .map(|i| d.flux.df(i as f64 / 4000.0).abs())
            .fold(0.0, f64::max);
        // The jump's waves stay in [0.3, 0.7] and the walls' waves in [0, 0.2] and [0.8, 1]:
        // compare on [0.25, 0.75].
        let xi = 0.2 / (sr * smax);
        let inflow = Inflow::Layers(vec![
            Layer {
                top: 0.5,
                phi: left,
            },
            Layer {
                top: 1.0,
                phi: right,
            },
        ]);
        let cmd = || {
            reproduce(
                &format!("riemann-{seed}-{case}"),
                &d.ron,
                sr,
                &inflow,
                &[format!(
                    "track --delta {:?} --xi-end {xi:?} --json",
                    TRACK_DELTAS[1]
                )],
            ) + &format!(
                "\n    segflux riemann --flux {} --left {left:?} --right {right:?} --sr {sr:?} --json",
                std::env::temp_dir()
                    .join(format!("segflux-oracle-riemann-{seed}-{case}"))
                    .join("flux.ron")
                    .display()
            )
        };
        let rs = segflux_generic::riemann::solve_riemann(&d.flux, left, right, sr)
            .unwrap_or_else(|e| panic!("riemann failed: {e}\n    {}", cmd()));
        let exact = sampled_averages(CMP_CELLS, |psi| rs.phi_at(&d.flux, xi, psi - 0.5).unwrap());
        let grid = Grid::uniform(CMP_CELLS).unwrap();
        let (lo, hi) = (CMP_CELLS / 4, 3 * CMP_CELLS / 4);
        let mut errs = [0.0; 2];
        let mut drift = 0.0f64;
        for (k, &delta) in TRACK_DELTAS.iter().enumerate() {
            let t = segflux_track::solve(&d.flux, sr, &inflow, delta, xi)
                .unwrap_or_else(|e| panic!("track failed: {e}\n    {}", cmd()));
            let avg = t.cell_averages(xi, grid.psi_edges()).unwrap();
            errs[k] = (lo..hi).map(|i| (avg[i] - exact[i]).abs()).sum::<f64>() / CMP_CELLS as f64;
            drift = drift.max(t.mass_drift(&[0.0, xi]).unwrap());
        }
        if let Some(why) = rep.see(errs, drift, cmd) {
            failures.push(format!(
                "case {case} ({left} | {right}, {} inflections): {why}\n    {}",
                d.inflections,
                cmd()
            ));
        }
    }
    rep.finish(failures)
}

#[test]
fn riemann_solutions_agree_with_tracking() {
    let rep = riemann_vs_track(9, 100);
    rep.report();
}

#[test]
#[ignore = "the long oracle: cargo test --test lib oracle -- --ignored --nocapture"]
fn riemann_vs_track_long() {
    let rep = riemann_vs_track(9009, 1000);
    rep.report();
}

// ---------------------------------------------------------------------------------------
// With diffusion: the issue's wiggle case, where the unguarded scheme lost the plateau.

#[test]
fn fv_order_two_with_diffusion_keeps_the_entropy_plateau() {
    // At D_r = 1e-5 and 1e-4 a grid of 800 cells (dz = 1.25e-3) does not resolve the
    // diffusive layers (sqrt(D_r xi) ~ 3e-3 to 1e-2), so the scheme is in its hyperbolic
    // regime; the entropy structure 0.9 | plateau ~0.385 | 0.016 must survive, where the
    // unguarded scheme gave one shock 0.9 | 0.03 (phi(0.5627) = 0.03).
    let d = build(family_ron(
        "wiggle",
        "phi * (1 - phi) * (1 + a * sin(k * phi))",
        &[("a", 0.9), ("k", 12.0)],
    ))
    .unwrap();
    let inflow = Inflow::Layers(vec![
        Layer { top: 0.5, phi: 0.9 },
        Layer { top: 1.0, phi: 0.1 },
    ]);
    for dr in [1e-5, 1e-4] {
        let run = simulate(
            &d.flux,
            Grid::uniform(800).unwrap(),
            &inflow,
            Config::new(0.5)
                .order(Order::Second)
                .diffusivity(segflux_fv::Diffusivity::Constant(dr)),
            1.0,
            &[],
            &mut |_| {},
        )
        .unwrap();
        let at = run.last().phi[(0.5627 * 800.0) as usize];
        // Order 1 at 3200 cells gives 0.3847 (D_r = 1e-5) and 0.3849 (1e-4); 0.01 is far
        // below the 0.36 by which the non-entropic shock misses the plateau.
        assert!((at - 0.385).abs() < 0.01, "D_r {dr}: phi(0.5627) = {at}");
    }
}
