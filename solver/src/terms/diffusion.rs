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
    orthogonal_part(mesh, gamma, m);
    non_orthogonal_correction(mesh, gamma, grad, m);
    boundary_part(mesh, gamma, psi, m);
}

/// Adds `-laplacian(gamma, psi)` without the non-orthogonal correction (the pressure
/// correction's operator, whose correction is dropped as in SIMPLE without non-orthogonal
/// correctors).
pub fn orthogonal_diffusion(mesh: &FvMesh, gamma: &[f64], psi: &Field, m: &mut FvMatrix) {
    orthogonal_part(mesh, gamma, m);
    boundary_part(mesh, gamma, psi, m);
}

/// The implicit `gamma_f (S.S / S.d) (psi_N - psi_P)` on internal faces.
fn orthogonal_part(mesh: &FvMesh, gamma: &[f64], m: &mut FvMatrix) {
    for (f, p, n) in mesh.internal_faces() {
        let a = gamma[f] * mesh.diffusion_factor[f];
        m.diag[p] += a;
        m.diag[n] += a;
        m.upper[f] -= a;
        m.lower[f] -= a;
    }
}

/// The explicit `gamma_f grad(psi)_f . T_f` on the non-orthogonal faces.
fn non_orthogonal_correction(mesh: &FvMesh, gamma: &[f64], grad: &[[f64; 2]], m: &mut FvMatrix) {
    for &f in &mesh.non_orthogonal_faces {
        let (p, n) = mesh.cells_of(f);
        let t = mesh.non_orthogonal[f];
        let gz = mesh.interpolate(f, grad[p][Z], grad[n][Z]);
        let gr = mesh.interpolate(f, grad[p][R], grad[n][R]);
        let correction = gamma[f] * (gz * t[Z] + gr * t[R]);
        m.source[p] += correction;
        m.source[n] -= correction;
    }
}

/// Boundary faces through each condition's gradient coefficients.
fn boundary_part(mesh: &FvMesh, gamma: &[f64], psi: &Field, m: &mut FvMatrix) {
    let ni = mesh.n_internal();
    debug_assert_eq!(psi.conditions.len(), mesh.boundary_cells.len());
    let (gamma_b, factor_b) = (&gamma[ni..], &mesh.diffusion_factor[ni..]);
    for ((b, p), condition) in mesh.boundary_faces().zip(&psi.conditions) {
        let (gic, gbc) = condition.gradient_coeffs();
        let a = gamma_b[b] * factor_b[b];
        m.diag[p] -= a * gic;
        m.source[p] += a * gbc;
    }
}
