//! An OpenFOAM (v1912) case of the same problem on the same cells: the r-z mesh swept into a
//! one-cell-thick wedge of `WEDGE_DEG` about the axis (VTK/OpenFOAM z axial, x radial), with the
//! boundary conditions, models, schemes and function objects that match a portdamp solve.
//!
//! Points off the axis become a front (+theta/2) and a back (-theta/2) point; axis points stay
//! single, so the cells next to the axis are prisms and the axis faces (zero area) vanish: the
//! `axis` patch is written with no faces. Every 2-D face becomes the quad (or, touching the axis,
//! the triangle) `[p0_front, p0_back, p1_back, p1_front]`, whose right-hand normal points out of
//! the owner as the 2-D normal does; internal faces keep portdamp's upper-triangular order.

use crate::case::{Case, EndsKind, Model};
use crate::output::write_atomic;
use geometry::{Mesh, PatchKind, R, Z};
use std::fmt::Write as _;
use std::path::Path;

/// Wedge angle, degrees (OpenFOAM's usual < 5 degrees for an axisymmetric wedge).
pub const WEDGE_DEG: f64 = 5.0;

const HEADER: &str = "/*--------------------------------*- C++ -*----------------------------------*\\\n  Written by portdamp export-openfoam for OpenFOAM v1912\n\\*---------------------------------------------------------------------------*/\n";

fn foam_file(class: &str, location: &str, object: &str, body: &str) -> String {
    format!(
        "{HEADER}FoamFile\n{{\n    version     2.0;\n    format      ascii;\n    class       {class};\n    location    \"{location}\";\n    object      {object};\n}}\n\n{body}\n// ************************************************************************* //\n"
    )
}

