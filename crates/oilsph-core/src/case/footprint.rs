//! What a case will hold in memory, estimated from its geometry before anything is
//! allocated: the particles (fluid on the lattice, wall layers, solid bodies), the cells of
//! the neighbour grid over the domain, and the gauges.
//!
//! The counts are upper bounds computed in floating point (so that an absurd case cannot
//! overflow them): a fluid region holds about its area over dx² lattice points (overlapping
//! regions are counted twice), a wall about its length over dx per layer plus the corners, a
//! solid body at most its bounding box, one dx larger on every side, over dx². The bytes are
//! these counts times the costs below, measured with `oilsph bench` (208–275 bytes per
//! particle from 10⁵ to 10⁷ particles over the dam break, the Hysing bubble, a wave flume
//! with the Antuono gradients and Adami walls and the oil beach with a boom,
//! `docs/performance.md`) and rounded up for the output buffers; the executable's share,
//! which dominates below 10⁵ particles, is in the fixed bytes.
//!
//! [`Case::resolve`] refuses what no machine could hold ([`Footprint::check_limits`]: more
//! particles or cells than the 32-bit indices address); the I/O layer compares
//! [`Footprint::bytes`] with the memory the machine has free ([`Footprint::check_memory`])
//! before the particles are built.

use super::resolve::{Case, CaseError, RegionShape};
use crate::geometry::segments;
use crate::math::Real;

/// Bytes per particle (B): state, integrator copies, neighbour-sort buffers and scratch.
pub const BYTES_PER_PARTICLE: u64 = 400;
/// Bytes per cell of the neighbour grid (B): its `u32` start index.
pub const BYTES_PER_CELL: u64 = 4;
/// Bytes per gauge (B): its position, name and the samples buffered between outputs.
pub const BYTES_PER_GAUGE: u64 = 256;
/// Bytes that do not depend on the case (B): the program, thread stacks, fixed buffers.
pub const FIXED_BYTES: u64 = 32 << 20;
/// At most this many particles (the particle ids and neighbour indices are `u32`).
pub const MAX_PARTICLES: Real = u32::MAX as Real;
/// At most this many neighbour cells (the grid's indices are `u32`).
pub const MAX_CELLS: Real = u32::MAX as Real;
/// At most this many lattice points scanned for the fluid regions.
pub const MAX_LATTICE_POINTS: Real = 2e8;

/// The estimated size of a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// Fluid particles (at most).
    pub fluid: Real,
    /// Boundary particles of walls and solid bodies (at most).
    pub boundary: Real,
    /// Lattice points scanned to fill the fluid regions (their bounding box over dx²).
    pub lattice_points: Real,
    /// Cells of the neighbour grid.
    pub cells: Real,
    /// Gauges.
    pub gauges: Real,
    /// The particle spacing (m), for the messages.
    pub dx: Real,
}

impl Footprint {
    /// Fluid and boundary particles.
    pub fn particles(&self) -> Real {
        self.fluid + self.boundary
    }

    /// The memory the run will need (B), saturating.
    pub fn bytes(&self) -> u64 {
        let b = self.particles() * BYTES_PER_PARTICLE as Real
            + self.cells * BYTES_PER_CELL as Real
            + self.gauges * BYTES_PER_GAUGE as Real
            + FIXED_BYTES as Real;
        if b >= u64::MAX as Real {
            u64::MAX
        } else {
            b as u64
        }
    }

    /// One line for `oilsph check`.
    pub fn summary(&self) -> String {
        format!(
            "memory: about {} ({} particles: {} fluid, {} boundary; {} neighbour cells)",
            human_bytes(self.bytes()),
            count(self.particles()),
            count(self.fluid),
            count(self.boundary),
            count(self.cells),
        )
    }

    /// Refuses a case that no machine could run: more particles or cells than the indices
    /// address, or a lattice too large to scan.
    pub fn check_limits(&self) -> Result<(), CaseError> {
        if !at_most(self.lattice_points, MAX_LATTICE_POINTS) {
            return Err(CaseError::new(
                "resolution.dx",
                format!(
                    "dx = {} m gives {} lattice points over the fluid regions' bounding box, at most {} are supported",
                    self.dx,
                    count(self.lattice_points),
                    count(MAX_LATTICE_POINTS)
                ),
                "use a larger dx or smaller fluid regions",
            ));
        }
        if !at_most(self.particles(), MAX_PARTICLES) {
            return Err(CaseError::new(
                "resolution.dx",
                format!(
                    "dx = {} m gives about {} particles, at most {} are supported",
                    self.dx,
                    count(self.particles()),
                    count(MAX_PARTICLES)
                ),
                "use a larger dx, or shorter walls and smaller bodies",
            ));
        }
        if !at_most(self.cells, MAX_CELLS) {
            return Err(CaseError::new(
                "domain",
                format!(
                    "the domain holds {} neighbour cells of the kernel support at dx = {} m, at most {} are supported",
                    count(self.cells),
                    self.dx,
                    count(MAX_CELLS)
                ),
                "shrink [domain] to a few dx around the walls, or use a larger dx",
            ));
        }
        Ok(())
    }

