//! Every figure builds for the paper's parameters and for a non-cubic family, in all three
//! formats: the SVG is well-formed XML (parsed by roxmltree, not by this crate), states
//! its physical size, has fractional coordinates and no text below the style's minimum;
//! the PDF is one page of the same size with a valid cross-reference table; the PNG has
//! the declared resolution and pixel size. Wave groups are counted against the solvers,
//! and the filled contour is checked point by point against the exact phi(xi, psi).

use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous, Field};
use segflux_plot::figures::{figure_scene, FluxSet, FIG7_PHI0};
use segflux_plot::palette::{class, class_color};
use segflux_plot::scene::{Item, Panel};
use segflux_plot::{render, render_svg, Format, Options, Output, Scene, FIGURES};

/// The paper style's smallest text, in points (the journal minimum). Scripts are set at
/// 70 % of their text (TeX's script size); the label groups record the text size.
const MIN_TEXT_PT: f64 = 8.0;
/// The paper style's thinnest line, in points (the journal minimum).
const MIN_LINE_PT: f64 = 0.5;
/// PNGs are rendered at a low resolution here: the tests check structure, not looks.
const TEST_DPI: f64 = 40.0;
/// Millimetres per point.
const MM_PER_PT: f64 = 25.4 / 72.0;
/// Relative agreement of two computations of one page size (rounding of 3 decimals).
const SIZE_TOL: f64 = 1e-3;

fn svg_waves(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("segflux-wave"))
        .map(|n| n.attribute("data-wave").expect("name").to_string())
        .collect()
}

/// Parse the SVG and check its size, coordinates and text sizes; returns (w, h) in pt.
fn check_svg(svg: &str, what: &str) -> (f64, f64) {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{what}: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let mm = |a: &str| -> f64 {
        let v = root.attribute(a).expect(a);
        v.strip_suffix("mm")
            .expect("size in mm")
            .parse()
            .expect("number")
    };
    let vb: Vec<f64> = root
        .attribute("viewBox")
        .expect("viewBox")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    // The viewBox is in points: the physical size is the viewBox at 1 pt per unit.
    assert!(
        (mm("width") / (vb[2] * MM_PER_PT) - 1.0).abs() < SIZE_TOL,
        "{what}"
    );
    assert!(
        (mm("height") / (vb[3] * MM_PER_PT) - 1.0).abs() < SIZE_TOL,
        "{what}"
    );
    let (mut nums, mut ints) = (0usize, 0usize);
    for n in doc.descendants().filter(|n| n.has_tag_name("path")) {
        if let Some(w) = n.attribute("stroke-width") {
            let w: f64 = w.parse().expect("width");
            assert!(w >= MIN_LINE_PT - 1e-9, "{what}: a {w} pt line");
        }
        let d = n.attribute("d").unwrap_or("");
        let vals: Vec<f64> = d
            .split(|c: char| c.is_ascii_alphabetic() || c == ' ')
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().expect("coordinate"))
            .collect();
        nums += vals.len();
        ints += vals.iter().filter(|v| v.fract() == 0.0).count();
        // No path longer than a rectangle has only whole-number coordinates.
        if vals.len() > 10 {
            assert!(
                vals.iter().any(|v| v.fract() != 0.0),
                "{what}: integer path {d}"
            );
        }
    }
    assert!(nums > 0);
    assert!(
        (ints as f64) < 0.1 * nums as f64,
        "{what}: {ints} of {nums} whole"
    );
    let mut labels = 0;
    for n in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("label"))
    {
        let size: f64 = n.attribute("data-size-pt").unwrap().parse().unwrap();
        assert!(
            size >= MIN_TEXT_PT - 1e-9,
            "{what}: `{}` at {size} pt",
            n.attribute("data-text").unwrap_or("")
        );
        labels += 1;
        // Text appears once: one path per label.
        assert_eq!(n.children().filter(|c| c.has_tag_name("path")).count(), 1);
    }
    assert!(labels > 0, "{what}: no labels");
    (vb[2], vb[3])
}

