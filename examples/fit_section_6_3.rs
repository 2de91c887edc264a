//! Section 6.3 of Gajjar & Gray (2014), by least squares: gamma and S_r of the cubic (3.4)
//! from the two distances the paper reads off run 22 of Wiederseiner et al. (2011),
//! xi_B = 0.17 and xi_C = 0.53.
//!
//! `cargo run --example fit_section_6_3` prints the fit with the paper's psi_A = 0.374
//! (gamma = 0.463, the paper's 0.46 of (6.32)), and with psi_A mapped from z_A = 0.7
//! through the exponential profile (6.30), beta = 3.3 (psi_A = 0.3475, gamma = 0.398; see
//! the README's note 2). The same as
//! `segflux fit --flux cubic --free gamma,sr --observables data/section63_observables.csv --psi-a 0.374`
//! and `... --z-a 0.7 --velocity exponential:3.3`.

use std::collections::BTreeMap;

use segflux::fit::{data::parse_observables, Data, Fit, InflowKind, ModelKind, Problem};
use segflux::generic::{FluxFamily, VelocityProfile};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = Data::Observables(parse_observables(
        "section 6.3",
        "name,value\nB.xi,0.17\nC.xi,0.53\n",
    )?);
    let beta = VelocityProfile::Exponential { beta: 3.3 };
    for (label, psi_a) in [
        ("psi_A = 0.374 as printed", 0.374),
        ("psi_A from z_A = 0.7, beta = 3.3", beta.psi(0.7)),
    ] {
        let problem = Problem::new(
            FluxFamily::load("cubic")?,
            InflowKind::Graded,
            None,
            ModelKind::Exact,
        );
        let start = BTreeMap::from([
            ("gamma".to_string(), 0.3),
            ("sr".to_string(), 1.0),
            ("dr".to_string(), 0.0),
            ("psi_a".to_string(), psi_a),
        ]);
        let r = Fit::new(&problem, &data, start, &["gamma".into(), "sr".into()])?.run()?;
        // (6.28) by hand: xi_C/xi_B = (1 - psi_A)/psi_A / (1 - gamma).
        let by_hand = 1.0 - (1.0 - psi_a) / psi_a / (0.53 / 0.17);
        println!(
            "{label} ({psi_a:.4}): gamma = {:.4} (6.28 by hand: {by_hand:.4}), S_r = {:.4}, regime {}",
            r.parameters[0].value,
            r.parameters[1].value,
            r.regime.as_deref().unwrap_or("-")
        );
    }
    Ok(())
}
