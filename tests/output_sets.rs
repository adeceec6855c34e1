//! Output sets a user reads together: the manifest lists exactly the run's files with their
//! hashes, an earlier run is refused or replaced (never mixed in), a second writer is locked
//! out, a killed sweep resumes with its solved points untouched and ends with the table a clean
//! sweep gives, a full disk leaves no manifest and no temporary files, and readers refuse
//! broken sets. All on laminar designer ports of the battery generator (not the seed ports).

mod common;

use portdamp::validate::battery::{self, DesignerPort, Point};
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn ports() -> Vec<DesignerPort> {
    battery::designer_ports(battery::SEED, battery::PORTS)
}

/// A laminar sweep case of designer port `i` at `n` velocities from 0.4 to 1.6 times its
/// laminar point, on a mesh of `radial` cells.
fn sweep_case(i: usize, n: usize, radial: usize) -> String {
    let ports = ports();
    let point = Point::laminar_closed(i);
    let v = ports[i].velocity(&point);
    let list: Vec<String> = (0..n)
        .map(|k| format!("{:.8}", v * (0.4 + 1.2 * k as f64 / (n.max(2) - 1) as f64)))
        .collect();
    let text = ports[i].case_toml(&point);
    text.replace(
        "[flow]\n",
        &format!("[flow]\nvelocities = [{}]\n", list.join(", ")),
    ) + &format!("[mesh]\nradial_cells = {radial}\n")
}

