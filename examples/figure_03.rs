//! Figure 3 of Gajjar & Gray (2014): asymmetric flux functions: -F for the quadratic and cubic gamma = 0.35, 0.9; image points and the chords {1, phi_C}, {phi_D, 1}.
//!
//! `cargo run --example figure_03 [OUT_DIR]` writes figure_03.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 3 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        3,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
