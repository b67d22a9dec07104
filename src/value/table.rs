//! The table value: named numeric columns of one length (what `sample` returns), printed, as fields, as CSV.

use std::fmt::Write as _;
use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use super::{format_number, Value};

/// A table of named numeric columns.
#[derive(Debug)]
pub struct Table {
    /// Column names.
    pub names: Vec<String>,
    /// Columns, all of one length.
    pub cols: Vec<Vec<f64>>,
}

impl Table {
    /// Rows.
    pub fn rows(&self) -> usize {
        self.cols.first().map(|c| c.len()).unwrap_or(0)
    }

    /// Text for printing: the header, the first and last rows.
    pub fn describe(&self) -> String {
        let rows = self.rows();
        let mut out =
            format!("table of {rows} row{} × {} columns\n", if rows == 1 { "" } else { "s" }, self.names.len());
        let show: Vec<usize> = if rows <= 12 { (0..rows).collect() } else { (0..5).chain(rows - 5..rows).collect() };
        // round-off noise prints as 0 by the rule of every value, relative to each column's largest entry
        let scales: Vec<f64> = self.cols.iter().map(|c| c.iter().fold(0.0, |m: f64, x| m.max(x.abs()))).collect();
        let cells: Vec<Vec<String>> = show
            .iter()
            .map(|&r| {
                self.cols.iter().zip(&scales).map(|(c, s)| format_number(super::print::clean(c[r], *s))).collect()
            })
            .collect();
        let widths: Vec<usize> = (0..self.names.len())
            .map(|k| {
                cells.iter().map(|r| r[k].chars().count()).chain([self.names[k].chars().count()]).max().unwrap_or(1)
            })
            .collect();
        let line = |items: &[String]| {
            items.iter().zip(&widths).map(|(s, w)| format!("{s:>w$}", w = *w)).collect::<Vec<_>>().join("  ")
        };
        out.push_str(&line(&self.names));
        for (i, r) in cells.iter().enumerate() {
            if rows > 12 && i == 5 {
                let _ = write!(out, "\n{}", line(&widths.iter().map(|_| "⋮".to_string()).collect::<Vec<_>>()));
            }
            out.push('\n');
            out.push_str(&line(r));
        }
        out
    }

    /// A column by name: a vector, or a number when the table has one row (a report such as `ik_report`).
    pub fn column(&self, name: &str) -> Option<Value> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(match self.cols[k].as_slice() {
            [x] => Value::Num(*x),
            col => Value::vector(DVector::from_vec(col.to_vec())),
        })
    }

    /// A field: a column, `rows`, `columns` or `data`.
    pub fn field(&self, name: &str) -> Option<Value> {
        if let Some(v) = self.column(name) {
            return Some(v);
        }
        Some(match name {
            "rows" => Value::Num(self.rows() as f64),
            "columns" => Value::list(self.names.iter().map(|n| Value::Str(Rc::from(n.as_str()))).collect()),
            "data" => Value::matrix(DMatrix::from_fn(self.rows(), self.cols.len(), |i, j| self.cols[j][i])),
            _ => return None,
        })
    }

    /// The table as CSV text: a header line, then one line per row (shortest round-trip numbers).
    pub fn csv(&self) -> String {
        let mut out = String::with_capacity(self.rows() * self.cols.len() * 12);
        out.push_str(&self.names.join(","));
        out.push('\n');
        for r in 0..self.rows() {
            for (k, c) in self.cols.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                let _ = write!(out, "{}", c[r]);
            }
            out.push('\n');
        }
        out
    }
}
