//! Render figures: `cargo run -p segflux-plot --example render -- OUT_DIR [N...] [--family F]`
//! [--dpi N] (`--family quartic` draws the paper's figures for another family with parameter gamma).
use segflux_plot::figures::{figure_scene, FluxSet};

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut set = FluxSet::cubic();
    if let Some(k) = args.iter().position(|a| a == "--family") {
        let fam = args.get(k + 1).expect("--family NAME").clone();
        set = FluxSet::new(&fam, "gamma", (0.0, 1.0));
        args.drain(k..k + 2);
    }
    let mut out = segflux_plot::Output::default();
    if let Some(k) = args.iter().position(|a| a == "--dpi") {
        out.dpi = args
            .get(k + 1)
            .and_then(|v| v.parse().ok())
            .expect("--dpi N");
        args.drain(k..k + 2);
    }
    let dir = std::path::PathBuf::from(args.first().map_or("figures", String::as_str));
    let list: Vec<u32> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|a| a.parse().expect("figure number"))
            .collect()
    } else {
        segflux_plot::FIGURES.to_vec()
    };
    for n in list {
        let t = std::time::Instant::now();
        let stem = dir.join(format!("{}_figure_{n:02}", set.family));
        match figure_scene(n, &set, &out.opts).and_then(|s| segflux_plot::save(&s, &stem, &out)) {
            Ok(paths) => println!("figure {n}: {:?} in {:.2?}", paths, t.elapsed()),
            Err(e) => println!("figure {n}: error: {e}"),
        }
    }
}
