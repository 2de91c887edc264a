//! Writes the synthetic profile files of `data/` (see data/README.md): exact solutions of
//! the normally graded problem (section 6) with known parameters, plus seeded Gaussian
//! noise, so that `segflux fit` can be tried, and tested, on data whose answer is known.
//!
//! `cargo run --example fit_synthetic [OUT_DIR]` (default `data/`).

use segflux::fit::testing::{synthetic, values, Layout};
use segflux::fit::{Data, InflowKind, ModelKind, Problem, Sample};
use segflux::generic::FluxFamily;

fn write(path: &std::path::Path, data: &Data, header: &str) -> std::io::Result<()> {
    let Data::Profiles(p) = data else {
        unreachable!("profiles")
    };
    let binned = matches!(p.rows[0].sample, Sample::Bin { .. });
    let mut s = String::from(header);
    s.push_str(if binned {
        "xi,psi_lo,psi_hi,phi,sigma\n"
    } else {
        "xi,psi,phi,sigma\n"
    });
    for r in &p.rows {
        // Noisy values are written as they are, also where noise takes them past 0 or 1
        // (clipping them would bias the pure layers); the fit accepts them.
        let phi = r.phi;
        let sigma = r.sigma.unwrap_or(0.0);
        match r.sample {
            Sample::Point(c) => s.push_str(&format!("{},{c},{phi:.6},{sigma}\n", r.xi)),
            Sample::Bin { lo, hi } => s.push_str(&format!("{},{lo},{hi},{phi:.6},{sigma}\n", r.xi)),
        }
    }
    std::fs::write(path, s)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "data".into()));
    for (family, file, points) in [
        ("cubic", "cubic_profiles.csv", true),
        ("cubic", "cubic_binned.csv", false),
        ("quartic", "quartic_profiles.csv", true),
    ] {
        let problem = Problem::new(
            FluxFamily::load(family)?,
            InflowKind::Graded,
            None,
            ModelKind::Exact,
        );
        let layout = Layout {
            stations: vec![0.5, 1.0, 1.5, 2.0, 2.5],
            bins: 20,
            points,
            sigma: 0.02,
        };
        let truth = values(&[("gamma", 0.8), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)]);
        let data = synthetic(&problem, &truth, &layout, 1.0, 2014)?;
        let header = format!(
            "# Synthetic: the exact solution of the normally graded problem (section 6), {family} \
             flux (3.4)-type, gamma = 0.8, S_r = 0.5, psi_A = 0.5,\n# {} with Gaussian noise of \
             sigma = 0.02 (seed 2014), not clipped. Written by `cargo run --example fit_synthetic`.\n",
            if points {
                "point values at 20 depths per station"
            } else {
                "averages over 20 equal bins per station"
            }
        );
        write(&dir.join(file), &data, &header)?;
    }
    Ok(())
}