/// A minimal structural check of the PDF: header, one page, its MediaBox, and a
/// cross-reference table at the offset the trailer names, whose entries point at the
/// objects.
fn check_pdf(pdf: &[u8], size: (f64, f64), what: &str) {
    // The header, the page tree and the trailer are ASCII; the content stream is not.
    let find = |needle: &str| {
        pdf.windows(needle.len())
            .position(|w| w == needle.as_bytes())
    };
    let count = |needle: &str| {
        pdf.windows(needle.len())
            .filter(|w| *w == needle.as_bytes())
            .count()
    };
    assert!(pdf.starts_with(b"%PDF-"), "{what}");
    assert!(
        String::from_utf8_lossy(&pdf[pdf.len() - 8..])
            .trim_end()
            .ends_with("%%EOF"),
        "{what}"
    );
    assert_eq!(
        count("/Type /Page") - count("/Type /Pages"),
        1,
        "{what}: one page"
    );
    assert!(find("/Count 1").is_some(), "{what}");
    let k = find("/MediaBox [").expect("MediaBox") + 11;
    let end = k + pdf[k..].iter().position(|&b| b == b']').unwrap();
    let mb: Vec<f64> = std::str::from_utf8(&pdf[k..end])
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        (mb[2] / size.0 - 1.0).abs() < SIZE_TOL,
        "{what}: {mb:?} vs {size:?}"
    );
    assert!(
        (mb[3] / size.1 - 1.0).abs() < SIZE_TOL,
        "{what}: {mb:?} vs {size:?}"
    );
    let sx = pdf
        .windows(9)
        .rposition(|w| w == b"startxref")
        .expect("startxref");
    let tail = std::str::from_utf8(&pdf[sx + 9..]).unwrap();
    let off: usize = tail.split_whitespace().next().unwrap().parse().unwrap();
    let xref = std::str::from_utf8(&pdf[off..]).expect("ASCII xref");
    assert!(xref.starts_with("xref"), "{what}: xref offset");
    // Each in-use entry n points at "n 0 obj".
    let table: Vec<&str> = xref.lines().skip(2).take_while(|l| l.len() >= 18).collect();
    assert!(table.len() >= 4, "{what}");
    for (n, l) in table.iter().enumerate() {
        if l.trim_end().ends_with('n') {
            let o: usize = l[..10].parse().unwrap();
            assert!(
                pdf[o..].starts_with(format!("{n} 0 obj").as_bytes()),
                "{what}: object {n}"
            );
        }
    }
}

/// The PNG's size and its pHYs resolution (dots per inch).
fn check_png(png_bytes: &[u8], size: (f64, f64), dpi: f64, what: &str) {
    assert_eq!(&png_bytes[1..4], b"PNG");
    let dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let r = dec.read_info().expect("PNG decodes");
    let info = r.info();
    assert_eq!(info.width, (size.0 * dpi / 72.0).ceil() as u32, "{what}");
    assert_eq!(info.height, (size.1 * dpi / 72.0).ceil() as u32, "{what}");
    let phys = info.pixel_dims.expect("pHYs chunk");
    assert_eq!(phys.unit, png::Unit::Meter);
    assert!(((phys.xppu as f64) * 0.0254 - dpi).abs() < 0.05, "{what}");
}

fn all_formats(scene: &Scene, what: &str) -> String {
    // Laid out once, written three times, as `save` does.
    let doc = segflux_plot::draw::lower(scene, &Options::default());
    let svg = segflux_plot::output::svg(&doc);
    let size = check_svg(&svg, what);
    check_pdf(&segflux_plot::output::pdf(&doc), size, what);
    check_png(
        &segflux_plot::output::png(&doc, TEST_DPI).unwrap(),
        size,
        TEST_DPI,
        what,
    );
    assert_eq!(svg_waves(&svg).len(), scene.wave_count(), "{what}");
    svg
}

/// The number of waves the solutions of figures 7 and 10 have, from the solvers.
fn expected_waves(set: &FluxSet, n: u32) -> usize {
    let graded = |v: f64| {
        let f = set.at(v).unwrap();
        let a = analyse(&f).unwrap();
        solve_graded(&f, &a, 0.5, 0.5).unwrap().waves.len()
    };
    match n {
        7 => {
            let f = set.at(0.9).unwrap();
            let a = analyse(&f).unwrap();
            FIG7_PHI0
                .iter()
                .map(|&p| solve_homogeneous(&f, &a, p, 0.5).unwrap().waves.len())
                .sum()
        }
        // (a), (b), (c) and the enlargement (d) of (c).
        10 | 13 => [0.35, 0.65, 0.9].iter().map(|&v| graded(v)).sum::<usize>() + graded(0.9),
        12 => graded(0.9),
        // Sketches: 5(d) two fan edges, 5(f) a shock; 6(b) shock, (d) semi-shock and
        // fan edge, (f) two fan edges.
        5 => 3,
        6 => 5,
        _ => 0,
    }
}

