//! Text as outlines: labels are set in the bundled DejaVu Sans and turned into glyph paths,
//! so the SVG, the PDF and the PNG show the same letters with no font lookup anywhere.
//!
//! Labels use a small markup: `$...$` is mathematics, where single Latin letters and all
//! Greek letters are italic, a run of two or more Latin letters is upright (descriptive
//! subscripts such as `inf`, `max`), `-` is a true minus sign, and `_x`, `_{..}`, `^x`,
//! `^{..}` are sub- and superscripts (70 % size, as TeX's script style). Outside `$`
//! everything is upright and literal.

use std::sync::OnceLock;

use crate::draw::Seg;

/// Slant of the synthetic italic (x shift per unit height, about 11 degrees).
const ITALIC_SLANT: f64 = 0.2;
/// Size of sub- and superscripts relative to the text.
pub const SCRIPT_SCALE: f64 = 0.7;
/// Baseline drop of a subscript, in em of the text.
const SUB_SHIFT: f64 = 0.22;
/// Baseline rise of a superscript, in em of the text.
const SUP_SHIFT: f64 = 0.40;
/// Extra space after an italic letter followed by upright text (italic correction), in em.
const ITALIC_CORRECTION: f64 = 0.04;

static FACE: OnceLock<Option<ttf_parser::Face<'static>>> = OnceLock::new();

fn face() -> Option<&'static ttf_parser::Face<'static>> {
    FACE.get_or_init(|| ttf_parser::Face::parse(include_bytes!("../fonts/DejaVuSans.ttf"), 0).ok())
        .as_ref()
}

/// One glyph-run style.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    italic: bool,
    /// 0 normal, -1 subscript, +1 superscript.
    level: i8,
}

/// Parse the markup into (character, style) pairs.
fn parse(s: &str) -> Vec<(char, Run)> {
    let chars: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut math = false;
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '$' {
            math = !math;
            i += 1;
            continue;
        }
        if math && (c == '_' || c == '^') && i + 1 < chars.len() {
            let level = if c == '_' { -1 } else { 1 };
            let (body, next) = if chars[i + 1] == '{' {
                let end = chars[i + 2..]
                    .iter()
                    .position(|&x| x == '}')
                    .map_or(chars.len(), |k| i + 2 + k);
                (chars[i + 2..end].to_vec(), end + 1)
            } else {
                (vec![chars[i + 1]], i + 2)
            };
            push_math(&body, level, &mut out);
            i = next;
            continue;
        }
        if math {
            // Collect the maximal run up to the next markup character.
            let end = chars[i..]
                .iter()
                .position(|&x| x == '$' || x == '_' || x == '^')
                .map_or(chars.len(), |k| i + k);
            push_math(&chars[i..end], 0, &mut out);
            i = end;
            continue;
        }
        out.push((
            c,
            Run {
                italic: false,
                level: 0,
            },
        ));
        i += 1;
    }
    out
}

fn is_latin(c: char) -> bool {
    c.is_ascii_alphabetic()
}

fn is_greek(c: char) -> bool {
    ('\u{0370}'..='\u{03FF}').contains(&c)
}

fn push_math(body: &[char], level: i8, out: &mut Vec<(char, Run)>) {
    let mut k = 0;
    while k < body.len() {
        let c = body[k];
        if is_latin(c) {
            let end = body[k..]
                .iter()
                .position(|&x| !is_latin(x))
                .map_or(body.len(), |m| k + m);
            let italic = end - k == 1;
            for &x in &body[k..end] {
                out.push((x, Run { italic, level }));
            }
            k = end;
            continue;
        }
        let c = if c == '-' { '\u{2212}' } else { c };
        out.push((
            c,
            Run {
                italic: is_greek(c),
                level,
            },
        ));
        k += 1;
    }
}

/// The plain text of a label (markup removed), for search and accessibility.
pub fn plain(s: &str) -> String {
    parse(s).into_iter().map(|(c, _)| c).collect()
}

