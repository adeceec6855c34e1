//! The CFD damping table: port force and damping against the sleeve's relative velocity.
//!
//! Each row is one steady CFD run at relative velocity `v` (negative for reverse flow) with its
//! pressure drops, the axial port force `F_z` and `c = F_z / v`. Rows from runs that did not
//! converge are rejected ([`DampingTable::from_csv`]) or skipped and reported
//! ([`DampingTable::from_csv_skipping_unconverged`]).
//!
//! For the interpolation the table is split into a forward branch (`v > 0`: `(v, F)`) and a reverse
//! branch (`v < 0`: `(|v|, -F)`), each starting at `F(0) = 0` (no flow, no force; a row at
//! `v = 0` is refused: it has no damping `F / v` and no steady solve gives one). A
//! table with only one sign of velocity is taken as odd, `F(-v) = -F(v)`, and both branches are
//! the same.

use crate::error::DampingTableError;

/// The CSV header [`DampingTable::from_csv`] requires (as written by the CFD sweep).
pub const DAMPING_CSV_HEADER: &str =
    "velocity_m_s,dp_inlet_pa,dp_outlet_pa,dp_total_pa,force_z_n,damping_n_s_m,converged";

const COLUMNS: [&str; 7] = [
    "velocity_m_s",
    "dp_inlet_pa",
    "dp_outlet_pa",
    "dp_total_pa",
    "force_z_n",
    "damping_n_s_m",
    "converged",
];

/// One CFD run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DampingRow {
    /// Relative (sleeve) velocity `v`; negative for reverse flow.
    pub velocity_m_s: f64,
    /// Inlet pressure drop.
    pub dp_inlet_pa: f64,
    /// Outlet pressure drop.
    pub dp_outlet_pa: f64,
    /// Total pressure drop.
    pub dp_total_pa: f64,
    /// Axial force on the port `F_z`.
    pub force_z_n: f64,
    /// Damping `c = F_z / v`.
    pub damping_n_s_m: f64,
    /// Whether the CFD run converged.
    pub converged: bool,
}

impl DampingRow {
    /// The six numeric columns in CSV order (all but `converged`).
    pub fn values(&self) -> [f64; 6] {
        [
            self.velocity_m_s,
            self.dp_inlet_pa,
            self.dp_outlet_pa,
            self.dp_total_pa,
            self.force_z_n,
            self.damping_n_s_m,
        ]
    }
}

/// A row left out because its CFD run did not converge.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SkippedRow {
    /// 1-based data row.
    pub row: usize,
    /// Its velocity.
    pub velocity_m_s: f64,
}

/// One flow direction: speeds `|v|` ascending with oriented force `F` (forward) or `-F` (reverse).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Branch {
    /// `0, |v_1|, |v_2|, ...`.
    pub speed_m_s: Vec<f64>,
    /// Force magnitude along the branch, starting with `F(0)`.
    pub force_n: Vec<f64>,
    /// Non-zero speeds (for the damping column).
    pub damping_speed_m_s: Vec<f64>,
    /// Tabulated `c` at those speeds.
    pub damping_n_s_m: Vec<f64>,
}

/// A validated damping table of converged rows sorted by velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingTable {
    rows: Vec<DampingRow>,
    forward: Branch,
    reverse: Branch,
}

impl DampingTable {
    /// Validate rows: finite, converged, distinct velocities, at least 2 distinct non-zero `|v|`.
    pub fn new(rows: &[DampingRow]) -> Result<Self, DampingTableError> {
        for (i, r) in rows.iter().enumerate() {
            check_row(i + 1, r)?;
        }
        let mut order: Vec<usize> = (0..rows.len()).collect();
        order.sort_by(|&a, &b| rows[a].velocity_m_s.total_cmp(&rows[b].velocity_m_s));
        for w in order.windows(2) {
            if rows[w[0]].velocity_m_s == rows[w[1]].velocity_m_s {
                return Err(DampingTableError::DuplicateVelocity {
                    first: w[0].min(w[1]) + 1,
                    second: w[0].max(w[1]) + 1,
                    velocity_m_s: rows[w[0]].velocity_m_s,
                });
            }
        }
        let sorted: Vec<DampingRow> = order.iter().map(|&i| rows[i]).collect();
        let speeds = distinct_speeds(sorted.iter().map(|r| r.velocity_m_s));
        if speeds.len() < 2 {
            return Err(DampingTableError::TooFewRows { rows: speeds.len() });
        }
        let forward = branch(&sorted, 1.0);
        let reverse = branch(&sorted, -1.0);
        let (forward, reverse) = match (forward.speed_m_s.len() > 1, reverse.speed_m_s.len() > 1) {
            (true, false) => (forward.clone(), forward),
            (false, true) => (reverse.clone(), reverse),
            _ => (forward, reverse),
        };
        Ok(DampingTable {
            rows: sorted,
            forward,
            reverse,
        })
    }

    /// Parse a CSV with header [`DAMPING_CSV_HEADER`]; any `converged = false` row is an error.
    pub fn from_csv(text: &str) -> Result<Self, DampingTableError> {
        DampingTable::new(&parse_rows(text)?)
    }