#[test]
fn paper_figures_in_three_formats_with_the_expected_waves() {
    let set = FluxSet::cubic();
    for n in FIGURES {
        let scene = figure_scene(n, &set, &Options::default())
            .unwrap_or_else(|e| panic!("figure {n}: {e}"));
        let svg = all_formats(&scene, &format!("figure {n}"));
        assert_eq!(svg_waves(&svg).len(), expected_waves(&set, n), "figure {n}");
    }
}

#[test]
fn paper_wave_counts_are_the_papers_structures() {
    let set = FluxSet::cubic();
    let o = Options::default();
    // 7: three shocks (a); AE, BE, EF, fan edge AF, FG for (b) and (c).
    let names = svg_waves(&render_svg(&figure_scene(7, &set, &o).unwrap()).unwrap());
    assert_eq!(names.len(), 3 + 5 + 5);
    assert_eq!(&names[..3], ["AF", "BF", "FG"]);
    // 10: (a), (b) AB, AC, BF, CF, FG; (c) AB, AC, BD, CE, DE, EF, DF, FG; (d) as (c).
    let svg = render_svg(&figure_scene(10, &set, &o).unwrap()).unwrap();
    assert_eq!(svg_waves(&svg).len(), 5 + 5 + 8 + 8);
    assert!(svg.contains("data-wave=\"DE\" data-kind=\"semi-shock\""));
    let svg13 = render_svg(&figure_scene(13, &set, &o).unwrap()).unwrap();
    assert_eq!(svg_waves(&svg13), svg_waves(&svg));
}

#[test]
fn quartic_figures_in_three_formats() {
    let quartic = FluxSet::new("quartic", "gamma", (0.0, 1.0));
    for n in FIGURES {
        let scene = figure_scene(n, &quartic, &Options::default())
            .unwrap_or_else(|e| panic!("quartic figure {n}: {e}"));
        let svg = all_formats(&scene, &format!("quartic figure {n}"));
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
    let o = Options::default();
    for (flux, name) in [(&q, "quartic"), (&l, "logarithmic")] {
        let a = analyse(flux).unwrap();
        let h = solve_homogeneous(flux, &a, 0.6, 0.5).unwrap();
        let s = segflux_plot::plots::homogeneous_scene(flux, 0.6, 0.5, None, &o).unwrap();
        assert_eq!(
            svg_waves(&all_formats(&s, name)).len(),
            h.waves.len(),
            "{name}"
        );
        let g = solve_graded(flux, &a, 0.4, 0.5).unwrap();
        let s = segflux_plot::plots::graded_scene(flux, 0.4, 0.5, Some(&bagnold), &o).unwrap();
        assert_eq!(
            svg_waves(&all_formats(&s, name)).len(),
            g.waves.len(),
            "{name}"
        );
        all_formats(&segflux_plot::plots::flux_scene(flux, &o).unwrap(), name);
    }
}

#[test]
fn slides_style_and_width_change_sizes() {
    let set = FluxSet::cubic();
    let o = Options {
        style: segflux_plot::Style::SLIDES,
        width: Some(segflux_plot::parse_width("25cm").unwrap()),
        title: true,
        grid: true,
    };
    let scene = figure_scene(7, &set, &o).unwrap();
    let out = Output {
        opts: o,
        ..Output::default()
    };
    let svg = String::from_utf8(render(&scene, Format::Svg, &out).unwrap()).unwrap();
    assert!(svg.contains("width=\"250mm\""), "{}", &svg[..200]);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let min = doc
        .descendants()
        .filter_map(|n| n.attribute("data-size-pt"))
        .map(|v| v.parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!(min >= 14.0 - 1e-9, "{min}");
    // The title is drawn only on request.
    assert!(svg.contains("data-text=\"Figure 7: homogeneous inflow"));
    let plain = render_svg(&scene).unwrap();
    assert!(!plain.contains("data-text=\"Figure 7"));
}

/// Whether a point is inside a polygon (even-odd ray casting).
fn inside(poly: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            c = !c;
        }
    }
    c
}

