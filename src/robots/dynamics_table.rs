//! The `dynamics { | link | mass | com | inertia | Jm | G | B | Tc | }` table of a robot block: columns,
//! values, and the physical checks (mass ≥ 0, inertia symmetric and positive semidefinite; a warning when
//! the principal moments break the triangle inequality, as textbook models often do).

use nalgebra::{DVector, Matrix3, Vector3};

use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::syntax::*;
use crate::value::{format_number, Value};
use robo_engine::model::link::{Drive, Inertial, Link};

/// The columns of a dynamics table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DynColumn {
    /// link number 1..n
    Link,
    /// kg
    Mass,
    /// centre of mass in the link frame (m)
    Com,
    /// about the centre of mass, axes of the link frame (kg·m²)
    Inertia,
    /// motor inertia
    Jm,
    /// gear ratio
    G,
    /// viscous friction
    B,
    /// Coulomb friction
    Tc,
}

const NAMES: &[(&str, DynColumn)] = &[
    ("link", DynColumn::Link),
    ("mass", DynColumn::Mass),
    ("m", DynColumn::Mass),
    ("com", DynColumn::Com),
    ("r", DynColumn::Com),
    ("inertia", DynColumn::Inertia),
    ("I", DynColumn::Inertia),
    ("Jm", DynColumn::Jm),
    ("G", DynColumn::G),
    ("B", DynColumn::B),
    ("Tc", DynColumn::Tc),
];

/// The unit kind of a column's values, for the check pass.
pub fn column_dim(c: DynColumn) -> Option<Dim> {
    match c {
        DynColumn::Mass => Some(Dim::Mass),
        DynColumn::Com => Some(Dim::Length),
        _ => None,
    }
}

const HEADER: super::TableHeader<DynColumn> = super::TableHeader {
    names: NAMES,
    required: &[(DynColumn::Link, "link"), (DynColumn::Mass, "mass")],
    table: "dynamics",
    codes: ("robo::dynamics::column", "robo::dynamics::missing_column"),
    columns_help: "the columns are link, mass, com, inertia, Jm, G, B, Tc",
    missing_help:
        "a dynamics table has the columns link and mass, usually com and inertia, and optionally Jm, G, B, Tc",
};

/// Reads the header; `link` and `mass` are required.
pub fn columns(header: &[Expr], span: Span) -> Result<Vec<DynColumn>, Vec<Diag>> {
    super::read_header(&HEADER, header, span)
}

fn number(v: &Value, span: Span, what: &str) -> Result<f64, Diag> {
    match v {
        Value::Num(x) => Ok(*x),
        other => Err(Diag::error(
            "robo::dynamics::cell",
            format!("{what} is a number, found {}", other.ty().phrase()),
            span,
            "not a number",
        )),
    }
}

/// An inertia cell: a 3×3 matrix, `diag(…)`, or [Ixx, Iyy, Izz, Ixy, Iyz, Ixz].
fn inertia(v: &Value, span: Span) -> Result<Matrix3<f64>, Diag> {
    let m = match v {
        Value::Vector(x) if x.len() == 6 => Matrix3::new(x[0], x[3], x[5], x[3], x[1], x[4], x[5], x[4], x[2]),
        Value::Vector(x) if x.len() == 3 => Matrix3::from_diagonal(&Vector3::new(x[0], x[1], x[2])),
        Value::Matrix(x) if x.shape() == (3, 3) => Matrix3::from_fn(|r, c| x[(r, c)]),
        other => {
            return Err(Diag::error(
                "robo::dynamics::inertia",
                format!(
                    "an inertia is a 3×3 matrix, diag(Ixx, Iyy, Izz) or [Ixx, Iyy, Izz, Ixy, Iyz, Ixz], found {}",
                    other.ty().phrase()
                ),
                span,
                "not an inertia",
            ))
        }
    };
    let scale = m.abs().max().max(1e-12);
    if (m - m.transpose()).abs().max() > 1e-9 * scale {
        return Err(Diag::error("robo::dynamics::inertia", "this inertia is not symmetric", span, "Iᵢⱼ ≠ Iⱼᵢ")
            .with_help(
                "an inertia tensor is symmetric: give Ixy, Iyz, Ixz once, e.g. [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]",
            ));
    }
    let eig = m.symmetric_eigen().eigenvalues;
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if min < -1e-12 * scale {
        return Err(Diag::error(
            "robo::dynamics::inertia",
            format!("this inertia has a negative principal moment ({})", format_number(min)),
            span,
            "not positive semidefinite",
        )
        .with_help("the principal moments (eigenvalues) of a physical inertia are ≥ 0"));
    }
    Ok(m)
}

