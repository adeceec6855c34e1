//! Checks of BiCGStab-DILU against a direct solve, its residual reports and the vector solve.

use super::*;
use crate::linear::{DirectSolver, Factorisation};
use crate::matrix::{FvMatrix, FvVectorMatrix};
use geometry::{Mesh, MeshControls, Outline, PortEnd};

fn port_mesh() -> FvMesh {
    let o = Outline::port(
        0.1,
        0.02,
        0.05,
        0.003,
        0.003,
        PortEnd::Sudden,
        PortEnd::Sudden,
    )
    .unwrap();
    FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap())
}

/// A non-symmetric M-matrix: diffusion plus upwind convection with a varying flux, weakly
/// diagonally dominant (an added 0.01 per cell), coefficients inexact in single precision.
fn convection_diffusion_matrix(mesh: &FvMesh) -> FvMatrix {
    let mut m = FvMatrix::zeros(mesh);
    for f in 0..mesh.n_internal() {
        let (p, q) = (mesh.mesh.owner[f], mesh.mesh.neighbour[f]);
        let d = 1.0 + (f % 7) as f64 / 3.0;
        let flux = ((f % 5) as f64 - 2.0) * 0.7;
        m.diag[p] += d + flux.max(0.0);
        m.diag[q] += d + (-flux).max(0.0);
        m.upper[f] = -d + flux.min(0.0);
        m.lower[f] = -d - flux.max(0.0);
    }
    for c in 0..mesh.n_cells() {
        m.diag[c] += 0.01;
        m.source[c] = ((c * 37) % 11) as f64 - 5.0;
    }
    m
}

fn residual_l1(mesh: &FvMesh, m: &FvMatrix, x: &[f64]) -> f64 {
    let mut a_x = vec![0.0; x.len()];
    m.multiply(mesh, x, &mut a_x);
    m.source
        .iter()
        .zip(&a_x)
        .map(|(b, ax)| (b - ax).abs())
        .sum()
}

#[test]
fn bicgstab_matches_the_direct_solve_of_a_convection_diffusion_matrix() {
    // Far below single precision: only the double-precision restarts get there.
    let mesh = port_mesh();
    let m = convection_diffusion_matrix(&mesh);
    let mut exact = vec![0.0; mesh.n_cells()];
    DirectSolver::new(&mesh, Factorisation::Lu)
        .solve(&m, &mut exact)
        .unwrap();
    let mut x = vec![0.0; mesh.n_cells()];
    let controls = KrylovControls {
        tolerance: 1e-13,
        relative_tolerance: 0.0,
        max_iterations: 2000,
    };
    let rep = BiCgStab::new(&mesh).solve(&mesh, m.ldu(), &mut x, &controls);
    let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = x
        .iter()
        .zip(&exact)
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(err < 1e-8 * scale, "error {err} after {rep:?}");
}

#[test]
fn the_reported_residuals_are_the_double_precision_residuals() {
    // What SIMPLE reads: the initial residual is the equation's normalised residual at the
    // guess, and the final one (a single-precision estimate) is the true residual of the
    // returned x to a small fraction of the target, at the reductions the outer loop asks for.
    let mesh = port_mesh();
    let m = convection_diffusion_matrix(&mesh);
    let guess: Vec<f64> = (0..mesh.n_cells()).map(|c| (c % 13) as f64 * 0.3).collect();
    let mut solver = BiCgStab::new(&mesh);
    for relative_tolerance in [0.1, 0.01, 1e-4] {
        let mut x = guess.clone();
        let controls = KrylovControls {
            tolerance: 1e-14,
            relative_tolerance,
            max_iterations: 500,
        };
        let rep = solver.solve(&mesh, m.ldu(), &mut x, &controls);
        let initial = m.normalised_residual(&mesh, &guess);
        assert!(
            (rep.initial_residual - initial).abs() <= 1e-12 * initial,
            "{rep:?}"
        );
        let target = relative_tolerance * initial;
        // The solver keeps the normalisation of the guess: the true final residual is the
        // L1 norm of b - A x over the guess's, times the initial residual.
        let true_final = residual_l1(&mesh, &m, &x) / residual_l1(&mesh, &m, &guess) * initial;
        assert!(rep.final_residual <= target, "{rep:?}");
        assert!(
            (true_final - rep.final_residual).abs() <= 1e-3 * target,
            "true {true_final:e}, reported {:e}",
            rep.final_residual
        );
    }
}

