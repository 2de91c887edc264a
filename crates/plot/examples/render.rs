//! Render figures: `cargo run -p segflux-plot --example render -- OUT_DIR [N...]`.
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = std::path::PathBuf::from(args.first().map_or("figures", String::as_str));
    let list: Vec<u32> = if args.len() > 1 {
        args[1..].iter().map(|a| a.parse().expect("figure number")).collect()
    } else {
        segflux_plot::FIGURES.to_vec()
    };
    for n in list {
        let t = std::time::Instant::now();
        match segflux_plot::figure(n, &dir) {
            Ok(paths) => println!("figure {n}: {:?} in {:.2?}", paths, t.elapsed()),
            Err(e) => println!("figure {n}: error: {e}"),
        }
    }
}
