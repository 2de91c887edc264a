//! Figure 6 of Gajjar & Gray (2014): non-convex cubic (gamma = 0.9, S_r = 1): admissible shock, semi-shock with adjacent fan, rarefaction fan.
//!
//! `cargo run --example figure_06 [OUT_DIR]` writes figure_06.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 6 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        6,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
