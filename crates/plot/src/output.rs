//! The three writers of a laid-out figure ([`Doc`]): SVG (physical size in mm with a
//! viewBox in points), PDF (one page of the same size, written with pdf-writer) and PNG
//! (anti-aliased with tiny-skia, the resolution recorded in its pHYs chunk). Each replays
//! the same display list, so the three show the same paths, dashes and outlined text.

use std::fmt::Write as _;

use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect as PdfRect, Ref};

use crate::draw::{Doc, Line, Prim, Seg};
use crate::scene::Rgba;
use crate::{Error, Result};

/// Millimetres per point.
const MM_PER_PT: f64 = 25.4 / 72.0;
/// Largest PNG side in pixels accepted (a 13 cm figure at 2400 dpi; beyond this a
/// request is more likely a typo than a wish).
pub const MAX_PNG_SIDE: f64 = 12_300.0;

/// A coordinate for the SVG: three decimals (1/1000 pt, far below any visible detail),
/// trailing zeros dropped.
fn num(v: f64) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn hex(c: Rgba) -> String {
    format!("#{:02x}{:02x}{:02x}", c.r, c.g, c.b)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn svg_d(segs: &[Seg]) -> String {
    let mut d = String::new();
    for s in segs {
        let _ = match *s {
            Seg::M(x, y) => write!(d, "M{} {}", num(x), num(y)),
            Seg::L(x, y) => write!(d, "L{} {}", num(x), num(y)),
            Seg::Q(a, b, x, y) => write!(d, "Q{} {} {} {}", num(a), num(b), num(x), num(y)),
            Seg::C(a, b, c, e, x, y) => write!(
                d,
                "C{} {} {} {} {} {}",
                num(a),
                num(b),
                num(c),
                num(e),
                num(x),
                num(y)
            ),
            Seg::Z => write!(d, "Z"),
        };
    }
    d
}

fn svg_stroke(l: &Line) -> String {
    let mut s = format!(
        " stroke=\"{}\" stroke-width=\"{}\"",
        hex(l.color),
        num(l.width)
    );
    if l.color.a < 1.0 {
        let _ = write!(s, " stroke-opacity=\"{}\"", num(l.color.a));
    }
    if !l.dash.is_empty() {
        let d: Vec<String> = l.dash.iter().map(|&v| num(v)).collect();
        let _ = write!(s, " stroke-dasharray=\"{}\"", d.join(" "));
    }
    if l.round {
        s += " stroke-linecap=\"round\" stroke-linejoin=\"round\"";
    }
    s
}

/// The SVG document.
pub fn svg(doc: &Doc) -> String {
    let mut o = String::with_capacity(1 << 16);
    let _ = writeln!(
        o,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{}mm\" height=\"{}mm\" viewBox=\"0 0 {} {}\">",
        num(doc.width * MM_PER_PT),
        num(doc.height * MM_PER_PT),
        num(doc.width),
        num(doc.height)
    );
    let mut clip_id = 0;
    for p in &doc.prims {
        match p {
            Prim::Path {
                segs,
                fill,
                stroke,
                under,
            } => {
                if let Some(u) = under {
                    // One element: the halo is its stroke, painted under the fill.
                    let _ = writeln!(
                        o,
                        "<path d=\"{}\" fill=\"{}\"{} paint-order=\"stroke\"/>",
                        svg_d(segs),
                        fill.map_or("none".into(), hex),
                        svg_stroke(u)
                    );
                    continue;
                }
                let mut a = String::new();
                match fill {
                    Some(c) => {
                        let _ = write!(a, " fill=\"{}\"", hex(*c));
                        if c.a < 1.0 {
                            let _ = write!(a, " fill-opacity=\"{}\"", num(c.a));
                        }
                    }
                    None => a += " fill=\"none\"",
                }
                if let Some(l) = stroke {
                    a += &svg_stroke(l);
                }
                let _ = writeln!(o, "<path d=\"{}\"{a}/>", svg_d(segs));
            }
            Prim::Clip(segs) => {
                clip_id += 1;
                let _ = writeln!(
                    o,
                    "<clipPath id=\"clip{clip_id}\"><path d=\"{}\"/></clipPath><g clip-path=\"url(#clip{clip_id})\">",
                    svg_d(segs)
                );
            }
            Prim::Unclip | Prim::End => o += "</g>\n",
            Prim::Begin { class, data } => {
                let mut a = format!("<g class=\"{}\"", escape(class));
                for (k, v) in data {
                    let _ = write!(a, " data-{}=\"{}\"", k, escape(v));
                }
                if class == "label" {
                    if let Some((_, t)) = data.iter().find(|(k, _)| k == "text") {
                        let _ = write!(a, " aria-label=\"{}\"", escape(t));
                    }
                }
                o += &a;
                o += ">\n";
            }
        }
    }
    o += "</svg>\n";
    o
}

fn pdf_path(c: &mut Content, segs: &[Seg]) {
    let mut cur = (0.0f64, 0.0f64);
    for s in segs {
        match *s {
            Seg::M(x, y) => {
                c.move_to(x as f32, y as f32);
                cur = (x, y);
            }
            Seg::L(x, y) => {
                c.line_to(x as f32, y as f32);
                cur = (x, y);
            }
            Seg::Q(a, b, x, y) => {
                // The cubic equal to the quadratic.
                let c1 = (
                    cur.0 + 2.0 / 3.0 * (a - cur.0),
                    cur.1 + 2.0 / 3.0 * (b - cur.1),
                );
                let c2 = (x + 2.0 / 3.0 * (a - x), y + 2.0 / 3.0 * (b - y));
                c.cubic_to(
                    c1.0 as f32,
                    c1.1 as f32,
                    c2.0 as f32,
                    c2.1 as f32,
                    x as f32,
                    y as f32,
                );
                cur = (x, y);
            }
            Seg::C(a, b, d, e, x, y) => {
                c.cubic_to(a as f32, b as f32, d as f32, e as f32, x as f32, y as f32);
                cur = (x, y);
            }
            Seg::Z => {
                c.close_path();
            }
        }
    }
}

fn rgb(c: Rgba) -> (f32, f32, f32) {
    (c.r as f32 / 255.0, c.g as f32 / 255.0, c.b as f32 / 255.0)
}

/// The PDF document: one page of the figure's size.
pub fn pdf(doc: &Doc) -> Vec<u8> {
    // Opacities used, each an ExtGState /GaN (fill and stroke alike).
    let mut alphas: Vec<f32> = Vec::new();
    let alpha_name = |a: f64, alphas: &mut Vec<f32>| -> Option<String> {
        if a >= 1.0 {
            return None;
        }
        let a = a as f32;
        let k = match alphas.iter().position(|&x| (x - a).abs() < 1e-4) {
            Some(k) => k,
            None => {
                alphas.push(a);
                alphas.len() - 1
            }
        };
        Some(format!("Ga{k}"))
    };
    let mut c = Content::new();
    // Points with y down, as the display list.
    c.transform([1.0, 0.0, 0.0, -1.0, 0.0, doc.height as f32]);
    let set_line = |c: &mut Content, l: &Line| {
        let (r, g, b) = rgb(l.color);
        c.set_stroke_rgb(r, g, b);
        c.set_line_width(l.width as f32);
        c.set_dash_pattern(l.dash.iter().map(|&v| v as f32), 0.0);
        if l.round {
            c.set_line_cap(pdf_writer::types::LineCapStyle::RoundCap);
            c.set_line_join(pdf_writer::types::LineJoinStyle::RoundJoin);
        } else {
            c.set_line_cap(pdf_writer::types::LineCapStyle::ButtCap);
            c.set_line_join(pdf_writer::types::LineJoinStyle::MiterJoin);
        }
    };
    for p in &doc.prims {
        match p {
            Prim::Path {
                segs,
                fill,
                stroke,
                under,
            } => {
                let lines = [under.as_ref(), None, stroke.as_ref()];
                for (k, l) in lines.iter().enumerate() {
                    if k == 1 {
                        if let Some(f) = fill {
                            c.save_state();
                            if let Some(n) = alpha_name(f.a, &mut alphas) {
                                c.set_parameters(Name(n.as_bytes()));
                            }
                            let (r, g, b) = rgb(*f);
                            c.set_fill_rgb(r, g, b);
                            pdf_path(&mut c, segs);
                            c.fill_nonzero();
                            c.restore_state();
                        }
                        continue;
                    }
                    if let Some(l) = l {
                        c.save_state();
                        if let Some(n) = alpha_name(l.color.a, &mut alphas) {
                            c.set_parameters(Name(n.as_bytes()));
                        }
                        set_line(&mut c, l);
                        pdf_path(&mut c, segs);
                        c.stroke();
                        c.restore_state();
                    }
                }
            }
            Prim::Clip(segs) => {
                c.save_state();
                pdf_path(&mut c, segs);
                c.clip_nonzero();
                c.end_path();
            }
            Prim::Unclip => {
                c.restore_state();
            }
            Prim::Begin { .. } | Prim::End => {}
        }
    }
    let data = c.finish();
    let compressed = miniz_oxide::deflate::compress_to_vec_zlib(&data, 6);
    let (catalog, tree, page, content) = (Ref::new(1), Ref::new(2), Ref::new(3), Ref::new(4));
    let mut pdf = Pdf::new();
    pdf.catalog(catalog).pages(tree);
    pdf.pages(tree).kids([page]).count(1);
    let gs: Vec<Ref> = (0..alphas.len()).map(|k| Ref::new(10 + k as i32)).collect();
    {
        let mut pg = pdf.page(page);
        pg.parent(tree)
            .media_box(PdfRect::new(0.0, 0.0, doc.width as f32, doc.height as f32))
            .contents(content);
        let mut res = pg.resources();
        let mut ext = res.ext_g_states();
        for (k, r) in gs.iter().enumerate() {
            let n = format!("Ga{k}");
            ext.pair(Name(n.as_bytes()), *r);
        }
        ext.finish();
        res.finish();
        pg.finish();
    }
    pdf.stream(content, &compressed).filter(Filter::FlateDecode);
    for (k, r) in gs.iter().enumerate() {
        pdf.ext_graphics(*r)
            .non_stroking_alpha(alphas[k])
            .stroking_alpha(alphas[k]);
    }
    pdf.finish()
}

fn skia_path(segs: &[Seg]) -> Option<tiny_skia::Path> {
    let mut b = tiny_skia::PathBuilder::new();
    for s in segs {
        match *s {
            Seg::M(x, y) => b.move_to(x as f32, y as f32),
            Seg::L(x, y) => b.line_to(x as f32, y as f32),
            Seg::Q(a, c, x, y) => b.quad_to(a as f32, c as f32, x as f32, y as f32),
            Seg::C(a, c, d, e, x, y) => {
                b.cubic_to(a as f32, c as f32, d as f32, e as f32, x as f32, y as f32)
            }
            Seg::Z => b.close(),
        }
    }
    b.finish()
}

fn skia_paint(c: Rgba) -> tiny_skia::Paint<'static> {
    let mut p = tiny_skia::Paint::default();
    p.set_color_rgba8(c.r, c.g, c.b, (c.a.clamp(0.0, 1.0) * 255.0).round() as u8);
    p.anti_alias = true;
    p
}

