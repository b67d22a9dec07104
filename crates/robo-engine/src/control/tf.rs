//! Transfer functions G(s) = N(s)/D(s) of single-input single-output systems (lecture chapter 5): the
//! elementary elements, the block-diagram rules, poles, zeros, stability, DC gain, and exact step and impulse
//! responses.
//!
//! Polynomials are real coefficient vectors in ascending powers (`[a₀, a₁, …]` is a₀ + a₁s + …). Roots are the
//! eigenvalues of the companion matrix. A product or sum that creates a common root of numerator and
//! denominator cancels it (to 1e-7 relative), so G·(1/G) is 1 and feedback loops keep their true order.
//!
//! Responses are exact, not integrated: in the controllable canonical form ẋ = Ax + Bu, y = Cx + Du, the step
//! response is y(t) = C·∫₀ᵗ e^{Aτ}dτ·B + D, read off one matrix exponential of the block matrix [[A, B], [0, 0]]·t,
//! and the impulse response is C·e^{At}·B.

use nalgebra::{Complex, DMatrix};

/// A complex number.
pub type C64 = Complex<f64>;

/// Why a transfer function cannot be built or used.
#[derive(Clone, Debug, PartialEq)]
pub enum TfError {
    /// The denominator is the zero polynomial.
    ZeroDenominator,
    /// A coefficient is not finite.
    NotFinite,
    /// More zeros than poles: the response of an improper system has impulses in it.
    Improper,
    /// The DC gain of a system with a pole at s = 0 is infinite.
    Integrating,
    /// The closed loop is unstable, so there is no steady state.
    Unstable,
}

/// A polynomial's coefficients without the highest zero ones (relative to the largest coefficient).
fn trim(mut p: Vec<f64>) -> Vec<f64> {
    let scale = p.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    if !scale.is_finite() {
        // an overflowed coefficient: keep everything, so the caller sees it and reports it
        return p;
    }
    while p.len() > 1 && p.last().is_some_and(|c| c.abs() <= 1e-14 * scale) {
        p.pop();
    }
    if p.is_empty() {
        p.push(0.0);
    }
    p
}

/// k! as a float (exact up to 22!).
pub fn factorial(k: usize) -> f64 {
    (1..=k).fold(1.0, |f, x| f * x as f64)
}

/// p + q.
pub fn poly_add(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len().max(q.len())];
    for (i, c) in p.iter().enumerate() {
        out[i] += c;
    }
    for (i, c) in q.iter().enumerate() {
        out[i] += c;
    }
    trim(out)
}

/// p · q.
pub fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
    trim(out)
}

/// p / q: the quotient and the remainder (q's highest coefficient nonzero).
pub fn poly_divrem(p: &[f64], q: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let q = trim(q.to_vec());
    let (dp, dq) = (p.len() - 1, q.len() - 1);
    if dp < dq {
        return (vec![0.0], p.to_vec());
    }
    let mut r = p.to_vec();
    let mut quot = vec![0.0; dp - dq + 1];
    for k in (0..=dp - dq).rev() {
        let c = r[k + dq] / q[dq];
        quot[k] = c;
        for (j, qj) in q.iter().enumerate() {
            r[k + j] -= c * qj;
        }
    }
    r.truncate(dq.max(1));
    (trim(quot), trim(r))
}

/// p(s) at a complex s (Horner).
pub fn poly_eval(p: &[f64], s: C64) -> C64 {
    p.iter().rev().fold(C64::new(0.0, 0.0), |acc, c| acc * s + c)
}

/// The degree of a trimmed polynomial (0 for constants, the zero polynomial included).
fn degree(p: &[f64]) -> usize {
    p.len() - 1
}

