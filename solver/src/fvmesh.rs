//! Finite-volume geometry derived once from the mesh.
//!
//! For an internal face f between owner P and neighbour N (Moukalled et al. ch. 8-9):
//! `d = C_N - C_P`; the linear interpolation weight of the owner
//! `w = |S.(C_N - C_f)| / (|S.(C_f - C_P)| + |S.(C_N - C_f)|)`; and the over-relaxed split
//! `S = E + T` with `E = (S.S / S.d) d`, so that the orthogonal diffusion coefficient is
//! `|E| / |d| = S.S / S.d` and `T` carries the non-orthogonal correction. For a boundary face
//! `d = C_f - C_P` and the coefficient is `|S| / (d.n)` (the normal distance).

use geometry::{Mesh, R, Z};
use rstar::primitives::{GeomWithData, Line};
use rstar::{PointDistance, RTree};

/// A mesh with its finite-volume face geometry.
#[derive(Debug, Clone)]
pub struct FvMesh {
    /// The underlying mesh.
    pub mesh: Mesh,
    /// Owner interpolation weight per internal face.
    pub weight: Vec<f64>,
    /// Owner-to-neighbour (internal) or owner-to-face-centre (boundary) vector, m.
    pub delta: Vec<[f64; 2]>,
    /// Orthogonal diffusion geometry factor per face, m/rad: `S.S / S.d`, or `|S| / (d.n)` on boundaries.
    pub diffusion_factor: Vec<f64>,
    /// Non-orthogonal part `T = S - E` of each internal face area vector, m^2/rad.
    pub non_orthogonal: Vec<[f64; 2]>,
    /// Normal distance from the owner centre to each boundary face, m (index `f - n_internal`).
    pub wall_distance: Vec<f64>,
    /// Owner and neighbour of each internal face as 32-bit cell indices (the mesh keeps usize):
    /// the per-iteration face loops stream 8 bytes of addressing a face instead of 16. The mesher stops at
    /// 2e6 cells ([`geometry::blocks::MAX_CELLS`]), far below 2^32.
    pub face_cells: Vec<[u32; 2]>,
    /// Owner cell of each boundary face as a 32-bit index (index `f - n_internal`).
    pub boundary_cells: Vec<u32>,
    /// Internal faces with a non-orthogonal part (`|T_f| > 1e-9 |S_f|`): the only faces whose
    /// explicit diffusion correction is not zero.
    pub non_orthogonal_faces: Vec<usize>,
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[Z] * b[Z] + a[R] * b[R]
}

impl FvMesh {
    /// Derives the face geometry of `mesh`.
    pub fn new(mesh: Mesh) -> FvMesh {
        let nf = mesh.n_faces();
        let ni = mesh.n_internal();
        let mut weight = Vec::with_capacity(ni);
        let mut delta = Vec::with_capacity(nf);
        let mut diffusion_factor = Vec::with_capacity(nf);
        let mut non_orthogonal = Vec::with_capacity(ni);
        let mut wall_distance = Vec::with_capacity(nf - ni);
        for f in 0..nf {
            let s = mesh.face_area_vector[f];
            let n = mesh.face_normal[f];
            let cp = mesh.cell_centre[mesh.owner[f]];
            let cf = mesh.face_centre[f];
            if f < ni {
                let cn = mesh.cell_centre[mesh.neighbour[f]];
                let d = [cn[Z] - cp[Z], cn[R] - cp[R]];
                let dp = dot(n, [cf[Z] - cp[Z], cf[R] - cp[R]]).abs();
                let dn = dot(n, [cn[Z] - cf[Z], cn[R] - cf[R]]).abs();
                weight.push(dn / (dp + dn));
                let ss = dot(s, s);
                let sd = dot(s, d);
                let e_scale = if sd != 0.0 { ss / sd } else { 0.0 };
                diffusion_factor.push(e_scale);
                non_orthogonal.push([s[Z] - e_scale * d[Z], s[R] - e_scale * d[R]]);
                delta.push(d);
            } else {
                let d = [cf[Z] - cp[Z], cf[R] - cp[R]];
                let dn = dot(n, d);
                diffusion_factor.push(mesh.face_area[f] / dn);
                wall_distance.push(dn);
                delta.push(d);
            }
        }
        // A face is orthogonal when |T_f| is round-off. The cut lies far above the round-off of
        // exact rectangles (vertex-relative centroids; the test below checks a fine seed port),
        // and misjudging a face only costs time: a face kept in the list gets the explicit
        // correction with its tiny T_f, a face left out loses a correction of that size.
        let non_orthogonal_faces = (0..ni)
            .filter(|&f| {
                non_orthogonal[f][Z].hypot(non_orthogonal[f][R]) > 1e-9 * mesh.face_area[f]
            })
            .collect();
        let index = |c: usize| u32::try_from(c).expect("cell index fits in u32");
        let face_cells = (0..ni)
            .map(|f| [index(mesh.owner[f]), index(mesh.neighbour[f])])
            .collect();
        let boundary_cells = mesh.owner[ni..].iter().map(|&c| index(c)).collect();
        FvMesh {
            face_cells,
            boundary_cells,
            mesh,
            weight,
            delta,
            diffusion_factor,
            non_orthogonal,
            wall_distance,
            non_orthogonal_faces,
        }
    }