    /// Parse a CSV, leaving out (and returning) the rows whose CFD run did not converge.
    pub fn from_csv_skipping_unconverged(
        text: &str,
    ) -> Result<(Self, Vec<SkippedRow>), DampingTableError> {
        let rows = parse_rows(text)?;
        if !rows.is_empty() && rows.iter().all(|r| !r.converged) {
            return Err(DampingTableError::AllUnconverged { rows: rows.len() });
        }
        let skipped = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.converged)
            .map(|(i, r)| SkippedRow {
                row: i + 1,
                velocity_m_s: r.velocity_m_s,
            })
            .collect();
        let kept: Vec<DampingRow> = rows.into_iter().filter(|r| r.converged).collect();
        Ok((DampingTable::new(&kept)?, skipped))
    }

    /// The rows, sorted by velocity.
    pub fn rows(&self) -> &[DampingRow] {
        &self.rows
    }

    /// Speed range `[lo, hi]` covered by both flow directions: `lo` the larger of the two smallest
    /// non-zero `|v|`, `hi` the smaller of the two largest.
    pub fn speed_range_m_s(&self) -> (f64, f64) {
        let lo = |b: &Branch| b.damping_speed_m_s[0];
        let hi = |b: &Branch| b.speed_m_s[b.speed_m_s.len() - 1];
        (
            lo(&self.forward).max(lo(&self.reverse)),
            hi(&self.forward).min(hi(&self.reverse)),
        )
    }

    /// Forward and reverse branches.
    pub(crate) fn branches(&self) -> [&Branch; 2] {
        [&self.forward, &self.reverse]
    }
}

/// The distinct non-zero speeds `|v|` of `velocities`, ascending.
pub(crate) fn distinct_speeds(velocities: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut speeds: Vec<f64> = velocities.map(f64::abs).filter(|&s| s > 0.0).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    speeds
}

/// Smallest non-zero |velocity| of a row, m/s: 1 nm/s, below any motion of an absorber sleeve
/// (and far above the range where `v |v|` underflows in the force-law fit).
pub const MIN_SPEED_M_S: f64 = 1e-9;
/// Largest |velocity| of a row, m/s: no liquid is pumped through a port at 1 km/s.
pub const MAX_SPEED_M_S: f64 = 1e3;

fn check_row(row: usize, r: &DampingRow) -> Result<(), DampingTableError> {
    for (value, column) in r.values().into_iter().zip(COLUMNS) {
        if !value.is_finite() {
            return Err(DampingTableError::NotFinite { row, column, value });
        }
    }
    let v = r.velocity_m_s;
    if !(MIN_SPEED_M_S..=MAX_SPEED_M_S).contains(&v.abs()) {
        return Err(DampingTableError::Speed {
            row,
            velocity_m_s: v,
            min: MIN_SPEED_M_S,
            max: MAX_SPEED_M_S,
        });
    }
    if r.force_z_n * v < 0.0 || r.damping_n_s_m < 0.0 {
        return Err(DampingTableError::NegativeDamping {
            row,
            velocity_m_s: v,
            force_z_n: r.force_z_n,
            damping_n_s_m: r.damping_n_s_m,
        });
    }
    if !r.converged {
        return Err(DampingTableError::Unconverged {
            row,
            velocity_m_s: r.velocity_m_s,
        });
    }
    Ok(())
}

/// The branch of sign `sign` (+1 forward, -1 reverse) of velocity-sorted rows.
fn branch(sorted: &[DampingRow], sign: f64) -> Branch {
    let mut pts: Vec<(f64, f64, f64)> = sorted
        .iter()
        .filter(|r| sign * r.velocity_m_s > 0.0)
        .map(|r| (r.velocity_m_s.abs(), sign * r.force_z_n, r.damping_n_s_m))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut speed_m_s = vec![0.0];
    let mut force_n = vec![0.0];
    speed_m_s.extend(pts.iter().map(|p| p.0));
    force_n.extend(pts.iter().map(|p| p.1));
    Branch {
        speed_m_s,
        force_n,
        damping_speed_m_s: pts.iter().map(|p| p.0).collect(),
        damping_n_s_m: pts.iter().map(|p| p.2).collect(),
    }
}

fn parse_rows(text: &str) -> Result<Vec<DampingRow>, DampingTableError> {
    use crate::csv_rows::{data_rows, CsvRowsError};
    let rows = data_rows(text, DAMPING_CSV_HEADER).map_err(|e| match e {
        CsvRowsError::Empty => DampingTableError::Header {
            found: String::new(),
            expected: DAMPING_CSV_HEADER,
        },
        CsvRowsError::Header(found) => DampingTableError::Header {
            found,
            expected: DAMPING_CSV_HEADER,
        },
        CsvRowsError::FieldCount { row, found } => DampingTableError::FieldCount {
            row,
            found,
            expected: COLUMNS.len(),
        },
        CsvRowsError::Unreadable { row, message } => DampingTableError::Parse {
            row,
            column: COLUMNS[0],
            text: message,
        },
    })?;
    rows.iter()
        .map(|(row, fields)| parse_row(*row, fields))
        .collect()
}

fn parse_row(row: usize, fields: &[String]) -> Result<DampingRow, DampingTableError> {
    let bad = |k: usize| DampingTableError::Parse {
        row,
        column: COLUMNS[k],
        text: fields[k].to_string(),
    };
    let mut v = [0.0; 6];
    for (k, slot) in v.iter_mut().enumerate() {
        *slot = fields[k].parse().map_err(|_| bad(k))?;
    }
    let converged = match fields[6].to_ascii_lowercase().as_str() {
        "true" => true,
        "false" => false,
        _ => return Err(bad(6)),
    };
    Ok(DampingRow {
        velocity_m_s: v[0],
        dp_inlet_pa: v[1],
        dp_outlet_pa: v[2],
        dp_total_pa: v[3],
        force_z_n: v[4],
        damping_n_s_m: v[5],
        converged,
    })
}
