//! The face-based axisymmetric mesh the solver works on.
//!
//! Storage follows OpenFOAM's addressing: internal faces first (owner < neighbour, the face normal
//! pointing from owner to neighbour), then boundary faces grouped by patch (normal pointing out of
//! the domain). Coordinates are (z, r) in m; index [`Z`] is axial, [`R`] radial.
//!
//! Metrics are per radian of revolution (Basilisk's `axi.h` idea: axisymmetry is purely metric):
//! a straight face of length `l` with mid radius `r_f` sweeps the area `l r_f` per radian, exactly;
//! a cell of planar area `A` with planar centroid radius `r_c` sweeps the volume `A r_c` per radian,
//! exactly. Axis faces lie at r = 0 and so have zero area. The two wedge side faces of a cell add a
//! net area vector `(0, -A)` per radian, so that for every cell `sum_f S_f - (0, A) = 0`.

use crate::blocks::{mesh_blocks, BlockMesh, MeshControls};
use crate::error::GeometryError;
use crate::shape::Outline;
use std::collections::HashMap;

/// Index of the axial coordinate in a `[f64; 2]`.
pub const Z: usize = 0;
/// Index of the radial coordinate in a `[f64; 2]`.
pub const R: usize = 1;

/// The physical role of a boundary patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PatchKind {
    /// The upstream plane z = 0.
    Inlet,
    /// The downstream plane z = z_max.
    Outlet,
    /// The reservoir sleeve bore (moves in the port frame).
    Sleeve,
    /// Port faces, bore and cones (a pipe's wall, too): the surface the damping force acts on.
    PortWall,
    /// The symmetry axis r = 0 (zero face area).
    Axis,
}

impl PatchKind {
    /// The patch name used in output files.
    pub fn name(self) -> &'static str {
        match self {
            PatchKind::Inlet => "inlet",
            PatchKind::Outlet => "outlet",
            PatchKind::Sleeve => "sleeve",
            PatchKind::PortWall => "port_wall",
            PatchKind::Axis => "axis",
        }
    }
}

/// A named range of boundary faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Patch {
    /// Role of the patch.
    pub kind: PatchKind,
    /// First face index.
    pub start: usize,
    /// One past the last face index.
    pub end: usize,
}

impl Patch {
    /// Face indices of the patch.
    pub fn faces(&self) -> std::ops::Range<usize> {
        self.start..self.end
    }
}

/// A face-based axisymmetric mesh with per-radian metrics.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Node coordinates (z, r), m.
    pub points: Vec<[f64; 2]>,
    /// Cell point indices, counter-clockwise in the (z, r) plane.
    pub cells: Vec<[usize; 4]>,
    /// Planar centroid of each cell, m.
    pub cell_centre: Vec<[f64; 2]>,
    /// Planar area of each cell, m^2 (also the wedge side-face area vector magnitude per radian).
    pub cell_area: Vec<f64>,
    /// Volume per radian, m^3/rad: `cell_area * r_centroid`.
    pub cell_volume: Vec<f64>,
    /// The two point indices of each face, in the owner's counter-clockwise order.
    pub face_points: Vec<[usize; 2]>,
    /// Owner cell of each face.
    pub owner: Vec<usize>,
    /// Neighbour cell of each internal face (length = number of internal faces).
    pub neighbour: Vec<usize>,
    /// Face mid point, m.
    pub face_centre: Vec<[f64; 2]>,
    /// Face area vector per radian, m^2/rad, pointing out of the owner.
    pub face_area_vector: Vec<[f64; 2]>,
    /// Face area per radian, m^2/rad (zero on the axis).
    pub face_area: Vec<f64>,
    /// Unit normal of each face (defined on the axis too), out of the owner.
    pub face_normal: Vec<[f64; 2]>,
    /// Length of each face in the (z, r) plane, m.
    pub face_length: Vec<f64>,
    /// Boundary patches, in face order.
    pub patches: Vec<Patch>,
    /// Number of structured blocks the mesher used.
    pub blocks: usize,
    /// Axial extent of the port body, m, when there is one.
    pub port_z: Option<[f64; 2]>,
}

