//! Where a turbulence residual sits on a floor while the flow converges: `cargo run --release
//! --example omega_probe -- CASE N V` runs N relaxed SIMPLEC iterations of CASE at V m/s (printing
//! the k and omega residuals every 100), then 3 more, printing each one's residuals, how many
//! cells hold the floors, and the eight cells whose omega changed most (centre, change, omega, k,
//! and the cell's wall faces if it has any). A change that flips its sign every iteration is a
//! period-2 swing, not a slow approach. docs/method.md (k-omega SST, F1) quotes it.

use portdamp::case::Case;
use portdamp::pipeline;

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(a.len() == 3, "usage: omega_probe CASE N V");
    let case = Case::from_toml(&std::fs::read_to_string(&a[0])?)?;
    let n: usize = a[1].parse()?;
    let v: f64 = a[2].parse()?;
    let (mut s, _) = pipeline::build_solver(&case, v)?;
    let mut flow = pipeline::starting_flow(&case, &mut s, v)?;
    anyhow::ensure!(s.turbulence.is_some(), "the case is laminar");
    for it in 1..=n {
        let r = s.relaxed_iteration(&mut flow, it)?;
        if it % 100 == 0 {
            println!("it {it} k, omega residuals {:?}", r.turbulence);
        }
    }
    let nc = s.mesh.mesh.n_cells();
    let floors = model(&s).base().floors.clone();
    for it in n + 1..=n + 3 {
        let w0 = model(&s).fields()[1].internal.clone();
        let r = s.relaxed_iteration(&mut flow, it)?;
        let (w1, k1) = (
            model(&s).fields()[1].internal.clone(),
            model(&s).fields()[0].internal.clone(),
        );
        println!("it {it} k, omega residuals {:?}", r.turbulence);
        let held = |x: &[f64], floor: f64| x.iter().filter(|&&v| v <= floor * 1.000001).count();
        println!(
            "  cells at the floor: k {}, omega {}",
            held(&k1, floors[0]),
            held(&w1, floors[1])
        );
        let mut idx: Vec<usize> = (0..nc).collect();
        let change = |i: usize| (w1[i] - w0[i]).abs();
        idx.sort_by(|&x, &y| change(y).total_cmp(&change(x)));
        let (walls, values) = model(&s).walls();
        for &i in idx.iter().take(8) {
            let c = s.mesh.mesh.cell_centre[i];
            println!(
                "   cell {i} z {:.5} r {:.6} d_omega {:+.3e} omega {:.4e} k {:.3e}",
                c[0],
                c[1],
                w1[i] - w0[i],
                w1[i],
                k1[i]
            );
            for (wf, wv) in walls.iter().zip(values).filter(|(wf, _)| wf.cell == i) {
                println!(
                    "      wall face {} y {:.3e} m, omega fixed {:.4e}",
                    wf.face, wf.y_m, wv.fixed
                );
            }
        }
    }
    Ok(())
}

fn model(s: &solver::simple::SimpleSolver) -> &dyn solver::turbulence::TurbulenceModel {
    s.turbulence.as_deref().expect("turbulent")
}
