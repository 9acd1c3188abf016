//! Hydrostatic initial densities.
//!
//! P(y) = ∫_y^{top} ρ0(y') |g| dy' summed down each lattice column of fluid (so an oil layer
//! over water is handled), and ρ = ρ0 (1 + P/B)^{1/γ} from the Tait equation of each
//! particle's phase. A fluid particle carries the column above it plus half its own cell;
//! a wall particle takes the pressure of the nearest fluid column within 2h, extended
//! below the column's lowest cell with the density of its lowest fluid. Assumes gravity
//! along −y; with another direction the particles start at ρ0.
//!
//! P pressure (Pa), ρ0 reference density (kg/m³), g gravity (m/s²), y height (m).

use crate::math::{Real, Vector};
use crate::particles::Particles;
use crate::physics::SphParams;
use std::collections::BTreeMap;

/// Sets hydrostatic densities of the first `n_fluid` (fluid) particles and of the walls.
/// Returns a warning if the gravity direction prevents it.
pub fn initialise(p: &mut Particles, params: &SphParams, n_fluid: usize) -> Option<String> {
    let g = params.gravity;
    if g == Vector::ZERO {
        return None;
    }
    if g.x != 0.0 || g.y > 0.0 {
        return Some("hydrostatic start skipped: gravity is not along -y".into());
    }
    let g = -g.y;
    let dx = params.dx;
    // Columns of fluid particles: (y, ρ0), sorted top to bottom.
    let mut columns: BTreeMap<i64, Vec<(Real, Real, usize)>> = BTreeMap::new();
    for i in 0..n_fluid {
        let ix = (p.pos[i].x / dx).floor() as i64;
        let rho0 = params.phases[p.phase[i] as usize].eos.rho0;
        columns.entry(ix).or_default().push((p.pos[i].y, rho0, i));
    }
    for col in columns.values_mut() {
        col.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut above = 0.0;
        for &(_, rho0, i) in col.iter() {
            let pr = g * (above + 0.5 * rho0 * dx);
            above += rho0 * dx;
            let eos = &params.phases[p.phase[i] as usize].eos;
            p.rho[i] = eos.density(pr);
        }
    }
    let reach = (2.0 * params.h / dx).ceil() as i64 + 1;
    for i in n_fluid..p.len() {
        let pos = p.pos[i];
        let ix = (pos.x / dx).floor() as i64;
        let mut best: Option<&Vec<(Real, Real, usize)>> = None;
        for d in 0..=reach {
            if let Some(c) = columns.get(&(ix - d)).or_else(|| columns.get(&(ix + d))) {
                best = Some(c);
                break;
            }
        }
        let Some(col) = best else { continue };
        let mut mass_above = 0.0;
        let mut lowest: Option<(Real, Real)> = None;
        for &(y, rho0, _) in col {
            if y > pos.y {
                mass_above += rho0 * dx;
                lowest = Some((y, rho0));
            }
        }
        let Some((y_low, rho_low)) = lowest else {
            continue;
        };
        let extra = ((y_low - 0.5 * dx) - pos.y).max(0.0) * rho_low;
        let pr = g * (mass_above + extra);
        let eos = &params.phases[p.phase[i] as usize].eos;
        p.rho[i] = eos.density(pr).max(eos.rho0);
    }
    None
}
