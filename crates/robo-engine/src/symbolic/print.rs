//! Printing in the lecture's notation: `l₁c₁ + l₂c₁₂` (Unicode), `l1*c1 + l2*c12` (ASCII) or
//! `l_{1} c_{1} + l_{2} c_{12}` (LaTeX).
//!
//! The canonical form keeps only sines and cosines of single angles. For reading, products are contracted back
//! by the angle-sum theorems (`c₁c₂ − s₁s₂` → `c₁₂`, `s₁c₂ + c₁s₂` → `s₁₂`, and with a minus sign the
//! differences), repeatedly, so a planar chain's entries read `c₁₂₃` as on the slide. Joint angles named
//! `q1`, `q2`, … print as `s₁`, `c₁₂`; other angles as `sin(θ)`. Velocities `qd1` print as `q̇₁`, accelerations
//! `qdd1` as `q̈₁`, and Greek names (`theta1`, `alpha`) as letters.

use std::cmp::Ordering;

use super::expr::{Atom, Expr, Name};

/// How to print.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Notation {
    /// `l₁ c₁₂`, `q̇₁²`, `θ`.
    #[default]
    Unicode,
    /// `l1*c12`, `qd1^2`, `theta`.
    Ascii,
    /// `l_{1} c_{12}`, `\dot{q}_{1}^{2}`, `\theta`.
    Latex,
}

/// An angle as a sum of ± symbols, first sign positive, names in natural order.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Angle(Vec<(NameKey, bool)>);

/// A name that sorts `q2` before `q10`.
#[derive(Clone, Debug, PartialEq, Eq)]
struct NameKey(Name);

impl NameKey {
    fn split(&self) -> (&str, Option<u64>) {
        let s = &*self.0;
        let cut = s.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        (&s[..cut], s[cut..].parse().ok())
    }
}
impl PartialOrd for NameKey {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for NameKey {
    fn cmp(&self, other: &Self) -> Ordering {
        self.split().cmp(&other.split()).then_with(|| self.0.cmp(&other.0))
    }
}

/// One factor of a displayed term.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Factor {
    /// A parameter (`l1`, `m2`): printed first, masses first and then gravity, as textbooks write `m₂ g l₁`.
    Param(u8, NameKey, u32),
    /// cos (false) or sin (true) of an angle sum.
    Trig(Angle, bool, u32),
    /// A joint variable or its derivatives as a plain factor (`q3`, `qd1`, `qdd2`): printed last.
    Joint(u8, NameKey, u32),
    /// Anything else: sin(k·x), cos(k·x) with k ≠ 1, e^(k·x).
    Other(Atom, u32),
}

#[derive(Clone, Debug)]
struct Term {
    coef: f64,
    factors: Vec<Factor>,
}

/// Whether a name is a joint variable `q<digits>`.
fn joint_index(name: &str) -> Option<&str> {
    let digits = name.strip_prefix('q')?;
    (!digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit())).then_some(digits)
}

/// 0 for the joint variable `q3`, 1 for its velocity `qd3`, 2 for its acceleration `qdd3`; `None` for other
/// names.
pub fn joint_derivative(name: &str) -> Option<u8> {
    if let Some(rest) = name.strip_prefix("qdd") {
        if !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit()) {
            return Some(2);
        }
    }
    if let Some(rest) = name.strip_prefix("qd") {
        if !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit()) {
            return Some(1);
        }
    }
    joint_index(name).map(|_| 0)
}

fn factor_of(atom: &Atom, p: u32) -> Factor {
    match atom {
        Atom::Sym(n) => match joint_derivative(n) {
            Some(k) => Factor::Joint(k, NameKey(n.clone()), p),
            None => {
                let rank = match n.chars().next() {
                    Some('m') => 0,
                    Some('g') => 1,
                    _ => 2,
                };
                Factor::Param(rank, NameKey(n.clone()), p)
            }
        },
        Atom::Cos(n, k) if k.0 == 1.0 => Factor::Trig(Angle(vec![(NameKey(n.clone()), true)]), false, p),
        Atom::Sin(n, k) if k.0 == 1.0 => Factor::Trig(Angle(vec![(NameKey(n.clone()), true)]), true, p),
        other => Factor::Other(other.clone(), p),
    }
}

