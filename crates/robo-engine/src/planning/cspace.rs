//! The configuration space of a two-joint arm on a grid.

use super::{bounds, PlanError, Problem};
use crate::budget::Budget;
use crate::collision;

/// The configuration space of a two-joint arm on a grid: which cells are free.
#[derive(Clone, Debug)]
pub struct CSpace {
    /// The sampling box of each joint (its limits, or [−π, π]).
    pub bounds: [(f64, f64); 2],
    /// Cells along joint 1 and joint 2.
    pub cells: [usize; 2],
    /// Whether the configuration at each cell's centre is free, row by row: index `j * cells[0] + i` for
    /// cell i of joint 1 and j of joint 2.
    pub free: Vec<bool>,
}

impl CSpace {
    /// The joint value at the centre of cell `i` along `axis`.
    pub fn centre(&self, axis: usize, i: usize) -> f64 {
        let (lo, hi) = self.bounds[axis];
        lo + (i as f64 + 0.5) * (hi - lo) / self.cells[axis] as f64
    }

    /// The share of free cells.
    pub fn free_fraction(&self) -> f64 {
        self.free.iter().filter(|f| **f).count() as f64 / self.free.len().max(1) as f64
    }
}

/// C_free and C_obs of a two-joint arm: the clearance at the centre of every cell of a grid of cells of at
/// most `resolution` (rad or m) per joint over the sampling box.
pub fn cspace(problem: &Problem, resolution: f64, budget: &Budget) -> Result<CSpace, PlanError> {
    let b = bounds(problem.robot)?;
    let [b1, b2] = b.as_slice() else {
        return Err(PlanError::Size { expected: 2 });
    };
    let count = |(lo, hi): (f64, f64)| (((hi - lo) / resolution).ceil() as usize).clamp(1, 4000);
    let cells = [count(*b1), count(*b2)];
    let scene = collision::Scene::new(problem.world);
    let mut grid = CSpace { bounds: [*b1, *b2], cells, free: Vec::with_capacity(cells[0] * cells[1]) };
    let mut probe = collision::Probe::new(problem.robot, problem.radius);
    let capsules = probe.capsules();
    let mut out = Vec::new();
    let mut row: Vec<[f64; 2]> = Vec::with_capacity(cells[0]);
    for j in 0..cells[1] {
        budget.spend(cells[0] as u64).map_err(PlanError::Stopped)?;
        if capsules {
            // four cells at a time, their FK side by side in SIMD lanes (a short last group repeats its last
            // cell), then each cell's distances
            row.clear();
            row.extend((0..cells[0]).map(|i| [grid.centre(0, i), grid.centre(1, j)]));
            for four in row.chunks(4) {
                let qs: [&[f64]; 4] = std::array::from_fn(|l| four[l.min(four.len() - 1)].as_slice());
                probe.prepare4(qs).map_err(PlanError::Collision)?;
                for (l, q) in four.iter().enumerate() {
                    grid.free.push(probe.clearances_of(&scene, l, q, &mut out).map_err(PlanError::Collision)?);
                }
            }
            continue;
        }
        for i in 0..cells[0] {
            let q = [grid.centre(0, i), grid.centre(1, j)];
            let c = probe.clearance(&scene, &q).map_err(PlanError::Collision)?;
            grid.free.push(c > 0.0);
        }
    }
    Ok(grid)
}