/// Solves both components of `m` from `guess` alone and side by side, checks that the two
/// agree to the last bit, and returns the reports.
fn solve_both_ways(
    mesh: &FvMesh,
    m: &FvVectorMatrix,
    guess: &[Vec<f64>; 2],
    controls: &KrylovControls,
) -> [KrylovReport; 2] {
    let mut alone = guess.clone();
    let mut solver = BiCgStab::new(mesh);
    let reports_alone = [0, 1].map(|c| solver.solve(mesh, m.component(c), &mut alone[c], controls));
    let [mut xz, mut xr] = guess.clone();
    let reports = BiCgStab::new(mesh).solve_vector(mesh, m, [&mut xz, &mut xr], controls);
    assert_eq!(reports, reports_alone);
    assert_eq!([xz, xr], alone);
    reports
}

#[test]
fn a_vector_solve_is_two_scalar_solves_to_the_last_bit() {
    // Shared off-diagonals, different diagonals and sources: the second component has a
    // strong sink (as the hoop term), so the two need different numbers of iterations (and,
    // at the tight tolerance, restart at different points); sharing the face passes must
    // not change a bit of either.
    let mesh = port_mesh();
    let a = convection_diffusion_matrix(&mesh);
    let n = mesh.n_cells();
    let mut m = FvVectorMatrix::zeros(&mesh);
    m.upper.clone_from(&a.upper);
    m.lower.clone_from(&a.lower);
    m.diag[0].clone_from(&a.diag);
    m.diag[1] = a
        .diag
        .iter()
        .enumerate()
        .map(|(c, d)| d * (1.0 + (c % 3) as f64))
        .collect();
    m.source[0].clone_from(&a.source);
    m.source[1] = (0..n).map(|c| ((c * 13) % 7) as f64 - 3.0).collect();
    for (relative_tolerance, tolerance) in [(0.01, 1e-14), (0.0, 1e-12)] {
        let controls = KrylovControls {
            tolerance,
            relative_tolerance,
            max_iterations: 2000,
        };
        let guess: [Vec<f64>; 2] = [vec![0.1; n], (0..n).map(|c| (c % 5) as f64).collect()];
        let reports = solve_both_ways(&mesh, &m, &guess, &controls);
        assert_ne!(reports[0].iterations, reports[1].iterations, "{reports:?}");
    }
    // Both stopped by the iteration limit, and one component at its solution from the start
    // (no iteration) while the other iterates.
    let mut exact = vec![0.0; n];
    DirectSolver::new(&mesh, Factorisation::Lu)
        .solve(&a, &mut exact)
        .unwrap();
    let cases = [
        (2, [vec![0.0; n], vec![0.0; n]]),
        (2000, [exact.clone(), vec![0.0; n]]),
    ];
    for (max_iterations, guess) in cases {
        let controls = KrylovControls {
            tolerance: 1e-12,
            relative_tolerance: 0.0,
            max_iterations,
        };
        let reports = solve_both_ways(&mesh, &m, &guess, &controls);
        let iterations = reports.map(|r| r.iterations);
        if max_iterations == 2 {
            assert_eq!(iterations, [2, 2]);
        } else {
            assert!(iterations[0] == 0 && iterations[1] > 0, "{iterations:?}");
        }
    }
}