/// The fill colour drawn at a point of a panel (the last fill containing it).
fn drawn_color(panel: &Panel, p: (f64, f64)) -> Option<segflux_plot::scene::Rgba> {
    let mut c = None;
    for it in &panel.items {
        if let Item::Fill { polys, fill, .. } = it {
            if polys.iter().any(|q| inside(q, p)) {
                c = Some(*fill);
            }
        }
    }
    c
}

/// Points this close (in units of the axes) to a band edge or a wave may take either
/// side's colour: the chord between stations (1/160 of the panel) departs from the curve
/// by far less.
const EDGE_MARGIN: f64 = 4e-3;

#[test]
fn filled_contour_is_the_exact_field() {
    let set = FluxSet::cubic();
    let levels = segflux_plot::panels::LEVELS;
    let f = set.at(0.9).unwrap();
    let an = analyse(&f).unwrap();
    let sol = solve_graded(&f, &an, 0.5, 0.5).unwrap();
    let xi_max = segflux_plot::panels::Sol::Graded(&sol).default_xi_max();
    let panel = segflux_plot::panels::solution_panel(
        &f,
        segflux_plot::panels::Sol::Graded(&sol),
        (0.0, 0.0, 300.0, 200.0),
        "",
        xi_max,
        None,
    )
    .unwrap();
    let colour_at = |xi: f64, psi: f64| {
        let phi = sol.phi_at(&f, xi, psi).unwrap();
        let k = class(phi, levels);
        (k, class_color(k, levels))
    };
    let (mut checked, mut skipped) = (0, 0);
    for i in 1..60 {
        for j in 1..40 {
            let (xi, psi) = (xi_max * (i as f64 + 0.37) / 60.0, (j as f64 + 0.21) / 40.0);
            // Skip points next to a change of class (a wave or a band edge).
            let (k, c) = colour_at(xi, psi);
            let near = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
                .iter()
                .any(|d| {
                    let x = (xi + d.0 * EDGE_MARGIN * xi_max).max(0.0);
                    let y = (psi + d.1 * EDGE_MARGIN).clamp(0.0, 1.0);
                    colour_at(x, y).0 != k
                });
            if near {
                skipped += 1;
                continue;
            }
            assert_eq!(drawn_color(&panel, (xi, psi)), Some(c), "at ({xi}, {psi})");
            checked += 1;
        }
    }
    assert!(
        checked > 1500 && skipped < checked / 3,
        "{checked} {skipped}"
    );
}

#[test]
fn regime_map_regions_agree_with_the_solvers() {
    let set = FluxSet::cubic();
    let scene = figure_scene(11, &set, &Options::default()).unwrap();
    let colors = segflux_plot::maps::COLORS;
    let p = &scene.panels[0];
    let f = |v: f64| set.at(v).unwrap();
    let mut seen = [0usize; 4];
    for i in 1..40 {
        for j in 1..40 {
            let (v, psi) = (i as f64 / 40.0 + 0.003, j as f64 / 40.0 + 0.004);
            let flux = f(v);
            let an = analyse(&flux).unwrap();
            let k = match solve_graded(&flux, &an, psi, 0.5).map(|s| s.regime.as_str()) {
                Ok("convex") => 0,
                Ok("non-convex") => 1,
                Ok("non-convex-semi-shock") => 2,
                _ => 3,
            };
            // Next to a boundary either side may be drawn.
            let b = segflux_cubic::graded::graded_boundary(v);
            let l = segflux_cubic::graded::graded_lower_limit(v);
            if (psi - b).abs() < 0.01 || (psi - l).abs() < 0.01 || (v - 0.5).abs() < 0.01 {
                continue;
            }
            assert_eq!(drawn_color(p, (v, psi)), Some(colors[k]), "({v}, {psi})");
            seen[k] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n > 0), "{seen:?}");
    // (6.26) reaches (1, 1).
    let top = p
        .items
        .iter()
        .filter_map(|it| match it {
            Item::Line { points, .. } => points.last().copied(),
            _ => None,
        })
        .any(|q| (q.0 - 1.0).abs() < 1e-12 && (q.1 - 1.0).abs() < 1e-12);
    assert!(top);
}

