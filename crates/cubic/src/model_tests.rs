//! The model API with the closed-form engine, checked against the generic engine.

use segflux_generic::error::Structure;
use segflux_generic::{load_flux, Error, FluxFamily, Graded, Homogeneous, Model};

use crate::Cubic;

fn member(formula: &str, normalise: bool, set: &[(&str, f64)]) -> segflux_generic::ExprFlux {
    let ron = format!(
        r#"(name: "t", formula: "{formula}", parameters: {{ "g": (default: 0.5) }}, normalise: {normalise})"#
    );
    let fam = FluxFamily::from_ron(&ron, "t").unwrap();
    let set: Vec<(String, f64)> = set.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    fam.instantiate(&set).unwrap()
}

#[test]
fn the_cubic_is_recognised_by_structure() {
    for g in [0.0f64, 0.3, 0.5, 0.9, 1.0] {
        let f = load_flux("cubic", &[format!("gamma={g}")]).unwrap();
        assert_eq!(Cubic::try_from(&f).unwrap().gamma.to_bits(), g.to_bits());
        // The same polynomial written otherwise.
        let f = member("phi - (1 + g) * phi^2 + g * phi^3", true, &[("g", g)]);
        let c = Cubic::try_from(&f).unwrap();
        assert!((c.gamma - g).abs() <= 1e-15, "{g}: {}", c.gamma);
    }
    // The quadratic (2.14) is the cubic with gamma = 0.
    let q = load_flux("quadratic", &[]).unwrap();
    assert_eq!(
        Cubic::try_from(&q).unwrap().gamma.to_bits(),
        0.0f64.to_bits()
    );
    // Not the cubic: other families, an unnormalised cubic, gamma outside [0, 1], a cubic
    // that does not vanish at 1.
    for f in [
        load_flux("quartic", &[]).unwrap(),
        load_flux("logarithmic", &[]).unwrap(),
        member("phi * (1 - phi) * (1 - g * phi)", false, &[("g", 0.5)]),
        member("phi * (1 - phi) * (1 + g * phi)", true, &[("g", 0.5)]),
        member(
            "phi * (1 - phi) * (1 - g * phi) * (1 + 0.1 * phi)",
            true,
            &[("g", 0.5)],
        ),
    ] {
        assert!(
            matches!(Cubic::try_from(&f), Err(crate::Error::NotCubic { .. })),
            "{}",
            segflux_generic::Flux::name(&f)
        );
    }
}

/// Both engines through one API: the same regime and key points.
#[test]
fn closed_form_and_generic_models_agree() {
    for g in [0.3, 0.75, 0.95] {
        let generic = Model::new(load_flux("cubic", &[format!("gamma={g}")]).unwrap()).unwrap();
        let closed = Model::new(Cubic::new(g).unwrap()).unwrap();
        for pa in [0.3, 0.7] {
            let p = Graded::new(pa, 0.5).unwrap();
            let (a, b) = (generic.solve(p).unwrap(), closed.solve(p).unwrap());
            assert_eq!(a.regime(), b.regime());
            for ((na, pa), (nb, pb)) in a.points().iter().zip(b.points()) {
                assert_eq!(*na, nb);
                assert!((pa.xi - pb.xi).abs() <= 1e-8 * pb.xi.max(1.0), "{g} {na}");
                assert!((pa.psi - pb.psi).abs() <= 1e-8, "{g} {na}");
            }
            let h = Homogeneous::new(pa, 0.5).unwrap();
            let (a, b) = (generic.solve(h).unwrap(), closed.solve(h).unwrap());
            assert_eq!(a.regime(), b.regime());
            assert!((a.phi_at(0.5, 0.5).unwrap() - b.phi_at(0.5, 0.5).unwrap()).abs() < 1e-9);
        }
    }
}

/// The generic engine's psi_A* (bisection on whether the construction covers psi_A) against
/// the closed form `graded_lower_limit` (a root of the cubic's own equations).
#[test]
fn generic_lower_limit_matches_the_closed_form() {
    // gamma = 1 (F at infinity) is left out: there the generic EF integration fails just
    // above the limit, so the generic engine reports the limit as unknown.
    for g in [0.6, 0.8, 0.95, 0.99] {
        let m = Model::new(load_flux("cubic", &[format!("gamma={g}")]).unwrap()).unwrap();
        let exact = crate::graded_lower_limit(g);
        let e = m.solve(Graded::new(0.5 * exact, 1.0).unwrap()).unwrap_err();
        match e {
            Error::NotCovered {
                structure: Structure::DeMeetsAcBelowC,
                psi_a_min: Some(lim),
                ..
            } => assert!(
                (lim - exact).abs() <= GENERIC_LIMIT_TOL,
                "{g}: {lim} vs {exact}"
            ),
            other => panic!("{other}"),
        }
        // The closed-form engine says the same, with its own limit.
        let c = Model::new(Cubic::new(g).unwrap()).unwrap();
        match c.solve(Graded::new(0.5 * exact, 1.0).unwrap()).unwrap_err() {
            Error::NotCovered {
                psi_a_min: Some(lim),
                ..
            } => assert_eq!(lim.to_bits(), exact.to_bits()),
            other => panic!("{other}"),
        }
    }
}

/// The generic engine decides coverage from an ODE solution (tolerance ~1e-10 in xi) at the
/// phi_C characteristic, so its psi_A* is as accurate as that crossing.
const GENERIC_LIMIT_TOL: f64 = 1e-7;
