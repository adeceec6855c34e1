//! Checks of the multigrid solver against dense linear algebra and its mesh-independence.

use super::*;
use faer::linalg::solvers::Solve;
use faer::MatMut;

/// The 5-point finite-volume Laplacian of an `nx` x `ny` grid of cells with spacings `hx`,
/// `hy` (anisotropic when they differ), Dirichlet (p = 0) on the left edge and zero gradient
/// elsewhere: the shape of the pressure correction of a port with its outlet on one side.
fn laplacian(nx: usize, ny: usize, hx: f64, hy: f64) -> (Vec<usize>, Vec<usize>, FvMatrix) {
    let id = |i: usize, j: usize| j * nx + i;
    let (mut owner, mut neighbour, mut coeff) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                owner.push(id(i, j));
                neighbour.push(id(i + 1, j));
                coeff.push(hy / hx);
            }
            if j + 1 < ny {
                owner.push(id(i, j));
                neighbour.push(id(i, j + 1));
                coeff.push(hx / hy);
            }
        }
    }
    let n = nx * ny;
    let mut diag = vec![0.0; n];
    for ((&o, &nb), &a) in owner.iter().zip(&neighbour).zip(&coeff) {
        diag[o] += a;
        diag[nb] += a;
    }
    for j in 0..ny {
        diag[id(0, j)] += 2.0 * hy / hx; // boundary face at half a cell
    }
    let off: Vec<f64> = coeff.iter().map(|a| -a).collect();
    // A smooth right-hand side with a sharp feature, like a correction's mass imbalance.
    let source = (0..n)
        .map(|c| ((c % nx) as f64 * 0.37).sin() + if c == n / 2 { 10.0 } else { 0.0 })
        .collect();
    let m = FvMatrix {
        diag,
        upper: off.clone(),
        lower: off,
        source,
    };
    (owner, neighbour, m)
}

/// `m` as a dense matrix.
fn dense(owner: &[usize], neighbour: &[usize], m: &FvMatrix) -> Mat<f64> {
    let n = m.diag.len();
    let mut a = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        a[(i, i)] = m.diag[i];
    }
    for f in 0..owner.len() {
        a[(owner[f], neighbour[f])] = m.upper[f];
        a[(neighbour[f], owner[f])] = m.lower[f];
    }
    a
}

fn dense_solve(owner: &[usize], neighbour: &[usize], m: &FvMatrix) -> Vec<f64> {
    let n = m.diag.len();
    let mut x = m.source.clone();
    dense(owner, neighbour, m)
        .llt(Side::Lower)
        .unwrap()
        .solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
    x
}

#[test]
fn solution_matches_a_dense_cholesky_solve() {
    let (nx, ny) = (40, 24);
    let (owner, neighbour, m) = laplacian(nx, ny, 1.0, 0.25);
    let exact = dense_solve(&owner, &neighbour, &m);
    let mut amg = AmgPcg::new(nx * ny, &owner, &neighbour);
    let mut x = vec![0.0; nx * ny];
    let rep = amg.solve(&m, &mut x, 1e-12, 0.0, 200).unwrap();
    assert!(rep.relative_residual <= 1e-12, "{rep:?}");
    assert!(amg.level_sizes().len() >= 3, "{:?}", amg.level_sizes());
    let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (a, b) in x.iter().zip(&exact) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
}

#[test]
fn coarse_matrices_are_the_galerkin_product() {
    let (nx, ny) = (30, 20);
    let (owner, neighbour, m) = laplacian(nx, ny, 1.0, 0.5);
    let mut amg = AmgPcg::new(nx * ny, &owner, &neighbour);
    amg.refill(&m);
    // Dense A and P (piecewise constant) of the first coarse level, then P^T A P.
    let level = &amg.levels[0];
    let (n, nc) = (nx * ny, level.a.n());
    let a = dense(&owner, &neighbour, &m);
    let mut p = Mat::<f64>::zeros(n, nc);
    for (i, &g) in level.agg.iter().enumerate() {
        p[(i, g as usize)] = 1.0;
    }
    let galerkin = p.transpose() * &a * &p;
    let mut coarse = Mat::<f64>::zeros(nc, nc);
    for i in 0..nc {
        coarse[(i, i)] = level.a.diag[i];
        for k in level.a.row(i) {
            coarse[(i, level.a.col[k] as usize)] += level.a.val[k];
        }
    }
    for i in 0..nc {
        for j in 0..nc {
            assert!(
                (galerkin[(i, j)] - coarse[(i, j)]).abs() < 1e-12,
                "({i}, {j})"
            );
        }
    }
    // Every aggregate holds between one and (with joined leftovers) a handful of cells,
    // and the level is at most half the size of the fine one.
    let mut size = vec![0usize; nc];
    level.agg.iter().for_each(|&g| size[g as usize] += 1);
    assert!(size.iter().all(|&s| (1..=8).contains(&s)), "{size:?}");
    assert!(2 * nc <= n, "{nc} of {n}");
}

