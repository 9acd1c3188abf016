//! Hydrostatic initial densities.
//!
//! P(y) = ∫_y^{top} ρ0(y') |g| dy' summed down each lattice column of fluid (so an oil layer
//! over water is handled), and ρ = ρ0 (1 + P/B)^{1/γ} from the Tait equation of each
//! particle's phase. A fluid particle carries the column above it plus half its own cell.
//! Where a solid body interrupts the column the missing cells count with the density of
//! the fluid below them, and where a body covers the column's top (the water under a
//! boom's float or skirt) the column starts from the still-water level, so the fluid
//! under and around a body starts at the pressure of its depth. A boundary particle
//! takes the pressure of its nearest fluid particle f within reach, P_f + ρ0_f |g| (y_f −
//! y), at least 0 (a wall above the water line starts at ρ0). Assumes gravity along −y;
//! with another direction the particles start at ρ0.
//!
//! P pressure (Pa), ρ0 reference density (kg/m³), g gravity (m/s²), y height (m).

use crate::case::Case;
use crate::math::{Real, Vector};
use crate::particles::Particles;

/// Sets hydrostatic densities of the first `n_fluid` (fluid) particles and of the
/// boundary particles after them. Returns a warning if the gravity direction prevents it.
///
/// Its temporary arrays are flat and sorted (no map of small vectors), so that setting up
/// does not need more memory than the run: about 32 bytes per fluid particle, freed on
/// return.
pub fn initialise(p: &mut Particles, case: &Case, n_fluid: usize) -> Option<String> {
    let params = &case.params;
    let g = params.gravity;
    if g == Vector::ZERO {
        return None;
    }
    let Some(g) = case.g_down() else {
        return Some("hydrostatic start skipped: gravity is not along -y".into());
    };
    let dx = params.dx;
    let covered = |q: Vector| case.solids.iter().any(|s| s.solid.distance(q) < 0.5 * dx);
    // Columns of fluid particles: (column, y, ρ0, index), each column sorted top to bottom
    // (a stable sort: particles at the same height keep their order).
    let mut by_column: Vec<(i64, Real, Real, u32)> = (0..n_fluid)
        .map(|i| {
            let ix = (p.pos[i].x / dx).floor() as i64;
            let rho0 = params.phases[p.phase[i] as usize].eos.rho0;
            (ix, p.pos[i].y, rho0, i as u32)
        })
        .collect();
    by_column.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)));
    for col in by_column.chunk_by(|a, b| a.0 == b.0) {
        let (_, y_top, rho_top, _) = col[0];
        let top = y_top + 0.5 * dx;
        let mut above = if top < case.still_level - 0.5 * dx
            && covered(Vector::new(p.pos[col[0].3 as usize].x, y_top + dx))
        {
            rho_top * (case.still_level - top)
        } else {
            0.0
        };
        let mut y_prev = y_top + dx;
        for &(_, y, rho0, i) in col {
            let i = i as usize;
            // A gap of whole cells between this particle and the one above: a body.
            let gap = ((y_prev - y) / dx - 1.0).round().max(0.0);
            above += gap * rho0 * dx;
            let pr = g * (above + 0.5 * rho0 * dx);
            above += rho0 * dx;
            let eos = &params.phases[p.phase[i] as usize].eos;
            p.rho[i] = eos.density(pr);
            y_prev = y;
        }
    }
    // Boundary particles: from the nearest fluid particle within reach.
    let layers = case.walls.iter().map(|w| w.layers).max().unwrap_or(1) as Real;
    let reach = (layers + 1.0) * dx + case.support();
    let cell = |q: Vector| ((q.x / dx).floor() as i64, (q.y / dx).floor() as i64);
    drop(by_column);
    // The fluid particles by cell of side dx: (cell, index), sorted.
    let mut grid: Vec<((i64, i64), u32)> =
        (0..n_fluid).map(|i| (cell(p.pos[i]), i as u32)).collect();
    grid.sort_unstable();
    let in_cell = |c: (i64, i64)| {
        let a = grid.partition_point(|e| e.0 < c);
        let b = a + grid[a..].partition_point(|e| e.0 == c);
        &grid[a..b]
    };
    let rings = (reach / dx).ceil() as i64;
    for i in n_fluid..p.len() {
        let pos = p.pos[i];
        let (cx, cy) = cell(pos);
        let mut best: Option<(Real, usize)> = None;
        for ox in -rings..=rings {
            for oy in -rings..=rings {
                for &(_, j) in in_cell((cx + ox, cy + oy)) {
                    let j = j as usize;
                    let d2 = p.pos[j].distance_squared(pos);
                    // Ties go to the lower index, so the result does not depend on the
                    // order the cells are visited in.
                    if best.is_none_or(|(b, k)| d2 < b || (d2 == b && j < k)) {
                        best = Some((d2, j));
                    }
                }
            }
        }
        let Some((d2, j)) = best else { continue };
        if d2 > reach * reach {
            continue;
        }
        let rho_f0 = params.phases[p.phase[j] as usize].eos.rho0;
        let p_f = params.phases[p.phase[j] as usize].eos.pressure(p.rho[j]);
        let pr = (p_f + rho_f0 * g * (p.pos[j].y - pos.y)).max(0.0);
        let eos = &params.phases[p.phase[i] as usize].eos;
        p.rho[i] = eos.density(pr).max(eos.rho0);
    }
    None
}