#[test]
fn the_fused_preconditioned_product_is_the_two_sweeps_then_the_product() {
    // One and two lanes: the fused passes give the separate face loops' `w` to the bit and their
    // `A w` to single-precision round-off of each row's terms (the same terms, summed in
    // another order).
    let mesh = port_mesh();
    let m = convection_diffusion_matrix(&mesh);
    let (n, ni) = (mesh.n_cells(), mesh.n_internal());
    let faces = &mesh.face_cells;
    let rows = Rows::new(n, faces);
    assert!(
        rows.bandwidth > 1,
        "the mesh couples rows beyond their neighbours"
    );
    let (mut upper, mut lower) = (vec![0.0f32; ni], vec![0.0f32; ni]);
    let (mut diag, mut r_diag, mut a_x) = (vec![0.0f32; n], vec![0.0f32; n], vec![0.0; n]);
    let x = vec![0.0; n];
    let set_up = SetUp {
        diag: &m.diag,
        x: &x,
        diag32: &mut diag,
        dilu: &mut r_diag,
        a_x: &mut a_x,
    };
    let mut off_sum = vec![0.0; n];
    dilu::factorise_and_multiply(
        faces,
        [&m.upper, &m.lower],
        [&mut upper, &mut lower],
        &mut off_sum,
        [set_up],
    );
    r_diag.iter_mut().for_each(|d| *d = 1.0 / *d);
    let off = [upper.as_slice(), lower.as_slice()];
    let inputs: [Vec<f32>; 2] =
        std::array::from_fn(|k| (0..n).map(|i| ((i * (7 + k)) % 13) as f32 - 6.3).collect());
    let reference = |r: &[f32]| {
        let (mut w, mut out) = (vec![0.0f32; n], vec![0.0f32; n]);
        let sweep = dilu::Sweep {
            r_diag: &r_diag,
            r,
            w: &mut w,
        };
        dilu::precondition(faces, off, [sweep]);
        let product = dilu::Product {
            diag: &diag,
            x: &w,
            out: &mut out,
        };
        dilu::multiply(faces, off, [product]);
        (w, out)
    };
    let expected = inputs.each_ref().map(|r| reference(r));
    let mut fused: [(Vec<f32>, Vec<f32>); 2] =
        std::array::from_fn(|_| (vec![9.0; n], vec![9.0; n]));
    let check = |fused: &[(Vec<f32>, Vec<f32>)], lanes: usize| {
        for k in 0..lanes {
            let ((w, out), (w_ref, out_ref)) = (&fused[k], &expected[k]);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(w), bits(w_ref), "{lanes} lanes, lane {k}: w");
            // Each row's scale: |a_P w_i| + sum |a_ij w_j|.
            let mut scale: Vec<f32> = (0..n).map(|i| (diag[i] * w_ref[i]).abs()).collect();
            for (f, &[p, q]) in faces.iter().enumerate() {
                let (p, q) = (p as usize, q as usize);
                scale[p] += (upper[f] * w_ref[q]).abs();
                scale[q] += (lower[f] * w_ref[p]).abs();
            }
            for i in 0..n {
                let e = (out[i] - out_ref[i]).abs();
                assert!(
                    e <= 4.0 * f32::EPSILON * scale[i],
                    "{lanes} lanes, lane {k}, row {i}: {} vs {}",
                    out[i],
                    out_ref[i]
                );
            }
        }
    };
    fn lane<'a>(
        [r_diag, diag, r]: [&'a [f32]; 3],
        (w, out): &'a mut (Vec<f32>, Vec<f32>),
    ) -> PreconditionedProduct<'a> {
        PreconditionedProduct {
            r_diag,
            diag,
            r,
            w,
            out,
        }
    }
    let [a, _] = &mut fused;
    dilu::preconditioned_product(faces, &rows, off, [lane([&r_diag, &diag, &inputs[0]], a)]);
    check(&fused, 1);
    let [a, b] = &mut fused;
    let lanes = [
        lane([&r_diag, &diag, &inputs[0]], a),
        lane([&r_diag, &diag, &inputs[1]], b),
    ];
    dilu::preconditioned_product(faces, &rows, off, lanes);
    check(&fused, 2);
}
