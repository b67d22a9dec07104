//! Printing values for people: aligned matrices, round-off noise shown as 0, angles in deg or rad.

use std::fmt::Write;

use nalgebra::DMatrix;

use super::Value;

/// Formats a number with up to 6 significant digits, integers without a decimal point.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    if x.fract() == 0.0 && x.abs() < 1e15 {
        return format!("{}", x as i64);
    }
    let ax = x.abs();
    if !(1e-4..1e9).contains(&ax) {
        let s = format!("{:.5e}", x);
        // trim mantissa zeros: 1.50000e-5 -> 1.5e-5
        if let Some((mant, exp)) = s.split_once('e') {
            let mant = mant.trim_end_matches('0').trim_end_matches('.');
            return format!("{mant}e{exp}");
        }
        return s;
    }
    let digits = 6 - 1 - ax.log10().floor() as i32;
    let s = format!("{:.*}", digits.max(0) as usize, x);
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// How values are printed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Printer {
    /// Print angles in degrees (`set angles deg`).
    pub degrees: bool,
    /// How symbolic expressions print (`set notation ascii`).
    pub notation: robo_engine::symbolic::Notation,
}

impl Printer {
    /// A number that is an angle: in degrees with `°` when set, else radians.
    pub fn angle(&self, x: f64) -> String {
        if self.degrees {
            format!("{}°", format_number(clean(x.to_degrees(), 1.0)))
        } else {
            format_number(x)
        }
    }

    /// Formats `value` (angles as their tag says). Multi-line values start with their type on the first
    /// line and indent their rows by `indent` spaces.
    pub fn format(&self, value: &Value, indent: usize) -> String {
        let num = format_number;
        match value {
            Value::Num(x) => num(clean(*x, x.abs())),
            Value::Angle(x) => self.angle(clean(*x, x.abs())),
            Value::Angles(v) => {
                let scale = v.amax();
                let items: Vec<String> = v.iter().map(|x| self.angle(clean(*x, scale))).collect();
                format!("[{}]", items.join(", "))
            }
            Value::Bool(b) => b.to_string(),
            Value::Str(s) => s.to_string(),
            Value::Vector(v) => {
                let scale = v.amax();
                let items: Vec<String> = v.iter().map(|x| num(clean(*x, scale))).collect();
                format!("[{}]", items.join(", "))
            }
            Value::Matrix(m) => format!("matrix {}×{}{}", m.nrows(), m.ncols(), self.rows(m, indent)),
            Value::Rotation(_) | Value::Pose(_) => {
                let m = value.as_dmatrix().unwrap_or_else(|| DMatrix::zeros(0, 0));
                format!("{}{}", value.ty().name(), self.rows(&m, indent))
            }
            Value::Quat(q) => format!(
                "quat({}, {}, {}, {})",
                format_number(clean(q.w, 1.0)),
                format_number(clean(q.i, 1.0)),
                format_number(clean(q.j, 1.0)),
                format_number(clean(q.k, 1.0))
            ),
            Value::DualQuat(d) => format!(
                "dualquat(real: {}, dual: {})",
                self.format(&Value::Quat(std::rc::Rc::new(d.real)), indent),
                self.format(&Value::Quat(std::rc::Rc::new(d.dual)), indent)
            ),
            Value::List(items) => {
                if items.is_empty() {
                    return "[]".into();
                }
                let mut out = format!("list of {}", items.len());
                let pad = " ".repeat(indent);
                for (i, item) in items.iter().enumerate() {
                    let _ = write!(out, "\n{pad}[{}] {}", i + 1, self.format(item, indent + 4));
                }
                out
            }
            Value::Range(r) => format!("{}..{}", num(r[0]), num(r[1])),
            Value::Path(p) => p.describe(),
            Value::MapPath(p) => p.describe(),
            Value::Map(m) => m.describe().replace("\n", &format!("\n{}", " ".repeat(indent))),
            Value::Expect(e) => e.describe(self),
            Value::Roadmap(r) => r.describe(),
            Value::CSpace(c) => c.describe(),
            Value::World(w) => w.describe().replace("\n", &format!("\n{}", " ".repeat(indent))),
            Value::Func(f) => {
                let params: Vec<&str> = f.params.iter().map(|p| &*p.name).collect();
                format!("fn {}({})", f.name.name, params.join(", "))
            }
            Value::Builtin(b) => format!("builtin {}", b.name),
            Value::Robot(r) => self.robot(r, indent),
            Value::Controller(c) => c.describe(),
            Value::Sim(s) => s.describe(),
            Value::Trajectory(t) => t.describe(),
            Value::Method(t, w) => format!("{} of {}", w.name(), t.describe()),
            Value::Table(t) => t.describe(),
            Value::Sym(s) => s.text(self.notation, indent),
            Value::Lagrange(l) => crate::value::lagrange_text(l, self.notation, indent),
            Value::Tf(g) => crate::value::tf_text(g, indent),
            Value::Complex(z) => crate::value::complex_text(**z),
        }
    }

