//! Pictures of a run: PNG frames of the particles and an animated GIF.
//!
//! A frame shows every particle as a small square, `dx` wide on the picture's scale: fluid
//! coloured by its phase (water blue, oil brown, further phases from a palette), by its
//! pressure or by its speed (a blue–green–yellow colour map with its bar), boundary
//! particles grey, the bodies' outlines (from `run.json`) in black over them, a scale bar
//! of a round length in metres and the time. Particles are drawn boundary first, then the
//! phases in order, so that oil stays visible over water. GIFs are the frames in sequence,
//! each reduced to a 256-colour palette by the `gif` crate's NeuQuant quantiser.

use crate::atomic::write_atomic;
use crate::plot::{register_font, FAMILY};
use crate::state::ParticleState;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// What colours the fluid particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// The phase.
    Phase,
    /// The pressure (Pa).
    Pressure,
    /// The speed |v| (m/s).
    Speed,
}

impl Field {
    /// Parses `phase`, `pressure` or `speed`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "phase" => Some(Field::Phase),
            "pressure" => Some(Field::Pressure),
            "speed" => Some(Field::Speed),
            _ => None,
        }
    }

    /// The name used on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            Field::Phase => "phase",
            Field::Pressure => "pressure",
            Field::Speed => "speed",
        }
    }
}

/// How frames are drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameStyle {
    /// Picture width (pixels); the height follows from the region's aspect.
    pub width: u32,
    /// The colouring.
    pub field: Field,
    /// The region shown (m): lower and upper corners.
    pub region: ([f64; 2], [f64; 2]),
    /// Particle spacing (m): the size of a particle's square.
    pub dx: f64,
    /// Phase names, for the legend.
    pub phases: Vec<String>,
    /// Range of the colour map for pressure or speed (default: from the frame's fluid).
    pub range: Option<(f64, f64)>,
}

/// An RGB picture.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// Rows top to bottom, 3 bytes a pixel.
    pub rgb: Vec<u8>,
}

/// A picture that could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// Drawing the labels failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Encoding failed.
    #[error("{}: encoding failed: {message}", path.display())]
    Encode {
        /// Target file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// Writing the file failed.
    #[error("{}: cannot write: {error}", path.display())]
    Io {
        /// Target file.
        path: PathBuf,
        /// Cause.
        error: std::io::Error,
    },
}

const MARGIN: u32 = 16;
const TOP: u32 = 40;
const BOTTOM: u32 = 56;
const BOUNDARY: [u8; 3] = [120, 120, 120];
const PHASES: [[u8; 3]; 5] = [
    [70, 130, 200],
    [150, 70, 10],
    [0, 158, 115],
    [204, 121, 167],
    [230, 159, 0],
];

/// The region (m) that holds every particle of `state`, padded by 2% of its size.
pub fn bounding_region(state: &ParticleState) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &state.pos {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let pad = [0.02 * (hi[0] - lo[0]), 0.02 * (hi[1] - lo[1])];
    (
        [lo[0] - pad[0], lo[1] - pad[1]],
        [hi[0] + pad[0], hi[1] + pad[1]],
    )
}

/// A blue–green–yellow colour map (viridis-like), `f` in [0, 1].
fn colour_map(f: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = f * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let t = x - k as f64;
    let mut c = [0u8; 3];
    for d in 0..3 {
        c[d] = (STOPS[k][d] + t * (STOPS[k + 1][d] - STOPS[k][d])).round() as u8;
    }
    c
}

/// The value of `field` at particle `i`.
fn value(state: &ParticleState, field: Field, i: usize) -> f64 {
    match field {
        Field::Phase => state.phase[i] as f64,
        Field::Pressure => state.press[i],
        Field::Speed => (state.vel[i][0].powi(2) + state.vel[i][1].powi(2)).sqrt(),
    }
}

/// The colour-map range of `field` over the fluid particles of `state`.
pub fn field_range(state: &ParticleState, field: Field) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..state.len() {
        if state.is_fluid(i) {
            let v = value(state, field, i);
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if field == Field::Speed {
        lo = 0.0;
    }
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        (lo.min(0.0), lo.max(0.0) + 1.0)
    } else {
        (lo, hi)
    }
}