#[test]
fn png_and_pdf_files_are_written() {
    let dir = std::env::temp_dir().join(format!("segflux-plot-test-{}", std::process::id()));
    let out = Output {
        dpi: TEST_DPI,
        ..Output::default()
    };
    let paths = segflux_plot::figure(7, &dir, &out).unwrap();
    let exts: Vec<_> = paths
        .iter()
        .map(|p| p.extension().unwrap().to_str().unwrap().to_string())
        .collect();
    assert_eq!(exts, ["svg", "pdf", "png"]);
    for p in &paths {
        let len = std::fs::metadata(p).unwrap().len();
        assert!(len > 5_000, "{} is {len} bytes", p.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_figure_is_an_error() {
    assert!(figure_scene(14, &FluxSet::cubic(), &Options::default()).is_err());
    assert!(figure_scene(2, &FluxSet::cubic(), &Options::default()).is_err());
}

#[test]
fn pinched_structure_is_drawn_with_its_waves_and_points() {
    // Below psi_A* (0.0534 for the cubic at gamma = 0.9): the structure of figure 11(d).
    let f = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
    let a = analyse(&f).unwrap();
    let sol = solve_graded(&f, &a, 0.03, 0.5).unwrap();
    assert_eq!(sol.regime.as_str(), "non-convex-pinched");
    let o = Options::default();
    let bagnold = segflux_generic::VelocityProfile::Bagnold;
    for v in [None, Some(&bagnold)] {
        let s = segflux_plot::plots::graded_scene(&f, 0.03, 0.5, v, &o).unwrap();
        let svg = all_formats(&s, "pinched");
        assert_eq!(svg_waves(&svg).len(), sol.waves.len());
        assert!(svg.contains("data-text=\"G\""), "G is labelled");
    }
}

/// A label's text and its box (left, top, right, bottom) from the SVG's layout, and
/// whether it is drawn in an inset.
fn label_boxes(svg: &str) -> Vec<(String, [f64; 4], bool)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    let mut v = Vec::new();
    for n in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("label"))
    {
        let b: Vec<f64> = n
            .attribute("data-bbox")
            .expect("a label's box")
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        let inset = n
            .ancestors()
            .find(|a| a.attribute("class") == Some("panel"))
            .is_some_and(|p| p.attribute("data-inset") == Some("true"));
        v.push((
            n.attribute("data-text").unwrap().to_string(),
            [b[0], b[1], b[2], b[3]],
            inset,
        ));
    }
    v
}

/// The page points that key-point labels name (`data-at`), with their labels' boxes.
fn label_points(svg: &str) -> Vec<(String, (f64, f64), [f64; 4])> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("label"))
        .filter_map(|n| {
            let at: Vec<f64> = n
                .attribute("data-at")?
                .split(' ')
                .map(|x| x.parse().unwrap())
                .collect();
            let b: Vec<f64> = n
                .attribute("data-bbox")?
                .split(' ')
                .map(|x| x.parse().unwrap())
                .collect();
            Some((
                n.attribute("data-text")?.to_string(),
                (at[0], at[1]),
                [b[0], b[1], b[2], b[3]],
            ))
        })
        .collect()
}