/// A laid-out label: its outline (y down, origin at the left end of the baseline) and size.
#[derive(Debug, Clone, Default)]
pub struct Shaped {
    /// The glyph outlines.
    pub segs: Vec<Seg>,
    /// Advance width.
    pub width: f64,
    /// Height above the baseline of capitals.
    pub ascent: f64,
    /// Depth below the baseline (positive).
    pub descent: f64,
}

struct Outline<'a> {
    segs: &'a mut Vec<Seg>,
    x0: f64,
    y0: f64,
    scale: f64,
    slant: f64,
}

impl Outline<'_> {
    fn p(&self, x: f32, y: f32) -> (f64, f64) {
        let (x, y) = (x as f64, y as f64);
        (
            self.x0 + (x + self.slant * y) * self.scale,
            self.y0 - y * self.scale,
        )
    }
}

impl ttf_parser::OutlineBuilder for Outline<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        let (a, b) = self.p(x, y);
        self.segs.push(Seg::M(a, b));
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let (a, b) = self.p(x, y);
        self.segs.push(Seg::L(a, b));
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (a, b) = self.p(x1, y1);
        let (c, d) = self.p(x, y);
        self.segs.push(Seg::Q(a, b, c, d));
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (a, b) = self.p(x1, y1);
        let (c, d) = self.p(x2, y2);
        let (e, f) = self.p(x, y);
        self.segs.push(Seg::C(a, b, c, d, e, f));
    }
    fn close(&mut self) {
        self.segs.push(Seg::Z);
    }
}

/// Set `s` (markup) at `size` points; the outline starts at (0, 0) on the baseline.
pub fn shape(s: &str, size: f64) -> Shaped {
    let Some(face) = face() else {
        return Shaped::default();
    };
    let upem = face.units_per_em() as f64;
    let mut segs = Vec::new();
    let mut x = 0.0;
    let mut prev: Option<Run> = None;
    let (mut top, mut bottom) = (0.72 * size, 0.0f64);
    for (c, run) in parse(s) {
        let sz = if run.level == 0 {
            size
        } else {
            SCRIPT_SCALE * size
        };
        let shift = match run.level {
            -1 => SUB_SHIFT * size,
            1 => -SUP_SHIFT * size,
            _ => 0.0,
        };
        if let Some(p) = prev {
            if p.italic && !run.italic && run.level == 0 {
                x += ITALIC_CORRECTION * size;
            }
        }
        let scale = sz / upem;
        let gid = face
            .glyph_index(c)
            .or_else(|| face.glyph_index('?'))
            .unwrap_or(ttf_parser::GlyphId(0));
        let mut b = Outline {
            segs: &mut segs,
            x0: x,
            y0: shift,
            scale,
            slant: if run.italic { ITALIC_SLANT } else { 0.0 },
        };
        face.outline_glyph(gid, &mut b);
        x += face.glyph_hor_advance(gid).unwrap_or(0) as f64 * scale;
        top = top.max(0.72 * sz - shift);
        bottom = bottom.max(0.22 * sz + shift);
        prev = Some(run);
    }
    Shaped {
        segs,
        width: x,
        ascent: top,
        descent: bottom,
    }
}

/// The advance width of `s` at `size` points.
pub fn width(s: &str, size: f64) -> f64 {
    shape(s, size).width
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_sets_scripts_italics_and_minus() {
        let v = parse("$φ_{inf} - S_r$ a-b");
        let s: String = v.iter().map(|x| x.0).collect();
        assert_eq!(s, "φinf \u{2212} Sr a-b");
        assert!(v[0].1.italic && v[0].1.level == 0);
        assert!(!v[1].1.italic && v[1].1.level == -1);
        let r = v.iter().find(|x| x.0 == 'r').expect("r");
        assert!(r.1.italic && r.1.level == -1);
        assert_eq!(plain("$ψ_A$"), "ψA");
    }

    #[test]
    fn shaping_gives_outlines_and_width() {
        let a = shape("ξ", 10.0);
        assert!(a.segs.len() > 4);
        assert!(a.width > 3.0 && a.width < 10.0);
        assert!(width("ab", 10.0) > width("a", 10.0));
    }
}
