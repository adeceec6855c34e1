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

/// (case file name, map file, `map.json` text) of the embedded oscillating-flow maps of the
/// seed ports: data written by `portdamp oscillate cases/<case> --map --model k-omega-sst` (5-40
/// Hz at Keulegan-Carpenter numbers 1, 5 and 20), which the default job reads so that it runs in
/// seconds; regenerate them with that command when the solver changes.
pub const EMBEDDED_MAPS: [(&str, &str, &str); 2] = [
    (
        "seed-sudden.toml",
        "cases/maps/seed-sudden-sst.json",
        include_str!("../cases/maps/seed-sudden-sst.json"),
    ),
    (
        "seed-conical.toml",
        "cases/maps/seed-conical-sst.json",
        include_str!("../cases/maps/seed-conical-sst.json"),
    ),
];

/// The default job's absorber model: a screen on the hydraulic absorber (3 DOF, appendix C).
pub const SCREEN_MODEL: &str = include_str!("../cases/screen-absorber.toml");
