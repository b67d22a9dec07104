//! Symbolic derivations (lecture chapters 2, 4 and 5): expressions in symbols, sines, cosines and
//! exponentials in a canonical form, printed in the lecture's notation; the DH matrices, forward kinematics,
//! Jacobian and Lagrange equations of a chain with symbolic cells.
//!
//! Rust has no well-kept computer algebra system to lean on, and the derivations of the course need only a
//! small closed fragment: polynomials in symbols and in sines and cosines of linear combinations of angles.
//! [`expr`] keeps that fragment in a normal form, so simplification is a by-product of building the result
//! (sin² + cos² = 1 and the angle-sum theorems always apply, like terms are always collected) and equality is
//! structural. An e-graph crate would search for a shortest form; the normal form needs no search.

pub mod chain;
pub mod expr;
pub mod laplace;
pub mod print;

pub use chain::{Lagrange, SymBody, SymChain, SymRow};
pub use expr::{Atom, Expr, Name, SymError, SymMatrix};
pub use print::Notation;
