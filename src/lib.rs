//! The portdamp application: the case-file schema and the pipeline that wires geometry -> mesh ->
//! solver -> results -> files. The binary (`main.rs`) is a thin clap front end over
//! [`commands`]; integration tests drive the same functions.

pub mod case;
pub mod cases;
pub mod commands;
pub mod estimate;
pub mod frf_case;
pub mod oscillation;
pub mod output;
pub mod pipeline;
pub mod progress;
pub mod validate;
pub mod wall_estimate;
