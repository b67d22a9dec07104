//! The Laplace transform of the lecture's table, both ways: constants, tⁿ, e^(at), sin(ωt), cos(ωt), their
//! products and sums (`laplace`); and a rational G(s) back to time by partial fractions (`ilaplace`).
//!
//! Every term of an expression in t is c·tⁿ·e^(at)·(products of sin and cos of multiples of t). Products of sines
//! and cosines are first turned into sums (product-to-sum), so each term is c·tⁿ·e^(at)·cos(ωt) or ·sin(ωt), and
//! L{tⁿ e^((a+iω)t)} = n!/(s − a − iω)^(n+1) gives both parts at once: n!·Re p(s)/D(s) and n!·Im p(s)/D(s) with
//! p = (s − a + iω)^(n+1) and D = ((s − a)² + ω²)^(n+1).

use super::expr::{Atom, Expr, Name};
use crate::control::tf::{factorial, poly_eval, poly_mul, roots, Tf, C64};

/// Why a transform has no result.
#[derive(Clone, Debug, PartialEq)]
pub enum LaplaceError {
    /// A symbol other than the time variable: its value is needed.
    Symbol(Name),
    /// A biproper G has an impulse D·δ(t) that an expression cannot hold.
    Impulse(f64),
    /// More zeros than poles.
    Improper,
    /// A power of t above 50, or coefficients that overflow: far outside the table.
    TooLarge,
}

/// The largest power of t `laplace` takes: n!/s^(n+1) overflows soon after.
const MAX_POWER: u32 = 50;

/// sin or cos of ω·t, or 1.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Wave {
    One,
    Cos(f64),
    Sin(f64),
}

/// (coefficient, wave) terms of a product of waves, by product-to-sum.
fn times(terms: Vec<(f64, Wave)>, w: Wave) -> Vec<(f64, Wave)> {
    let mut out = Vec::new();
    for (c, v) in terms {
        match (v, w) {
            (Wave::One, x) | (x, Wave::One) => out.push((c, x)),
            // cos a cos b = ½[cos(a−b) + cos(a+b)]
            (Wave::Cos(a), Wave::Cos(b)) => out.extend([(c / 2.0, Wave::Cos(a - b)), (c / 2.0, Wave::Cos(a + b))]),
            // sin a sin b = ½[cos(a−b) − cos(a+b)]
            (Wave::Sin(a), Wave::Sin(b)) => out.extend([(c / 2.0, Wave::Cos(a - b)), (-c / 2.0, Wave::Cos(a + b))]),
            // sin a cos b = ½[sin(a+b) + sin(a−b)]
            (Wave::Sin(a), Wave::Cos(b)) | (Wave::Cos(b), Wave::Sin(a)) => {
                out.extend([(c / 2.0, Wave::Sin(a + b)), (c / 2.0, Wave::Sin(a - b))])
            }
        }
    }
    // cos(−x) = cos x, sin(−x) = −sin x, cos 0 = 1, sin 0 = 0
    out.into_iter()
        .filter_map(|(c, v)| match v {
            Wave::Cos(0.0) => Some((c, Wave::One)),
            Wave::Sin(0.0) => None,
            Wave::Cos(a) => Some((c, Wave::Cos(a.abs()))),
            Wave::Sin(a) if a < 0.0 => Some((-c, Wave::Sin(-a))),
            other => Some((c, other)),
        })
        .collect()
}

/// (s − a + iω)^k as complex coefficients, ascending.
fn shifted_power(a: f64, w: f64, k: usize) -> Vec<C64> {
    let mut p = vec![C64::new(1.0, 0.0)];
    for _ in 0..k {
        let mut next = vec![C64::new(0.0, 0.0); p.len() + 1];
        for (i, c) in p.iter().enumerate() {
            next[i + 1] += c;
            next[i] += c * C64::new(-a, w);
        }
        p = next;
    }
    p
}

/// L{c·tⁿ·e^(at)·wave} as a transfer function.
fn term(c: f64, n: u32, a: f64, wave: Wave) -> Result<Tf, LaplaceError> {
    if n > MAX_POWER {
        return Err(LaplaceError::TooLarge);
    }
    let fact = factorial(n as usize);
    let k = n as usize + 1;
    let (w, part): (f64, fn(&C64) -> f64) = match wave {
        Wave::One => (0.0, |z| z.re),
        Wave::Cos(w) => (w, |z| z.re),
        Wave::Sin(w) => (w, |z| z.im),
    };
    if w == 0.0 {
        // c·n!/(s − a)^(n+1)
        let den: Vec<f64> = shifted_power(a, 0.0, k).iter().map(|z| z.re).collect();
        return Tf::new(vec![c * fact], den).map_err(|_| LaplaceError::TooLarge);
    }
    let num: Vec<f64> = shifted_power(a, w, k).iter().map(|z| c * fact * part(z)).collect();
    let quad = [a * a + w * w, -2.0 * a, 1.0];
    let den = (0..k).fold(vec![1.0], |d, _| poly_mul(&d, &quad));
    // a coefficient that overflowed (huge rates or frequencies) makes the transform meaningless
    Tf::new(num, den).map_err(|_| LaplaceError::TooLarge)
}

