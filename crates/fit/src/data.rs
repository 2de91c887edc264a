//! The data a fit reads: concentration profiles and observables, from CSV files.
//!
//! **Profiles**: a header naming the columns, then one measurement per row.
//! - mapped coordinates: `xi`, then either `psi` (a point) or `psi_lo,psi_hi` (the depth
//!   interval the measurement averages over), and `phi`;
//! - physical coordinates: `x`, then `z` or `z_lo,z_hi`, and `phi` (the fit then needs a
//!   velocity profile, which maps z to psi by (4.2));
//! - optionally `sigma`, the standard deviation of each `phi` (every row must then give one).
//!
//! A file may have both the point and the interval columns; each row fills one or the other
//! (an empty cell is absent). Columns may come in any order; blank lines and lines starting
//! with `#` are skipped.
//!
//! **Observables**: `name,value[,sigma]`, where `name` is a key of the solvers' JSON
//! (`B.xi`, `C.xi`, `E.xi`, `F.xi` and the other points' `.xi` and `.psi`, the pinched
//! structure's `G` and `H` among them, `xi_f`, `phi_f`, `phi_e`, `phi_h`), or a ratio of two
//! of them (`C.xi/B.xi`).
//!
//! A concentration may lie outside [0, 1] by noise (a measured pure layer), within
//! [`PHI_GROSS`]; a standard deviation must be positive, finite and within
//! [`SIGMA_MIN`]..[`SIGMA_MAX`] of its value's scale. Every problem is an [`Error::Data`]
//! naming the file, the line and the column.

use crate::error::{Error, Result};

/// Where in the depth a measurement sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    /// A point measurement at this depth (psi, or z for physical data).
    Point(f64),
    /// The average over [lo, hi] (psi, or z for physical data).
    Bin {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
}

/// One measured concentration.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Downstream station xi (= x).
    pub xi: f64,
    /// The depth sample.
    pub sample: Sample,
    /// The measured small-particle concentration.
    pub phi: f64,
    /// Its standard deviation, if given.
    pub sigma: Option<f64>,
    /// 1-based line in the file (the 1-based row for data from columns; 0 for data built
    /// in code).
    pub line: usize,
}

/// Concentration profiles.
#[derive(Debug, Clone, PartialEq)]
pub struct Profiles {
    /// Source name for messages.
    pub file: String,
    /// `true` for `x,z` columns (depths are z and need a velocity profile), `false` for
    /// `xi,psi`.
    pub physical: bool,
    /// The measurements, in file order.
    pub rows: Vec<Measurement>,
}

/// A scalar quantity of an exact solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// xi of a key point `A`..`F`.
    PointXi(char),
    /// psi of a key point `A`..`F`.
    PointPsi(char),
    /// The segregation distance (5.14) of the homogeneous problem.
    XiF,
    /// phi_F, (6.9).
    PhiF,
    /// phi_E, section 6.2.
    PhiE,
    /// phi_H, the DE parameter of the non-centred-fan characteristic through H (the
    /// pinched structure).
    PhiH,
}

impl Quantity {
    /// Parse a JSON key (`B.xi`, `xi_f`, ...).
    pub fn parse(name: &str) -> Option<Quantity> {
        match name {
            "xi_f" => return Some(Quantity::XiF),
            "phi_f" => return Some(Quantity::PhiF),
            "phi_e" => return Some(Quantity::PhiE),
            "phi_h" => return Some(Quantity::PhiH),
            _ => {}
        }
        let (p, coord) = name.split_once('.')?;
        let mut chars = p.chars();
        let c = chars.next()?;
        if chars.next().is_some() || !('A'..='H').contains(&c) {
            return None;
        }
        match coord {
            "xi" => Some(Quantity::PointXi(c)),
            "psi" => Some(Quantity::PointPsi(c)),
            _ => None,
        }
    }
}

/// An observable: one quantity, or the ratio of two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observable {
    /// A quantity.
    Single(Quantity),
    /// numerator / denominator.
    Ratio(Quantity, Quantity),
}

/// The names an observables file accepts, for messages.
pub const OBSERVABLE_NAMES: &str =
    "A.xi..H.xi, A.psi..H.psi (G, H: the pinched structure), xi_f, phi_f, phi_e, phi_h, and \
     ratios such as C.xi/B.xi";

