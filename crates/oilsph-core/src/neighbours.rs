//! Cell-linked list neighbour search.
//!
//! The domain is cut into cells of side ≥ the kernel support 2h. Every stage, particles are
//! counting-sorted by cell (stable, O(N)), within a cell by y, and all particle arrays
//! reordered, so the particles of one cell are contiguous and, because cells are numbered
//! x-fastest, the 3 cells of a row (ix − 1 … ix + 1) are one contiguous range. The
//! neighbours of particle i are then found in 3^(D−1) contiguous index ranges (3 in 2D, 9
//! in 3D), which is what makes the pair loop cache-friendly. Candidates still have to be
//! checked against r < 2h; in y order, those inside the support are mostly one run of each
//! cell.
//!
//! **Periodic in x.** With [`CellGrid::new_periodic_x`] the cells tile the period L exactly
//! (⌊L/2h⌋ ≥ 3 of them), and the cells at either end of a row see the row's other end: a
//! row then gives two ranges, the second with the offset ±L e_x that brings particle i's
//! image next to its candidates (r_ij = r_i + offset − r_j, the minimum image). Positions
//! are kept in [x_min, x_min + L) by [`CellGrid::wrap`].

use crate::math::{Real, Vector, DIM};
use rayon::prelude::*;
use std::ops::Range;

/// Number of contiguous rows of cells around a particle (3^(D−1)).
pub const ROWS: usize = 3usize.pow(DIM as u32 - 1);

/// Most ranges of candidates one particle can have: a row split in two at a periodic end.
pub const MAX_RANGES: usize = 2 * ROWS;

/// A contiguous range of candidate neighbours, with the offset that brings particle i's
/// image next to them: r_ij = r_i + `offset` − r_j (zero unless the range lies across a
/// periodic end).
#[derive(Clone, Debug, PartialEq)]
pub struct NeighbourRange {
    /// Sorted particle indices.
    pub range: Range<usize>,
    /// Added to r_i (m).
    pub offset: Vector,
}

/// The candidate neighbours of one particle: up to [`MAX_RANGES`] ranges, stored compactly
/// (index bounds and the x offset; the domain is periodic in x only).
#[derive(Clone, Copy, Debug)]
pub struct Neighbourhood {
    bounds: [(u32, u32); MAX_RANGES],
    offset_x: [Real; MAX_RANGES],
    len: usize,
}

impl Default for Neighbourhood {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Neighbourhood {
    const EMPTY: Self = Self {
        bounds: [(0, 0); MAX_RANGES],
        offset_x: [0.0; MAX_RANGES],
        len: 0,
    };

    /// Range `k`, if there is one.
    #[inline(always)]
    fn range(&self, k: usize) -> Option<NeighbourRange> {
        let (&(a, b), &offset_x) = self.bounds[..self.len].get(k).zip(self.offset_x.get(k))?;
        let mut offset = Vector::ZERO;
        offset.x = offset_x;
        Some(NeighbourRange {
            range: a as usize..b as usize,
            offset,
        })
    }

    #[inline(always)]
    fn push(&mut self, start: u32, end: u32, offset_x: Real) {
        self.bounds[self.len] = (start, end);
        self.offset_x[self.len] = offset_x;
        self.len += 1;
    }
}

/// The ranges of a [`Neighbourhood`], in order.
#[derive(Clone, Debug)]
pub struct NeighbourRanges {
    of: Neighbourhood,
    next: usize,
}

impl Iterator for NeighbourRanges {
    type Item = NeighbourRange;
    #[inline(always)]
    fn next(&mut self) -> Option<NeighbourRange> {
        let r = self.of.range(self.next)?;
        self.next += 1;
        Some(r)
    }
}

impl IntoIterator for Neighbourhood {
    type Item = NeighbourRange;
    type IntoIter = NeighbourRanges;
    #[inline(always)]
    fn into_iter(self) -> NeighbourRanges {
        NeighbourRanges { of: self, next: 0 }
    }
}

/// The ranges of a borrowed [`Neighbourhood`], in order (its bounds are not copied).
#[derive(Clone, Debug)]
pub struct NeighbourRangesRef<'a> {
    of: &'a Neighbourhood,
    next: usize,
}

