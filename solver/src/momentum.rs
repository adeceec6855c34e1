//! The momentum predictor: one scalar equation per velocity component,
//!
//! ```text
//! div(phi, u_c) - laplacian(mu_eff, u_c) [+ 2 mu_eff u_r / r^2]_(c = r)
//!     == -grad(p)_c + div(mu_eff (grad u)^T)_c
//! ```
//!
//! per radian of revolution. The bracket is the hoop stress `-tau_thetatheta / r` of the radial
//! equation, implicit because it is a sink. The transposed-gradient term completes the stress
//! tensor `mu_eff (grad u + grad u^T)` explicitly; with it the hoop term is the full `2 mu u_r/r^2`
//! (for constant viscosity it adds back `mu u_r / r^2`, giving the vector Laplacian's `-mu u_r/r^2`).

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
use crate::settings::ConvectionScheme;
use crate::terms::{convection, diffusion, explicit_source, implicit_source};
use geometry::{R, Z};

/// What the momentum equation of one component needs from the current state.
pub struct MomentumInputs<'a> {
    /// Face mass flux, kg/s per radian.
    pub phi: &'a [f64],
    /// Velocity components (u_z, u_r).
    pub u: &'a [Field; 2],
    /// Cell gradients of (u_z, u_r).
    pub grad_u: [&'a [[f64; 2]]; 2],
    /// Cell pressure gradient, Pa/m.
    pub grad_p: &'a [[f64; 2]],
    /// Effective dynamic viscosity per face, Pa s.
    pub mu_face: &'a [f64],
    /// Effective dynamic viscosity per cell, Pa s.
    pub mu_cell: &'a [f64],
    /// Convection scheme.
    pub scheme: ConvectionScheme,
}

/// Assembles the (unrelaxed) momentum matrix of component `c` (`Z` or `R`) into `m`.
pub fn assemble(mesh: &FvMesh, inputs: &MomentumInputs, c: usize, m: &mut FvMatrix) {
    m.clear();
    let g = &mesh.mesh;
    convection(
        mesh,
        inputs.phi,
        &inputs.u[c],
        inputs.grad_u[c],
        inputs.scheme,
        m,
    );
    diffusion(mesh, inputs.mu_face, &inputs.u[c], inputs.grad_u[c], m);
    if c == R {
        let hoop = (0..g.n_cells()).map(|i| {
            let r = g.cell_centre[i][R];
            2.0 * inputs.mu_cell[i] * g.cell_volume[i] / (r * r)
        });
        implicit_source(m, hoop);
    }
    let pressure = (0..g.n_cells()).map(|i| -inputs.grad_p[i][c] * g.cell_volume[i]);
    explicit_source(m, pressure);
    let transpose = stress_transpose(mesh, inputs.mu_face, inputs.grad_u, c);
    explicit_source(m, transpose.into_iter());
}

/// `div(mu_eff (grad u)^T)` for component `c`: `sum_f mu_f sum_d (d u_d / d x_c)_f S_f,d` per cell.
fn stress_transpose(
    mesh: &FvMesh,
    mu_face: &[f64],
    grad_u: [&[[f64; 2]]; 2],
    c: usize,
) -> Vec<f64> {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let s = &g.face_area_vector;
    let mut out = vec![0.0; g.n_cells()];
    for (f, o, n) in mesh.internal_faces() {
        let dz = mesh.interpolate(f, grad_u[Z][o][c], grad_u[Z][n][c]);
        let dr = mesh.interpolate(f, grad_u[R][o][c], grad_u[R][n][c]);
        let flux = mu_face[f] * (dz * s[f][Z] + dr * s[f][R]);
        out[o] += flux;
        out[n] -= flux;
    }
    for (b, o) in mesh.boundary_faces() {
        let f = ni + b;
        let (dz, dr) = (grad_u[Z][o][c], grad_u[R][o][c]);
        out[o] += mu_face[f] * (dz * s[f][Z] + dr * s[f][R]);
    }
    out
}
