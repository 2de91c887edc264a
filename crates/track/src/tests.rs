//! Checks of front tracking against things that did not come from it: the walls lemma, mass
//! conservation, the smooth Riemann solver of segflux-generic, the exact graded and
//! homogeneous solutions of sections 5-6, and hand-built simultaneous collisions.

use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous, ExprFlux, Field};
use segflux_generic::{Inflow, Layer};

use crate::pl::FluxDelta;
use crate::{solve, Error};

fn flux(name: &str, set: &[&str]) -> ExprFlux {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_flux(name, &set).unwrap()
}

/// Rounding slack of front positions and of the mass (sums of ~10^3 terms of size ~1).
const ROUNDING: f64 = 1e-12;

fn inflows() -> Vec<Inflow> {
    vec![
        Inflow::Graded { psi_a: 0.5 },
        Inflow::Homogeneous { phi0: 0.37 },
        Inflow::Layers(vec![
            Layer { top: 0.3, phi: 0.9 },
            Layer { top: 0.7, phi: 0.1 },
            Layer { top: 1.0, phi: 0.6 },
        ]),
        Inflow::Formula("0.5 + 0.4 * cos(pi * psi)".into()),
    ]
}

#[test]
fn walls_are_never_crossed_and_mass_is_conserved() {
    for (name, set) in [
        ("cubic", &["gamma=0.9"][..]),
        ("two-inflection", &[][..]),
        ("quadratic", &[][..]),
        ("logarithmic", &[][..]),
    ] {
        let f = flux(name, set);
        for inflow in inflows() {
            for delta in [0.1, 1.0 / 64.0] {
                let xi_end = 3.0;
                let s = solve(&f, 0.8, &inflow, delta, xi_end).unwrap();
                for fr in &s.fronts {
                    let end = fr.xi1.min(xi_end);
                    for p in [fr.psi0, fr.psi_at(end)] {
                        assert!(
                            (-ROUNDING..=1.0 + ROUNDING).contains(&p),
                            "{name} {inflow:?}: front at {p}: {fr:?}"
                        );
                    }
                }
                let stations: Vec<f64> = (0..=12).map(|i| xi_end * i as f64 / 12.0).collect();
                let drift = s.mass_drift(&stations).unwrap();
                assert!(drift < ROUNDING, "{name} {inflow:?} delta {delta}: {drift}");
            }
        }
    }
}

#[test]
fn wall_riemann_problems_move_inward() {
    // (i)-(ii) of the walls lemma: every wave of (ghost 1 | u) has speed >= 0 and every
    // wave of (u | ghost 0) speed <= 0, for F_delta and for the smooth solver.
    for (name, set) in [
        ("cubic", &["gamma=0.9"][..]),
        ("cubic", &["gamma=1"][..]),
        ("quartic", &["gamma=1"][..]),
        ("two-inflection", &[][..]),
        ("logarithmic", &[][..]),
    ] {
        let f = flux(name, set);
        let n = 128;
        let fd = FluxDelta::new(&f, 1.3, n);
        let (mut out, mut hull) = (Vec::new(), Vec::new());
        for k in 0..=n {
            out.clear();
            fd.riemann(n, k, &mut out, &mut hull);
            assert!(out.iter().all(|w| w.speed >= 0.0), "{name} 1|{k}: {out:?}");
            out.clear();
            fd.riemann(k, 0, &mut out, &mut hull);
            assert!(out.iter().all(|w| w.speed <= 0.0), "{name} {k}|0: {out:?}");
            let u = k as f64 / n as f64;
            let s = segflux_generic::riemann::solve_riemann(&f, 1.0, u, 1.3).unwrap();
            assert!(
                s.waves.iter().all(|w| w.speed_lo >= -1e-14),
                "{name}: {s:?}"
            );
            let s = segflux_generic::riemann::solve_riemann(&f, u, 0.0, 1.3).unwrap();
            assert!(s.waves.iter().all(|w| w.speed_hi <= 1e-14), "{name}: {s:?}");
        }
    }
}

