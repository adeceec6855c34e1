//! The momentum predictor: one vector equation for the velocity components c = z, r,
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
//!
//! Convection and diffusion act on both components alike, so the two equations share their
//! off-diagonal coefficients ([`FvVectorMatrix`], OpenFOAM's fvVectorMatrix): one pass over the
//! faces assembles both, where two scalar equations took two.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::matrix::FvVectorMatrix;
use crate::settings::ConvectionScheme;
use crate::terms::{explicit_source, implicit_source, vector_convection, vector_diffusion};
use geometry::{R, Z};

/// What the momentum equation needs from the current state.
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

/// Assembles the (unrelaxed) momentum equations of both components into `m`.
pub fn assemble(mesh: &FvMesh, inputs: &MomentumInputs, m: &mut FvVectorMatrix) {
    m.clear();
    let g = &mesh.mesh;
    vector_convection(mesh, inputs.phi, inputs.u, inputs.grad_u, inputs.scheme, m);
    vector_diffusion(mesh, inputs.mu_face, inputs.u, inputs.grad_u, m);
    let hoop = (0..g.n_cells()).map(|i| {
        let r = g.cell_centre[i][R];
        2.0 * inputs.mu_cell[i] * g.cell_volume[i] / (r * r)
    });
    implicit_source(&mut m.diag[R], hoop);
    let transpose = stress_transpose(mesh, inputs.mu_face, inputs.grad_u);
    for c in [Z, R] {
        let pressure = (0..g.n_cells()).map(|i| -inputs.grad_p[i][c] * g.cell_volume[i]);
        explicit_source(&mut m.source[c], pressure);
        explicit_source(&mut m.source[c], transpose[c].iter().copied());
    }
}

