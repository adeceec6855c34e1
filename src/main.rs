//! `portdamp`: damping of the tuning port of a hydraulic inertial vibration absorber by
//! axisymmetric finite-volume CFD. Each subcommand is a short script over the crates.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

use portdamp::commands;
use portdamp::output::run_set::Existing;

/// Axisymmetric (r-z) finite-volume CFD of absorber tuning ports: pressure drop, port force and
/// damping coefficient versus port velocity.
#[derive(Parser)]
#[command(name = "portdamp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Solve a case whose sizes or port Reynolds number lie far outside what portdamp is
    /// validated for (without it such a case is refused as a likely unit slip).
    #[arg(long, global = true)]
    accept_dimensions: bool,
    /// Write every plot as a PNG beside its SVG too (for reports and slides).
    #[arg(long, global = true)]
    png: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one case at one velocity; write summary.json and fields.vtu.
    Solve {
        /// Case file (TOML); see the README for every key.
        case: PathBuf,
        /// Relative (reservoir bulk) velocity in m/s, overriding flow.velocity; negative = reverse flow.
        #[arg(long, allow_negative_numbers = true)]
        velocity: Option<f64>,
        /// Output directory (created if needed).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
        /// Print no residuals.
        #[arg(long)]
        quiet: bool,
    },
    /// Solve every velocity of flow.velocities (in parallel) into the damping table damping.csv/json,
    /// one VTU per point with sweep.pvd, and SVG plots of pressure drop, force and damping.
    Sweep {
        /// Case file (TOML).
        case: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
        /// Also verify c at every point on two coarser meshes (as `verify`, this ratio) and
        /// write its grid-convergence index into damping.json.
        #[arg(long, num_args = 0..=1, default_missing_value = "1.4142135623730951")]
        verify: Option<f64>,
        /// Keep the points an earlier, unfinished or shorter sweep of the same case and
        /// settings left in the output directory (checked by hash, files untouched) and solve
        /// only the rest.
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Solve every velocity with this second turbulence model too (meshed for its own wall
        /// treatment) and put its answer beside the case model's in damping.json
        /// (`model_spread`): how far two models lie apart on this port.
        #[arg(long, value_name = "MODEL")]
        spread: Option<String>,
    },
    /// Overlay the damping tables of several sweep directories (figure E.24) and print their
    /// dp_total and c ratios to the first; writes compare-*.svg.
    Compare {
        /// Sweep output directories (each with a damping.json), the first is the reference.
        #[arg(required = true, num_args = 1..)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
    },
    /// Absorber FRFs (seed appendices A-C): receptances, force transmissibility, modes and the
    /// isolation notch; with --damping the absorber damper comes from a CFD damping table.
    Frf {
        /// Model file (TOML): [model], [frequency], optional [hydraulic], [spring], [damping], [plot].
        model: PathBuf,
        /// A damping.csv written by `portdamp sweep` (replaces the absorber damper c).
        #[arg(long)]
        damping: Option<PathBuf>,
        /// A map.json written by `portdamp oscillate --map` (replaces the absorber damper c and
        /// the port fluid's mass by c_eq and rho A_d L_eq, interpolated in amplitude and frequency).
        #[arg(long)]
        oscillation: Option<PathBuf>,
        /// Leave out the rows of --damping that did not converge (without it such a table is
        /// refused), with a warning per row.
        #[arg(long)]
        skip_unconverged: bool,
        /// When the port recorded with --damping/--oscillation differs from the model file's:
        /// `table` or `model` says which the FRF rests on (without it the mismatch is refused).
        #[arg(long, value_enum)]
        port_from: Option<commands::frf::PortFrom>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
    },
    /// Write the same case for OpenFOAM v1912 simpleFoam (wedge polyMesh, 0/, constant/, system/).
    ExportOpenfoam {
        /// Case file (TOML).
        case: PathBuf,
        /// Relative velocity in m/s, overriding flow.velocity.
        #[arg(long, allow_negative_numbers = true)]
        velocity: Option<f64>,
        /// Output directory: the OpenFOAM case.
        #[arg(long)]
        out: PathBuf,
        /// simpleFoam iterations (endTime), at least 1.
        #[arg(long, default_value_t = 5000,
              value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
        iterations: usize,
        /// Export the oscillating flow instead (pimpleFoam, as `oscillate` runs it): drive
        /// frequency F, Hz; needs --amplitude.
        #[arg(long, allow_negative_numbers = true, requires = "amplitude")]
        frequency: Option<f64>,
        /// Relative displacement amplitude X, m, of the oscillating export.
        #[arg(long, allow_negative_numbers = true, requires = "frequency")]
        amplitude: Option<f64>,
        /// Cycles the oscillating export runs (endTime).
        #[arg(long, default_value_t = 5)]
        cycles: usize,
        /// Time steps per cycle of the oscillating export.
        #[arg(long, default_value_t = portdamp::oscillation::STEPS_PER_CYCLE)]
        steps_per_cycle: usize,
        /// A flow.model replacing the case's.
        #[arg(long)]
        model: Option<String>,
    },
    /// Solution verification: solve the case on its own mesh and two coarser ones, print the
    /// observed order, Richardson extrapolation and grid-convergence index of dp_total, dp_inlet,
    /// dp_outlet, F_z and c (Celik et al. 2008), and write verify.json.
    Verify {
        /// Case file (TOML); its mesh is the finest of the three.
        case: PathBuf,
        /// Relative (reservoir bulk) velocity in m/s, overriding flow.velocity; negative = reverse flow.
        #[arg(long, allow_negative_numbers = true)]
        velocity: Option<f64>,
        /// Ratio of mesh.radial_cells between the meshes, in [1.3, 2].
        #[arg(long, default_value_t = portdamp::commands::verify::DEFAULT_RATIO)]
        ratio: f64,
        /// Output directory (created if needed).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
    },
    /// Run the validation cases (analytic and published references); print the table and write
    /// validation.json. Exit code 4 when a check fails.
    Validate {
        /// Coarser meshes and fewer points: a few minutes on 2 cores (part of the test suite).
        #[arg(long)]
        quick: bool,
        /// Run the geometry battery instead: seeded designer ports, both models, both
        /// directions, both kinds of ends (battery.json, exit 4 when a point gives no answer).
        #[arg(long)]
        battery: bool,
        /// Battery seed.
        #[arg(long, default_value_t = portdamp::validate::battery::SEED)]
        seed: u64,
        /// Battery ports (at least 1).
        #[arg(long, default_value_t = portdamp::validate::battery::PORTS,
              value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
        ports: usize,
        /// Battery: the RANS model of the turbulent points (a flow.model name).
        #[arg(long, default_value = "k-epsilon")]
        model: String,
        /// Battery: mesh the turbulent points for this first-cell y+ (mesh.first_cell_yplus).
        #[arg(long)]
        first_cell_yplus: Option<f64>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
    },
    /// Oscillating flow: the port driven by the relative motion x = X sin(2 pi F t) until the
    /// cycles repeat; writes oscillate.json (c_eq, L_eq, quasi-steady ratio, Womersley and
    /// Keulegan-Carpenter numbers), history.csv, loop.svg and phases.pvd. --map: over a grid of
    /// frequencies and amplitudes, in parallel (map.csv, map.json, map-*.svg).
    Oscillate {
        /// Case file (TOML).
        case: PathBuf,
        /// Drive frequency F, Hz.
        #[arg(long, allow_negative_numbers = true)]
        frequency: Option<f64>,
        /// Relative displacement amplitude X, m.
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Cycles at most (the loop stops earlier once the cycles repeat).
        #[arg(long, default_value_t = portdamp::oscillation::MAX_CYCLES)]
        cycles: usize,
        /// Time steps per cycle.
        #[arg(long, default_value_t = portdamp::oscillation::STEPS_PER_CYCLE)]
        steps_per_cycle: usize,
        /// A flow.model replacing the case's (log-law k-epsilon does not hold in a Stokes layer).
        #[arg(long)]
        model: Option<String>,
        /// A steady damping.csv (portdamp sweep) for the quasi-steady prediction; without it the
        /// steady table is solved here.
        #[arg(long)]
        table: Option<PathBuf>,
        /// No quasi-steady prediction (no steady solves).
        #[arg(long)]
        no_quasi_steady: bool,
        /// Run the map over --frequencies and --amplitudes.
        #[arg(long)]
        map: bool,
        /// Map frequencies, Hz (default 5, 10, 20, 40).
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        frequencies: Vec<f64>,
        /// Map amplitudes, m (default: Keulegan-Carpenter numbers 1, 5 and 20 on the narrowest bore).
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        amplitudes: Vec<f64>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
        /// With --map: keep the points an earlier, unfinished map of the same case and drive
        /// left whole in the output directory (checked by hash) and solve only the rest.
        #[arg(long, conflicts_with = "force", requires = "map")]
        resume: bool,
        /// Print no residuals.
        #[arg(long)]
        quiet: bool,
    },
    /// Mesh a case, check the mesh invariants, print its quality and write mesh.vtu.
    Mesh {
        /// Case file (TOML).
        case: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
    },
    /// Run the embedded default job (the seed sudden and conical ports) without any case file.
    Run {
        /// Output directory (one sub-directory per case).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Replace the files of an earlier run in the output directory (without it such a
        /// directory is refused).
        #[arg(long)]
        force: bool,
        /// Print no residuals.
        #[arg(long)]
        quiet: bool,
    },
}

