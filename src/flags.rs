//! The command line's names for the library's inputs, in one table, and the one place where
//! an error becomes the command line's message.
//!
//! The library crates word their messages in their own terms, naming each input by its
//! field (`delta`, `xi_end`, `psi_a`) and marking where they do: every error type has a
//! `message_with(&dyn Naming)` that writes the fields it names through the naming given
//! ([`segflux_generic::error::Naming`]). The command line passes [`Flags`], which looks
//! each field up in [`FLAGS`]; so `delta = 0.2 must lie in (0, 0.1]` from segflux-track
//! reaches the user as `--delta = 0.2 must lie in (0, 0.1]`, with no copy of the message
//! here and no search through its text.
//!
//! The command line's own errors name library fields too, when they are library error
//! values (`Error::BadArgument { field: "at", .. }`), and go through the same table.

use segflux_generic::error::Naming;

/// Each library field that a message can name, and the flag that sets it: the fields of
/// the library's errors and those of the errors the command line raises itself
/// (`at`, `points`, `waves`, ...). A field that is not here (`psi`, `S_r`, `layers`) is
/// written as the library writes it. The counts of memory
/// errors name several fields at once (`nx * nz` becomes `--nx * --nz`; `delta nodes`, the
/// node count of F_delta, `--delta nodes`).
pub const FLAGS: &[(&str, &str)] = &[
    ("allow_elliptic", "--allow-elliptic"),
    ("at", "--at"),
    ("cells", "--cells"),
    ("cfl", "--cfl"),
    ("delta", "--delta"),
    ("divisions", "--divisions"),
    ("dpi", "--dpi"),
    ("dr", "--dr"),
    ("flux", "--flux"),
    ("format", "--format"),
    ("free", "--free"),
    ("grid", "--grid"),
    ("inflow", "--inflow"),
    ("interpolation", "--interpolation"),
    ("json", "--json"),
    ("left", "--left"),
    ("limiter", "--limiter"),
    ("max_steps", "--max-steps"),
    ("model", "--model"),
    ("nx", "--nx"),
    ("nz", "--nz"),
    ("out", "--out"),
    ("phi", "--phi"),
    ("phi0", "--phi0"),
    ("point_window", "--point-window"),
    ("points", "--points"),
    ("psi_a", "--psi-a"),
    ("right", "--right"),
    ("setting", "--set"),
    ("sr", "--sr"),
    ("stations", "--stations"),
    ("style", "--style"),
    ("velocity", "--velocity"),
    ("waves", "--waves"),
    ("width", "--width"),
    ("xi_end", "--xi-end"),
    ("xi_max", "--xi-max"),
    ("z_a", "--z-a"),
];

/// The flag of a library field, if the command line has one.
pub fn flag(field: &str) -> Option<&'static str> {
    FLAGS
        .iter()
        .find(|(f, _)| *f == field)
        .map(|(_, flag)| *flag)
}

/// The command line's naming of the library's inputs: each field as its flag
/// ([`FLAGS`]), and an argument as it was typed, `` `--velocity exponential:0` ``.
pub struct Flags;

impl Naming for Flags {
    fn field(&self, field: &str) -> String {
        flag(field).unwrap_or(field).to_owned()
    }

    fn argument(&self, field: &str, text: &str) -> String {
        format!("`{} {text}`", self.field(field))
    }
}

/// The message of an error as the command line prints it: an error of a library crate with
/// the inputs it names written as flags ([`Flags`]), any other error as it is.
pub fn message(e: &(dyn std::error::Error + 'static)) -> String {
    if let Some(e) = e.downcast_ref::<segflux_generic::Error>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_generic::riemann::RiemannError>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_track::Error>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_fv::Error>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_plot::Error>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_fit::Error>() {
        e.message_with(&Flags)
    } else if let Some(e) = e.downcast_ref::<segflux_mix::Error>() {
        e.message_with(&Flags)
    } else {
        e.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every flag of the table is a flag of some subcommand, and every field is spelled as
    /// the library spells fields (lower case, `_` between words).
    #[test]
    fn every_flag_in_the_table_exists() {
        use clap::CommandFactory;
        let cli = crate::Cli::command();
        let mut longs = Vec::new();
        // Subcommands and their own subcommands (`mixture analyse`, `plot graded`).
        let mut stack: Vec<&clap::Command> = cli.get_subcommands().collect();
        while let Some(sub) = stack.pop() {
            for a in sub.get_arguments() {
                if let Some(l) = a.get_long() {
                    longs.push(format!("--{l}"));
                }
            }
            stack.extend(sub.get_subcommands());
        }
        for (field, flag) in FLAGS {
            assert!(
                longs.iter().any(|l| l == flag),
                "{field} -> {flag}: no such flag"
            );
            assert!(
                field
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
                "{field}"
            );
        }
        let mut fields: Vec<&str> = FLAGS.iter().map(|(f, _)| *f).collect();
        fields.sort_unstable();
        fields.dedup();
        assert_eq!(fields.len(), FLAGS.len(), "a field is in the table twice");
    }

    #[test]
    fn library_errors_name_flags_and_other_words_stay() {
        let e = segflux_generic::input::check_memory("nx * nz", 1 << 40, 80).unwrap_err();
        assert!(message(&e).starts_with("--nx * --nz = 1099511627776 needs"));
        let e = segflux_generic::Error::BadArgument {
            field: "velocity".into(),
            text: "exponential:0".into(),
            reason: "beta must be non-zero".into(),
        };
        assert_eq!(
            message(&e),
            "cannot read `--velocity exponential:0`: beta must be non-zero"
        );
        assert_eq!(
            e.to_string(),
            "cannot read velocity `exponential:0`: beta must be non-zero"
        );
        // Nested: a memory error of segflux-generic inside one of segflux-track.
        let e = segflux_track::node_intervals(1e-12).unwrap_err();
        assert!(
            message(&e).starts_with("--delta nodes = "),
            "{}",
            message(&e)
        );
        // Inside a box, as `main` holds it.
        let e: Box<dyn std::error::Error> =
            Box::new(segflux_track::Error::BadXiEnd { value: -1.0 });
        assert_eq!(message(&*e), "--xi-end = -1 must be finite and >= 0");
        // A field the command line has no flag for is written as the library writes it.
        let e = segflux_generic::error::check_unit("psi", 2.0).unwrap_err();
        assert_eq!(message(&e), "psi = 2 is outside [0, 1]");
        // Errors of other kinds are printed as they are.
        let e: Box<dyn std::error::Error> = "plain".into();
        assert_eq!(message(&*e), "plain");
    }
}
