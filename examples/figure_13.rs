//! Figure 13 of Gajjar & Gray (2014): figure 10 in physical (x, z) under the Bagnold velocity profile (6.34)-(6.35).
//!
//! `cargo run --example figure_13 [OUT_DIR]` writes figure_13.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 13 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        13,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
