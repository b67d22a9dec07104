//! Transfer functions and complex numbers as values: printed as on the slide, a fraction of polynomials in s.

use std::rc::Rc;

use super::{format_number, Value};
use robo_engine::control::tf::{Tf, TfError, C64};
use robo_engine::symbolic::Notation;

/// A transfer function as a value: a static gain is a number.
pub fn tf_value(g: Tf) -> Value {
    match g.as_gain() {
        Some(k) => Value::Num(k),
        None => Value::Tf(Rc::new(g)),
    }
}

/// A value as a transfer function: a number is a static gain; `None` for other kinds.
pub fn tf_of(v: &Value) -> Option<Tf> {
    match v {
        Value::Num(x) | Value::Angle(x) => Some(Tf::gain(*x)),
        Value::Tf(g) => Some((**g).clone()),
        _ => None,
    }
}

/// A polynomial in s, highest power first: `s² + 2s + 1`.
pub fn poly_text(p: &[f64]) -> String {
    poly_in(p, Notation::Unicode)
}

/// A polynomial in s in a notation: `s² + 2s + 1`, `s^2 + 2*s + 1`, `s^{2} + 2 s + 1`.
fn poly_in(p: &[f64], notation: Notation) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let minus = if notation == Notation::Unicode { "−" } else { "-" };
    let times = match notation {
        Notation::Unicode => "",
        Notation::Ascii => "*",
        Notation::Latex => " ",
    };
    let mut out = String::new();
    for (k, c) in p.iter().enumerate().rev() {
        if *c == 0.0 && p.len() != 1 {
            continue;
        }
        let mag = c.abs();
        let power = match (k, notation) {
            (0, _) => String::new(),
            (1, _) => "s".to_string(),
            (_, Notation::Unicode) => format!(
                "s{}",
                k.to_string().chars().map(|d| SUP[d.to_digit(10).unwrap_or(0) as usize]).collect::<String>()
            ),
            (_, Notation::Ascii) => format!("s^{k}"),
            (_, Notation::Latex) => format!("s^{{{k}}}"),
        };
        let coef = match (k, mag == 1.0) {
            (0, _) => format_number(mag),
            (_, true) => String::new(),
            (_, false) => format!("{}{times}", format_number(mag)),
        };
        if out.is_empty() {
            if *c < 0.0 {
                out.push_str(minus);
            }
        } else {
            out.push_str(&format!(" {} ", if *c < 0.0 { minus } else { "+" }));
        }
        out.push_str(&coef);
        out.push_str(&power);
    }
    if out.is_empty() {
        "0".into()
    } else {
        out
    }
}

/// One line in a notation: `(s + 2)/(s^2 + 4)` (ASCII), `\frac{s + 2}{s^{2} + 4}` (LaTeX), or the Unicode
/// fraction on one line.
pub fn tf_inline(g: &Tf, notation: Notation) -> String {
    let (n, d) = (poly_in(&g.num, notation), poly_in(&g.den, notation));
    match notation {
        Notation::Latex => format!("\\frac{{{n}}}{{{d}}}"),
        _ => format!("({n})/({d})"),
    }
}

/// `transfer function` and the fraction below, centred, indented by `indent`.
pub fn tf_text(g: &Tf, indent: usize) -> String {
    let (n, d) = (poly_text(&g.num), poly_text(&g.den));
    let w = n.chars().count().max(d.chars().count());
    let centre = |s: &str| format!("{}{s}", " ".repeat((w - s.chars().count()) / 2));
    let pad = " ".repeat(indent + 2);
    format!("transfer function\n{pad}{}\n{pad}{}\n{pad}{}", centre(&n), "─".repeat(w), centre(&d))
}

/// `−1 + 2i`; real numbers without the imaginary part.
pub fn complex_text(z: C64) -> String {
    if z.im == 0.0 {
        return format_number(z.re);
    }
    let im = format!("{}i", format_number(z.im.abs()));
    if z.re == 0.0 {
        return if z.im < 0.0 { format!("-{im}") } else { im };
    }
    format!("{} {} {im}", format_number(z.re), if z.im < 0.0 { "-" } else { "+" })
}

/// What a transfer-function error says, and the help: for builtins and operators alike.
pub fn tf_error_text(e: &TfError) -> (String, &'static str) {
    match e {
        TfError::ZeroDenominator => ("the denominator is zero".to_string(), "give at least one nonzero coefficient"),
        TfError::NotFinite => (
            "a coefficient is not finite: it overflows".to_string(),
            "keep gains, time constants and coefficients within about 1e-150..1e150",
        ),
        TfError::Improper => (
            "this system has more zeros than poles (or an impulse in its response): it has no response to sample"
                .into(),
            "a PID with a pure D part is improper on its own; close the loop around a plant, or filter the D part",
        ),
        TfError::Integrating => {
            ("the DC gain is infinite: G has a pole at s = 0".into(), "an integrator has no finite DC gain")
        }
        TfError::Unstable => {
            ("the closed loop is unstable, so there is no steady state".into(), "check is_stable(feedback(L, 1)) first")
        }
    }
}

/// A complex number as a value: a number when it is real (poles, zeros, results of arithmetic).
pub fn complex_value(z: C64) -> Value {
    if z.im == 0.0 {
        Value::Num(z.re)
    } else {
        Value::Complex(std::rc::Rc::new(z))
    }
}

/// A number or complex number as a complex one.
pub fn complex_of(v: &Value) -> Option<C64> {
    match v {
        Value::Num(x) | Value::Angle(x) => Some(C64::new(*x, 0.0)),
        Value::Complex(z) => Some(**z),
        _ => None,
    }
}
