//! Green-Gauss cell gradients in axisymmetric form.
//!
//! Per radian, `int_V grad(phi) dV = sum_f phi_f S_f - (0, int_A phi dA)`: the second term is the
//! wedge side faces' contribution (their net area vector is `(0, -A)`), approximated as
//! `phi_P A`. With it a uniform field has exactly zero gradient and a field linear in r has
//! exactly its slope when the cell centre is the planar centroid.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use geometry::{R, Z};

/// Gradient (d/dz, d/dr) of `field` in every cell.
pub fn green_gauss(mesh: &FvMesh, field: &Field) -> Vec<[f64; 2]> {
    let m = &mesh.mesh;
    let mut g = vec![[0.0; 2]; m.n_cells()];
    for f in 0..m.n_faces() {
        let s = m.face_area_vector[f];
        let phi_f = field.face_value(mesh, f);
        let o = m.owner[f];
        g[o][Z] += phi_f * s[Z];
        g[o][R] += phi_f * s[R];
        if f < mesh.n_internal() {
            let n = m.neighbour[f];
            g[n][Z] -= phi_f * s[Z];
            g[n][R] -= phi_f * s[R];
        }
    }
    for c in 0..m.n_cells() {
        g[c][R] -= field.internal[c] * m.cell_area[c];
        let v = m.cell_volume[c];
        g[c][Z] /= v;
        g[c][R] /= v;
    }
    g
}
