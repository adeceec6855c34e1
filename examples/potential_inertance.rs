//! Potential-flow equivalent length of a designer port against the non-orthogonal correctors:
//! `cargo run --release --example potential_inertance -- PORT [RADIAL_CELLS]`.

use portdamp::validate::battery::{self, Point};

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let i: usize = a.first().map_or(Ok(3), |s| s.parse())?;
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let point = Point::laminar_closed(i);
    let mut case = portdamp::case::Case::from_toml(&ports[i].case_toml(&point))?;
    if let Some(n) = a.get(1) {
        case.mesh.radial_cells = n.parse()?;
    }
    let mesh = geometry::Mesh::build(&case.outline, &case.mesh_controls(0.01))?;
    let cells = mesh.n_cells();
    let mut solver = portdamp::pipeline::solver_on_mesh(&case, mesh, 0.01)?;
    for k in [0, 1, 2, 3, 5, 8, 16, 32] {
        let l =
            portdamp::oscillation::potential_flow_equivalent_length(&case, &mut solver, 0.01, k)?;
        println!("port {i} cells {cells} correctors {k}: L_eq {l:.7e} m");
    }
    Ok(())
}
