//! Figure 5 of Gajjar & Gray (2014): convex cubic (gamma = 0.35, S_r = 1): tangents and chords of -S_r F set the gradients of characteristics and shocks.
//!
//! `cargo run --example figure_05 [OUT_DIR]` writes figure_05.svg, .pdf and .png
//! (default directory: figures/). The same as `segflux figure 5 --out OUT_DIR`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "figures".into());
    for path in segflux_plot::figure(
        5,
        std::path::Path::new(&dir),
        &segflux_plot::Output::default(),
    )? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