/// Builds the links of an n-joint robot from the evaluated rows: `rows[k]` = (column, value, span) per cell,
/// with the row's span. Returns the links (index 0 the base, which has no row) and warnings.
#[allow(clippy::type_complexity)]
pub fn links(
    n: usize,
    mut base: Vec<Link>,
    rows: &[(Vec<(DynColumn, Value, Span)>, Span)],
) -> Result<(Vec<Link>, Vec<Diag>), Diag> {
    base.resize(n + 1, Link::default());
    let mut warnings = Vec::new();
    let mut seen = vec![false; n + 1];
    for (cells, row_span) in rows {
        let mut link: Option<(usize, Span)> = None;
        let (mut mass, mut com, mut inertia_m) = (0.0, Vector3::zeros(), Matrix3::zeros());
        let mut drive = Drive::default();
        for (col, v, span) in cells {
            match col {
                DynColumn::Link => {
                    let x = number(v, *span, "a link number")?;
                    if x.fract() != 0.0 || x < 1.0 || x > n as f64 {
                        return Err(Diag::error(
                            "robo::dynamics::link",
                            if n == 1 {
                                format!("link {} does not exist: the robot has one link, 1", format_number(x))
                            } else {
                                format!("link {} does not exist: the robot has links 1..{n}", format_number(x))
                            },
                            *span,
                            "no such link",
                        ));
                    }
                    link = Some((x as usize, *span));
                }
                DynColumn::Mass => {
                    mass = number(v, *span, "a mass")?;
                    if mass < 0.0 {
                        return Err(Diag::error(
                            "robo::dynamics::mass",
                            format!("a negative mass ({} kg)", format_number(mass)),
                            *span,
                            "mass < 0",
                        ));
                    }
                }
                DynColumn::Com => match v {
                    Value::Vector(c) if c.len() == 3 => com = Vector3::new(c[0], c[1], c[2]),
                    other => {
                        return Err(Diag::error(
                            "robo::dynamics::com",
                            format!("a centre of mass is [x, y, z], found {}", other.ty().phrase()),
                            *span,
                            "not [x, y, z]",
                        ))
                    }
                },
                DynColumn::Inertia => {
                    inertia_m = inertia(v, *span)?;
                    let mut p: Vec<f64> = inertia_m.symmetric_eigen().eigenvalues.iter().copied().collect();
                    p.sort_by(f64::total_cmp);
                    if p[0] + p[1] < p[2] * (1.0 - 1e-9) {
                        warnings.push(
                            Diag::warning(
                                "robo::dynamics::triangle",
                                "these principal moments break the triangle inequality (I₁ + I₂ ≥ I₃)",
                                *span,
                                "not a physical rigid body",
                            )
                            .with_help("textbook models do this (point masses, the Puma 560's link 1); the dynamics still compute"),
                        );
                    }
                }
                DynColumn::Jm => drive.jm = Some(number(v, *span, "Jm")?),
                DynColumn::G => drive.g = Some(number(v, *span, "G")?),
                DynColumn::B => drive.b = Some(number(v, *span, "B")?),
                DynColumn::Tc => {
                    drive.tc = Some(match v {
                        Value::Num(x) => (*x, -*x),
                        Value::Vector(x) if x.len() == 2 => (x[0], x[1]),
                        other => {
                            return Err(Diag::error(
                                "robo::dynamics::cell",
                                format!("Tc is a number or [Tc+, Tc-], found {}", other.ty().phrase()),
                                *span,
                                "not Tc",
                            ))
                        }
                    })
                }
            }
        }
        let Some((k, kspan)) = link else {
            return Err(Diag::error("robo::dynamics::link", "a row without a link number", *row_span, "which link?"));
        };
        if seen[k] {
            return Err(Diag::error("robo::dynamics::link", format!("link {k} is given twice"), kspan, "again"));
        }
        seen[k] = true;
        base[k].inertial = Some(Inertial { mass, com, inertia: inertia_m });
        base[k].drive = drive;
    }
    Ok((base, warnings))
}