#[test]
fn riemann_of_f_delta_converges_to_the_smooth_solver() {
    // A jump inside the layer, before any wave reaches a wall: the tracked profile is the
    // Riemann solution of F_delta; its L1 distance to the smooth solver's solution shrinks
    // like delta (states that are nodes for every delta used, so that the projection is
    // exact and only F_delta differs: its fans are staircases of steps of height delta).
    let f = flux("two-inflection", &[]);
    let (l, r, sr, xi) = (1.0 / 32.0, 31.0 / 32.0, 0.5, 0.4);
    let exact = segflux_generic::riemann::solve_riemann(&f, l, r, sr).unwrap();
    let mut errs = Vec::new();
    for delta in [1.0 / 32.0, 1.0 / 128.0, 1.0 / 512.0] {
        let inflow = Inflow::Layers(vec![Layer { top: 0.5, phi: l }, Layer { top: 1.0, phi: r }]);
        let s = solve(&f, sr, &inflow, delta, xi).unwrap();
        let m = 20_000;
        let mut e = 0.0;
        for i in 0..m {
            let psi = 0.3 + 0.4 * (i as f64 + 0.5) / m as f64;
            let want = exact.phi_at(&f, xi, psi - 0.5).unwrap();
            e += (s.phi_at(xi, psi).unwrap() - want).abs() * 0.4 / m as f64;
        }
        errs.push(e);
    }
    assert!(
        errs[0] > 3.0 * errs[1] && errs[1] > 3.0 * errs[2],
        "{errs:?}"
    );
}

/// L1 distance in psi at xi between the tracked and an exact field (midpoint rule).
fn l1<S: Field>(s: &crate::TrackSolution, exact: &S, f: &ExprFlux, xi: f64, m: usize) -> f64 {
    let prof = exact.profile_at(f, xi).unwrap();
    let track = s.profile_at(xi).unwrap();
    let mut j = 0;
    let mut e = 0.0;
    for i in 0..m {
        let psi = (i as f64 + 0.5) / m as f64;
        while j + 1 < track.len() && psi >= track[j].psi_hi {
            j += 1;
        }
        let want = exact.phi_in_profile(f, &prof, psi).unwrap();
        e += (track[j].phi - want).abs() / m as f64;
    }
    e
}

#[test]
fn graded_and_homogeneous_converge_at_first_order() {
    let f = flux("cubic", &["gamma=0.9"]);
    let a = analyse(&f).unwrap();
    let sr = 0.5;
    let g = solve_graded(&f, &a, 0.5, sr).unwrap();
    let h = solve_homogeneous(&f, &a, 0.5, sr).unwrap();
    let xi = 0.5 * g.f.xi;
    let xih = 0.5 * h.xi_f;
    let mut eg = Vec::new();
    let mut eh = Vec::new();
    for delta in [1.0 / 64.0, 1.0 / 256.0] {
        let s = solve(&f, sr, &Inflow::Graded { psi_a: 0.5 }, delta, xi).unwrap();
        eg.push(l1(&s, &g, &f, xi, 50_000));
        let s = solve(&f, sr, &Inflow::Homogeneous { phi0: 0.5 }, delta, xih).unwrap();
        eh.push(l1(&s, &h, &f, xih, 50_000));
    }
    // Order 1: a factor 4 in delta gives ~4 in error; accept >= 2.5 (order >= 0.66).
    assert!(eg[0] > 2.5 * eg[1], "graded {eg:?}");
    assert!(eh[0] > 2.5 * eh[1], "homogeneous {eh:?}");
    assert!(eg[1] < 0.02 && eh[1] < 0.02, "{eg:?} {eh:?}");
}