impl Mesh {
    /// Meshes `outline` with `controls`.
    pub fn build(outline: &Outline, controls: &MeshControls) -> Result<Mesh, GeometryError> {
        let blocks = mesh_blocks(outline, controls)?;
        Ok(Self::from_blocks(blocks, outline))
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.cells.len()
    }

    /// Number of internal faces.
    pub fn n_internal(&self) -> usize {
        self.neighbour.len()
    }

    /// Number of faces, internal and boundary.
    pub fn n_faces(&self) -> usize {
        self.owner.len()
    }

    /// The patch of a given kind, if the mesh has one.
    pub fn patch(&self, kind: PatchKind) -> Option<&Patch> {
        self.patches.iter().find(|p| p.kind == kind)
    }

    fn from_blocks(b: BlockMesh, outline: &Outline) -> Mesh {
        let BlockMesh {
            points,
            cells,
            blocks,
        } = b;
        // Edge -> (owner cell, local edge order) and optional neighbour.
        let mut edges: HashMap<(usize, usize), EdgeUse> = HashMap::new();
        for (c, cell) in cells.iter().enumerate() {
            for e in 0..4 {
                let (a, b) = (cell[e], cell[(e + 1) % 4]);
                let key = (a.min(b), a.max(b));
                edges
                    .entry(key)
                    .and_modify(|v| v.2 = Some(c))
                    .or_insert((c, [a, b], None));
            }
        }
        let mut internal: Vec<(usize, usize, [usize; 2])> = Vec::new();
        let mut boundary: Vec<(PatchKind, usize, [usize; 2])> = Vec::new();
        for (_, (own, pts, nb)) in edges {
            match nb {
                Some(n) => {
                    let (o, n, pts) = if own < n {
                        (own, n, pts)
                    } else {
                        (n, own, [pts[1], pts[0]])
                    };
                    internal.push((o, n, pts));
                }
                None => boundary.push((classify(&points, pts, outline), own, pts)),
            }
        }
        internal.sort_unstable();
        boundary.sort_unstable();
        let mut mesh = Mesh {
            cell_centre: Vec::with_capacity(cells.len()),
            cell_area: Vec::with_capacity(cells.len()),
            cell_volume: Vec::with_capacity(cells.len()),
            face_points: Vec::new(),
            owner: Vec::new(),
            neighbour: Vec::new(),
            face_centre: Vec::new(),
            face_area_vector: Vec::new(),
            face_area: Vec::new(),
            face_normal: Vec::new(),
            face_length: Vec::new(),
            patches: Vec::new(),
            points,
            cells,
            blocks,
            port_z: outline.port_z,
        };
        for &(o, n, pts) in &internal {
            mesh.push_face(o, pts);
            mesh.neighbour.push(n);
        }
        for (i, &(kind, o, pts)) in boundary.iter().enumerate() {
            if i == 0 || boundary[i - 1].0 != kind {
                let start = mesh.n_faces();
                mesh.patches.push(Patch {
                    kind,
                    start,
                    end: start,
                });
            }
            mesh.push_face(o, pts);
            mesh.patches.last_mut().expect("patch opened").end = mesh.n_faces();
        }
        for c in 0..mesh.cells.len() {
            let (area, centre) = polygon_area_centroid(mesh.cells[c].map(|p| mesh.points[p]));
            mesh.cell_area.push(area);
            mesh.cell_centre.push(centre);
            mesh.cell_volume.push(area * centre[R]);
        }
        mesh
    }

    fn push_face(&mut self, owner: usize, pts: [usize; 2]) {
        let (a, b) = (self.points[pts[0]], self.points[pts[1]]);
        let (dz, dr) = (b[Z] - a[Z], b[R] - a[R]);
        let length = dz.hypot(dr);
        let normal = [dr / length, -dz / length];
        let centre = [0.5 * (a[Z] + b[Z]), 0.5 * (a[R] + b[R])];
        let area = length * centre[R];
        self.face_points.push(pts);
        self.owner.push(owner);
        self.face_centre.push(centre);
        self.face_length.push(length);
        self.face_normal.push(normal);
        self.face_area.push(area);
        self.face_area_vector
            .push([normal[Z] * area, normal[R] * area]);
    }
}