impl Observable {
    /// Parse `B.xi` or `C.xi/B.xi`.
    pub fn parse(name: &str) -> Option<Observable> {
        match name.split_once('/') {
            Some((a, b)) => Some(Observable::Ratio(
                Quantity::parse(a.trim())?,
                Quantity::parse(b.trim())?,
            )),
            None => Quantity::parse(name.trim()).map(Observable::Single),
        }
    }
}

/// One measured observable.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservableRow {
    /// The name as written.
    pub name: String,
    /// What it measures.
    pub observable: Observable,
    /// The measured value.
    pub value: f64,
    /// Its standard deviation, if given.
    pub sigma: Option<f64>,
    /// 1-based line in the file (the 1-based row for data from columns; 0 for data built
    /// in code).
    pub line: usize,
}

/// Observables.
#[derive(Debug, Clone, PartialEq)]
pub struct Observables {
    /// Source name for messages.
    pub file: String,
    /// The rows, in file order.
    pub rows: Vec<ObservableRow>,
}

/// What a fit is fitted to.
#[derive(Debug, Clone, PartialEq)]
pub enum Data {
    /// Concentration profiles.
    Profiles(Profiles),
    /// Observables.
    Observables(Observables),
}

impl Data {
    /// Number of data values.
    pub fn len(&self) -> usize {
        match self {
            Data::Profiles(p) => p.rows.len(),
            Data::Observables(o) => o.rows.len(),
        }
    }
    /// No data values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The measured values.
    pub fn values(&self) -> Vec<f64> {
        match self {
            Data::Profiles(p) => p.rows.iter().map(|r| r.phi).collect(),
            Data::Observables(o) => o.rows.iter().map(|r| r.value).collect(),
        }
    }
    /// The standard deviations, `None` if the data give none.
    pub fn sigmas(&self) -> Option<Vec<f64>> {
        match self {
            Data::Profiles(p) => p.rows.iter().map(|r| r.sigma).collect(),
            Data::Observables(o) => o.rows.iter().map(|r| r.sigma).collect(),
        }
    }
}

/// A data file's text, through the hardened reader of every input file
/// ([`segflux_generic::input::read_text_file`]: regular files only, at most
/// [`segflux_generic::input::MAX_INPUT_FILE_BYTES`], so `/dev/zero` or a FIFO is refused
/// without reading); a file that cannot be opened is this crate's [`Error::Io`].
fn read(path: &str) -> Result<String> {
    segflux_generic::input::read_text_file(path).map_err(|e| match e {
        segflux_generic::Error::Io { path, message } => Error::Io { path, message },
        other => Error::Generic(other),
    })
}

/// One cell of a table: text from a CSV file, or a number from a column (NaN: empty).
#[derive(Debug, Clone, Copy)]
enum Cell<'a> {
    Text(&'a str),
    Number(f64),
}

/// A table: header names and rows of cells, with their positions: lines of a CSV file, or
/// rows of columns given in code ([`Profiles::from_columns`], [`Observables::from_columns`]),
/// whose errors are [`Error::Columns`].
struct Table<'a> {
    file: &'a str,
    header: Vec<String>,
    /// The header's line (0 for columns).
    header_line: usize,
    rows: Vec<(usize, Vec<Cell<'a>>)>,
    /// Built from columns: positions are 1-based rows.
    columns: bool,
}

