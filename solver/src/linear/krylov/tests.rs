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
    let n = mesh.n_cells();
    let faces = &mesh.face_cells;
    let rows = Rows::new(n, faces);
    // Several chunks, each reaching rows beyond itself.
    assert!(
        n > 2 * dilu::CHUNK_ROWS && rows.bandwidth > 1,
        "{n} cells, bandwidth {}",
        rows.bandwidth
    );
    let x = vec![0.0; n];
    let plain = set_up_plainly(faces, [&m.upper, &m.lower], &m.diag, &m.source, &x);
    let (diag, r_diag, upper, lower) = (plain.diag32, plain.r_diag, plain.upper32, plain.lower32);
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

/// The set-up's outputs, computed the plain way.
struct PlainSetUp {
    diag32: Vec<f32>,
    r_diag: Vec<f32>,
    a_x: Vec<f64>,
    r: Vec<f32>,
    upper32: Vec<f32>,
    lower32: Vec<f32>,
    off_sum: Vec<f64>,
    norm: f64,
    r_l1: f64,
    rr: f64,
}

/// What [`dilu::set_up`] computes, in three plain loops: a cell pass, a face pass (rounding,
/// row sums, the DILU factor, `A x`) and a cell pass (inversion, residual, OpenFOAM's
/// normalisation).
fn set_up_plainly(
    faces: &[[u32; 2]],
    [upper, lower]: [&[f64]; 2],
    diag: &[f64],
    source: &[f64],
    x: &[f64],
) -> PlainSetUp {
    let n = diag.len();
    let mean = x.iter().fold(0.0, |s, v| s + v) / n as f64;
    let mut o = PlainSetUp {
        diag32: diag.iter().map(|&a| a as f32).collect(),
        r_diag: diag.iter().map(|&a| a as f32).collect(),
        a_x: diag.iter().zip(x).map(|(a, x)| a * x).collect(),
        r: vec![0.0; n],
        upper32: upper.iter().map(|&u| u as f32).collect(),
        lower32: lower.iter().map(|&l| l as f32).collect(),
        off_sum: vec![0.0; n],
        norm: 0.0,
        r_l1: 0.0,
        rr: 0.0,
    };
    for (f, &[p, q]) in faces.iter().enumerate() {
        let (p, q, u, lo) = (p as usize, q as usize, upper[f], lower[f]);
        o.off_sum[p] += u;
        o.off_sum[q] += lo;
        o.r_diag[q] = (f64::from(o.r_diag[q]) - u * lo / f64::from(o.r_diag[p])) as f32;
        o.a_x[p] += u * x[q];
        o.a_x[q] += lo * x[p];
    }
    for i in 0..n {
        o.r_diag[i] = 1.0 / o.r_diag[i];
        let a_xbar = (diag[i] + o.off_sum[i]) * mean;
        o.norm += (o.a_x[i] - a_xbar).abs() + (source[i] - a_xbar).abs();
        let ri = source[i] - o.a_x[i];
        o.r_l1 += ri.abs();
        o.r[i] = ri as f32;
        o.rr += f64::from(o.r[i]) * f64::from(o.r[i]);
    }
    o
}

#[test]
fn the_one_pass_set_up_is_the_three_plain_passes_to_the_last_bit() {
    // Two equations sharing the off-diagonals (as the momentum pair), with their own diagonals,
    // right-hand sides and guesses, on a mesh of several chunks.
    let mesh = port_mesh();
    let m = convection_diffusion_matrix(&mesh);
    let (n, ni) = (mesh.n_cells(), mesh.n_internal());
    let faces = &mesh.face_cells;
    let rows = Rows::new(n, faces);
    assert!(n > 2 * dilu::CHUNK_ROWS, "{n} cells: several chunks");
    let diag = [
        m.diag.clone(),
        m.diag.iter().map(|d| 1.5 * d + 0.3).collect::<Vec<_>>(),
    ];
    let source = [m.source.clone(), m.source.iter().map(|b| 0.7 - b).collect()];
    let x: [Vec<f64>; 2] =
        std::array::from_fn(|k| (0..n).map(|i| ((i * (3 + k)) % 17) as f64 * 0.1).collect());
    let plain: Vec<PlainSetUp> = (0..2)
        .map(|k| set_up_plainly(faces, [&m.upper, &m.lower], &diag[k], &source[k], &x[k]))
        .collect();
    let (mut upper32, mut lower32, mut off_sum) =
        (vec![0.0f32; ni], vec![0.0f32; ni], vec![9.0; n]);
    // Per system: the five arrays the fused set-up writes.
    type Outputs = (Vec<f32>, Vec<f32>, Vec<f64>, Vec<f32>, Vec<f32>);
    let mut outputs: [Outputs; 2] = std::array::from_fn(|_| {
        (
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        )
    });
    let mut k = 0;
    let lanes = outputs.each_mut().map(|(diag32, r_diag, a_x, r, r0)| {
        k += 1;
        SetUp {
            diag: &diag[k - 1],
            source: &source[k - 1],
            x: &x[k - 1],
            diag32,
            r_diag,
            a_x,
            r,
            r0,
        }
    });
    let initial = dilu::set_up(
        faces,
        &rows,
        [&m.upper, &m.lower],
        [&mut upper32, &mut lower32],
        &mut off_sum,
        lanes,
    );
    let bits32 = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let bits64 = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let p = &plain[0];
    assert_eq!(bits32(&upper32), bits32(&p.upper32));
    assert_eq!(bits32(&lower32), bits32(&p.lower32));
    assert_eq!(bits64(&off_sum), bits64(&p.off_sum));
    for (k, ((diag32, r_diag, a_x, r, r0), (p, start))) in
        outputs.iter().zip(plain.iter().zip(initial)).enumerate()
    {
        assert_eq!(bits32(diag32), bits32(&p.diag32), "lane {k}");
        assert_eq!(bits32(r_diag), bits32(&p.r_diag), "lane {k}");
        assert_eq!(bits64(a_x), bits64(&p.a_x), "lane {k}");
        assert_eq!(bits32(r), bits32(&p.r), "lane {k}");
        assert_eq!(bits32(r0), bits32(&p.r), "lane {k}");
        assert_eq!(
            [start.norm, start.r_l1, start.rr].map(f64::to_bits),
            [p.norm, p.r_l1, p.rr].map(f64::to_bits),
            "lane {k}"
        );
    }
}
