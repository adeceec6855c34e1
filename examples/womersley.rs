//! Womersley pipe study: `cargo run --release --example womersley -- ALPHA [RADIAL_CELLS] [STEPS]`
//! prints the computed and analytic impedance (magnitude, phase) of laminar oscillating pipe flow.

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let alpha: f64 = args.first().map_or(Ok(5.0), |s| s.parse())?;
    let cells: usize = args.get(1).map_or(Ok(16), |s| s.parse())?;
    let steps: usize = args.get(2).map_or(Ok(64), |s| s.parse())?;
    let t = std::time::Instant::now();
    let (z, exact, cycles, repeating) = portdamp::validate::womersley::run(alpha, cells, steps)?;
    println!(
        "alpha {alpha} cells {cells} steps {steps}: |Z| {:.6e} exact {:.6e} ({:+.3} %), arg {:.4} exact {:.4} deg ({:+.3} %); {cycles} cycles, repeating {repeating}, {:.1} s",
        z.norm(),
        exact.norm(),
        100.0 * (z.norm() / exact.norm() - 1.0),
        z.arg().to_degrees(),
        exact.arg().to_degrees(),
        100.0 * (z.arg() / exact.arg() - 1.0),
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
