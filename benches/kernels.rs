//! Criterion benchmarks of the hot kernels on the seed sudden port (k-epsilon, 0.05 m/s, 3.8k
//! cells) in a developed state (200 outer iterations from the potential-flow start):
//! momentum assembly of U_z, the pressure-correction solve (numeric Cholesky + solve, symbolic
//! phase reused; and multigrid CG to the default relTol) and one whole SIMPLE iteration. Run:
//! `cargo bench --bench kernels`; criterion reports a regression against the previous run.

use criterion::{criterion_group, criterion_main, Criterion};
use portdamp::case::Case;
use portdamp::pipeline;
use solver::gradient::green_gauss;
use solver::linear::{AmgPcg, DirectSolver, Factorisation};
use solver::matrix::FvVectorMatrix;
use solver::momentum::{self, MomentumInputs};
use solver::{Flow, SimpleSolver};

fn developed() -> (SimpleSolver, Flow) {
    solver::linear::use_single_thread();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/seed-sudden.toml");
    // The seed sudden port with the log-law k-epsilon on its graded mesh (3 804 cells at the default
    // 16 radial cells), as BENCHMARKS.md measures it: the shipped case is on SST.
    let text = std::fs::read_to_string(path).unwrap();
    let case =
        Case::from_toml(&text.replace("model = \"k-omega-sst\"", "model = \"k-epsilon\"")).unwrap();
    assert_eq!(case.flow.model.name(), "k-epsilon");
    // The graded mesh, not the log-layer one k-epsilon takes by default since issue 33.
    let case = Case {
        first_cell_yplus: None,
        ..case
    };
    let (mut solver, _) = pipeline::build_solver(&case, 0.05).unwrap();
    let mut flow = pipeline::starting_flow(&case, &mut solver, 0.05).unwrap();
    for it in 1..=200 {
        solver.relaxed_iteration(&mut flow, it).unwrap();
    }
    (solver, flow)
}

fn kernels(c: &mut Criterion) {
    let (mut solver, mut flow) = developed();
    let mesh = &solver.mesh;
    let grad_u = [green_gauss(mesh, &flow.u[0]), green_gauss(mesh, &flow.u[1])];
    let grad_p = green_gauss(mesh, &flow.p);
    let mut m = FvVectorMatrix::zeros(mesh);
    c.bench_function("momentum assembly, both components (3.8k cells)", |b| {
        b.iter(|| {
            let inputs = MomentumInputs {
                phi: &flow.phi,
                u: &flow.u,
                grad_u: [&grad_u[0], &grad_u[1]],
                grad_p: &grad_p,
                mu_face: solver.mu_face(),
                mu_cell: solver.mu_cell(),
                scheme: solver.settings.convection,
            };
            momentum::assemble(mesh, &inputs, &mut m);
        })
    });
    let p_matrix = solver.correction_matrix().clone();
    let mut direct = DirectSolver::new(mesh, Factorisation::Cholesky);
    let mut x = vec![0.0; mesh.n_cells()];
    direct.solve(&p_matrix, &mut x).unwrap(); // symbolic phase, once per mesh
    c.bench_function("pressure correction solve (3.8k cells)", |b| {
        b.iter(|| direct.solve(&p_matrix, &mut x).unwrap())
    });
    let ni = mesh.n_internal();
    let mut amg = AmgPcg::new(
        mesh.n_cells(),
        &mesh.mesh.owner[..ni],
        &mesh.mesh.neighbour[..ni],
    );
    let tol = solver.settings.pressure_tolerance;
    c.bench_function("pressure correction solve, multigrid (3.8k cells)", |b| {
        b.iter(|| {
            x.fill(0.0);
            amg.solve(&p_matrix, &mut x, tol, 0.0, 200).unwrap()
        })
    });
    let mut it = 200;
    c.bench_function("one SIMPLE iteration, k-epsilon (3.8k cells)", |b| {
        b.iter(|| {
            it += 1;
            solver.relaxed_iteration(&mut flow, it).unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    // 30 samples over 5 s each: tight enough to flag a 5 % regression on a quiet machine.
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(5));
    targets = kernels
}
criterion_main!(benches);
