//! The standard library: `.robo` files under `stdlib/`, built into the binary so `use` works anywhere, and
//! the data files (URDF) its robots and the docs use.

/// Every stdlib file by the name `use` takes (its path under `stdlib/` without `.robo`).
pub const FILES: &[(&str, &str)] = &[
    ("angles", include_str!("../stdlib/angles.robo")),
    ("robots/planar2", include_str!("../stdlib/robots/planar2.robo")),
    ("robots/planar3", include_str!("../stdlib/robots/planar3.robo")),
    ("robots/scara", include_str!("../stdlib/robots/scara.robo")),
    ("robots/puma560", include_str!("../stdlib/robots/puma560.robo")),
    ("robots/stanford", include_str!("../stdlib/robots/stanford.robo")),
    ("robots/panda", include_str!("../stdlib/robots/panda.robo")),
    ("robots/ur5", include_str!("../stdlib/robots/ur5.robo")),
];

/// Data files of the stdlib, by the path `urdf(…)` takes: found when no file of that name is next to the
/// script, so the documented examples run in any folder.
pub const DATA: &[(&str, &str)] = &[("robots/ur5.urdf", include_str!("../stdlib/robots/ur5.urdf"))];

/// The text of a stdlib data file (`robots/ur5.urdf`).
pub fn data(name: &str) -> Option<&'static str> {
    DATA.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The text of a stdlib file.
pub fn get(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of all stdlib files.
pub fn names() -> impl Iterator<Item = &'static str> {
    FILES.iter().map(|(n, _)| *n)
}
