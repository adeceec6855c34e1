//! Shared helpers of the integration tests: load shipped cases; measurements come from the
//! library's validation module so tests and `portdamp validate` measure the same way.
#![allow(dead_code)]

use portdamp::case::Case;
#[allow(unused_imports)]
pub use portdamp::validate::measure::{axis_cells, axis_pressure_gradient};

/// Reads and validates a shipped case file from `cases/`.
pub fn case(file: &str) -> Case {
    let path = format!("{}/cases/{file}", env!("CARGO_MANIFEST_DIR"));
    Case::from_toml(&std::fs::read_to_string(&path).expect("case file")).expect("valid case")
}

/// Relative difference `(a - b) / b`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// A fresh, empty scratch directory for one test of `suite`, unique to this process.
pub fn scratch(suite: &str, tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("portdamp-{suite}-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The file names `manifest.json` of the set in `dir` lists, and whether it says complete.
pub fn manifest_names(dir: &std::path::Path) -> (bool, Vec<String>) {
    let text = std::fs::read_to_string(dir.join("manifest.json")).expect("manifest.json");
    let m: serde_json::Value = serde_json::from_str(&text).expect("manifest JSON");
    let names = m["files"]
        .as_array()
        .expect("files")
        .iter()
        .map(|f| f["name"].as_str().expect("name").to_string())
        .collect();
    (m["complete"] == true, names)
}