impl Iterator for NeighbourRangesRef<'_> {
    type Item = NeighbourRange;
    #[inline(always)]
    fn next(&mut self) -> Option<NeighbourRange> {
        let r = self.of.range(self.next)?;
        self.next += 1;
        Some(r)
    }
}

impl<'a> IntoIterator for &'a Neighbourhood {
    type Item = NeighbourRange;
    type IntoIter = NeighbourRangesRef<'a>;
    #[inline(always)]
    fn into_iter(self) -> NeighbourRangesRef<'a> {
        NeighbourRangesRef { of: self, next: 0 }
    }
}

/// The number of cells, each at least `cell` wide, that tile a period of `period` (m) along
/// x; `None` below three (a particle would then see one cell twice). A period of exactly
/// three cells counts as three, not 2.999…: a cell narrower than `cell` by a rounding error
/// misses only pairs at the support's edge, where the kernel is zero.
pub fn periodic_cells(period: Real, cell: Real) -> Option<usize> {
    let n = (period / cell * (1.0 + 1e-9)).floor();
    (n >= 3.0).then_some(n as usize)
}

/// A uniform grid of cells with particles sorted by cell.
#[derive(Clone, Debug)]
pub struct CellGrid {
    origin: Vector,
    /// 1 / cell side along each axis (1/m).
    inv_cell: [Real; DIM],
    dims: [usize; DIM],
    /// The period along x (m), when the domain is periodic in x.
    period_x: Option<Real>,
    /// `cell_start[c]..cell_start[c + 1]` are the (sorted) particles of cell c.
    cell_start: Vec<u32>,
    /// Cell of each particle, in sorted order after [`CellGrid::sort`].
    cell_of: Vec<u32>,
    perm: Vec<u32>,
    unsorted_cells: Vec<u32>,
    /// [`CellGrid::forward_span`], measured once per sort.
    forward_span: usize,
}

impl CellGrid {
    /// A grid covering the box [`min`, `max`] (m) with cells of side at least `cell` (m).
    pub fn new(min: Vector, max: Vector, cell: Real) -> Self {
        let ext = (max - min).to_array();
        let mut dims = [1usize; DIM];
        for d in 0..DIM {
            dims[d] = ((ext[d] / cell).floor() as usize).max(1);
        }
        // Cells are at least `cell` wide: stretch them to cover the extent exactly.
        let side = (0..DIM)
            .map(|d| ext[d] / dims[d] as Real)
            .fold(Real::INFINITY, Real::min)
            .max(cell);
        for d in 0..DIM {
            dims[d] = ((ext[d] / side).ceil() as usize).max(1);
        }
        let ncells: usize = dims.iter().product();
        Self {
            origin: min,
            inv_cell: [1.0 / side; DIM],
            dims,
            period_x: None,
            cell_start: vec![0; ncells + 1],
            cell_of: Vec::new(),
            perm: Vec::new(),
            unsorted_cells: Vec::new(),
            forward_span: 0,
        }
    }

    /// A grid covering [`min`, `max`] as [`CellGrid::new`], periodic in x with the period
    /// L = `max.x − min.x`: the cells along x are cut to tile the period exactly, each at
    /// least `cell` wide. `None` when fewer than three cells fit (a particle would then see
    /// one cell twice).
    pub fn new_periodic_x(min: Vector, max: Vector, cell: Real) -> Option<Self> {
        let period = max.x - min.x;
        let n = periodic_cells(period, cell)?;
        let mut grid = Self::new(min, max, cell);
        grid.inv_cell[0] = n as Real / period;
        grid.dims[0] = n;
        let ncells: usize = grid.dims.iter().product();
        grid.cell_start = vec![0; ncells + 1];
        grid.period_x = Some(period);
        Some(grid)
    }