/// L{f(t)}: `f` may hold the time variable only.
pub fn laplace(f: &Expr, t: &str) -> Result<Tf, LaplaceError> {
    let mut sum: Option<Tf> = None;
    for (m, c) in f.terms() {
        let (mut n, mut a) = (0u32, 0.0);
        let mut waves = vec![(c, Wave::One)];
        for (atom, p) in m {
            if &**atom.name() != t {
                return Err(LaplaceError::Symbol(atom.name().clone()));
            }
            match atom {
                Atom::Sym(_) => n += p,
                Atom::Exp(_, k) => a += k.0 * f64::from(*p),
                Atom::Cos(_, k) => {
                    for _ in 0..*p {
                        waves = times(waves, Wave::Cos(k.0));
                    }
                }
                Atom::Sin(_, k) => {
                    for _ in 0..*p {
                        waves = times(waves, Wave::Sin(k.0));
                    }
                }
            }
        }
        for (c, w) in waves {
            let g = term(c, n, a, w)?;
            sum = Some(match sum {
                None => g,
                Some(s) => s.add(&g),
            });
        }
    }
    Ok(sum.unwrap_or_else(|| Tf::gain(0.0)))
}

/// Complex polynomial helpers (ascending coefficients).
fn cpoly(p: &[f64]) -> Vec<C64> {
    p.iter().map(|c| C64::new(*c, 0.0)).collect()
}

