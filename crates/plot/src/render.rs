//! Rendering a [`Scene`] with plotters: SVG (with each wave wrapped in an identifiable
//! group) and PNG (fonts from the bundled DejaVu Sans, no system libraries).

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::scene::{
    Anchor, ColorBar, Item, Key, Palette, Panel, Rgba, Scene, Shape, Stroke, WaveTag, COLORBAR_W,
    LEGEND_H, TITLE_H,
};
use crate::{Error, Result};

static FONT: Once = Once::new();

/// Register the bundled font as "sans-serif" (idempotent). PNG text fails at run time
/// with `FontUnavailable` without it.
pub fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TTF shipped with the crate; a failure here is a packaging bug.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../fonts/DejaVuSans.ttf"),
        );
    });
}

/// Marker colours of the pixels that open and close a wave group in the SVG.
const OPEN_MARK: RGBColor = RGBColor(254, 0, 1);
const CLOSE_MARK: RGBColor = RGBColor(254, 0, 2);

fn draw_err<E: std::fmt::Display>(e: E) -> Error {
    Error::Draw(e.to_string())
}

fn rgba(c: Rgba) -> RGBAColor {
    RGBAColor(c.r, c.g, c.b, c.a)
}

/// The SVG document of a scene. Every wave line is a
/// `<g class="segflux-wave" data-wave=".." data-kind="..">` group.
pub fn render_svg(scene: &Scene) -> Result<String> {
    register_font();
    let mut buf = String::new();
    let tags = {
        let root =
            SVGBackend::with_string(&mut buf, (scene.width, scene.height)).into_drawing_area();
        let tags = draw_scene(&root, scene, true)?;
        root.present().map_err(draw_err)?;
        tags
    };
    let open = format!(
        "fill=\"#{:02X}{:02X}{:02X}\"",
        OPEN_MARK.0, OPEN_MARK.1, OPEN_MARK.2
    );
    let close = format!(
        "fill=\"#{:02X}{:02X}{:02X}\"",
        CLOSE_MARK.0, CLOSE_MARK.1, CLOSE_MARK.2
    );
    let mut out = String::with_capacity(buf.len() + 64 * tags.len());
    let mut k = 0;
    for line in buf.lines() {
        if line.starts_with("<rect") && line.contains(&open) {
            let t = tags
                .get(k)
                .ok_or_else(|| Error::Draw("unbalanced wave markers".into()))?;
            out += &format!(
                "<g class=\"segflux-wave\" data-wave=\"{}\" data-kind=\"{}\">\n",
                t.name, t.kind
            );
            k += 1;
        } else if line.starts_with("<rect") && line.contains(&close) {
            out += "</g>\n";
        } else {
            out += line;
            out.push('\n');
        }
    }
    Ok(out)
}

/// Write `stem.svg` and `stem.png`; the paths written.
pub fn save(scene: &Scene, stem: &Path) -> Result<Vec<PathBuf>> {
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    if let Some(dir) = svg.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| Error::Io {
                path: dir.display().to_string(),
                message: e.to_string(),
            })?;
        }
    }
    let text = render_svg(scene)?;
    std::fs::write(&svg, text).map_err(|e| Error::Io {
        path: svg.display().to_string(),
        message: e.to_string(),
    })?;
    render_png(scene, &png)?;
    Ok(vec![svg, png])
}

/// Write the PNG of a scene.
pub fn render_png(scene: &Scene, path: &Path) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (scene.width, scene.height)).into_drawing_area();
    draw_scene(&root, scene, false)?;
    root.present().map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Tick labels: shortest decimal to 1e-6, and never "-0".
fn tick(v: &f64) -> String {
    let r = (v * 1e6).round() / 1e6 + 0.0;
    format!("{r}")
}

fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from(("sans-serif", size).into_font())
}