#[test]
fn three_shocks_meeting_at_one_point_are_one_interaction() {
    // Quadratic flux, S_r = 1: the shock speed between a and b is -(1 - a - b) (4.9). States
    // 14/16, 10/16, 6/16, 2/16 at psi = 0.4, 0.5, 0.6 give speeds 1/2, 0, -1/2: all three
    // meet at (xi, psi) = (0.2, 0.5) and leave one standing shock 14/16 | 2/16.
    let f = flux("quadratic", &[]);
    let inflow = Inflow::Layers(vec![
        Layer {
            top: 0.4,
            phi: 14.0 / 16.0,
        },
        Layer {
            top: 0.5,
            phi: 10.0 / 16.0,
        },
        Layer {
            top: 0.6,
            phi: 6.0 / 16.0,
        },
        Layer {
            top: 1.0,
            phi: 2.0 / 16.0,
        },
    ]);
    let s = solve(&f, 1.0, &inflow, 1.0 / 16.0, 0.5).unwrap();
    let triple: Vec<_> = s.events.iter().filter(|e| e.fronts_in == 3).collect();
    assert_eq!(triple.len(), 1, "{:?}", s.events);
    let e = triple[0];
    assert!(
        (e.xi - 0.2).abs() < 1e-14 && (e.psi - 0.5).abs() < 1e-14,
        "{e:?}"
    );
    assert_eq!(e.fronts_out, 1);
    let out = &s.fronts[e.first_out as usize];
    assert!(out.speed.abs() < 1e-14);
    assert_eq!((out.below, out.above), (14.0 / 16.0, 2.0 / 16.0));
    // Topology: the three incoming fronts were ended by it.
    let ev = s.events.iter().position(|x| std::ptr::eq(x, e)).unwrap() as u32;
    assert_eq!(
        s.fronts.iter().filter(|f| f.ended_by == Some(ev)).count(),
        3
    );
}

#[test]
fn graded_collisions_at_the_base_wall() {
    // Graded inflow: the standing wall shock 1 | 0 at psi = 0 is hit by the fan's slow fronts.
    let f = flux("cubic", &["gamma=0.9"]);
    let s = solve(&f, 0.5, &Inflow::Graded { psi_a: 0.5 }, 1.0 / 64.0, 4.0).unwrap();
    let at_wall = s
        .events
        .iter()
        .filter(|e| e.fronts_in > 0 && e.psi.abs() < ROUNDING)
        .count();
    assert!(at_wall > 0);
    // Groups: a centred fan from A and shock lineages exist.
    use crate::GroupKind;
    assert!(s
        .groups
        .iter()
        .any(|g| g.kind == GroupKind::CentredFan && g.fronts > 10));
    assert!(s.groups.iter().any(|g| g.kind == GroupKind::Shock));
    // Every front but those alive at the end was ended by an event after its creation.
    for f in &s.fronts {
        if let Some(e) = f.ended_by {
            assert!(e > f.created_by && s.events[e as usize].xi >= f.xi0);
        }
    }
}

