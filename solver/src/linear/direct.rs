//! Direct sparse solves of [`FvMatrix`] systems with faer.
//!
//! The compressed-column pattern is built once from the face addressing (`n + 2 n_internal`
//! entries) together with the position of every diagonal, upper and lower coefficient, so each
//! solve only refills the value array in place. The symbolic factorisation (fill-reducing
//! ordering and elimination tree) is computed at the first solve and reused for every later one:
//! sparse Cholesky for the symmetric positive-definite pressure-correction matrix (the one in use),
//! sparse LU for general matrices (kept for checks: momentum and turbulence use BiCGStab-DILU).

use crate::fvmesh::FvMesh;
use crate::matrix::FvMatrix;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// The compressed-column pattern of the mesh's matrices and where each coefficient goes.
#[derive(Debug, Clone)]
pub struct SparsePattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    diag_pos: Vec<usize>,
    upper_pos: Vec<usize>,
    lower_pos: Vec<usize>,
}

impl SparsePattern {
    /// Builds the pattern of `mesh`: column j holds row j and the rows of j's face neighbours.
    pub fn new(mesh: &FvMesh) -> SparsePattern {
        let n = mesh.n_cells();
        let m = &mesh.mesh;
        // (row, col, slot): slot < n is a diagonal, then upper faces, then lower faces.
        let ni = mesh.n_internal();
        let mut entries: Vec<(usize, usize, usize)> = Vec::with_capacity(n + 2 * ni);
        for c in 0..n {
            entries.push((c, c, c));
        }
        for f in 0..ni {
            let (p, q) = (m.owner[f], m.neighbour[f]);
            entries.push((p, q, n + f)); // upper: row owner, column neighbour
            entries.push((q, p, n + ni + f)); // lower: row neighbour, column owner
        }
        entries.sort_unstable_by_key(|&(r, c, _)| (c, r));
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(entries.len());
        let mut diag_pos = vec![0; n];
        let mut upper_pos = vec![0; ni];
        let mut lower_pos = vec![0; ni];
        for (pos, &(r, c, slot)) in entries.iter().enumerate() {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
            if slot < n {
                diag_pos[slot] = pos;
            } else if slot < n + ni {
                upper_pos[slot - n] = pos;
            } else {
                lower_pos[slot - n - ni] = pos;
            }
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        SparsePattern {
            n,
            col_ptr,
            row_idx,
            diag_pos,
            upper_pos,
            lower_pos,
        }
    }

    fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.col_ptr, None, &self.row_idx)
    }

    /// Writes the coefficients of `m` into `values` (length nnz) in pattern order.
    pub fn fill(&self, m: &FvMatrix, values: &mut Vec<f64>) {
        values.resize(self.row_idx.len(), 0.0);
        for (c, &pos) in self.diag_pos.iter().enumerate() {
            values[pos] = m.diag[c];
        }
        for (f, (&pu, &pl)) in self.upper_pos.iter().zip(&self.lower_pos).enumerate() {
            values[pu] = m.upper[f];
            values[pl] = m.lower[f];
        }
    }
}

/// Which factorisation a [`DirectSolver`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Factorisation {
    /// Sparse Cholesky `L L^T` (symmetric positive definite).
    Cholesky,
    /// Sparse LU with partial pivoting (general).
    Lu,
}

/// faer's choice between simplicial and supernodal Cholesky.
const SUPERNODAL: SupernodalThreshold = SupernodalThreshold::AUTO;

/// A direct sparse solver that keeps its pattern and symbolic factorisation between solves.
///
/// For Cholesky every buffer is kept as well (the factor's values and the workspace), so a
/// numeric refactorisation allocates nothing: faer's low-level `factorize_numeric_llt` writes
/// into them in place.
pub struct DirectSolver {
    pattern: SparsePattern,
    kind: Factorisation,
    values: Vec<f64>,
    cholesky: Option<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    work: MemBuffer,
    factorised: bool,
    symbolic_lu: Option<SymbolicLu<usize>>,
    lu: Option<Lu<usize, f64>>,
}

