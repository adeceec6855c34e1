//! The pieces every two-equation model's equations share: the transport terms, the bounded
//! solve, values fixed in wall cells.

use crate::error::SolverError;
use crate::field::Field;
use crate::fvmesh::FvMesh;
use crate::gradient::green_gauss;
use crate::linear::{BiCgStab, KrylovControls};
use crate::matrix::FvMatrix;
use crate::settings::ConvectionScheme;
use crate::terms::{convection, diffusion};
use geometry::{R, Z};

/// Clears `m` and adds the transport part of a turbulence equation,
/// `div(phi, psi) - laplacian(gamma, psi)`.
pub(crate) fn transport(
    mesh: &FvMesh,
    phi: &[f64],
    psi: &Field,
    gamma: &[f64],
    scheme: ConvectionScheme,
    m: &mut FvMatrix,
) {
    let grad = gradient_if_read(mesh, psi, scheme);
    m.clear();
    convection(mesh, phi, psi, &grad, scheme, m);
    diffusion(mesh, gamma, psi, &grad, m);
}

/// Linear-solve controls of the turbulence equations: a reduction by 10 per outer iteration (momentum keeps
/// the default 100). From the length-scale start, on the seed sudden port at 0.01-0.1 m/s, the
/// inlet pressure settles after 53-56 instead of 56-60 iterations and each costs 5 % fewer
/// instructions (callgrind); the conical port settles as before (71-78 iterations), and the
/// answer moves by less than 2e-7.
pub(crate) const TURBULENCE_SOLVE: KrylovControls = KrylovControls {
    tolerance: 1e-14,
    relative_tolerance: 0.1,
    max_iterations: 500,
};

/// Solves `m` for `psi` (BiCGStab-DILU, [`TURBULENCE_SOLVE`]), floors it at `floor` and refreshes
/// its boundary values; returns the equation's normalised residual before the solve.
pub(crate) fn solve_bounded(
    mesh: &FvMesh,
    solver: &mut BiCgStab,
    m: &FvMatrix,
    psi: &mut Field,
    floor: f64,
) -> f64 {
    let residual = solver
        .solve(mesh, m.ldu(), &mut psi.internal, &TURBULENCE_SOLVE)
        .initial_residual;
    bound(&mut psi.internal, floor);
    psi.update_boundary(mesh);
    residual
}

/// The cell gradient of `psi` when the convection `scheme` or the non-orthogonal diffusion
/// correction reads it; empty otherwise (upwind turbulence fields on an orthogonal mesh).
pub(crate) fn gradient_if_read(
    mesh: &FvMesh,
    psi: &Field,
    scheme: ConvectionScheme,
) -> Vec<[f64; 2]> {
    if scheme.reads_gradient() || !mesh.is_orthogonal() {
        green_gauss(mesh, psi)
    } else {
        Vec::new()
    }
}

/// Imposes `x_c = value` in the listed cells: unit diagonal, zero row off-diagonals.
pub(crate) fn fix_values(
    mesh: &FvMesh,
    m: &mut FvMatrix,
    cells: impl Iterator<Item = (usize, f64)>,
) {
    let g = &mesh.mesh;
    let mut fixed = vec![None; g.n_cells()];
    for (c, v) in cells {
        fixed[c] = Some(v);
    }
    for (f, o, n) in mesh.internal_faces() {
        if fixed[o].is_some() {
            m.upper[f] = 0.0;
        }
        if fixed[n].is_some() {
            m.lower[f] = 0.0;
        }
    }
    for (c, v) in fixed.iter().enumerate() {
        if let Some(v) = v {
            m.diag[c] = 1.0;
            m.source[c] = *v;
        }
    }
}

