//! `fvm::div(phi, psi)`: convection by the face mass flux `phi` (kg/s per radian).
//!
//! First-order upwind is implicit; the chosen higher-order scheme enters by deferred correction
//! (Khosla & Rubin 1974): `b_P -= phi_f (psi_f^HO - psi_f^UD)`, which converges to the high-order
//! solution while the matrix stays an M-matrix.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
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
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    for f in 0..ni {
        let (p, n) = (g.owner[f], g.neighbour[f]);
        let flux = phi[f];
        m.diag[p] += flux.max(0.0);
        m.upper[f] += flux.min(0.0);
        m.diag[n] += (-flux).max(0.0);
        m.lower[f] -= flux.max(0.0);
        let upwind = if flux >= 0.0 { p } else { n };
        let psi_ud = psi.internal[upwind];
        let psi_ho = match scheme {
            ConvectionScheme::Upwind => psi_ud,
            ConvectionScheme::LinearUpwind => {
                let (xf, xu) = (g.face_centre[f], g.cell_centre[upwind]);
                psi_ud + grad[upwind][Z] * (xf[Z] - xu[Z]) + grad[upwind][R] * (xf[R] - xu[R])
            }
            ConvectionScheme::Central => mesh.interpolate(f, psi.internal[p], psi.internal[n]),
        };
        let correction = flux * (psi_ho - psi_ud);
        m.source[p] -= correction;
        m.source[n] += correction;
    }
    for f in ni..g.n_faces() {
        let (vic, vbc) = psi.conditions[f - ni].value_coeffs();
        let p = g.owner[f];
        m.diag[p] += phi[f] * vic;
        m.source[p] -= phi[f] * vbc;
    }
}
