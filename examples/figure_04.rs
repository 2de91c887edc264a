//! Figure 4 of Gajjar & Gray (2014): normal segregation velocities (3.1) of large and small particles.
//!
//! `cargo run --example figure_04 [OUT_DIR]` writes figure_04.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 4 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        4,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
