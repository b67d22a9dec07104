//! Expressions in a canonical form: a sum of terms, each a real coefficient times a product of atoms.
//!
//! An atom is a symbol `x`, `cos(k·x)`, `sin(k·x)` or `e^(k·x)` of one symbol `x` with a constant frequency
//! k > 0 (k ≠ 0 for `e`). Everything the derivations need is closed in this form:
//!
//! - `sin` and `cos` of a sum are expanded by the angle-sum theorems when they are built, so `cos(q1 + q2)` is
//!   `c1 c2 − s1 s2` inside and `c1 c2 − s1 s2 − cos(q1 + q2)` is zero;
//! - `sin²(k·x)` is replaced by `1 − cos²(k·x)` wherever it appears, so `s1² + c1²` is `1`. With both rules a
//!   polynomial in symbols, sines and cosines of single angles has exactly one form: two expressions are equal
//!   when their terms are (the form is a normal form of the ring ℝ[x, s, c]/(s² + c² − 1)).
//! - `e^(a·t) · e^(b·t)` is `e^((a+b)·t)`.
//!
//! `sin(2·q1)` is an atom of its own, not `2 s1 c1`: multiples of an angle are not rewritten (the DH products
//! never make them). Coefficients are `f64`; a sum drops a term whose coefficient cancels to within 1e-13 of
//! the largest of its parts, so rounding leaves no `1e-17 c1` behind.

use std::collections::BTreeMap;
use std::fmt;
use std::rc::Rc;

/// A symbol's name.
pub type Name = Rc<str>;

/// A frequency or rate that orders totally (so atoms can be map keys).
#[derive(Clone, Copy, Debug)]
pub struct Freq(pub f64);

impl PartialEq for Freq {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0).is_eq()
    }
}
impl Eq for Freq {}
impl PartialOrd for Freq {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Freq {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// One factor of a term.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Atom {
    /// A symbol.
    Sym(Name),
    /// cos(k·x), k > 0.
    Cos(Name, Freq),
    /// sin(k·x), k > 0.
    Sin(Name, Freq),
    /// e^(k·x), k ≠ 0.
    Exp(Name, Freq),
}

impl std::hash::Hash for Freq {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.to_bits().hash(state)
    }
}

impl Atom {
    /// The symbol the atom depends on.
    pub fn name(&self) -> &Name {
        match self {
            Atom::Sym(n) | Atom::Cos(n, _) | Atom::Sin(n, _) | Atom::Exp(n, _) => n,
        }
    }

    /// The atom's value when its symbol has the value `x`.
    pub fn eval(&self, x: f64) -> f64 {
        match self {
            Atom::Sym(_) => x,
            Atom::Cos(_, k) => (k.0 * x).cos(),
            Atom::Sin(_, k) => (k.0 * x).sin(),
            Atom::Exp(_, k) => (k.0 * x).exp(),
        }
    }
}

/// A product of atoms with positive powers, sorted by atom, each atom once.
pub type Mono = Vec<(Atom, u32)>;

/// An expression: a sum of coefficient × monomial, in the canonical form described in the module docs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expr {
    terms: BTreeMap<Mono, f64>,
}

/// Why an operation has no result in this form.
#[derive(Clone, Debug, PartialEq)]
pub enum SymError {
    /// `sin`, `cos` or `exp` of an argument that is not a constant plus constant multiples of symbols.
    NonLinear(&'static str),
    /// A division by an expression that is not a number.
    Divide,
    /// A power that is not a whole number ≥ 0 of an expression that is not a number.
    Power,
    /// A value needed a symbol that was not given.
    Unbound(Name),
}

impl fmt::Display for SymError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SymError::NonLinear(func) => write!(f, "{func} of a non-linear argument has no closed form here"),
            SymError::Divide => write!(f, "division by a symbolic expression"),
            SymError::Power => write!(f, "a symbolic expression to a power that is not a whole number ≥ 0"),
            SymError::Unbound(n) => write!(f, "`{n}` has no value"),
        }
    }
}

/// Coefficients below this fraction of the largest part of a sum are rounding: they are dropped.
const CANCEL: f64 = 1e-13;