#[test]
fn iterations_do_not_grow_with_the_mesh() {
    // The K-cycle's point: CG iterations to a fixed reduction stay about constant under
    // refinement (plain-aggregation V-cycles grow with the number of levels).
    let its = |k: usize| {
        let (owner, neighbour, m) = laplacian(16 * k, 8 * k, 1.0, 0.5);
        let n = m.diag.len();
        let mut amg = AmgPcg::new(n, &owner, &neighbour);
        let mut x = vec![0.0; n];
        amg.solve(&m, &mut x, 1e-8, 0.0, 200).unwrap().iterations
    };
    let (coarse, fine) = (its(2), its(16));
    assert!(
        fine <= coarse + 6,
        "{coarse} iterations at 32x16, {fine} at 256x128"
    );
}

#[test]
fn a_zero_right_hand_side_returns_at_once_and_an_indefinite_matrix_is_an_error() {
    let (owner, neighbour, mut m) = laplacian(20, 20, 1.0, 1.0);
    m.source.fill(0.0);
    let mut amg = AmgPcg::new(400, &owner, &neighbour);
    let mut x = vec![0.0; 400];
    assert_eq!(amg.solve(&m, &mut x, 1e-6, 0.0, 50).unwrap().iterations, 0);
    // An indefinite matrix (negated) cannot be solved by CG: an error, not a wrong answer.
    for d in &mut m.diag {
        *d = -*d;
    }
    m.source.fill(1.0);
    let err = amg.solve(&m, &mut x, 1e-6, 0.0, 50).unwrap_err();
    assert!(matches!(err, AmgError::Breakdown(_)), "{err}");
}

#[test]
fn a_mesh_that_cannot_be_coarsened_is_reported() {
    // No couplings at all: every cell stays alone, the coarsening stalls at once, and a
    // coarsest level above MAX_DENSE_CELLS is refused (the caller falls back to the direct
    // solver) rather than factorised densely at every solve.
    let n = MAX_DENSE_CELLS + 1;
    let m = FvMatrix {
        diag: vec![2.0; n],
        upper: Vec::new(),
        lower: Vec::new(),
        source: vec![1.0; n],
    };
    let mut amg = AmgPcg::new(n, &[], &[]);
    let mut x = vec![0.0; n];
    assert_eq!(
        amg.solve(&m, &mut x, 1e-6, 0.0, 50),
        Err(AmgError::Coarsening(n))
    );
}

/// The hierarchy built from a 36 x 20 Laplacian of aspect 0.3 (several levels, more than two
/// colours on the coarse ones), its smoother in sweep blocks of `block_rows` rows.
fn hierarchy_of_an_anisotropic_laplacian(block_rows: usize) -> AmgPcg {
    let (owner, neighbour, m) = laplacian(36, 20, 1.0, 0.3);
    let mut amg = AmgPcg::new(36 * 20, &owner, &neighbour);
    amg.sweep_block_rows = block_rows;
    amg.refill(&m);
    amg
}

/// Every level's matrix with the aggregates of the level below it (the last level's are made
/// up: any piecewise-constant prolongation serves the smoother's tests), finest first.
fn levels_and_aggregates(amg: &AmgPcg) -> Vec<(&Csr, Vec<u32>)> {
    let matrices = std::iter::once(&amg.fine).chain(amg.levels.iter().map(|l| &l.a));
    matrices
        .enumerate()
        .map(|(l, a)| match amg.levels.get(l) {
            Some(below) => (a, below.agg.clone()),
            None => (a, (0..a.n() as u32).map(|i| i / 3).collect()),
        })
        .collect()
}

/// Sweep blocks of one row, of a few rows (couplings reaching many blocks), and of the whole level.
const BLOCK_SIZES: [usize; 3] = [1, 7, SWEEP_BLOCK_ROWS];

