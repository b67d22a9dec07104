//! Nearest neighbours of configurations: a kd-tree (kiddo) for 1 to 12 joints, a linear scan beyond.
//! Items are the indices of the points in the order they were added. Distances are Euclidean in joint
//! space. Ties go to the lower index in the scan and to kiddo's choice in the tree, both deterministic.

use std::num::NonZeroUsize;

use kiddo::{MutableKdTree, SquaredEuclidean};

/// A growing set of configurations that answers nearest-neighbour queries.
pub(super) struct Index {
    inner: Box<dyn Search>,
    len: usize,
}

trait Search {
    fn add(&mut self, q: &[f64], item: u32);
    /// (squared distance, item)
    fn nearest(&self, q: &[f64]) -> (f64, usize);
    fn nearest_n(&self, q: &[f64], k: usize) -> Vec<(f64, usize)>;
    fn within(&self, q: &[f64], squared: f64) -> Vec<(f64, usize)>;
}

struct Tree<const K: usize>(MutableKdTree<f64, K>);

fn point<const K: usize>(q: &[f64]) -> [f64; K] {
    let mut p = [0.0; K];
    p.copy_from_slice(q);
    p
}

impl<const K: usize> Search for Tree<K> {
    fn add(&mut self, q: &[f64], item: u32) {
        // a mutable tree only fails to grow past u32 items, which the planners' budgets never reach
        let _ = self.0.add(&point::<K>(q), item);
    }

    fn nearest(&self, q: &[f64]) -> (f64, usize) {
        let r = self.0.query(&point::<K>(q)).nearest_one::<SquaredEuclidean<f64>>().execute();
        (r.distance, r.item as usize)
    }

    fn nearest_n(&self, q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let Some(k) = NonZeroUsize::new(k) else { return Vec::new() };
        let found = self.0.query(&point::<K>(q)).nearest_n::<SquaredEuclidean<f64>>(k).execute();
        found.into_iter().map(|r| (r.distance, r.item as usize)).collect()
    }

    fn within(&self, q: &[f64], squared: f64) -> Vec<(f64, usize)> {
        let found = self.0.query(&point::<K>(q)).within::<SquaredEuclidean<f64>>(squared).execute();
        found.into_iter().map(|r| (r.distance, r.item as usize)).collect()
    }
}

/// Every point kept, every query a scan (more joints than a kd-tree helps with).
struct Scan(Vec<Vec<f64>>);

fn squared(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

impl Search for Scan {
    fn add(&mut self, q: &[f64], _: u32) {
        self.0.push(q.to_vec());
    }

    fn nearest(&self, q: &[f64]) -> (f64, usize) {
        self.0.iter().enumerate().map(|(i, p)| (squared(p, q), i)).fold((f64::INFINITY, 0), |b, x| {
            if x.0 < b.0 {
                x
            } else {
                b
            }
        })
    }

    fn nearest_n(&self, q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut d: Vec<(f64, usize)> = self.0.iter().enumerate().map(|(i, p)| (squared(p, q), i)).collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        d.truncate(k);
        d
    }

    fn within(&self, q: &[f64], r2: f64) -> Vec<(f64, usize)> {
        let mut d: Vec<(f64, usize)> =
            self.0.iter().enumerate().map(|(i, p)| (squared(p, q), i)).filter(|x| x.0 <= r2).collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        d
    }
}

impl Index {
    /// An empty index of points with `dim` coordinates.
    pub fn new(dim: usize) -> Index {
        macro_rules! tree {
            ($($k:literal)*) => {
                match dim {
                    $($k => Box::new(Tree::<$k>(MutableKdTree::default())) as Box<dyn Search>,)*
                    _ => Box::new(Scan(Vec::new())),
                }
            };
        }
        Index { inner: tree!(1 2 3 4 5 6 7 8 9 10 11 12), len: 0 }
    }

    /// Adds a point; its item is the number of points before it.
    pub fn add(&mut self, q: &[f64]) {
        self.inner.add(q, self.len as u32);
        self.len += 1;
    }

    /// The item nearest q (the index must not be empty).
    pub fn nearest(&self, q: &[f64]) -> usize {
        self.inner.nearest(q).1
    }

    /// The k nearest items, closest first, with their distances.
    pub fn nearest_n(&self, q: &[f64], k: usize) -> Vec<(f64, usize)> {
        self.inner.nearest_n(q, k.min(self.len)).into_iter().map(|(d, i)| (d.sqrt(), i)).collect()
    }

    /// Every item within `radius` of q, closest first, with their distances.
    pub fn within(&self, q: &[f64], radius: f64) -> Vec<(f64, usize)> {
        let mut found: Vec<(f64, usize)> =
            self.inner.within(q, radius * radius).into_iter().map(|(d, i)| (d.sqrt(), i)).collect();
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The tree answers as a plain scan does, in every dimension it is built for and beyond.
    #[test]
    fn the_tree_agrees_with_a_scan() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        for dim in [1, 2, 6, 12, 14] {
            let points: Vec<Vec<f64>> =
                (0..700).map(|_| (0..dim).map(|_| rng.random_range(-3.0..3.0)).collect()).collect();
            let mut index = Index::new(dim);
            let mut scan = Scan(Vec::new());
            for (i, p) in points.iter().enumerate() {
                index.add(p);
                scan.add(p, i as u32);
            }
            for _ in 0..50 {
                let q: Vec<f64> = (0..dim).map(|_| rng.random_range(-3.0..3.0)).collect();
                let (d, _) = scan.nearest(&q);
                assert!((squared(&points[index.nearest(&q)], &q) - d).abs() < 1e-12, "dim {dim}");
                let near = index.nearest_n(&q, 7);
                let expected = scan.nearest_n(&q, 7);
                assert_eq!(near.len(), 7);
                for (a, b) in near.iter().zip(&expected) {
                    assert!((a.0 - b.0.sqrt()).abs() < 1e-12, "dim {dim}: {near:?} vs {expected:?}");
                }
                let r = 1.5 * (dim as f64).sqrt();
                let got: Vec<usize> = index.within(&q, r).iter().map(|x| x.1).collect();
                let want: Vec<usize> = scan.within(&q, r * r).iter().map(|x| x.1).collect();
                let (mut g, mut w) = (got.clone(), want.clone());
                g.sort_unstable();
                w.sort_unstable();
                assert_eq!(g, w, "dim {dim}");
            }
        }
    }
}
