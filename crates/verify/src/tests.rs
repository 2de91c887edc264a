//! Tests of the verification itself: coverage of the closed forms, every check present,
//! and a wrong generic flux caught.

use super::*;

#[test]
fn coverage_lists_every_public_closed_form_function() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../cubic/src");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.file_name().is_some_and(|n| n == "testing.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines() {
            let l = line.trim_start();
            if let Some(rest) = l.strip_prefix("pub fn ") {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !COVERAGE.iter().any(|c| c.function == name) {
                    missing.push(format!("{}: {name}", path.display()));
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "closed-form functions without a check: {missing:?}"
    );
}

#[test]
fn every_covering_check_is_in_the_report() {
    let r = run(&Grid {
        gammas: vec![0.35, 0.9],
        phi0s: vec![0.08, 0.5, 0.8],
        psi_as: vec![0.2, 0.5, 0.99],
        srs: vec![0.5],
        field_points: 4,
    });
    for check in COVERAGE.iter().filter_map(|c| c.check) {
        assert!(
            r.get(check).is_some_and(|c| c.cases > 0),
            "check `{check}` missing from the report:\n{}",
            r.table()
        );
    }
}

#[test]
fn a_wrong_generic_flux_is_caught() {
    // The cubic with gamma off by one part in 1e7: every downstream check must notice.
    let grid = Grid {
        gammas: vec![0.35, 0.9],
        phi0s: vec![0.3, 0.6],
        psi_as: vec![0.3, 0.6],
        srs: vec![1.0],
        field_points: 0,
    };
    let r = run_with(&grid, |g| {
        let wrong = segflux_cubic::Cubic::new(g * (1.0 - 1e-7)).unwrap();
        vec![("perturbed", Box::new(wrong) as Box<dyn Flux>)]
    });
    assert!(!r.passed());
    for q in [
        Quantity::PhiMax,
        Quantity::HomogeneousKeyPoints,
        Quantity::GradedKeyPoints,
        Quantity::GradedOde,
    ] {
        assert!(
            !r.get(q).unwrap().passed(),
            "{q} should fail:\n{}",
            r.table()
        );
    }
}

#[test]
fn quantities_have_distinct_names_and_round_trip() {
    for (i, q) in Quantity::ALL.iter().enumerate() {
        assert_eq!(Quantity::from_name(q.name()), Some(*q));
        assert!(Quantity::ALL[..i].iter().all(|p| p.name() != q.name()));
        let json = serde_json::to_string(q).unwrap();
        assert_eq!(json, format!("\"{}\"", q.name()));
        assert_eq!(serde_json::from_str::<Quantity>(&json).unwrap(), *q);
    }
    assert!(serde_json::from_str::<Quantity>("\"no such check\"").is_err());
}