#[test]
fn the_fused_presmoothing_is_a_sweep_from_zero_then_a_restriction() {
    for block_rows in BLOCK_SIZES {
        let amg = hierarchy_of_an_anisotropic_laplacian(block_rows);
        for (l, (a, agg)) in levels_and_aggregates(&amg).into_iter().enumerate() {
            let n = a.n();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.9).sin() + 0.1).collect();
            // Whatever x holds on entry, the fused sweep starts from zero.
            let mut fused = vec![1e3; n];
            let mut coarse_fused = vec![0.0; n.div_ceil(2)];
            a.presmooth_and_restrict(&b, &mut fused, &agg, &mut coarse_fused);
            let mut plain = vec![0.0; n];
            a.gauss_seidel(&b, &mut plain, true);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&fused),
                bits(&plain),
                "blocks of {block_rows}, level {l}"
            );
            let mut r = vec![0.0; n];
            a.residual(&b, &plain, &mut r);
            let mut coarse_plain = vec![0.0; coarse_fused.len()];
            for (i, &g) in agg.iter().enumerate() {
                coarse_plain[g as usize] += r[i];
            }
            let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (x, y) in coarse_fused.iter().zip(&coarse_plain) {
                assert!(
                    (x - y).abs() <= 1e-12 * scale,
                    "blocks of {block_rows}, level {l}: {x} vs {y}"
                );
            }
            // ...and the check is not vacuous: the sweep leaves a residual to restrict.
            assert!(coarse_plain.iter().any(|v| v.abs() > 1e-6 * scale));
        }
    }
}

#[test]
fn the_fused_postsmoothing_is_a_prolongation_then_a_backward_sweep() {
    for block_rows in BLOCK_SIZES {
        let amg = hierarchy_of_an_anisotropic_laplacian(block_rows);
        for (l, (a, agg)) in levels_and_aggregates(&amg).into_iter().enumerate() {
            let n = a.n();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
            let coarse: Vec<f64> = (0..n.div_ceil(2)).map(|c| (c as f64 * 1.3).sin()).collect();
            let start: Vec<f64> = (0..n).map(|i| 0.01 * i as f64).collect();
            let mut fused = start.clone();
            a.prolong_and_postsmooth(&b, &mut fused, &agg, &coarse);
            let mut plain: Vec<f64> = start
                .iter()
                .zip(&agg)
                .map(|(x, &g)| x + coarse[g as usize])
                .collect();
            a.gauss_seidel(&b, &mut plain, false);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&fused),
                bits(&plain),
                "blocks of {block_rows}, level {l}"
            );
        }
    }
}

#[test]
fn the_sweep_order_groups_each_block_by_colour() {
    // Each block's order is a permutation of its own rows, and the colouring leaves about half of
    // a quadrilateral level's rows (a checkerboard's colour) to the shortcuts, reading only zeros
    // from x = 0 and a zero residual after the forward sweep: all but those of the grid line
    // coupled to the block before (or after), with blocks of ten grid lines or the whole level.
    for block_rows in [360, SWEEP_BLOCK_ROWS] {
        let amg = hierarchy_of_an_anisotropic_laplacian(block_rows);
        let s = &amg.fine.sweep;
        let n = amg.fine.n();
        assert_eq!(s.lag, 36usize.div_ceil(block_rows));
        for (k, rows) in s.order.chunks(block_rows).enumerate() {
            let mut sorted = rows.to_vec();
            sorted.sort_unstable();
            let own: Vec<u32> = (k * block_rows..k * block_rows + rows.len())
                .map(|i| i as u32)
                .collect();
            assert_eq!(sorted, own, "block {k}");
        }
        let first = s
            .from_zero_end
            .iter()
            .enumerate()
            .map(|(k, &e)| e - k * block_rows);
        let last = s
            .settled_start
            .iter()
            .enumerate()
            .map(|(k, &st)| ((k + 1) * block_rows).min(n) - st);
        let (first, last): (usize, usize) = (first.sum(), last.sum());
        assert!(
            first >= 2 * n / 5 && last >= 2 * n / 5,
            "{first} and {last} of {n}"
        );
    }
}

#[test]
fn small_sweep_blocks_solve_as_well() {
    let (nx, ny) = (40, 24);
    let (owner, neighbour, m) = laplacian(nx, ny, 1.0, 0.25);
    let exact = dense_solve(&owner, &neighbour, &m);
    let mut amg = AmgPcg::new(nx * ny, &owner, &neighbour);
    amg.sweep_block_rows = 13;
    let mut x = vec![0.0; nx * ny];
    let rep = amg.solve(&m, &mut x, 1e-12, 0.0, 200).unwrap();
    assert!(rep.relative_residual <= 1e-12, "{rep:?}");
    let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (a, b) in x.iter().zip(&exact) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
}
