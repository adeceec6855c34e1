//! `-fvm::laplacian(gamma, psi)`: diffusion with a face diffusivity `gamma` (Pa s for momentum).
//!
//! The orthogonal part `gamma_f (S.S / S.d) (psi_N - psi_P)` is implicit; the non-orthogonal part
//! `gamma_f grad(psi)_f . T_f` (over-relaxed decomposition, Jasak 1996) is an explicit source.
//! The sign makes a positive diagonal: the term is `-div(gamma grad psi)` on the left-hand side.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::{Coefficients, FvMatrix, FvVectorMatrix};
use geometry::{R, Z};

/// Adds `-laplacian(gamma, psi)` to `m`; `grad` is the cell gradient of `psi`, read only on
/// non-orthogonal faces (it may be empty on an orthogonal mesh).
pub fn diffusion(mesh: &FvMesh, gamma: &[f64], psi: &Field, grad: &[[f64; 2]], m: &mut FvMatrix) {
    diffusion_into(mesh, gamma, [psi], Some([grad]), m.coefficients());
}

/// Adds `-laplacian(gamma, u)` of the vector `u = (u_z, u_r)` to `m`: the orthogonal
/// coefficients once, the non-orthogonal correction and the boundary terms per component.
pub fn vector_diffusion(
    mesh: &FvMesh,
    gamma: &[f64],
    u: &[Field; 2],
    grad: [&[[f64; 2]]; 2],
    m: &mut FvVectorMatrix,
) {
    diffusion_into(mesh, gamma, [&u[Z], &u[R]], Some(grad), m.coefficients());
}

/// Adds `-laplacian(gamma, psi)` without the non-orthogonal correction (the pressure
/// correction's operator, whose correction is dropped as in SIMPLE without non-orthogonal
/// correctors).
pub fn orthogonal_diffusion(mesh: &FvMesh, gamma: &[f64], psi: &Field, m: &mut FvMatrix) {
    diffusion_into(mesh, gamma, [psi], None, m.coefficients());
}

/// `-laplacian(gamma, psi_c)` for the `K` components that share the coefficients of `m`, with
/// the non-orthogonal correction when `grad` is given.
fn diffusion_into<const K: usize>(
    mesh: &FvMesh,
    gamma: &[f64],
    psi: [&Field; K],
    grad: Option<[&[[f64; 2]]; K]>,
    m: Coefficients<'_, K>,
) {
    let Coefficients {
        mut diag,
        upper,
        lower,
        source,
    } = m;
    // The implicit `gamma_f (S.S / S.d) (psi_N - psi_P)` on internal faces.
    for (f, p, n) in mesh.internal_faces() {
        let a = gamma[f] * mesh.diffusion_factor[f];
        upper[f] -= a;
        lower[f] -= a;
        for d in diag.iter_mut() {
            d[p] += a;
            d[n] += a;
        }
    }
    // The explicit `gamma_f grad(psi)_f . T_f` on the non-orthogonal faces.
    if let Some(grad) = grad {
        for c in 0..K {
            for &f in &mesh.non_orthogonal_faces {
                let (p, n) = mesh.cells_of(f);
                let t = mesh.non_orthogonal[f];
                let gz = mesh.interpolate(f, grad[c][p][Z], grad[c][n][Z]);
                let gr = mesh.interpolate(f, grad[c][p][R], grad[c][n][R]);
                let correction = gamma[f] * (gz * t[Z] + gr * t[R]);
                source[c][p] += correction;
                source[c][n] -= correction;
            }
        }
    }
    // Boundary faces through each condition's gradient coefficients.
    let ni = mesh.n_internal();
    let (gamma_b, factor_b) = (&gamma[ni..], &mesh.diffusion_factor[ni..]);
    for c in 0..K {
        debug_assert_eq!(psi[c].conditions.len(), mesh.boundary_cells.len());
        for ((b, p), condition) in mesh.boundary_faces().zip(&psi[c].conditions) {
            let (gic, gbc) = condition.gradient_coeffs();
            let a = gamma_b[b] * factor_b[b];
            diag[c][p] -= a * gic;
            source[c][p] += a * gbc;
        }
    }
}
