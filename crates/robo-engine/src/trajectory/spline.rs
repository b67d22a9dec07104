//! Piecewise cubic interpolation through via points at given times: C² inside, with clamped (given end
//! velocities) or natural (zero end accelerations) ends. Each coordinate is its own spline, solved for its
//! second derivatives (moments) by the tridiagonal system of the continuity conditions.

/// End conditions.
#[derive(Clone, Debug, PartialEq)]
pub enum Ends {
    /// Given velocities at the start and the end (one per coordinate).
    Clamped(Vec<f64>, Vec<f64>),
    /// Zero second derivative at both ends.
    Natural,
}

/// Why a spline cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SplineError {
    /// Fewer than two points.
    TooFewPoints,
    /// Times not strictly increasing, at this index.
    TimesNotIncreasing(usize),
    /// Points of different lengths, at this index.
    Ragged(usize),
}

/// A cubic spline in every coordinate.
#[derive(Clone, Debug)]
pub struct Spline {
    /// Knot times.
    pub times: Vec<f64>,
    /// Via points, one per knot.
    pub points: Vec<Vec<f64>>,
    /// Second derivatives at the knots, one row per knot.
    moments: Vec<Vec<f64>>,
    /// How the ends were set.
    pub natural: bool,
}

impl Spline {
    /// Solves the spline.
    pub fn new(times: &[f64], points: &[Vec<f64>], ends: &Ends) -> Result<Spline, SplineError> {
        let m = points.len();
        if m < 2 {
            return Err(SplineError::TooFewPoints);
        }
        let dim = points[0].len();
        if let Some(k) = points.iter().position(|p| p.len() != dim) {
            return Err(SplineError::Ragged(k));
        }
        if let Some(k) = (1..m).find(|&k| times[k].is_nan() || times[k] <= times[k - 1]) {
            return Err(SplineError::TimesNotIncreasing(k));
        }
        let h: Vec<f64> = (0..m - 1).map(|k| times[k + 1] - times[k]).collect();
        let mut moments = vec![vec![0.0; dim]; m];
        // tridiagonal rows: sub[k]·M[k−1] + diag[k]·M[k] + sup[k]·M[k+1] = rhs[k]
        let mut sub = vec![0.0; m];
        let mut diag = vec![1.0; m];
        let mut sup = vec![0.0; m];
        for k in 1..m - 1 {
            sub[k] = h[k - 1];
            diag[k] = 2.0 * (h[k - 1] + h[k]);
            sup[k] = h[k];
        }
        if let Ends::Clamped(..) = ends {
            diag[0] = 2.0 * h[0];
            sup[0] = h[0];
            sub[m - 1] = h[m - 2];
            diag[m - 1] = 2.0 * h[m - 2];
        }
        for c in 0..dim {
            let y = |k: usize| points[k][c];
            let slope = |k: usize| (y(k + 1) - y(k)) / h[k];
            let mut rhs = vec![0.0; m];
            for (k, r) in rhs.iter_mut().enumerate().take(m - 1).skip(1) {
                *r = 6.0 * (slope(k) - slope(k - 1));
            }
            if let Ends::Clamped(va, vb) = ends {
                rhs[0] = 6.0 * (slope(0) - va[c]);
                rhs[m - 1] = 6.0 * (vb[c] - slope(m - 2));
            }
            let x = thomas(&sub, &diag, &sup, &rhs);
            for k in 0..m {
                moments[k][c] = x[k];
            }
        }
        Ok(Spline { times: times.to_vec(), points: points.to_vec(), moments, natural: matches!(ends, Ends::Natural) })
    }

    /// Coordinates.
    pub fn dof(&self) -> usize {
        self.points[0].len()
    }

    /// From the first to the last knot.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1] - self.times[0]
    }

    /// Value, first and second derivative at t (relative to the first knot; clamped to the knots).
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let t = (t + self.times[0]).max(self.times[0]).min(self.times[self.times.len() - 1]);
        let k = match self.times.partition_point(|&tk| tk <= t) {
            0 => 0,
            p => (p - 1).min(self.times.len() - 2),
        };
        let h = self.times[k + 1] - self.times[k];
        let (a, b) = (self.times[k + 1] - t, t - self.times[k]);
        for c in 0..self.dof() {
            let (m0, m1) = (self.moments[k][c], self.moments[k + 1][c]);
            let (y0, y1) = (self.points[k][c], self.points[k + 1][c]);
            q[c] = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h)
                + (y0 / h - m0 * h / 6.0) * a
                + (y1 / h - m1 * h / 6.0) * b;
            qd[c] = (-m0 * a * a + m1 * b * b) / (2.0 * h) + (y1 - y0) / h - (m1 - m0) * h / 6.0;
            qdd[c] = (m0 * a + m1 * b) / h;
        }
    }
}

/// Solves a tridiagonal system (Thomas algorithm; the systems here are diagonally dominant).
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for k in 1..n {
        let w = diag[k] - sub[k] * c[k - 1];
        c[k] = sup[k] / w;
        d[k] = (rhs[k] - sub[k] * d[k - 1]) / w;
    }
    let mut x = vec![0.0; n];
    x[n - 1] = d[n - 1];
    for k in (0..n - 1).rev() {
        x[k] = d[k] - c[k] * x[k + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_point_clamped_is_the_cubic_of_the_lecture() {
        // f(t) = a0 + a1 t + a2 t² + a3 t³ with f(0)=0, f(2)=1, f'(0)=0, f'(2)=0: a2 = 3/4, a3 = −1/4
        let s = Spline::new(&[0.0, 2.0], &[vec![0.0], vec![1.0]], &Ends::Clamped(vec![0.0], vec![0.0])).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
        s.eval(0.5, &mut q, &mut qd, &mut qdd);
        let t: f64 = 0.5;
        assert!((q[0] - (0.75 * t * t - 0.25 * t * t * t)).abs() < 1e-15);
        assert!((qd[0] - (1.5 * t - 0.75 * t * t)).abs() < 1e-15);
        assert!((qdd[0] - (1.5 - 1.5 * t)).abs() < 1e-15);
    }
}
