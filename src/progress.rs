//! Residual reporting during a solve: a live line on a terminal, periodic log lines otherwise.

use solver::flow::Residuals;
use std::io::{IsTerminal, Write};

/// Prints residuals of a running solve to stderr.
pub struct Progress {
    label: String,
    equations: Vec<&'static str>,
    every: usize,
    terminal: bool,
    quiet: bool,
}

impl Progress {
    /// A reporter for the solve called `label` with these turbulence `equations` (their
    /// residuals follow the momentum and continuity ones); `quiet` prints nothing.
    pub fn new(label: &str, equations: Vec<&'static str>, quiet: bool) -> Progress {
        Progress {
            label: label.to_string(),
            equations,
            every: 50,
            terminal: std::io::stderr().is_terminal(),
            quiet,
        }
    }

    /// Reports one iteration's residuals.
    pub fn update(&mut self, r: &Residuals) {
        if self.quiet {
            return;
        }
        let mut line = format!(
            "{} iter {:>5}  U_z {:9.3e}  U_r {:9.3e}  continuity {:9.3e}",
            self.label, r.iteration, r.u_z, r.u_r, r.continuity
        );
        for (name, value) in self.equations.iter().zip(&r.turbulence) {
            line.push_str(&format!("  {name} {value:9.3e}"));
        }
        let mut err = std::io::stderr();
        if self.terminal {
            let _ = write!(err, "\r{line}");
            let _ = err.flush();
        } else if r.iteration == 1 || r.iteration.is_multiple_of(self.every) {
            let _ = writeln!(err, "{line}");
        }
    }

    /// Ends the live line.
    pub fn finish(&self, message: &str) {
        if self.quiet {
            return;
        }
        if self.terminal {
            eprintln!();
        }
        eprintln!("{} {message}", self.label);
    }
}
