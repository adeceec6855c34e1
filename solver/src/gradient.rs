//! Green-Gauss cell gradients in axisymmetric form.
//!
//! Per radian, `int_V grad(phi) dV = sum_f phi_f S_f - (0, int_A phi dA)`: the second term is the
//! wedge side faces' contribution (their net area vector is `(0, -A)`), approximated as
//! `phi_P A`. With it a uniform field has exactly zero gradient and a field linear in r has
//! exactly its slope when the cell centre is the planar centroid.

use crate::field::Field;
use crate::fvmesh::FvMesh;
use geometry::{R, Z};

/// Gradient (d/dz, d/dr) of `field` in every cell.
pub fn green_gauss(mesh: &FvMesh, field: &Field) -> Vec<[f64; 2]> {
    let [g] = green_gauss_of(mesh, [field]);
    g
}

/// Gradients of both components of a vector field `u = (u_z, u_r)`, in one pass over the faces:
/// each the same as [`green_gauss`] of that component.
pub fn green_gauss_vector(mesh: &FvMesh, u: &[Field; 2]) -> [Vec<[f64; 2]>; 2] {
    green_gauss_of(mesh, [&u[Z], &u[R]])
}

fn green_gauss_of<const K: usize>(mesh: &FvMesh, fields: [&Field; K]) -> [Vec<[f64; 2]>; K] {
    let m = &mesh.mesh;
    let (s, w) = (&m.face_area_vector, &mesh.weight);
    let mut grads: [Vec<[f64; 2]>; K] = std::array::from_fn(|_| vec![[0.0; 2]; m.n_cells()]);
    // Internal faces, linear interpolation; then boundary faces with their boundary values.
    for (f, o, n) in mesh.internal_faces() {
        for (g, field) in grads.iter_mut().zip(fields) {
            let x = &field.internal;
            let phi_f = w[f] * x[o] + (1.0 - w[f]) * x[n];
            let (fz, fr) = (phi_f * s[f][Z], phi_f * s[f][R]);
            g[o][Z] += fz;
            g[o][R] += fr;
            g[n][Z] -= fz;
            g[n][R] -= fr;
        }
    }
    let s_boundary = &s[mesh.n_internal()..];
    for (g, field) in grads.iter_mut().zip(fields) {
        debug_assert_eq!(field.boundary.len(), mesh.boundary_cells.len());
        for ((b, o), &phi_f) in mesh.boundary_faces().zip(&field.boundary) {
            g[o][Z] += phi_f * s_boundary[b][Z];
            g[o][R] += phi_f * s_boundary[b][R];
        }
        let x = &field.internal;
        for c in 0..m.n_cells() {
            g[c][R] -= x[c] * m.cell_area[c];
            let v = m.cell_volume[c];
            g[c][Z] /= v;
            g[c][R] /= v;
        }
    }
    grads
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use geometry::{Mesh, MeshControls, Outline, PortEnd};

    fn port_mesh() -> FvMesh {
        let cone = PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        };
        let o = Outline::port(0.16, 0.022, 0.1, 0.003, 0.003, cone, PortEnd::Sudden).unwrap();
        FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap())
    }

    fn field(mesh: &FvMesh, f: impl Fn([f64; 2]) -> f64) -> Field {
        let g = &mesh.mesh;
        let nb = g.n_faces() - g.n_internal();
        let mut out = Field::new(mesh, 0.0, vec![Condition::ZeroGradient; nb]);
        out.internal = g.cell_centre.iter().map(|&x| f(x)).collect();
        for b in 0..nb {
            out.boundary[b] = f(g.face_centre[g.n_internal() + b]);
        }
        out
    }

    #[test]
    fn uniform_pressure_exerts_no_force_on_any_cell() {
        let mesh = port_mesh();
        let g = green_gauss(&mesh, &field(&mesh, |_| 1.0e5));
        for (c, v) in g.iter().enumerate() {
            let scale = 1.0e5 * mesh.mesh.cell_area[c] / mesh.mesh.cell_volume[c];
            assert!(
                v[Z].abs() < 1e-10 * scale && v[R].abs() < 1e-10 * scale,
                "cell {c}: {v:?}"
            );
        }
    }

    #[test]
    fn linear_fields_have_their_exact_gradient_on_orthogonal_columns() {
        // On the rectangular pipe-like part (all faces axis-aligned) Green-Gauss with linear
        // interpolation and the side-face term is exact for fields linear in z and r.
        let o = Outline::pipe(0.02, 0.1).unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        let g = green_gauss(&mesh, &field(&mesh, |x| 3.0 * x[Z] - 7.0 * x[R] + 2.0));
        for v in &g {
            assert!(
                (v[Z] - 3.0).abs() < 1e-8 && (v[R] + 7.0).abs() < 1e-8,
                "{v:?}"
            );
        }
    }

    #[test]
    fn the_vector_gradient_is_the_gradient_of_each_component() {
        let mesh = port_mesh();
        let u = [
            field(&mesh, |x| (30.0 * x[Z]).sin() * x[R]),
            field(&mesh, |x| x[R] * x[R] - 2.0 * x[Z]),
        ];
        let [gz, gr] = green_gauss_vector(&mesh, &u);
        assert_eq!(gz, green_gauss(&mesh, &u[Z]));
        assert_eq!(gr, green_gauss(&mesh, &u[R]));
    }
}