/// The roots of p, from the eigenvalues of its companion matrix, polished by Newton's method; conjugate pairs
/// exactly conjugate and real roots exactly real. Sorted by real part, then imaginary part.
pub fn roots(p: &[f64]) -> Vec<C64> {
    let p = trim(p.to_vec());
    let n = degree(&p);
    // roots at s = 0 first: they make the companion matrix's last column zero
    let zeros = p.iter().take_while(|c| **c == 0.0).count().min(n);
    let q: Vec<f64> = p[zeros..].to_vec();
    let m = degree(&q);
    let mut out: Vec<C64> = vec![C64::new(0.0, 0.0); zeros];
    if m > 0 {
        let lead = q[m];
        let comp = DMatrix::from_fn(m, m, |i, j| {
            if i == 0 {
                -q[m - 1 - j] / lead
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        let dp: Vec<f64> = (1..q.len()).map(|k| q[k] * k as f64).collect();
        // coefficients too far apart to divide (or a Schur iteration that does not converge) give NaN roots,
        // which every caller reports as not finite, never a hang
        let schur = comp
            .iter()
            .all(|x| x.is_finite())
            .then(|| nalgebra::linalg::Schur::try_new(comp, f64::EPSILON, 1000 * m.max(10)))
            .flatten();
        let Some(schur) = schur else {
            out.extend(std::iter::repeat_n(C64::new(f64::NAN, f64::NAN), m));
            return out;
        };
        for z in schur.complex_eigenvalues().iter() {
            // a few Newton steps: eigenvalue solvers leave ~1e-12 errors on clustered roots
            let mut r = *z;
            for _ in 0..3 {
                let f = poly_eval(&q, r);
                let d = poly_eval(&dp, r);
                if d.norm() == 0.0 {
                    break;
                }
                let next = r - f / d;
                if poly_eval(&q, next).norm() < f.norm() {
                    r = next;
                } else {
                    break;
                }
            }
            out.push(r);
        }
    }
    // real roots exactly real; pairs exactly conjugate
    let scale = out.iter().fold(1.0f64, |m, r| m.max(r.norm()));
    for r in &mut out {
        if r.im.abs() <= 1e-10 * scale {
            r.im = 0.0;
        }
    }
    // by real part (equal within rounding), then imaginary part
    let key = |r: &C64| ((r.re / (1e-9 * scale)).round(), r.im);
    out.sort_by(|a, b| key(a).0.total_cmp(&key(b).0).then(key(a).1.total_cmp(&key(b).1)));
    let mut k = 0;
    while k + 1 < out.len() {
        if out[k].im < 0.0 && (out[k] - out[k + 1].conj()).norm() <= 1e-8 * scale {
            let re = 0.5 * (out[k].re + out[k + 1].re);
            let im = 0.5 * (out[k + 1].im - out[k].im);
            out[k] = C64::new(re, -im);
            out[k + 1] = C64::new(re, im);
            k += 2;
        } else {
            k += 1;
        }
    }
    out
}

/// A transfer function N(s)/D(s), the denominator monic.
#[derive(Clone, Debug, PartialEq)]
pub struct Tf {
    /// N, ascending powers.
    pub num: Vec<f64>,
    /// D, ascending powers, highest coefficient 1.
    pub den: Vec<f64>,
}

impl Tf {
    /// N/D from coefficients in ascending powers.
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Result<Tf, TfError> {
        if num.iter().chain(&den).any(|c| !c.is_finite()) {
            return Err(TfError::NotFinite);
        }
        let den = trim(den);
        let lead = *den.last().unwrap_or(&0.0);
        if lead == 0.0 {
            return Err(TfError::ZeroDenominator);
        }
        let num = trim(num.iter().map(|c| c / lead).collect());
        let den = den.iter().map(|c| c / lead).collect();
        Ok(Tf { num, den })
    }

    /// A static gain k.
    pub fn gain(k: f64) -> Tf {
        Tf { num: vec![k], den: vec![1.0] }
    }

    /// s.
    pub fn s() -> Tf {
        Tf { num: vec![0.0, 1.0], den: vec![1.0] }
    }

    /// Whether every coefficient is finite (products of huge ones can overflow).
    pub fn is_finite(&self) -> bool {
        self.num.iter().chain(&self.den).all(|c| c.is_finite())
    }

    /// The number when G is a static gain.
    pub fn as_gain(&self) -> Option<f64> {
        (self.den.len() == 1 && self.num.len() == 1).then(|| self.num[0] / self.den[0])
    }

    /// Cancels the roots that numerator and denominator share, dividing both by the common factors (a complex
    /// pair as one quadratic), which keeps the other coefficients as accurate as they were.
    fn cancel(self) -> Tf {
        if degree(&self.num) == 0 || degree(&self.den) == 0 || self.num.iter().all(|c| *c == 0.0) {
            return self;
        }
        let (z, mut p) = (roots(&self.num), roots(&self.den));
        let mut factors: Vec<Vec<f64>> = Vec::new();
        for zi in z.iter().filter(|zi| zi.im >= 0.0) {
            let tol = 1e-7 * zi.norm().max(1.0);
            if let Some(j) = p.iter().position(|x| (x - zi).norm() <= tol) {
                let pj = p.remove(j);
                if zi.im == 0.0 {
                    factors.push(vec![-0.5 * (zi.re + pj.re), 1.0]);
                } else {
                    if let Some(k) = p.iter().position(|x| (x - zi.conj()).norm() <= tol) {
                        p.remove(k);
                    }
                    let (re, n2) = (0.5 * (zi.re + pj.re), 0.5 * (zi.norm_sqr() + pj.norm_sqr()));
                    factors.push(vec![n2, -2.0 * re, 1.0]);
                }
            }
        }
        if factors.is_empty() {
            return self;
        }
        let (mut num, mut den) = (self.num, self.den);
        for f in &factors {
            num = poly_divrem(&num, f).0;
            den = poly_divrem(&den, f).0;
        }
        Tf { num: trim(num), den: trim(den) }
    }

    /// G + H (parallel connection).
    pub fn add(&self, h: &Tf) -> Tf {
        if self.den == h.den {
            return Tf { num: poly_add(&self.num, &h.num), den: self.den.clone() }.cancel();
        }
        // when one denominator divides the other, it is the common denominator
        for (a, b) in [(self, h), (h, self)] {
            if degree(&a.den) >= degree(&b.den) {
                let (q, r) = poly_divrem(&a.den, &b.den);
                if r.iter().all(|c| c.abs() <= 1e-12 * a.den.iter().fold(1.0f64, |m, x| m.max(x.abs()))) {
                    let num = poly_add(&a.num, &poly_mul(&b.num, &q));
                    return Tf { num, den: a.den.clone() }.cancel();
                }
            }
        }
        let num = poly_add(&poly_mul(&self.num, &h.den), &poly_mul(&h.num, &self.den));
        Tf { num, den: poly_mul(&self.den, &h.den) }.cancel()
    }

    /// −G.
    pub fn neg(&self) -> Tf {
        Tf { num: self.num.iter().map(|c| -c).collect(), den: self.den.clone() }
    }

    /// G · H (series connection).
    pub fn mul(&self, h: &Tf) -> Tf {
        Tf { num: poly_mul(&self.num, &h.num), den: poly_mul(&self.den, &h.den) }.cancel()
    }

    /// G / H.
    pub fn div(&self, h: &Tf) -> Result<Tf, TfError> {
        Tf::new(poly_mul(&self.num, &h.den), poly_mul(&self.den, &h.num)).map(Tf::cancel)
    }

    /// Gⁿ for a whole n (negative: 1/G⁻ⁿ).
    pub fn powi(&self, n: i32) -> Result<Tf, TfError> {
        let mut out = Tf::gain(1.0);
        for _ in 0..n.unsigned_abs() {
            out = out.mul(self);
        }
        if n < 0 {
            Tf::gain(1.0).div(&out)
        } else {
            Ok(out)
        }
    }

    /// The closed loop G / (1 + G·H) of negative feedback through H.
    pub fn feedback(&self, h: &Tf) -> Result<Tf, TfError> {
        let num = poly_mul(&self.num, &h.den);
        let den = poly_add(&poly_mul(&self.den, &h.den), &poly_mul(&self.num, &h.num));
        Tf::new(num, den).map(Tf::cancel)
    }

    /// G(s) at a complex s.
    pub fn eval(&self, s: C64) -> C64 {
        poly_eval(&self.num, s) / poly_eval(&self.den, s)
    }

    /// The poles: roots of D.
    pub fn poles(&self) -> Vec<C64> {
        roots(&self.den)
    }

    /// The zeros: roots of N (none for a zero numerator).
    pub fn zeros(&self) -> Vec<C64> {
        if self.num.iter().all(|c| *c == 0.0) {
            return Vec::new();
        }
        roots(&self.num)
    }

    /// The number of poles minus zeros.
    pub fn relative_degree(&self) -> i64 {
        degree(&self.den) as i64 - degree(&self.num) as i64
    }

    /// G(0).
    pub fn dcgain(&self) -> Result<f64, TfError> {
        if self.den[0] == 0.0 {
            return if self.num[0] == 0.0 { Ok(self.cancel_origin().dcgain()?) } else { Err(TfError::Integrating) };
        }
        Ok(self.num[0] / self.den[0])
    }

    fn cancel_origin(&self) -> Tf {
        let k =
            self.num.iter().take_while(|c| **c == 0.0).count().min(self.den.iter().take_while(|c| **c == 0.0).count());
        Tf { num: self.num[k..].to_vec(), den: self.den[k..].to_vec() }
    }

    /// Stable (every pole strictly in the left half-plane), and the pole that decides it: the one with the
    /// largest real part.
    pub fn stability(&self) -> Stability {
        let poles = self.poles();
        let Some(worst) = poles.iter().copied().max_by(|a, b| a.re.total_cmp(&b.re)) else {
            return Stability::Static;
        };
        let scale = poles.iter().fold(1.0f64, |m, p| m.max(p.norm()));
        if worst.re.abs() <= 1e-12 * scale {
            Stability::Marginal(worst)
        } else if worst.re < 0.0 {
            Stability::Stable(worst)
        } else {
            Stability::Unstable(worst)
        }
    }

    /// The steady-state error of the unity negative-feedback loop around this open loop for a unit step
    /// (order 0), ramp (1) or parabola (2): 1/(1 + Kp), 1/Kv, 1/Ka; `f64::INFINITY` when the loop cannot follow.
    pub fn steady_state_error(&self, order: usize) -> Result<f64, TfError> {
        let closed = self.feedback(&Tf::gain(1.0))?;
        if !matches!(closed.stability(), Stability::Stable(_) | Stability::Static) {
            return Err(TfError::Unstable);
        }
        // sᵏ·L(s) at s → 0: count the integrators (poles at 0)
        let (dz, nz) =
            (self.den.iter().take_while(|c| **c == 0.0).count(), self.num.iter().take_while(|c| **c == 0.0).count());
        let integrators = dz as i64 - nz as i64;
        let k = order as i64;
        if integrators > k {
            return Ok(0.0);
        }
        if integrators < k {
            return Ok(f64::INFINITY);
        }
        let limit = self.num[nz] / self.den[dz];
        Ok(if k == 0 { 1.0 / (1.0 + limit) } else { 1.0 / limit })
    }

    /// e^{−Ts} by the Padé approximation of the given order (an error when the coefficients overflow).
    pub fn pade(t: f64, order: usize) -> Result<Tf, TfError> {
        let n = order;
        let c: Vec<f64> = (0..=n)
            .map(|k| factorial(2 * n - k) * factorial(n) / (factorial(2 * n) * factorial(k) * factorial(n - k)))
            .collect();
        let num: Vec<f64> = (0..=n).map(|k| c[k] * (-t).powi(k as i32)).collect();
        let den: Vec<f64> = (0..=n).map(|k| c[k] * t.powi(k as i32)).collect();
        Tf::new(num, den)
    }

    /// The step (or impulse) response, exact at any time.
    pub fn response(&self, kind: ResponseKind, duration: f64) -> Result<Response, TfError> {
        if self.relative_degree() < 0
            || (kind == ResponseKind::Impulse && self.relative_degree() == 0 && self.num.iter().any(|c| *c != 0.0))
        {
            return Err(TfError::Improper);
        }
        let n = degree(&self.den);
        // the biproper part D and the strictly proper rest
        let d = if self.num.len() == self.den.len() { self.num[n] } else { 0.0 };
        let c: Vec<f64> = (0..n).map(|i| self.num.get(i).copied().unwrap_or(0.0) - d * self.den[i]).collect();
        // ẋ = A x + B u in the controllable canonical form: x = [z, ż, …], B = e_n
        let a = DMatrix::from_fn(n, n, |i, j| {
            if i + 1 == j {
                1.0
            } else if i + 1 == n {
                -self.den[j]
            } else {
                0.0
            }
        });
        Ok(Response { a, c, d, kind, duration })
    }
}

/// The step or impulse response.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResponseKind {
    /// To a unit step at t = 0.
    Step,
    /// To a unit impulse at t = 0 (the derivative of the step response).
    Impulse,
}

/// Stable, marginally stable or unstable, with the deciding pole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stability {
    /// No poles (a static gain).
    Static,
    /// Every pole has a negative real part; the slowest.
    Stable(C64),
    /// The rightmost pole lies on the imaginary axis.
    Marginal(C64),
    /// A pole in the right half-plane.
    Unstable(C64),
}

/// A response, evaluated exactly by matrix exponentials.
#[derive(Clone, Debug)]
pub struct Response {
    a: DMatrix<f64>,
    c: Vec<f64>,
    d: f64,
    /// Step or impulse.
    pub kind: ResponseKind,
    /// How long it is sampled and drawn (s).
    pub duration: f64,
}

impl Response {
    /// The state x(t) after a unit step (x(0) = 0): ∫₀ᵗ e^{Aτ}dτ·B, and for an impulse e^{At}·B.
    fn state(&self, t: f64) -> Vec<f64> {
        let n = self.a.nrows();
        if n == 0 {
            return Vec::new();
        }
        match self.kind {
            ResponseKind::Step => {
                let mut m = DMatrix::zeros(n + 1, n + 1);
                m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * t));
                m[(n - 1, n)] = t;
                let e = m.exp();
                (0..n).map(|i| e[(i, n)]).collect()
            }
            ResponseKind::Impulse => {
                let e = (&self.a * t).exp();
                (0..n).map(|i| e[(i, n - 1)]).collect()
            }
        }
    }

    /// y(t), ẏ(t), ÿ(t) for t ≥ 0 (0 before the input starts). At t = 0 an impulse response is its limit from the
    /// right.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let n = self.a.nrows();
        let x = self.state(t);
        let u = if self.kind == ResponseKind::Step { 1.0 } else { 0.0 };
        // ẋ = A x + B u, ẍ = A ẋ (u constant for t > 0)
        let mut xd: Vec<f64> = (0..n).map(|i| (0..n).map(|j| self.a[(i, j)] * x[j]).sum()).collect();
        if n > 0 {
            xd[n - 1] += u;
        }
        let xdd: Vec<f64> = (0..n).map(|i| (0..n).map(|j| self.a[(i, j)] * xd[j]).sum()).collect();
        let dot = |v: &[f64]| v.iter().zip(&self.c).map(|(a, b)| a * b).sum::<f64>();
        (dot(&x) + self.d * u, dot(&xd), dot(&xdd))
    }

    /// The value a step response settles at, −C A⁻¹ B + D, when every pole is stable (`None` otherwise, and for
    /// impulse responses, which settle at 0).
    pub fn final_value(&self) -> Option<f64> {
        if self.kind != ResponseKind::Step || !self.settles() {
            return None;
        }
        let n = self.a.nrows();
        if n == 0 {
            return Some(self.d);
        }
        let mut b = nalgebra::DVector::zeros(n);
        b[n - 1] = -1.0;
        let x = self.a.clone().lu().solve(&b)?;
        Some(x.iter().zip(&self.c).map(|(a, b)| a * b).sum::<f64>() + self.d)
    }

    /// Samples y on a grid of `n + 1` points over the duration.
    fn grid(&self, n: usize) -> Vec<(f64, f64)> {
        (0..=n)
            .map(|k| {
                let t = self.duration * k as f64 / n as f64;
                (t, self.eval(t).0)
            })
            .collect()
    }

    /// The largest value of a step response within its duration and when it is reached (a grid of 2000
    /// intervals, then golden-section search on the exact response).
    pub fn peak(&self) -> (f64, f64) {
        let g = self.grid(2000);
        let k = (0..g.len()).max_by(|a, b| g[*a].1.total_cmp(&g[*b].1)).unwrap_or(0);
        let (mut lo, mut hi) = (g[k.saturating_sub(1)].0, g[(k + 1).min(g.len() - 1)].0);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let (a, b) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if self.eval(a).0 >= self.eval(b).0 {
                hi = b;
            } else {
                lo = a;
            }
        }
        let t = 0.5 * (lo + hi);
        let (best_t, best) = if self.eval(t).0 >= g[k].1 { (t, self.eval(t).0) } else { g[k] };
        (best_t, best)
    }

    /// The first time the response reaches `level` (from below, starting at y(0)), by bisection on the exact
    /// response; `None` when it does not within its duration.
    pub fn first_reaching(&self, level: f64) -> Option<f64> {
        let g = self.grid(2000);
        let above = |y: f64| (y - level) * (level - g[0].1).signum() >= 0.0;
        let k = g.iter().position(|(_, y)| above(*y))?;
        if k == 0 {
            return Some(0.0);
        }
        Some(self.bisect(g[k - 1].0, g[k].0, &|y| above(y)))
    }

    /// The time in [lo, hi] where `after(y(t))` becomes true (false at lo, true at hi), to round-off.
    fn bisect(&self, mut lo: f64, mut hi: f64, after: &dyn Fn(f64) -> bool) -> f64 {
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if after(self.eval(m).0) {
                hi = m;
            } else {
                lo = m;
            }
        }
        hi
    }

    /// The time after which the response stays within `band`·|final| of its final value; `None` when it has not
    /// settled within its duration (or does not settle).
    pub fn settling_time(&self, band: f64) -> Option<f64> {
        let f = self.final_value()?;
        let tol = band * f.abs().max(1e-300);
        let g = self.grid(4000);
        let outside = |y: f64| (y - f).abs() > tol;
        if outside(g[g.len() - 1].1) {
            return None;
        }
        let Some(k) = g.iter().rposition(|(_, y)| outside(*y)) else { return Some(0.0) };
        Some(self.bisect(g[k].0, g[k + 1].0, &|y| !outside(y)))
    }

    /// Whether the response settles (every pole stable).
    pub fn settles(&self) -> bool {
        let poles = roots(&{
            let n = self.a.nrows();
            let mut p: Vec<f64> = (0..n).map(|j| -self.a[(n - 1, j)]).collect();
            p.push(1.0);
            p
        });
        poles.iter().all(|p| p.re < 0.0)
    }
}