/// Distance from a point to a box.
fn to_box(p: (f64, f64), b: &[f64; 4]) -> f64 {
    let dx = (b[0] - p.0).max(p.0 - b[2]).max(0.0);
    let dy = (b[1] - p.1).max(p.1 - b[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// The axes boxes of the insets.
fn inset_axes(svg: &str) -> Vec<[f64; 4]> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.attribute("data-inset") == Some("true"))
        .map(|n| {
            let b: Vec<f64> = n
                .attribute("data-axes")
                .unwrap()
                .split(' ')
                .map(|x| x.parse().unwrap())
                .collect();
            [b[0], b[1], b[2], b[3]]
        })
        .collect()
}

fn overlap(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// A key point's label: capitals joined by ` = ` (`A`, `C = H`).
fn is_key_label(t: &str) -> bool {
    t.split(" = ")
        .all(|p| p.len() == 1 && p.chars().all(|c| c.is_ascii_uppercase()))
}

/// The pinched graded plot (psi_A = 0.03, where A, B and D lie within two points of
/// the origin on the page): no key-point label overlaps another or a tick label, none of
/// the panel's hides under an inset, and every point A to H is named (H coincides with
/// C here and shares its label). In (xi, psi) and through the Bagnold profile, at the
/// default width and in the slides style at 13 cm.
#[test]
fn crowded_key_points_have_labels_that_do_not_overlap() {
    let f = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
    let bagnold = segflux_generic::VelocityProfile::Bagnold;
    let slides = Options {
        style: segflux_plot::draw::Style::SLIDES,
        width: Some(13.0 * segflux_plot::scene::PT_PER_CM),
        ..Options::default()
    };
    for v in [None, Some(&bagnold)] {
        for o in [Options::default(), slides] {
            let s = segflux_plot::plots::graded_scene(&f, 0.03, 0.5, v, &o).unwrap();
            let svg = segflux_plot::output::svg(&segflux_plot::draw::lower(&s, &o));
            let labels = label_boxes(&svg);
            let keys: Vec<&(String, [f64; 4], bool)> =
                labels.iter().filter(|l| is_key_label(&l.0)).collect();
            let ticks: Vec<&(String, [f64; 4], bool)> = labels
                .iter()
                .filter(|l| l.0.replace('\u{2212}', "-").parse::<f64>().is_ok())
                .collect();
            let what = format!("velocity {:?}, font {}", v.map(|v| v.name()), o.style.font);
            let mut named: Vec<&str> = keys.iter().flat_map(|k| k.0.split(" = ")).collect();
            named.sort();
            named.dedup();
            assert_eq!(named, ["A", "B", "C", "D", "F", "G", "H"], "{what}");
            assert!(keys.iter().any(|k| k.0 == "C = H"), "{what}");
            for (i, a) in keys.iter().enumerate() {
                for b in &keys[i + 1..] {
                    assert!(!overlap(&a.1, &b.1), "{what}: {} overlaps {}", a.0, b.0);
                }
                for t in &ticks {
                    assert!(
                        !overlap(&a.1, &t.1),
                        "{what}: {} overlaps tick {}",
                        a.0,
                        t.0
                    );
                }
            }
            // Each key label is nearer its own point than any other key point of its
            // panel (by more than a line width): it cannot be read as naming another.
            let in_panel = |b: &[f64; 4]| labels.iter().find(|l| l.1 == *b).map(|l| l.2);
            let named: Vec<_> = label_points(&svg)
                .into_iter()
                .filter(|n| is_key_label(&n.0))
                .collect();
            for (t, at, b) in &named {
                let own = to_box(*at, b);
                for (u, other, ob) in &named {
                    if u == t || in_panel(ob) != in_panel(b) {
                        continue;
                    }
                    let d = to_box(*other, b);
                    assert!(
                        own + 0.5 < d,
                        "{what}: {t} is {own:.2} pt from its point, {d:.2} from {u}'s"
                    );
                }
            }
            let insets = inset_axes(&svg);
            assert_eq!(insets.len(), 1, "{what}: one inset");
            for k in keys.iter().filter(|k| !k.2) {
                assert!(
                    !overlap(&k.1, &insets[0]),
                    "{what}: {} under the inset",
                    k.0
                );
            }
            // B and D lie within a point of each other in both spaces; A is 0.03 above
            // them in psi, but 0.16 in z through the Bagnold profile (clear of them).
            let in_inset: Vec<&str> = keys.iter().filter(|k| k.2).map(|k| k.0.as_str()).collect();
            let crowded: &[&str] = if v.is_none() {
                &["A", "B", "D"]
            } else {
                &["B", "D"]
            };
            for p in crowded {
                assert!(in_inset.contains(p), "{what}: {p} in the inset");
            }
        }
    }
}

/// Key points that are not crowded get no inset: the graded cubic at psi_A = 0.5
/// (figure 10(c)'s structure).
#[test]
fn uncrowded_key_points_get_no_inset() {
    let f = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
    let o = Options::default();
    let s = segflux_plot::plots::graded_scene(&f, 0.5, 0.5, None, &o).unwrap();
    assert_eq!(s.panels.len(), 1);
    let svg = segflux_plot::output::svg(&segflux_plot::draw::lower(&s, &o));
    assert!(inset_axes(&svg).is_empty());
}
