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

/// The default job's absorber model: a screen on the hydraulic absorber (3 DOF, appendix C).
pub const SCREEN_MODEL: &str = include_str!("../cases/screen-absorber.toml");