#[test]
fn bad_input_is_a_typed_error_naming_the_field() {
    let f = flux("cubic", &[]);
    let g = Inflow::Graded { psi_a: 0.5 };
    // A front end writes the fields its own way (here as a command line would), and other
    // words as they are.
    let flags = |word: &str| match word {
        "delta" | "xi_end" | "sr" | "phi0" | "inflow" => format!("<{}>", word.replace('_', "-")),
        other => other.to_owned(),
    };
    for d in [0.0, -1.0, 0.2, f64::NAN] {
        let e = solve(&f, 0.5, &g, d, 1.0).unwrap_err();
        assert!(matches!(e, Error::BadDelta { .. }), "{e}");
        assert!(e.to_string().starts_with("delta = "), "{e}");
        assert!(e.message_with(&flags).starts_with("<delta> = "), "{e}");
    }
    // So small a delta that its nodes do not fit in memory: refused before allocation
    // (1e-9 aborted the process on an 8 GB allocation; 5e-324 would overflow the u32 count).
    for d in [1e-9, 1e-12, 5e-324] {
        let e = solve(&f, 0.5, &g, d, 1.0).unwrap_err();
        assert!(
            matches!(e, Error::Flux(segflux_generic::Error::TooLarge { .. })),
            "{e}"
        );
        assert!(e.to_string().starts_with("delta nodes = "), "{e}");
        assert!(
            e.message_with(&flags).starts_with("<delta> nodes = "),
            "{e}"
        );
    }
    let e = solve(&f, 0.5, &g, 0.05, -1.0).unwrap_err();
    assert!(e.to_string().starts_with("xi_end = -1"), "{e}");
    assert!(e.message_with(&flags).starts_with("<xi-end> = -1"), "{e}");
    let e = solve(&f, -0.5, &g, 0.05, 1.0).unwrap_err();
    assert_eq!(e.to_string(), "sr = -0.5 must be positive and finite");
    let bad = Inflow::Layers(vec![
        Layer { top: 0.6, phi: 0.2 },
        Layer { top: 0.4, phi: 0.3 },
        Layer { top: 1.0, phi: 0.3 },
    ]);
    let e = solve(&f, 0.5, &bad, 0.05, 1.0).unwrap_err();
    assert!(e.to_string().starts_with("layers: layer 1"), "{e}");
    let bad = Inflow::Layers(vec![Layer { top: 1.0, phi: 1.2 }]);
    let e = solve(&f, 0.5, &bad, 0.05, 1.0).unwrap_err();
    assert!(
        e.to_string().contains("phi = 1.2 must lie in [0, 1]"),
        "{e}"
    );
    let e = solve(&f, 0.5, &Inflow::Homogeneous { phi0: 1.5 }, 0.05, 1.0).unwrap_err();
    assert!(
        matches!(e, Error::Inflow { ref field, path: None, .. } if field == "phi0"),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("phi0: phi0 = 1.5"), "{e}");
    assert!(
        e.message_with(&flags).starts_with("<phi0>: phi0 = 1.5"),
        "{e}"
    );
    // A file's errors name the file, and the line of a CSV table.
    let e = crate::inflow::file_error(
        "t.csv",
        segflux_generic::Error::BadInflow {
            source_name: "t.csv:3".into(),
            reason: "psi must ascend".into(),
        },
    );
    assert_eq!(e.to_string(), "inflow t.csv: line 3: psi must ascend");
    assert_eq!(
        e.message_with(&flags),
        "<inflow> t.csv: line 3: psi must ascend"
    );
}

#[test]
fn agrees_with_finite_volumes_for_two_inflections_and_three_layers() {
    // The two-inflection family and a three-layer inflow: no exact construction exists, so
    // the finite-volume solver of segflux-fv (MUSCL + SSP-RK2, exact Godunov flux) is the
    // independent opinion. The distance between the engines must shrink as the FV grid is
    // refined (FV converging to the tracked solution), down to the FV error itself.
    use segflux_fv::{simulate, Config, Grid, Order};
    let f = flux("two-inflection", &[]);
    let inflow = Inflow::Layers(vec![
        Layer { top: 0.3, phi: 0.8 },
        Layer { top: 0.6, phi: 0.1 },
        Layer { top: 1.0, phi: 0.5 },
    ]);
    let (sr, xi) = (1.0, 0.6);
    let s = solve(&f, sr, &inflow, 1.0 / 1024.0, xi).unwrap();
    let mut d = Vec::new();
    for cells in [100, 200, 400] {
        let grid = Grid::uniform(cells).unwrap();
        let run = simulate(
            &f,
            grid.clone(),
            &inflow,
            Config::new(sr).order(Order::Second),
            xi,
            &[],
            &mut |_| {},
        )
        .unwrap();
        let st = run.last();
        assert!((st.xi - xi).abs() < 1e-12);
        let t = s.cell_averages(xi, grid.psi_edges()).unwrap();
        d.push(grid.l1_distance(&st.phi, &t));
    }
    eprintln!("L1 distance track (delta = 1/1024) to FV at 100, 200, 400 cells: {d:?}");
    assert!(d[0] > 1.5 * d[1] && d[1] > 1.5 * d[2], "{d:?}");
    assert!(d[2] < 5e-3, "{d:?}");
}