/// A round length (m) for a scale bar about a sixth of `span` (m): 1, 2 or 5 × 10ⁿ.
fn scale_length(span: f64) -> f64 {
    let target = span / 6.0;
    let p = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&l| l <= target)
        .unwrap_or(p)
}

/// Draws one frame of `state` with the bodies' `outlines` (m) and `label` (the case and
/// time) above it.
pub fn frame(
    state: &ParticleState,
    outlines: &[Vec<[f64; 2]>],
    label: &str,
    style: &FrameStyle,
) -> Result<Image, RenderError> {
    let (lo, hi) = style.region;
    let span = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
    let inner = style.width.saturating_sub(2 * MARGIN).max(16);
    let s = inner as f64 / span[0];
    let plot_h = ((span[1] * s).round() as u32).max(16);
    let (w, h) = (inner + 2 * MARGIN, plot_h + TOP + BOTTOM);
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    let to_px = |p: [f64; 2]| {
        (
            MARGIN as f64 + (p[0] - lo[0]) * s,
            (TOP + plot_h) as f64 - (p[1] - lo[1]) * s,
        )
    };
    // Squares a little wider than dx, so that a lattice leaves no gaps after rounding.
    let half = (0.55 * style.dx * s).max(1.0);
    let mut square = |p: [f64; 2], c: [u8; 3]| {
        let (x, y) = to_px(p);
        let (x0, x1) = ((x - half).floor() as i64, (x + half).ceil() as i64);
        let (y0, y1) = ((y - half).floor() as i64, (y + half).ceil() as i64);
        for py in y0.max(TOP as i64)..y1.min((TOP + plot_h) as i64) {
            for px in x0.max(MARGIN as i64)..x1.min((MARGIN + inner) as i64) {
                let k = ((py as u32 * w + px as u32) * 3) as usize;
                rgb[k..k + 3].copy_from_slice(&c);
            }
        }
    };
    let range = style
        .range
        .unwrap_or_else(|| field_range(state, style.field));
    // Boundary first, then each phase in order.
    for i in (0..state.len()).filter(|&i| !state.is_fluid(i)) {
        square(state.pos[i], BOUNDARY);
    }
    let n_phases = state
        .phase
        .iter()
        .copied()
        .max()
        .map_or(0, |m| m as usize + 1);
    for ph in 0..n_phases {
        for i in (0..state.len()).filter(|&i| state.is_fluid(i) && state.phase[i] as usize == ph) {
            let c = match style.field {
                Field::Phase => PHASES[ph % PHASES.len()],
                f => colour_map((value(state, f, i) - range.0) / (range.1 - range.0)),
            };
            square(state.pos[i], c);
        }
    }
    register_font();
    let err = |e: &dyn std::fmt::Display| RenderError::Draw(e.to_string());
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        for o in outlines {
            let pts: Vec<(i32, i32)> = o
                .iter()
                .map(|p| {
                    let (x, y) = to_px(*p);
                    (x.round() as i32, y.round() as i32)
                })
                .collect();
            root.draw(&PathElement::new(pts, BLACK.stroke_width(1)))
                .map_err(|e| err(&e))?;
        }
        root.draw(&Rectangle::new(
            [
                (MARGIN as i32, TOP as i32),
                ((MARGIN + inner) as i32, (TOP + plot_h) as i32),
            ],
            RGBColor(200, 200, 200).stroke_width(1),
        ))
        .map_err(|e| err(&e))?;
        let text = |t: String, x: i32, y: i32, size: u32, hpos: HPos| {
            Text::new(
                t,
                (x, y),
                (FAMILY, size)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(hpos, VPos::Center)),
            )
        };
        root.draw(&text(
            label.to_string(),
            MARGIN as i32,
            (TOP / 2) as i32,
            20,
            HPos::Left,
        ))
        .map_err(|e| err(&e))?;
        // Scale bar, bottom left.
        let len = scale_length(span[0]);
        let y = (TOP + plot_h + BOTTOM / 2) as i32;
        let x0 = MARGIN as i32;
        let x1 = x0 + (len * s).round() as i32;
        root.draw(&Rectangle::new([(x0, y - 3), (x1, y + 3)], BLACK.filled()))
            .map_err(|e| err(&e))?;
        root.draw(&text(format!("{len} m"), x1 + 8, y, 16, HPos::Left))
            .map_err(|e| err(&e))?;
        // Legend or colour bar, bottom right.
        let right = (MARGIN + inner) as i32;
        match style.field {
            Field::Phase => {
                let mut x = right;
                let mut items: Vec<(String, [u8; 3])> = style
                    .phases
                    .iter()
                    .enumerate()
                    .map(|(k, n)| (n.clone(), PHASES[k % PHASES.len()]))
                    .collect();
                items.push(("bodies".into(), BOUNDARY));
                for (name, c) in items.iter().rev() {
                    let tw = 9 * name.len() as i32 + 8;
                    x -= tw;
                    root.draw(&text(name.clone(), x, y, 16, HPos::Left))
                        .map_err(|e| err(&e))?;
                    x -= 18;
                    root.draw(&Rectangle::new(
                        [(x, y - 6), (x + 12, y + 6)],
                        RGBColor(c[0], c[1], c[2]).filled(),
                    ))
                    .map_err(|e| err(&e))?;
                    x -= 16;
                }
            }
            f => {
                let unit = if f == Field::Pressure { "Pa" } else { "m/s" };
                let bar_w = 200;
                let bx1 = right - 110;
                let bx0 = bx1 - bar_w;
                for k in 0..bar_w {
                    let c = colour_map(k as f64 / (bar_w - 1) as f64);
                    root.draw(&Rectangle::new(
                        [(bx0 + k, y - 7), (bx0 + k + 1, y + 7)],
                        RGBColor(c[0], c[1], c[2]).filled(),
                    ))
                    .map_err(|e| err(&e))?;
                }
                root.draw(&text(
                    format!("{:.3}", range.0),
                    bx0 - 6,
                    y,
                    15,
                    HPos::Right,
                ))
                .map_err(|e| err(&e))?;
                root.draw(&text(
                    format!("{:.3} {unit}", range.1),
                    bx1 + 6,
                    y,
                    15,
                    HPos::Left,
                ))
                .map_err(|e| err(&e))?;
            }
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(Image {
        width: w,
        height: h,
        rgb,
    })
}