/// The wedge mesh as OpenFOAM lists: points, faces, owner, neighbour and patches (name, type, start, size).
pub struct PolyMesh {
    /// Point coordinates (x, y, z), m.
    pub points: Vec<[f64; 3]>,
    /// Faces as point lists.
    pub faces: Vec<Vec<usize>>,
    /// Owner cell of every face.
    pub owner: Vec<usize>,
    /// Neighbour cell of every internal face.
    pub neighbour: Vec<usize>,
    /// Patches: (name, type, start face, face count).
    pub patches: Vec<(String, &'static str, usize, usize)>,
    /// Cell count.
    pub cells: usize,
}

/// Sweeps `mesh` into a wedge; with `plugs` the inlet and outlet patches are walls (the closed
/// reservoirs' end plugs, which take the wall functions), otherwise plain patches.
pub fn wedge(mesh: &Mesh, plugs: bool) -> PolyMesh {
    let half = (WEDGE_DEG / 2.0).to_radians();
    let mut points = Vec::new();
    let mut front = Vec::with_capacity(mesh.points.len());
    let mut back = Vec::with_capacity(mesh.points.len());
    for p in &mesh.points {
        let (z, r) = (p[Z], p[R]);
        if r == 0.0 {
            points.push([0.0, 0.0, z]);
            front.push(points.len() - 1);
            back.push(points.len() - 1);
        } else {
            points.push([r * half.cos(), r * half.sin(), z]);
            front.push(points.len() - 1);
            points.push([r * half.cos(), -r * half.sin(), z]);
            back.push(points.len() - 1);
        }
    }
    let side = |pts: [usize; 2]| -> Vec<usize> {
        let mut f = vec![front[pts[0]], back[pts[0]], back[pts[1]], front[pts[1]]];
        f.dedup();
        if f.first() == f.last() && f.len() > 1 {
            f.pop();
        }
        f
    };
    let mut faces = Vec::new();
    let mut owner = Vec::new();
    for f in 0..mesh.n_internal() {
        faces.push(side(mesh.face_points[f]));
        owner.push(mesh.owner[f]);
    }
    let mut patches = Vec::new();
    for p in &mesh.patches {
        let start = faces.len();
        for f in p.faces() {
            let face = side(mesh.face_points[f]);
            if face.len() >= 3 {
                faces.push(face);
                owner.push(mesh.owner[f]);
            }
        }
        let kind = match p.kind {
            PatchKind::Sleeve | PatchKind::PortWall => "wall",
            PatchKind::Inlet | PatchKind::Outlet if plugs => "wall",
            _ => "patch",
        };
        patches.push((p.kind.name().to_string(), kind, start, faces.len() - start));
    }
    for (name, map, reversed) in [("front", &front, false), ("back", &back, true)] {
        let start = faces.len();
        for (c, cell) in mesh.cells.iter().enumerate() {
            let mut f: Vec<usize> = cell.iter().map(|&p| map[p]).collect();
            if reversed {
                f.reverse();
            }
            f.dedup();
            if f.first() == f.last() {
                f.pop();
            }
            faces.push(f);
            owner.push(c);
        }
        patches.push((name.to_string(), "wedge", start, faces.len() - start));
    }
    PolyMesh {
        points,
        faces,
        owner,
        neighbour: mesh.neighbour.clone(),
        patches,
        cells: mesh.n_cells(),
    }
}

fn write_poly_mesh(dir: &Path, m: &PolyMesh) -> anyhow::Result<()> {
    let d = dir.join("constant/polyMesh");
    let loc = "constant/polyMesh";
    let mut s = format!("{}\n(\n", m.points.len());
    for p in &m.points {
        writeln!(s, "({:.12e} {:.12e} {:.12e})", p[0], p[1], p[2])?;
    }
    s.push_str(")\n");
    write_atomic(
        &d.join("points"),
        foam_file("vectorField", loc, "points", &s).as_bytes(),
    )?;
    let mut s = format!("{}\n(\n", m.faces.len());
    for f in &m.faces {
        let ids: Vec<String> = f.iter().map(|i| i.to_string()).collect();
        writeln!(s, "{}({})", f.len(), ids.join(" "))?;
    }
    s.push_str(")\n");
    write_atomic(
        &d.join("faces"),
        foam_file("faceList", loc, "faces", &s).as_bytes(),
    )?;
    let note = format!(
        "nPoints:{}  nCells:{}  nFaces:{}  nInternalFaces:{}",
        m.points.len(),
        m.cells,
        m.faces.len(),
        m.neighbour.len()
    );
    for (name, list) in [("owner", &m.owner), ("neighbour", &m.neighbour)] {
        let mut s = format!("{}\n(\n", list.len());
        for v in list.iter() {
            writeln!(s, "{v}")?;
        }
        s.push_str(")\n");
        let text = foam_file("labelList", loc, name, &s).replace(
            "    object",
            &format!("    note        \"{note}\";\n    object"),
        );
        write_atomic(&d.join(name), text.as_bytes())?;
    }
    let mut s = format!("{}\n(\n", m.patches.len());
    for (name, kind, start, n) in &m.patches {
        let group = if *kind == "wall" {
            "\n        inGroups        List<word> 1(wall);"
        } else {
            ""
        };
        writeln!(s, "    {name}\n    {{\n        type            {kind};{group}\n        nFaces          {n};\n        startFace       {start};\n    }}")?;
    }
    s.push_str(")\n");
    write_atomic(
        &d.join("boundary"),
        foam_file("polyBoundaryMesh", loc, "boundary", &s).as_bytes(),
    )
}

/// The periodic drive of an exported pimpleFoam case, as `portdamp oscillate` runs it: the
/// moving patches at `U(t) = X w cos(w t)` from the phase where `U = 0` (OpenFOAM's time 0 is
/// portdamp's `T / 4`, so `U = -X w sin(w t)` there), backward differencing at the same step,
/// up to `outer_correctors` PIMPLE outer correctors ending below `outer_tolerance`, the ones
/// before the last relaxed by `relax`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicDrive {
    /// Frequency `F`, Hz.
    pub frequency_hz: f64,
    /// Relative displacement amplitude `X`, m.
    pub amplitude_m: f64,
    /// Time steps per cycle.
    pub steps_per_cycle: usize,
    /// Cycles run (endTime).
    pub cycles: usize,
    /// Outer correctors per step at most.
    pub outer_correctors: usize,
    /// Initial residual below which a step's outer correctors end.
    pub outer_tolerance: f64,
    /// Relaxation of the outer correctors before the last (U and the turbulence fields).
    pub relax: f64,
}

