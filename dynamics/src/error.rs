//! Errors of the absorber dynamics; every variant carries the offending data.
//!
//! [`DynamicsError`] is what the public functions return. Table problems have their own enums,
//! [`SpringTableError`] and [`DampingTableError`], wrapped by [`DynamicsError`] through `From`.
//! Row numbers are 1-based data rows (header and blank lines excluded).

use thiserror::Error;

/// A dynamics request that cannot be honoured.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A parameter or configuration key lies outside its allowed range.
    #[error("{key} = {value}: {allowed}")]
    OutOfRange {
        /// Key or parameter name, e.g. `model.masses_kg[1]`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed, in words.
        allowed: String,
    },
    /// A lumped mass (or mass-matrix diagonal entry) is zero, negative or not finite.
    #[error("mass {index} = {mass_kg} kg: must be > 0")]
    NonPositiveMass {
        /// 0-based DOF index.
        index: usize,
        /// The offending mass.
        mass_kg: f64,
    },
    /// A system matrix has the wrong shape.
    #[error("{matrix} matrix is {rows}x{cols}: expected {expected}x{expected}")]
    DimensionMismatch {
        /// Which matrix (`mass`, `damping`, `stiffness`, `ground row`).
        matrix: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Number of DOF expected.
        expected: usize,
    },
    /// A system matrix is not symmetric (or holds a non-finite entry).
    #[error("{matrix} matrix is not symmetric/finite at ({row}, {col}): {value} vs {transpose}")]
    NotSymmetric {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// Entry (row, col), real part for complex matrices.
        value: f64,
        /// Entry (col, row).
        transpose: f64,
    },
    /// The mass matrix is singular or indefinite: its Cholesky factorisation failed.
    #[error("mass matrix ({dof_count} DOF) is singular or indefinite")]
    MassNotPositiveDefinite {
        /// Size of the matrix.
        dof_count: usize,
    },
    /// A DOF index does not exist in the model.
    #[error("DOF index {dof} out of range: the model has {dof_count} DOF")]
    DofOutOfRange {
        /// The offending 0-based index.
        dof: usize,
        /// Number of DOF of the model.
        dof_count: usize,
    },
    /// The dynamic stiffness K - w^2 M + i w C is singular (an undamped resonance).
    #[error("dynamic stiffness is singular at omega = {omega_rad_s} rad/s (undamped resonance)")]
    SingularDynamicStiffness {
        /// Circular frequency.
        omega_rad_s: f64,
    },
    /// The reference response of a transmissibility X_i / X_j is zero.
    #[error("response of DOF {dof} is zero at omega = {omega_rad_s} rad/s: ratio undefined")]
    ZeroReferenceResponse {
        /// The reference DOF j.
        dof: usize,
        /// Circular frequency.
        omega_rad_s: f64,
    },
    /// The stiffness matrix has a negative generalised eigenvalue (the system is unstable).
    #[error("mode {mode} has omega^2 = {omega_squared_rad2_s2} < 0: stiffness is indefinite")]
    NegativeModalStiffness {
        /// 0-based mode index in ascending order.
        mode: usize,
        /// The negative eigenvalue.
        omega_squared_rad2_s2: f64,
    },
    /// The isolation formula f_a = sqrt(-k / mu) / 2 pi has no real, positive root.
    #[error(
        "no real isolation frequency: -k / mu = -({stiffness_n_m} N/m) / ({coupling_kg} kg) \
         is not positive (need mu = m_B (1 - R/r) R/r - I_G / r^2 < 0)"
    )]
    NoRealIsolationFrequency {
        /// Absorber storage stiffness k.
        stiffness_n_m: f64,
        /// Inertial coupling mu = m_B (1 - R/r) R/r - I_G / r^2.
        coupling_kg: f64,
    },
    /// The self-consistent nonlinear-damper iteration did not converge.
    #[error(
        "damper iteration did not converge at {frequency_hz} Hz after {iterations} iterations: \
         velocity amplitude {velocity_amplitude_m_s} m/s, relative change {relative_change}"
    )]
    NotConverged {
        /// Excitation frequency.
        frequency_hz: f64,
        /// Iterations performed.
        iterations: usize,
        /// Last velocity amplitude across the damper.
        velocity_amplitude_m_s: f64,
        /// Last relative change of the velocity amplitude.
        relative_change: f64,
    },
    /// A measured spring table is invalid.
    #[error(transparent)]
    Spring(#[from] SpringTableError),
    /// A CFD damping table is invalid.
    #[error(transparent)]
    Damping(#[from] DampingTableError),
}

impl DynamicsError {
    /// Shorthand for [`DynamicsError::OutOfRange`].
    pub fn range(key: &str, value: impl ToString, allowed: &str) -> Self {
        DynamicsError::OutOfRange {
            key: key.to_string(),
            value: compact_numbers(&value.to_string()),
            allowed: compact_numbers(allowed),
        }
    }
}

/// A measured spring table (frequency, storage stiffness, loss factor) that cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SpringTableError {
    /// The table has no data row.
    #[error("spring table has no data rows")]
    Empty,
    /// The CSV header is not `frequency_hz,stiffness_n_m,loss_factor`.
    #[error("spring table header is {found:?}: expected {expected:?}")]
    Header {
        /// Header line found.
        found: String,
        /// Header expected.
        expected: &'static str,
    },
    /// A CSV row has the wrong number of fields.
    #[error("spring table row {row}: {found} fields, expected {expected}")]
    FieldCount {
        /// 1-based data row.
        row: usize,
        /// Fields found.
        found: usize,
        /// Fields expected.
        expected: usize,
    },
    /// A CSV field is not a number.
    #[error("spring table row {row}, column {column}: {text:?} is not a number")]
    Number {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// Text found.
        text: String,
    },
    /// A value is NaN or infinite.
    #[error("spring table row {row}: {column} = {value} is not finite")]
    NotFinite {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A frequency is negative.
    #[error("spring table row {row}: frequency_hz = {frequency_hz}: must be >= 0")]
    NegativeFrequency {
        /// 1-based data row.
        row: usize,
        /// The value.
        frequency_hz: f64,
    },
    /// Frequencies are not strictly increasing.
    #[error(
        "spring table row {row}: frequency_hz = {frequency_hz} must exceed the previous row's \
         {previous_hz}"
    )]
    NotIncreasing {
        /// 1-based data row.
        row: usize,
        /// The value.
        frequency_hz: f64,
        /// The previous row's frequency.
        previous_hz: f64,
    },
    /// A storage stiffness is zero or negative.
    #[error("spring table row {row}: stiffness_n_m = {stiffness_n_m}: must be > 0")]
    NonPositiveStiffness {
        /// 1-based data row.
        row: usize,
        /// The value.
        stiffness_n_m: f64,
    },
    /// A loss factor is negative.
    #[error("spring table row {row}: loss_factor = {loss_factor}: must be >= 0")]
    NegativeLossFactor {
        /// 1-based data row.
        row: usize,
        /// The value.
        loss_factor: f64,
    },
}

