//! Figure 7 of Gajjar & Gray (2014): homogeneous inflow, gamma = 0.9, S_r = 0.5: three-shock, semi-shock and fan structures in (xi, psi).
//!
//! `cargo run --example figure_07 [OUT_DIR]` writes figure_07.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 7 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        7,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