    /// Distance from each cell centre to the nearest of the boundary faces `faces` (straight
    /// segments in the meridian plane), m: the wall distance of the SST blending functions and
    /// the near-wall models. An R*-tree of the segments makes it `O(n log w)`.
    pub fn nearest_face_distance(&self, faces: &[usize]) -> Vec<f64> {
        let g = &self.mesh;
        let segments: Vec<Line<[f64; 2]>> = faces
            .iter()
            .map(|&f| {
                let [a, b] = g.face_points[f];
                Line::new(g.points[a], g.points[b])
            })
            .collect();
        let tree = RTree::bulk_load(segments);
        g.cell_centre
            .iter()
            .map(|c| {
                tree.nearest_neighbor(*c)
                    .map_or(f64::INFINITY, |l| l.distance_2(c).sqrt())
            })
            .collect()
    }

    /// For each point (z, r), the cell of this mesh whose centre is nearest (an R*-tree of the
    /// centres): how a state solved on this mesh is carried onto another mesh of the outline.
    pub fn nearest_cells(&self, points: &[[f64; 2]]) -> Vec<usize> {
        let centres: Vec<GeomWithData<[f64; 2], usize>> = self
            .mesh
            .cell_centre
            .iter()
            .enumerate()
            .map(|(i, c)| GeomWithData::new(*c, i))
            .collect();
        let tree = RTree::bulk_load(centres);
        points
            .iter()
            .map(|p| tree.nearest_neighbor(*p).map_or(0, |c| c.data))
            .collect()
    }

    /// True when no internal face has a non-orthogonal part (diffusion needs no gradients).
    pub fn is_orthogonal(&self) -> bool {
        self.non_orthogonal_faces.is_empty()
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.mesh.n_cells()
    }

    /// Number of internal faces.
    pub fn n_internal(&self) -> usize {
        self.mesh.n_internal()
    }

    /// Internal faces as `(f, owner, neighbour)`, in face order (sorted by owner).
    #[inline]
    pub fn internal_faces(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        self.face_cells
            .iter()
            .enumerate()
            .map(|(f, &[o, n])| (f, o as usize, n as usize))
    }

    /// Boundary faces as `(b, owner)`, `b = f - n_internal`.
    #[inline]
    pub fn boundary_faces(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.boundary_cells
            .iter()
            .enumerate()
            .map(|(b, &o)| (b, o as usize))
    }

    /// Owner and neighbour of internal face `f`.
    #[inline]
    pub fn cells_of(&self, f: usize) -> (usize, usize) {
        let [o, n] = self.face_cells[f];
        (o as usize, n as usize)
    }