fn draw_scene<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    markers: bool,
) -> Result<Vec<WaveTag>> {
    root.fill(&WHITE).map_err(draw_err)?;
    root.draw(&Text::new(
        scene.title.clone(),
        (scene.width as i32 / 2, TITLE_H / 2),
        font(21).pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(draw_err)?;
    let mut tags = Vec::new();
    for p in &scene.panels {
        draw_panel(root, p, markers, &mut tags)?;
    }
    draw_legend(root, scene)?;
    if let Some(cb) = &scene.colorbar {
        draw_colorbar(root, scene, cb)?;
    }
    Ok(tags)
}

/// The affine map from a panel's data coordinates to figure pixels.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    px: (f64, f64),
    py: (f64, f64),
}

impl Frame {
    fn map(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.px.0 + (x - self.x.0) / (self.x.1 - self.x.0) * (self.px.1 - self.px.0),
            self.py.0 + (y - self.y.0) / (self.y.1 - self.y.0) * (self.py.1 - self.py.0),
        )
    }
    fn pix(&self, p: (f64, f64)) -> (i32, i32) {
        let (a, b) = self.map(p);
        (a.round() as i32, b.round() as i32)
    }
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &Panel,
    markers: bool,
    tags: &mut Vec<WaveTag>,
) -> Result<()> {
    let (l, t, w, h) = p.rect;
    let area = root.clone().shrink((l, t), (w, h));
    let (ts, ls, ds) = if p.small { (14, 12, 14) } else { (18, 15, 18) };
    let mut b = ChartBuilder::on(&area);
    b.caption(&p.title, font(ts))
        .margin(if p.small { 4 } else { 10 })
        .x_label_area_size(if p.small { 36 } else { 50 })
        .y_label_area_size(if p.small { 46 } else { 64 });
    if p.top.is_some() {
        b.margin_top(64);
    }
    let (x, y) = (p.x.range, p.y.range);
    let mut chart = b.build_cartesian_2d(x.0..x.1, y.0..y.1).map_err(draw_err)?;
    {
        let mut m = chart.configure_mesh();
        if !p.grid {
            m.disable_mesh();
        } else {
            m.light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(215, 215, 215));
        }
        m.x_desc(p.x.label.as_str())
            .y_desc(p.y.label.as_str())
            .label_style(font(ls))
            .axis_desc_style(font(ds))
            .x_labels(if p.small { 5 } else { 8 })
            .y_labels(if p.small { 5 } else { 7 })
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(draw_err)?;
    }
    let c0 = chart.backend_coord(&(x.0, y.0));
    let c1 = chart.backend_coord(&(x.1, y.1));
    let frame = Frame {
        x,
        y,
        px: (c0.0 as f64, c1.0 as f64),
        py: (c0.1 as f64, c1.1 as f64),
    };
    if let Some(top) = &p.top {
        // A secondary axis along the top showing a + b x (plotters would repeat the
        // primary labels in a top label area, so it is drawn here).
        let style = font(ls).pos(Pos::new(HPos::Center, VPos::Bottom));
        for k in 0..=5 {
            let v = x.0 + (x.1 - x.0) * k as f64 / 5.0;
            let (px, py) = frame.pix((v, y.1));
            root.draw(&PathElement::new(vec![(px, py), (px, py - 6)], BLACK))
                .map_err(draw_err)?;
            root.draw(&Text::new(
                tick(&(top.a + top.b * v)),
                (px, py - 9),
                style.clone(),
            ))
            .map_err(draw_err)?;
        }
        let (cx, cy) = frame.pix((0.5 * (x.0 + x.1), y.1));
        root.draw(&Text::new(
            top.label.clone(),
            (cx, cy - 32),
            font(ds).pos(Pos::new(HPos::Center, VPos::Bottom)),
        ))
        .map_err(draw_err)?;
    }
    for item in &p.items {
        draw_item(root, &frame, item, markers, tags)?;
    }
    // The frame on top of everything.
    let (a, b2) = (frame.pix((x.0, y.1)), frame.pix((x.1, y.0)));
    root.draw(&Rectangle::new(
        [a, b2],
        ShapeStyle::from(&BLACK).stroke_width(1),
    ))
    .map_err(draw_err)?;
    Ok(())
}

