//! The sharp-edged contraction of `fitting_study` solved by portdamp and exported for simpleFoam
//! on the same mesh (not part of CI; `benches/fitting_openfoam.py` runs both and compares):
//! `cargo run --release --example fitting_openfoam -- SIGMA RE MODEL OUT [RADIAL_CELLS YPLUS]`.
//! Prints one JSON line: portdamp's K, dp_total between the end planes and the mesh.

use portdamp::output::openfoam;
use portdamp::validate::fittings::{contraction_case, loss_coefficient, Treatment};
use portdamp::validate::measure::rennels_contraction;

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(
        a.len() == 4 || a.len() == 6,
        "usage: fitting_openfoam SIGMA RE MODEL OUT [RADIAL_CELLS YPLUS]"
    );
    let (sigma, re): (f64, f64) = (a[0].parse()?, a[1].parse()?);
    let t = Treatment {
        model: &a[2],
        radial_cells: a.get(4).map(|n| n.parse()).transpose()?,
        first_cell_yplus: a.get(5).map(|n| n.parse()).transpose()?,
    };
    let (case, layout) = contraction_case(sigma, re, None, t)?;
    let (k, solved) = loss_coefficient(&case, &layout)?;
    let s = solved.summary;
    let converged = s.converged;
    let v = layout.inlet_velocity_m_s;
    let poly = openfoam::export(&case, v, std::path::Path::new(&a[3]), 20_000)?;
    println!(
        "{{\"k\": {k}, \"rennels\": {}, \"converged\": {converged}, \"dp_total_pa\": {}, \
         \"small_velocity_m_s\": {}, \"cells\": {}, \"openfoam_cells\": {}, \"iterations\": {}}}",
        rennels_contraction(sigma.sqrt()),
        s.dp_total_pa,
        layout.small_velocity_m_s,
        s.cells,
        poly.cells,
        s.iterations
    );
    Ok(())
}