    /// Linear interpolation of a cell quantity to internal face `f`.
    #[inline]
    pub fn interpolate(&self, f: usize, owner_value: f64, neighbour_value: f64) -> f64 {
        let w = self.weight[f];
        w * owner_value + (1.0 - w) * neighbour_value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{MeshControls, Outline, PortEnd};

    #[test]
    fn the_rectangular_cells_of_a_fine_square_edged_port_have_no_non_orthogonal_face() {
        // The seed sudden port is meshed with exact rectangles: T = S - E must vanish on every
        // face (to the 1e-9 |S| cut), also at 71k cells where cells are 1e3 times smaller than
        // their distance from the origin (with absolute-coordinate centroids, 18 % of the faces
        // showed |T| up to 5e-6 |S|).
        let o = Outline::port(
            0.16,
            0.022,
            0.205,
            0.0027,
            0.0027,
            PortEnd::Sudden,
            PortEnd::Sudden,
        )
        .unwrap();
        let controls = MeshControls {
            radial_cells: 80,
            ..MeshControls::default()
        };
        let mesh = FvMesh::new(Mesh::build(&o, &controls).unwrap());
        assert!(mesh.n_cells() > 50_000, "{} cells", mesh.n_cells());
        assert!(
            mesh.is_orthogonal(),
            "{} of {} faces non-orthogonal",
            mesh.non_orthogonal_faces.len(),
            mesh.n_internal()
        );
    }

    #[test]
    fn the_32_bit_addressing_is_the_mesh_addressing() {
        let cone = PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        };
        let o = Outline::port(0.16, 0.022, 0.1, 0.003, 0.003, cone, PortEnd::Sudden).unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        let g = &mesh.mesh;
        assert_eq!(mesh.face_cells.len(), g.n_internal());
        assert_eq!(mesh.boundary_cells.len(), g.n_faces() - g.n_internal());
        for (f, o, n) in mesh.internal_faces() {
            assert_eq!((o, n), (g.owner[f], g.neighbour[f]), "face {f}");
            assert!(o < n, "face {f}: owner {o} neighbour {n}");
        }
        for (b, o) in mesh.boundary_faces() {
            assert_eq!(o, g.owner[g.n_internal() + b], "boundary face {b}");
        }
    }

    #[test]
    fn the_nearest_wall_distance_is_the_distance_to_the_nearest_wall_segment() {
        // A pipe: the distance to its wall patch is R - r at every cell centre (the ends are
        // not walls).
        let pipe = Outline::pipe(0.04, 0.2).unwrap();
        let mesh = FvMesh::new(Mesh::build(&pipe, &MeshControls::default()).unwrap());
        let g = &mesh.mesh;
        let wall: Vec<usize> = g
            .patches
            .iter()
            .filter(|p| p.kind == geometry::PatchKind::PortWall)
            .flat_map(|p| p.faces())
            .collect();
        assert!(!wall.is_empty());
        let y = mesh.nearest_face_distance(&wall);
        for (c, y) in y.iter().enumerate() {
            let exact = 0.02 - g.cell_centre[c][R];
            assert!((y - exact).abs() < 1e-12, "cell {c}: {y} vs {exact}");
        }
        // A coned port: the brute-force minimum of the point-segment distance over every wall
        // face of both wall patches.
        let cone = PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        };
        let o = Outline::port(0.16, 0.022, 0.1, 0.003, 0.003, cone, PortEnd::Sudden).unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        let g = &mesh.mesh;
        let wall: Vec<usize> = g
            .patches
            .iter()
            .filter(|p| {
                matches!(
                    p.kind,
                    geometry::PatchKind::PortWall | geometry::PatchKind::Sleeve
                )
            })
            .flat_map(|p| p.faces())
            .collect();
        let y = mesh.nearest_face_distance(&wall);
        let segment = |p: [f64; 2], f: usize| {
            let [a, b] = g.face_points[f].map(|i| g.points[i]);
            let ab = [b[Z] - a[Z], b[R] - a[R]];
            let ap = [p[Z] - a[Z], p[R] - a[R]];
            let t = (dot(ab, ap) / dot(ab, ab)).clamp(0.0, 1.0);
            (ap[Z] - t * ab[Z]).hypot(ap[R] - t * ab[R])
        };
        for (c, y) in y.iter().enumerate() {
            let brute = wall
                .iter()
                .map(|&f| segment(g.cell_centre[c], f))
                .fold(f64::INFINITY, f64::min);
            assert!((y - brute).abs() < 1e-12, "cell {c}: {y} vs {brute}");
        }
    }
}