fn cmul(p: &[C64], q: &[C64]) -> Vec<C64> {
    let mut out = vec![C64::new(0.0, 0.0); p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
    out
}

/// The Taylor coefficients of p around x₀: p(x₀ + x) = Σ cⱼ xʲ.
fn taylor(p: &[C64], x0: C64) -> Vec<C64> {
    let mut c = p.to_vec();
    let n = c.len();
    // repeated synthetic division by (x − x₀)
    for k in 0..n {
        for j in (k..n - 1).rev() {
            let v = c[j + 1] * x0;
            c[j] += v;
        }
    }
    c
}

/// f⁻¹: the time function of a strictly proper G, by partial fractions over its poles (repeated poles
/// grouped), complex pairs as e^(at)(A cos ωt + B sin ωt).
pub fn ilaplace(g: &Tf, t: &str) -> Result<Expr, LaplaceError> {
    if g.relative_degree() < 0 {
        return Err(LaplaceError::Improper);
    }
    if g.relative_degree() == 0 && g.num.iter().any(|c| *c != 0.0) {
        return Err(LaplaceError::Impulse(*g.num.last().unwrap_or(&0.0)));
    }
    // distinct poles and multiplicities
    let all = roots(&g.den);
    let scale = all.iter().fold(1.0f64, |m, p| m.max(p.norm()));
    // eigenvalues split an m-fold root into m within ~ε^(1/m): group those
    let mut poles: Vec<(C64, usize)> = Vec::new();
    for p in all {
        match poles.iter_mut().find(|(q, _)| (q - p).norm() <= 1e-4 * scale) {
            Some((q, m)) => {
                *q = (*q * (*m as f64) + p) / (*m as f64 + 1.0);
                *m += 1;
            }
            None => poles.push((p, 1)),
        }
    }
    // an m-fold root is a simple root of D^(m−1): polish it there, where Newton converges fast
    for (p, m) in &mut poles {
        if *m > 1 {
            let mut d: Vec<f64> = g.den.clone();
            for _ in 0..*m - 1 {
                d = (1..d.len()).map(|k| d[k] * k as f64).collect();
            }
            let dd: Vec<f64> = (1..d.len()).map(|k| d[k] * k as f64).collect();
            for _ in 0..20 {
                let step = poly_eval(&d, *p) / poly_eval(&dd, *p);
                if !step.norm().is_finite() {
                    break;
                }
                *p -= step;
                if step.norm() <= 1e-16 * scale {
                    break;
                }
            }
            if p.im.abs() <= 1e-8 * scale {
                p.im = 0.0;
            }
        }
    }
    let num = cpoly(&g.num);
    let time = Expr::sym(t);
    let mut out = Expr::zero();
    for (i, &(p, m)) in poles.iter().enumerate() {
        if p.im < 0.0 {
            continue; // its conjugate carries the pair
        }
        // h(s) = N(s) / Π over the other poles (s − q)^m_q, expanded around p
        let mut rest = vec![C64::new(1.0, 0.0)];
        for (j, &(q, mq)) in poles.iter().enumerate() {
            if j != i {
                for _ in 0..mq {
                    rest = cmul(&rest, &[-q, C64::new(1.0, 0.0)]);
                }
            }
        }
        let (nt, dt) = (taylor(&num, p), taylor(&rest, p));
        // power series h = nt / dt up to order m − 1
        let mut h: Vec<C64> = Vec::with_capacity(m);
        for j in 0..m {
            let mut v = nt.get(j).copied().unwrap_or_default();
            for (k, hk) in h.iter().enumerate() {
                v -= hk * dt.get(j - k).copied().unwrap_or_default();
            }
            h.push(v / dt[0]);
        }
        for k in 1..=m {
            // r/(s − p)^k ↔ r tᵏ⁻¹/(k−1)! e^(pt)
            let r = h[m - k];
            let fact = factorial(k - 1);
            let tk = time.powi(k as u32 - 1).scale(1.0 / fact);
            let decay = if p.re == 0.0 { Expr::num(1.0) } else { time.scale(p.re).exp().expect("linear in t") };
            let clean = |x: f64| if x.abs() <= 1e-12 * r.norm().max(1e-300) { 0.0 } else { x };
            let part = if p.im == 0.0 {
                Expr::num(clean(r.re))
            } else {
                // r e^(pt) + r̄ e^(p̄t) = 2 e^(at) (Re r cos ωt − Im r sin ωt)
                let w = time.scale(p.im);
                let cos = w.cos().expect("linear in t");
                let sin = w.sin().expect("linear in t");
                cos.scale(2.0 * clean(r.re)).sub(&sin.scale(2.0 * clean(r.im)))
            };
            out = out.add(&tk.mul(&decay).mul(&part));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::tf::ResponseKind;

    fn t() -> Expr {
        Expr::sym("t")
    }

    #[test]
    fn the_lecture_table() {
        let s = Tf::s();
        let one = Tf::gain(1.0);
        assert_eq!(laplace(&Expr::num(3.0), "t").unwrap(), Tf::gain(3.0).div(&s).unwrap());
        assert_eq!(laplace(&t(), "t").unwrap(), one.div(&s.mul(&s)).unwrap());
        assert_eq!(laplace(&t().powi(2), "t").unwrap(), Tf::gain(2.0).div(&s.powi(3).unwrap()).unwrap());
        let e = t().scale(-3.0).exp().unwrap();
        assert_eq!(laplace(&e, "t").unwrap(), one.div(&s.add(&Tf::gain(3.0))).unwrap());
        let sin2 = t().scale(2.0).sin().unwrap();
        assert_eq!(laplace(&sin2, "t").unwrap(), Tf::new(vec![2.0], vec![4.0, 0.0, 1.0]).unwrap());
        let cos2 = t().scale(2.0).cos().unwrap();
        assert_eq!(laplace(&cos2, "t").unwrap(), Tf::new(vec![0.0, 1.0], vec![4.0, 0.0, 1.0]).unwrap());
        // sin² t = (1 − cos 2t)/2 ↔ 2/(s(s² + 4))
        let sq = t().sin().unwrap().powi(2);
        assert_eq!(laplace(&sq, "t").unwrap(), Tf::new(vec![2.0], vec![0.0, 4.0, 0.0, 1.0]).unwrap());
        assert_eq!(laplace(&Expr::sym("a"), "t"), Err(LaplaceError::Symbol("a".into())));
        assert_eq!(laplace(&t().powi(51), "t"), Err(LaplaceError::TooLarge));
        assert_eq!(laplace(&t().scale(1e10).exp().unwrap().mul(&t().powi(40)), "t"), Err(LaplaceError::TooLarge));
    }

    #[test]
    fn partial_fractions_invert_the_table_and_match_the_impulse_response() {
        let cases = [
            Tf::new(vec![1.0], vec![2.0, 3.0, 1.0]).unwrap(),      // e^−t − e^−2t
            Tf::new(vec![1.0], vec![1.0, 2.0, 1.0]).unwrap(),      // t e^−t
            Tf::new(vec![3.0, 1.0], vec![5.0, 2.0, 1.0]).unwrap(), // e^−t (cos 2t + sin 2t)
            Tf::new(vec![1.0, 0.5], vec![0.0, 8.0, 6.0, 4.0, 1.0]).unwrap(), // with a pole at 0 and a pair
            Tf::new(vec![2.0], vec![1.0, 3.0, 3.0, 1.0]).unwrap(), // a triple pole
        ];
        for g in &cases {
            let f = ilaplace(g, "t").unwrap();
            let imp = g.response(ResponseKind::Impulse, 1.0).unwrap();
            for x in [0.1, 0.7, 2.0, 5.0] {
                let v = f.eval(&|_| Some(x)).unwrap();
                assert!((v - imp.eval(x).0).abs() < 1e-9, "{g:?} at {x}: {v} vs {}", imp.eval(x).0);
            }
            let back = laplace(&f, "t").unwrap();
            for w in [0.3, 1.0, 4.0] {
                let z = C64::new(0.2, w);
                assert!((back.eval(z) - g.eval(z)).norm() < 1e-8 * g.eval(z).norm().max(1.0), "{g:?}");
            }
        }
        let e = ilaplace(&cases[0], "t").unwrap();
        assert_eq!(e, t().scale(-1.0).exp().unwrap().sub(&t().scale(-2.0).exp().unwrap()));
        assert_eq!(ilaplace(&Tf::new(vec![1.0, 1.0], vec![2.0, 1.0]).unwrap(), "t"), Err(LaplaceError::Impulse(1.0)));
    }
}
