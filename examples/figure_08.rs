//! Figure 8 of Gajjar & Gray (2014): the (gamma, phi0) regime map of the homogeneous problem.
//!
//! `cargo run --example figure_08 [OUT_DIR]` writes figure_08.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 8 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        8,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
