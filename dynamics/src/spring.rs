//! Measured elastomer spring: storage stiffness `k(f)` and loss factor `eta(f)`.
//!
//! The spring enters the absorber as the hysteretic complex stiffness `k(f) (1 + i eta(f))`, valid
//! for steady-state harmonic response only. Between table rows `k` and `eta` are interpolated
//! by monotone cubics in frequency (PCHIP: smooth, no overshoot, so no kinks at the rows enter
//! the FRF); outside the table they are held at the end values and the sample says so
//! ([`TableRange`]).
//!
//! [`APPENDIX_G_55_SHORE_A`] is the seed's appendix G spring (55 Shore A): `k_0` of table I.3 (MN/m,
//! stored here in N/m) and `eta_0` of table I.5, the averages over the test methods.
//! The same data ship as `dynamics/data/spring-55-shore-a.csv`.

use crate::error::SpringTableError;
use crate::interp::{interpolate_monotone_cubic, TableRange};
use crate::model::C64;

/// The CSV header [`SpringTable::from_csv`] requires.
pub const SPRING_CSV_HEADER: &str = "frequency_hz,stiffness_n_m,loss_factor";

/// One measured point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpringRow {
    /// Test frequency.
    pub frequency_hz: f64,
    /// Storage stiffness `k` (N/m).
    pub stiffness_n_m: f64,
    /// Loss factor `eta`.
    pub loss_factor: f64,
}

const fn row(frequency_hz: f64, stiffness_n_m: f64, loss_factor: f64) -> SpringRow {
    SpringRow {
        frequency_hz,
        stiffness_n_m,
        loss_factor,
    }
}

/// Appendix G, tables I.3 (`k_0`, MN/m, written here in N/m) and I.5 (`eta_0`), 55 Shore A.
pub const APPENDIX_G_55_SHORE_A: [SpringRow; 8] = [
    row(5.0, 3_050_000.0, 0.30),
    row(10.0, 3_390_000.0, 0.43),
    row(15.0, 3_540_000.0, 0.49),
    row(19.0, 3_630_000.0, 0.51),
    row(26.0, 4_150_000.0, 0.53),
    row(30.0, 4_660_000.0, 0.56),
    row(35.0, 4_500_000.0, 0.51),
    row(40.0, 5_060_000.0, 0.55),
];

/// The spring at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpringSample {
    /// Storage stiffness `k(f)`.
    pub stiffness_n_m: f64,
    /// Loss factor `eta(f)`.
    pub loss_factor: f64,
    /// Whether `f` lay inside the table (else the end values were used).
    pub range: TableRange,
}

impl SpringSample {
    /// `k (1 + i eta)`.
    pub fn complex_stiffness_n_m(&self) -> C64 {
        C64::new(self.stiffness_n_m, self.stiffness_n_m * self.loss_factor)
    }
}

/// A validated spring table: frequencies `>= 0` strictly increasing, `k > 0`, `eta >= 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringTable {
    frequency_hz: Vec<f64>,
    stiffness_n_m: Vec<f64>,
    loss_factor: Vec<f64>,
}

impl SpringTable {
    /// Validate rows (in order; row numbers in errors are 1-based).
    pub fn new(rows: &[SpringRow]) -> Result<Self, SpringTableError> {
        if rows.is_empty() {
            return Err(SpringTableError::Empty);
        }
        for (i, r) in rows.iter().enumerate() {
            let row = i + 1;
            for (column, value) in [
                ("frequency_hz", r.frequency_hz),
                ("stiffness_n_m", r.stiffness_n_m),
                ("loss_factor", r.loss_factor),
            ] {
                if !value.is_finite() {
                    return Err(SpringTableError::NotFinite { row, column, value });
                }
            }
            if r.frequency_hz < 0.0 {
                return Err(SpringTableError::NegativeFrequency {
                    row,
                    frequency_hz: r.frequency_hz,
                });
            }
            if i > 0 && r.frequency_hz <= rows[i - 1].frequency_hz {
                return Err(SpringTableError::NotIncreasing {
                    row,
                    frequency_hz: r.frequency_hz,
                    previous_hz: rows[i - 1].frequency_hz,
                });
            }
            if r.stiffness_n_m <= 0.0 {
                return Err(SpringTableError::NonPositiveStiffness {
                    row,
                    stiffness_n_m: r.stiffness_n_m,
                });
            }
            if r.loss_factor < 0.0 {
                return Err(SpringTableError::NegativeLossFactor {
                    row,
                    loss_factor: r.loss_factor,
                });
            }
        }
        Ok(SpringTable {
            frequency_hz: rows.iter().map(|r| r.frequency_hz).collect(),
            stiffness_n_m: rows.iter().map(|r| r.stiffness_n_m).collect(),
            loss_factor: rows.iter().map(|r| r.loss_factor).collect(),
        })
    }