impl<'a> Table<'a> {
    fn parse(file: &'a str, text: &'a str) -> Result<Table<'a>> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, h)) = lines.next() else {
            return Err(Error::Data {
                file: file.into(),
                line: 1,
                column: 1,
                message: "empty file: expected a header line naming the columns".into(),
            });
        };
        let header: Vec<String> = h.split(',').map(|s| s.trim().to_string()).collect();
        for (i, name) in header.iter().enumerate() {
            if header[..i].contains(name) {
                return Err(Error::Data {
                    file: file.into(),
                    line: header_line,
                    column: i + 1,
                    message: format!("column `{name}` appears twice"),
                });
            }
        }
        let mut rows = Vec::new();
        for (line, l) in lines {
            let cells: Vec<Cell> = l.split(',').map(|c| Cell::Text(c.trim())).collect();
            if cells.len() != header.len() {
                return Err(Error::Data {
                    file: file.into(),
                    line,
                    column: cells.len().min(header.len()) + 1,
                    message: format!(
                        "{} fields, but the header has {} ({})",
                        cells.len(),
                        header.len(),
                        header.join(",")
                    ),
                });
            }
            rows.push((line, cells));
        }
        if rows.is_empty() {
            return Err(Error::Data {
                file: file.into(),
                line: header_line,
                column: 1,
                message: "no data rows after the header".into(),
            });
        }
        Ok(Table {
            file,
            header,
            header_line,
            rows,
            columns: false,
        })
    }

    /// A table of named columns of equal length; `text` are columns of names (the
    /// observables' `name`), put first.
    fn from_columns(
        file: &'a str,
        text: &[(&str, &'a [&'a str])],
        numbers: &[(&str, &'a [f64])],
    ) -> Result<Table<'a>> {
        let header: Vec<String> = text
            .iter()
            .map(|c| c.0)
            .chain(numbers.iter().map(|c| c.0))
            .map(|n| n.trim().to_string())
            .collect();
        let lens: Vec<usize> = text
            .iter()
            .map(|c| c.1.len())
            .chain(numbers.iter().map(|c| c.1.len()))
            .collect();
        let mut t = Table {
            file,
            header,
            header_line: 0,
            rows: Vec::new(),
            columns: true,
        };
        for (i, name) in t.header.iter().enumerate() {
            if t.header[..i].contains(name) {
                return Err(t.err(0, i + 1, format!("column `{name}` appears twice")));
            }
        }
        let Some(&n) = lens.first() else {
            return Err(t.err(0, 1, "no columns".into()));
        };
        if let Some(i) = lens.iter().position(|&l| l != n) {
            return Err(t.err(
                0,
                i + 1,
                format!(
                    "{} rows, but `{}` has {n}: the columns differ in length",
                    lens[i], t.header[0]
                ),
            ));
        }
        if n == 0 {
            return Err(t.err(0, 1, "no data rows".into()));
        }
        t.rows = (0..n)
            .map(|r| {
                let cells = text
                    .iter()
                    .map(|c| Cell::Text(c.1[r].trim()))
                    .chain(numbers.iter().map(|c| Cell::Number(c.1[r])))
                    .collect();
                (r + 1, cells)
            })
            .collect();
        Ok(t)
    }

    /// "the header has a,b" (a file) or "the columns are a, b" (columns), for messages.
    fn have(&self) -> String {
        if self.columns {
            format!("the columns are {}", self.header.join(", "))
        } else {
            format!("the header has {}", self.header.join(","))
        }
    }

    /// The text of a cell (a number written as Rust writes it).
    fn text(cells: &[Cell<'a>], col: usize) -> std::borrow::Cow<'a, str> {
        match cells[col] {
            Cell::Text(s) => s.into(),
            Cell::Number(v) => v.to_string().into(),
        }
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The error at `line` (a row of columns; the header's line for the whole table) and
    /// 1-based `column` (one past the last for a missing column).
    fn err(&self, line: usize, column: usize, message: String) -> Error {
        if self.columns {
            Error::Columns {
                source_name: self.file.into(),
                row: (line != self.header_line).then_some(line),
                column: self.header.get(column.wrapping_sub(1)).cloned(),
                message,
            }
        } else {
            Error::Data {
                file: self.file.into(),
                line,
                column,
                message,
            }
        }
    }

    /// The number in a cell; `None` if the cell is empty (a NaN in a column).
    fn number(&self, line: usize, cells: &[Cell], col: usize) -> Result<Option<f64>> {
        let s = match cells[col] {
            Cell::Text(s) => s,
            Cell::Number(v) if v.is_nan() => return Ok(None),
            Cell::Number(v) if !v.is_finite() => {
                return Err(self.err(
                    line,
                    col + 1,
                    format!("`{}` = {v}: must be a finite number", self.header[col]),
                ))
            }
            Cell::Number(v) => return Ok(Some(v)),
        };
        if s.is_empty() {
            return Ok(None);
        }
        let v: f64 = s.parse().map_err(|_| {
            self.err(
                line,
                col + 1,
                format!("`{}`: `{s}` is not a number", self.header[col]),
            )
        })?;
        if !v.is_finite() {
            return Err(self.err(
                line,
                col + 1,
                format!("`{}` = {s}: must be a finite number", self.header[col]),
            ));
        }
        Ok(Some(v))
    }

    fn required(&self, line: usize, cells: &[Cell], col: usize) -> Result<f64> {
        self.number(line, cells, col)?.ok_or_else(|| {
            let what = if self.columns { "empty (NaN)" } else { "empty" };
            self.err(line, col + 1, format!("`{}` is {what}", self.header[col]))
        })
    }
}

/// Read a profiles CSV file (see the [module documentation](self)).
pub fn read_profiles(path: &str) -> Result<Profiles> {
    parse_profiles(path, &read(path)?)
}

/// Parse profiles CSV text; `file` names it in messages.
pub fn parse_profiles(file: &str, text: &str) -> Result<Profiles> {
    profiles(Table::parse(file, text)?)
}

impl Profiles {
    /// Profiles from named columns of equal length, as a file has them (`xi`, `psi` or
    /// `psi_lo,psi_hi`, `phi`, optional `sigma`; or `x`, `z` or `z_lo,z_hi`, ...), checked
    /// as [`parse_profiles`] checks a file; a NaN is an empty cell (each row gives a point
    /// or a bin). `source` names the data in messages, and each [`Measurement::line`] is
    /// its 1-based row.
    ///
    /// # Errors
    /// [`Error::Columns`], naming the row and the column.
    pub fn from_columns(source: &str, columns: &[(&str, &[f64])]) -> Result<Profiles> {
        profiles(Table::from_columns(source, &[], columns)?)
    }
}

impl Observables {
    /// Observables from columns of equal length: the names (`B.xi`, `C.xi/B.xi`, ...), the
    /// values and optionally their standard deviations, checked as [`parse_observables`]
    /// checks a file. `source` names the data in messages, and each
    /// [`ObservableRow::line`] is its 1-based row.
    ///
    /// # Errors
    /// [`Error::Columns`], naming the row and the column.
    pub fn from_columns(
        source: &str,
        names: &[&str],
        values: &[f64],
        sigmas: Option<&[f64]>,
    ) -> Result<Observables> {
        let mut numbers = vec![("value", values)];
        numbers.extend(sigmas.map(|s| ("sigma", s)));
        observables(Table::from_columns(source, &[("name", names)], &numbers)?)
    }
}

fn profiles(t: Table) -> Result<Profiles> {
    let file = t.file;
    let (physical, station, depth) = match (t.column("xi"), t.column("x")) {
        (Some(c), None) => (false, c, "psi"),
        (None, Some(c)) => (true, c, "z"),
        (Some(_), Some(c)) => {
            return Err(t.err(
                t.header_line,
                c + 1,
                "both `xi` (mapped) and `x` (physical) columns: give one".into(),
            ))
        }
        (None, None) => {
            return Err(t.err(
                t.header_line,
                1,
                format!(
                    "missing column `xi` (mapped: xi,psi,phi) or `x` (physical: x,z,phi); {}",
                    t.have()
                ),
            ))
        }
    };
    let lo_name = format!("{depth}_lo");
    let hi_name = format!("{depth}_hi");
    let point = t.column(depth);
    let lo = t.column(&lo_name);
    let hi = t.column(&hi_name);
    let phi = t.column("phi").ok_or_else(|| {
        t.err(
            t.header_line,
            t.header.len() + 1,
            format!("missing column `phi`; {}", t.have()),
        )
    })?;
    let sigma = t.column("sigma");
    let bins = match (lo, hi) {
        (Some(a), Some(b)) => Some((a, b)),
        (None, None) => None,
        (Some(a), None) | (None, Some(a)) => {
            return Err(t.err(
                t.header_line,
                a + 1,
                format!("`{lo_name}` and `{hi_name}` come together: one is missing"),
            ))
        }
    };
    if point.is_none() && bins.is_none() {
        return Err(t.err(
            t.header_line,
            t.header.len() + 1,
            format!("missing column `{depth}` (or `{lo_name},{hi_name}`)"),
        ));
    }
    let known = [
        "xi", "x", "psi", "z", "psi_lo", "psi_hi", "z_lo", "z_hi", "phi", "sigma",
    ];
    for (i, h) in t.header.iter().enumerate() {
        let foreign = if physical {
            ["xi", "psi", "psi_lo", "psi_hi"].contains(&h.as_str())
        } else {
            ["x", "z", "z_lo", "z_hi"].contains(&h.as_str())
        };
        if !known.contains(&h.as_str()) || foreign {
            return Err(t.err(
                t.header_line,
                i + 1,
                format!(
                    "unknown column `{h}` (profiles have {}, optional `sigma`)",
                    if physical {
                        "x, z or z_lo,z_hi, phi"
                    } else {
                        "xi, psi or psi_lo,psi_hi, phi"
                    }
                ),
            ));
        }
    }
    let in_unit = |line: usize, col: usize, v: f64| -> Result<f64> {
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(t.err(
                line,
                col + 1,
                format!("`{}` = {v} is outside the depth [0, 1]", t.header[col]),
            ))
        }
    };
    let mut rows = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let line = *line;
        let xi = t.required(line, cells, station)?;
        if xi < 0.0 {
            return Err(t.err(
                line,
                station + 1,
                format!(
                    "`{}` = {xi}: stations lie downstream of the inflow, >= 0",
                    t.header[station]
                ),
            ));
        }
        let p = match point {
            Some(c) => t
                .number(line, cells, c)?
                .map(|v| in_unit(line, c, v))
                .transpose()?,
            None => None,
        };
        let b = match bins {
            Some((a, c)) => {
                let l = t.number(line, cells, a)?;
                let h = t.number(line, cells, c)?;
                match (l, h) {
                    (Some(l), Some(h)) => {
                        let l = in_unit(line, a, l)?;
                        let h = in_unit(line, c, h)?;
                        if h <= l {
                            return Err(t.err(
                                line,
                                c + 1,
                                format!("`{hi_name}` = {h} must exceed `{lo_name}` = {l}"),
                            ));
                        }
                        Some((l, h))
                    }
                    (None, None) => None,
                    (None, Some(_)) => {
                        return Err(t.err(line, a + 1, format!("`{lo_name}` is empty")))
                    }
                    (Some(_), None) => {
                        return Err(t.err(line, c + 1, format!("`{hi_name}` is empty")))
                    }
                }
            }
            None => None,
        };
        let sample = match (p, b) {
            (Some(v), None) => Sample::Point(v),
            (None, Some((lo, hi))) => Sample::Bin { lo, hi },
            (Some(_), Some(_)) => {
                return Err(t.err(
                    line,
                    point.map_or(1, |c| c + 1),
                    format!("give `{depth}` or `{lo_name},{hi_name}`, not both"),
                ))
            }
            (None, None) => {
                return Err(t.err(
                    line,
                    point.or(bins.map(|b| b.0)).map_or(1, |c| c + 1),
                    format!("no depth: `{depth}` or `{lo_name},{hi_name}` is needed"),
                ))
            }
        };
        let v = t.required(line, cells, phi)?;
        if !(-PHI_GROSS..=1.0 + PHI_GROSS).contains(&v) {
            return Err(t.err(
                line,
                phi + 1,
                format!(
                    "`phi` = {v} is far outside [0, 1] (beyond [{}, {}]): a concentration \
                     in another unit (per cent?) or another column, not noise",
                    -PHI_GROSS,
                    1.0 + PHI_GROSS
                ),
            ));
        }
        let s = match sigma {
            Some(c) => Some(positive_sigma(&t, line, cells, c, 1.0)?),
            None => None,
        };
        rows.push(Measurement {
            xi,
            sample,
            phi: v,
            sigma: s,
            line,
        });
    }
    Ok(Profiles {
        file: file.to_string(),
        physical,
        rows,
    })
}

/// A measured concentration may lie outside [0, 1] by noise (a pure layer measured with
/// noise sigma reads 1 + 3 sigma now and then), but not by this much: beyond
/// [-0.5, 1.5] it is in another unit (per cent) or from another column, and fitting it
/// would be a silent wrong answer. Values within are accepted; the fit warns about those
/// more than [`crate::fit::OUTSIDE_SIGMAS`] standard deviations outside [0, 1].
pub const PHI_GROSS: f64 = 0.5;

/// A standard deviation must be at least this fraction of the scale of its value
/// (max(|value|, 1); 1 for a concentration): the forward models are accurate to ~1e-10 at
/// best (the window averages; far less for the FV and track models), so a sigma below
/// 1e-9 makes chi^2 measure the models' rounding, and 1e-300 overflows it.
pub const SIGMA_MIN: f64 = 1e-9;
/// ... and at most this multiple of it: a datum with sigma a million times its scale
/// carries no information, and its weight 1/sigma^2 underflows with sigmas near 1e300.
pub const SIGMA_MAX: f64 = 1e6;

/// Why a standard deviation `sigma` of a datum of scale `scale` cannot be used, if so
/// ([`SIGMA_MIN`], [`SIGMA_MAX`]; non-finite or non-positive).
pub fn sigma_problem(sigma: f64, scale: f64) -> Option<String> {
    let scale = scale.abs().max(1.0);
    if !(sigma.is_finite() && sigma > 0.0) {
        Some(format!("`sigma` = {sigma} must be a finite number > 0"))
    } else if sigma < SIGMA_MIN * scale {
        Some(format!(
            "`sigma` = {sigma:e} is below {:e}, the accuracy of the forward models: chi2 \
             would measure their rounding",
            SIGMA_MIN * scale
        ))
    } else if sigma > SIGMA_MAX * scale {
        Some(format!(
            "`sigma` = {sigma:e} is above {:e}: the datum carries no information",
            SIGMA_MAX * scale
        ))
    } else {
        None
    }
}

fn positive_sigma(t: &Table, line: usize, cells: &[Cell], c: usize, scale: f64) -> Result<f64> {
    let s = t.required(line, cells, c)?;
    match sigma_problem(s, scale) {
        None => Ok(s),
        Some(m) => Err(t.err(line, c + 1, m)),
    }
}

/// Read an observables CSV file (see the [module documentation](self)).
pub fn read_observables(path: &str) -> Result<Observables> {
    parse_observables(path, &read(path)?)
}

/// Parse observables CSV text; `file` names it in messages.
pub fn parse_observables(file: &str, text: &str) -> Result<Observables> {
    observables(Table::parse(file, text)?)
}

fn observables(t: Table) -> Result<Observables> {
    let file = t.file;
    let missing = |name: &str| {
        t.err(
            t.header_line,
            t.header.len() + 1,
            format!(
                "missing column `{name}` (observables have name,value[,sigma]); {}",
                t.have()
            ),
        )
    };
    let name = t.column("name").ok_or_else(|| missing("name"))?;
    let value = t.column("value").ok_or_else(|| missing("value"))?;
    let sigma = t.column("sigma");
    for (i, h) in t.header.iter().enumerate() {
        if !["name", "value", "sigma"].contains(&h.as_str()) {
            return Err(t.err(
                t.header_line,
                i + 1,
                format!("unknown column `{h}` (observables have name,value[,sigma])"),
            ));
        }
    }
    let mut rows = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let line = *line;
        let n = Table::text(cells, name);
        let n = n.as_ref();
        let observable = Observable::parse(n).ok_or_else(|| {
            t.err(
                line,
                name + 1,
                format!("unknown observable `{n}` (known: {OBSERVABLE_NAMES})"),
            )
        })?;
        if rows.iter().any(|r: &ObservableRow| r.name == n) {
            return Err(t.err(line, name + 1, format!("observable `{n}` given twice")));
        }
        let v = t.required(line, cells, value)?;
        let s = match sigma {
            Some(c) => Some(positive_sigma(&t, line, cells, c, v)?),
            None => None,
        };
        rows.push(ObservableRow {
            name: n.to_string(),
            observable,
            value: v,
            sigma: s,
            line,
        });
    }
    Ok(Observables {
        file: file.to_string(),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data_err(r: Result<impl std::fmt::Debug>) -> (usize, usize, String) {
        match r {
            Err(Error::Data {
                line,
                column,
                message,
                ..
            }) => (line, column, message),
            other => panic!("expected a data error, got {other:?}"),
        }
    }

    #[test]
    fn profiles_mapped_points_and_bins() {
        let p = parse_profiles(
            "p.csv",
            "# comment\nxi,psi,psi_lo,psi_hi,phi,sigma\n0.5,0.2,,,0.1,0.02\n0.5,,0.3,0.4,0.6,0.02\n",
        )
        .unwrap();
        assert!(!p.physical);
        assert_eq!(p.rows[0].sample, Sample::Point(0.2));
        assert_eq!(p.rows[1].sample, Sample::Bin { lo: 0.3, hi: 0.4 });
        assert_eq!(p.rows[1].line, 4);
        assert_eq!(p.rows[1].sigma, Some(0.02));
    }

    #[test]
    fn profiles_errors_name_line_and_column() {
        let (l, c, m) = data_err(parse_profiles("p.csv", "xi,psi\n0.5,0.2\n"));
        assert_eq!((l, c), (1, 3));
        assert!(m.contains("missing column `phi`"), "{m}");
        let (l, c, m) = data_err(parse_profiles("p.csv", "xi,psi,phi\n0.5,0.2,NaN\n"));
        assert_eq!((l, c), (2, 3));
        assert!(m.contains("finite"), "{m}");
        let (l, c, m) = data_err(parse_profiles(
            "p.csv",
            "xi,psi,phi\n0.5,0.2,0.1\n1,0.3,1.6\n",
        ));
        assert_eq!((l, c), (3, 3));
        assert!(m.contains("far outside [0, 1]"), "{m}");
        // Noise past the pure layers is data.
        let p = parse_profiles("p.csv", "xi,psi,phi\n0.5,0.2,-0.03\n1,0.3,1.04\n").unwrap();
        assert!((p.rows[1].phi - 1.04).abs() < 1e-15);
        for bad in ["1e-300", "0", "-0.1", "inf", "1e300"] {
            let r = parse_profiles("p.csv", &format!("xi,psi,phi,sigma\n1,0.5,0.2,{bad}\n"));
            let (l, c, m) = data_err(r);
            assert_eq!((l, c), (2, 4), "{bad}: {m}");
            assert!(m.contains("sigma"), "{bad}: {m}");
        }
        let (l, c, m) = data_err(parse_profiles("p.csv", "xi,psi,phi\n0.5,1.5,0.1\n"));
        assert_eq!((l, c), (2, 2));
        assert!(m.contains("outside the depth"), "{m}");
        let (l, c, _) = data_err(parse_profiles("p.csv", "xi,psi,phi\n-1,0.5,0.1\n"));
        assert_eq!((l, c), (2, 1));
        let (l, c, m) = data_err(parse_profiles("p.csv", "x,z,phi,w\n1,0.5,0.1,3\n"));
        assert_eq!((l, c), (1, 4));
        assert!(m.contains("unknown column `w`"), "{m}");
        let (l, c, _) = data_err(parse_profiles("p.csv", "xi,psi,phi\n1,0.5\n"));
        assert_eq!((l, c), (2, 3));
        let (l, c, m) = data_err(parse_profiles(
            "p.csv",
            "xi,psi_lo,psi_hi,phi\n1,0.5,0.4,0.2\n",
        ));
        assert_eq!((l, c), (2, 3));
        assert!(m.contains("must exceed"), "{m}");
        let (_, _, m) = data_err(parse_profiles("p.csv", "xi,psi,phi,sigma\n1,0.5,0.2,0\n"));
        assert!(m.contains("sigma"), "{m}");
        let (_, _, m) = data_err(parse_profiles("p.csv", ""));
        assert!(m.contains("empty file"), "{m}");
    }

    fn columns_err(r: Result<impl std::fmt::Debug>) -> (Option<usize>, Option<String>, String) {
        match r {
            Err(Error::Columns {
                row,
                column,
                message,
                ..
            }) => (row, column, message),
            other => panic!("expected a columns error, got {other:?}"),
        }
    }

    /// Columns give the same profiles as the file with the same numbers, and the file's
    /// checks, with rows for lines and column names for numbers.
    #[test]
    fn profiles_from_columns() {
        let nan = f64::NAN;
        let cols = |phi: f64, psi: f64| {
            vec![
                ("xi", vec![0.5, 0.5]),
                ("psi", vec![0.2, nan]),
                ("psi_lo", vec![nan, 0.3]),
                ("psi_hi", vec![nan, 0.4]),
                ("phi", vec![0.1, phi]),
                ("sigma", vec![0.02, 0.02]),
            ]
            .into_iter()
            .map(|(n, mut v)| {
                if n == "psi" {
                    v[0] = psi;
                }
                (n, v)
            })
            .collect::<Vec<_>>()
        };
        let run = |c: Vec<(&str, Vec<f64>)>| {
            let refs: Vec<(&str, &[f64])> = c.iter().map(|(n, v)| (*n, v.as_slice())).collect();
            Profiles::from_columns("arrays", &refs)
        };
        let p = run(cols(0.6, 0.2)).unwrap();
        let f = parse_profiles(
            "arrays",
            "xi,psi,psi_lo,psi_hi,phi,sigma
0.5,0.2,,,0.1,0.02
0.5,,0.3,0.4,0.6,0.02
",
        )
        .unwrap();
        assert_eq!(p.physical, f.physical);
        for (a, b) in p.rows.iter().zip(&f.rows) {
            assert_eq!(
                (a.xi, a.sample, a.phi, a.sigma),
                (b.xi, b.sample, b.phi, b.sigma)
            );
        }
        assert_eq!(p.rows[1].line, 2);
        let (r, c, m) = columns_err(run(cols(1.6, 0.2)));
        assert_eq!((r, c.as_deref()), (Some(2), Some("phi")));
        assert!(m.contains("far outside [0, 1]"), "{m}");
        let (r, c, m) = columns_err(run(cols(0.6, 1.5)));
        assert_eq!((r, c.as_deref()), (Some(1), Some("psi")));
        assert!(m.contains("outside the depth"), "{m}");
        let (r, c, m) = columns_err(run(cols(0.6, nan)));
        assert_eq!((r, c.as_deref()), (Some(1), Some("psi")));
        assert!(m.contains("no depth"), "{m}");
        let (r, c, m) = columns_err(run(cols(f64::INFINITY, 0.2)));
        assert_eq!((r, c.as_deref()), (Some(2), Some("phi")));
        assert!(m.contains("finite"), "{m}");
        let (r, c, m) = columns_err(run(vec![("xi", vec![1.0]), ("psi", vec![0.5])]));
        assert_eq!((r, c), (None, None));
        assert!(
            m.contains("missing column `phi`; the columns are xi, psi"),
            "{m}"
        );
        let (r, c, m) = columns_err(run(vec![
            ("xi", vec![1.0, 2.0]),
            ("psi", vec![0.5]),
            ("phi", vec![0.2, 0.3]),
        ]));
        assert_eq!((r, c.as_deref()), (None, Some("psi")));
        assert!(m.contains("differ in length"), "{m}");
        let (_, c, m) = columns_err(run(vec![("xi", vec![]), ("psi", vec![]), ("phi", vec![])]));
        assert_eq!(c.as_deref(), Some("xi"));
        assert!(m.contains("no data rows"), "{m}");
        let e = run(cols(1.6, 0.2)).unwrap_err().to_string();
        assert!(
            e.starts_with("arrays: row 2, column `phi`: `phi` = 1.6"),
            "{e}"
        );
    }

    #[test]
    fn observables_from_columns() {
        let o = Observables::from_columns(
            "mapping",
            &["B.xi", "C.xi/B.xi"],
            &[0.17, 3.1],
            Some(&[0.01, 0.2]),
        )
        .unwrap();
        let f = parse_observables(
            "m",
            "name,value,sigma
B.xi,0.17,0.01
C.xi/B.xi,3.1,0.2
",
        )
        .unwrap();
        for (a, b) in o.rows.iter().zip(&f.rows) {
            assert_eq!(
                (&a.name, a.observable, a.value, a.sigma),
                (&b.name, b.observable, b.value, b.sigma)
            );
        }
        let (r, c, m) = columns_err(Observables::from_columns(
            "m",
            &["B.xi", "K.xi"],
            &[0.17, 1.0],
            None,
        ));
        assert_eq!((r, c.as_deref()), (Some(2), Some("name")));
        assert!(m.contains("unknown observable `K.xi`"), "{m}");
        let (r, c, m) = columns_err(Observables::from_columns(
            "m",
            &["B.xi"],
            &[0.17],
            Some(&[0.0]),
        ));
        assert_eq!((r, c.as_deref()), (Some(1), Some("sigma")));
        assert!(m.contains("sigma"), "{m}");
        let (r, c, _) = columns_err(Observables::from_columns(
            "m",
            &["B.xi", "B.xi"],
            &[0.17, 0.2],
            None,
        ));
        assert_eq!((r, c.as_deref()), (Some(2), Some("name")));
    }

    #[test]
    fn observables_and_ratios() {
        let o = parse_observables(
            "o.csv",
            "name,value,sigma\nB.xi,0.17,0.01\nC.xi/B.xi,3.1,0.2\n",
        )
        .unwrap();
        assert_eq!(
            o.rows[0].observable,
            Observable::Single(Quantity::PointXi('B'))
        );
        assert_eq!(
            o.rows[1].observable,
            Observable::Ratio(Quantity::PointXi('C'), Quantity::PointXi('B'))
        );
        let (l, c, m) = data_err(parse_observables(
            "o.csv",
            "name,value\nB.xi,0.17\nK.xi,1\n",
        ));
        assert_eq!((l, c), (3, 1));
        assert!(m.contains("unknown observable `K.xi`"), "{m}");
        let o = parse_observables("o.csv", "name,value\nG.xi,0.4\nH.psi,1\nphi_h,0.6\n").unwrap();
        assert_eq!(
            o.rows[0].observable,
            Observable::Single(Quantity::PointXi('G'))
        );
        assert_eq!(o.rows[2].observable, Observable::Single(Quantity::PhiH));
        let (l, c, _) = data_err(parse_observables("o.csv", "name,value\nB.xi,abc\n"));
        assert_eq!((l, c), (2, 2));
        let (_, _, m) = data_err(parse_observables("o.csv", "name\nB.xi\n"));
        assert!(m.contains("missing column `value`"), "{m}");
    }
}