    /// The period along x (m), when the grid is periodic in x.
    pub fn period_x(&self) -> Option<Real> {
        self.period_x
    }

    /// `r` moved by whole periods into [x_min, x_min + L) (unchanged without a period).
    #[inline]
    pub fn wrap(&self, mut r: Vector) -> Vector {
        if let Some(l) = self.period_x {
            let x0 = self.origin.x;
            if r.x >= x0 + l {
                r.x -= l;
            } else if r.x < x0 {
                r.x += l;
            }
        }
        r
    }

    /// Number of cells along each axis.
    pub fn dims(&self) -> [usize; DIM] {
        self.dims
    }

    #[inline]
    fn coords_of(&self, p: Vector) -> [usize; DIM] {
        let rel = (p - self.origin).to_array();
        let mut c = [0usize; DIM];
        for d in 0..DIM {
            let rel_d = rel[d] * self.inv_cell[d];
            // Clamped: particles outside the domain are caught by the stability check.
            // Truncation is the floor for rel_d ≥ 0 (and `floor` is a call without SSE4.1).
            c[d] = if rel_d.is_nan() || rel_d < 0.0 {
                0
            } else {
                (rel_d as usize).min(self.dims[d] - 1)
            };
        }
        c
    }

    #[inline]
    fn linear(&self, c: [usize; DIM]) -> usize {
        let mut idx = 0;
        for d in (0..DIM).rev() {
            idx = idx * self.dims[d] + c[d];
        }
        idx
    }