/// Blends the listed rows `(cell, lambda, value)` between their transport equation and
/// `x_c = value`: the row times `lambda` plus `(1 - lambda) a_P (x_c - value)`. The diagonal keeps
/// its `a_P`, so an M-matrix stays one; `lambda = 0` fixes the value, 1 leaves the row alone.
pub(crate) fn blend_values(
    mesh: &FvMesh,
    m: &mut FvMatrix,
    cells: impl Iterator<Item = (usize, f64, f64)>,
) {
    let g = &mesh.mesh;
    let mut blend = vec![None; g.n_cells()];
    for (c, lambda, v) in cells {
        blend[c] = Some((lambda, v));
    }
    for (f, o, n) in mesh.internal_faces() {
        if let Some((lambda, _)) = blend[o] {
            m.upper[f] *= lambda;
        }
        if let Some((lambda, _)) = blend[n] {
            m.lower[f] *= lambda;
        }
    }
    for (c, b) in blend.iter().enumerate() {
        if let Some((lambda, v)) = *b {
            let a = m.diag[c];
            m.source[c] = lambda * m.source[c] + (1.0 - lambda) * a * v;
        }
    }
}

/// The strain of an axisymmetric velocity field per cell, from its cell gradients `grad_u`:
/// `S^2 = 2 S_ij S_ij = 2 (du_z/dz^2 + du_r/dr^2 + (u_r/r)^2) + (du_z/dr + du_r/dz)^2` with the
/// hoop strain `u_r / r` at the cell centre, and the divergence `du_z/dz + du_r/dr + u_r/r`
/// (zero for the converged incompressible flow). Every model's production reads them.
pub(crate) fn strain<'a>(
    mesh: &'a FvMesh,
    u: &'a [Field; 2],
    grad_u: &'a [Vec<[f64; 2]>; 2],
) -> impl Iterator<Item = (f64, f64)> + 'a {
    let g = &mesh.mesh;
    (0..g.n_cells()).map(move |i| {
        let r = g.cell_centre[i][R];
        let (dzz, dzr) = (grad_u[Z][i][Z], grad_u[Z][i][R]);
        let (drz, drr) = (grad_u[R][i][Z], grad_u[R][i][R]);
        let hoop = u[R].internal[i] / r;
        let s2 = 2.0 * (dzz * dzz + drr * drr + hoop * hoop) + (dzr + drz).powi(2);
        (s2, dzz + drr + hoop)
    })
}

/// Stops a correction whose residual or field is no longer finite: a diverged equation, named.
pub(crate) fn check_finite(
    iteration: usize,
    equations: [(&'static str, f64, &Field); 2],
) -> Result<(), SolverError> {
    for (name, r, f) in equations {
        if !r.is_finite() || !f.is_finite() {
            return Err(SolverError::Diverged {
                iteration,
                equation: name,
                residual: r,
            });
        }
    }
    Ok(())
}

/// Floors every value at `floor` (> 0): no negative turbulence quantity, ever. NaN is left for the
/// divergence check to report.
pub(crate) fn bound(x: &mut [f64], floor: f64) {
    for v in x {
        if *v < floor {
            *v = floor;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use geometry::{Mesh, MeshControls, Outline};

    #[test]
    fn an_axisymmetric_stagnation_flow_has_its_closed_form_strain() {
        // u_z = -2 a z, u_r = a r: du_z/dz = -2a, du_r/dr = u_r/r = a, no shear, so
        // S^2 = 2 (4 + 1 + 1) a^2 = 12 a^2 in every cell and div u = 0 (the hoop term included).
        let outline = Outline::pipe(0.02, 0.05).unwrap();
        let mesh = FvMesh::new(Mesh::build(&outline, &MeshControls::default()).unwrap());
        let a = 3.0;
        let g = &mesh.mesh;
        let nb = g.n_faces() - g.n_internal();
        let field = |f: &dyn Fn([f64; 2]) -> f64| {
            let mut out = Field::new(&mesh, 0.0, vec![Condition::ZeroGradient; nb]);
            out.internal = g.cell_centre.iter().map(|&x| f(x)).collect();
            out
        };
        let u = [field(&|x| -2.0 * a * x[Z]), field(&|x| a * x[R])];
        let grad = [
            vec![[-2.0 * a, 0.0]; g.n_cells()],
            vec![[0.0, a]; g.n_cells()],
        ];
        for (s2, div) in strain(&mesh, &u, &grad) {
            assert!((s2 - 12.0 * a * a).abs() < 1e-12 * a * a, "S^2 {s2}");
            assert!(div.abs() < 1e-12 * a, "div {div}");
        }
    }
}