/// A sweep of `case` into `out` with `extra` flags that must succeed; its stderr.
fn sweep_ok(case: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["sweep", s(case), "--quiet", "--out", s(out)];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    stderr(&o)
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("run portdamp")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `portdamp frf MODEL --damping CSV --out OUT`.
fn frf_with_damping(model: &Path, csv: &Path, out: &Path) -> Output {
    run(&["frf", s(model), "--damping", s(csv), "--out", s(out)])
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write_case(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// No temporary file of an atomic write is left anywhere under `dir`.
fn assert_no_temporaries(dir: &Path) {
    let temporaries: Vec<String> = all_files(dir)
        .into_iter()
        .filter(|f| f.contains(".tmp-"))
        .collect();
    assert!(
        temporaries.is_empty(),
        "left in {}: {temporaries:?}",
        dir.display()
    );
}

/// Every file under `dir`, relative, `/`-separated, hidden ones included.
fn all_files(dir: &Path) -> BTreeSet<String> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeSet<String>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap();
                out.insert(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(dir, dir, &mut out);
    out
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

fn hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The manifest of a complete set lists exactly the visible files beside it (every one but
/// itself), each with its size and SHA-256, and names the case by the hash of its file.
fn assert_complete_set(dir: &Path, case_file: &Path) {
    let m = manifest(dir);
    assert_eq!(m["complete"], true);
    assert_eq!(
        m["case_sha256"].as_str().unwrap(),
        hex(&std::fs::read(case_file).unwrap())
    );
    let listed: BTreeSet<String> = m["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let name = f["name"].as_str().unwrap();
            let bytes = std::fs::read(dir.join(name)).unwrap();
            assert_eq!(f["bytes"].as_u64().unwrap(), bytes.len() as u64, "{name}");
            assert_eq!(f["sha256"].as_str().unwrap(), hex(&bytes), "{name}");
            name.to_string()
        })
        .collect();
    let on_disk: BTreeSet<String> = all_files(dir)
        .into_iter()
        .filter(|f| !f.split('/').any(|c| c.starts_with('.')) && f != "manifest.json")
        .collect();
    assert_eq!(listed, on_disk, "manifest against the folder");
    let hidden: Vec<String> = all_files(dir)
        .into_iter()
        .filter(|f| f.contains(".tmp-") || f.ends_with(".portdamp-journal"))
        .collect();
    assert!(hidden.is_empty(), "left behind: {hidden:?}");
}

#[test]
fn a_sweep_set_is_complete_and_an_earlier_one_is_refused_or_replaced() {
    let dir = common::scratch("sets", "replace");
    let out = dir.join("out");
    let seven = write_case(&dir, "seven.toml", &sweep_case(3, 7, 8));
    let o = run(&["sweep", s(&seven), "--quiet", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_set(&out, &seven);
    assert!(out.join("summary-06.json").is_file());

    // A second run into the folder is refused before any computation, naming --out and --force.
    let three = write_case(&dir, "three.toml", &sweep_case(3, 3, 8));
    let before = std::fs::read(out.join("damping.csv")).unwrap();
    let o = run(&["sweep", s(&three), "--quiet", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("--out") && e.contains("--force") && e.contains("earlier run"),
        "{e}"
    );
    assert_eq!(std::fs::read(out.join("damping.csv")).unwrap(), before);
    assert_complete_set(&out, &seven);

    // --force replaces it: the 3-point set holds no file of the 7-point one.
    let o = run(&["sweep", s(&three), "--quiet", "--force", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_set(&out, &three);
    assert!(!out.join("summary-03.json").exists());
    assert!(!out.join("fields-06.vtu").exists());
    let csv = std::fs::read_to_string(out.join("damping.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3, "{csv}");

    // A user's own file in the folder is neither listed nor removed.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&["sweep", s(&seven), "--quiet", "--force", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    let names: Vec<String> = manifest(&out)["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap().to_string())
        .collect();
    assert!(!names.contains(&"notes.txt".to_string()));

    // --resume into the complete run of another case (another designer port) would keep none
    // of its points and remove them all: refused as without it, naming the case and --force.
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    let other = write_case(&dir, "other.toml", &sweep_case(4, 3, 8));
    let before = std::fs::read(out.join("damping.csv")).unwrap();
    let o = run(&["sweep", s(&other), "--quiet", "--resume", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    let theirs = manifest(&out)["case_name"].as_str().unwrap().to_string();
    assert!(
        e.contains(&theirs) && e.contains("--force") && e.contains("same case"),
        "{e}"
    );
    assert_eq!(std::fs::read(out.join("damping.csv")).unwrap(), before);
    assert_complete_set(&out, &seven);
}

/// A sweep of `case` into `out` running in the background, its output discarded.
fn spawn_sweep(case: &Path, out: &Path) -> std::process::Child {
    Command::new(BIN)
        .args(["sweep", s(case), "--quiet", "--out", s(out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// Waits (at most 120 s) until `path` exists.
fn wait_for(path: &Path) {
    let start = std::time::Instant::now();
    while !path.exists() {
        assert!(
            start.elapsed().as_secs() < 120,
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

#[test]
fn a_killed_sweep_resumes_with_its_points_untouched_and_the_clean_table() {
    let dir = common::scratch("sets", "resume");
    let case = write_case(&dir, "case.toml", &sweep_case(6, 6, 22));
    let out = dir.join("out");
    let mut child = spawn_sweep(&case, &out);
    // Kill -9 as soon as one point is whole (its summary is written last).
    let start = std::time::Instant::now();
    let first = loop {
        let done: Vec<usize> = (0..6)
            .filter(|i| out.join(format!("summary-{i:02}.json")).exists())
            .collect();
        if let Some(&i) = done.first() {
            break i;
        }
        assert!(start.elapsed().as_secs() < 120, "no point finished");
        std::thread::sleep(std::time::Duration::from_millis(2));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("manifest.json").exists(),
        "a killed run has no manifest"
    );
    let whole: Vec<usize> = (0..6)
        .filter(|i| out.join(format!("summary-{i:02}.json")).exists())
        .collect();
    assert!(whole.contains(&first) && whole.len() < 6, "{whole:?}");
    let kept: Vec<(PathBuf, std::fs::Metadata, Vec<u8>)> = whole
        .iter()
        .flat_map(|i| {
            [
                format!("summary-{i:02}.json"),
                format!("fields-{i:02}.vtu"),
                format!("walls-{i:02}.vtu"),
            ]
        })
        .map(|f| {
            let p = out.join(f);
            let m = std::fs::metadata(&p).unwrap();
            let b = std::fs::read(&p).unwrap();
            (p, m, b)
        })
        .collect();
    // A plain re-run is refused (the folder holds an unfinished run)...
    let o = run(&["sweep", s(&case), "--quiet", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    // ...and --resume keeps the whole points, byte for byte and file for file.
    let e = sweep_ok(&case, &out, &["--resume"]);
    assert!(
        e.contains(&format!(
            "resume: {} of 6 point(s) kept from the earlier run, {} to solve",
            whole.len(),
            6 - whole.len()
        )),
        "{e}"
    );
    use std::os::unix::fs::MetadataExt;
    for (p, m, b) in &kept {
        let now = std::fs::metadata(p).unwrap();
        assert_eq!(
            (now.ino(), now.mtime_nsec()),
            (m.ino(), m.mtime_nsec()),
            "{}",
            p.display()
        );
        assert_eq!(&std::fs::read(p).unwrap(), b);
    }
    assert_complete_set(&out, &case);
    // The resumed table is the clean sweep's, to the last digit.
    let clean = dir.join("clean");
    let o = run(&["sweep", s(&case), "--quiet", "--out", s(&clean)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("damping.csv")).unwrap(),
        std::fs::read_to_string(clean.join("damping.csv")).unwrap()
    );
    // A changed case (another mesh) keeps nothing.
    let finer = write_case(&dir, "case.toml", &sweep_case(6, 6, 24));
    let o = run(&["sweep", s(&finer), "--quiet", "--resume", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("resume: 0 of 6 point(s) kept"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_second_writer_is_locked_out() {
    let dir = common::scratch("sets", "lock");
    // Big enough that the first sweep still runs when the second starts (several seconds).
    let case = write_case(&dir, "case.toml", &sweep_case(1, 6, 40));
    let out = dir.join("out");
    let mut first = spawn_sweep(&case, &out);
    wait_for(&out.join(".portdamp-journal"));
    let second = run(&["sweep", s(&case), "--quiet", "--force", "--out", s(&out)]);
    let still_running = first.try_wait().unwrap().is_none();
    let status = first.wait().unwrap();
    assert!(status.success());
    assert!(
        still_running,
        "the first sweep ended before the second started: make it bigger"
    );
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(stderr(&second).contains("another portdamp run is writing"));
    assert_complete_set(&out, &case);
    // The lock is the kernel's: held by another open file, it refuses as a running writer does.
    let held = std::fs::File::open(out.join(".portdamp.lock")).unwrap();
    held.try_lock().unwrap();
    let o = run(&["sweep", s(&case), "--quiet", "--force", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("another portdamp run is writing"));
    drop(held);
    assert_complete_set(&out, &case);
}

#[test]
fn a_full_disk_leaves_no_manifest_and_no_temporary_files() {
    let dir = common::scratch("sets", "full");
    // Meshed for a wall y+ at each velocity, so the points' field files differ in size.
    let text = sweep_case(2, 3, 8) + "first_cell_yplus = 1\n";
    let case = write_case(&dir, "case.toml", &text);
    let probe = dir.join("probe");
    let o = run(&["sweep", s(&case), "--quiet", "--out", s(&probe)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sizes: Vec<u64> = (0..3)
        .map(|i| {
            std::fs::metadata(probe.join(format!("fields-{i:02}.vtu")))
                .unwrap()
                .len()
        })
        .collect();
    let (lo, hi) = (*sizes.iter().min().unwrap(), *sizes.iter().max().unwrap());
    assert!(
        hi > lo + 4096,
        "the points' fields must differ in size: {sizes:?}"
    );
    // RLIMIT_FSIZE between the smallest and the largest file, SIGXFSZ ignored: writes past it
    // fail with EFBIG, as on a full disk, for some points and not others.
    for (tag, limit_kib) in [("all", 64), ("some", (lo + hi) / 2 / 1024)] {
        let out = dir.join(tag);
        let o = Command::new("bash")
            .arg("-c")
            .arg(format!(
                "trap '' XFSZ; ulimit -f {limit_kib}; exec {BIN} sweep {} --quiet --out {}",
                s(&case),
                s(&out)
            ))
            .output()
            .unwrap();
        assert!(
            !o.status.success(),
            "{tag}: a sweep that cannot write must fail"
        );
        assert!(stderr(&o).contains("writing"), "{}", stderr(&o));
        assert!(!out.join("manifest.json").exists(), "{tag}: no manifest");
        assert_no_temporaries(&out);
        // A reader refuses what it left.
        if out.join("damping.csv").exists() {
            let model = format!("{}/cases/fig-c3.toml", env!("CARGO_MANIFEST_DIR"));
            let o = run(&["frf", &model, "--damping", s(&out.join("damping.csv"))]);
            assert_eq!(o.status.code(), Some(2));
        }
    }
}

#[test]
fn an_unwritable_out_is_refused_before_any_solve() {
    let dir = common::scratch("sets", "unwritable");
    let case = write_case(&dir, "case.toml", &sweep_case(0, 3, 8));
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let start = std::time::Instant::now();
    let o = run(&["sweep", s(&case), "--quiet", "--out", s(&file.join("out"))]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--out") && stderr(&o).contains("cannot write there"));
    assert!(start.elapsed().as_secs_f64() < 30.0);
}

/// A model file of the seed's screen-on-absorber kind without any port: `[model.absorber]` and
/// `[hydraulic]` left out.
fn model_without_port(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(format!(
        "{}/cases/screen-absorber.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let a = text.find("[model.absorber]").unwrap();
    let b = text.find("[spring]").unwrap();
    write_case(dir, "model.toml", &format!("{}{}", &text[..a], &text[b..]))
}

#[test]
fn frf_takes_the_port_from_the_sweep_and_readers_refuse_broken_sets() {
    let dir = common::scratch("sets", "frf");
    // A designer port with a cone at either end (b16-03 or the first such).
    let ports = ports();
    let i = (0..ports.len())
        .find(|&i| {
            matches!(ports[i].inlet, battery::End::Cone { .. })
                && matches!(ports[i].outlet, battery::End::Cone { .. })
        })
        .expect("a port coned at both ends");
    let text = sweep_case(i, 4, 8);
    let case = write_case(&dir, "case.toml", &text);
    let out = dir.join("sweep");
    sweep_ok(&case, &out, &[]);
    // The equivalent length in closed form from the case file: each cone of mouth radius R and
    // half angle theta over the bore radius r holds r L_c / R of bore, L_c = (R - r) / tan theta.
    let t: toml::Table = text.parse().unwrap();
    let g = t["geometry"].as_table().unwrap();
    let r = g["port_diameter"].as_float().unwrap() / 2.0;
    let mut l_eq = g["port_length"].as_float().unwrap();
    for end in ["inlet", "outlet"] {
        let c = g[end].as_table().unwrap();
        let big_r = c["mouth_diameter"].as_float().unwrap() / 2.0;
        let l_c = (big_r - r)
            / c["cone_half_angle_deg"]
                .as_float()
                .unwrap()
                .to_radians()
                .tan();
        l_eq += r * l_c / big_r - l_c;
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("damping.json")).unwrap()).unwrap();
    let port = &json["port"]["hydraulic"];
    let recorded = port["port_length_m"].as_f64().unwrap();
    assert!(
        (recorded / l_eq - 1.0).abs() < 1e-9,
        "{recorded} against {l_eq}"
    );
    let big_d = g["reservoir_diameter"].as_float().unwrap();
    let q = (big_d / (2.0 * r)).powi(2);
    assert!((json["port"]["area_ratio"].as_f64().unwrap() / q - 1.0).abs() < 1e-12);
    let m_b = 1000.0 * std::f64::consts::PI * r * r * l_eq;
    assert!((json["port"]["port_fluid_mass_kg"].as_f64().unwrap() / m_b - 1.0).abs() < 1e-9);

    // frf with a model that has no port takes it from damping.json, and agrees with the same
    // model given the closed-form [hydraulic] by hand.
    let bare = model_without_port(&dir);
    let csv = out.join("damping.csv");
    let o = frf_with_damping(&bare, &csv, &dir.join("a"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("port from"));
    let by_hand = std::fs::read_to_string(&bare).unwrap().replace(
        "[spring]",
        &format!(
            "[hydraulic]\nreservoir_diameter_m = {big_d}\nport_diameter_m = {}\nport_length_m = {l_eq}\n\
             density_kg_m3 = 1000.0\n[spring]",
            2.0 * r
        ),
    );
    let by_hand = write_case(&dir, "by-hand.toml", &by_hand);
    let o = frf_with_damping(&by_hand, &csv, &dir.join("b"));
    assert!(o.status.success(), "{}", stderr(&o));
    let notch = |d: &str| -> f64 {
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(d).join("summary.json")).unwrap(),
        )
        .unwrap();
        v["isolation_frequency_hz"].as_f64().unwrap()
    };
    assert!((notch("a") / notch("b") - 1.0).abs() < 1e-9);

    // Readers: a table edited after its run, and a folder whose run did not finish.
    let edited = dir.join("edited");
    std::fs::create_dir_all(&edited).unwrap();
    for f in all_files(&out) {
        if !f.starts_with('.') {
            std::fs::copy(out.join(&f), edited.join(&f)).unwrap();
        }
    }
    let edited_csv = edited.join("damping.csv");
    let frf_on_edited = || frf_with_damping(&bare, &edited_csv, &dir.join("c"));
    let mut text = std::fs::read_to_string(edited.join("damping.csv")).unwrap();
    text = text.replacen("true", "false", 1);
    std::fs::write(edited.join("damping.csv"), text).unwrap();
    let o = frf_on_edited();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("changed since its run wrote it"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_file(edited.join("manifest.json")).unwrap();
    let o = frf_on_edited();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("did not finish"), "{}", stderr(&o));
    let o = run(&["compare", s(&out), s(&edited), "--out", s(&dir.join("d"))]);
    assert_eq!(o.status.code(), Some(2));
    // A bare model without any CFD input names what is missing.
    let o = run(&["frf", s(&bare), "--out", s(&dir.join("e"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("model.absorber"), "{}", stderr(&o));
}

#[test]
fn the_walkthrough_ports_figures_in_the_readme_are_its_closed_form() {
    // cases/walkthrough-port.toml: a 20-degree entry cone to a 50 mm mouth on a 25 mm bore,
    // 280 mm long, square-edged exit, D 160 mm, water. L_eq = L - L_c + r L_c / R.
    let text = std::fs::read_to_string(format!(
        "{}/cases/walkthrough-port.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let case = portdamp::case::Case::from_toml(&text).unwrap();
    let (r, big_r, l) = (0.0125, 0.025, 0.280);
    let l_c = (big_r - r) / 20f64.to_radians().tan();
    let l_eq = l - l_c + r * l_c / big_r;
    let port = case.hydraulic_port().unwrap();
    assert!((port.port_length_m / l_eq - 1.0).abs() < 1e-12);
    let q = (0.160f64 / 0.025).powi(2);
    let m_b = 1000.0 * std::f64::consts::PI * r * r * l_eq;
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    for figure in [
        format!("{l_eq:.6} m"),
        format!("{q:.4}"),
        format!("{m_b:.5} kg"),
    ] {
        assert!(readme.contains(&figure), "README lacks {figure}");
    }
}

#[test]
fn frf_and_mesh_folders_are_sets_too() {
    let dir = common::scratch("sets", "frf-mesh");
    let model = format!("{}/cases/fig-c3.toml", env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("frf");
    let o = run(&["frf", &model, "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_set(&out, Path::new(&model));
    let o = run(&["frf", &model, "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = run(&["frf", &model, "--force", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_set(&out, Path::new(&model));
    // A mesh folder, and its refusal of a second run.
    let case = write_case(&dir, "case.toml", &sweep_case(4, 2, 8));
    let mesh = dir.join("mesh");
    let o = run(&["mesh", s(&case), "--out", s(&mesh)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_set(&mesh, &case);
    let o = run(&["mesh", s(&case), "--out", s(&mesh)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn an_interrupted_sweep_leaves_no_temporaries_and_resumes() {
    let dir = common::scratch("sets", "interrupt");
    let case = write_case(&dir, "case.toml", &sweep_case(8, 6, 22));
    let out = dir.join("out");
    let mut child = spawn_sweep(&case, &out);
    wait_for(&out.join("summary-00.json"));
    // SAFETY: a signal to the child this test started and has not reaped.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let status = child.wait().unwrap();
    // Six points of about half a second each, two at a time: the first is whole long before
    // the last.
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(!out.join("manifest.json").exists());
    assert_no_temporaries(&out);
    sweep_ok(&case, &out, &["--resume"]);
    assert_complete_set(&out, &case);
}

#[test]
fn a_closed_pipe_neither_panics_nor_stops_the_run_before_its_manifest() {
    // `portdamp sweep case.toml | head -1`: the reader has gone before the first line; the
    // sweep still finishes its set.
    let dir = common::scratch("sets", "pipe");
    let case = write_case(&dir, "case.toml", &sweep_case(0, 3, 8));
    let out = dir.join("out");
    let mut child = Command::new(BIN)
        .args(["sweep", s(&case), "--quiet", "--out", s(&out)])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.status.success(), "{:?}: {err}", o.status);
    assert_complete_set(&out, &case);
}

#[test]
fn readers_check_the_whole_set_and_resume_checks_each_points_files() {
    let dir = common::scratch("sets", "whole");
    let case = write_case(&dir, "case.toml", &sweep_case(3, 4, 8));
    let out = dir.join("out");
    sweep_ok(&case, &out, &[]);
    let bare = model_without_port(&dir);
    let copy = |tag: &str| -> PathBuf {
        let to = dir.join(tag);
        std::fs::create_dir_all(&to).unwrap();
        for f in all_files(&out) {
            std::fs::copy(out.join(&f), to.join(&f)).unwrap();
        }
        to
    };
    // The port record beside the table, edited: frf must not take the edited port.
    let edited = copy("edited-json");
    let json = std::fs::read_to_string(edited.join("damping.json")).unwrap();
    std::fs::write(
        edited.join("damping.json"),
        json.replacen("\"port_diameter_m\": ", "\"port_diameter_m\": 1", 1),
    )
    .unwrap();
    let o = frf_with_damping(&bare, &edited.join("damping.csv"), &dir.join("f1"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("damping.json"), "{}", stderr(&o));
    // A point's fields deleted: the set is not the run's.
    let gone = copy("gone-fields");
    std::fs::remove_file(gone.join("fields-01.vtu")).unwrap();
    let o = run(&["compare", s(&out), s(&gone), "--out", s(&dir.join("c1"))]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // Manifest and table gone but the lock left: still a portdamp folder, not a hand-made table.
    let bare_set = copy("no-manifest");
    std::fs::remove_file(bare_set.join("manifest.json")).unwrap();
    std::fs::remove_file(bare_set.join("damping.json")).unwrap();
    let o = frf_with_damping(&bare, &bare_set.join("damping.csv"), &dir.join("f2"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // --resume re-solves a point whose fields were damaged, keeping the others.
    let damaged = copy("damaged");
    std::fs::write(damaged.join("fields-02.vtu"), "garbage").unwrap();
    let o = run(&[
        "sweep",
        s(&case),
        "--quiet",
        "--resume",
        "--out",
        s(&damaged),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("resume: 3 of 4 point(s) kept"),
        "{}",
        stderr(&o)
    );
    assert_complete_set(&damaged, &case);
    assert_eq!(
        std::fs::read(damaged.join("fields-02.vtu")).unwrap(),
        std::fs::read(out.join("fields-02.vtu")).unwrap()
    );
    // An output folder that holds the run's own input is refused, and the input stays.
    let o = run(&[
        "frf",
        s(&bare),
        "--damping",
        s(&out.join("damping.csv")),
        "--force",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("holds the input"), "{}", stderr(&o));
    assert_complete_set(&out, &case);
    // --resume continues only a sweep: into an frf folder it is refused, not a replacement.
    let frf_out = dir.join("f3");
    let o = frf_with_damping(&bare, &out.join("damping.csv"), &frf_out);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "sweep",
        s(&case),
        "--quiet",
        "--resume",
        "--out",
        s(&frf_out),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(frf_out.join("frf.csv").exists());
}

#[test]
fn the_default_job_keeps_its_sub_folders_locked_until_it_ends() {
    let dir = common::scratch("sets", "run-lock");
    let out = dir.join("run");
    let mut job = Command::new(BIN)
        .args(["run", "--quiet", "--out", s(&out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&out.join("sudden/manifest.json"));
    let case = write_case(&dir, "case.toml", &sweep_case(0, 2, 8));
    let intruder = run(&[
        "sweep",
        s(&case),
        "--quiet",
        "--force",
        "--out",
        s(&out.join("sudden")),
    ]);
    let still_running = job.try_wait().unwrap().is_none();
    assert!(job.wait().unwrap().success());
    assert!(
        still_running,
        "the job ended before the second writer tried"
    );
    assert_eq!(intruder.status.code(), Some(2), "{}", stderr(&intruder));
    let m = manifest(&out.join("sudden"));
    assert_eq!(m["case_name"], "sudden");
}

#[test]
fn force_removes_only_listed_files_and_an_out_holding_the_input_is_refused() {
    let dir = common::scratch("sets", "own-files");
    let case = write_case(&dir, "case.toml", &sweep_case(2, 3, 8));
    // A user's own table and notes, no manifest or journal: not a run's to remove.
    let mine = dir.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("damping.csv"), "my table").unwrap();
    std::fs::write(mine.join("report.md"), "my notes").unwrap();
    let o = run(&["sweep", s(&case), "--quiet", "--force", "--out", s(&mine)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("damping.csv, report.md")
            && stderr(&o).contains("no portdamp manifest"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("damping.csv")).unwrap(),
        "my table"
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("report.md")).unwrap(),
        "my notes"
    );
    // The case's own folder as --out, named through a symbolic link, and a model's folder.
    let c = dir.join("c");
    std::fs::create_dir_all(&c).unwrap();
    let inside = write_case(&c, "case.toml", &sweep_case(2, 3, 8));
    let link = dir.join("link");
    std::os::unix::fs::symlink(&c, &link).unwrap();
    let o = run(&["mesh", s(&inside), "--out", s(&link)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds the input CASE"),
        "{}",
        stderr(&o)
    );
    let model = write_case(
        &c,
        "model.toml",
        &std::fs::read_to_string(format!("{}/cases/fig-b3.toml", env!("CARGO_MANIFEST_DIR")))
            .unwrap(),
    );
    let o = run(&["frf", s(&model), "--out", s(&c)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds the input MODEL"),
        "{}",
        stderr(&o)
    );
    assert!(inside.is_file() && model.is_file());
    assert!(!c.join("manifest.json").exists());
}

#[test]
fn a_sweep_of_a_mesh_per_velocity_prints_the_range_of_its_cells() {
    let dir = common::scratch("sets", "cells-range");
    // mesh.first_cell_yplus: each velocity its own wall cell, so its own mesh.
    let case = write_case(
        &dir,
        "case.toml",
        &sweep_case(2, 3, 8).replace("[mesh]\n", "[mesh]\nfirst_cell_yplus = 1.0\n"),
    );
    let out = dir.join("out");
    let o = run(&["sweep", s(&case), "--quiet", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cells: Vec<u64> = (0..3)
        .map(|k| {
            let t = std::fs::read_to_string(out.join(format!("summary-{k:02}.json"))).unwrap();
            serde_json::from_str::<serde_json::Value>(&t).unwrap()["cells"]
                .as_u64()
                .unwrap()
        })
        .collect();
    let (lo, hi) = (cells.iter().min().unwrap(), cells.iter().max().unwrap());
    assert!(lo < hi, "premise: meshes differ ({cells:?})");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains(&format!("{lo}-{hi} cells")), "{stdout}");
}