fn draw_item<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &Frame,
    item: &Item,
    markers: bool,
    tags: &mut Vec<WaveTag>,
) -> Result<()> {
    // Markers and labels outside the axes are not drawn (nothing spills out of a panel).
    let outside = |(x, y): (f64, f64)| {
        let tx = 1e-9 * (f.x.1 - f.x.0).abs();
        let ty = 1e-9 * (f.y.1 - f.y.0).abs();
        !(x >= f.x.0 - tx && x <= f.x.1 + tx && y >= f.y.0 - ty && y <= f.y.1 + ty)
    };
    match item {
        Item::Marker { at, .. } | Item::Text { at, .. } if outside(*at) => return Ok(()),
        _ => {}
    }
    match item {
        Item::Raster {
            nx,
            ny,
            values,
            palette,
        } => draw_raster(root, f, *nx, *ny, values, palette),
        Item::Line {
            points,
            stroke,
            wave,
        } => {
            let mark = markers && wave.is_some();
            let corner = f.pix((f.x.0, f.y.1));
            let corner = (corner.0 + 1, corner.1 + 1);
            if mark {
                root.draw_pixel(corner, &OPEN_MARK).map_err(draw_err)?;
                tags.push(wave.clone().expect("checked"));
            }
            for run in clip_polyline(points, f.x, f.y) {
                let pix: Vec<(f64, f64)> = run.iter().map(|&p| f.map(p)).collect();
                stroke_path(root, &pix, stroke)?;
            }
            if mark {
                root.draw_pixel(corner, &CLOSE_MARK).map_err(draw_err)?;
            }
            Ok(())
        }
        Item::Polygon { points, fill } => {
            let pix: Vec<(i32, i32)> = points.iter().map(|&p| f.pix(p)).collect();
            root.draw(&Polygon::new(pix, rgba(*fill).filled()))
                .map_err(draw_err)?;
            Ok(())
        }
        Item::Marker {
            at,
            shape,
            size,
            color,
        } => draw_marker(root, f.pix(*at), *shape, *size, *color),
        Item::Text {
            at,
            offset,
            text,
            size,
            anchor,
        } => {
            let p = f.pix(*at);
            let h = match anchor {
                Anchor::Left => HPos::Left,
                Anchor::Center => HPos::Center,
                Anchor::Right => HPos::Right,
            };
            let at = (p.0 + offset.0, p.1 + offset.1);
            let style = font(*size).pos(Pos::new(h, VPos::Center));
            // A white halo keeps labels readable over lines and fills.
            let halo = style.color(&WHITE);
            for d in [
                (-1, 0),
                (1, 0),
                (0, -1),
                (0, 1),
                (-1, -1),
                (1, 1),
                (-1, 1),
                (1, -1),
            ] {
                root.draw(&Text::new(
                    text.clone(),
                    (at.0 + d.0, at.1 + d.1),
                    halo.clone(),
                ))
                .map_err(draw_err)?;
            }
            root.draw(&Text::new(text.clone(), at, style))
                .map_err(draw_err)?;
            Ok(())
        }
    }
}

fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    shape: Shape,
    size: u32,
    color: Rgba,
) -> Result<()> {
    let c = rgba(color);
    match shape {
        Shape::Dot => root.draw(&Circle::new(p, size, c.filled())),
        Shape::Ring => {
            root.draw(&Circle::new(p, size, WHITE.filled()))
                .map_err(draw_err)?;
            root.draw(&Circle::new(p, size, c.stroke_width(2)))
        }
        Shape::Cross => root.draw(&Cross::new(p, size as i32, c.stroke_width(3))),
    }
    .map_err(draw_err)
}