/// Takes the symbolic cells of one dynamics row (`| 1 | m1 | [-lc1, 0, 0] | [0, 0, I1, 0, 0, 0] |`) into `sym`,
/// leaving valid numeric placeholders behind (the robot is then for symbolic derivations only).
pub fn take_symbols(cells: &mut [(DynColumn, Value, Span)], sym: &mut crate::value::SymCells) -> Result<(), Diag> {
    use crate::value::SymValue;
    use robo_engine::symbolic::Expr;
    let link = cells.iter().find_map(|(c, v, _)| match (c, v) {
        (DynColumn::Link, Value::Num(x)) if x.fract() == 0.0 && *x >= 1.0 => Some(*x as usize),
        _ => None,
    });
    for (col, v, span) in cells.iter_mut() {
        let Value::Sym(s) = v else { continue };
        let Some(k) = link else { return Ok(()) };
        let bad = |what: &str| {
            Diag::error(
                "robo::dynamics::cell",
                format!(
                    "a symbolic {what} must be {}",
                    match what {
                        "mass" => "one expression",
                        "com" => "a vector of three expressions [x, y, z]",
                        _ => "[Ixx, Iyy, Izz, Ixy, Iyz, Ixz], [Ixx, Iyy, Izz] or a 3×3 matrix",
                    }
                ),
                *span,
                "not that shape",
            )
        };
        let column: Option<Vec<Expr>> = match &**s {
            SymValue::Matrix(m) if m.cols == 1 => Some(m.data.clone()),
            _ => None,
        };
        match col {
            DynColumn::Mass => {
                let SymValue::Scalar(e) = &**s else { return Err(bad("mass")) };
                sym.mass.push((k, e.clone()));
                *v = Value::Num(1.0);
            }
            DynColumn::Com => {
                let Some(c) = column.filter(|c| c.len() == 3) else { return Err(bad("com")) };
                sym.com.push((k, [c[0].clone(), c[1].clone(), c[2].clone()]));
                *v = Value::vector(DVector::zeros(3));
            }
            DynColumn::Inertia => {
                let z = Expr::zero;
                let i: [[Expr; 3]; 3] = match (&**s, column) {
                    (_, Some(x)) if x.len() == 6 => [
                        [x[0].clone(), x[3].clone(), x[5].clone()],
                        [x[3].clone(), x[1].clone(), x[4].clone()],
                        [x[5].clone(), x[4].clone(), x[2].clone()],
                    ],
                    (_, Some(x)) if x.len() == 3 => {
                        [[x[0].clone(), z(), z()], [z(), x[1].clone(), z()], [z(), z(), x[2].clone()]]
                    }
                    (SymValue::Matrix(m), None) if (m.rows, m.cols) == (3, 3) => {
                        std::array::from_fn(|r| std::array::from_fn(|c| m.at(r, c).clone()))
                    }
                    _ => return Err(bad("inertia")),
                };
                sym.inertia.push((k, i));
                *v = Value::vector(DVector::from_vec(vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0]));
            }
            _ => {
                return Err(Diag::error(
                    "robo::dynamics::cell",
                    "drive parameters (Jm, G, B, Tc) are numbers: Lagrange's equations cover the rigid bodies",
                    *span,
                    "symbolic",
                ))
            }
        }
    }
    Ok(())
}