/// Snaps the values of sin and cos of a constant so that multiples of 90° give exact 0 and ±1.
fn snap(x: f64) -> f64 {
    if x.abs() < 1e-15 {
        0.0
    } else if (x.abs() - 1.0).abs() < 1e-15 {
        x.signum()
    } else {
        x
    }
}

impl Expr {
    /// The number `c`.
    pub fn num(c: f64) -> Expr {
        let mut terms = BTreeMap::new();
        if c != 0.0 {
            terms.insert(Vec::new(), c);
        }
        Expr { terms }
    }

    /// The symbol `name`.
    pub fn sym(name: &str) -> Expr {
        Expr::atom(Atom::Sym(Rc::from(name)))
    }

    /// A single atom.
    pub fn atom(a: Atom) -> Expr {
        let mut terms = BTreeMap::new();
        terms.insert(vec![(a, 1)], 1.0);
        Expr { terms }
    }

    /// Zero.
    pub fn zero() -> Expr {
        Expr::default()
    }

    /// Whether the expression is 0.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The number, when the expression has no symbols.
    pub fn as_number(&self) -> Option<f64> {
        match self.terms.len() {
            0 => Some(0.0),
            1 => self.terms.get(&Vec::new()).copied(),
            _ => None,
        }
    }

    /// The symbol's name when the expression is one plain symbol (`x`, not `2x` or `sin x`).
    pub fn as_symbol(&self) -> Option<&Name> {
        match self.terms.iter().next() {
            Some((m, c)) if self.terms.len() == 1 && *c == 1.0 => match m.as_slice() {
                [(Atom::Sym(n), 1)] => Some(n),
                _ => None,
            },
            _ => None,
        }
    }

