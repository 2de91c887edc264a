//! Figure 9 of Gajjar & Gray (2014): segregation distance xi_F against phi0, with the inset xi_E.
//!
//! `cargo run --example figure_09 [OUT_DIR]` writes figure_09.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 9 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        9,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
