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
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, Lu, SymbolicLlt, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Side};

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

/// A direct sparse solver that keeps its pattern and symbolic factorisation between solves.
#[derive(Debug)]
pub struct DirectSolver {
    pattern: SparsePattern,
    kind: Factorisation,
    values: Vec<f64>,
    symbolic_llt: Option<SymbolicLlt<usize>>,
    symbolic_lu: Option<SymbolicLu<usize>>,
}

impl DirectSolver {
    /// A solver for matrices on `mesh` using `kind`.
    pub fn new(mesh: &FvMesh, kind: Factorisation) -> DirectSolver {
        DirectSolver {
            pattern: SparsePattern::new(mesh),
            kind,
            values: Vec::new(),
            symbolic_llt: None,
            symbolic_lu: None,
        }
    }

    /// Solves `m x = b` (b = `m.source`), writing the solution into `x`.
    pub fn solve(&mut self, m: &FvMatrix, x: &mut [f64]) -> Result<(), String> {
        self.pattern.fill(m, &mut self.values);
        let a = SparseColMatRef::new(self.pattern.symbolic(), &self.values);
        x.copy_from_slice(&m.source);
        let rhs = MatMut::from_column_major_slice_mut(x, self.pattern.n, 1);
        match self.kind {
            Factorisation::Cholesky => {
                if self.symbolic_llt.is_none() {
                    let s = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
                        .map_err(|e| format!("{e:?}"))?;
                    self.symbolic_llt = Some(s);
                }
                let sym = self.symbolic_llt.clone().expect("symbolic set above");
                let llt = Llt::try_new_with_symbolic(sym, a, Side::Lower)
                    .map_err(|e| format!("{e:?}"))?;
                llt.solve_in_place(rhs);
            }
            Factorisation::Lu => {
                if self.symbolic_lu.is_none() {
                    let s = SymbolicLu::try_new(a.symbolic()).map_err(|e| format!("{e:?}"))?;
                    self.symbolic_lu = Some(s);
                }
                let sym = self.symbolic_lu.clone().expect("symbolic set above");
                let lu = Lu::try_new_with_symbolic(sym, a).map_err(|e| format!("{e:?}"))?;
                lu.solve_in_place(rhs);
            }
        }
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err("non-finite solution".to_string())
        }
    }
}