impl PeriodicDrive {
    /// Velocity amplitude `X w`, m/s.
    pub fn velocity_amplitude_m_s(&self) -> f64 {
        self.amplitude_m * 2.0 * std::f64::consts::PI * self.frequency_hz
    }
}

/// What the exported case runs.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Run {
    /// simpleFoam for this many iterations.
    Steady(usize),
    /// pimpleFoam under the drive.
    Periodic(PeriodicDrive),
}

/// Writes the whole OpenFOAM case for `case` at velocity `v` (> 0 as exported; a negative `v`
/// exports the mirrored domain) into `dir`; returns the wedge mesh written.
pub fn export(case: &Case, v: f64, dir: &Path, max_iterations: usize) -> anyhow::Result<PolyMesh> {
    let outline = if v < 0.0 {
        case.outline.mirrored()
    } else {
        case.outline.clone()
    };
    let mesh = Mesh::build(&outline, &case.mesh_controls(v))?;
    write_case(case, v, &mesh, dir, Run::Steady(max_iterations))
}

/// Writes the pimpleFoam case of `case` oscillating under `drive` on `mesh` (the oscillation's
/// own, see [`crate::oscillation::oscillation_mesh`]) into `dir`; returns the wedge mesh written.
pub fn export_periodic(
    case: &Case,
    mesh: &Mesh,
    drive: &PeriodicDrive,
    dir: &Path,
) -> anyhow::Result<PolyMesh> {
    write_case(
        case,
        drive.velocity_amplitude_m_s(),
        mesh,
        dir,
        Run::Periodic(*drive),
    )
}