    /// Refuses a case whose estimate exceeds `available` bytes (the memory the machine has
    /// free, or a limit the user set, which `source` names: "free on this machine"). The
    /// message gives both and the way out.
    pub fn check_memory(&self, available: u64, source: &str) -> Result<(), CaseError> {
        let need = self.bytes();
        if need <= available {
            return Ok(());
        }
        let cells_bytes = self.cells * BYTES_PER_CELL as Real;
        let particle_bytes = self.particles() * BYTES_PER_PARTICLE as Real;
        let (field, fix) = if cells_bytes > particle_bytes {
            (
                "domain",
                "shrink [domain] to a few dx around the walls".to_string(),
            )
        } else {
            // Particles scale as 1/dx² in 2D.
            let factor = ((need as Real) / (available.max(1) as Real)).sqrt();
            (
                "resolution.dx",
                format!(
                    "use a larger dx (about {:.3e} m or more fits: {factor:.2} times this one), a smaller domain, or a machine with more memory",
                    self.dx * factor * 1.05
                ),
            )
        };
        Err(CaseError::new(
            field,
            format!(
                "the run needs about {} ({} particles, {} neighbour cells) but only {} {source}",
                human_bytes(need),
                count(self.particles()),
                count(self.cells),
                human_bytes(available)
            ),
            fix,
        ))
    }
}

impl Case {
    /// The estimated size of the run, from the geometry alone (nothing is allocated).
    pub fn footprint(&self) -> Footprint {
        let dx = self.dx;
        let cell_area = dx * dx;
        let mut fluid = 0.0;
        let (mut lo, mut hi) = (
            crate::math::Vector::splat(Real::INFINITY),
            crate::math::Vector::splat(Real::NEG_INFINITY),
        );
        for r in &self.regions {
            fluid += region_area(&r.shape) / cell_area;
            let (a, b) = r.shape.bounds();
            lo = lo.min(a);
            hi = hi.max(b);
        }
        let lattice_points = if self.regions.is_empty() {
            0.0
        } else {
            ((hi.x - lo.x) / dx + 3.0) * ((hi.y - lo.y) / dx + 3.0)
        };
        let mut boundary = 0.0;
        for w in &self.walls {
            let length: Real = segments(&w.points, w.closed)
                .iter()
                .map(|(a, b)| a.distance(*b))
                .sum();
            let layers = w.layers as Real;
            // Each segment's rows, plus the fan of particles around each vertex.
            boundary += layers * (length / dx + 2.0 * w.points.len() as Real)
                + 4.0 * layers * layers * w.points.len() as Real;
        }
        for s in &self.solids {
            let (a, b) = s.solid.bounds();
            boundary += ((b.x - a.x) / dx + 3.0) * ((b.y - a.y) / dx + 3.0);
        }
        let support = self.support();
        let cells = (0..crate::math::DIM)
            .map(|d| {
                ((self.domain_max[d] - self.domain_min[d]) / support)
                    .ceil()
                    .max(1.0)
            })
            .product::<Real>();
        let gauges = self.gauges.as_ref().map_or(0.0, |g| g.x.len() as Real);
        Footprint {
            fluid,
            boundary,
            lattice_points,
            cells,
            gauges,
            dx,
        }
    }
}

/// `x ≤ limit`, false for NaN.
fn at_most(x: Real, limit: Real) -> bool {
    x <= limit
}

/// The area of a fluid region (m²).
fn region_area(shape: &RegionShape) -> Real {
    match shape {
        RegionShape::Rectangle(a, b) => ((b.x - a.x) * (b.y - a.y)).abs(),
        RegionShape::Circle(_, r) => std::f64::consts::PI * r * r,
        RegionShape::Polygon(pts) => {
            let n = pts.len();
            let twice: Real = (0..n)
                .map(|i| {
                    let (p, q) = (pts[i], pts[(i + 1) % n]);
                    p.x * q.y - q.x * p.y
                })
                .sum();
            0.5 * twice.abs()
        }
    }
}

