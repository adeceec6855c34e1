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

/// Progress of a periodic solve: a bar of cycles with each finished cycle's energy on a terminal,
/// a line per cycle otherwise; nothing when quiet.
pub struct CycleProgress {
    bar: indicatif::ProgressBar,
    label: String,
    terminal: bool,
    quiet: bool,
    residual: f64,
}

impl CycleProgress {
    /// A reporter for the periodic solve called `label` of at most `max_cycles` cycles.
    pub fn new(label: &str, max_cycles: usize, quiet: bool) -> CycleProgress {
        let terminal = std::io::stderr().is_terminal();
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(max_cycles as u64),
            if quiet || !terminal {
                indicatif::ProgressDrawTarget::hidden()
            } else {
                indicatif::ProgressDrawTarget::stderr()
            },
        );
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} [{bar:30}] cycle {pos}/{len} {elapsed}  {msg}",
            )
            .expect("a valid template"),
        );
        bar.set_prefix(label.to_string());
        CycleProgress {
            bar,
            label: label.to_string(),
            terminal,
            quiet,
            residual: 0.0,
        }
    }

    /// Reports an event of the solve.
    pub fn update(&mut self, event: solver::periodic::PeriodicEvent) {
        use solver::periodic::PeriodicEvent;
        match event {
            PeriodicEvent::Iteration(r) => self.residual = r.max(),
            PeriodicEvent::Cycle {
                cycle,
                max_cycles,
                energy_j,
                change,
            } => {
                let change = change.map_or(String::new(), |c| {
                    format!(" ({:.3} % from the cycle before)", 100.0 * c)
                });
                let line = format!(
                    "cycle {cycle}/{max_cycles}: energy int F_z U dt = {energy_j:.6e} J{change}, \
                     last step residual {:.2e}",
                    self.residual
                );
                self.bar.set_position(cycle as u64);
                self.bar.set_message(line.clone());
                if !self.quiet && !self.terminal {
                    eprintln!("{} {line}", self.label);
                }
            }
        }
    }

    /// Ends the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