impl std::fmt::Debug for DirectSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DirectSolver")
            .field("kind", &self.kind)
            .field("n", &self.pattern.n)
            .field("factor_nnz", &self.l_values.len())
            .finish()
    }
}

impl DirectSolver {
    /// A solver for matrices on `mesh` using `kind`.
    pub fn new(mesh: &FvMesh, kind: Factorisation) -> DirectSolver {
        DirectSolver {
            pattern: SparsePattern::new(mesh),
            kind,
            values: Vec::new(),
            cholesky: None,
            l_values: Vec::new(),
            work: MemBuffer::new(StackReq::EMPTY),
            factorised: false,
            symbolic_lu: None,
            lu: None,
        }
    }

    /// Solves `m x = b` (b = `m.source`), writing the solution into `x`; keeps the factor.
    pub fn solve(&mut self, m: &FvMatrix, x: &mut [f64]) -> Result<(), String> {
        self.factorise(m)?;
        self.solve_factorised(&m.source, x)
    }

    /// Factorises the coefficients of `m`: the symbolic phase once, then only the numeric one.
    pub fn factorise(&mut self, m: &FvMatrix) -> Result<(), String> {
        self.pattern.fill(m, &mut self.values);
        let a = SparseColMatRef::new(self.pattern.symbolic(), &self.values);
        match self.kind {
            Factorisation::Cholesky => {
                if self.cholesky.is_none() {
                    let params = CholeskySymbolicParams {
                        supernodal_flop_ratio_threshold: SUPERNODAL,
                        ..Default::default()
                    };
                    let sym = factorize_symbolic_cholesky(
                        a.symbolic(),
                        Side::Lower,
                        SymmetricOrdering::Amd,
                        params,
                    )
                    .map_err(|e| format!("{e:?}"))?;
                    self.l_values = vec![0.0; sym.len_val()];
                    let req = StackReq::any_of(&[
                        sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
                        sym.solve_in_place_scratch::<f64>(1, Par::Seq),
                    ]);
                    self.work = MemBuffer::new(req);
                    self.cholesky = Some(sym);
                }
                let sym = self.cholesky.as_ref().expect("symbolic set above");
                sym.factorize_numeric_llt(
                    &mut self.l_values,
                    a,
                    Side::Lower,
                    Default::default(),
                    Par::Seq,
                    MemStack::new(&mut self.work),
                    Default::default(),
                )
                .map_err(|e| format!("{e:?}"))?;
                self.factorised = true;
            }
            Factorisation::Lu => {
                if self.symbolic_lu.is_none() {
                    let s = SymbolicLu::try_new(a.symbolic()).map_err(|e| format!("{e:?}"))?;
                    self.symbolic_lu = Some(s);
                }
                let sym = self.symbolic_lu.clone().expect("symbolic set above");
                self.lu = Some(Lu::try_new_with_symbolic(sym, a).map_err(|e| format!("{e:?}"))?);
            }
        }
        Ok(())
    }

    /// Solves with the last factorisation for the right-hand side `b`, writing into `x`.
    pub fn solve_factorised(&mut self, b: &[f64], x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(b);
        let rhs = MatMut::from_column_major_slice_mut(x, self.pattern.n, 1);
        match (self.kind, &self.cholesky, &self.lu) {
            (Factorisation::Cholesky, Some(sym), _) if self.factorised => {
                LltRef::<'_, usize, f64>::new(sym, &self.l_values).solve_in_place_with_conj(
                    Conj::No,
                    rhs,
                    Par::Seq,
                    MemStack::new(&mut self.work),
                );
            }
            (Factorisation::Lu, _, Some(lu)) => lu.solve_in_place(rhs),
            _ => return Err("no factorisation to solve with".to_string()),
        }
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err("non-finite solution".to_string())
        }
    }
}