/// First cell using an edge, the edge's points in that cell's order, and the second cell if any.
type EdgeUse = (usize, [usize; 2], Option<usize>);

/// Patch of a boundary edge: inlet/outlet planes, the axis, or the top wall segment it lies on.
fn classify(points: &[[f64; 2]], pts: [usize; 2], outline: &Outline) -> PatchKind {
    let (a, b) = (points[pts[0]], points[pts[1]]);
    let scale = outline
        .z_max()
        .max(outline.top.iter().map(|p| p[R]).fold(0.0, f64::max));
    let tol = 1e-9 * scale;
    if a[R] == 0.0 && b[R] == 0.0 {
        return PatchKind::Axis;
    }
    if a[Z].abs() < tol && b[Z].abs() < tol {
        return PatchKind::Inlet;
    }
    let z_max = outline.z_max();
    if (a[Z] - z_max).abs() < tol && (b[Z] - z_max).abs() < tol {
        return PatchKind::Outlet;
    }
    let mid = [0.5 * (a[Z] + b[Z]), 0.5 * (a[R] + b[R])];
    let mut best = (f64::INFINITY, PatchKind::PortWall);
    for (s, kind) in outline.top.windows(2).zip(&outline.top_patch) {
        let d = point_segment_distance(mid, s[0], s[1]);
        if d < best.0 {
            best = (d, *kind);
        }
    }
    best.1
}

fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Signed area (positive when counter-clockwise) and centroid of a polygon.
///
/// The shoelace sums run on coordinates relative to the first vertex: in absolute coordinates
/// each cross product is of size `|x|^2` while the area is `h^2`, so a cell of size h far from
/// the origin lost `|x|^2 / h^2` in relative accuracy (at z = 0.21 m, r = 0.08 m and h = 0.1 mm
/// the centroids of exact rectangles were off by up to 5e-6 h, enough to make 28 % of the
/// faces of a 160k-cell port look non-orthogonal to the solver).
pub fn polygon_area_centroid<const N: usize>(p: [[f64; 2]; N]) -> (f64, [f64; 2]) {
    let origin = p[0];
    let local = |q: [f64; 2]| [q[Z] - origin[Z], q[R] - origin[R]];
    let (mut a2, mut cz, mut cr) = (0.0, 0.0, 0.0);
    for i in 0..N {
        let (q0, q1) = (local(p[i]), local(p[(i + 1) % N]));
        let w = q0[Z] * q1[R] - q1[Z] * q0[R];
        a2 += w;
        cz += (q0[Z] + q1[Z]) * w;
        cr += (q0[R] + q1[R]) * w;
    }
    let area = 0.5 * a2;
    let mut centre = [0.0; 2];
    centre[Z] = origin[Z] + cz / (6.0 * area);
    centre[R] = origin[R] + cr / (6.0 * area);
    (area, centre)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centroid_of_a_small_cell_far_from_the_origin_is_exact_to_round_off() {
        // A 0.1 mm square at the far corner of the seed port: the absolute-coordinate shoelace
        // formula put its centroid 1.3e-7 h off (cancellation of |x|^2 / h^2 = 5e6).
        let (z0, r0, h) = (0.21, 0.08, 1e-4);
        let square = [[z0, r0], [z0 + h, r0], [z0 + h, r0 + h], [z0, r0 + h]];
        let (area, c) = polygon_area_centroid(square);
        let exact = [(z0 + (z0 + h)) / 2.0, (r0 + (r0 + h)) / 2.0];
        assert!((area - h * h).abs() < 1e-12 * h * h, "area {area}");
        assert!((c[Z] - exact[Z]).abs() < 1e-12 * h, "z {}", c[Z] - exact[Z]);
        assert!((c[R] - exact[R]).abs() < 1e-12 * h, "r {}", c[R] - exact[R]);
    }

    #[test]
    fn centroid_of_a_triangle_is_the_vertex_mean() {
        let (area, c) = polygon_area_centroid([[0.3, 0.1], [0.5, 0.1], [0.3, 0.4]]);
        assert!((area - 0.03).abs() < 1e-15);
        assert!((c[Z] - 1.1 / 3.0).abs() < 1e-15 && (c[R] - 0.2).abs() < 1e-15);
    }
}
