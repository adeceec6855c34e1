//! `fvm::div(phi, psi)`: convection by the face mass flux `phi` (kg/s per radian).
//!
//! First-order upwind is implicit; the chosen higher-order scheme enters by deferred correction
//! (Khosla & Rubin 1974): `b_P -= phi_f (psi_f^HO - psi_f^UD)`, which converges to the high-order
//! solution while the matrix stays an M-matrix.
//!
//! The term is assembled in its bounded form `div(phi, psi) - psi_P div(phi)` (OpenFOAM's `bounded
//! Gauss`), which is the same equation once the fluxes balance but keeps `a_P = sum |a_N|` (plus the
//! inflow through fixed-value faces) while they do not: a cell with net inflow, or a pressure
//! outlet with backflow through a zero-gradient face, no longer lowers `a_P` below the sum of its
//! neighbours', so the SIMPLEC denominator `a_P - sum |a_N|` stays positive and the pressure
//! correction's operator SPD.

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
        let van_leer = match scheme {
            ConvectionScheme::VanLeer => van_leer_limiter(mesh, face, psi, grad),
            _ => 0.0,
        };
        for c in 0..K {
            // Upwind a_P (outflow) minus the cell's net outflow: the inflow of the other side.
            diag[c][p] += (-flux).max(0.0);
            diag[c][n] += flux.max(0.0);
            let (psi_ud, psi_ho) =
                face_values(mesh, face, psi[c], grad[c], &limiter[c], van_leer, scheme);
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
            diag[c][p] += phi_b[b] * (vic - 1.0);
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

/// The van Leer limiter `Psi(r) = (r + |r|) / (1 + |r|)` of `face`, one for all `K` components:
/// `r = 2 (dpsi . (d . grad(psi)_U)) / |dpsi|^2 - 1` with `dpsi = psi_D - psi_U` and
/// `d = x_D - x_U` (OpenFOAM's `vanLeerV`, Jasak 1996). For a vector it limits along the direction
/// of change, so the face value does not depend on the axes as component-wise limiting does; for
/// a scalar it is the scalar `r` exactly.
#[inline(always)]
fn van_leer_limiter<const K: usize>(
    mesh: &FvMesh,
    face: FaceStencil,
    psi: [&Field; K],
    grad: [&[[f64; 2]]; K],
) -> f64 {
    let g = &mesh.mesh;
    let (u, d) = (face.upwind, face.downwind);
    let (xd, xu) = (g.cell_centre[d], g.cell_centre[u]);
    let (mut jump2, mut slope) = (0.0, 0.0);
    for c in 0..K {
        let jump = psi[c].internal[d] - psi[c].internal[u];
        jump2 += jump * jump;
        slope += jump * (grad[c][u][Z] * (xd[Z] - xu[Z]) + grad[c][u][R] * (xd[R] - xu[R]));
    }
    if jump2 <= 1e-300 {
        return 0.0;
    }
    let r = 2.0 * slope / jump2 - 1.0;
    (r + r.abs()) / (1.0 + r.abs())
}

/// The upwind and the high-order face value of `psi` on `face`; `van_leer` is the face's
/// limiter when `scheme` is van Leer.
#[inline(always)]
fn face_values(
    mesh: &FvMesh,
    face: FaceStencil,
    psi: &Field,
    grad: &[[f64; 2]],
    limiter: &[f64],
    van_leer: f64,
    scheme: ConvectionScheme,
) -> (f64, f64) {
    let g = &mesh.mesh;
    let FaceStencil { f, upwind, .. } = face;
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
            let (p, n) = mesh.cells_of(f);
            let linear = mesh.interpolate(f, psi.internal[p], psi.internal[n]);
            psi_ud + van_leer * (linear - psi_ud)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use crate::gradient::green_gauss;
    use geometry::{Mesh, MeshControls, Outline};

    /// A pipe graded towards its wall, so neighbouring cells differ in size.
    fn graded_pipe() -> FvMesh {
        let o = Outline::pipe(0.02, 0.05).unwrap();
        let controls = MeshControls {
            radial_cells: 10,
            wall_grading: 6.0,
            ..Default::default()
        };
        FvMesh::new(Mesh::build(&o, &controls).unwrap())
    }

    fn field(mesh: &FvMesh, value: impl Fn([f64; 2]) -> f64) -> Field {
        let nb = mesh.mesh.n_faces() - mesh.n_internal();
        let mut psi = Field::new(mesh, 0.0, vec![Condition::ZeroGradient; nb]);
        for (i, x) in mesh.mesh.cell_centre.iter().enumerate() {
            psi.internal[i] = value(*x);
        }
        psi.update_boundary(mesh);
        psi
    }

    fn stencil(mesh: &FvMesh, f: usize, forward: bool) -> FaceStencil {
        let (p, n) = mesh.cells_of(f);
        let (upwind, downwind) = if forward { (p, n) } else { (n, p) };
        FaceStencil {
            f,
            upwind,
            downwind,
        }
    }

    #[test]
    fn the_bounded_form_convects_no_constant_whatever_the_fluxes_and_stays_dominant() {
        // div(phi c) - c div(phi) = 0 for a constant c and any flux, balanced or not: every row
        // of the bounded upwind matrix sums to zero with zero-gradient boundaries (so A 1 = 0 and
        // b = 0), and a_P = sum |a_N| (diagonal dominance, the M-matrix the SIMPLEC denominator
        // needs), where the plain form's a_P falls below sum |a_N| in cells with net inflow.
        let mesh = graded_pipe();
        let g = &mesh.mesh;
        let phi: Vec<f64> = (0..g.n_faces())
            .map(|f| 1e-3 * ((f * 7919 % 13) as f64 - 6.0))
            .collect();
        let psi = field(&mesh, |_| 2.5);
        let grad = green_gauss(&mesh, &psi);
        let mut m = FvMatrix::zeros(&mesh);
        convection(&mesh, &phi, &psi, &grad, ConvectionScheme::Upwind, &mut m);
        let off = m.sum_abs_off_diagonal(&mesh);
        let mut ones = vec![0.0; g.n_cells()];
        m.multiply(&mesh, &vec![1.0; g.n_cells()], &mut ones);
        for i in 0..g.n_cells() {
            assert!(ones[i].abs() < 1e-15, "row {i} sums to {}", ones[i]);
            assert_eq!(m.source[i], 0.0);
            assert!((m.diag[i] - off[i]).abs() < 1e-15, "cell {i}");
        }
        let net = crate::pressure::net_outflow(&mesh, &phi);
        assert!(
            net.iter().any(|v| *v < -1e-6),
            "some cells must have net inflow"
        );
    }

    #[test]
    fn van_leer_is_exact_for_a_linear_field_on_a_graded_mesh() {
        // A linear field with its exact gradient has r = 1, Psi = 1: the face value must be the
        // field at the face, which on unequal neighbours is the distance-weighted interpolation,
        // not the mean of the two cells.
        let mesh = graded_pipe();
        let (a, b, c) = (3.0, 40.0, 25.0);
        let psi = field(&mesh, |x| a + b * x[Z] + c * x[R]);
        let grad = vec![[b, c]; mesh.n_cells()];
        let mut unequal = 0;
        for (f, p, n) in mesh.internal_faces() {
            let x = mesh.mesh.face_centre[f];
            let exact = a + b * x[Z] + c * x[R];
            let mean = 0.5 * (psi.internal[p] + psi.internal[n]);
            if (mean - exact).abs() > 1e-9 * exact.abs() {
                unequal += 1;
            }
            for forward in [true, false] {
                let face = stencil(&mesh, f, forward);
                let lambda = van_leer_limiter(&mesh, face, [&psi], [&grad]);
                let (_, ho) = face_values(
                    &mesh,
                    face,
                    &psi,
                    &grad,
                    &[],
                    lambda,
                    ConvectionScheme::VanLeer,
                );
                assert!(
                    (ho - exact).abs() < 1e-12 * exact.abs(),
                    "face {f}: {ho} against {exact}"
                );
            }
        }
        assert!(unequal > 10, "the mesh must have unequal neighbours");
    }

    #[test]
    fn vector_van_leer_does_not_depend_on_the_axes() {
        // Rotating the velocity components by a fixed angle rotates the face values with them:
        // one limiter from the vector's change, not one per component.
        let mesh = graded_pipe();
        let u = [
            field(&mesh, |x| (300.0 * x[Z]).sin() + 50.0 * x[R]),
            field(&mesh, |x| x[R] * (200.0 * x[Z]).cos() - 0.3),
        ];
        let (s, c) = 0.7f64.sin_cos();
        let rotated = [
            field(&mesh, |x| {
                c * ((300.0 * x[Z]).sin() + 50.0 * x[R]) - s * (x[R] * (200.0 * x[Z]).cos() - 0.3)
            }),
            field(&mesh, |x| {
                s * ((300.0 * x[Z]).sin() + 50.0 * x[R]) + c * (x[R] * (200.0 * x[Z]).cos() - 0.3)
            }),
        ];
        let grad = [green_gauss(&mesh, &u[Z]), green_gauss(&mesh, &u[R])];
        let grad_rot = [
            green_gauss(&mesh, &rotated[Z]),
            green_gauss(&mesh, &rotated[R]),
        ];
        let mut limited = 0;
        for (f, _, _) in mesh.internal_faces() {
            let face = stencil(&mesh, f, f % 2 == 0);
            let a = van_leer_limiter(&mesh, face, [&u[Z], &u[R]], [&grad[Z], &grad[R]]);
            let b = van_leer_limiter(
                &mesh,
                face,
                [&rotated[Z], &rotated[R]],
                [&grad_rot[Z], &grad_rot[R]],
            );
            assert!((a - b).abs() < 1e-9, "face {f}: {a} against {b}");
            if a < 0.99 {
                limited += 1;
            }
        }
        assert!(limited > 10, "the field must be limited somewhere");
    }
}
