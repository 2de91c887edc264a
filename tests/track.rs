//! `segflux track` end to end.

use crate::{segflux_err, segflux_json};

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-track-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn track_json_has_the_contract_keys_and_conserves_mass() {
    let csv = write_temp("fronts.csv", "");
    let v = segflux_json(&[
        "track",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--sr",
        "0.5",
        "--psi-a",
        "0.5",
        "--delta",
        "0.015625",
        "--xi-end",
        "3",
        "--json",
        "--at",
        "0,0.2",
        "--at",
        "0,0.8",
        "--at",
        "3,0.999",
        "--fronts",
        &csv,
    ]);
    for key in [
        "fronts",
        "interactions",
        "mass_drift",
        "at",
        "groups",
        "nodes",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    assert_eq!(v["nodes"], 65);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
    assert!(v["interactions"].as_u64().unwrap() > 0);
    let at = v["at"].as_array().unwrap();
    assert_eq!(at[0]["phi"], 0.0);
    assert_eq!(at[1]["phi"], 1.0);
    // The fronts CSV: a header and one row per front.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("id,xi0,psi0,xi1,psi1,speed,below,above,kind"));
    assert_eq!(lines.count() as u64, v["fronts"].as_u64().unwrap());
}

#[test]
fn track_reads_the_simulate_inflow_files() {
    let p = write_temp(
        "layers.ron",
        "Layers([(top: 0.3, phi: 1.0), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.0)])",
    );
    let v = segflux_json(&[
        "track",
        "--flux",
        "two-inflection",
        "--sr",
        "1",
        "--inflow",
        &p,
        "--delta",
        "0.01",
        "--xi-end",
        "2",
        "--json",
    ]);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
    let p = write_temp("formula.ron", "Formula(\"0.5 + 0.4 * cos(pi * psi)\")");
    let v = segflux_json(&[
        "track", "--flux", "cubic", "--sr", "1", "--inflow", &p, "--delta", "0.01", "--xi-end",
        "2", "--json",
    ]);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
}

#[test]
fn track_bad_input_names_the_flag() {
    let base = ["track", "--flux", "cubic", "--sr", "0.5", "--xi-end", "1"];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        segflux_err(&a)
    };
    let e = run(&["--psi-a", "0.5", "--delta", "0.2"]);
    assert!(e.contains("--delta = 0.2 must lie in (0, 0.1]"), "{e}");
    let e = run(&["--psi-a", "0.5", "--delta", "0"]);
    assert!(e.contains("--delta = 0 must lie in (0, 0.1]"), "{e}");
    // Refused before allocation, not an abort on 8 GB (segflux_err checks the exit code).
    let e = run(&["--psi-a", "0.5", "--delta", "1e-9"]);
    assert!(e.contains("--delta nodes = 1000000001 needs about"), "{e}");
    let e = run(&["--phi0", "1.5", "--delta", "0.05"]);
    assert!(e.contains("--phi0: phi0 = 1.5 must lie in [0, 1]"), "{e}");
    let p = write_temp(
        "order.ron",
        "Layers([(top: 0.7, phi: 1.0), (top: 0.3, phi: 0.2), (top: 1.0, phi: 0.0)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(
        e.contains(&format!("--inflow {p}: layer 1: top = 0.3")),
        "{e}"
    );
    let p = write_temp(
        "conc.ron",
        "Layers([(top: 0.5, phi: 1.0), (top: 1.0, phi: -0.2)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(e.contains("layer 1: phi = -0.2 must lie in [0, 1]"), "{e}");
    let p = write_temp(
        "outside.ron",
        "Layers([(top: 0.5, phi: 1.0), (top: 1.5, phi: 0.2)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(e.contains("top = 1.5 must lie in (0.5, 1]"), "{e}");
}

#[test]
fn field_engine_track_matches_the_exact_field() {
    let read = |path: &str| -> Vec<f64> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
            .collect()
    };
    let exact = write_temp("exact.csv", "");
    let track = write_temp("track.csv", "");
    let common = [
        "field",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--psi-a",
        "0.5",
        "--sr",
        "0.5",
        "--nx",
        "40",
        "--nz",
        "50",
    ];
    for (out, extra) in [
        (&exact, &[][..]),
        (&track, &["--engine", "track", "--delta", "0.001953125"][..]),
    ] {
        let mut a: Vec<&str> = common.to_vec();
        a.extend_from_slice(&["--out", out]);
        a.extend_from_slice(extra);
        let o = crate::segflux(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (e, t) = (read(&exact), read(&track));
    assert_eq!(e.len(), t.len());
    // Mean absolute difference over the grid: O(delta) away from the waves, O(1) at grid
    // points between a wave and its tracked front; at delta = 1/512 it measured 1.5e-4
    // (largest 9.7e-4) on 2026-12-16; 1e-3 leaves room for a grid point next to a wave.
    let mean = e.iter().zip(&t).map(|(a, b)| (a - b).abs()).sum::<f64>() / e.len() as f64;
    assert!(mean < 1e-3, "{mean}");
    let e = segflux_err(&[
        "field", "--flux", "cubic", "--psi-a", "0.5", "--sr", "0.5", "--out", &track, "--engine",
        "track",
    ]);
    assert!(e.contains("--engine track needs --delta"), "{e}");
}

/// The fill colours inside the panel of a plot's SVG (the colour bar and legend, which show
/// every band, are outside it).
fn panel_fills(svg: &str) -> std::collections::BTreeSet<String> {
    let start = svg.find("<g class=\"panel\"").expect("a panel");
    let end = start
        + svg[start..]
            .find("</g>")
            .expect("the panel's clip group ends");
    svg[start..end]
        .split("fill=\"#")
        .skip(1)
        .map(|s| s[..6].to_string())
        .collect()
}

#[test]
fn plot_engine_track_draws_the_tracked_field() {
    let dir = std::env::temp_dir().join(format!("segflux-track-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stem = |n: &str| dir.join(n).to_str().unwrap().to_string();
    let common = [
        "plot",
        "graded",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--psi-a",
        "0.5",
        "--sr",
        "0.5",
        "--dpi",
        "40",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = common.to_vec();
        a.extend_from_slice(extra);
        let o = crate::segflux(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let (track, exact) = (stem("track"), stem("exact"));
    let said = run(&[
        "--engine",
        "track",
        "--delta",
        "0.00390625",
        "--out",
        &track,
        "--format",
        "svg,png",
    ]);
    assert!(
        said.contains("track.svg") && said.contains("track.png"),
        "{said}"
    );
    run(&["--out", &exact, "--format", "svg"]);
    let png = std::fs::read(dir.join("track.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.join("track.svg")).unwrap();
    assert!(
        svg.contains("front tracking"),
        "the panel says what drew it"
    );
    // Thick black shock fronts inside the panel.
    let start = svg.find("<g class=\"panel\"").unwrap();
    assert!(svg[start..].contains("fill=\"none\" stroke=\"#000000\""));
    // The tracked field has the same colour bands as the exact construction's (a
    // different engine: ODEs for the curved waves): the pure phases and 15 bands (the
    // jump across the semi-shock DE skips the others).
    let (t, e) = (
        panel_fills(&svg),
        panel_fills(&std::fs::read_to_string(dir.join("exact.svg")).unwrap()),
    );
    assert!(t.contains("ffffff") && t.contains("235faa"), "{t:?}");
    assert!(t.len() >= 15, "{t:?}");
    assert_eq!(t, e, "track {t:?}\nexact {e:?}");
    // Bad input names the flag.
    let e = segflux_err(&[&common[..], &["--engine", "track", "--out", &track]].concat());
    assert!(e.contains("--engine track needs --delta"), "{e}");
    let e = segflux_err(&[&common[..], &["--delta", "0.01", "--out", &track]].concat());
    assert!(e.contains("--engine track"), "{e}");
    let e = segflux_err(
        &[
            &common[..],
            &["--engine", "track", "--delta", "0.5", "--out", &track],
        ]
        .concat(),
    );
    assert!(e.contains("--delta = 0.5"), "{e}");
    let e = segflux_err(
        &[
            &common[..],
            &[
                "--engine", "track", "--delta", "0.01", "--xi-max", "-1", "--out", &track,
            ],
        ]
        .concat(),
    );
    assert!(e.contains("--xi-max"), "{e}");
    let e = segflux_err(&[
        "plot", "flux", "--flux", "cubic", "--engine", "track", "--delta", "0.01", "--out", &track,
    ]);
    assert!(e.contains("plot flux"), "{e}");
    // A flux outside the exact constructions' class: tracking draws it, given --xi-max.
    let e = segflux_err(&[
        "plot",
        "homogeneous",
        "--flux",
        "two-inflection",
        "--phi0",
        "0.5",
        "--engine",
        "track",
        "--delta",
        "0.01",
        "--out",
        &track,
    ]);
    assert!(e.contains("give --xi-max"), "{e}");
    let o = crate::segflux(&[
        "plot",
        "homogeneous",
        "--flux",
        "two-inflection",
        "--phi0",
        "0.5",
        "--engine",
        "track",
        "--delta",
        "0.01",
        "--xi-max",
        "6",
        "--velocity",
        "bagnold",
        "--out",
        &track,
        "--format",
        "svg",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

/// `plot --engine track` under the caps of `track` and its own: the node table's memory
/// (1e-9), the fronts of the tracking (1e-7: the initial fan alone has millions), and the
/// drawing's work (3e-5: 45 000 fronts through 22 000 strips); each refused with the
/// count and what to change, before any drawing, and no file written.
#[test]
fn plot_engine_track_is_capped_like_track() {
    let dir = std::env::temp_dir().join(format!("segflux-track-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("capped").to_str().unwrap().to_string();
    let plot = |delta: &str| {
        segflux_err(&[
            "plot",
            "graded",
            "--flux",
            "cubic",
            "--set",
            "gamma=0.9",
            "--psi-a",
            "0.5",
            "--sr",
            "0.5",
            "--engine",
            "track",
            "--delta",
            delta,
            "--format",
            "svg",
            "--out",
            &out,
        ])
    };
    let e = plot("1e-9");
    assert!(
        e.contains("--delta nodes = 1000000001") && e.contains("bytes"),
        "{e}"
    );
    let e = plot("1e-7");
    assert!(
        e.contains("stops at 1000000 fronts") && e.contains("use a larger --delta"),
        "{e}"
    );
    let e = plot("3e-5");
    assert!(
        e.contains("front segments") && e.contains("more than its cap of 100000000"),
        "{e}"
    );
    // It suggests a coarser delta (the work grows about as 1/delta^2).
    let suggest: f64 = e
        .split("about ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{e}"));
    assert!(suggest > 3e-5 && suggest < 1e-4, "{e}");
    assert!(!std::path::Path::new(&format!("{out}.svg")).exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `track --csv --stations` writes the tracked profile exactly: at every station the pieces
/// tile [0, 1] without gaps, integrate to the inflow's mass (front tracking conserves it to
/// rounding), and each piece's value is what `--at` gives at its midpoint.
#[test]
fn track_csv_writes_the_profiles_at_the_stations() {
    let dir = std::env::temp_dir().join(format!("segflux-track-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("p.csv");
    let base = [
        "track", "--flux", "cubic", "--sr", "0.5", "--psi-a", "0.4", "--delta", "0.01", "--xi-end",
        "2",
    ];
    let o = crate::segflux(
        &[
            &base[..],
            &["--csv", csv.to_str().unwrap(), "--stations", "0,0.3,1.1"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("xi,psi_lo,psi_hi,phi"));
    let rows: Vec<[f64; 4]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    let mut at = Vec::new();
    for xi in [0.0, 0.3, 1.1, 2.0] {
        let pieces: Vec<&[f64; 4]> = rows.iter().filter(|r| r[0] == xi).collect();
        assert!(!pieces.is_empty(), "station {xi}");
        assert_eq!(pieces[0][1], 0.0);
        assert_eq!(pieces.last().unwrap()[2], 1.0);
        for w in pieces.windows(2) {
            assert_eq!(w[0][2], w[1][1], "pieces at {xi} are contiguous");
        }
        let mass: f64 = pieces.iter().map(|r| r[3] * (r[2] - r[1])).sum();
        assert!((mass - 0.6).abs() < 1e-12, "mass {mass} at {xi}");
        for r in pieces.iter().filter(|r| r[2] - r[1] > 1e-6).step_by(7) {
            at.push((xi, 0.5 * (r[1] + r[2]), r[3]));
        }
    }
    let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    for (xi, psi, _) in &at {
        args.extend(["--at".to_string(), format!("{xi},{psi}")]);
    }
    args.push("--json".into());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = crate::segflux_json(&a);
    for (k, (_, _, phi)) in at.iter().enumerate() {
        let got = v["at"][k]["phi"].as_f64().unwrap();
        assert!((got - phi).abs() < 1e-12, "{:?}: {got}", at[k]);
    }
    let e = crate::segflux_err(&[&base[..], &["--stations", "0.5"]].concat());
    assert!(e.contains("--stations") && e.contains("--csv"), "{e}");
    let e = crate::segflux_err(
        &[
            &base[..],
            &["--stations", "3", "--csv", csv.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(e.contains("outside the tracked range"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
