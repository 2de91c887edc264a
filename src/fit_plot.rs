//! The `--plot` picture of `segflux fit`: data against the fitted model, as plain SVG.
//!
//! Profiles: concentration phi across, depth (psi or z) up, one colour per station; data
//! as circles (bins as horizontal bars over their depth interval... drawn as vertical
//! extents at their phi), the model as a line. Observables: measured and fitted value of
//! each observable side by side, with +- sigma bars where given.

use segflux_fit::{Data, FitResult, Problem, Sample};

use crate::fit_cmd::curve_data;

const W: f64 = 640.0;
const H: f64 = 480.0;
const MARGIN: f64 = 60.0;
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

fn header(title: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" \
         viewBox=\"0 0 {W} {H}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"{W}\" height=\"{H}\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
        W / 2.0,
        escape(title)
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn axes(x_label: &str, y_label: &str, x: (f64, f64), y: (f64, f64)) -> String {
    let mut s = format!(
        "<rect x=\"{MARGIN}\" y=\"{MARGIN}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n",
        W - 2.0 * MARGIN,
        H - 2.0 * MARGIN
    );
    for k in 0..=5 {
        let t = k as f64 / 5.0;
        let px = MARGIN + t * (W - 2.0 * MARGIN);
        let py = H - MARGIN - t * (H - 2.0 * MARGIN);
        s.push_str(&format!(
            "<text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{:.3}</text>\n",
            H - MARGIN + 16.0,
            x.0 + t * (x.1 - x.0)
        ));
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{:.3}</text>\n",
            MARGIN - 6.0,
            py + 4.0,
            y.0 + t * (y.1 - y.0)
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
        W / 2.0,
        H - 16.0,
        escape(x_label)
    ));
    s.push_str(&format!(
        "<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{}</text>\n",
        H / 2.0,
        H / 2.0,
        escape(y_label)
    ));
    s
}

/// The SVG document.
pub fn svg(
    problem: &Problem,
    data: &Data,
    fit: &FitResult,
) -> Result<String, Box<dyn std::error::Error>> {
    let title = format!(
        "{}: chi2 = {:.4}, dof = {}",
        problem.family.name(),
        fit.chi2,
        fit.dof
    );
    let mut s = header(&title);
    match data {
        Data::Profiles(p) => {
            let depth = if p.physical { "z" } else { "psi" };
            s.push_str(&axes("phi", depth, (0.0, 1.0), (0.0, 1.0)));
            let px = |phi: f64| MARGIN + phi.clamp(-0.05, 1.05) * (W - 2.0 * MARGIN);
            let py = |d: f64| H - MARGIN - d * (H - 2.0 * MARGIN);
            let (xis, curves) = curve_data(data).ok_or("no profiles")?;
            let model = problem.predict(&fit.values, &curves)?.values;
            for (k, xi) in xis.iter().enumerate() {
                let c = COLOURS[k % COLOURS.len()];
                let n = crate::fit_cmd::PLOT_SAMPLES;
                let pts: Vec<String> = (0..n)
                    .map(|i| {
                        format!(
                            "{:.2},{:.2}",
                            px(model[k * n + i]),
                            py(i as f64 / (n - 1) as f64)
                        )
                    })
                    .collect();
                s.push_str(&format!(
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\"/>\n",
                    pts.join(" ")
                ));
                s.push_str(&format!(
                    "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{c}\">{} = {xi}</text>\n",
                    W - MARGIN + 4.0,
                    MARGIN + 14.0 * (k as f64 + 1.0),
                    if p.physical { "x" } else { "xi" }
                ));
                for r in p.rows.iter().filter(|r| r.xi.to_bits() == xi.to_bits()) {
                    match r.sample {
                        Sample::Point(d) => s.push_str(&format!(
                            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"2.5\" fill=\"none\" stroke=\"{c}\"/>\n",
                            px(r.phi),
                            py(d)
                        )),
                        Sample::Bin { lo, hi } => s.push_str(&format!(
                            "<line x1=\"{0:.2}\" y1=\"{1:.2}\" x2=\"{0:.2}\" y2=\"{2:.2}\" stroke=\"{c}\" stroke-width=\"2\"/>\n",
                            px(r.phi),
                            py(lo),
                            py(hi)
                        )),
                    }
                }
            }
        }
        Data::Observables(o) => {
            let n = o.rows.len();
            let hi = o
                .rows
                .iter()
                .map(|r| r.value + r.sigma.unwrap_or(0.0))
                .chain(fit.model.iter().copied())
                .fold(0.0, f64::max)
                * 1.1;
            let hi = if hi > 0.0 { hi } else { 1.0 };
            s.push_str(&axes("observable", "value", (0.0, n as f64), (0.0, hi)));
            let py = |v: f64| H - MARGIN - (v / hi).clamp(0.0, 1.0) * (H - 2.0 * MARGIN);
            let slot = (W - 2.0 * MARGIN) / n as f64;
            for (i, r) in o.rows.iter().enumerate() {
                let x = MARGIN + slot * (i as f64 + 0.5);
                s.push_str(&format!(
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"4\" fill=\"none\" stroke=\"black\"/>\n",
                    x - 6.0,
                    py(r.value)
                ));
                if let Some(sg) = r.sigma {
                    s.push_str(&format!(
                        "<line x1=\"{0:.2}\" y1=\"{1:.2}\" x2=\"{0:.2}\" y2=\"{2:.2}\" stroke=\"black\"/>\n",
                        x - 6.0,
                        py(r.value - sg),
                        py(r.value + sg)
                    ));
                }
                s.push_str(&format!(
                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"8\" height=\"8\" fill=\"{}\"/>\n",
                    x + 2.0,
                    py(fit.model[i]) - 4.0,
                    COLOURS[1]
                ));
                s.push_str(&format!(
                    "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
                    H - MARGIN - 6.0,
                    escape(&r.name)
                ));
            }
            s.push_str(&format!(
                "<text x=\"{:.1}\" y=\"{:.1}\">circles: data; squares: model</text>\n",
                MARGIN + 6.0,
                MARGIN + 16.0
            ));
        }
    }
    s.push_str("</svg>\n");
    Ok(s)
}