/// A CFD damping table (velocity, pressure drops, force, damping, converged) that cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum DampingTableError {
    /// The CSV header is not the expected one.
    #[error("damping table header is {found:?}: expected {expected:?}")]
    Header {
        /// Header line found.
        found: String,
        /// Header expected.
        expected: &'static str,
    },
    /// A CSV row has the wrong number of fields.
    #[error("damping table row {row}: {found} fields, expected {expected}")]
    FieldCount {
        /// 1-based data row.
        row: usize,
        /// Fields found.
        found: usize,
        /// Fields expected.
        expected: usize,
    },
    /// A CSV field cannot be parsed (a number, or `true`/`false` for `converged`).
    #[error("damping table row {row}, column {column}: cannot parse {text:?}")]
    Parse {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// Text found.
        text: String,
    },
    /// A value is NaN or infinite.
    #[error("damping table row {row}: {column} = {value} is not finite")]
    NotFinite {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A row comes from a CFD run that did not converge.
    #[error("damping table row {row} (velocity_m_s = {velocity_m_s}) has converged = false")]
    Unconverged {
        /// 1-based data row.
        row: usize,
        /// Its velocity.
        velocity_m_s: f64,
    },
    /// Two rows share a velocity.
    #[error("damping table rows {first} and {second} share velocity_m_s = {velocity_m_s}")]
    DuplicateVelocity {
        /// 1-based data row of the first occurrence.
        first: usize,
        /// 1-based data row of the second occurrence.
        second: usize,
        /// The shared velocity.
        velocity_m_s: f64,
    },
    /// Too few rows with non-zero velocity to fit F = c_lin v + c_quad v|v|.
    #[error("damping table has {rows} rows with distinct non-zero |velocity|: need at least 2")]
    TooFewRows {
        /// Usable rows found.
        rows: usize,
    },
    /// Every row of the table comes from a CFD run that did not converge.
    #[error(
        "damping table: all {rows} rows have converged = false (their CFD runs did not converge); \
         nothing to build a damper from: refine or re-run the sweep"
    )]
    AllUnconverged {
        /// Rows in the table.
        rows: usize,
    },
    /// A non-zero velocity outside the physical range.
    #[error(
        "damping table row {row}: velocity_m_s = {velocity_m_s:e} must be of magnitude in \
         [{min:e}, {max:e}] m/s (a row at rest has no damping F / v; F(0) = 0 is implied)"
    )]
    Speed {
        /// 1-based data row.
        row: usize,
        /// The velocity.
        velocity_m_s: f64,
        /// Smallest non-zero magnitude allowed.
        min: f64,
        /// Largest magnitude allowed.
        max: f64,
    },
    /// A row whose force opposes the flow: a port only dissipates, so this is a sign error.
    #[error(
        "damping table row {row}: force_z_n = {force_z_n:e} N at velocity_m_s = {velocity_m_s:e} \
         gives negative damping (c = {damping_n_s_m:e} N s/m): a port only dissipates, so the \
         table's signs are flipped; force_z_n and damping_n_s_m must have the sign of the \
         velocity and of +1"
    )]
    NegativeDamping {
        /// 1-based data row.
        row: usize,
        /// The velocity.
        velocity_m_s: f64,
        /// The force.
        force_z_n: f64,
        /// The damping.
        damping_n_s_m: f64,
    },
}

/// `text` with every number of more than 24 characters (longer than any 64-bit integer and any
/// shortest f64) written as `{:e}`: an f64 prints all its digits (8.3e187 as 188 of them).
pub fn compact_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let end = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        let number = &tail[..end];
        match number.parse::<f64>() {
            Ok(v) if number.len() > 24 => out.push_str(&format!("{v:e}")),
            _ => out.push_str(number),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}