#[test]
fn two_colliding_fronts_with_monotone_states_merge_into_one() {
    // The O(1) shortcut of the tracker: fronts l | m and m | r (m strictly between) with
    // speed(l, m) > speed(m, r) always give the single front l | r; checked here against the
    // full hull for every such triple of nodes of two non-convex fluxes.
    for f in [flux("two-inflection", &[]), flux("cubic", &["gamma=0.9"])] {
        let n = 40;
        let fd = FluxDelta::new(&f, 1.0, n);
        let (mut out, mut hull) = (Vec::new(), Vec::new());
        let mut checked = 0;
        for l in 0..=n {
            for r in 0..=n {
                for m in l.min(r) + 1..l.max(r) {
                    // Each incoming front must itself be a single edge of its own problem.
                    out.clear();
                    fd.riemann(l, m, &mut out, &mut hull);
                    let single_lm = out.len() == 1;
                    out.clear();
                    fd.riemann(m, r, &mut out, &mut hull);
                    let single_mr = out.len() == 1;
                    if !(single_lm && single_mr && fd.speed(l, m) > fd.speed(m, r)) {
                        continue;
                    }
                    out.clear();
                    fd.riemann(l, r, &mut out, &mut hull);
                    assert_eq!(out.len(), 1, "{l} {m} {r}: {out:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}

#[test]
fn the_front_and_interaction_cap_is_an_error_with_the_count() {
    // The same check guards MAX_COUNT = 10^7; a small cap reaches it in a test.
    let f = flux("cubic", &["gamma=0.9"]);
    let g = Inflow::Graded { psi_a: 0.5 };
    let full = solve(&f, 0.5, &g, 1.0 / 256.0, 10.0).unwrap();
    assert!(full.interactions > 100 && full.fronts.len() > 300);
    let e = crate::solve_capped(&f, 0.5, &g, 1.0 / 256.0, 10.0, 300).unwrap_err();
    match e {
        Error::TooMany {
            what,
            count,
            limit,
            xi,
        } => {
            assert_eq!((what, limit), ("fronts", 300));
            assert!(count > 300 && xi > 0.0 && xi < 10.0);
        }
        other => panic!("{other}"),
    }
    let e = crate::solve_capped(&f, 0.5, &g, 1.0 / 256.0, 10.0, 300).unwrap_err();
    assert!(
        e.to_string().contains("fronts reached the cap of 300")
            && e.to_string()
                .ends_with("(use a larger delta or a shorter xi_end)"),
        "{e}"
    );
    // (The interaction count is guarded the same way; in the runs measured here fronts
    // always outnumber interactions, e.g. 1321 fronts for 642 interactions, so the front cap
    // is the one reached first.)
    // The initial Riemann problems emit more than 100 fronts of F_delta at 1/256 (the fan
    // and semi-shock at psi_A): under a cap of 100 the run is refused before they are
    // built, at xi = 0, with the count they would have made.
    let e = crate::solve_capped(&f, 0.5, &g, 1.0 / 256.0, 10.0, 100).unwrap_err();
    match e {
        Error::TooMany {
            what, count, xi, ..
        } => {
            assert_eq!((what, xi), ("fronts", 0.0));
            // The initial Riemann problems of the full run, in order, up to the one that
            // passes the cap.
            let mut made = 0;
            for e in full
                .events
                .iter()
                .take_while(|e| e.xi == 0.0 && e.fronts_in == 0)
            {
                made += e.fronts_out as usize;
                if made > 100 {
                    break;
                }
            }
            assert_eq!(count, made);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn graded_corner_below_psi_a_star_converges_to_the_pinched_exact_solution() {
    // Graded inflow with psi_A below psi_A* (the pinched structure of segflux-generic, not
    // one of the paper's figure 10 structures): tracking needs no special case; its L1 error
    // against the exact construction falls at first order.
    let f = flux("cubic", &["gamma=0.95"]);
    let a = analyse(&f).unwrap();
    let (psi_a, sr) = (0.01, 0.5);
    let g = solve_graded(&f, &a, psi_a, sr).unwrap();
    assert_eq!(g.regime.as_str(), "non-convex-pinched");
    let xi_ref = if g.f.xi.is_finite() { g.f.xi } else { g.c.xi };
    let mut errs = Vec::new();
    for delta in [1.0 / 128.0, 1.0 / 512.0] {
        let s = solve(&f, sr, &Inflow::Graded { psi_a }, delta, xi_ref).unwrap();
        let e: Vec<f64> = [0.25, 0.5, 0.75]
            .iter()
            .map(|t| l1(&s, &g, &f, t * xi_ref, 50_000))
            .collect();
        errs.push(e);
    }
    eprintln!("pinched corner L1 at 0.25, 0.5, 0.75 xi_ref, delta = 1/128 and 1/512: {errs:?}");
    for k in 0..3 {
        assert!(errs[0][k] > 2.5 * errs[1][k], "{errs:?}");
    }
}

#[test]
fn evaluation_at_points_and_on_grids_is_phi_at_point_by_point() {
    let f = flux("cubic", &["gamma=0.9"]);
    for inflow in inflows() {
        let sol = solve(&f, 0.5, &inflow, 1.0 / 64.0, 2.0).unwrap();
        let stations = [0.0, 0.3, 1.1, 2.0];
        // Depths on fronts too: the profile's own breaks at xi = 1.1.
        let mut depths: Vec<f64> = (0..=20).map(|j| j as f64 / 20.0).collect();
        depths.extend(sol.profile_at(1.1).unwrap().iter().map(|q| q.psi_lo));
        let grid = sol.phi_on_grid(&stations, &depths, |_| {}).unwrap();
        let (mut xs, mut ps) = (Vec::new(), Vec::new());
        for (i, &x) in stations.iter().enumerate() {
            for (j, &p) in depths.iter().enumerate() {
                let one = sol.phi_at(x, p).unwrap();
                assert_eq!(
                    grid[i * depths.len() + j].to_bits(),
                    one.to_bits(),
                    "{x} {p}"
                );
                xs.push(x);
                ps.push(p);
            }
        }
        // Points in any order give the same values.
        xs.reverse();
        ps.reverse();
        let points = sol.phi_at_points(&xs, &ps).unwrap();
        for (k, v) in points.iter().enumerate() {
            assert_eq!(v.to_bits(), sol.phi_at(xs[k], ps[k]).unwrap().to_bits());
        }
        assert!(matches!(
            sol.phi_at_points(&[0.5], &[1.5]),
            Err(Error::BadPoint { .. })
        ));
        assert!(matches!(
            sol.phi_at_points(&[0.5, 0.6], &[0.5]),
            Err(Error::BadPoint { .. })
        ));
        let stations = sol.mass_stations();
        assert_eq!(stations.len(), crate::MASS_STATIONS);
        assert_eq!(
            (stations[0].to_bits(), stations[16].to_bits()),
            (0.0f64.to_bits(), 2.0f64.to_bits())
        );
        assert_eq!(
            sol.run_mass_drift().unwrap().to_bits(),
            sol.mass_drift(&stations).unwrap().to_bits()
        );
        assert!(sol.run_mass_drift().unwrap() < ROUNDING);
    }
}
