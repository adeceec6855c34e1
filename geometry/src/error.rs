//! Errors of outline construction and meshing; each names the offending key and value.

use thiserror::Error;

/// A geometry or mesh request that cannot be honoured.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// A parameter lies outside its allowed range.
    #[error("{key} = {value}: {allowed}")]
    OutOfRange {
        /// Case-file key, e.g. `geometry.port_diameter`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed, in words.
        allowed: String,
    },
    /// The mesh would hold more cells than any case is meant to (or memory holds).
    #[error(
        "mesh = {cells:.3e} cells (radial_cells = {radial_cells}, aspect_ratio = {aspect_ratio}): \
         at most {max} cells, {share_percent:.0} % of them between z = {z0_m} and {z1_m} m: lower \
         mesh.radial_cells, raise mesh.aspect_ratio or shorten that part",
        z0_m = z_m[0],
        z1_m = z_m[1]
    )]
    TooManyCells {
        /// The estimated cell count.
        cells: f64,
        /// The most a mesh may hold.
        max: usize,
        /// The controls it was asked with.
        radial_cells: usize,
        /// The controls it was asked with.
        aspect_ratio: f64,
        /// Axial extent of the columns holding the most cells, m (the outline's segment
        /// between two of its vertices' z).
        z_m: [f64; 2],
        /// Their share of the cells, %.
        share_percent: f64,
    },
    /// The port wall polyline crosses itself or runs backwards in z.
    #[error("{key}: {reason}")]
    BadProfile {
        /// Case-file key of the polyline.
        key: String,
        /// Which segments are at fault.
        reason: String,
    },
}

impl GeometryError {
    /// Shorthand for [`GeometryError::OutOfRange`].
    pub fn range(key: &str, value: impl ToString, allowed: &str) -> Self {
        let value = value.to_string();
        // An f64 prints every digit (1e200 as 201 of them): a long number is shown as {:e}.
        let value = match value.parse::<f64>() {
            Ok(v) if value.len() > 24 => format!("{v:e}"),
            _ => value,
        };
        GeometryError::OutOfRange {
            key: key.to_string(),
            value,
            allowed: allowed.to_string(),
        }
    }
}
