//! robo: a declarative robotics language and its interpreter.
//!
//! The pipeline is `syntax` (pest grammar → AST with spans) → `check` (names, arity, types, units) →
//! `eval` (values), with `builtins` converting between values and the language-free `engine`.
#![warn(missing_docs)]

pub mod builtins;
pub mod caps;
pub mod check;
pub mod cli;
pub mod diag;
pub mod eval;
pub mod exercise;
pub mod explain;
pub mod fmt;
pub mod grade;
pub mod help;
pub mod map;
pub mod mapplot;
pub mod output;
pub mod plot;
pub mod repl;
pub mod robots;
pub mod scene;
pub mod session;
pub mod stdlib;
pub mod syntax;
pub mod value;
pub mod world;