/// `n` rounded, with thousands separators (e.g. 1,234,567), or in scientific notation when
/// huge.
fn count(n: Real) -> String {
    if !n.is_finite() || n >= 1e15 {
        return format!("{n:.2e}");
    }
    let s = format!("{:.0}", n.max(0.0));
    let mut out = String::new();
    for (k, c) in s.chars().enumerate() {
        if k > 0 && (s.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Bytes in KiB, MiB, GiB or TiB.
pub fn human_bytes(b: u64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut v = b as Real;
    let mut k = 0;
    while v >= 1024.0 && k + 1 < units.len() {
        v /= 1024.0;
        k += 1;
    }
    if k == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", units[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::CaseSpec;

    fn case(toml_text: &str) -> Case {
        let spec: CaseSpec = toml::from_str(toml_text).unwrap();
        Case::resolve(&spec).unwrap()
    }

    const TANK: &str = r#"
        [domain]
        min = [-0.1, -0.1]
        max = [1.1, 0.9]
        [resolution]
        dx = 0.01
        [[phases]]
        name = "water"
        rho0 = 1000.0
        c0 = 44.3
        [[fluid]]
        shape = "rectangle"
        phase = "water"
        min = [0.0, 0.0]
        max = [1.0, 0.5]
        [[walls]]
        points = [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
        layers = 2
        [time]
        end = 1.0
    "#;

    /// The particles are reserved once from the footprint and the room beyond them given
    /// back: no array holds more than it needs (doubling would leave up to twice).
    #[test]
    fn setup_leaves_no_spare_room_in_the_particle_arrays() {
        let setup = crate::setup::build(&case(TANK)).unwrap();
        let p = &setup.particles;
        let n = p.len();
        assert!(n > 1000);
        for (name, cap) in [
            ("pos", p.pos.capacity()),
            ("vel", p.vel.capacity()),
            ("rho", p.rho.capacity()),
            ("home", p.home.capacity()),
            ("id", p.id.capacity()),
            ("rho_n", p.rho_n.capacity()),
        ] {
            assert_eq!(cap, n, "{name}: capacity {cap} for {n} particles");
        }
    }

    #[test]
    fn the_estimate_bounds_what_setup_builds() {
        let c = case(TANK);
        let f = c.footprint();
        let setup = crate::setup::build(&c).unwrap();
        let n_fluid = setup
            .particles
            .kind
            .iter()
            .filter(|k| **k == crate::particles::Kind::Fluid)
            .count();
        let n_bound = setup.particles.len() - n_fluid;
        // At most, and not wildly more (a useless bound would refuse runnable cases).
        assert!(
            f.fluid >= n_fluid as Real && f.fluid < 1.1 * n_fluid as Real,
            "{f:?} vs {n_fluid}"
        );
        assert!(
            f.boundary >= n_bound as Real && f.boundary < 1.5 * n_bound as Real,
            "{f:?} vs {n_bound}"
        );
        assert_eq!(
            f.cells,
            (1.2 / c.support()).ceil() * (1.0 / c.support()).ceil()
        );
    }

    #[test]
    fn memory_check_refuses_above_the_available_memory_and_names_the_fix() {
        let f = case(TANK).footprint();
        assert!(f.check_memory(f.bytes(), "free").is_ok());
        let e = f.check_memory(f.bytes() / 4, "free").unwrap_err();
        assert_eq!(e.field, "resolution.dx");
        assert!(
            e.message.contains("free") && e.fix.contains("larger dx"),
            "{e}"
        );
        // Four times too much memory: dx about twice as large fits.
        assert!(e.fix.contains("2.00 times"), "{e}");
    }

    #[test]
    fn a_huge_domain_is_refused_for_its_cells() {
        let spec: CaseSpec =
            toml::from_str(&TANK.replace("max = [1.1, 0.9]", "max = [1e6, 1e6]")).unwrap();
        let e = Case::resolve(&spec).unwrap_err();
        assert_eq!(e.field, "domain", "{e}");
        assert!(e.message.contains("neighbour cells"), "{e}");
    }

    #[test]
    fn a_tiny_dx_is_refused_before_anything_is_allocated() {
        let spec: CaseSpec = toml::from_str(&TANK.replace("dx = 0.01", "dx = 1e-6")).unwrap();
        let e = Case::resolve(&spec).unwrap_err();
        assert_eq!(e.field, "resolution.dx", "{e}");
    }

    #[test]
    fn counts_and_bytes_read_well() {
        assert_eq!(count(1234567.0), "1,234,567");
        assert_eq!(count(12.0), "12");
        assert_eq!(human_bytes(3 << 30), "3.0 GiB");
        assert_eq!(human_bytes(512), "512 B");
    }
}
