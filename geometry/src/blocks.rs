//! Structured multi-block decomposition of an [`Outline`] into body-fitted quadrilaterals.
//!
//! The outline's vertex z values are *stations*; between two stations lies a *column* whose top
//! wall is one straight segment (sleeve, bore or cone), so a line at a fixed fraction of the local
//! wall radius is straight too. Each column is split into *rows* at such fractions; a row of one
//! column continues as a row of its neighbour across a station (they then share their nodes), and
//! where the wall steps (a port face, a stepped entry) the taller side gets a row boundary at the
//! step's lower corner, which is carried through every column it reaches by proportional scaling.
//! Every (column, row) is a structured block; rows linked across stations form a *chain* with one
//! radial cell count and one node distribution, which keeps the mesh conforming. Cells follow
//! cones and tapers (no stair steps) and are graded towards walls and lips with [`crate::grading`].

use crate::error::GeometryError;
use crate::grading::{stretch, Clustering};
use crate::shape::Outline;
use serde::Deserialize;

/// Resolution and grading of the mesh; every field has a default.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeshControls {
    /// Cells across the narrowest wall radius (the port bore radius), >= 2.
    pub radial_cells: usize,
    /// Axial to radial cell size ratio of the core cells, > 0.
    pub aspect_ratio: f64,
    /// Largest to smallest cell spacing within a graded block, in [1, 100].
    pub wall_grading: f64,
    /// Fewest cells across any block in either direction, >= 1.
    pub min_block_cells: usize,
    /// Height of the wall cells, m: when set, every row of cells is graded to it towards its walls
    /// and lips (at its thinnest column) and every column towards its ends that are walls in z
    /// (port faces, the domain's ends) or junctions of slopes up to 45 degrees (cone to bore),
    /// with cells added where the growth from one cell to the next would exceed `max_growth`;
    /// `wall_grading` is then unused. Set by the application from a wall y+
    /// (`mesh.first_cell_yplus`).
    #[serde(skip)]
    pub wall_cell_m: Option<f64>,
    /// Largest ratio of neighbouring cell sizes when graded to `wall_cell_m`, > 1
    /// ([`MAX_GROWTH`] unless a coarsened copy of a mesh is wanted: a mesh refined by r has
    /// the growth of its parent to the power 1/r).
    #[serde(skip)]
    pub max_growth: f64,
}

/// Largest ratio of neighbouring cell sizes a graded row may have when it is graded to a wall
/// cell height: Ferziger & Peric (sec. 3.3.4) show the leading truncation error of a non-uniform
/// grid grows with (ratio - 1); 1.2-1.3 is the usual limit for near-wall layers.
pub const MAX_GROWTH: f64 = 1.25;

impl Default for MeshControls {
    fn default() -> Self {
        MeshControls {
            radial_cells: 16,
            aspect_ratio: 2.0,
            wall_grading: 4.0,
            min_block_cells: 6,
            wall_cell_m: None,
            max_growth: MAX_GROWTH,
        }
    }
}

