//! Volume sources: `fvm::Sp` (implicit, linearised) and `fvc::Su` (explicit).

/// Adds an implicit sink `coefficient_c psi_c` on the left to the diagonal `diag` of an equation
/// (coefficient >= 0 keeps a_P dominant).
pub fn implicit_source(diag: &mut [f64], coefficient: impl Iterator<Item = f64>) {
    for (d, c) in diag.iter_mut().zip(coefficient) {
        *d += c;
    }
}

/// Adds an explicit source `value_c` to the right-hand side `source` of an equation.
pub fn explicit_source(source: &mut [f64], value: impl Iterator<Item = f64>) {
    for (b, v) in source.iter_mut().zip(value) {
        *b += v;
    }
}