    /// The appendix G 55 Shore A spring ([`APPENDIX_G_55_SHORE_A`], valid by construction;
    /// a test checks it against [`SpringTable::new`]).
    pub fn appendix_g() -> Self {
        let rows = &APPENDIX_G_55_SHORE_A;
        SpringTable {
            frequency_hz: rows.iter().map(|r| r.frequency_hz).collect(),
            stiffness_n_m: rows.iter().map(|r| r.stiffness_n_m).collect(),
            loss_factor: rows.iter().map(|r| r.loss_factor).collect(),
        }
    }

    /// Parse a CSV with header [`SPRING_CSV_HEADER`]; blank lines are ignored.
    pub fn from_csv(text: &str) -> Result<Self, SpringTableError> {
        use crate::csv_rows::{data_rows, CsvRowsError};
        const COLUMNS: [&str; 3] = ["frequency_hz", "stiffness_n_m", "loss_factor"];
        let data = data_rows(text, SPRING_CSV_HEADER).map_err(|e| match e {
            CsvRowsError::Empty => SpringTableError::Empty,
            CsvRowsError::Header(found) => SpringTableError::Header {
                found,
                expected: SPRING_CSV_HEADER,
            },
            CsvRowsError::FieldCount { row, found } => SpringTableError::FieldCount {
                row,
                found,
                expected: COLUMNS.len(),
            },
            CsvRowsError::Unreadable { row, message } => SpringTableError::Number {
                row,
                column: COLUMNS[0],
                text: message,
            },
        })?;
        let mut rows = Vec::new();
        for (row, fields) in data {
            let mut v = [0.0; 3];
            for (k, (text, column)) in fields.iter().zip(COLUMNS).enumerate() {
                v[k] = text.parse().map_err(|_| SpringTableError::Number {
                    row,
                    column,
                    text: text.to_string(),
                })?;
            }
            rows.push(SpringRow {
                frequency_hz: v[0],
                stiffness_n_m: v[1],
                loss_factor: v[2],
            });
        }
        SpringTable::new(&rows)
    }

    /// The rows, in increasing frequency.
    pub fn rows(&self) -> Vec<SpringRow> {
        (0..self.frequency_hz.len())
            .map(|i| SpringRow {
                frequency_hz: self.frequency_hz[i],
                stiffness_n_m: self.stiffness_n_m[i],
                loss_factor: self.loss_factor[i],
            })
            .collect()
    }

    /// Lowest and highest tabulated frequency.
    pub fn frequency_range_hz(&self) -> (f64, f64) {
        let n = self.frequency_hz.len();
        (self.frequency_hz[0], self.frequency_hz[n - 1])
    }

    /// `k(f)` and `eta(f)` by monotone cubic interpolation, clamped (and flagged) outside the
    /// table.
    pub fn at(&self, frequency_hz: f64) -> SpringSample {
        let (stiffness_n_m, range) =
            interpolate_monotone_cubic(&self.frequency_hz, &self.stiffness_n_m, frequency_hz);
        let (loss_factor, _) =
            interpolate_monotone_cubic(&self.frequency_hz, &self.loss_factor, frequency_hz);
        SpringSample {
            stiffness_n_m,
            loss_factor,
            range,
        }
    }
}