impl MeshControls {
    /// Checks every field against its allowed range, naming the `mesh.` key at fault.
    pub fn validate(&self) -> Result<(), GeometryError> {
        if self.radial_cells < 2 {
            return Err(GeometryError::range(
                "mesh.radial_cells",
                self.radial_cells,
                "must be >= 2",
            ));
        }
        if !(self.aspect_ratio.is_finite() && self.aspect_ratio > 0.0) {
            return Err(GeometryError::range(
                "mesh.aspect_ratio",
                self.aspect_ratio,
                "must be > 0",
            ));
        }
        if !(self.wall_grading.is_finite() && (1.0..=100.0).contains(&self.wall_grading)) {
            return Err(GeometryError::range(
                "mesh.wall_grading",
                self.wall_grading,
                "must lie in [1, 100]",
            ));
        }
        if let Some(h) = self.wall_cell_m {
            if !(h.is_finite() && h > 0.0) {
                return Err(GeometryError::range(
                    "mesh.wall_cell_m",
                    h,
                    "must be a positive height in m",
                ));
            }
        }
        if !(self.max_growth.is_finite() && self.max_growth > 1.0) {
            return Err(GeometryError::range(
                "mesh.max_growth",
                self.max_growth,
                "must be > 1",
            ));
        }
        if self.min_block_cells < 1 {
            return Err(GeometryError::range(
                "mesh.min_block_cells",
                self.min_block_cells,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}

/// Points and quadrilateral cells (counter-clockwise in the (z, r) plane) of a block mesh.
#[derive(Debug, Clone)]
pub struct BlockMesh {
    /// Node coordinates (z, r), m.
    pub points: Vec<[f64; 2]>,
    /// Cells as four point indices, counter-clockwise with z as abscissa and r as ordinate.
    pub cells: Vec<[usize; 4]>,
    /// Number of structured blocks.
    pub blocks: usize,
}

const FRACTION_TOL: f64 = 1e-9;

/// Largest mesh the mesher builds (an axisymmetric port needs far fewer; 2e6 cells is ~2 GiB of solver state).
pub const MAX_CELLS: usize = 2_000_000;

struct Column {
    z: [f64; 2],
    top: [f64; 2],
    /// Row boundaries as fractions of the local top radius, from 0 to 1.
    fractions: Vec<f64>,
}

impl Column {
    fn top_at(&self, t: f64) -> f64 {
        self.top[0] + (self.top[1] - self.top[0]) * t
    }
}

/// Inserts `f` into a sorted fraction list unless already present; true when it was new.
fn insert_fraction(list: &mut Vec<f64>, f: f64) -> bool {
    if list.iter().any(|&g| (g - f).abs() < FRACTION_TOL) {
        return false;
    }
    list.push(f);
    list.sort_by(f64::total_cmp);
    true
}

fn columns_of(outline: &Outline) -> Vec<Column> {
    let mut stations: Vec<(f64, f64, f64)> = Vec::new(); // (z, top arriving, top leaving)
    for p in &outline.top {
        match stations.last_mut() {
            Some(s) if s.0 == p[0] => s.2 = p[1],
            _ => stations.push((p[0], p[1], p[1])),
        }
    }
    stations
        .windows(2)
        .map(|s| Column {
            z: [s[0].0, s[1].0],
            top: [s[0].2, s[1].1],
            fractions: vec![0.0, 1.0],
        })
        .collect()
}

/// Adds the row boundaries that steps require and propagates them until the rows conform.
fn conform_rows(cols: &mut [Column]) {
    for s in 1..cols.len() {
        let (a, b) = (cols[s - 1].top[1], cols[s].top[0]);
        if a > b {
            insert_fraction(&mut cols[s - 1].fractions, b / a);
        } else if b > a {
            insert_fraction(&mut cols[s].fractions, a / b);
        }
    }
    let mut changed = true;
    while changed {
        changed = false;
        for s in 1..cols.len() {
            let (a, b) = (cols[s - 1].top[1], cols[s].top[0]);
            let m = a.min(b) * (1.0 - FRACTION_TOL);
            let left: Vec<f64> = cols[s - 1].fractions.clone();
            for f in left.into_iter().filter(|f| f * a < m) {
                changed |= insert_fraction(&mut cols[s].fractions, f * a / b);
            }
            let right: Vec<f64> = cols[s].fractions.clone();
            for f in right.into_iter().filter(|f| f * b < m) {
                changed |= insert_fraction(&mut cols[s - 1].fractions, f * b / a);
            }
        }
    }
}

/// Where a column's axial spacing is finest.
#[derive(Debug, Clone, Copy)]
enum Axial {
    /// At both ends.
    BothEnds,
    /// At its upstream end only.
    Start,
    /// At its downstream end only.
    End,
}

impl Axial {
    /// The position in [0, 1] of node fraction `xi` for a grading `ratio`.
    fn position(self, xi: f64, ratio: f64) -> f64 {
        match self {
            Axial::BothEnds => stretch(xi, Clustering::BothEnds, ratio),
            Axial::End => stretch(xi, Clustering::TowardsEnd, ratio),
            Axial::Start => 1.0 - stretch(1.0 - xi, Clustering::TowardsEnd, ratio),
        }
    }
}

/// The steepest wall, as dr/dz, at a junction of two slopes whose columns are still graded to the
/// wall cell (45 degrees): thinner cells on a steeper slope are skewed, and on the battery's cones
/// of 52-59 degrees they stalled SIMPLE and the time loop (BENCHMARKS.md section 7).
const MAX_GRADED_JUNCTION_SLOPE: f64 = 1.0;

/// Cells and grading of a row of thickness `t` (m) whose wall cells are `h` (m) high with
/// neighbour ratios at most `max_growth`, from the `n` cells of the core spacing `t / n`. A wall
/// cell finer than the core adds cells where the growth needs them. A coarser one (a log-layer
/// wall cell on a fine core: a wall function needs its cell centre in the log layer however fine
/// the core is) takes fewer cells, down to `min_cells`, growing towards the wall (a ratio below
/// 1) with none finer than the core spacing, so refining the core refines the row's inside only.
fn graded_to_wall_cell(
    n: usize,
    t: f64,
    h: f64,
    max_growth: f64,
    min_cells: usize,
    clustering: Clustering,
) -> (usize, f64) {
    let x = |n: usize, ratio: f64, j: usize| stretch(j as f64 / n as f64, clustering, ratio);
    let wall_cell = |n: usize, ratio: f64| t * (1.0 - x(n, ratio, n - 1));
    let spacings = |n: usize, ratio: f64| (1..=n).map(move |j| x(n, ratio, j) - x(n, ratio, j - 1));
    let growth = |n: usize, ratio: f64| {
        let d: Vec<f64> = spacings(n, ratio).collect();
        d.windows(2)
            .map(|w| w[0].max(w[1]) / w[0].min(w[1]))
            .fold(1.0, f64::max)
    };
    // The ratio (spacing max/min, above 1) whose wall cell is h at n cells, by bisection in log.
    let finer = |n: usize| {
        let (mut lo, mut hi) = (1.0f64, 1.0e8f64);
        for _ in 0..100 {
            let mid = (lo * hi).sqrt();
            if wall_cell(n, mid) > h {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    };
    if wall_cell(n, 1.0) > h {
        let mut n = n;
        loop {
            let ratio = finer(n);
            // A row thinner than its wall cells cannot hold them: the cap ends the loop there.
            if growth(n, ratio) <= max_growth || n as f64 * h >= t {
                return (n, ratio);
            }
            n += (n / 10).max(1);
        }
    }
    // Coarser than the core: the inverse map's wall cell grows as its ratio falls from 1, and so
    // do its neighbour growth and the refinement of its inside; the ratio at which h or one of
    // the limits is met first, by bisection in log.
    let core = t / n as f64 * (1.0 - 1e-9);
    let coarser = |m: usize| {
        let ok = |r: f64| {
            wall_cell(m, r) <= h
                && growth(m, r) <= max_growth
                && spacings(m, r).all(|d| d * t >= core)
        };
        let (mut lo, mut hi) = (1.0e-8f64, 1.0f64);
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if ok(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    };
    let mut best = (n, 1.0);
    for m in (min_cells.max(1)..n).rev() {
        if wall_cell(m, 1.0) > h {
            // Uniform cells of this count are already coarser than h: grade them finer to it.
            let ratio = finer(m);
            if growth(m, ratio) <= max_growth {
                best = (m, ratio);
            }
            break;
        }
        let ratio = coarser(m);
        best = (m, ratio);
        if wall_cell(m, ratio) >= h * (1.0 - 1e-9) {
            break;
        }
    }
    best
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Meshes `outline` with `controls` into a conforming structured multi-block quadrilateral mesh.
pub fn mesh_blocks(outline: &Outline, controls: &MeshControls) -> Result<BlockMesh, GeometryError> {
    controls.validate()?;
    let mut cols = columns_of(outline);
    conform_rows(&mut cols);

    // Block ids: one per (column, row).
    let mut block_of: Vec<Vec<usize>> = Vec::new();
    let mut n_blocks = 0;
    for c in &cols {
        block_of.push((0..c.fractions.len() - 1).map(|k| n_blocks + k).collect());
        n_blocks += c.fractions.len() - 1;
    }
    // Link rows across stations: (column c, row k) -> row of column c-1 with the same interval.
    let mut link: Vec<Vec<Option<usize>>> = vec![Vec::new(); cols.len()];
    let mut parent: Vec<usize> = (0..n_blocks).collect();
    for c in 0..cols.len() {
        let rows = cols[c].fractions.len() - 1;
        link[c] = vec![None; rows];
        if c == 0 {
            continue;
        }
        let (a, b) = (cols[c - 1].top[1], cols[c].top[0]);
        for k in 0..rows {
            let lo = cols[c].fractions[k] * b;
            let hi = cols[c].fractions[k + 1] * b;
            let left = &cols[c - 1].fractions;
            let tol = FRACTION_TOL * a.max(b);
            let found = (0..left.len() - 1)
                .find(|&j| (left[j] * a - lo).abs() < tol && (left[j + 1] * a - hi).abs() < tol);
            if let Some(j) = found {
                link[c][k] = Some(j);
                let (x, y) = (
                    find(&mut parent, block_of[c][k]),
                    find(&mut parent, block_of[c - 1][j]),
                );
                parent[x] = y;
            }
        }
    }
    // Chain properties: thinnest member sets the radial count; an axis row clusters at its top only.
    let h_r = outline.r_min() / controls.radial_cells as f64;
    let mut chain_thickness = vec![f64::INFINITY; n_blocks];
    let mut chain_axis = vec![false; n_blocks];
    for (c, col) in cols.iter().enumerate() {
        for (k, &block) in block_of[c].iter().enumerate() {
            let root = find(&mut parent, block);
            let df = col.fractions[k + 1] - col.fractions[k];
            let t = df * col.top[0].min(col.top[1]);
            chain_thickness[root] = chain_thickness[root].min(t);
            chain_axis[root] |= k == 0;
        }
    }
    let count = |length: f64, size: f64| -> usize {
        let n = (length / size - 1e-9).ceil().max(1.0) as usize;
        n.max(controls.min_block_cells)
    };
    // Radial cells and grading of every chain: from radial_cells, or graded to the wall cell.
    let mut chain_rows = vec![(0usize, controls.wall_grading); n_blocks];
    for root in 0..n_blocks {
        if find(&mut parent, root) != root || !chain_thickness[root].is_finite() {
            continue;
        }
        let n = count(chain_thickness[root], h_r);
        let clustering = if chain_axis[root] {
            Clustering::TowardsEnd
        } else {
            Clustering::BothEnds
        };
        chain_rows[root] = match controls.wall_cell_m {
            None => (n, controls.wall_grading),
            Some(h) => graded_to_wall_cell(
                n,
                chain_thickness[root],
                h,
                controls.max_growth,
                controls.min_block_cells,
                clustering,
            ),
        };
    }
    let h_z = controls.aspect_ratio * h_r;
    // Axial cells and grading of column `c`: graded to the wall cell, when one is asked for,
    // at each end that is a wall in z (a step of the outline: a port face; the domain's ends,
    // the plugs of closed reservoirs) or a junction of two slopes no steeper than
    // `MAX_GRADED_JUNCTION_SLOPE` (cone to bore), where the boundary layer turns and may
    // separate: without it the conical ports' loss did not converge with the mesh
    // (BENCHMARKS.md section 7).
    let graded_ends = |c: usize| -> [bool; 2] {
        let step = |a: f64, b: f64| (a - b).abs() > FRACTION_TOL * a.max(b);
        let gentle = |k: usize| {
            let col = &cols[k];
            (col.top[1] - col.top[0]).abs() <= MAX_GRADED_JUNCTION_SLOPE * (col.z[1] - col.z[0])
        };
        [
            c == 0 || step(cols[c - 1].top[1], cols[c].top[0]) || (gentle(c - 1) && gentle(c)),
            c + 1 == cols.len()
                || step(cols[c].top[1], cols[c + 1].top[0])
                || (gentle(c) && gentle(c + 1)),
        ]
    };
    let column_cells = |c: usize| -> (usize, f64, Axial) {
        let l = cols[c].z[1] - cols[c].z[0];
        let n = count(l, h_z);
        match (controls.wall_cell_m, graded_ends(c)) {
            (Some(h), [true, true]) => {
                let (n, r) = graded_to_wall_cell(
                    n,
                    l,
                    h,
                    controls.max_growth,
                    controls.min_block_cells,
                    Clustering::BothEnds,
                );
                (n, r, Axial::BothEnds)
            }
            (Some(h), [start, true]) | (Some(h), [start @ true, _]) => {
                let (n, r) = graded_to_wall_cell(
                    n,
                    l,
                    h,
                    controls.max_growth,
                    controls.min_block_cells,
                    Clustering::TowardsEnd,
                );
                (n, r, if start { Axial::Start } else { Axial::End })
            }
            _ => (n, controls.wall_grading, Axial::BothEnds),
        }
    };
    // Refuse meshes too large to be meant (and to fit in memory) before allocating them.
    let roots: Vec<Vec<usize>> = block_of
        .iter()
        .map(|bs| bs.iter().map(|&b| find(&mut parent, b)).collect())
        .collect();
    let per_column: Vec<f64> = cols
        .iter()
        .enumerate()
        .map(|(c, col)| {
            let n_z = column_cells(c).0 as f64;
            let n_r: f64 = (0..col.fractions.len() - 1)
                .map(|k| chain_rows[roots[c][k]].0 as f64)
                .sum();
            n_z * n_r
        })
        .collect();
    let estimate: f64 = per_column.iter().sum();
    if estimate > MAX_CELLS as f64 {
        let (largest, cells) = per_column
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or((0, 0.0), |(c, n)| (c, *n));
        return Err(GeometryError::TooManyCells {
            cells: estimate,
            max: MAX_CELLS,
            radial_cells: controls.radial_cells,
            aspect_ratio: controls.aspect_ratio,
            z_m: cols[largest].z,
            share_percent: 100.0 * cells / estimate,
        });
    }

    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut cells: Vec<[usize; 4]> = Vec::new();
    // Node indices of each block: nodes[c][k][i][j].
    let mut nodes: Vec<Vec<Vec<Vec<usize>>>> = Vec::with_capacity(cols.len());
    for (c, col) in cols.iter().enumerate() {
        let (n_z, axial_grading, axial) = column_cells(c);
        let rows = col.fractions.len() - 1;
        let mut col_nodes: Vec<Vec<Vec<usize>>> = Vec::with_capacity(rows);
        for k in 0..rows {
            let root = find(&mut parent, block_of[c][k]);
            let (n_r, radial_grading) = chain_rows[root];
            let clustering = if chain_axis[root] {
                Clustering::TowardsEnd
            } else {
                Clustering::BothEnds
            };
            let mut grid = vec![vec![usize::MAX; n_r + 1]; n_z + 1];
            for (i, grid_i) in grid.iter_mut().enumerate() {
                let t = axial.position(i as f64 / n_z as f64, axial_grading);
                let z = if i == n_z {
                    col.z[1]
                } else {
                    col.z[0] + (col.z[1] - col.z[0]) * t
                };
                let top = if i == n_z { col.top[1] } else { col.top_at(t) };
                let (lo, hi) = (col.fractions[k] * top, col.fractions[k + 1] * top);
                for (j, node) in grid_i.iter_mut().enumerate() {
                    *node = if j == 0 && k > 0 {
                        let below: &Vec<Vec<usize>> = &col_nodes[k - 1];
                        *below[i].last().expect("row below has nodes")
                    } else if let (0, Some(kl)) = (i, link[c][k]) {
                        let left = &nodes[c - 1][kl];
                        left[left.len() - 1][j]
                    } else {
                        let s = stretch(j as f64 / n_r as f64, clustering, radial_grading);
                        let r = if j == n_r { hi } else { lo + (hi - lo) * s };
                        points.push([z, r]);
                        points.len() - 1
                    };
                }
            }
            for i in 0..n_z {
                for j in 0..n_r {
                    cells.push([
                        grid[i][j],
                        grid[i + 1][j],
                        grid[i + 1][j + 1],
                        grid[i][j + 1],
                    ]);
                }
            }
            col_nodes.push(grid);
        }
        nodes.push(col_nodes);
    }
    if cells.is_empty() {
        return Err(GeometryError::range(
            "mesh",
            "0 cells",
            "the mesh must have cells",
        ));
    }
    Ok(BlockMesh {
        points,
        cells,
        blocks: n_blocks,
    })
}
