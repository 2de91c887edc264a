//! Writing a [`Scene`]: laid out once ([`crate::draw::lower`]) and written as SVG, PDF
//! and PNG from the same display list.

use std::path::{Path, PathBuf};

use crate::draw::{lower, Options, Style};
use crate::scene::{Scene, PT_PER_CM};
use crate::{output, Error, Result};

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics, physical size in mm.
    Svg,
    /// One-page PDF of the figure's size.
    Pdf,
    /// Anti-aliased bitmap at a stated resolution.
    Png,
}

impl Format {
    /// The file extension.
    pub fn ext(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Pdf => "pdf",
            Format::Png => "png",
        }
    }
    /// The format a file's extension names: `.svg`, `.pdf` or `.png` (any case).
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str());
        match ext.map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("pdf") => Ok(Format::Pdf),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::UnknownExtension {
                path: path.display().to_string(),
            }),
        }
    }
    /// Parse a comma-separated list such as `svg,pdf,png`.
    pub fn parse_list(s: &str) -> Result<Vec<Format>> {
        let mut v = Vec::new();
        for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let f = match part.to_ascii_lowercase().as_str() {
                "svg" => Format::Svg,
                "pdf" => Format::Pdf,
                "png" => Format::Png,
                other => {
                    return Err(Error::UnknownFormat {
                        format: other.to_string(),
                        list: s.to_string(),
                    })
                }
            };
            if !v.contains(&f) {
                v.push(f);
            }
        }
        if v.is_empty() {
            return Err(Error::NoFormat);
        }
        Ok(v)
    }
}

/// Narrowest and widest page widths accepted, in cm.
pub const WIDTH_RANGE_CM: (f64, f64) = (4.0, 60.0);
/// The PNG resolution when none is given (print quality).
pub const DEFAULT_DPI: f64 = 300.0;

/// Parse a page width: a number with a unit, `13cm`, `130mm`, `5.1in` or `368pt`.
pub fn parse_width(s: &str) -> Result<f64> {
    let t = s.trim();
    let units = [
        ("cm", PT_PER_CM),
        ("mm", PT_PER_CM / 10.0),
        ("in", 72.0),
        ("pt", 1.0),
    ];
    let bad = || Error::BadWidth {
        text: s.to_string(),
    };
    let (num, per) = units
        .iter()
        .find_map(|(u, k)| t.strip_suffix(u).map(|n| (n.trim(), *k)))
        .ok_or_else(bad)?;
    let v: f64 = num.parse().map_err(|_| bad())?;
    let pt = v * per;
    let (lo, hi) = (WIDTH_RANGE_CM.0 * PT_PER_CM, WIDTH_RANGE_CM.1 * PT_PER_CM);
    if !(pt.is_finite() && pt >= lo - 1e-9 && pt <= hi + 1e-9) {
        return Err(Error::WidthOutOfRange {
            text: s.to_string(),
        });
    }
    Ok(pt)
}

/// Parse a style name.
pub fn parse_style(s: &str) -> Result<Style> {
    Style::by_name(s).ok_or_else(|| Error::UnknownStyle {
        style: s.to_string(),
    })
}

/// What to write.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// The formats, in order.
    pub formats: Vec<Format>,
    /// PNG resolution, dots per inch.
    pub dpi: f64,
    /// Layout options.
    pub opts: Options,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            formats: vec![Format::Svg, Format::Pdf, Format::Png],
            dpi: DEFAULT_DPI,
            opts: Options::default(),
        }
    }
}

/// The SVG document of a scene with the default options.
pub fn render_svg(scene: &Scene) -> Result<String> {
    Ok(output::svg(&lower(scene, &Options::default())))
}

/// The bytes of a scene in one format.
pub fn render(scene: &Scene, format: Format, out: &Output) -> Result<Vec<u8>> {
    let doc = lower(scene, &out.opts);
    Ok(match format {
        Format::Svg => output::svg(&doc).into_bytes(),
        Format::Pdf => output::pdf(&doc),
        Format::Png => output::png(&doc, out.dpi)?,
    })
}

/// Write `stem.svg`, `stem.pdf`, `stem.png` (those asked for); the paths written.
pub fn save(scene: &Scene, stem: &Path, out: &Output) -> Result<Vec<PathBuf>> {
    make_parent(stem)?;
    let doc = lower(scene, &out.opts);
    let mut paths = Vec::new();
    for &f in &out.formats {
        let path = stem.with_extension(f.ext());
        write_doc(&doc, f, &path, out)?;
        paths.push(path);
    }
    Ok(paths)
}

/// Write one file, `path` exactly, in the format its extension names
/// ([`Format::from_path`]; `out.formats` is not used). An extension that is not `.svg`,
/// `.pdf` or `.png` is an error, and nothing is written.
pub fn save_file(scene: &Scene, path: &Path, out: &Output) -> Result<PathBuf> {
    let format = Format::from_path(path)?;
    make_parent(path)?;
    write_doc(&lower(scene, &out.opts), format, path, out)?;
    Ok(path.to_path_buf())
}

