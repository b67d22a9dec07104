//! Syntax: the pest grammar (`grammar/robo.pest`), the AST with spans, and units of measure.

pub mod ast;
mod parse;
pub mod units;

pub use ast::*;
pub use parse::{parse_program, phrase_for_rule};
