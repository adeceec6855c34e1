//! Volume sources: `fvm::Sp` (implicit, linearised) and `fvc::Su` (explicit).

use crate::matrix::FvMatrix;

/// Adds an implicit sink: `coefficient_c psi_c` on the left (coefficient >= 0 keeps a_P dominant).
pub fn implicit_source(m: &mut FvMatrix, coefficient: impl Iterator<Item = f64>) {
    for (d, c) in m.diag.iter_mut().zip(coefficient) {
        *d += c;
    }
}

/// Adds an explicit source `value_c` to the right-hand side.
pub fn explicit_source(m: &mut FvMatrix, value: impl Iterator<Item = f64>) {
    for (b, v) in m.source.iter_mut().zip(value) {
        *b += v;
    }
}