fn write_case(case: &Case, v: f64, mesh: &Mesh, dir: &Path, run: Run) -> anyhow::Result<PolyMesh> {
    let plugs = case.flow.ends == EndsKind::Closed;
    let poly = wedge(mesh, plugs);
    write_poly_mesh(dir, &poly)?;
    let u = v.abs();
    let rho = case.fluid.density_kg_m3;
    let nu = case.fluid.nu();
    let turbulent = case.flow.model != Model::Laminar;
    let sst = case.flow.model.name() == solver::turbulence::k_omega_sst::ENTRY.name;
    // v1912 has no two-layer k-epsilon: its nearest is Spalding's nut with epsilon's low-Re
    // correction (2 nu k / y^2 and G = 0 below y+ 11.53).
    let two_layer = case.flow.model.name() == solver::turbulence::k_epsilon::ENTRY_TWO_LAYER.name;
    // The exported models are two-equation ones (k first); a laminar case writes no turbulence.
    let inlet = crate::pipeline::inlet_turbulence_of(case, u);
    let value = |i: usize| inlet.get(i).copied().unwrap_or(0.0);
    let (k_in, second_in) = (value(0), value(1));
    let sleeve_u = if case.flow.sleeve_moving { u } else { 0.0 };
    let field =
        |name: &str, class: &str, dims: &str, internal: &str, bcs: &[(&str, String)]| -> String {
            let mut b = format!(
            "dimensions      {dims};\n\ninternalField   uniform {internal};\n\nboundaryField\n{{\n"
        );
            for (patch, bc) in bcs {
                b.push_str(&format!("    {patch}\n    {{\n{bc}    }}\n"));
            }
            b.push_str("}\n");
            foam_file(class, "0", name, &b)
        };
    let fixed = |value: &str| {
        format!("        type            fixedValue;\n        value           uniform {value};\n")
    };
    let zero_grad = "        type            zeroGradient;\n".to_string();
    let wedge_bc = "        type            wedge;\n".to_string();
    let vec_u = |w: f64| format!("(0 0 {w})");
    // A patch at bulk speed `w`: fixed, or under the periodic drive at amplitude `w`.
    let moving = |w: f64| {
        match run {
        Run::Periodic(d) if w != 0.0 => format!(
            "        type            uniformFixedValue;\n        uniformValue    sine;\n        uniformValueCoeffs\n        {{\n            amplitude       constant 1;\n            frequency       constant {f};\n            scale           constant {scale};\n            level           constant (0 0 0);\n        }}\n        value           uniform (0 0 0);\n",
            f = d.frequency_hz,
            scale = vec_u(-w)
        ),
        _ => fixed(&vec_u(w)),
    }
    };
    let outlet_u = if plugs {
        moving(u)
    } else {
        format!("        type            inletOutlet;\n        inletValue      uniform (0 0 0);\n        value           uniform {};\n", vec_u(u))
    };
    let outlet_p = if plugs { zero_grad.clone() } else { fixed("0") };
    let u_file = field(
        "U",
        "volVectorField",
        "[0 1 -1 0 0 0 0]",
        &vec_u(u),
        &[
            ("inlet", moving(u)),
            ("outlet", outlet_u),
            ("sleeve", moving(sleeve_u)),
            ("port_wall", "        type            noSlip;\n".to_string()),
            ("axis", zero_grad.clone()),
            ("front", wedge_bc.clone()),
            ("back", wedge_bc.clone()),
        ],
    );
    let p_file = field(
        "p",
        "volScalarField",
        "[0 2 -2 0 0 0 0]",
        "0",
        &[
            ("inlet", zero_grad.clone()),
            ("outlet", outlet_p),
            ("sleeve", zero_grad.clone()),
            ("port_wall", zero_grad.clone()),
            ("axis", zero_grad.clone()),
            ("front", wedge_bc.clone()),
            ("back", wedge_bc.clone()),
        ],
    );
    let d0 = dir.join("0");
    write_atomic(&d0.join("U"), u_file.as_bytes())?;
    write_atomic(&d0.join("p"), p_file.as_bytes())?;
    if turbulent {
        let outlet_turb = |v: f64| {
            format!("        type            inletOutlet;\n        inletValue      uniform {v:e};\n        value           uniform {v:e};\n")
        };
        // k-omega SST: omega blended between its viscous and log-layer values at the wall (v1912's
        // omegaWallFunction default, stated), as portdamp's model.
        let second = if sst {
            ("omega", "[0 0 -1 0 0 0 0]", second_in, format!("        type            omegaWallFunction;\n        blended         true;\n        value           uniform {second_in:e};\n"))
        } else {
            let low_re = if two_layer {
                "        lowReCorrection true;\n"
            } else {
                ""
            };
            ("epsilon", "[0 2 -3 0 0 0 0]", second_in, format!("        type            epsilonWallFunction;\n{low_re}        value           uniform {second_in:e};\n"))
        };
        for (name, dims, value, wall) in [
            (
                "k",
                "[0 2 -2 0 0 0 0]",
                k_in,
                "        type            kqRWallFunction;\n        value           uniform 0;\n"
                    .to_string(),
            ),
            second,
        ] {
            let text = field(
                name,
                "volScalarField",
                dims,
                &format!("{value:e}"),
                &[
                    (
                        "inlet",
                        if plugs {
                            wall.clone()
                        } else {
                            fixed(&format!("{value:e}"))
                        },
                    ),
                    (
                        "outlet",
                        if plugs {
                            wall.clone()
                        } else {
                            outlet_turb(value)
                        },
                    ),
                    ("sleeve", wall.clone()),
                    ("port_wall", wall),
                    ("axis", zero_grad.clone()),
                    ("front", wedge_bc.clone()),
                    ("back", wedge_bc.clone()),
                ],
            );
            write_atomic(&d0.join(name), text.as_bytes())?;
        }
        let calc =
            "        type            calculated;\n        value           uniform 0;\n".to_string();
        // SST's and two-layer k-epsilon's wall viscosity follows Spalding's law (any y+), the
        // log-law k-epsilon's the log law.
        let nutw = if sst || two_layer {
            "        type            nutUSpaldingWallFunction;\n        value           uniform 0;\n"
        } else {
            "        type            nutkWallFunction;\n        value           uniform 0;\n"
        }
        .to_string();
        let nut = field(
            "nut",
            "volScalarField",
            "[0 2 -1 0 0 0 0]",
            "0",
            &[
                ("inlet", if plugs { nutw.clone() } else { calc.clone() }),
                ("outlet", if plugs { nutw.clone() } else { calc.clone() }),
                ("sleeve", nutw.clone()),
                ("port_wall", nutw),
                ("axis", calc),
                ("front", wedge_bc.clone()),
                ("back", wedge_bc.clone()),
            ],
        );
        write_atomic(&d0.join("nut"), nut.as_bytes())?;
    }
    let c = dir.join("constant");
    write_atomic(
        &c.join("transportProperties"),
        foam_file(
            "dictionary",
            "constant",
            "transportProperties",
            &format!("transportModel  Newtonian;\n\nnu              {nu:e};\n"),
        )
        .as_bytes(),
    )?;
    let turb = if sst {
        "simulationType  RAS;\n\nRAS\n{\n    RASModel        kOmegaSST;\n    turbulence      on;\n    printCoeffs     on;\n    kOmegaSSTCoeffs\n    {\n        alphaK1 0.85; alphaK2 1.0; alphaOmega1 0.5; alphaOmega2 0.856; gamma1 0.5555555556; gamma2 0.44;\n        beta1 0.075; beta2 0.0828; betaStar 0.09; a1 0.31; b1 1.0; c1 10.0; F3 no;\n    }\n}\n"
    } else if turbulent {
        "simulationType  RAS;\n\nRAS\n{\n    RASModel        kEpsilon;\n    turbulence      on;\n    printCoeffs     on;\n    kEpsilonCoeffs\n    {\n        Cmu 0.09; C1 1.44; C2 1.92; C3 0; sigmak 1.0; sigmaEps 1.3;\n    }\n}\n"
    } else {
        "simulationType  laminar;\n"
    };
    write_atomic(
        &c.join("turbulenceProperties"),
        foam_file("dictionary", "constant", "turbulenceProperties", turb).as_bytes(),
    )?;
    let sys = dir.join("system");
    let sector = 360.0 / WEDGE_DEG;
    // k on the planes lets a comparison subtract 2/3 k from p as portdamp's plane pressures do.
    let k_field = if turbulent { " k" } else { "" };
    let (application, end_time, delta_t, steps) = match run {
        Run::Steady(n) => ("simpleFoam", n.to_string(), "1".to_string(), n),
        Run::Periodic(d) => {
            let dt = 1.0 / (d.frequency_hz * d.steps_per_cycle as f64);
            let steps = d.cycles * d.steps_per_cycle;
            let end = d.cycles as f64 / d.frequency_hz;
            ("pimpleFoam", format!("{end:e}"), format!("{dt:e}"), steps)
        }
    };
    let control = format!(
        "application     {application};\nstartFrom       startTime;\nstartTime       0;\nstopAt          endTime;\nendTime         {end_time};\ndeltaT          {delta_t};\nwriteControl    timeStep;\nwriteInterval   {steps};\npurgeWrite      1;\nwriteFormat     ascii;\nwritePrecision  10;\nrunTimeModifiable false;\n\n\
// Full-circle values are the wedge values times 360 / {WEDGE_DEG} = {sector}; pressures are kinematic (times rho = {rho} for Pa).\n\
functions\n{{\n\
    pInlet\n    {{\n        type            surfaceFieldValue;\n        libs            (\"libfieldFunctionObjects.so\");\n        writeControl    timeStep;\n        writeInterval   1;\n        log             true;\n        writeFields     false;\n        regionType      patch;\n        name            inlet;\n        operation       areaAverage;\n        fields          (p{k_field});\n    }}\n\
    pOutlet\n    {{\n        $pInlet;\n        name            outlet;\n    }}\n\
    totalPressure\n    {{\n        type            pressure;\n        libs            (\"libfieldFunctionObjects.so\");\n        mode            total;\n        rho             rhoInf;\n        rhoInf          1;\n        pRef            0;\n        writeControl    timeStep;\n        writeInterval   {steps};\n    }}\n\
    p0Inlet\n    {{\n        $pInlet;\n        operation       weightedAverage;\n        weightField     phi;\n        fields          (total(p){k_field});\n    }}\n\
    p0Outlet\n    {{\n        $p0Inlet;\n        name            outlet;\n    }}\n\
    portForce\n    {{\n        type            forces;\n        libs            (\"libforces.so\");\n        writeControl    timeStep;\n        writeInterval   1;\n        log             true;\n        patches         (port_wall);\n        rho             rhoInf;\n        rhoInf          {rho};\n        CofR            (0 0 0);\n    }}\n{}\
}}\n",
        if turbulent { "    yPlus\n    {\n        type            yPlus;\n        libs            (\"libfieldFunctionObjects.so\");\n        writeControl    timeStep;\n        writeInterval   100;\n    }\n" } else { "" }
    );
    write_atomic(
        &sys.join("controlDict"),
        foam_file("dictionary", "system", "controlDict", &control).as_bytes(),
    )?;
    // OpenFOAM's name of a scheme for the vector U (`vector`) or a scalar field.
    let foam_scheme = |scheme: solver::ConvectionScheme, field: &str, vector: bool| match scheme {
        solver::ConvectionScheme::Upwind => "bounded Gauss upwind".to_string(),
        solver::ConvectionScheme::LinearUpwind => {
            format!("bounded Gauss linearUpwind grad({field})")
        }
        // portdamp's Barth-Jespersen limited gradient is OpenFOAM's cellLimited Gauss linear 1.
        solver::ConvectionScheme::LimitedLinearUpwind => {
            "bounded Gauss linearUpwind limited".to_string()
        }
        solver::ConvectionScheme::VanLeer if vector => "bounded Gauss vanLeerV".to_string(),
        solver::ConvectionScheme::VanLeer => "bounded Gauss vanLeer".to_string(),
        solver::ConvectionScheme::Central => "bounded Gauss linear".to_string(),
    };
    let conv_u = foam_scheme(case.solver.convection, "U", true);
    let [conv_k, conv_eps, conv_omega] =
        ["k", "epsilon", "omega"].map(|f| foam_scheme(case.solver.turbulence_convection, f, false));
    let ddt = match run {
        Run::Steady(_) => "steadyState",
        Run::Periodic(_) => "backward",
    };
    let schemes = format!(
        "ddtSchemes\n{{\n    default         {ddt};\n}}\n\ngradSchemes\n{{\n    default         Gauss linear;\n    limited         cellLimited Gauss linear 1;\n}}\n\ndivSchemes\n{{\n    default         none;\n    div(phi,U)      {conv_u};\n    div(phi,k)      {conv_k};\n    div(phi,epsilon) {conv_eps};\n    div(phi,omega)  {conv_omega};\n    div((nuEff*dev2(T(grad(U))))) Gauss linear;\n}}\n\nlaplacianSchemes\n{{\n    default         Gauss linear corrected;\n}}\n\ninterpolationSchemes\n{{\n    default         linear;\n}}\n\nsnGradSchemes\n{{\n    default         corrected;\n}}\n\nwallDist\n{{\n    method          meshWave;\n}}\n"
    );
    write_atomic(
        &sys.join("fvSchemes"),
        foam_file("dictionary", "system", "fvSchemes", &schemes).as_bytes(),
    )?;
    let reference = if plugs {
        "    pRefCell        0;\n    pRefValue       0;\n"
    } else {
        ""
    };
    let solvers = "solvers\n{\n    p\n    {\n        solver          GAMG;\n        smoother        GaussSeidel;\n        tolerance       1e-9;\n        relTol          0.05;\n    }\n    pFinal\n    {\n        $p;\n        relTol          0.05;\n    }\n    \"(U|k|epsilon|omega)(Final)?\"\n    {\n        solver          smoothSolver;\n        smoother        symGaussSeidel;\n        tolerance       1e-10;\n        relTol          0.1;\n    }\n}\n\n";
    let solution = match run {
        Run::Steady(_) => format!(
            "{solvers}SIMPLE\n{{\n    consistent      yes;\n    nNonOrthogonalCorrectors 0;\n{reference}}}\n\nrelaxationFactors\n{{\n    equations\n    {{\n        U               {ru};\n        \"(k|epsilon|omega)\" {rt};\n    }}\n}}\n",
            ru = case.solver.relax_u,
            rt = case.solver.relax_turbulence
        ),
        // One pressure correction per outer corrector, the turbulence corrected in every one,
        // as portdamp's time step. U is not in the residual control: the wedge's circumferential
        // component, zero to round-off, keeps a normalised residual of 1e-3-1e-2 after 20
        // correctors where u_z's is 1e-7 (an oscillating pipe), so no step would end on it.
        Run::Periodic(d) => format!(
            "{solvers}PIMPLE\n{{\n    consistent      yes;\n    momentumPredictor yes;\n    nOuterCorrectors {n};\n    nCorrectors     1;\n    nNonOrthogonalCorrectors 0;\n    turbOnFinalIterOnly no;\n{reference}    residualControl\n    {{\n        \"(p|k|epsilon|omega)\"\n        {{\n            tolerance       {tol:e};\n            relTol          0;\n        }}\n    }}\n}}\n\nrelaxationFactors\n{{\n    equations\n    {{\n        U               {r};\n        \"(k|epsilon|omega)\" {r};\n        \".*Final\"        1;\n    }}\n}}\n",
            n = d.outer_correctors,
            tol = d.outer_tolerance,
            r = d.relax
        ),
    };
    write_atomic(
        &sys.join("fvSolution"),
        foam_file("dictionary", "system", "fvSolution", &solution).as_bytes(),
    )?;
    Ok(poly)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{MeshControls, Outline, PortEnd};

    fn area_vector(points: &[[f64; 3]], face: &[usize]) -> [f64; 3] {
        // Sum of triangle-fan cross products: exact for planar polygons, the mean normal otherwise.
        let p0 = points[face[0]];
        let mut s = [0.0; 3];
        for w in face[1..].windows(2) {
            let (a, b) = (points[w[0]], points[w[1]]);
            let u = [a[0] - p0[0], a[1] - p0[1], a[2] - p0[2]];
            let v = [b[0] - p0[0], b[1] - p0[1], b[2] - p0[2]];
            s[0] += 0.5 * (u[1] * v[2] - u[2] * v[1]);
            s[1] += 0.5 * (u[2] * v[0] - u[0] * v[2]);
            s[2] += 0.5 * (u[0] * v[1] - u[1] * v[0]);
        }
        s
    }

    #[test]
    fn wedge_cells_are_closed_positive_and_fill_the_sector() {
        let cone = PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        };
        let outline =
            Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, cone, PortEnd::Sudden).unwrap();
        let mesh = Mesh::build(
            &outline,
            &MeshControls {
                radial_cells: 6,
                ..Default::default()
            },
        )
        .unwrap();
        let w = wedge(&mesh, true);
        let n = w.cells;
        let mut closure = vec![[0.0f64; 3]; n];
        let mut volume = vec![0.0f64; n];
        let mut scale = vec![0.0f64; n];
        for (f, face) in w.faces.iter().enumerate() {
            let s = area_vector(&w.points, face);
            let c = face.iter().fold([0.0; 3], |a, &p| {
                [
                    a[0] + w.points[p][0],
                    a[1] + w.points[p][1],
                    a[2] + w.points[p][2],
                ]
            });
            let c = [
                c[0] / face.len() as f64,
                c[1] / face.len() as f64,
                c[2] / face.len() as f64,
            ];
            let flux = (c[0] * s[0] + c[1] * s[1] + c[2] * s[2]) / 3.0; // divergence theorem: V = sum x.S / 3
            let mag = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
            for (cell, sign) in std::iter::once((w.owner[f], 1.0))
                .chain((f < w.neighbour.len()).then(|| (w.neighbour[f], -1.0)))
            {
                for k in 0..3 {
                    closure[cell][k] += sign * s[k];
                }
                volume[cell] += sign * flux;
                scale[cell] += mag;
            }
        }
        for c in 0..n {
            let err = (closure[c][0].powi(2) + closure[c][1].powi(2) + closure[c][2].powi(2))
                .sqrt()
                / scale[c];
            assert!(err < 1e-10, "cell {c} not closed: {err:e}");
            assert!(volume[c] > 0.0, "cell {c} has volume {}", volume[c]);
        }
        // The wedge of chords holds the per-radian volume times sin(theta) (x = r cos, y = +- r sin).
        let total: f64 = volume.iter().sum();
        let expected: f64 = mesh.cell_volume.iter().sum::<f64>() * WEDGE_DEG.to_radians().sin();
        assert!(
            (total / expected - 1.0).abs() < 1e-9,
            "{total} vs {expected}"
        );
        let sizes: usize = w.patches.iter().map(|p| p.3).sum();
        assert_eq!(w.neighbour.len() + sizes, w.faces.len());
        assert_eq!(
            w.patches.iter().find(|p| p.0 == "axis").map(|p| p.3),
            Some(0),
            "axis faces collapse"
        );
    }
}