    fn robot(&self, r: &crate::value::RobotValue, indent: usize) -> String {
        use robo_engine::model::dh::Convention;
        let pad = " ".repeat(indent);
        let mut out = format!("robot {}", r.robot.name);
        if let Some(t) = &r.title {
            let _ = write!(out, " \"{t}\"");
        }
        let conv = match r.dh.as_ref().map(|d| d.convention) {
            Some(Convention::Standard) => ", standard DH",
            Some(Convention::Modified) => ", modified DH",
            None => "",
        };
        let _ = write!(out, ": {} joints ({}){conv}", r.robot.n(), r.structure());
        if let Some(table) = &r.dh {
            let header = match table.convention {
                Convention::Standard => ["θ", "d", "a", "α"],
                Convention::Modified => ["θ", "d", "a₍ᵢ₋₁₎", "α₍ᵢ₋₁₎"],
            };
            let mut cells: Vec<Vec<String>> = vec![vec![
                "j".into(),
                header[0].into(),
                header[1].into(),
                header[2].into(),
                header[3].into(),
                "limits".into(),
            ]];
            let mut j = 0;
            for (k, row) in table.rows.iter().enumerate() {
                let (tag, theta, d) = match row.joint {
                    Some(robo_engine::model::JointKind::Revolute) => {
                        j += 1;
                        (j.to_string(), with_offset(&row.name, row.theta, self, true), format_number(row.d))
                    }
                    Some(robo_engine::model::JointKind::Prismatic) => {
                        j += 1;
                        (j.to_string(), self.angle_or_rad(row.theta), with_offset(&row.name, row.d, self, false))
                    }
                    None => ("-".into(), self.angle_or_rad(row.theta), format_number(row.d)),
                };
                let limits = match (row.limits, row.joint) {
                    (Some((lo, hi)), Some(robo_engine::model::JointKind::Revolute)) => {
                        format!("{}..{}", self.angle_or_rad(lo), self.angle_or_rad(hi))
                    }
                    (Some((lo, hi)), _) => format!("{}..{}", format_number(lo), format_number(hi)),
                    (None, _) => "-".into(),
                };
                let mut row_cells = vec![tag, theta, d, format_number(row.a), self.angle_or_rad(row.alpha), limits];
                // cells bound to symbols print as the expression (after the variable in its own column)
                for (_, col, e) in r.symbolic.iter().flat_map(|c| c.dh.iter()).filter(|c| c.0 == k) {
                    let text = robo_engine::symbolic::print::to_string(e, self.notation);
                    let own = matches!(
                        (col, row.joint),
                        (0, Some(robo_engine::model::JointKind::Revolute))
                            | (1, Some(robo_engine::model::JointKind::Prismatic))
                    );
                    row_cells[col + 1] = match (own, text.strip_prefix('−').or_else(|| text.strip_prefix('-'))) {
                        (true, Some(rest)) => format!("{} − {rest}", row.name),
                        (true, None) => format!("{} + {text}", row.name),
                        (false, _) => text,
                    };
                }
                cells.push(row_cells);
            }
            let widths: Vec<usize> =
                (0..6).map(|c| cells.iter().map(|r| r[c].chars().count()).max().unwrap_or(1)).collect();
            for row in cells {
                let _ = write!(out, "\n{pad}");
                for (c, cell) in row.iter().enumerate() {
                    let w = widths[c];
                    let _ = write!(out, "{}{:<w$}", if c == 0 { "" } else { "  " }, cell, w = w);
                }
                out = out.trim_end().to_string();
            }
        }
        if !r.configs.is_empty() {
            let names: Vec<&str> = r.configs.iter().map(|(n, _)| n.as_str()).collect();
            let _ = write!(out, "\n{pad}configurations: {}", names.join(", "));
        }
        out
    }

    /// An angle in degrees with `°` under `set angles deg`, else in radians; DH tables print angles so.
    fn angle_or_rad(&self, x: f64) -> String {
        if self.degrees {
            format!("{}°", format_number(clean(x.to_degrees(), 1.0)))
        } else {
            format_number(clean(x, 1.0))
        }
    }

    fn rows(&self, m: &DMatrix<f64>, indent: usize) -> String {
        let scale = m.amax();
        let cells: Vec<Vec<String>> =
            (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| format_number(clean(m[(i, j)], scale))).collect()).collect();
        let widths: Vec<usize> =
            (0..m.ncols()).map(|j| cells.iter().map(|r| r[j].chars().count()).max().unwrap_or(1)).collect();
        let pad = " ".repeat(indent);
        let mut out = String::new();
        for row in cells {
            let _ = write!(out, "\n{pad}");
            for (j, cell) in row.iter().enumerate() {
                let w = widths[j];
                let _ = write!(out, "{}{:>w$}", if j == 0 { "" } else { "  " }, cell, w = w);
            }
        }
        out
    }
}

fn with_offset(name: &str, offset: f64, p: &Printer, angle: bool) -> String {
    if offset == 0.0 {
        return name.to_string();
    }
    let v = if angle { p.angle_or_rad(offset.abs()) } else { format_number(offset.abs()) };
    format!("{name} {} {v}", if offset < 0.0 { "-" } else { "+" })
}

/// Numbers below this print as 0 (see [`clean`]).
pub const NOISE_FLOOR: f64 = 1e-15;

/// The one rule for round-off noise, for every value: a number below 10⁻¹² times the largest magnitude in
/// its value (`scale`), or below 10⁻¹⁵ absolute, prints as 0. Double-precision round-off of unit-sized
/// quantities is about 10⁻¹⁶; nothing a robot measures in SI units is 10⁻¹⁵ small.
pub(crate) fn clean(x: f64, scale: f64) -> f64 {
    if x.abs() < (1e-12 * scale).max(NOISE_FLOOR) {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(format_number(2.0), "2");
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(std::f64::consts::PI), "3.14159");
        assert_eq!(format_number(0.258819), "0.258819");
        assert_eq!(format_number(1.5e-5), "1.5e-5");
        assert_eq!(format_number(123456.789), "123457");
        assert_eq!(format_number(-1.8), "-1.8");
    }
}
