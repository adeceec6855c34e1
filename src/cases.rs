//! The shipped seed cases, compiled into the binary so `portdamp run` needs no files.

/// (file name, TOML text) of the embedded default cases.
pub const EMBEDDED: [(&str, &str); 2] = [
    (
        "seed-sudden.toml",
        include_str!("../cases/seed-sudden.toml"),
    ),
    (
        "seed-conical.toml",
        include_str!("../cases/seed-conical.toml"),
    ),
];
