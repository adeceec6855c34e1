//! `-fvm::laplacian(gamma, psi)`: diffusion with a face diffusivity `gamma` (Pa s for momentum).
//!
//! The orthogonal part `gamma_f (S.S / S.d) (psi_N - psi_P)` is implicit; the non-orthogonal part
//! `gamma_f grad(psi)_f . T_f` (over-relaxed decomposition, Jasak 1996) is an explicit source.
//! The sign makes a positive diagonal: the term is `-div(gamma grad psi)` on the left-hand side.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
use geometry::{R, Z};

/// Adds `-laplacian(gamma, psi)` to `m`; `grad` is the cell gradient of `psi`, read only on
/// non-orthogonal faces (it may be empty on an orthogonal mesh).
pub fn diffusion(mesh: &FvMesh, gamma: &[f64], psi: &Field, grad: &[[f64; 2]], m: &mut FvMatrix) {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    for f in 0..ni {
        let (p, n) = (g.owner[f], g.neighbour[f]);
        let a = gamma[f] * mesh.diffusion_factor[f];
        m.diag[p] += a;
        m.diag[n] += a;
        m.upper[f] -= a;
        m.lower[f] -= a;
    }
    for &f in &mesh.non_orthogonal_faces {
        let (p, n) = (g.owner[f], g.neighbour[f]);
        let t = mesh.non_orthogonal[f];
        let gz = mesh.interpolate(f, grad[p][Z], grad[n][Z]);
        let gr = mesh.interpolate(f, grad[p][R], grad[n][R]);
        let correction = gamma[f] * (gz * t[Z] + gr * t[R]);
        m.source[p] += correction;
        m.source[n] -= correction;
    }
    for f in ni..g.n_faces() {
        let (gic, gbc) = psi.conditions[f - ni].gradient_coeffs();
        let a = gamma[f] * mesh.diffusion_factor[f];
        let p = g.owner[f];
        m.diag[p] -= a * gic;
        m.source[p] += a * gbc;
    }
}
