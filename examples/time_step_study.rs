//! The time loop's answer against its time step and outer correctors: `cargo run --release
//! --example time_step_study -- CASE ITERATIONS [SCALE...]` runs ITERATIONS SIMPLEC iterations of
//! CASE at its flow.velocity, then from that state the time loop at each SCALE times the
//! automatic step (and at 2, 3 and 5 outer correctors at the automatic step), each to the
//! statistical stop, and prints the means of dp_total and F_z with their 95 % half-widths.

use portdamp::case::Case;
use portdamp::pipeline;
use solver::transient::{AverageStop, TimeControls};

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let case = Case::from_toml(&std::fs::read_to_string(&a[0])?)?;
    let n: usize = a[1].parse()?;
    let scales: Vec<f64> = a[2..].iter().map(|s| s.parse()).collect::<Result<_, _>>()?;
    let v = case.flow.velocity.unwrap_or(0.05);
    // The solver holds the iteration's state (Rhie-Chow history, turbulence): each run starts
    // from a fresh one taken through the same deterministic SIMPLEC iterations.
    let simplec = || -> anyhow::Result<_> {
        let (mut s, _) = pipeline::build_solver(&case, v)?;
        let mut flow = pipeline::starting_flow(&case, &mut s, v)?;
        for it in 1..=n {
            s.relaxed_iteration(&mut flow, it)?;
        }
        Ok((s, flow))
    };
    let (s, flow) = simplec()?;
    println!(
        "after {n} SIMPLEC iterations: automatic step {:.3e} s",
        TimeControls::for_flow(&s, &flow).dt_s
    );
    let auto = TimeControls::for_flow(&s, &flow);
    let stop = AverageStop::for_settings(&s.settings);
    let mut runs: Vec<(String, TimeControls)> = scales
        .iter()
        .map(|k| {
            let c = TimeControls {
                dt_s: k * auto.dt_s,
                ..auto
            };
            (format!("dt x {k}"), c)
        })
        .collect();
    for outer in [2, 3, 5] {
        let c = TimeControls {
            outer_correctors: outer,
            ..auto
        };
        runs.push((format!("{outer} outer"), c));
    }
    println!("| run | dt [s] | steps | iterations | dp_total [Pa] | F_z [N] | settled | wall s |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, c) in runs {
        let (mut solver, start) = simplec()?;
        let t0 = std::time::Instant::now();
        let t = solver.solve_transient(start, &c, &stop, n + 1, |_| {})?;
        let avg = &t.average;
        let show = |i: Option<solver::statistics::MeanInterval>, m: f64| {
            i.map_or(format!("{m:.2} (no interval)"), |i| {
                format!("{:.2} +- {:.2}", i.mean, i.half_width_95)
            })
        };
        println!(
            "| {name} | {:.3e} | {} | {} | {} | {} | {} | {:.2} |",
            c.dt_s,
            avg.time_steps,
            t.history.len(),
            show(avg.dp_total_interval, avg.dp_total_pa.mean),
            show(avg.force_z_interval, avg.force_z_n.mean),
            avg.settled,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