/// `--force`: replace an earlier run's files; else refuse a folder that holds them.
fn existing(force: bool) -> Existing {
    if force {
        Existing::Replace
    } else {
        Existing::Refuse
    }
}

fn main() -> ExitCode {
    // An interrupted run removes its temporary files and exits as shells expect (128 + SIGINT).
    let _ = ctrlc::set_handler(|| {
        portdamp::output::run_set::abandon_open_sets();
        eprintln!("interrupted: the output folder has no manifest.json (an incomplete set)");
        std::process::exit(130);
    });
    let cli = Cli::parse();
    portdamp::dimensions::accept_implausible(cli.accept_dimensions);
    if cli.png {
        if let Err(e) = portdamp::output::png::enable() {
            eprintln!("error: {e:#}");
            return ExitCode::from(1);
        }
    }
    let result = match cli.command {
        Command::Solve {
            case,
            velocity,
            out,
            quiet,
            force,
        } => commands::solve::run(&case, velocity, &out, quiet, existing(force)),
        Command::Sweep {
            case,
            out,
            quiet,
            verify,
            force,
            resume,
            spread,
        } => commands::sweep::run(
            &case,
            &out,
            commands::sweep::SweepOptions {
                verify,
                quiet,
                spread,
                existing: if resume {
                    Existing::Resume
                } else {
                    existing(force)
                },
            },
        ),
        Command::Verify {
            case,
            velocity,
            ratio,
            out,
            force,
        } => commands::verify::run(&case, velocity, ratio, &out, existing(force)),
        Command::Validate {
            quick,
            battery,
            seed,
            ports,
            model,
            first_cell_yplus,
            out,
            force,
        } => match if battery {
            commands::validate::rans(&model, first_cell_yplus).and_then(|rans| {
                commands::validate::battery(seed, ports, &rans, &out, existing(force))
            })
        } else {
            commands::validate::run(quick, &out, existing(force))
        } {
            Ok(true) => Ok(()),
            Ok(false) => {
                eprintln!("error: a validation check failed (see the table)");
                return ExitCode::from(4);
            }
            Err(e) => Err(e),
        },
        Command::Frf {
            model,
            damping,
            oscillation,
            skip_unconverged,
            port_from,
            out,
            force,
        } => commands::frf::run(
            &model,
            &commands::frf::Inputs {
                damping: damping.as_deref(),
                oscillation: oscillation.as_deref(),
                skip_unconverged,
                port_from,
            },
            &out,
            existing(force),
        ),
        Command::ExportOpenfoam {
            case,
            velocity,
            out,
            iterations,
            frequency,
            amplitude,
            cycles,
            steps_per_cycle,
            model,
        } => {
            let periodic =
                frequency
                    .zip(amplitude)
                    .map(|(f, x)| commands::export_openfoam::Periodic {
                        frequency_hz: f,
                        amplitude_m: x,
                        cycles,
                        steps_per_cycle,
                    });
            commands::export_openfoam::run(
                &case,
                velocity,
                &out,
                iterations,
                periodic,
                model.as_deref(),
            )
        }
        Command::Compare { dirs, out, force } => {
            commands::compare::run(&dirs, &out, existing(force))
        }
        Command::Mesh { case, out, force } => commands::mesh::run(&case, &out, existing(force)),
        Command::Oscillate {
            case,
            frequency,
            amplitude,
            cycles,
            steps_per_cycle,
            model,
            table,
            no_quasi_steady,
            map,
            frequencies,
            amplitudes,
            out,
            quiet,
            force,
            resume,
        } => commands::oscillate::run(
            &case,
            &commands::oscillate::Options {
                frequency_hz: frequency,
                amplitude_m: amplitude,
                cycles,
                steps_per_cycle,
                model,
                table,
                no_quasi_steady,
                map,
                frequencies_hz: frequencies,
                amplitudes_m: amplitudes,
                out,
                quiet,
                existing: if resume {
                    Existing::Resume
                } else {
                    existing(force)
                },
            },
        ),
        Command::Run { out, quiet, force } => commands::run::run(&out, quiet, existing(force)),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(commands::exit_code(&e))
        }
    }
}
