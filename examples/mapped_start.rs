//! Whether a sweep point meshed for its own y+ starts faster from its neighbour's state mapped
//! onto its mesh than from the cold start: `cargo run --release --example mapped_start -- CASE
//! V_FROM V_TO` solves CASE at V_FROM, then V_TO both ways, and prints iterations, wall seconds,
//! the kind of answer and dp_total and F_z of each (issue 33, item 4).

use portdamp::case::Case;
use portdamp::pipeline;

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let case = Case::from_toml(&std::fs::read_to_string(&a[0])?)?;
    let (from, to): (f64, f64) = (a[1].parse()?, a[2].parse()?);
    let neighbour = pipeline::solve(&case, from, |_| {})?;
    println!(
        "| start | iterations | s | answer | dp_total [Pa] | F_z [N] |\n|---|---|---|---|---|---|"
    );
    let row = |tag: &str, s: &pipeline::Summary| {
        println!(
            "| {tag} | {} | {:.2} | {} | {:.2} | {:.4} |",
            s.iterations,
            s.wall_seconds,
            s.convergence.name(),
            s.dp_total_pa,
            s.force_z_n
        )
    };
    row(&format!("{from} m/s (cold)"), &neighbour.summary);
    let cold = pipeline::solve(&case, to, |_| {})?;
    row(&format!("{to} m/s cold"), &cold.summary);
    let mapped = pipeline::solve_from(&case, to, Some(&neighbour), |_| {})?;
    row(&format!("{to} m/s from {from} mapped"), &mapped.summary);
    Ok(())
}