/// The display terms of an expression, with angle sums contracted.
fn display_terms(e: &Expr) -> Vec<Term> {
    // round-off noise prints as nothing, as numbers below 1e-12 of their value's largest print as 0
    let noise = 1e-12 * e.scale_of();
    let mut terms: Vec<Term> = e
        .terms()
        .filter(|(_, c)| c.abs() > noise)
        .map(|(m, c)| {
            let mut factors: Vec<Factor> = m.iter().map(|(a, p)| factor_of(a, *p)).collect();
            factors.sort();
            Term { coef: c, factors }
        })
        .collect();
    while contract_once(&mut terms) {}
    terms.sort_by_key(term_order);
    terms
}

/// A reading order: fewer and shorter angles first, then by factors.
fn term_order(t: &Term) -> (usize, Vec<Factor>) {
    let longest = t
        .factors
        .iter()
        .map(|f| match f {
            Factor::Trig(a, ..) => a.0.len(),
            _ => 0,
        })
        .max()
        .unwrap_or(0);
    (longest, t.factors.clone())
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// The sum or difference of two angles with disjoint names, normalised; the bool is true when the angle's
/// sign was flipped (so a sine changes sign).
fn combine(a: &Angle, b: &Angle, minus: bool) -> Option<(Angle, bool)> {
    if a.0.iter().any(|(x, _)| b.0.iter().any(|(y, _)| x == y)) {
        return None;
    }
    let mut v: Vec<(NameKey, bool)> = a.0.clone();
    v.extend(b.0.iter().map(|(n, s)| (n.clone(), if minus { !s } else { *s })));
    v.sort();
    let flipped = !v[0].1;
    if flipped {
        for x in &mut v {
            x.1 = !x.1;
        }
    }
    Some((Angle(v), flipped))
}

/// Finds one pair of terms that an angle-sum theorem contracts into one term, and contracts it.
fn contract_once(terms: &mut Vec<Term>) -> bool {
    for i in 0..terms.len() {
        let fs = &terms[i].factors;
        for a in 0..fs.len() {
            let Factor::Trig(ang_a, sin_a, 1) = &fs[a] else { continue };
            for b in 0..fs.len() {
                if a == b {
                    continue;
                }
                let Factor::Trig(ang_b, sin_b, 1) = &fs[b] else { continue };
                // cos·cos pairs with sin·sin; sin_a·cos_b pairs with cos_a·sin_b
                let (partner_a, partner_b) = match (sin_a, sin_b) {
                    (false, false) if a < b => (true, true),
                    (true, false) => (false, true),
                    _ => continue,
                };
                let mut rest: Vec<Factor> =
                    fs.iter().enumerate().filter(|(k, _)| *k != a && *k != b).map(|(_, f)| f.clone()).collect();
                let mut want = rest.clone();
                want.push(Factor::Trig(ang_a.clone(), partner_a, 1));
                want.push(Factor::Trig(ang_b.clone(), partner_b, 1));
                want.sort();
                let ci = terms[i].coef;
                let Some(j) = terms.iter().position(|t| t.factors == want && (close(t.coef, ci) || close(t.coef, -ci)))
                else {
                    continue;
                };
                let same_sign = close(terms[j].coef, ci);
                // cc − ss = c(A+B), cc + ss = c(A−B); sc + cs = s(A+B), sc − cs = s(A−B)
                let (minus, is_sin) = match (sin_a, same_sign) {
                    (false, false) => (false, false),
                    (false, true) => (true, false),
                    (true, true) => (false, true),
                    (true, false) => (true, true),
                };
                let Some((angle, flipped)) = combine(ang_a, ang_b, minus) else { continue };
                let coef = if is_sin && flipped { -ci } else { ci };
                rest.push(Factor::Trig(angle, is_sin, 1));
                rest.sort();
                let (lo, hi) = if i < j { (i, j) } else { (j, i) };
                terms.remove(hi);
                terms.remove(lo);
                // a contraction may produce a term that is already there
                if let Some(t) = terms.iter_mut().find(|t| t.factors == rest) {
                    t.coef += coef;
                    if t.coef.abs() <= 1e-13 * coef.abs() {
                        terms.retain(|t| t.factors != rest);
                    }
                } else {
                    terms.push(Term { coef, factors: rest });
                }
                return true;
            }
        }
    }
    false
}

const SUB: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

const GREEK: &[(&str, &str, &str)] = &[
    ("alpha", "α", "\\alpha"),
    ("beta", "β", "\\beta"),
    ("gamma", "γ", "\\gamma"),
    ("delta", "δ", "\\delta"),
    ("epsilon", "ε", "\\varepsilon"),
    ("zeta", "ζ", "\\zeta"),
    ("eta", "η", "\\eta"),
    ("theta", "θ", "\\theta"),
    ("lambda", "λ", "\\lambda"),
    ("mu", "μ", "\\mu"),
    ("rho", "ρ", "\\rho"),
    ("sigma", "σ", "\\sigma"),
    ("tau", "τ", "\\tau"),
    ("phi", "φ", "\\varphi"),
    ("psi", "ψ", "\\psi"),
    ("omega", "ω", "\\omega"),
];

fn digits(s: &str, table: &[char; 10]) -> String {
    s.chars().map(|c| c.to_digit(10).map_or(c, |d| table[d as usize])).collect()
}

/// A symbol's name in a notation: `qd1` → `q̇₁`, `theta2` → `θ₂`, `l1` → `l₁`.
pub fn name(n: &str, notation: Notation) -> String {
    if notation == Notation::Ascii {
        return n.to_string();
    }
    let (stem, dot) = match joint_derivative(n) {
        Some(1) => ("q", 1),
        Some(2) => ("q", 2),
        _ => (n.trim_end_matches(|c: char| c.is_ascii_digit()), 0),
    };
    let index = &n[n.trim_end_matches(|c: char| c.is_ascii_digit()).len()..];
    let base = GREEK
        .iter()
        .find(|g| g.0 == stem)
        .map(|g| if notation == Notation::Latex { g.2.to_string() } else { g.1.to_string() })
        .unwrap_or_else(|| stem.to_string());
    match notation {
        Notation::Latex => {
            let base = match dot {
                1 => format!("\\dot{{{base}}}"),
                2 => format!("\\ddot{{{base}}}"),
                _ => base,
            };
            if index.is_empty() {
                base
            } else {
                format!("{base}_{{{index}}}")
            }
        }
        _ => {
            let marks = match dot {
                1 => "\u{307}",
                2 => "\u{308}",
                _ => "",
            };
            format!("{base}{marks}{}", digits(index, &SUB))
        }
    }
}

fn power(p: u32, notation: Notation) -> String {
    match (p, notation) {
        (1, _) => String::new(),
        (_, Notation::Unicode) => digits(&p.to_string(), &SUP),
        (_, Notation::Ascii) => format!("^{p}"),
        (_, Notation::Latex) => format!("^{{{p}}}"),
    }
}

/// A number in a notation: whole numbers and small fractions exactly, others to 12 significant digits.
pub fn number(x: f64, notation: Notation) -> String {
    let neg = x < 0.0;
    let a = x.abs();
    let body = if let Some((n, d)) = fraction(a) {
        if d == 1 {
            format!("{n}")
        } else if notation == Notation::Latex {
            format!("\\frac{{{n}}}{{{d}}}")
        } else {
            format!("{n}/{d}")
        }
    } else {
        let r: f64 = format!("{a:.11e}").parse().unwrap_or(a);
        format!("{r}")
    };
    if neg {
        format!("-{body}")
    } else {
        body
    }
}

/// `a` as n/d with d ≤ 12, when it is one to 1e-12 — except fifths, eighths and tenths, whose decimals are
/// short and are how lengths are written (0.4 stays 0.4; 1/2 and 1/3 read as fractions).
fn fraction(a: f64) -> Option<(u64, u64)> {
    if !a.is_finite() || a > 1e12 {
        return None;
    }
    [1u64, 2, 3, 4, 6, 7, 9, 11, 12].into_iter().find_map(|d| {
        let n = (a * d as f64).round();
        (((a * d as f64) - n).abs() <= 1e-12 * n.max(1.0)).then_some((n as u64, d))
    })
}

fn angle_text(a: &Angle, notation: Notation) -> (bool, String) {
    // the lecture's s₁₂ when every name is a one-digit joint variable and every sign is +
    let compact: Option<String> =
        a.0.iter().map(|(n, plus)| joint_index(&n.0).filter(|d| d.len() == 1 && *plus).map(str::to_string)).collect();
    if let Some(idx) = compact {
        return (true, idx);
    }
    let mut s = String::new();
    for (k, (n, plus)) in a.0.iter().enumerate() {
        let minus = if notation == Notation::Unicode { "−" } else { "-" };
        if k > 0 {
            s.push_str(&if *plus { " + ".to_string() } else { format!(" {minus} ") });
        } else if !plus {
            s.push_str(minus);
        }
        s.push_str(&name(&n.0, notation));
    }
    (false, s)
}

fn trig_text(angle: &Angle, sin: bool, p: u32, notation: Notation) -> String {
    let (compact, text) = angle_text(angle, notation);
    let f = if sin { "s" } else { "c" };
    if compact {
        return match notation {
            Notation::Unicode => format!("{f}{}{}", digits(&text, &SUB), power(p, notation)),
            Notation::Ascii => format!("{f}{text}{}", power(p, notation)),
            Notation::Latex => format!("{f}_{{{text}}}{}", power(p, notation)),
        };
    }
    let func = if sin { "sin" } else { "cos" };
    match notation {
        Notation::Latex if p > 1 => format!("\\{func}^{{{p}}}({text})"),
        Notation::Latex => format!("\\{func}({text})"),
        _ if p > 1 => format!("{func}({text}){}", power(p, notation)),
        _ => format!("{func}({text})"),
    }
}

fn scaled(k: f64, x: &str, notation: Notation) -> String {
    if k == 1.0 {
        return name(x, notation);
    }
    if k == -1.0 {
        let minus = if notation == Notation::Unicode { "−" } else { "-" };
        return format!("{minus}{}", name(x, notation));
    }
    let sep = if notation == Notation::Ascii { "*" } else { "" };
    let k = number(k, notation);
    let k = if notation == Notation::Unicode { k.replace('-', "−") } else { k };
    format!("{k}{sep}{}", name(x, notation))
}

fn other_text(a: &Atom, p: u32, notation: Notation) -> String {
    match a {
        Atom::Cos(x, k) | Atom::Sin(x, k) => {
            let func = if matches!(a, Atom::Sin(..)) { "sin" } else { "cos" };
            let arg = scaled(k.0, x, notation);
            match notation {
                Notation::Latex if p > 1 => format!("\\{func}^{{{p}}}({arg})"),
                Notation::Latex => format!("\\{func}({arg})"),
                _ => format!("{func}({arg}){}", power(p, notation)),
            }
        }
        Atom::Exp(x, k) => {
            let arg = scaled(k.0 * f64::from(p), x, notation);
            match notation {
                Notation::Unicode => format!("e^({arg})"),
                Notation::Ascii => format!("exp({arg})"),
                Notation::Latex => format!("e^{{{arg}}}"),
            }
        }
        Atom::Sym(x) => format!("{}{}", name(x, notation), power(p, notation)),
    }
}

fn factor_text(f: &Factor, notation: Notation) -> String {
    match f {
        Factor::Param(_, n, p) | Factor::Joint(_, n, p) => format!("{}{}", name(&n.0, notation), power(*p, notation)),
        Factor::Trig(a, sin, p) => trig_text(a, *sin, *p, notation),
        Factor::Other(a, p) => other_text(a, *p, notation),
    }
}

fn product_text(factors: &[Factor], notation: Notation) -> String {
    let sep = match notation {
        Notation::Unicode => "",
        Notation::Ascii => "*",
        Notation::Latex => " ",
    };
    let parts: Vec<String> = factors.iter().map(|f| factor_text(f, notation)).collect();
    if notation != Notation::Unicode {
        return parts.join(sep);
    }
    // juxtaposition where it is unambiguous: every factor one letter with marks and indices
    let short = |p: &str| {
        let mut c = p.chars();
        c.next().is_some_and(char::is_alphabetic)
            && c.all(|c| SUB.contains(&c) || SUP.contains(&c) || ('\u{300}'..='\u{36f}').contains(&c))
    };
    // `l₁c₁₂` and `c₁c₂s₃` juxtaposed, longer products with other factors spaced: `m₂ g l₁ c₁`
    let all_trig = factors.iter().all(|f| matches!(f, Factor::Trig(..)));
    let tight = parts.iter().all(|p| short(p)) && (parts.len() <= 2 || all_trig);
    parts.join(if tight { "" } else { " " })
}

/// One term without its sign: `2 l₁ c₁`.
fn term_text(coef: f64, factors: &[Factor], notation: Notation) -> String {
    let a = coef.abs();
    if factors.is_empty() {
        return number(a, notation);
    }
    let body = product_text(factors, notation);
    if close(a, 1.0) {
        return body;
    }
    let k = number(a, notation);
    match notation {
        Notation::Ascii => format!("{k}*{body}"),
        _ => format!("{k} {body}"),
    }
}

fn join_terms(parts: Vec<(bool, String)>, notation: Notation) -> String {
    if parts.is_empty() {
        return "0".into();
    }
    let minus = if notation == Notation::Unicode { "−" } else { "-" };
    let mut out = String::new();
    for (k, (neg, text)) in parts.into_iter().enumerate() {
        match (k, neg) {
            (0, true) => out.push_str(minus),
            (0, false) => {}
            (_, true) => out.push_str(&format!(" {minus} ")),
            (_, false) => out.push_str(" + "),
        }
        out.push_str(&text);
    }
    out
}

/// The expression in a notation.
pub fn to_string(e: &Expr, notation: Notation) -> String {
    let parts = display_terms(e).into_iter().map(|t| (t.coef < 0.0, term_text(t.coef, &t.factors, notation))).collect();
    join_terms(parts, notation)
}

/// The expression with its terms collected by the monomials in the given symbols (the joint accelerations and
/// velocities of an equation of motion): `(m₁ + m₂) l₁² q̈₁ + …`, accelerations first.
pub fn collected(e: &Expr, by: &dyn Fn(&str) -> bool, notation: Notation) -> String {
    let terms = display_terms(e);
    // group key: the factors in `by`
    let mut groups: Vec<(Vec<Factor>, Vec<Term>)> = Vec::new();
    for t in terms {
        let key: Vec<Factor> = t
            .factors
            .iter()
            .filter(|f| matches!(f, Factor::Joint(_, n, _) | Factor::Param(_, n, _) if by(&n.0)))
            .cloned()
            .collect();
        let rest: Vec<Factor> = t.factors.iter().filter(|f| !key.contains(f)).cloned().collect();
        let term = Term { coef: t.coef, factors: rest };
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(term),
            None => groups.push((key, vec![term])),
        }
    }
    // accelerations, then velocities, then the rest (gravity)
    // within an order, by the joint indices with their powers: q̇₁², q̇₁q̇₂, q̇₂²
    let rank = |key: &[Factor]| -> (u8, Vec<NameKey>) {
        let order = key.iter().map(|f| if let Factor::Joint(k, ..) = f { *k } else { 0 }).max();
        let names = key
            .iter()
            .flat_map(|f| match f {
                Factor::Joint(_, n, p) | Factor::Param(_, n, p) => vec![n.clone(); *p as usize],
                _ => Vec::new(),
            })
            .collect();
        (order.map_or(3, |o| 2 - o.min(2)), names)
    };
    groups.sort_by_key(|a| rank(&a.0));
    let mut parts = Vec::new();
    for (key, inner) in groups {
        if key.is_empty() {
            parts.extend(inner.iter().map(|t| (t.coef < 0.0, term_text(t.coef, &t.factors, notation))));
            continue;
        }
        let monomial = product_text(&key, notation);
        if inner.len() == 1 {
            let t = &inner[0];
            let mut all = t.factors.clone();
            all.extend(key.iter().cloned());
            parts.push((t.coef < 0.0, term_text(t.coef, &all, notation)));
            continue;
        }
        // a common sign outside the bracket when every inner term is negative
        let neg = inner.iter().all(|t| t.coef < 0.0);
        let inside: Vec<(bool, String)> =
            inner.iter().map(|t| ((t.coef < 0.0) != neg, term_text(t.coef, &t.factors, notation))).collect();
        let (open, close) = if notation == Notation::Latex { ("\\left(", "\\right)") } else { ("(", ")") };
        let sep = if notation == Notation::Ascii { "*" } else { " " };
        parts.push((neg, format!("{open}{}{close}{sep}{monomial}", join_terms(inside, notation))));
    }
    join_terms(parts, notation)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(i: usize) -> Expr {
        Expr::sym(&format!("q{i}"))
    }

    #[test]
    fn planar_positions_read_as_on_the_slide() {
        let x = Expr::sym("l1")
            .mul(&q(1).cos().unwrap())
            .add(&Expr::sym("l2").mul(&q(1).add(&q(2)).cos().unwrap()))
            .add(&Expr::sym("l3").mul(&q(1).add(&q(2)).add(&q(3)).cos().unwrap()));
        assert_eq!(to_string(&x, Notation::Ascii), "l1*c1 + l2*c12 + l3*c123");
        assert_eq!(to_string(&x, Notation::Unicode), "l₁c₁ + l₂c₁₂ + l₃c₁₂₃");
        assert_eq!(to_string(&x, Notation::Latex), "l_{1} c_{1} + l_{2} c_{12} + l_{3} c_{123}");
        let s = q(1).sub(&q(2)).sin().unwrap().scale(-0.5);
        assert_eq!(to_string(&s, Notation::Ascii), "-1/2*sin(q1 - q2)");
    }

    #[test]
    fn names_numbers_and_powers() {
        assert_eq!(name("qd1", Notation::Unicode), "q̇₁");
        assert_eq!(name("qdd12", Notation::Latex), "\\ddot{q}_{12}");
        assert_eq!(name("theta", Notation::Unicode), "θ");
        assert_eq!(number(0.1 + 0.2, Notation::Ascii), "0.3");
        assert_eq!(number(1.0 / 3.0, Notation::Unicode), "1/3");
        assert_eq!(number(0.4318, Notation::Ascii), "0.4318");
        assert_eq!(number(-2.0 / 3.0, Notation::Latex), "-\\frac{2}{3}");
        let e = Expr::sym("lc1").powi(2).mul(&Expr::sym("qd1").powi(2)).scale(0.5);
        assert_eq!(to_string(&e, Notation::Unicode), "1/2 lc₁² q̇₁²");
        let t = Expr::sym("t");
        let f = t.scale(-2.0).exp().unwrap().mul(&t.scale(3.0).sin().unwrap());
        assert_eq!(to_string(&f, Notation::Ascii), "sin(3*t)*exp(-2*t)");
        assert_eq!(to_string(&Expr::zero(), Notation::Ascii), "0");
    }

    #[test]
    fn collecting_by_accelerations_and_velocities() {
        let qdd1 = Expr::sym("qdd1");
        let e =
            Expr::sym("m1").mul(&qdd1).add(&Expr::sym("m2").mul(&qdd1)).add(&Expr::sym("g").mul(&q(1).cos().unwrap()));
        let s = collected(&e, &|n| n.starts_with("qd"), Notation::Ascii);
        assert_eq!(s, "(m1 + m2)*qdd1 + g*c1");
    }
}