/// Stroke a polyline in pixel coordinates with a dash pattern.
fn stroke_path<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pix: &[(f64, f64)],
    s: &Stroke,
) -> Result<()> {
    let style = rgba(s.color).stroke_width(s.width);
    for piece in dash_polyline(pix, &s.dash.pattern(s.width as f64)) {
        let pts: Vec<(i32, i32)> = piece
            .iter()
            .map(|&(a, b)| (a.round() as i32, b.round() as i32))
            .collect();
        if pts.len() >= 2 {
            root.draw(&PathElement::new(pts, style)).map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Split a polyline into its "on" pieces for a dash pattern (pixel lengths). An empty
/// pattern returns the polyline itself.
pub fn dash_polyline(pts: &[(f64, f64)], pattern: &[f64]) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() || pts.len() < 2 {
        return vec![pts.to_vec()];
    }
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = vec![pts[0]];
    let (mut k, mut left) = (0usize, pattern[0]);
    for seg in pts.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let mut pos = 0.0;
        while len - pos > left {
            pos += left;
            let t = pos / len;
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if k % 2 == 0 {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - pos;
        if k % 2 == 0 {
            cur.push(b);
        }
    }
    if k % 2 == 0 && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Clip a polyline to the rectangle `xr` x `yr` (Liang-Barsky per segment); x = +inf
/// stands for "far to the right". Returns the visible runs.
pub fn clip_polyline(pts: &[(f64, f64)], xr: (f64, f64), yr: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let far = xr.1 + 10.0 * (xr.1 - xr.0);
    let fix = |(x, y): (f64, f64)| (if x.is_finite() { x } else { far }, y);
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for seg in pts.windows(2) {
        let (a, b) = (fix(seg[0]), fix(seg[1]));
        match clip_segment(a, b, xr, yr) {
            Some((p, q, entered_inside, left_inside)) => {
                if cur.is_empty() || !entered_inside {
                    if cur.len() >= 2 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur = vec![p];
                }
                cur.push(q);
                if !left_inside {
                    runs.push(std::mem::take(&mut cur));
                }
            }
            None => {
                if cur.len() >= 2 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() >= 2 {
        runs.push(cur);
    }
    runs
}

/// The visible part of a segment; flags say whether its start and end were inside.
#[allow(clippy::type_complexity)]
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    xr: (f64, f64),
    yr: (f64, f64),
) -> Option<((f64, f64), (f64, f64), bool, bool)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - xr.0),
        (dx, xr.1 - a.0),
        (-dy, a.1 - yr.0),
        (dy, yr.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1), t0 <= 0.0, t1 >= 1.0))
}

/// The colour of a concentration band: a light yellow-green-blue scale (dark enough at
/// phi = 1 to tell from the paper, light enough for black lines on top everywhere).
pub fn concentration_color(phi: f64, levels: usize) -> Rgba {
    const STOPS: [(f64, [f64; 3]); 6] = [
        (0.0, [255.0, 255.0, 217.0]),
        (0.25, [199.0, 233.0, 180.0]),
        (0.5, [127.0, 205.0, 187.0]),
        (0.7, [65.0, 182.0, 196.0]),
        (0.85, [52.0, 140.0, 190.0]),
        (1.0, [72.0, 100.0, 178.0]),
    ];
    let n = levels.max(1);
    let band = ((phi * n as f64).floor() as i64).clamp(0, n as i64 - 1) as f64;
    let v = (band + 0.5) / n as f64;
    let i = STOPS
        .iter()
        .rposition(|s| s.0 <= v)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let t = (v - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + t * (b.1[k] - a.1[k])).round() as u8;
    Rgba::rgb(c(0), c(1), c(2))
}

fn cell_color(v: f64, palette: &Palette) -> Option<Rgba> {
    if !v.is_finite() {
        return None;
    }
    match palette {
        Palette::Concentration { levels } => Some(concentration_color(v, *levels)),
        Palette::Categories(c) => {
            let k = v.round();
            if k < 0.0 {
                None
            } else {
                c.get(k as usize).copied()
            }
        }
    }
}

fn draw_raster<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &Frame,
    nx: usize,
    ny: usize,
    values: &[f64],
    palette: &Palette,
) -> Result<()> {
    let dx = (f.x.1 - f.x.0) / nx as f64;
    let dy = (f.y.1 - f.y.0) / ny as f64;
    for j in 0..ny {
        let mut i = 0;
        while i < nx {
            let c = cell_color(values[j * nx + i], palette);
            let mut k = i + 1;
            while k < nx && cell_color(values[j * nx + k], palette) == c {
                k += 1;
            }
            if let Some(c) = c {
                let p = f.pix((f.x.0 + i as f64 * dx, f.y.0 + (j + 1) as f64 * dy));
                let q = f.pix((f.x.0 + k as f64 * dx, f.y.0 + j as f64 * dy));
                root.draw(&Rectangle::new([p, q], rgba(c).filled()))
                    .map_err(draw_err)?;
            }
            i = k;
        }
    }
    Ok(())
}

fn draw_key<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    key: &Key,
    x: i32,
    y: i32,
) -> Result<()> {
    match key {
        Key::Line(s) => stroke_path(
            root,
            &[(x as f64, y as f64), (x as f64 + 44.0, y as f64)],
            s,
        ),
        Key::Marker(shape, c) => draw_marker(root, (x + 22, y), *shape, 6, *c),
        Key::Swatch(c) => {
            let r = [(x + 4, y - 9), (x + 40, y + 9)];
            root.draw(&Rectangle::new(r, rgba(*c).filled()))
                .map_err(draw_err)?;
            root.draw(&Rectangle::new(r, RGBColor(120, 120, 120).stroke_width(1)))
                .map_err(draw_err)
        }
    }
}