    /// The terms, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (&Mono, f64)> {
        self.terms.iter().map(|(m, c)| (m, *c))
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether there are no terms (the expression is 0).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    fn add_term(&mut self, m: Mono, c: f64) {
        if c == 0.0 {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut o) => {
                let old = *o.get();
                let s = old + c;
                if s.abs() <= CANCEL * old.abs().max(c.abs()) {
                    o.remove();
                } else {
                    *o.get_mut() = s;
                }
            }
        }
    }

    /// Every symbol the expression depends on, sorted.
    pub fn symbols(&self) -> Vec<Name> {
        let mut out: Vec<Name> = self.terms.keys().flat_map(|m| m.iter().map(|(a, _)| a.name().clone())).collect();
        out.sort();
        out.dedup();
        out
    }

    /// `self + other`.
    pub fn add(&self, other: &Expr) -> Expr {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), *c);
        }
        out
    }

    /// `self − other`.
    pub fn sub(&self, other: &Expr) -> Expr {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), -*c);
        }
        out
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Expr {
        if k == 0.0 {
            return Expr::zero();
        }
        Expr { terms: self.terms.iter().map(|(m, c)| (m.clone(), c * k)).collect() }
    }

    /// `−self`.
    pub fn neg(&self) -> Expr {
        self.scale(-1.0)
    }

    /// `self · other`, reduced.
    pub fn mul(&self, other: &Expr) -> Expr {
        let mut out = Expr::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &other.terms {
                out.add_reduced(mono_mul(m1, m2), c1 * c2);
            }
        }
        out
    }

    /// Adds `c · m` after rewriting sin² as 1 − cos².
    fn add_reduced(&mut self, m: Mono, c: f64) {
        if let Some(i) = m.iter().position(|(a, p)| matches!(a, Atom::Sin(..)) && *p >= 2) {
            let (Atom::Sin(x, k), p) = m[i].clone() else { unreachable!("matched a sine") };
            let mut rest = m.clone();
            if p == 2 {
                rest.remove(i);
            } else {
                rest[i].1 = p - 2;
            }
            // c·rest·(1 − cos²)
            self.add_reduced(rest.clone(), c);
            self.add_reduced(mono_mul(&rest, &[(Atom::Cos(x, k), 2)]), -c);
        } else {
            self.add_term(m, c);
        }
    }

    /// `self^n` for a whole n ≥ 0.
    pub fn powi(&self, n: u32) -> Expr {
        let mut out = Expr::num(1.0);
        for _ in 0..n {
            out = out.mul(self);
        }
        out
    }

    /// `self / other` when `other` is a number.
    pub fn div(&self, other: &Expr) -> Result<Expr, SymError> {
        match other.as_number() {
            Some(d) if d != 0.0 => Ok(self.scale(1.0 / d)),
            _ => Err(SymError::Divide),
        }
    }

    /// The argument as a constant plus constant multiples of symbols: `Σ kᵢ·xᵢ + c`.
    fn linear(&self, func: &'static str) -> Result<(Vec<(Name, f64)>, f64), SymError> {
        let mut parts = Vec::new();
        let mut c = 0.0;
        for (m, k) in &self.terms {
            match m.as_slice() {
                [] => c = *k,
                [(Atom::Sym(x), 1)] => parts.push((x.clone(), *k)),
                _ => return Err(SymError::NonLinear(func)),
            }
        }
        Ok((parts, c))
    }

    /// `cos(self)`, expanded by the angle-sum theorem.
    pub fn cos(&self) -> Result<Expr, SymError> {
        let (parts, c) = self.linear("cos")?;
        Ok(sum_trig(&parts, c).0)
    }

    /// `sin(self)`, expanded by the angle-sum theorem.
    pub fn sin(&self) -> Result<Expr, SymError> {
        let (parts, c) = self.linear("sin")?;
        Ok(sum_trig(&parts, c).1)
    }

    /// `e^self` for a linear argument.
    pub fn exp(&self) -> Result<Expr, SymError> {
        let (parts, c) = self.linear("exp")?;
        let mut out = Expr::num(c.exp());
        for (x, k) in parts {
            out = out.mul(&Expr::atom(Atom::Exp(x, Freq(k))));
        }
        Ok(out)
    }

    /// ∂self/∂x.
    pub fn diff(&self, x: &str) -> Expr {
        let mut out = Expr::zero();
        for (m, c) in &self.terms {
            for (i, (a, p)) in m.iter().enumerate() {
                if &**a.name() != x {
                    continue;
                }
                let mut rest = m.clone();
                if *p == 1 {
                    rest.remove(i);
                } else {
                    rest[i].1 = p - 1;
                }
                let k = c * f64::from(*p);
                let (da, dk) = match a {
                    Atom::Sym(_) => (None, 1.0),
                    Atom::Cos(n, f) => (Some(Atom::Sin(n.clone(), *f)), -f.0),
                    Atom::Sin(n, f) => (Some(Atom::Cos(n.clone(), *f)), f.0),
                    Atom::Exp(n, f) => (Some(Atom::Exp(n.clone(), *f)), f.0),
                };
                match da {
                    None => out.add_reduced(rest, k * dk),
                    Some(da) => out.add_reduced(mono_mul(&rest, &[(da, 1)]), k * dk),
                }
            }
        }
        out
    }

    /// The value with every symbol given by `value`; the first symbol without a value is the error.
    pub fn eval(&self, value: &dyn Fn(&str) -> Option<f64>) -> Result<f64, SymError> {
        let mut sum = 0.0;
        for (m, c) in &self.terms {
            let mut t = *c;
            for (a, p) in m {
                let x = value(a.name()).ok_or_else(|| SymError::Unbound(a.name().clone()))?;
                t *= a.eval(x).powi(*p as i32);
            }
            sum += t;
        }
        Ok(sum)
    }

    /// The expression with the symbols that `value` knows replaced by numbers; the others stay.
    pub fn subs(&self, value: &dyn Fn(&str) -> Option<f64>) -> Expr {
        let mut out = Expr::zero();
        for (m, c) in &self.terms {
            let mut k = *c;
            let mut rest: Mono = Vec::new();
            for (a, p) in m {
                match value(a.name()) {
                    Some(x) => k *= a.eval(x).powi(*p as i32),
                    None => rest.push((a.clone(), *p)),
                }
            }
            out.add_reduced(rest, k);
        }
        out
    }

    /// The expression with the symbol `x` replaced by the expression `by`.
    pub fn subs_expr(&self, x: &str, by: &Expr) -> Result<Expr, SymError> {
        let mut out = Expr::zero();
        for (m, c) in &self.terms {
            let mut t = Expr::num(*c);
            for (a, p) in m {
                let f = if &**a.name() == x {
                    match a {
                        Atom::Sym(_) => by.clone(),
                        Atom::Cos(_, k) => by.scale(k.0).cos()?,
                        Atom::Sin(_, k) => by.scale(k.0).sin()?,
                        Atom::Exp(_, k) => by.scale(k.0).exp()?,
                    }
                } else {
                    Expr::atom(a.clone())
                };
                t = t.mul(&f.powi(*p));
            }
            out = out.add(&t);
        }
        Ok(out)
    }

    /// The largest absolute coefficient (0 for the zero expression): a scale for tolerances.
    pub fn scale_of(&self) -> f64 {
        self.terms.values().fold(0.0, |m, c| m.max(c.abs()))
    }
}

