//! `fvm::div(phi, psi)`: convection by the face mass flux `phi` (kg/s per radian).
//!
//! First-order upwind is implicit; the chosen higher-order scheme enters by deferred correction
//! (Khosla & Rubin 1974): `b_P -= phi_f (psi_f^HO - psi_f^UD)`, which converges to the high-order
//! solution while the matrix stays an M-matrix.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::{Coefficients, FvMatrix, FvVectorMatrix};
use crate::settings::ConvectionScheme;
use geometry::{R, Z};

/// Adds `div(phi, psi)` to `m`; `grad` is the cell gradient of `psi` (for linear upwind).
pub fn convection(
    mesh: &FvMesh,
    phi: &[f64],
    psi: &Field,
    grad: &[[f64; 2]],
    scheme: ConvectionScheme,
    m: &mut FvMatrix,
) {
    convection_into(mesh, phi, [psi], [grad], scheme, m.coefficients());
}

/// Adds `div(phi, u)` of the vector `u = (u_z, u_r)` to `m`: the upwind coefficients once and
/// the deferred correction of both components in one pass over the internal faces, then the
/// boundary terms per component.
pub fn vector_convection(
    mesh: &FvMesh,
    phi: &[f64],
    u: &[Field; 2],
    grad: [&[[f64; 2]]; 2],
    scheme: ConvectionScheme,
    m: &mut FvVectorMatrix,
) {
    convection_into(mesh, phi, [&u[Z], &u[R]], grad, scheme, m.coefficients());
}

/// `div(phi, psi_c)` for the `K` components that share the coefficients of `m`.
fn convection_into<const K: usize>(
    mesh: &FvMesh,
    phi: &[f64],
    psi: [&Field; K],
    grad: [&[[f64; 2]]; K],
    scheme: ConvectionScheme,
    m: Coefficients<'_, K>,
) {
    let ni = mesh.n_internal();
    let limiter: [Vec<f64>; K] = std::array::from_fn(|c| match scheme {
        ConvectionScheme::LimitedLinearUpwind => barth_jespersen(mesh, psi[c], grad[c]),
        _ => Vec::new(),
    });
    let Coefficients {
        diag,
        upper,
        lower,
        source,
    } = m;
    for (f, p, n) in mesh.internal_faces() {
        let flux = phi[f];
        upper[f] += flux.min(0.0);
        lower[f] -= flux.max(0.0);
        let (upwind, downwind) = if flux >= 0.0 { (p, n) } else { (n, p) };
        let face = FaceStencil {
            f,
            upwind,
            downwind,
        };
        for c in 0..K {
            diag[c][p] += flux.max(0.0);
            diag[c][n] += (-flux).max(0.0);
            let (psi_ud, psi_ho) = face_values(mesh, face, psi[c], grad[c], &limiter[c], scheme);
            let correction = flux * (psi_ho - psi_ud);
            source[c][p] -= correction;
            source[c][n] += correction;
        }
    }
    let phi_b = &phi[ni..];
    for c in 0..K {
        debug_assert_eq!(psi[c].conditions.len(), mesh.boundary_cells.len());
        for ((b, p), condition) in mesh.boundary_faces().zip(&psi[c].conditions) {
            let (vic, vbc) = condition.value_coeffs();
            diag[c][p] += phi_b[b] * vic;
            source[c][p] -= phi_b[b] * vbc;
        }
    }
}

/// An internal face with its upwind and downwind cells.
#[derive(Clone, Copy)]
struct FaceStencil {
    f: usize,
    upwind: usize,
    downwind: usize,
}

/// The upwind and the high-order face value of `psi` on `face`.
#[inline(always)]
fn face_values(
    mesh: &FvMesh,
    face: FaceStencil,
    psi: &Field,
    grad: &[[f64; 2]],
    limiter: &[f64],
    scheme: ConvectionScheme,
) -> (f64, f64) {
    let g = &mesh.mesh;
    let FaceStencil {
        f,
        upwind,
        downwind,
    } = face;
    let psi_ud = psi.internal[upwind];
    let psi_ho = match scheme {
        ConvectionScheme::Upwind => psi_ud,
        ConvectionScheme::LinearUpwind => {
            let (xf, xu) = (g.face_centre[f], g.cell_centre[upwind]);
            psi_ud + grad[upwind][Z] * (xf[Z] - xu[Z]) + grad[upwind][R] * (xf[R] - xu[R])
        }
        ConvectionScheme::LimitedLinearUpwind => {
            let (xf, xu) = (g.face_centre[f], g.cell_centre[upwind]);
            let delta = grad[upwind][Z] * (xf[Z] - xu[Z]) + grad[upwind][R] * (xf[R] - xu[R]);
            psi_ud + limiter[upwind] * delta
        }
        ConvectionScheme::VanLeer => {
            let jump = psi.internal[downwind] - psi_ud;
            if jump.abs() <= 1e-300 {
                psi_ud
            } else {
                let (xd, xu) = (g.cell_centre[downwind], g.cell_centre[upwind]);
                let slope = grad[upwind][Z] * (xd[Z] - xu[Z]) + grad[upwind][R] * (xd[R] - xu[R]);
                let r = 2.0 * slope / jump - 1.0;
                psi_ud + 0.5 * (r + r.abs()) / (1.0 + r.abs()) * jump
            }
        }
        ConvectionScheme::Central => {
            let (p, n) = mesh.cells_of(f);
            mesh.interpolate(f, psi.internal[p], psi.internal[n])
        }
    };
    (psi_ud, psi_ho)
}

/// Barth-Jespersen limiter per cell: the largest factor in [0, 1] for which the linear
/// reconstruction `psi_P + l grad(psi)_P . (x_f - x_P)` on every face of P stays within the range
/// of P and its face neighbours (boundary face values included).
pub fn barth_jespersen(mesh: &FvMesh, psi: &Field, grad: &[[f64; 2]]) -> Vec<f64> {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let n = g.n_cells();
    let mut lo = psi.internal.clone();
    let mut hi = psi.internal.clone();
    for f in 0..g.n_faces() {
        let o = g.owner[f];
        let other = if f < ni {
            psi.internal[g.neighbour[f]]
        } else {
            psi.boundary[f - ni]
        };
        lo[o] = lo[o].min(other);
        hi[o] = hi[o].max(other);
        if f < ni {
            let nb = g.neighbour[f];
            lo[nb] = lo[nb].min(psi.internal[o]);
            hi[nb] = hi[nb].max(psi.internal[o]);
        }
    }
    let mut limiter = vec![1.0f64; n];
    let mut limit = |c: usize, xf: [f64; 2]| {
        let xc = g.cell_centre[c];
        let delta = grad[c][Z] * (xf[Z] - xc[Z]) + grad[c][R] * (xf[R] - xc[R]);
        let room = if delta > 0.0 {
            hi[c] - psi.internal[c]
        } else {
            lo[c] - psi.internal[c]
        };
        if delta.abs() > 1e-300 {
            limiter[c] = limiter[c].min((room / delta).clamp(0.0, 1.0));
        }
    };
    for f in 0..g.n_faces() {
        limit(g.owner[f], g.face_centre[f]);
        if f < ni {
            limit(g.neighbour[f], g.face_centre[f]);
        }
    }
    limiter
}
