//! The engine: robotics algorithms in plain Rust on nalgebra.
//!
//! **Invariant:** nothing here knows the language exists: no spans, no `Value`, no IO. Only `builtins/`
//! converts between values and engine types. A test (`tests/engine_boundary.rs`) fails if this changes.

pub mod budget;
pub mod collision;
pub mod control;
pub mod dynamics;
pub mod kinematics;
pub mod linalg;
pub mod map;
pub mod model;
pub mod planning;
#[cfg(target_arch = "x86_64")]
pub(crate) mod simd;
pub mod spatial;
pub mod symbolic;
pub mod trajectory;