/// Create the directory a file goes into.
fn make_parent(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| Error::Io {
                path: dir.display().to_string(),
                message: dir_error(dir, e),
            })?;
        }
    }
    Ok(())
}

fn write_doc(doc: &crate::draw::Doc, f: Format, path: &Path, out: &Output) -> Result<()> {
    let bytes = match f {
        Format::Svg => output::svg(doc).into_bytes(),
        Format::Pdf => output::pdf(doc),
        Format::Png => output::png(doc, out.dpi)?,
    };
    std::fs::write(path, bytes).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// What to say when the output directory `dir` cannot be created. `create_dir_all` fails
/// with "File exists" (EEXIST) when `dir` exists as something other than a directory (a
/// file, `/dev/full`), which reads as if the figure were already there; the error that
/// matters is that nothing can be written inside it (ENOTDIR, "not a directory").
fn dir_error(dir: &Path, e: std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::AlreadyExists && !dir.is_dir() {
        return std::io::Error::from(std::io::ErrorKind::NotADirectory).to_string();
    }
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_and_formats_parse() {
        assert!((parse_width("13cm").unwrap() - 368.503_937).abs() < 1e-5);
        assert!((parse_width("130 mm").unwrap() - 368.503_937).abs() < 1e-5);
        assert!(parse_width("13").is_err());
        assert!(parse_width("1cm").is_err());
        assert!(parse_width("-5cm").is_err());
        assert!(parse_width("nancm").is_err());
        assert_eq!(
            Format::parse_list("svg, PNG").unwrap(),
            vec![Format::Svg, Format::Png]
        );
        assert!(Format::parse_list("svg,jpg").is_err());
        assert!(Format::parse_list("").is_err());
        assert!(parse_style("poster").is_err());
    }

    #[test]
    fn option_errors_name_the_fields_and_a_front_end_names_them_its_way() {
        let flags = |f: &str| format!("<{f}>");
        let cases = [
            (
                Format::parse_list("svg,jpg").unwrap_err(),
                "unknown format `jpg` in format `svg,jpg`: the formats are svg, pdf and png",
                "unknown format `jpg` in <format> `svg,jpg`: the formats are svg, pdf and png",
            ),
            (
                Format::parse_list(" , ").unwrap_err(),
                "format needs at least one of svg, pdf, png",
                "<format> needs at least one of svg, pdf, png",
            ),
            (
                parse_width("13").unwrap_err(),
                "width `13`: give a number with a unit, e.g. 13cm, 130mm, 5.1in or 368pt",
                "<width> `13`: give a number with a unit, e.g. 13cm, 130mm, 5.1in or 368pt",
            ),
            (
                parse_width("1cm").unwrap_err(),
                "width `1cm` is outside 4 to 60 cm",
                "<width> `1cm` is outside 4 to 60 cm",
            ),
            (
                parse_style("poster").unwrap_err(),
                "unknown style `poster`: the styles are paper and slides",
                "unknown <style> `poster`: the styles are paper and slides",
            ),
        ];
        for (e, own, cli) in cases {
            assert_eq!(e.to_string(), own);
            assert_eq!(e.message_with(&flags), cli);
        }
    }
}

#[cfg(test)]
mod file_tests {
    use super::*;

    /// The format of `save_file` is its extension's; an unknown one writes nothing.
    #[test]
    fn the_extension_gives_the_format() {
        assert_eq!(
            Format::from_path(Path::new("a/fit.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(
            Format::from_path(Path::new("fit.pdf")).unwrap(),
            Format::Pdf
        );
        assert_eq!(
            Format::from_path(Path::new("fit.svg")).unwrap(),
            Format::Svg
        );
        for bad in ["fit.jpg", "fit", "fit.svg.bak"] {
            let e = Format::from_path(Path::new(bad)).unwrap_err().to_string();
            assert_eq!(
                e,
                format!("cannot tell the format of `{bad}` from its extension: name the file .svg, .png or .pdf")
            );
        }
        let dir = std::env::temp_dir().join(format!("segflux-plot-ext-{}", std::process::id()));
        let scene = Scene::grid("t", 200.0, 8.0, 1, 1, false, 0.7).0;
        let out = Output::default();
        for (name, magic) in [
            ("a.png", &b"\x89PNG"[..]),
            ("a.pdf", b"%PDF"),
            ("a.svg", b"<svg"),
        ] {
            let p = save_file(&scene, &dir.join(name), &out).unwrap();
            let bytes = std::fs::read(&p).unwrap();
            assert!(bytes.starts_with(magic), "{name}");
        }
        assert!(save_file(&scene, &dir.join("b.jpg"), &out).is_err());
        assert!(!dir.join("b.jpg").exists());
        let written: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(written.len(), 3, "one file per call");
        std::fs::remove_dir_all(&dir).ok();
    }
}
