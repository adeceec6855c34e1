//! The pressure-correction half of SIMPLE(C) with Rhie-Chow face fluxes.
//!
//! Face mass flux from the predicted velocities (Rhie & Chow 1983, with Majumdar's 1988
//! under-relaxation correction so the converged answer depends neither on `relax_u` nor on a
//! pseudo time step; `beta` is the share of `a_P` they add, `1 - alpha_u` for relaxation alone):
//!
//! ```text
//! phi*_f = rho [ ubar_f . S_f - D_f ( (S.S/S.d)(p_N - p_P) - gradbar(p)_f . E_f ) ]
//!          + beta_f (phi_f^old - rho ubar_f^old . S_f),          D = V / a_P
//! ```
//!
//! The correction `p'` solves `-laplacian(rho D^c, p') = -div(phi*)` with `D^c = V / a_P` (SIMPLE)
//! or `V / (a_P - sum |a_N|)` (SIMPLEC), using the orthogonal part of the face gradient only; the
//! fluxes are corrected with *the same* operator, `phi = phi* - rho D^c_f (S.S/S.d)(p'_N - p'_P)`,
//! so after the correction every cell balances to the linear solver's tolerance.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
use crate::terms::orthogonal_diffusion;
use geometry::{R, Z};

/// Net mass outflow of every cell, kg/s per radian.
pub fn net_outflow(mesh: &FvMesh, phi: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; mesh.n_cells()];
    for (f, o, n) in mesh.internal_faces() {
        out[o] += phi[f];
        out[n] -= phi[f];
    }
    let phi_b = &phi[mesh.n_internal()..];
    for (b, o) in mesh.boundary_faces() {
        out[o] += phi_b[b];
    }
    out
}

/// `rho ubar_f . S_f`: the interpolated-velocity flux on every face (boundary: face values).
pub fn interpolated_flux(mesh: &FvMesh, rho: f64, u: &[Field; 2]) -> Vec<f64> {
    let s = &mesh.mesh.face_area_vector;
    let internal = mesh.internal_faces().map(|(f, o, n)| {
        let uz = mesh.interpolate(f, u[Z].internal[o], u[Z].internal[n]);
        let ur = mesh.interpolate(f, u[R].internal[o], u[R].internal[n]);
        rho * (uz * s[f][Z] + ur * s[f][R])
    });
    let s_b = &s[mesh.n_internal()..];
    debug_assert_eq!(u[Z].boundary.len(), mesh.boundary_cells.len());
    debug_assert_eq!(u[R].boundary.len(), mesh.boundary_cells.len());
    let boundary = (u[Z].boundary.iter().zip(&u[R].boundary))
        .zip(s_b)
        .map(|((uz, ur), s)| rho * (uz * s[Z] + ur * s[R]));
    internal.chain(boundary).collect()
}

/// Inputs of the Rhie-Chow flux.
pub struct RhieChowInputs<'a> {
    /// Density, kg/m^3.
    pub rho: f64,
    /// Predicted velocity (u_z, u_r).
    pub u: &'a [Field; 2],
    /// Static pressure.
    pub p: &'a Field,
    /// Cell gradient of p.
    pub grad_p: &'a [[f64; 2]],
    /// `V / a_P` per cell with the relaxed a_P, m^3 s/kg (per-radian volume over kg/s per radian).
    pub rau: &'a [f64],
    /// Share of `a_P` the iteration's inertia (relaxation, pseudo time) added, per cell.
    pub inertia: &'a [f64],
    /// Previous corrected face flux and its interpolated-velocity part (Majumdar correction).
    pub previous: Option<(&'a [f64], &'a [f64])>,
    /// Per boundary face: true when the flux floats with a fixed pressure.
    pub pressure_driven: &'a [bool],
}

/// The Rhie-Chow face mass flux `phi*` from predicted velocities.
pub fn rhie_chow_flux(mesh: &FvMesh, x: &RhieChowInputs) -> Vec<f64> {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let mut phi = interpolated_flux(mesh, x.rho, x.u);
    for (f, o, n) in mesh.internal_faces() {
        let d_f = mesh.interpolate(f, x.rau[o], x.rau[n]);
        let e = mesh.delta[f];
        let a = mesh.diffusion_factor[f];
        let gz = mesh.interpolate(f, x.grad_p[o][Z], x.grad_p[n][Z]);
        let gr = mesh.interpolate(f, x.grad_p[o][R], x.grad_p[n][R]);
        let compact = a * (x.p.internal[n] - x.p.internal[o]);
        let smooth = a * (gz * e[Z] + gr * e[R]);
        phi[f] -= x.rho * d_f * (compact - smooth);
        if let Some((phi_old, interp_old)) = x.previous {
            let share = mesh.interpolate(f, x.inertia[o], x.inertia[n]);
            phi[f] += share * (phi_old[f] - interp_old[f]);
        }
    }
    for (b, o) in mesh.boundary_faces() {
        if !x.pressure_driven[b] {
            continue;
        }
        let f = ni + b;
        let s = g.face_area_vector[f];
        let u = [x.u[Z].internal[o], x.u[R].internal[o]];
        let compact = mesh.diffusion_factor[f] * (x.p.boundary[f - ni] - x.p.internal[o]);
        let smooth = x.grad_p[o][Z] * s[Z] + x.grad_p[o][R] * s[R];
        phi[f] = x.rho * (u[Z] * s[Z] + u[R] * s[R] - x.rau[o] * (compact - smooth));
    }
    phi
}

/// Face coefficient `rho D^c_f` of the pressure-correction Laplacian (boundary: owner value).
pub fn correction_diffusivity(mesh: &FvMesh, rho: f64, rau_c: &[f64]) -> Vec<f64> {
    let internal = mesh
        .internal_faces()
        .map(|(f, o, n)| rho * mesh.interpolate(f, rau_c[o], rau_c[n]));
    let boundary = mesh.boundary_cells.iter().map(|&o| rho * rau_c[o as usize]);
    internal.chain(boundary).collect()
}

/// Assembles `-laplacian(rho D^c, p') = -div(phi*)`, pinning `p'` = 0 in `reference_cell` if given.
pub fn assemble_correction(
    mesh: &FvMesh,
    gamma: &[f64],
    p_corr: &Field,
    phi_star: &[f64],
    reference_cell: Option<usize>,
    m: &mut FvMatrix,
) {
    m.clear();
    orthogonal_diffusion(mesh, gamma, p_corr, m);
    for (b, net) in m.source.iter_mut().zip(net_outflow(mesh, phi_star)) {
        *b -= net;
    }
    if let Some(r) = reference_cell {
        for (f, o, n) in mesh.internal_faces() {
            if o == r || n == r {
                m.upper[f] = 0.0;
                m.lower[f] = 0.0;
            }
        }
        m.diag[r] = 1.0;
        m.source[r] = 0.0;
    }
}

/// `phi = phi* - rho D^c_f (S.S/S.d)(p'_N - p'_P)`, the same operator as the correction matrix.
pub fn correct_flux(mesh: &FvMesh, gamma: &[f64], p_corr: &Field, phi: &mut [f64]) {
    let ni = mesh.n_internal();
    for (f, o, n) in mesh.internal_faces() {
        phi[f] -= gamma[f] * mesh.diffusion_factor[f] * (p_corr.internal[n] - p_corr.internal[o]);
    }
    for (b, o) in mesh.boundary_faces() {
        let (gic, gbc) = p_corr.conditions[b].gradient_coeffs();
        let f = ni + b;
        phi[f] -= gamma[f] * mesh.diffusion_factor[f] * (gic * p_corr.internal[o] + gbc);
    }
}
