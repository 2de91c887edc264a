//! Figure 11 of Gajjar & Gray (2014): the (gamma, psi_A) regime map of the normally graded problem.
//!
//! `cargo run --example figure_11 [OUT_DIR]` writes figure_11.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 11 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        11,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
