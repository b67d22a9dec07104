//! Bézier curves of any degree: evaluation by De Casteljau, the Bernstein basis, derivatives (the hodograph
//! is again a Bézier curve) and subdivision.

/// A Bézier curve P(u), u ∈ [0, 1], with control points in any dimension.
#[derive(Clone, Debug)]
pub struct Bezier {
    /// Control points P₀ … Pₙ.
    pub points: Vec<Vec<f64>>,
}

/// The Bernstein polynomial B_{i,n}(u) = C(n, i) uⁱ (1 − u)ⁿ⁻ⁱ.
pub fn bernstein(i: usize, n: usize, u: f64) -> f64 {
    if i > n {
        return 0.0;
    }
    let mut binom = 1.0;
    for k in 0..i {
        binom = binom * (n - k) as f64 / (k + 1) as f64;
    }
    binom * u.powi(i as i32) * (1.0 - u).powi((n - i) as i32)
}

impl Bezier {
    /// The degree n (points − 1).
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The dimension of the points.
    pub fn dim(&self) -> usize {
        self.points[0].len()
    }

    /// P(u) by De Casteljau's repeated linear interpolation.
    pub fn eval(&self, u: f64) -> Vec<f64> {
        de_casteljau(&self.points, u)
    }

    /// P(u) as the Bernstein sum Σ B_{i,n}(u) Pᵢ.
    pub fn eval_bernstein(&self, u: f64) -> Vec<f64> {
        let n = self.degree();
        let mut out = vec![0.0; self.dim()];
        for (i, p) in self.points.iter().enumerate() {
            let b = bernstein(i, n, u);
            for (o, x) in out.iter_mut().zip(p) {
                *o += b * x;
            }
        }
        out
    }

    /// The derivative curve dP/du: degree n − 1 with points n·(Pᵢ₊₁ − Pᵢ) (a single zero point for n = 0).
    pub fn derivative(&self) -> Bezier {
        let n = self.degree();
        if n == 0 {
            return Bezier { points: vec![vec![0.0; self.dim()]] };
        }
        let points =
            self.points.windows(2).map(|w| w[1].iter().zip(&w[0]).map(|(b, a)| n as f64 * (b - a)).collect()).collect();
        Bezier { points }
    }

    /// The two halves at u: [0, u] and [u, 1], each again of degree n.
    pub fn split(&self, u: f64) -> (Bezier, Bezier) {
        let mut left = Vec::with_capacity(self.points.len());
        let mut right = Vec::with_capacity(self.points.len());
        let mut row = self.points.clone();
        while !row.is_empty() {
            left.push(row[0].clone());
            right.push(row[row.len() - 1].clone());
            row = lerp_row(&row, u);
        }
        right.reverse();
        (Bezier { points: left }, Bezier { points: right })
    }
}

fn lerp_row(row: &[Vec<f64>], u: f64) -> Vec<Vec<f64>> {
    row.windows(2).map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| a + u * (b - a)).collect()).collect()
}

fn de_casteljau(points: &[Vec<f64>], u: f64) -> Vec<f64> {
    let mut row = points.to_vec();
    while row.len() > 1 {
        row = lerp_row(&row, u);
    }
    row.pop().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_basis_sums_to_one() {
        for n in 0..8 {
            let s: f64 = (0..=n).map(|i| bernstein(i, n, 0.37)).sum();
            assert!((s - 1.0).abs() < 1e-14);
        }
    }
}
