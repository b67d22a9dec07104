//! Manipulability and singularity measures from the Jacobian's singular values (lecture 2,
//! "Kinematische Singularitäten", "Geschwindigkeitsraum und Kraftraum").

use nalgebra::{DMatrix, DVector};

/// Which rows of the Jacobian count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axes {
    /// All six rows.
    All,
    /// The translational rows [v].
    Trans,
    /// The rotational rows [ω].
    Rot,
}

/// A manipulability measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// Yoshikawa: √det(J Jᵀ) = ∏ σᵢ.
    Yoshikawa,
    /// The smallest singular value.
    MinSv,
    /// σ_min / σ_max, the inverse condition number.
    InvCond,
    /// |det J| (square Jacobians only).
    Det,
}

/// The rows of `j` selected by `axes`.
pub fn select_rows(j: &DMatrix<f64>, axes: Axes) -> DMatrix<f64> {
    match axes {
        Axes::All => j.clone(),
        Axes::Trans => j.rows(0, 3).into_owned(),
        Axes::Rot => j.rows(3, 3).into_owned(),
    }
}

/// Singular values, descending; as many as min(rows, cols).
pub fn singular_values(j: &DMatrix<f64>) -> DVector<f64> {
    let mut s: Vec<f64> = j.clone().svd(false, false).singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    DVector::from_vec(s)
}

/// The measure of `j`. `None` for `Det` of a non-square matrix.
pub fn manipulability(j: &DMatrix<f64>, measure: Measure) -> Option<f64> {
    let s = singular_values(j);
    let rows_short = j.nrows() > j.ncols(); // fewer joints than task rows: JJᵀ is rank-deficient
    Some(match measure {
        Measure::Yoshikawa => {
            if rows_short {
                0.0
            } else {
                s.iter().product()
            }
        }
        Measure::MinSv => {
            if rows_short {
                0.0
            } else {
                s.iter().copied().fold(f64::INFINITY, f64::min)
            }
        }
        Measure::InvCond => {
            let max = s.iter().copied().fold(0.0, f64::max);
            if rows_short || max == 0.0 {
                0.0
            } else {
                s.iter().copied().fold(f64::INFINITY, f64::min) / max
            }
        }
        Measure::Det => {
            if !j.is_square() {
                return None;
            }
            j.determinant().abs()
        }
    })
}

/// The rank of a Jacobian with a relative tolerance, and the task-space directions lost: the left singular
/// vectors of the singular values below the tolerance (plus those missing when there are fewer joints than rows).
pub fn singularity(j: &DMatrix<f64>, tol: f64) -> (usize, Vec<DVector<f64>>) {
    let svd = j.clone().svd(true, false);
    let u = svd.u.unwrap_or_else(|| DMatrix::identity(j.nrows(), j.nrows()));
    let s = &svd.singular_values;
    let max = s.iter().copied().fold(0.0, f64::max);
    let mut rank = 0;
    let mut lost = Vec::new();
    for (i, sv) in s.iter().enumerate() {
        if *sv > tol * max.max(1.0) {
            rank += 1;
        } else {
            lost.push(u.column(i).into_owned());
        }
    }
    if j.nrows() > s.len() {
        // the full U: complete the basis of the missing directions
        let full = j.clone().transpose().svd(false, true);
        if let Some(vt) = full.v_t {
            let sv = &full.singular_values;
            for i in 0..vt.nrows() {
                let keep = i < sv.len() && sv[i] > tol * max.max(1.0);
                if !keep && !lost.iter().any(|l: &DVector<f64>| (l.dot(&vt.row(i).transpose())).abs() > 0.99) {
                    lost.push(vt.row(i).transpose());
                }
            }
        }
    }
    (rank, lost)
}

/// The manipulability ellipsoid: radii (descending) and unit axes (columns) in task space. Velocity:
/// radii σᵢ along uᵢ (the image of ‖q̇‖ = 1); force: radii 1/σᵢ (∞ is reported as `f64::INFINITY`).
pub fn ellipsoid(j: &DMatrix<f64>, force: bool) -> (DVector<f64>, DMatrix<f64>) {
    let svd = j.clone().svd(true, false);
    let u = svd.u.unwrap_or_else(|| DMatrix::identity(j.nrows(), j.nrows()));
    let s = &svd.singular_values;
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|a, b| s[*b].total_cmp(&s[*a]));
    if force {
        order.reverse();
    }
    let radii = DVector::from_iterator(
        order.len(),
        order.iter().map(|i| {
            if force {
                if s[*i] > 0.0 {
                    1.0 / s[*i]
                } else {
                    f64::INFINITY
                }
            } else {
                s[*i]
            }
        }),
    );
    let axes = DMatrix::from_columns(&order.iter().map(|i| u.column(*i).into_owned()).collect::<Vec<_>>());
    (radii, axes)
}

/// The task-space rows a robot acts in: [vx, vy] for a planar arm of 2 joints and [vx, vy, ωz] for one of
/// more (all axes parallel to the base z axis, all joint origins in one plane), else all six rows.
pub fn task_rows(robot: &crate::model::Robot) -> Vec<usize> {
    use crate::model::JointKind;
    let zeros = vec![0.0; robot.n()];
    let Ok(frames) = crate::kinematics::fk::frames(robot, &zeros) else {
        return (0..6).collect();
    };
    let base_z = robot.base.rotation * nalgebra::Vector3::z();
    let base_p = robot.base.translation.vector;
    let mut planar = robot.n() >= 1;
    for (i, j) in robot.joints.iter().enumerate() {
        let t = frames[i] * j.pre;
        let axis = t.rotation * j.axis.into_inner();
        let origin_height = (t.translation.vector - base_p).dot(&base_z);
        let parallel = axis.cross(&base_z).norm() < 1e-9;
        let ok = match j.kind {
            JointKind::Revolute => parallel && (origin_height - 0.0).abs() < 1e9,
            JointKind::Prismatic => axis.dot(&base_z).abs() < 1e-9,
        };
        planar &= ok;
    }
    // all link origins in one plane normal to z
    if planar {
        let h0 = (frames[0].translation.vector - base_p).dot(&base_z);
        let tip = crate::kinematics::fk::fk_unchecked(robot, &zeros);
        planar = frames
            .iter()
            .chain(std::iter::once(&tip))
            .all(|f| ((f.translation.vector - base_p).dot(&base_z) - h0).abs() < 1e-9)
            && base_z.cross(&nalgebra::Vector3::z()).norm() < 1e-12;
    }
    if !planar {
        return (0..6).collect();
    }
    if robot.n() <= 2 {
        vec![0, 1]
    } else {
        vec![0, 1, 5]
    }
}