/// Writes `image` as a PNG file, atomically.
pub fn write_png(path: &Path, image: &Image) -> Result<(), RenderError> {
    let mut out = Vec::new();
    {
        let enc_err = |e: png::EncodingError| RenderError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(enc_err)?;
        writer.write_image_data(&image.rgb).map_err(enc_err)?;
        writer.finish().map_err(enc_err)?;
    }
    write_atomic(path, &out).map_err(|error| RenderError::Io {
        path: path.to_path_buf(),
        error,
    })
}

/// Writes `frames` (all of one size) as an animated GIF that loops, `delay` hundredths of
/// a second per frame.
pub fn write_gif(path: &Path, frames: &[Image], delay: u16) -> Result<(), RenderError> {
    let enc = |message: String| RenderError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let Some(first) = frames.first() else {
        return Err(enc("no frame to write".into()));
    };
    let (w, h) = (first.width, first.height);
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(enc(format!("{w} x {h} pixels is too large for a GIF")));
    }
    let mut out = Vec::new();
    {
        let mut e =
            gif::Encoder::new(&mut out, w as u16, h as u16, &[]).map_err(|x| enc(x.to_string()))?;
        e.set_repeat(gif::Repeat::Infinite)
            .map_err(|x| enc(x.to_string()))?;
        for f in frames {
            if (f.width, f.height) != (w, h) {
                return Err(enc("the frames differ in size".into()));
            }
            let mut fr = gif::Frame::from_rgb_speed(w as u16, h as u16, &f.rgb, 10);
            fr.delay = delay;
            e.write_frame(&fr).map_err(|x| enc(x.to_string()))?;
        }
    }
    write_atomic(path, &out).map_err(|error| RenderError::Io {
        path: path.to_path_buf(),
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> ParticleState {
        let mut s = ParticleState::default();
        for i in 0..40 {
            for j in 0..10 {
                let (x, y) = (0.05 + 0.1 * i as f64, 0.05 + 0.1 * j as f64);
                s.pos.push([x, y]);
                s.vel.push([x, 0.0]);
                s.rho.push(1000.0);
                s.press.push(1000.0 * 9.81 * (1.0 - y));
                s.phase.push(if i == 20 && j == 9 { 1 } else { 0 });
                s.kind.push(0);
                s.body.push(-1);
            }
        }
        for i in 0..40 {
            s.pos.push([0.05 + 0.1 * i as f64, -0.05]);
            s.vel.push([0.0; 2]);
            s.rho.push(1000.0);
            s.press.push(0.0);
            s.phase.push(0);
            s.kind.push(1);
            s.body.push(0);
        }
        s
    }

    fn pixel(img: &Image, p: [f64; 2], style: &FrameStyle) -> [u8; 3] {
        let (lo, _) = style.region;
        let s = (img.width - 2 * MARGIN) as f64 / (style.region.1[0] - lo[0]);
        let x = (MARGIN as f64 + (p[0] - lo[0]) * s) as u32;
        let y = (img.height - BOTTOM) as f64 - (p[1] - lo[1]) * s;
        let k = ((y as u32 * img.width + x) * 3) as usize;
        [img.rgb[k], img.rgb[k + 1], img.rgb[k + 2]]
    }

    #[test]
    fn particles_land_where_they_are_in_their_colours() {
        let st = state();
        let style = FrameStyle {
            width: 800,
            field: Field::Phase,
            region: bounding_region(&st),
            dx: 0.1,
            phases: vec!["water".into(), "oil".into()],
            range: None,
        };
        let img = frame(&st, &[], "t = 1.00 s", &style).unwrap();
        assert_eq!(img.width, 800);
        assert_eq!(pixel(&img, [0.35, 0.55], &style), PHASES[0]);
        assert_eq!(pixel(&img, [2.05, 0.95], &style), PHASES[1]);
        assert_eq!(pixel(&img, [1.05, -0.05], &style), BOUNDARY);
        // The aspect is kept: particles over 3.9 m by 1.0 m (both padded by 4%), 768 px
        // across.
        let want = (1.0 / 3.9 * 768.0) as i64;
        assert!(((img.height - TOP - BOTTOM) as i64 - want).abs() <= 2);
        // Speed: the colour map runs from the slow left to the fast right.
        let speed = FrameStyle {
            field: Field::Speed,
            ..style.clone()
        };
        let img = frame(&st, &[], "t", &speed).unwrap();
        assert_eq!(pixel(&img, [0.05, 0.45], &speed), colour_map(0.05 / 3.95));
        assert_eq!(pixel(&img, [3.95, 0.45], &speed), colour_map(1.0));
    }

    #[test]
    fn gif_and_png_files_are_written() {
        let st = state();
        let style = FrameStyle {
            width: 300,
            field: Field::Pressure,
            region: bounding_region(&st),
            dx: 0.1,
            phases: vec!["water".into()],
            range: None,
        };
        let dir = std::env::temp_dir().join(format!("oilsph_render_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let img = frame(&st, &[vec![[0.0, 0.0], [4.0, 0.0]]], "t", &style).unwrap();
        write_png(&dir.join("a.png"), &img).unwrap();
        write_gif(&dir.join("a.gif"), &[img.clone(), img], 10).unwrap();
        let png = std::fs::read(dir.join("a.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let gif = std::fs::read(dir.join("a.gif")).unwrap();
        assert_eq!(&gif[..6], b"GIF89a");
        assert!(scale_length(27.0) == 2.0 && scale_length(0.9) == 0.1);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