    /// Bins the particles at `pos` and returns the stable permutation that sorts them by
    /// cell, and within a cell by y ([`CellGrid::sort_cells_by_y`]; new index k holds old
    /// particle `perm[k]`). The caller must reorder every particle array with it; the
    /// grid's own per-particle data is already in the new order.
    pub fn sort(&mut self, pos: &[Vector]) -> &[u32] {
        let n = pos.len();
        // The arrays of the last sort are reused: no allocation per stage.
        let mut cells = std::mem::take(&mut self.unsorted_cells);
        cells.clear();
        let this = &*self;
        cells.par_extend(
            pos.par_iter()
                .map(|&p| this.linear(this.coords_of(p)) as u32),
        );
        self.unsorted_cells = cells;
        let ncells = self.cell_start.len() - 1;
        self.cell_start.iter_mut().for_each(|c| *c = 0);
        for &c in &self.unsorted_cells {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.perm.resize(n, 0);
        self.cell_of.resize(n, 0);
        // Scatter in particle order: stable, hence deterministic. Each cell's start serves
        // as its next free slot, which leaves it at the start of the next cell: shifted back
        // by one cell after.
        for (i, &c) in self.unsorted_cells.iter().enumerate() {
            let slot = self.cell_start[c as usize] as usize;
            self.cell_start[c as usize] += 1;
            self.perm[slot] = i as u32;
            self.cell_of[slot] = c;
        }
        self.cell_start.copy_within(0..ncells, 1);
        self.cell_start[0] = 0;
        self.sort_cells_by_y(pos);
        self.forward_span = self.measure_forward_span();
        &self.perm
    }

    /// Orders the particles of each cell by y, ties in their order (a stable insertion
    /// sort, in parallel over runs of whole cells). A particle's candidates inside the
    /// support are then, in each cell of the rows beside and above its own, mostly one run
    /// of the cell's particles, so the pair loop's test of the distance against the support
    /// is predicted far better than in the order the flow left them (docs/performance.md).
    /// The sort is cheap: from one stage to the next, few particles change places.
    fn sort_cells_by_y(&mut self, pos: &[Vector]) {
        const RUN: usize = 4096;
        let ncells = self.cell_start.len() - 1;
        // Runs of whole cells of about RUN particles, each with its cells.
        let mut runs: Vec<(Range<usize>, &mut [u32])> = Vec::new();
        let (mut rest, mut c, mut start) = (&mut self.perm[..], 0, 0usize);
        while c < ncells {
            let first = c;
            while c < ncells && (self.cell_start[c + 1] as usize) - start < RUN {
                c += 1;
            }
            c = c.max(first + 1).min(ncells);
            let end = self.cell_start[c] as usize;
            let (run, tail) = std::mem::take(&mut rest).split_at_mut(end - start);
            runs.push((first..c, run));
            rest = tail;
            start = end;
        }
        let cell_start = &self.cell_start;
        runs.into_par_iter().for_each(|(cells, run)| {
            let base = cell_start[cells.start] as usize;
            for c in cells {
                let (a, b) = (
                    cell_start[c] as usize - base,
                    cell_start[c + 1] as usize - base,
                );
                let cell = &mut run[a..b];
                for k in 1..cell.len() {
                    let mut m = k;
                    while m > 0 && pos[cell[m - 1] as usize].y > pos[cell[m] as usize].y {
                        cell.swap(m - 1, m);
                        m -= 1;
                    }
                }
            }
        });
    }

    /// The cell of sorted particle `i`. Valid after [`CellGrid::sort`].
    #[inline]
    pub fn cell(&self, i: usize) -> u32 {
        self.cell_of[i]
    }

    /// The contiguous index ranges that hold every candidate neighbour of sorted particle
    /// `i` (itself included), each with the offset of i's image. Valid after
    /// [`CellGrid::sort`] and the reorder.
    #[inline]
    pub fn neighbour_ranges(&self, i: usize) -> Neighbourhood {
        self.ranges_from_row(i, 0)
    }

    /// The ranges of [`CellGrid::neighbour_ranges`] that can hold candidates j > i: those
    /// of the rows of cells from i's own on (the rows before it hold lower indices only),
    /// what a loop over each pair once from its lower index ([`CellGrid::pairs_once`])
    /// visits.
    #[inline]
    pub fn forward_ranges(&self, i: usize) -> Neighbourhood {
        self.ranges_from_row(i, ROWS / 2)
    }

    /// The ranges of the rows `first_row..ROWS` around sorted particle `i`'s cell.
    #[inline]
    fn ranges_from_row(&self, i: usize, first_row: usize) -> Neighbourhood {
        // 32-bit divisions (the cell count fits a u32), none for the last axis.
        let mut c = self.cell_of[i];
        let mut coords = [0usize; DIM];
        for d in 0..DIM - 1 {
            let n = self.dims[d] as u32;
            coords[d] = (c % n) as usize;
            c /= n;
        }
        coords[DIM - 1] = c as usize;
        let last = self.dims[0] - 1;
        let x0 = coords[0].saturating_sub(1);
        let x1 = (coords[0] + 1).min(last);
        // Across a periodic end: the row's other end cell, and the offset of i's image.
        let wrap = self.period_x.and_then(|l| {
            if coords[0] == 0 {
                Some((last, l))
            } else if coords[0] == last {
                Some((0, -l))
            } else {
                None
            }
        });
        let mut out = Neighbourhood::EMPTY;
        for row in first_row..ROWS {
            // Offsets −1, 0, +1 in each of the axes 1..D, encoded in base 3.
            let mut code = row;
            let mut cc = coords;
            let mut inside = true;
            for d in 1..DIM {
                let off = (code % 3) as isize - 1;
                code /= 3;
                let v = coords[d] as isize + off;
                if v < 0 || v >= self.dims[d] as isize {
                    inside = false;
                    break;
                }
                cc[d] = v as usize;
            }
            if !inside {
                continue;
            }
            cc[0] = x0;
            let a = self.linear(cc);
            cc[0] = x1;
            let b = self.linear(cc);
            out.push(self.cell_start[a], self.cell_start[b + 1], 0.0);
            if let Some((x, offset_x)) = wrap {
                cc[0] = x;
                let k = self.linear(cc);
                out.push(self.cell_start[k], self.cell_start[k + 1], offset_x);
            }
        }
        out
    }
}

/// The fewest particles in a block of [`CellGrid::pair_block`].
const MIN_BLOCK: usize = 256;

impl CellGrid {
    /// The block size B for visiting each pair once: every candidate j > i of a particle
    /// i of block b (indices bB … bB + B − 1) lies below (b + 2)B, so block b writes only
    /// into blocks b and b + 1, and the even blocks can run in parallel, then the odd ones,
    /// with every sum added up in an order the particles and the grid alone decide. At
    /// least [`CellGrid::forward_span`]. See [`CellGrid::pairs_once`].
    pub fn pair_block(&self) -> usize {
        self.forward_span().max(MIN_BLOCK)
    }