fn skia_stroke(l: &Line) -> tiny_skia::Stroke {
    tiny_skia::Stroke {
        width: l.width as f32,
        miter_limit: 4.0,
        line_cap: if l.round {
            tiny_skia::LineCap::Round
        } else {
            tiny_skia::LineCap::Butt
        },
        line_join: if l.round {
            tiny_skia::LineJoin::Round
        } else {
            tiny_skia::LineJoin::Miter
        },
        dash: if l.dash.is_empty() {
            None
        } else {
            tiny_skia::StrokeDash::new(l.dash.iter().map(|&v| v as f32).collect(), 0.0)
        },
    }
}

/// The PNG of a figure at `dpi` dots per inch, the resolution recorded in the file.
pub fn png(doc: &Doc, dpi: f64) -> Result<Vec<u8>> {
    let scale = dpi / 72.0;
    let (w, h) = ((doc.width * scale).ceil(), (doc.height * scale).ceil());
    if !(dpi.is_finite() && dpi > 0.0) || w > MAX_PNG_SIDE || h > MAX_PNG_SIDE {
        return Err(Error::Invalid(format!(
            "a PNG at {dpi} dpi would be {w} x {h} pixels; give a dpi in (0, {}] for this size",
            (MAX_PNG_SIDE / doc.width.max(doc.height) * 72.0).floor()
        )));
    }
    let (w, h) = (w.max(1.0) as u32, h.max(1.0) as u32);
    let mut pix = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| Error::Invalid(format!("cannot allocate a {w} x {h} image")))?;
    pix.fill(tiny_skia::Color::WHITE);
    let t = tiny_skia::Transform::from_scale(scale as f32, scale as f32);
    let mut masks: Vec<tiny_skia::Mask> = Vec::new();
    for p in &doc.prims {
        match p {
            Prim::Path {
                segs,
                fill,
                stroke,
                under,
            } => {
                let Some(path) = skia_path(segs) else {
                    continue;
                };
                let mask = masks.last();
                if let Some(u) = under {
                    pix.stroke_path(&path, &skia_paint(u.color), &skia_stroke(u), t, mask);
                }
                if let Some(f) = fill {
                    pix.fill_path(
                        &path,
                        &skia_paint(*f),
                        tiny_skia::FillRule::Winding,
                        t,
                        mask,
                    );
                }
                if let Some(l) = stroke {
                    pix.stroke_path(&path, &skia_paint(l.color), &skia_stroke(l), t, mask);
                }
            }
            Prim::Clip(segs) => {
                let mut m = match masks.last() {
                    Some(m) => m.clone(),
                    None => {
                        let mut m = tiny_skia::Mask::new(w, h)
                            .ok_or_else(|| Error::Invalid("cannot allocate a clip mask".into()))?;
                        m.data_mut().fill(255);
                        m
                    }
                };
                if let Some(path) = skia_path(segs) {
                    m.intersect_path(&path, tiny_skia::FillRule::Winding, true, t);
                } else {
                    m.data_mut().fill(0);
                }
                masks.push(m);
            }
            Prim::Unclip => {
                masks.pop();
            }
            Prim::Begin { .. } | Prim::End => {}
        }
    }
    // Opaque white ground, so the premultiplied pixels are the straight ones: keep RGB.
    let rgb: Vec<u8> = pix
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let mut buf = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut buf, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let ppm = (dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: ppm,
            yppu: ppm,
            unit: png::Unit::Meter,
        }));
        let mut wr = enc.write_header().map_err(|e| Error::Draw(e.to_string()))?;
        wr.write_image_data(&rgb)
            .map_err(|e| Error::Draw(e.to_string()))?;
    }
    Ok(buf)
}
