//! Nearest neighbours of configurations: a kd-tree (kiddo) for 1 to 12 joints once there are more than a
//! few dozen points, a linear scan before (a small tree of a quick plan answers faster by a scan than a tree
//! is built) and beyond 12 joints. Items are the indices of the points in the order they were added.
//! Distances are Euclidean in joint space. Ties go to the lower index in the scan and to kiddo's choice in
//! the tree, both deterministic.

use std::num::NonZeroUsize;

use kiddo::{MutableKdTree, SquaredEuclidean};

/// Points up to this many are searched by a scan; the kd-tree is built when one more is added.
const SCAN: usize = 48;

/// A growing set of configurations that answers nearest-neighbour queries.
pub(super) struct Index {
    dim: usize,
    /// Every point, flat: point i at `points[i * dim..(i + 1) * dim]`.
    points: Vec<f64>,
    tree: Option<Box<dyn Search>>,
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

fn squared(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// A kd-tree of points with `dim` coordinates, or `None` beyond the dimensions it is built for.
fn tree(dim: usize) -> Option<Box<dyn Search>> {
    macro_rules! tree {
        ($($k:literal)*) => {
            match dim {
                $($k => Some(Box::new(Tree::<$k>(MutableKdTree::default())) as Box<dyn Search>),)*
                _ => None,
            }
        };
    }
    tree!(1 2 3 4 5 6 7 8 9 10 11 12)
}

impl Index {
    /// An empty index of points with `dim` coordinates.
    pub fn new(dim: usize) -> Index {
        Index { dim: dim.max(1), points: Vec::with_capacity(64 * dim.max(1)), tree: None }
    }

    fn len(&self) -> usize {
        self.points.len() / self.dim
    }

    /// (squared distance, item) of every point, by a scan.
    fn scan<'s>(&'s self, q: &'s [f64]) -> impl Iterator<Item = (f64, usize)> + 's {
        self.points.chunks_exact(self.dim).enumerate().map(move |(i, p)| (squared(p, q), i))
    }

    /// Point i.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    /// Adds a point; its item is the number of points before it.
    pub fn add(&mut self, q: &[f64]) {
        let item = self.len();
        self.points.extend_from_slice(q);
        if let Some(tree) = &mut self.tree {
            tree.add(q, item as u32);
        } else if item == SCAN {
            if let Some(mut tree) = tree(self.dim) {
                for (i, p) in self.points.chunks_exact(self.dim).enumerate() {
                    tree.add(p, i as u32);
                }
                self.tree = Some(tree);
            }
        }
    }

    /// The item nearest q (the index must not be empty).
    pub fn nearest(&self, q: &[f64]) -> usize {
        match &self.tree {
            Some(tree) => tree.nearest(q).1,
            None => self.scan(q).fold((f64::INFINITY, 0), |b, x| if x.0 < b.0 { x } else { b }).1,
        }
    }

    /// The k nearest items, closest first, with their distances.
    pub fn nearest_n(&self, q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let k = k.min(self.len());
        let found = match &self.tree {
            Some(tree) => tree.nearest_n(q, k),
            None => {
                let mut d: Vec<(f64, usize)> = self.scan(q).collect();
                d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                d.truncate(k);
                d
            }
        };
        found.into_iter().map(|(d, i)| (d.sqrt(), i)).collect()
    }

    /// Every item within `radius` of q, closest first, with their distances.
    pub fn within(&self, q: &[f64], radius: f64) -> Vec<(f64, usize)> {
        let r2 = radius * radius;
        let found = match &self.tree {
            Some(tree) => tree.within(q, r2),
            None => self.scan(q).filter(|x| x.0 <= r2).collect(),
        };
        let mut found: Vec<(f64, usize)> = found.into_iter().map(|(d, i)| (d.sqrt(), i)).collect();
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The index (a scan while small, then a tree) answers as a brute force over the points does, in every
    /// dimension the tree is built for and beyond, before and after the tree is built.
    #[test]
    fn the_index_agrees_with_a_brute_force() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        for dim in [1, 2, 6, 12, 14] {
            let points: Vec<Vec<f64>> =
                (0..700).map(|_| (0..dim).map(|_| rng.random_range(-3.0..3.0)).collect()).collect();
            let mut index = Index::new(dim);
            for (i, p) in points.iter().enumerate() {
                index.add(p);
                let count = i + 1;
                if ![1, 10, SCAN, SCAN + 1, SCAN + 2, 200, 700].contains(&count) {
                    continue;
                }
                assert_eq!(index.tree.is_some(), count > SCAN && dim <= 12, "dim {dim}, {count} points");
                let known = &points[..count];
                for _ in 0..30 {
                    let q: Vec<f64> = (0..dim).map(|_| rng.random_range(-3.0..3.0)).collect();
                    let mut brute: Vec<f64> = known.iter().map(|p| squared(p, &q).sqrt()).collect();
                    let best = brute.iter().copied().fold(f64::INFINITY, f64::min);
                    assert!((squared(&known[index.nearest(&q)], &q).sqrt() - best).abs() < 1e-12, "dim {dim}");
                    let near = index.nearest_n(&q, 7);
                    let within = index.within(&q, 1.5 * (dim as f64).sqrt());
                    brute.sort_by(f64::total_cmp);
                    assert_eq!(near.len(), 7.min(count));
                    for (a, b) in near.iter().zip(&brute) {
                        assert!((a.0 - b).abs() < 1e-12, "dim {dim}: {near:?} vs {brute:?}");
                        assert!((a.0 - squared(&known[a.1], &q).sqrt()).abs() < 1e-12);
                    }
                    let inside = brute.iter().filter(|d| **d <= 1.5 * (dim as f64).sqrt()).count();
                    assert_eq!(within.len(), inside, "dim {dim}");
                    assert!(within.windows(2).all(|w| w[0].0 <= w[1].0));
                    assert!(within.iter().all(|(d, i)| (d - squared(&known[*i], &q).sqrt()).abs() < 1e-12));
                }
            }
        }
    }
}
