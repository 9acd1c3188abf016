//! Draws `docs/boom-angle.png`: the boom shape of a case's `[[bodies]]` (a float and a
//! skirt) at skirt_angle = -30, 0 and +30 degrees, with the still-water level and the
//! direction the waves travel in (+x, from the paddle towards the beach).
//!
//! cargo run --release --example boom_angle -- docs/boom-angle.png

use oilsph_core::geometry::Solid;
use oilsph_core::math::Vector;
use oilsph_io::render::{frame, write_png, Field, FrameStyle};
use oilsph_io::state::ParticleState;

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/boom-angle.png".into());
    let (r, len, t, dx) = (0.3, 0.6, 0.05, 0.02);
    let mut state = ParticleState::default();
    let mut outlines: Vec<Vec<[f64; 2]>> = Vec::new();
    for (k, angle) in [-30.0f64, 0.0, 30.0].into_iter().enumerate() {
        let c = Vector::new(k as f64 * 1.6, 0.0);
        let a = angle.to_radians();
        let tip = c + Vector::new(a.sin(), -a.cos()) * (r + len);
        let boom = Solid::Union(vec![
            Solid::Circle {
                center: c,
                radius: r,
            },
            Solid::Plate {
                from: c,
                to: tip,
                thickness: t,
            },
        ]);
        for p in boom.boundary_points(dx, 3.0 * dx) {
            state.pos.push([p.x, p.y]);
            state.vel.push([0.0; 2]);
            state.rho.push(1000.0);
            state.press.push(0.0);
            state.phase.push(0);
            state.kind.push(1);
            state.body.push(k as i32);
        }
        for o in boom.outlines() {
            let mut pts: Vec<[f64; 2]> = o.iter().map(|p| [p.x, p.y]).collect();
            pts.push(pts[0]);
            outlines.push(pts);
        }
        // The vertical through the float's centre, and the angle's arc from it.
        outlines.push(vec![[c.x, c.y], [c.x, c.y - 1.05]]);
        let arc: Vec<[f64; 2]> = (0..=20)
            .map(|i| {
                let b = a * i as f64 / 20.0;
                [c.x + 0.75 * b.sin(), c.y - 0.75 * b.cos()]
            })
            .collect();
        outlines.push(arc);
    }
    // The still-water level and the waves' direction.
    outlines.push(vec![[-0.7, 0.0], [3.9, 0.0]]);
    outlines.push(vec![[2.6, 0.55], [3.6, 0.55]]);
    outlines.push(vec![[3.45, 0.62], [3.6, 0.55], [3.45, 0.48]]);
    let style = FrameStyle {
        width: 1200,
        field: Field::Phase,
        region: ([-0.8, -1.1], [4.0, 0.8]),
        dx,
        phases: Vec::new(),
        range: None,
    };
    let label = "skirt_angle = -30, 0, +30 degrees (left to right), from the downward vertical; + turns the tip to +x, where the waves go";
    let img = frame(&state, &outlines, label, &style).expect("the drawing");
    write_png(std::path::Path::new(&out), &img).expect("the PNG");
    println!("{out}");
}