/// `div(mu_eff (grad u)^T)` of both components in one pass over the faces: for component c,
/// `sum_f mu_f sum_d (d u_d / d x_c)_f S_f,d` per cell.
fn stress_transpose(mesh: &FvMesh, mu_face: &[f64], grad_u: [&[[f64; 2]]; 2]) -> [Vec<f64>; 2] {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let s = &g.face_area_vector;
    let mut out = [vec![0.0; g.n_cells()], vec![0.0; g.n_cells()]];
    for (f, o, n) in mesh.internal_faces() {
        for (c, out) in out.iter_mut().enumerate() {
            let dz = mesh.interpolate(f, grad_u[Z][o][c], grad_u[Z][n][c]);
            let dr = mesh.interpolate(f, grad_u[R][o][c], grad_u[R][n][c]);
            let flux = mu_face[f] * (dz * s[f][Z] + dr * s[f][R]);
            out[o] += flux;
            out[n] -= flux;
        }
    }
    for (b, o) in mesh.boundary_faces() {
        let f = ni + b;
        for (c, out) in out.iter_mut().enumerate() {
            let (dz, dr) = (grad_u[Z][o][c], grad_u[R][o][c]);
            out[o] += mu_face[f] * (dz * s[f][Z] + dr * s[f][R]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use crate::gradient::green_gauss;
    use crate::matrix::FvMatrix;
    use crate::terms::{convection, diffusion};
    use geometry::{Mesh, MeshControls, Outline, PortEnd};

    /// The scalar equation of component `c`, term by term: what the vector equation must hold.
    fn scalar_equation(mesh: &FvMesh, inputs: &MomentumInputs, c: usize) -> FvMatrix {
        let g = &mesh.mesh;
        let mut m = FvMatrix::zeros(mesh);
        let (u, grad) = (&inputs.u[c], inputs.grad_u[c]);
        convection(mesh, inputs.phi, u, grad, inputs.scheme, &mut m);
        diffusion(mesh, inputs.mu_face, u, grad, &mut m);
        if c == R {
            let hoop = (0..g.n_cells())
                .map(|i| 2.0 * inputs.mu_cell[i] * g.cell_volume[i] / g.cell_centre[i][R].powi(2));
            implicit_source(&mut m.diag, hoop);
        }
        let pressure = (0..g.n_cells()).map(|i| -inputs.grad_p[i][c] * g.cell_volume[i]);
        explicit_source(&mut m.source, pressure);
        let transpose = stress_transpose(mesh, inputs.mu_face, inputs.grad_u);
        explicit_source(&mut m.source, transpose[c].iter().copied());
        m
    }

    #[test]
    fn each_component_of_the_vector_equation_is_its_scalar_equation() {
        // A conical port (non-orthogonal faces: the explicit correction is read), a swirling
        // velocity with different boundary conditions per component, every component-wise scheme: the shared
        // off-diagonals and each component's diagonal and source are those of the scalar
        // equation, operation for operation (the explicit transpose term is the same function in
        // both).
        let cone = PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        };
        let o = Outline::port(0.16, 0.022, 0.1, 0.003, 0.003, cone, PortEnd::Sudden).unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        assert!(!mesh.is_orthogonal());
        let g = &mesh.mesh;
        let nb = g.n_faces() - g.n_internal();
        let conditions = |fixed_every: usize| {
            (0..nb)
                .map(|b| match b % fixed_every {
                    0 => Condition::ZeroGradient,
                    _ => Condition::FixedValue(0.01 * (b % 7) as f64),
                })
                .collect::<Vec<_>>()
        };
        let mut u = [
            Field::new(&mesh, 0.0, conditions(3)),
            Field::new(&mesh, 0.0, conditions(2)),
        ];
        for (i, x) in g.cell_centre.iter().enumerate() {
            u[Z].internal[i] = (40.0 * x[Z]).sin() + 3.0 * x[R];
            u[R].internal[i] = x[R] * (25.0 * x[Z]).cos() + 1e-3 * (i % 5) as f64;
        }
        u[Z].update_boundary(&mesh);
        u[R].update_boundary(&mesh);
        let grad_u = [green_gauss(&mesh, &u[Z]), green_gauss(&mesh, &u[R])];
        let phi: Vec<f64> = (0..g.n_faces())
            .map(|f| 1e-4 * ((f % 11) as f64 - 5.0))
            .collect();
        let grad_p: Vec<[f64; 2]> = (0..g.n_cells())
            .map(|i| [(i % 3) as f64, -((i % 4) as f64)])
            .collect();
        let mu_face: Vec<f64> = (0..g.n_faces())
            .map(|f| 1e-3 * (1.0 + (f % 9) as f64))
            .collect();
        let mu_cell: Vec<f64> = (0..g.n_cells())
            .map(|i| 1e-3 * (1.0 + (i % 4) as f64))
            .collect();
        // Van Leer is left out: it limits the velocity vector with one limiter per face
        // (OpenFOAM's vanLeerV), so its components are coupled by design.
        for scheme in [
            ConvectionScheme::Upwind,
            ConvectionScheme::LinearUpwind,
            ConvectionScheme::LimitedLinearUpwind,
            ConvectionScheme::Central,
        ] {
            let inputs = MomentumInputs {
                phi: &phi,
                u: &u,
                grad_u: [&grad_u[Z], &grad_u[R]],
                grad_p: &grad_p,
                mu_face: &mu_face,
                mu_cell: &mu_cell,
                scheme,
            };
            let mut m = FvVectorMatrix::zeros(&mesh);
            assemble(&mesh, &inputs, &mut m);
            for c in [Z, R] {
                let scalar = scalar_equation(&mesh, &inputs, c);
                assert_eq!(m.upper, scalar.upper, "{scheme:?} upper");
                assert_eq!(m.lower, scalar.lower, "{scheme:?} lower");
                assert_eq!(m.diag[c], scalar.diag, "{scheme:?} diag {c}");
                assert_eq!(m.source[c], scalar.source, "{scheme:?} source {c}");
            }
            assert_ne!(m.diag[Z], m.diag[R], "the components' diagonals differ");
        }
    }
}
