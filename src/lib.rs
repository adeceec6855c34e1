//! The portdamp application: the case-file schema and the pipeline that wires geometry -> mesh ->
//! solver -> results -> files. The binary (`main.rs`) is a thin clap front end over
//! [`commands`]; integration tests drive the same functions.

/// `println!` that ignores a closed stdout (`portdamp run | head -1`): the run goes on to write
/// its files and manifest whether or not anyone still reads; std's `println!` would panic.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// `print!` that ignores a closed stdout, as [`say!`].
#[macro_export]
macro_rules! say_inline {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

pub mod case;
pub mod cases;
pub mod commands;
pub mod dimensions;
pub mod estimate;
pub mod executor;
pub mod frf_case;
pub mod loss_budget;
pub mod oscillation;
pub mod output;
pub mod pipeline;
pub mod progress;
pub mod textbook;
pub mod validate;
pub mod wall_estimate;