/// The product of two monomials (exponentials of one symbol merge: e^(ax)·e^(bx) = e^((a+b)x)).
fn mono_mul(a: &[(Atom, u32)], b: &[(Atom, u32)]) -> Mono {
    let mut out: Mono = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let take_a = j >= b.len() || (i < a.len() && a[i].0 <= b[j].0);
        let (atom, p) = if take_a {
            i += 1;
            a[i - 1].clone()
        } else {
            j += 1;
            b[j - 1].clone()
        };
        if let Some(last) = out.last_mut() {
            if last.0 == atom {
                last.1 += p;
                continue;
            }
        }
        out.push((atom, p));
    }
    // e^(ax)^p · e^(bx)^r = e^((pa + rb)x): one exponential per symbol, power 1
    let mut merged: Mono = Vec::with_capacity(out.len());
    for (atom, p) in out {
        if let Atom::Exp(x, k) = &atom {
            let rate = k.0 * f64::from(p);
            if let Some(pos) = merged.iter().position(|(m, _)| matches!(m, Atom::Exp(y, _) if y == x)) {
                let Atom::Exp(_, k0) = merged[pos].0 else { unreachable!("found an exponential") };
                let r = k0.0 + rate;
                if r.abs() < 1e-15 {
                    merged.remove(pos);
                } else {
                    merged[pos] = (Atom::Exp(x.clone(), Freq(r)), 1);
                }
            } else {
                merged.push((Atom::Exp(x.clone(), Freq(rate)), 1));
            }
        } else {
            merged.push((atom, p));
        }
    }
    merged.sort_by(|a, b| a.0.cmp(&b.0));
    merged
}

/// cos and sin of `Σ kᵢ·xᵢ + c`, by the angle-sum theorems.
fn sum_trig(parts: &[(Name, f64)], c: f64) -> (Expr, Expr) {
    let (s, co) = c.sin_cos();
    let mut cos = Expr::num(snap(co));
    let mut sin = Expr::num(snap(s));
    for (x, k) in parts {
        let f = Freq(k.abs());
        let ca = Expr::atom(Atom::Cos(x.clone(), f));
        let sa = Expr::atom(Atom::Sin(x.clone(), f)).scale(k.signum());
        // cos(A + B) = cA cB − sA sB, sin(A + B) = sA cB + cA sB
        let new_cos = cos.mul(&ca).sub(&sin.mul(&sa));
        let new_sin = sin.mul(&ca).add(&cos.mul(&sa));
        cos = new_cos;
        sin = new_sin;
    }
    (cos, sin)
}

/// A matrix of expressions, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct SymMatrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// The entries, row by row.
    pub data: Vec<Expr>,
}

impl SymMatrix {
    /// A matrix from a function of (row, column).
    pub fn from_fn(rows: usize, cols: usize, f: impl Fn(usize, usize) -> Expr) -> SymMatrix {
        SymMatrix { rows, cols, data: (0..rows * cols).map(|k| f(k / cols, k % cols)).collect() }
    }

    /// The identity.
    pub fn identity(n: usize) -> SymMatrix {
        SymMatrix::from_fn(n, n, |i, j| Expr::num(if i == j { 1.0 } else { 0.0 }))
    }

    /// Entry (i, j), zero-based.
    pub fn at(&self, i: usize, j: usize) -> &Expr {
        &self.data[i * self.cols + j]
    }