/// Magnitude (dB) and phase (degrees, unwrapped, starting in (−180°, 180°]) of G(jω) at each ω.
pub fn bode(g: &Tf, omega: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut mag = Vec::with_capacity(omega.len());
    let mut phase: Vec<f64> = Vec::with_capacity(omega.len());
    for &w in omega {
        let v = g.eval(C64::new(0.0, w));
        mag.push(20.0 * v.norm().log10());
        let mut p = v.arg().to_degrees();
        if let Some(prev) = phase.last() {
            while p - prev > 180.0 {
                p -= 360.0;
            }
            while p - prev < -180.0 {
                p += 360.0;
            }
        }
        phase.push(p);
    }
    (mag, phase)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn roots_of_known_polynomials() {
        // (s + 1)(s + 2)(s² + 2s + 5): −1, −2, −1 ± 2i
        let p = poly_mul(&poly_mul(&[1.0, 1.0], &[2.0, 1.0]), &[5.0, 2.0, 1.0]);
        let r = roots(&p);
        let want = [C64::new(-2.0, 0.0), C64::new(-1.0, -2.0), C64::new(-1.0, 0.0), C64::new(-1.0, 2.0)];
        assert_eq!(r.len(), 4);
        for (a, b) in r.iter().zip(&want) {
            assert!((a - b).norm() < 1e-12, "{r:?}");
        }
        assert_eq!(roots(&[0.0, 0.0, 1.0]), vec![C64::new(0.0, 0.0); 2]);
    }

    #[test]
    fn block_diagram_rules_cancel_common_roots() {
        let g = Tf::new(vec![1.0], vec![2.0, 3.0, 1.0]).unwrap(); // 1/((s+1)(s+2))
        let one = g.mul(&Tf::gain(1.0).div(&g).unwrap());
        assert_eq!(one.as_gain(), Some(1.0));
        // 1/(s+1) + 1/(s+2) = (2s + 3)/((s+1)(s+2))
        let a = Tf::new(vec![1.0], vec![1.0, 1.0]).unwrap().add(&Tf::new(vec![1.0], vec![2.0, 1.0]).unwrap());
        assert_eq!(a, Tf::new(vec![3.0, 2.0], vec![2.0, 3.0, 1.0]).unwrap());
        // K/s in unity feedback: K/(s + K)
        let cl = Tf::new(vec![4.0], vec![0.0, 1.0]).unwrap().feedback(&Tf::gain(1.0)).unwrap();
        assert_eq!(cl, Tf::new(vec![4.0], vec![4.0, 1.0]).unwrap());
    }

    #[test]
    fn step_responses_equal_their_closed_forms() {
        // PT1: K(1 − e^{−t/T})
        let (k, tau) = (2.5, 0.4);
        let pt1 = Tf::new(vec![k], vec![1.0, tau]).unwrap().response(ResponseKind::Step, 3.0).unwrap();
        for t in [0.0, 0.1, 0.4, 1.0, 2.7] {
            let (y, yd, _) = pt1.eval(t);
            assert!(close(y, k * (1.0 - (-t / tau).exp()), 1e-12), "{t}");
            assert!(close(yd, k / tau * (-t / tau).exp(), 1e-11));
        }
        // underdamped PT2: ω²/(s² + 2ζωs + ω²)
        let (w, z) = (3.0f64, 0.2f64);
        let wd = w * (1.0 - z * z).sqrt();
        let pt2 = Tf::new(vec![w * w], vec![w * w, 2.0 * z * w, 1.0]).unwrap();
        let step = pt2.response(ResponseKind::Step, 5.0).unwrap();
        let imp = pt2.response(ResponseKind::Impulse, 5.0).unwrap();
        for t in [0.05, 0.5, 1.3, 4.0, 9.0] {
            let phi = (z / (1.0 - z * z).sqrt()).atan();
            let y =
                1.0 - (-z * w * t).exp() / (1.0 - z * z).sqrt() * (wd * t + std::f64::consts::FRAC_PI_2 - phi).sin();
            assert!(close(step.eval(t).0, y, 1e-11), "{t}: {} vs {y}", step.eval(t).0);
            let g = w / (1.0 - z * z).sqrt() * (-z * w * t).exp() * (wd * t).sin();
            assert!(close(imp.eval(t).0, g, 1e-11));
            assert!(close(step.eval(t).1, g, 1e-11), "ẏ of the step is the impulse response");
        }
        // a biproper lead: (s + 2)/(s + 1) starts at 1 and ends at 2
        let lead = Tf::new(vec![2.0, 1.0], vec![1.0, 1.0]).unwrap().response(ResponseKind::Step, 5.0).unwrap();
        assert!(close(lead.eval(0.0).0, 1.0, 1e-15) && close(lead.eval(30.0).0, 2.0, 1e-12));
        assert_eq!(Tf::s().response(ResponseKind::Step, 1.0).unwrap_err(), TfError::Improper);
    }

    #[test]
    fn step_characteristics_equal_the_second_order_formulas() {
        // ω²/(s² + 2ζωs + ω²): peak at π/ω_d, overshoot e^(−πζ/√(1−ζ²)), 2 % settling ≈ 4/(ζω)
        let (w, z) = (2.0f64, 0.3f64);
        let wd = w * (1.0 - z * z).sqrt();
        let r =
            Tf::new(vec![w * w], vec![w * w, 2.0 * z * w, 1.0]).unwrap().response(ResponseKind::Step, 10.0).unwrap();
        assert!(close(r.final_value().unwrap(), 1.0, 1e-14));
        let (tp, yp) = r.peak();
        assert!(close(tp, std::f64::consts::PI / wd, 1e-7), "{tp}");
        assert!(close(yp - 1.0, (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp(), 1e-12));
        // the exact 2 % settling time is where the envelope's last excursion leaves the band
        let ts = r.settling_time(0.02).unwrap();
        assert!((r.eval(ts).0 - 1.0).abs() <= 0.02 + 1e-9 && ts > 3.0 / (z * w) && ts < 4.5 / (z * w), "{ts}");
        for t in [ts + 0.01, ts + 1.0, 9.9] {
            assert!((r.eval(t).0 - 1.0).abs() <= 0.02);
        }
        // PT1: 10 % → 90 % in T·ln 9
        let p = Tf::new(vec![1.0], vec![1.0, 0.5]).unwrap().response(ResponseKind::Step, 5.0).unwrap();
        let rise = p.first_reaching(0.9).unwrap() - p.first_reaching(0.1).unwrap();
        assert!(close(rise, 0.5 * 9f64.ln(), 1e-12), "{rise}");
        assert_eq!(
            Tf::new(vec![1.0], vec![-1.0, 1.0]).unwrap().response(ResponseKind::Step, 1.0).unwrap().final_value(),
            None
        );
    }

    #[test]
    fn gains_stability_and_errors() {
        let g = Tf::new(vec![6.0], vec![6.0, 5.0, 1.0]).unwrap();
        assert_eq!(g.dcgain(), Ok(1.0));
        assert!(matches!(g.stability(), Stability::Stable(p) if close(p.re, -2.0, 1e-12)));
        assert!(matches!(Tf::new(vec![1.0], vec![-1.0, 1.0]).unwrap().stability(), Stability::Unstable(_)));
        assert!(matches!(Tf::new(vec![1.0], vec![1.0, 0.0, 1.0]).unwrap().stability(), Stability::Marginal(_)));
        assert_eq!(Tf::new(vec![1.0], vec![0.0, 1.0]).unwrap().dcgain(), Err(TfError::Integrating));
        // type 0: 1/(1 + Kp); type 1: 0 for a step, 1/Kv for a ramp
        assert!(close(g.steady_state_error(0).unwrap(), 0.5, 1e-15));
        let l = Tf::new(vec![4.0], vec![0.0, 2.0, 1.0]).unwrap(); // 4/(s(s+2)): Kv = 2
        assert_eq!(l.steady_state_error(0), Ok(0.0));
        assert!(close(l.steady_state_error(1).unwrap(), 0.5, 1e-15), "{:?}", l.steady_state_error(1));
        assert_eq!(l.steady_state_error(2), Ok(f64::INFINITY));
    }

    #[test]
    fn pade_matches_the_delay_at_low_frequency() {
        let p = Tf::pade(0.5, 3).unwrap();
        assert_eq!(Tf::pade(1e200, 3), Err(TfError::NotFinite));
        assert!(roots(&[1e-300, 0.0, 1e300]).iter().all(|r| r.re.is_nan() || r.re.is_finite()));
        for w in [0.1, 1.0, 2.0] {
            let v = p.eval(C64::new(0.0, w));
            assert!(close(v.norm(), 1.0, 1e-12), "all-pass");
            assert!(close(v.arg(), -0.5 * w, 1e-4 * (1.0 + w.powi(7))), "{w}: {}", v.arg());
        }
        let (mag, phase) = bode(&Tf::new(vec![1.0], vec![1.0, 1.0]).unwrap(), &[1.0, 1000.0]);
        assert!(close(mag[0], -10.0 * 2f64.log10(), 1e-12) && close(phase[0], -45.0, 1e-12));
        assert!(close(phase[1], -90.0, 0.1));
    }
}
