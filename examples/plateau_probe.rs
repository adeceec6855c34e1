//! Where relaxed SIMPLEC is still moving when its residuals look settled: `cargo run --release
//! --example plateau_probe -- CASE N` runs N SIMPLEC iterations of CASE at its flow.velocity,
//! then 12 more, printing each one's continuity and momentum residuals and the six cells whose
//! u_z changed most (centre, change, value, pressure change), with how far the velocity field
//! moved over one and over two iterations (twice as far over two: a drift, not a flip-flop).
//! BENCHMARKS.md section 1 (the pseudo-transient start) quotes it.

use portdamp::case::Case;
use portdamp::pipeline;

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let case = Case::from_toml(&std::fs::read_to_string(&a[0])?)?;
    let n: usize = a[1].parse()?;
    let v = case.flow.velocity.unwrap_or(0.05);
    let (mut s, _) = pipeline::build_solver(&case, v)?;
    let mut flow = pipeline::starting_flow(&case, &mut s, v)?;
    for it in 1..=n {
        s.relaxed_iteration(&mut flow, it)?;
    }
    let nc = s.mesh.mesh.n_cells();
    let mut prev: Vec<Vec<f64>> = Vec::new();
    for it in n + 1..=n + 12 {
        let p0 = flow.p.internal.clone();
        let u0 = flow.u[0].internal.clone();
        let r = s.relaxed_iteration(&mut flow, it)?;
        let dp: Vec<f64> = (0..nc).map(|i| flow.p.internal[i] - p0[i]).collect();
        let du: Vec<f64> = (0..nc).map(|i| flow.u[0].internal[i] - u0[i]).collect();
        let mut idx: Vec<usize> = (0..nc).collect();
        idx.sort_by(|&x, &y| du[y].abs().partial_cmp(&du[x].abs()).unwrap());
        println!("it {it} cont {:.3e} uz {:.3e}", r.continuity, r.u_z);
        for &i in idx.iter().take(6) {
            let c = s.mesh.mesh.cell_centre[i];
            println!(
                "   cell {i} z {:.5} r {:.5} du {:+.3e} u {:.3e} dp {:+.3e}",
                c[0], c[1], du[i], flow.u[0].internal[i], dp[i]
            );
        }
        prev.push(flow.u[0].internal.clone());
        if prev.len() >= 3 {
            let k = prev.len();
            let d1: f64 = (0..nc)
                .map(|i| (prev[k - 1][i] - prev[k - 2][i]).powi(2))
                .sum::<f64>()
                .sqrt();
            let d2: f64 = (0..nc)
                .map(|i| (prev[k - 1][i] - prev[k - 3][i]).powi(2))
                .sum::<f64>()
                .sqrt();
            println!("   |u_n-u_n-1| {d1:.3e} |u_n-u_n-2| {d2:.3e}");
        }
    }
    Ok(())
}