    /// Visits the blocks of [`CellGrid::pair_block`] in two parallel passes, even blocks
    /// then odd: `work(base, own, sums)` gets `sums` of particles `base..base + 2B` (fewer
    /// at the end) and must write only there, visiting the pairs (i, j > i) of the
    /// particles i in `own` (= base..base + B, or fewer). The results of `work` are
    /// combined by `reduce`.
    pub fn pairs_once<T, R>(
        &self,
        sums: &mut [T],
        identity: impl Fn() -> R + Sync + Send,
        reduce: impl Fn(R, R) -> R + Sync + Send,
        work: impl Fn(usize, Range<usize>, &mut [T]) -> R + Sync + Send,
    ) -> R
    where
        T: Send,
        R: Send,
    {
        let n = sums.len();
        let block = self.pair_block();
        let mut total = identity();
        for colour in 0..2 {
            let first = (colour * block).min(n);
            let r = sums[first..]
                .par_chunks_mut(2 * block)
                .enumerate()
                .map(|(k, chunk)| {
                    let base = first + 2 * k * block;
                    work(base, base..(base + block).min(n), chunk)
                })
                .reduce(&identity, &reduce);
            total = reduce(total, r);
        }
        total
    }

    /// The farthest, in sorted index, that a particle's last candidate lies beyond it:
    /// the largest `end − i` over the particles i and their [`CellGrid::neighbour_ranges`]
    /// (each range `start..end`). Every candidate j > i of particle i is below i + this.
    /// Valid after [`CellGrid::sort`], which measures it once for every pass of the stage
    /// ([`CellGrid::pair_block`]); 0 without particles.
    pub fn forward_span(&self) -> usize {
        self.forward_span
    }