fn draw_legend<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, scene: &Scene) -> Result<()> {
    if scene.legend.is_empty() {
        return Ok(());
    }
    let style = font(16).pos(Pos::new(HPos::Left, VPos::Center));
    let right = scene.width as i32 - 20;
    let rows: i32 = {
        // Lay out once to count rows.
        let mut x = 20;
        let mut rows = 1;
        for (_, label) in &scene.legend {
            let w = 56 + text_width(root, label)? + 26;
            if x + w > right && x > 20 {
                rows += 1;
                x = 20;
            }
            x += w;
        }
        rows
    };
    let mut y = scene.height as i32 - rows * (LEGEND_H - 14) - 4 + (LEGEND_H - 14) / 2;
    let mut x = 20;
    for (key, label) in &scene.legend {
        let w = 56 + text_width(root, label)? + 26;
        if x + w > right && x > 20 {
            y += LEGEND_H - 14;
            x = 20;
        }
        draw_key(root, key, x, y)?;
        root.draw(&Text::new(label.clone(), (x + 54, y), style.clone()))
            .map_err(draw_err)?;
        x += w;
    }
    Ok(())
}

fn text_width<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &str) -> Result<i32> {
    let (w, _) = root.estimate_text_size(s, &font(16)).map_err(draw_err)?;
    Ok(w as i32)
}

fn draw_colorbar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    cb: &ColorBar,
) -> Result<()> {
    let x0 = scene.width as i32 - COLORBAR_W + 24;
    let (top, bottom) = (TITLE_H + 70, scene.height as i32 - LEGEND_H - 90);
    let bw = 24;
    let span = (bottom - top).max(10) as f64;
    if let Palette::Concentration { levels } = cb.palette {
        for k in 0..levels {
            let v0 = k as f64 / levels as f64;
            let v1 = (k + 1) as f64 / levels as f64;
            let y1 = bottom - (v0 * span).round() as i32;
            let y0 = bottom - (v1 * span).round() as i32;
            root.draw(&Rectangle::new(
                [(x0, y0), (x0 + bw, y1)],
                rgba(concentration_color(0.5 * (v0 + v1), levels)).filled(),
            ))
            .map_err(draw_err)?;
        }
    }
    root.draw(&Rectangle::new(
        [(x0, top), (x0 + bw, bottom)],
        ShapeStyle::from(&BLACK).stroke_width(1),
    ))
    .map_err(draw_err)?;
    let style = font(15).pos(Pos::new(HPos::Left, VPos::Center));
    for k in 0..=5 {
        let v = k as f64 / 5.0;
        let y = bottom - (v * span).round() as i32;
        root.draw(&PathElement::new(
            vec![(x0 + bw, y), (x0 + bw + 5, y)],
            BLACK,
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            format!("{v:.1}"),
            (x0 + bw + 8, y),
            style.clone(),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&Text::new(
        cb.label.clone(),
        (x0 + bw / 2, top - 22),
        font(18).pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_cover_the_on_fraction() {
        let pieces = dash_polyline(&[(0.0, 0.0), (100.0, 0.0)], &[10.0, 10.0]);
        assert_eq!(pieces.len(), 5);
        let on: f64 = pieces.iter().map(|p| p.last().unwrap().0 - p[0].0).sum();
        assert!((on - 50.0).abs() < 1e-9);
    }

    #[test]
    fn clipping_keeps_the_inside_and_handles_infinity() {
        let runs = clip_polyline(&[(0.5, 0.5), (f64::INFINITY, 0.5)], (0.0, 1.0), (0.0, 1.0));
        assert_eq!(runs.len(), 1);
        assert!((runs[0][1].0 - 1.0).abs() < 1e-12);
        let runs = clip_polyline(&[(-1.0, 2.0), (-0.5, 3.0)], (0.0, 1.0), (0.0, 1.0));
        assert!(runs.is_empty());
    }
}
