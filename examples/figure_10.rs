//! Figure 10 of Gajjar & Gray (2014): normally graded inflow, psi_A = 1/2, S_r = 0.5, gamma = 0.35, 0.65, 0.9 in (xi, psi).
//!
//! `cargo run --example figure_10 [OUT_DIR]` writes figure_10.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 10 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        10,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
