//! The flux of every subcommand: `--flux NAME|FILE` (a family) or `--formula EXPR` (a
//! formula typed inline, its parameters declared by `--set`).

use clap::Args;

use segflux_generic::family::parse_assignments;
use segflux_generic::{ExprFlux, FluxFamily};

/// The family name the output gives a flux typed with `--formula`.
pub const FORMULA_FAMILY: &str = "formula";

/// `--flux` or `--formula`, exactly one.
#[derive(Args, Clone, Debug)]
#[group(required = true, multiple = false)]
pub struct FluxSource {
    /// A built-in family (quadratic, cubic, quartic, logarithmic, two-inflection) or a RON file.
    #[arg(long)]
    pub flux: Option<String>,
    /// The flux as a formula in phi, normalised to max F = 1/4; each --set NAME=VALUE
    /// declares a parameter: --formula "phi*(1-phi)*(1-g*phi)^2" --set g=0.6.
    #[arg(long, value_name = "EXPR")]
    pub formula: Option<String>,
}

impl FluxSource {
    /// The family: the one `--flux` names, or the formula with the parameters of `set`.
    pub fn family(&self, set: &[String]) -> segflux_generic::Result<FluxFamily> {
        match (&self.flux, &self.formula) {
            (_, Some(formula)) => {
                let parameters = parse_assignments(set)?;
                // A setting the formula never reads is a typo, not a parameter.
                let words: Vec<&str> = formula
                    .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .collect();
                if let Some((name, _)) = parameters
                    .iter()
                    .find(|(n, _)| !words.contains(&n.as_str()))
                {
                    return Err(segflux_generic::Error::BadFamily {
                        family: FORMULA_FAMILY.into(),
                        message: format!("the setting `{name}` names no identifier of the formula"),
                    });
                }
                FluxFamily::from_formula(formula, &parameters, true, FORMULA_FAMILY)
            }
            (Some(name), None) => FluxFamily::load(name),
            // clap's group requires one of the two.
            (None, None) => FluxFamily::load(""),
        }
    }

    /// The member of the family at the settings `set`.
    pub fn member(&self, set: &[String]) -> segflux_generic::Result<ExprFlux> {
        let family = self.family(set)?;
        let settings = family.parse_settings(set)?;
        family.instantiate(&settings)
    }

    /// How messages and text output name the flux: the `--flux` argument, or `formula`.
    pub fn name(&self) -> &str {
        self.flux.as_deref().unwrap_or(FORMULA_FAMILY)
    }
}
