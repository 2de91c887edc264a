//! Every figure builds for the paper's parameters and for non-cubic fluxes, renders to SVG
//! (and PNG), and the SVG holds one identifiable group per wave of the solutions drawn.

use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous};
use segflux_plot::figures::{figure_scene, FluxSet, FIG7_PHI0};
use segflux_plot::{render_svg, Scene, FIGURES};

fn svg_waves(svg: &str) -> Vec<String> {
    svg.lines()
        .filter(|l| l.starts_with("<g class=\"segflux-wave\""))
        .map(|l| {
            let k = l.find("data-wave=\"").expect("name") + 11;
            l[k..k + l[k..].find('"').expect("quote")].to_string()
        })
        .collect()
}

fn check(scene: &Scene) -> String {
    let svg = render_svg(scene).expect("svg renders");
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<g ").count(), svg.matches("</g>").count());
    assert_eq!(svg_waves(&svg).len(), scene.wave_count(), "{}", scene.title);
    svg
}

/// The number of waves the solutions of figures 7 and 10 have, from the solvers.
fn expected_waves(set: &FluxSet, n: u32) -> usize {
    match n {
        7 => {
            let f = set.at(0.9).unwrap();
            let a = analyse(&f).unwrap();
            FIG7_PHI0
                .iter()
                .map(|&p| solve_homogeneous(&f, &a, p, 0.5).unwrap().waves.len())
                .sum()
        }
        10 | 13 => [0.35, 0.65, 0.9]
            .iter()
            .map(|&v| {
                let f = set.at(v).unwrap();
                let a = analyse(&f).unwrap();
                solve_graded(&f, &a, 0.5, 0.5).unwrap().waves.len()
            })
            .sum(),
        // Sketches: 5(d) two fan edges, 5(f) a shock; 6(b) shock, (d) semi-shock and
        // fan edge, (f) two fan edges.
        5 => 3,
        6 => 5,
        _ => 0,
    }
}

#[test]
fn paper_figures_build_with_the_expected_waves() {
    let set = FluxSet::cubic();
    for n in FIGURES {
        let scene = figure_scene(n, &set).unwrap_or_else(|e| panic!("figure {n}: {e}"));
        let svg = check(&scene);
        assert_eq!(svg_waves(&svg).len(), expected_waves(&set, n), "figure {n}");
    }
}

#[test]
fn paper_wave_counts_are_the_papers_structures() {
    let set = FluxSet::cubic();
    // 7: three shocks (a); AE, BE, EF, fan edge AF, FG for (b) and (c).
    let svg = check(&figure_scene(7, &set).unwrap());
    let names = svg_waves(&svg);
    assert_eq!(names.len(), 3 + 5 + 5);
    assert_eq!(&names[..3], ["AF", "BF", "FG"]);
    // 10: (a), (b) AB, AC, BF, CF, FG; (c) AB, AC, BD, CE, DE, EF, DF, FG.
    let svg = check(&figure_scene(10, &set).unwrap());
    assert_eq!(svg_waves(&svg).len(), 5 + 5 + 8);
    assert!(svg.contains("data-wave=\"DE\" data-kind=\"semi-shock\""));
    let svg13 = check(&figure_scene(13, &set).unwrap());
    assert_eq!(svg_waves(&svg13), svg_waves(&svg));
}

#[test]
fn figures_build_for_non_cubic_fluxes() {
    let quartic = FluxSet::new("quartic", "gamma", (0.0, 1.0));
    for n in FIGURES {
        let scene = figure_scene(n, &quartic).unwrap_or_else(|e| panic!("quartic figure {n}: {e}"));
        let svg = check(&scene);
        assert_eq!(
            svg_waves(&svg).len(),
            expected_waves(&quartic, n),
            "quartic figure {n}"
        );
    }
}

#[test]
fn plots_of_any_flux() {
    let q = load_flux("quartic", &["gamma=0.8".to_string()]).unwrap();
    let l = load_flux("logarithmic", &[]).unwrap();
    let bagnold = segflux_generic::VelocityProfile::Bagnold;
    for (flux, name) in [(&q, "quartic"), (&l, "logarithmic")] {
        let a = analyse(flux).unwrap();
        let h = solve_homogeneous(flux, &a, 0.6, 0.5).unwrap();
        let s = segflux_plot::plots::homogeneous_scene(flux, 0.6, 0.5, None).unwrap();
        assert_eq!(svg_waves(&check(&s)).len(), h.waves.len(), "{name}");
        let g = solve_graded(flux, &a, 0.4, 0.5).unwrap();
        let s = segflux_plot::plots::graded_scene(flux, 0.4, 0.5, Some(&bagnold)).unwrap();
        assert_eq!(svg_waves(&check(&s)).len(), g.waves.len(), "{name}");
        check(&segflux_plot::plots::flux_scene(flux).unwrap());
    }
}

#[test]
fn png_renders_with_the_bundled_font() {
    let dir = std::env::temp_dir().join(format!("segflux-plot-test-{}", std::process::id()));
    let paths = segflux_plot::figure(7, &dir).unwrap();
    for p in &paths {
        let len = std::fs::metadata(p).unwrap().len();
        assert!(len > 10_000, "{} is {len} bytes", p.display());
    }
    let png = std::fs::read(&paths[1]).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_figure_is_an_error() {
    assert!(figure_scene(12, &FluxSet::cubic()).is_err());
}
