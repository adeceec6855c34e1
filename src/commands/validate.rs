//! `portdamp validate [--quick] [--out DIR]`: the validation table and `validation.json`.

use crate::output::write_json;
use crate::validate;
use std::path::Path;

/// The `validate` subcommand: exit code 4 when a check fails.
pub fn run(quick: bool, out: &Path) -> anyhow::Result<bool> {
    let report = validate::run(quick, true)?;
    print!("{}", report.table());
    for n in &report.notes {
        println!("note: {n}");
    }
    println!("{:.1} s", report.wall_seconds);
    write_json(&out.join("validation.json"), &report)?;
    Ok(report.passed())
}