    /// The matrix product, `None` when the sizes do not fit.
    pub fn mul(&self, other: &SymMatrix) -> Option<SymMatrix> {
        if self.cols != other.rows {
            return None;
        }
        Some(SymMatrix::from_fn(self.rows, other.cols, |i, j| {
            let mut s = Expr::zero();
            for k in 0..self.cols {
                let (a, b) = (self.at(i, k), other.at(k, j));
                if !a.is_zero() && !b.is_zero() {
                    s = s.add(&a.mul(b));
                }
            }
            s
        }))
    }

    /// Entrywise `f`.
    pub fn map(&self, f: impl Fn(&Expr) -> Expr) -> SymMatrix {
        SymMatrix { rows: self.rows, cols: self.cols, data: self.data.iter().map(f).collect() }
    }

    /// Entrywise with another matrix of the same size, `None` when the sizes differ.
    pub fn zip(&self, other: &SymMatrix, f: impl Fn(&Expr, &Expr) -> Expr) -> Option<SymMatrix> {
        if (self.rows, self.cols) != (other.rows, other.cols) {
            return None;
        }
        Some(SymMatrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().zip(&other.data).map(|(a, b)| f(a, b)).collect(),
        })
    }

    /// The transpose.
    pub fn transpose(&self) -> SymMatrix {
        SymMatrix::from_fn(self.cols, self.rows, |i, j| self.at(j, i).clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(i: usize) -> Expr {
        Expr::sym(&format!("q{i}"))
    }

    #[test]
    fn pythagoras_and_angle_sums_cancel() {
        let (s1, c1) = (q(1).sin().unwrap(), q(1).cos().unwrap());
        assert_eq!(s1.mul(&s1).add(&c1.mul(&c1)), Expr::num(1.0));
        let c12 = q(1).add(&q(2)).cos().unwrap();
        let (s2, c2) = (q(2).sin().unwrap(), q(2).cos().unwrap());
        assert!(c12.sub(&c1.mul(&c2)).add(&s1.mul(&s2)).is_zero());
        // sin(q1 − q2 + 90°) = cos(q1 − q2)
        let a = q(1).sub(&q(2)).add(&Expr::num(std::f64::consts::FRAC_PI_2)).sin().unwrap();
        assert!(a.sub(&q(1).sub(&q(2)).cos().unwrap()).is_zero());
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let e = q(1).add(&q(2)).sin().unwrap().mul(&Expr::sym("l")).add(&q(1).powi(3)).mul(&q(2).cos().unwrap());
        let at = |x1: f64, x2: f64| {
            move |n: &str| match n {
                "q1" => Some(x1),
                "q2" => Some(x2),
                "l" => Some(0.7),
                _ => None,
            }
        };
        let d = e.diff("q1");
        let h = 1e-6;
        let fd = (e.eval(&at(0.3 + h, -1.1)).unwrap() - e.eval(&at(0.3 - h, -1.1)).unwrap()) / (2.0 * h);
        assert!((d.eval(&at(0.3, -1.1)).unwrap() - fd).abs() < 1e-8);
    }

    #[test]
    fn exponentials_merge_and_differentiate() {
        let t = Expr::sym("t");
        let e = t.scale(-2.0).exp().unwrap().mul(&t.scale(3.0).exp().unwrap());
        assert_eq!(e, Expr::atom(Atom::Exp(Rc::from("t"), Freq(1.0))));
        assert!(t.scale(-2.0).exp().unwrap().mul(&t.scale(2.0).exp().unwrap()).sub(&Expr::num(1.0)).is_zero());
        let d = t.scale(-2.0).exp().unwrap().diff("t");
        assert_eq!(d, t.scale(-2.0).exp().unwrap().scale(-2.0));
    }

    #[test]
    fn non_linear_arguments_are_errors() {
        assert_eq!(q(1).mul(&q(1)).sin(), Err(SymError::NonLinear("sin")));
        assert_eq!(Expr::num(1.0).div(&q(1)), Err(SymError::Divide));
        assert_eq!(q(1).eval(&|_| None), Err(SymError::Unbound(Rc::from("q1"))));
        assert_eq!(q(1).as_symbol().map(|n| &**n), Some("q1"));
        assert_eq!(q(1).scale(2.0).as_symbol(), None);
        assert_eq!(q(1).sin().unwrap().as_symbol(), None);
    }
}
