//! Periodic-solve settings study: `cargo run --release --example oscillate_study -- CASE MODEL
//! FREQUENCY_HZ AMPLITUDE_M STEPS OUTER_TOLERANCE` prints c_eq, L_eq, cycles and cost;
//! `CORRECTORS=N` sets the outer iterations a step may take.

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(
        a.len() == 6,
        "CASE MODEL FREQUENCY_HZ AMPLITUDE_M STEPS OUTER_TOLERANCE"
    );
    let case = portdamp::commands::oscillate::read_case(std::path::Path::new(&a[0]), Some(&a[1]))?;
    let o = portdamp::oscillation::Oscillation {
        frequency_hz: a[2].parse()?,
        amplitude_m: a[3].parse()?,
        steps_per_cycle: a[4].parse()?,
        max_cycles: portdamp::oscillation::MAX_CYCLES,
        phases: 0,
        probe_planes_m: None,
        outer_tolerance: a[5].parse()?,
        outer_correctors: match std::env::var("CORRECTORS") {
            Ok(n) => n.parse()?,
            Err(_) => portdamp::oscillation::OUTER_CORRECTORS,
        },
    };
    let mut trace = Vec::new();
    let r = portdamp::oscillation::oscillate(&case, &o, None, |e| {
        if let solver::periodic::PeriodicEvent::Iteration(r) = e {
            trace.push(r.clone())
        }
    })?;
    if std::env::var("TRACE").is_ok() {
        for r in trace.iter().rev().take(45).rev() {
            println!("{r:?}");
        }
    }
    let s = &r.summary;
    let iterations: usize = r.records.iter().map(|x| x.outer_iterations).sum();
    println!(
        "{} {} {} Hz X {:.3e}: steps {} tol {:e}: c_eq {:.6e} L_eq {:.6e} higher {:.3} cycles {} repeat {} \
         change {:?} outer/step {:.1} max residual {:.2e} cells {} {:.1} s",
        case.name,
        s.model,
        s.frequency_hz,
        s.amplitude_m,
        s.steps_per_cycle,
        o.outer_tolerance,
        s.c_eq_n_s_m,
        s.equivalent_length_m,
        s.force_higher_harmonics_share,
        s.cycles,
        s.cycles_repeat,
        s.cycle_energy_change,
        iterations as f64 / r.records.len() as f64,
        s.max_step_residual,
        s.cells,
        s.wall_seconds
    );
    Ok(())
}