    /// [`CellGrid::forward_span`] from the cells (one pass over them).
    fn measure_forward_span(&self) -> usize {
        let ncells = self.cell_start.len() - 1;
        (0..ncells)
            .filter(|&c| self.cell_start[c + 1] > self.cell_start[c])
            .map(|c| {
                // The first particle of a cell is the farthest from the cell's common end.
                let i = self.cell_start[c] as usize;
                (&self.forward_ranges(i))
                    .into_iter()
                    .map(|r| r.range.end.saturating_sub(i))
                    .max()
                    .unwrap_or(0)
            })
            .max()
            .unwrap_or(0)
    }
}

/// All pairs (i, j ≠ i) closer than `radius`, by brute force: O(N²), only for testing.
pub fn brute_force_neighbours(pos: &[Vector], radius: Real) -> Vec<Vec<usize>> {
    let r2 = radius * radius;
    (0..pos.len())
        .map(|i| {
            (0..pos.len())
                .filter(|&j| j != i && pos[i].distance_squared(pos[j]) < r2)
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn neighbours_of(grid: &mut CellGrid, pos: &[Vector], radius: Real) -> Vec<Vec<u32>> {
        let perm = grid.sort(pos).to_vec();
        let sorted: Vec<Vector> = perm.iter().map(|&k| pos[k as usize]).collect();
        let mut out = vec![Vec::new(); pos.len()];
        for i in 0..sorted.len() {
            let mut list: Vec<u32> = Vec::new();
            for r in grid.neighbour_ranges(i) {
                let ri = sorted[i] + r.offset;
                for j in r.range {
                    if j != i && ri.distance_squared(sorted[j]) < radius * radius {
                        list.push(perm[j]);
                    }
                }
            }
            list.sort();
            out[perm[i] as usize] = list;
        }
        out
    }

    fn grid_neighbours(pos: &[Vector], min: Vector, max: Vector, radius: Real) -> Vec<Vec<u32>> {
        neighbours_of(&mut CellGrid::new(min, max, radius), pos, radius)
    }

    /// Brute force with the minimum image along x (period `l`).
    fn brute_force_periodic(pos: &[Vector], radius: Real, l: Real) -> Vec<Vec<u32>> {
        (0..pos.len())
            .map(|i| {
                (0..pos.len())
                    .filter(|&j| {
                        let mut d = pos[i] - pos[j];
                        d.x -= l * (d.x / l).round();
                        j != i && d.length_squared() < radius * radius
                    })
                    .map(|j| j as u32)
                    .collect()
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn grid_matches_brute_force(
            pts in prop::collection::vec((0.0f64..3.0, 0.0f64..2.0), 1..300),
            radius in 0.05f64..0.9,
        ) {
            let pos: Vec<Vector> = pts.iter().map(|&(x, y)| Vector::new(x, y)).collect();
            let got = grid_neighbours(&pos, Vector::ZERO, Vector::new(3.0, 2.0), radius);
            let want = brute_force_neighbours(&pos, radius);
            for i in 0..pos.len() {
                let w: Vec<u32> = want[i].iter().map(|&j| j as u32).collect();
                prop_assert_eq!(&got[i], &w);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn a_periodic_grid_finds_the_minimum_image_neighbours(
            pts in prop::collection::vec((0.0f64..3.0, 0.0f64..2.0), 1..300),
            radius in 0.05f64..1.0,
        ) {
            let pos: Vec<Vector> = pts.iter().map(|&(x, y)| Vector::new(x, y)).collect();
            let (min, max) = (Vector::ZERO, Vector::new(3.0, 2.0));
            let mut grid = CellGrid::new_periodic_x(min, max, radius).unwrap();
            let got = neighbours_of(&mut grid, &pos, radius);
            let want = brute_force_periodic(&pos, radius, 3.0);
            for i in 0..pos.len() {
                prop_assert_eq!(&got[i], &want[i]);
            }
        }
    }

    /// The points in a 3 m × 2 m box, sorted on a grid for `radius` (periodic in x or not).
    fn sorted_grid(pts: &[(f64, f64)], radius: Real, periodic: bool) -> (Vec<Vector>, CellGrid) {
        let pos: Vec<Vector> = pts.iter().map(|&(x, y)| Vector::new(x, y)).collect();
        let (min, max) = (Vector::ZERO, Vector::new(3.0, 2.0));
        let mut grid = if periodic {
            CellGrid::new_periodic_x(min, max, radius).unwrap()
        } else {
            CellGrid::new(min, max, radius)
        };
        grid.sort(&pos);
        (pos, grid)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn the_forward_span_is_the_farthest_candidate_beyond_a_particle(
            pts in prop::collection::vec((0.0f64..3.0, 0.0f64..2.0), 1..300),
            radius in 0.05f64..1.0,
            periodic in any::<bool>(),
        ) {
            let (pos, grid) = sorted_grid(&pts, radius, periodic);
            let span = grid.forward_span();
            let farthest = (0..pos.len())
                .flat_map(|i| grid.neighbour_ranges(i).into_iter().map(move |r| r.range.end.saturating_sub(i)))
                .max()
                .unwrap();
            prop_assert_eq!(span, farthest);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The forward ranges hold every candidate j > i of the full ranges, with its
        /// offset, in the same order (so a pair loop over them sums in the same order).
        #[test]
        fn the_forward_ranges_hold_the_candidates_beyond_a_particle(
            pts in prop::collection::vec((0.0f64..3.0, 0.0f64..2.0), 1..300),
            radius in 0.05f64..1.0,
            periodic in any::<bool>(),
        ) {
            let (pos, grid) = sorted_grid(&pts, radius, periodic);
            let beyond = |i: usize, nb: &Neighbourhood| -> Vec<(usize, Real)> {
                nb.into_iter()
                    .flat_map(|r| (r.range.start.max(i + 1)..r.range.end).map(move |j| (j, r.offset.x)))
                    .collect()
            };
            for i in 0..pos.len() {
                let forward = grid.forward_ranges(i);
                prop_assert_eq!(beyond(i, &forward), beyond(i, &grid.neighbour_ranges(i)));
            }
        }
    }

    #[test]
    fn a_period_of_fewer_than_three_cells_is_refused() {
        let (min, max) = (Vector::ZERO, Vector::new(1.0, 1.0));
        assert!(CellGrid::new_periodic_x(min, max, 0.34).is_none());
        assert_eq!(
            CellGrid::new_periodic_x(min, Vector::new(0.6, 1.0), 0.2).map(|g| g.dims()[0]),
            Some(3)
        );
        let grid = CellGrid::new_periodic_x(min, max, 0.33).unwrap();
        assert_eq!(grid.dims()[0], 3);
        assert_eq!(grid.period_x(), Some(1.0));
    }

    #[test]
    fn wrap_moves_positions_by_whole_periods_into_the_domain() {
        let grid =
            CellGrid::new_periodic_x(Vector::new(-1.0, 0.0), Vector::new(2.0, 1.0), 0.5).unwrap();
        assert_eq!(grid.wrap(Vector::new(2.25, 0.5)), Vector::new(-0.75, 0.5));
        assert_eq!(grid.wrap(Vector::new(-1.25, 0.5)), Vector::new(1.75, 0.5));
        assert_eq!(grid.wrap(Vector::new(2.0, 0.5)), Vector::new(-1.0, 0.5));
        assert_eq!(grid.wrap(Vector::new(0.5, 0.5)), Vector::new(0.5, 0.5));
        let open = CellGrid::new(Vector::new(-1.0, 0.0), Vector::new(2.0, 1.0), 0.5);
        assert_eq!(open.wrap(Vector::new(2.25, 0.5)), Vector::new(2.25, 0.5));
    }

    #[test]
    fn sort_is_by_cell_then_y_stable_and_a_permutation() {
        // Sizes below and above the parallel runs of cells (4,096 particles), y with ties.
        for n in [100usize, 20_000] {
            let pos: Vec<Vector> = (0..n)
                .map(|i| Vector::new((i * 37 % 101) as Real * 0.0099, (i % 7) as Real * 0.14))
                .collect();
            let mut grid = CellGrid::new(Vector::ZERO, Vector::new(1.0, 1.0), 0.2);
            let perm = grid.sort(&pos).to_vec();
            let mut seen = perm.clone();
            seen.sort();
            assert_eq!(seen, (0..n as u32).collect::<Vec<u32>>());
            // By cell, within a cell by y, and ties in the original order.
            let key = |k: u32| {
                let p = pos[k as usize];
                (grid.linear(grid.coords_of(p)), p.y, k)
            };
            for w in perm.windows(2) {
                let (a, b) = (key(w[0]), key(w[1]));
                assert!(
                    a.partial_cmp(&b) == Some(std::cmp::Ordering::Less),
                    "{a:?} {b:?}"
                );
            }
            for (k, &old) in perm.iter().enumerate() {
                assert_eq!(grid.cell(k) as usize, key(old).0);
            }
        }
    }
}
