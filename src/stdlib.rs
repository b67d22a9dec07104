//! The standard library: `.robo` files under `stdlib/`, built into the binary so `use` works anywhere.

/// Every stdlib file by the name `use` takes (its path under `stdlib/` without `.robo`).
pub const FILES: &[(&str, &str)] = &[("angles", include_str!("../stdlib/angles.robo"))];

/// The text of a stdlib file.
pub fn get(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of all stdlib files.
pub fn names() -> impl Iterator<Item = &'static str> {
    FILES.iter().map(|(n, _)| *n)
}
