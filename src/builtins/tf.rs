//! Builtins of control theory (lecture chapter 5): transfer functions, the elementary elements, the
//! block-diagram rules, poles and zeros, stability, gains and errors, step and impulse responses, Bode plots.

use std::rc::Rc;

use super::{opt, optd, p, pd, ret, var, Builtin, Call, PTy, RET_ANY};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{complex_value, format_number, tf_of, tf_value, TrajValue, Type, Value};
use robo_engine::control::tf::{self, ResponseKind, Stability, Tf, TfError};
use robo_engine::symbolic::laplace::{self, LaplaceError};
use robo_engine::trajectory::Trajectory;

/// Argument `i` as a transfer function (a number is a static gain).
fn tf_arg(c: &Call, i: usize) -> Result<Tf, Diag> {
    let v = c.value(i)?;
    tf_of(v).ok_or_else(|| c.type_error(i, v))
}

fn tf_error(c: &Call, i: usize, e: TfError) -> Diag {
    let (msg, help) = crate::value::tf_error_text(&e);
    c.error_at(i, "robo::tf::invalid", msg, "here").with_help(help)
}

/// Coefficients, highest power first: a vector or a number.
fn coefficients(c: &Call, i: usize) -> Result<Vec<f64>, Diag> {
    match c.value(i)? {
        Value::Num(x) => Ok(vec![*x]),
        Value::Vector(v) if !v.is_empty() => Ok(v.iter().rev().copied().collect()),
        other => Err(c.type_error(i, other)),
    }
}

fn tf_fn(c: &mut Call) -> Result<Value, Diag> {
    if let Value::Str(s) = c.value(0)? {
        if &**s != "s" || c.has(1) {
            return Err(c
                .error_at(0, "robo::tf::invalid", format!("tf(\"{s}\") is not a transfer function"), "not \"s\"")
                .with_help(
                    "s = tf(\"s\") is the Laplace variable; tf([num], [den]) takes coefficients, highest power first",
                ));
        }
        return Ok(Value::Tf(Rc::new(Tf::s())));
    }
    let num = coefficients(c, 0)?;
    let den = if c.has(1) { coefficients(c, 1)? } else { vec![1.0] };
    Tf::new(num, den).map(tf_value).map_err(|e| tf_error(c, 1, e))
}

fn positive(c: &Call, i: usize, what: &str) -> Result<f64, Diag> {
    let x = c.num(i)?;
    if !(x > 0.0 && x.is_finite()) {
        return Err(c.error_at(
            i,
            "robo::tf::invalid",
            format!("{what} must be > 0, found {}", format_number(x)),
            "not > 0",
        ));
    }
    Ok(x)
}

fn pt1_fn(c: &mut Call) -> Result<Value, Diag> {
    let k = c.num(0)?;
    let t = positive(c, 1, "the time constant T")?;
    Ok(tf_value(Tf::new(vec![k], vec![1.0, t]).map_err(|e| tf_error(c, 0, e))?))
}

fn pt2_fn(c: &mut Call) -> Result<Value, Diag> {
    let k = c.num(0)?;
    let t = positive(c, 1, "the time constant T")?;
    let d = c.num(2)?;
    if !(d >= 0.0 && d.is_finite()) {
        return Err(c.error_at(
            2,
            "robo::tf::invalid",
            format!("the damping D must be ≥ 0, found {}", format_number(d)),
            "D < 0",
        ));
    }
    Ok(tf_value(Tf::new(vec![k], vec![1.0, 2.0 * d * t, t * t]).map_err(|e| tf_error(c, 0, e))?))
}

fn integrator_fn(c: &mut Call) -> Result<Value, Diag> {
    let k = if c.has(0) { c.num(0)? } else { 1.0 };
    Ok(tf_value(Tf::new(vec![k], vec![0.0, 1.0]).map_err(|e| tf_error(c, 0, e))?))
}

fn differentiator_fn(c: &mut Call) -> Result<Value, Diag> {
    let k = if c.has(0) { c.num(0)? } else { 1.0 };
    Ok(tf_value(Tf::new(vec![0.0, k], vec![1.0]).map_err(|e| tf_error(c, 0, e))?))
}

fn deadtime_fn(c: &mut Call) -> Result<Value, Diag> {
    let t = positive(c, 0, "the dead time")?;
    let n = if c.has(1) { c.int(1, 1)? } else { 3 };
    if n > 10 {
        return Err(c.error_at(
            1,
            "robo::tf::invalid",
            "a Padé order above 10 is numerically meaningless",
            "order > 10",
        ));
    }
    Tf::pade(t, n).map(tf_value).map_err(|e| tf_error(c, 0, e))
}

fn pid_tf_fn(c: &mut Call) -> Result<Value, Diag> {
    if !(0..3).any(|i| c.has(i)) {
        return Err(c.error("robo::tf::invalid", "give at least one gain: pid_tf(kp: 2, ki: 1, kd: 0.1)", "no gains"));
    }
    let g = |i: usize| -> Result<f64, Diag> {
        if c.has(i) {
            c.num(i)
        } else {
            Ok(0.0)
        }
    };
    let (kp, ki, kd) = (g(0)?, g(1)?, g(2)?);
    // Kp + Ki/s + Kd s = (Kd s² + Kp s + Ki)/s
    let den = if ki == 0.0 { vec![1.0] } else { vec![0.0, 1.0] };
    let num = if ki == 0.0 { vec![kp, kd] } else { vec![ki, kp, kd] };
    Ok(tf_value(Tf::new(num, den).map_err(|e| tf_error(c, 0, e))?))
}

fn chain(c: &Call, combine: fn(&Tf, &Tf) -> Tf) -> Result<Value, Diag> {
    let mut out = tf_arg(c, 0)?;
    for (v, span) in &c.rest {
        let Some(g) = tf_of(v) else {
            return Err(Diag::error(
                "robo::type::argument",
                format!("`{}` connects transfer functions, found {}", c.builtin.name, v.ty().phrase()),
                *span,
                format!("this is {}", v.ty().phrase()),
            ));
        };
        out = combine(&out, &g);
    }
    Ok(tf_value(out))
}

fn series_fn(c: &mut Call) -> Result<Value, Diag> {
    chain(c, Tf::mul)
}

fn parallel_fn(c: &mut Call) -> Result<Value, Diag> {
    chain(c, Tf::add)
}

fn feedback_fn(c: &mut Call) -> Result<Value, Diag> {
    let g = tf_arg(c, 0)?;
    let h = if c.has(1) { tf_arg(c, 1)? } else { Tf::gain(1.0) };
    Ok(tf_value(g.feedback(&h).map_err(|e| tf_error(c, 0, e))?))
}

fn pole_fn(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::list(tf_arg(c, 0)?.poles().into_iter().map(complex_value).collect()))
}

fn zero_fn(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::list(tf_arg(c, 0)?.zeros().into_iter().map(complex_value).collect()))
}

fn is_stable_fn(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Bool(matches!(tf_arg(c, 0)?.stability(), Stability::Stable(_) | Stability::Static)))
}

fn stability_fn(c: &mut Call) -> Result<Value, Diag> {
    let text = match tf_arg(c, 0)?.stability() {
        Stability::Static => "stable: a static gain has no poles".to_string(),
        Stability::Stable(p) => format!(
            "stable: every pole has a negative real part (the slowest, {}, decays as e^({}))",
            crate::value::complex_text(p),
            rate(p.re)
        ),
        Stability::Marginal(p) => {
            format!(
                "marginally stable: the pole {} lies on the imaginary axis (no decay; not stable)",
                crate::value::complex_text(p)
            )
        }
        Stability::Unstable(p) => format!(
            "unstable: the pole {} lies in the right half-plane (grows as e^({}))",
            crate::value::complex_text(p),
            rate(p.re)
        ),
    };
    Ok(Value::Str(Rc::from(text.as_str())))
}

/// `−0.5t`, `t`, `−t`.
fn rate(r: f64) -> String {
    match r {
        1.0 => "t".into(),
        -1.0 => "-t".into(),
        _ => format!("{}t", format_number(r)),
    }
}

fn dcgain_fn(c: &mut Call) -> Result<Value, Diag> {
    tf_arg(c, 0)?.dcgain().map(Value::Num).map_err(|e| tf_error(c, 0, e))
}

fn sse_fn(c: &mut Call) -> Result<Value, Diag> {
    let order = match c.choice(1, &["step", "ramp", "parabola"], "step")? {
        "ramp" => 1,
        "parabola" => 2,
        _ => 0,
    };
    let e = tf_arg(c, 0)?.steady_state_error(order).map_err(|e| tf_error(c, 0, e))?;
    if e.is_infinite() {
        let input = ["step", "ramp", "parabola"][order];
        return Err(c
            .error_at(0, "robo::tf::invalid", format!("this loop cannot follow a {input}: its error grows without bound"), "too few integrators")
            .with_help(format!("following a {input} with a bounded error takes {order} integrator(s) in the open loop (poles at s = 0)")));
    }
    Ok(Value::Num(e))
}

/// The time a response is drawn over when none is given: 8 time constants of the slowest stable pole, else
/// 10 s.
fn default_duration(g: &Tf) -> f64 {
    match g.stability() {
        Stability::Stable(p) => (8.0 / -p.re).clamp(1e-3, 1e4),
        _ => 10.0,
    }
}

fn response(c: &Call, kind: ResponseKind) -> Result<Value, Diag> {
    let g = tf_arg(c, 0)?;
    let duration = if c.has(1) { positive(c, 1, "the duration")? } else { default_duration(&g) };
    let r = g.response(kind, duration).map_err(|e| tf_error(c, 0, e))?;
    let name = if kind == ResponseKind::Step { "step" } else { "impulse" };
    Ok(TrajValue::value(Trajectory::Response(Box::new(r)), name, None, true))
}

fn step_fn(c: &mut Call) -> Result<Value, Diag> {
    response(c, ResponseKind::Step)
}

fn impulse_fn(c: &mut Call) -> Result<Value, Diag> {
    response(c, ResponseKind::Impulse)
}

fn bode_fn(c: &mut Call) -> Result<Value, Diag> {
    let g = tf_arg(c, 0)?;
    let file = c.str(1)?;
    // the frequency range: two decades around the poles' and zeros' corner frequencies
    let corners: Vec<f64> = g.poles().iter().chain(g.zeros().iter()).map(|z| z.norm()).filter(|w| *w > 0.0).collect();
    let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = corners.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if corners.is_empty() { (0.01, 100.0) } else { (lo / 100.0, hi * 100.0) };
    let from = if c.has(2) { positive(c, 2, "the lowest frequency")? } else { lo };
    let to = if c.has(3) { positive(c, 3, "the highest frequency")? } else { hi };
    if to <= from {
        return Err(c.error_at(3, "robo::tf::invalid", "the highest frequency must be above the lowest", "to ≤ from"));
    }
    let n = 400;
    let omega: Vec<f64> = (0..n).map(|k| from * (to / from).powf(k as f64 / (n - 1) as f64)).collect();
    let (mag, phase) = tf::bode(&g, &omega);
    let svg = crate::plot::bode_svg(&omega, &mag, &phase, &crate::value::tf_text(&g, 0));
    c.write_file(1, svg.as_bytes(), "robo::plot::write")?;
    Ok(Value::Str(file))
}

fn time_var(c: &Call, i: usize) -> Result<String, Diag> {
    Ok(if c.has(i) { c.str(i)?.to_string() } else { "t".to_string() })
}

fn laplace_error(c: &Call, i: usize, e: LaplaceError) -> Diag {
    match e {
        LaplaceError::Symbol(n) => c
            .error_at(
                i,
                "robo::sym::unknown",
                format!("`{n}` has no value: the transform needs numbers besides the time `t`"),
                "a symbol",
            )
            .with_help(format!("substitute it first: laplace(subs(f, {n}: …))")),
        LaplaceError::Impulse(d) => c
            .error_at(
                i,
                "robo::tf::invalid",
                format!("this G is biproper: its inverse has the impulse {}·δ(t)", format_number(d)),
                "biproper",
            )
            .with_help(format!("ilaplace(G - {}) gives the rest", format_number(d))),
        LaplaceError::Improper => tf_error(c, i, TfError::Improper),
        LaplaceError::TooLarge => c
            .error_at(
                i,
                "robo::sym::size",
                "this transform is outside the table: a power of t above 50, or coefficients that overflow",
                "too large",
            )
            .with_help("the table covers tⁿ e^(at) sin/cos(ωt) with moderate n, a and ω"),
    }
}

fn laplace_fn(c: &mut Call) -> Result<Value, Diag> {
    let Some(f) = super::symbolic::as_sym(c, 0)?.scalar().cloned() else {
        return Err(c.error_at(0, "robo::type::argument", "laplace takes one expression, not a matrix", "a matrix"));
    };
    let t = time_var(c, 1)?;
    laplace::laplace(&f, &t).map(tf_value).map_err(|e| laplace_error(c, 0, e))
}

fn ilaplace_fn(c: &mut Call) -> Result<Value, Diag> {
    let g = tf_arg(c, 0)?;
    let t = time_var(c, 1)?;
    let f = laplace::ilaplace(&g, &t).map_err(|e| laplace_error(c, 0, e))?;
    Ok(crate::value::SymValue::Scalar(f).into_value())
}

const G: super::Param = p("G", PTy::Any, "a transfer function (a number is a static gain)");

/// The control-theory builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "tf",
        family: "control theory",
        forms: &[&[p("num", PTy::Any, "numerator coefficients, highest power first (or \"s\")"), opt("den", PTy::Any, "denominator coefficients, highest power first (default 1)")]],
        returns: RET_ANY,
        summary: "A transfer function N(s)/D(s) from coefficients, highest power first; `s = tf(\"s\")` is the Laplace variable, so `1 / (s^2 + 2*s + 1)` reads as on the slide. A static gain is a number.",
        example: "let s = tf(\"s\"); let G = 1 / (s^2 + 2*s + 1); G",
        reference: "lecture 5, Übertragungsfunktion",
        func: tf_fn,
    },
    Builtin {
        name: "pt1",
        family: "control theory",
        forms: &[&[p("K", PTy::Num, "the gain"), pd("T", PTy::Num, Dim::Time, "the time constant (s)")]],
        returns: RET_ANY,
        summary: "The first-order lag K/(Ts + 1).",
        example: "pt1(2, 0.5s)",
        reference: "lecture 5, Elementare Übertragungsglieder",
        func: pt1_fn,
    },
    Builtin {
        name: "pt2",
        family: "control theory",
        forms: &[&[p("K", PTy::Num, "the gain"), pd("T", PTy::Num, Dim::Time, "the time constant 1/ω₀ (s)"), p("D", PTy::Num, "the damping ratio ≥ 0")]],
        returns: RET_ANY,
        summary: "The second-order lag K/(T²s² + 2DTs + 1): oscillating for D < 1.",
        example: "pt2(1, 0.5s, 0.3)",
        reference: "lecture 5, Elementare Übertragungsglieder",
        func: pt2_fn,
    },
    Builtin {
        name: "integrator",
        family: "control theory",
        forms: &[&[opt("K", PTy::Num, "the gain (default 1)")]],
        returns: RET_ANY,
        summary: "The I element K/s.",
        example: "integrator(2)",
        reference: "lecture 5, Elementare Übertragungsglieder",
        func: integrator_fn,
    },
    Builtin {
        name: "differentiator",
        family: "control theory",
        forms: &[&[opt("K", PTy::Num, "the gain (default 1)")]],
        returns: RET_ANY,
        summary: "The D element K·s (improper on its own: use it inside a loop).",
        example: "differentiator(0.5)",
        reference: "lecture 5, Elementare Übertragungsglieder",
        func: differentiator_fn,
    },
    Builtin {
        name: "deadtime",
        family: "control theory",
        forms: &[&[pd("T", PTy::Num, Dim::Time, "the dead time (s)"), opt("order", PTy::Int, "the Padé order (default 3)")]],
        returns: RET_ANY,
        summary: "The dead time e^(−Ts) as its Padé approximation of the given order (an all-pass: |G(jω)| = 1).",
        example: "deadtime(0.1s, order: 2)",
        reference: "lecture 5, Totzeitglied",
        func: deadtime_fn,
    },
    Builtin {
        name: "pid_tf",
        family: "control theory",
        forms: &[&[opt("kp", PTy::Num, "proportional gain"), opt("ki", PTy::Num, "integral gain (1/s)"), opt("kd", PTy::Num, "derivative gain (s)")]],
        returns: RET_ANY,
        summary: "The PID controller Kp + Ki/s + Kd·s = (Kd s² + Kp s + Ki)/s; gains left out are 0.",
        example: "pid_tf(kp: 10, ki: 2, kd: 1)",
        reference: "lecture 5, PID-Regler",
        func: pid_tf_fn,
    },
    Builtin {
        name: "series",
        family: "control theory",
        forms: &[&[G, var("more", PTy::Any, "further transfer functions")]],
        returns: RET_ANY,
        summary: "The series connection G·H·…: the same as multiplying.",
        example: "series(pt1(1, 1s), integrator(2))",
        reference: "lecture 5, Umformregeln für Wirkungspläne",
        func: series_fn,
    },
    Builtin {
        name: "parallel",
        family: "control theory",
        forms: &[&[G, var("more", PTy::Any, "further transfer functions")]],
        returns: RET_ANY,
        summary: "The parallel connection G + H + …: the same as adding.",
        example: "parallel(pt1(1, 1s), 2)",
        reference: "lecture 5, Umformregeln für Wirkungspläne",
        func: parallel_fn,
    },
    Builtin {
        name: "feedback",
        family: "control theory",
        forms: &[&[G, opt("H", PTy::Any, "the feedback path (default 1: unity feedback)")]],
        returns: RET_ANY,
        summary: "The closed loop G/(1 + G·H) of negative feedback through H.",
        example: "feedback(pid_tf(kp: 10, ki: 2) * pt1(1, 1s))",
        reference: "lecture 5, Umformregeln für Wirkungspläne",
        func: feedback_fn,
    },
    Builtin {
        name: "pole",
        family: "control theory",
        forms: &[&[G]],
        returns: ret(Type::List),
        summary: "The poles (roots of the denominator), real ones as numbers and complex ones as complex numbers (fields .re, .im, .abs, .arg), sorted by real part.",
        example: "let s = tf(\"s\"); pole(1 / (s^2 + 2*s + 5))",
        reference: "lecture 5, Stabilität",
        func: pole_fn,
    },
    Builtin {
        name: "zero",
        family: "control theory",
        forms: &[&[G]],
        returns: ret(Type::List),
        summary: "The zeros (roots of the numerator).",
        example: "let s = tf(\"s\"); zero((s + 2) / (s^2 + 2*s + 5))",
        reference: "lecture 5, Stabilität",
        func: zero_fn,
    },
    Builtin {
        name: "is_stable",
        family: "control theory",
        forms: &[&[G]],
        returns: ret(Type::Bool),
        summary: "Whether every pole has a negative real part (a pole on the imaginary axis is not stable); `stability(G)` says why.",
        example: "is_stable(feedback(pid_tf(kp: 10, ki: 2) * pt1(1, 1s)))",
        reference: "lecture 5, Stabilität",
        func: is_stable_fn,
    },
    Builtin {
        name: "stability",
        family: "control theory",
        forms: &[&[G]],
        returns: ret(Type::Str),
        summary: "The verdict with its reason: stable (and the slowest pole), marginally stable, or unstable (and the pole in the right half-plane).",
        example: "let s = tf(\"s\"); stability(1 / (s^2 - 1))",
        reference: "lecture 5, Stabilität",
        func: stability_fn,
    },
    Builtin {
        name: "dcgain",
        family: "control theory",
        forms: &[&[G]],
        returns: ret(Type::Num),
        summary: "G(0): the final value of the step response of a stable system.",
        example: "dcgain(pt1(2, 1s))",
        reference: "lecture 5, Übertragungsfunktion",
        func: dcgain_fn,
    },
    Builtin {
        name: "steady_state_error",
        family: "control theory",
        forms: &[&[p("L", PTy::Any, "the open loop (controller times plant)"), opt("input", PTy::Str, "\"step\" (default), \"ramp\" or \"parabola\"")]],
        returns: ret(Type::Num),
        summary: "The lasting error of the unity negative-feedback loop around L: 1/(1 + Kp) for a step, 1/Kv for a ramp, 1/Ka for a parabola (0 with more integrators than needed; an error with too few).",
        example: "steady_state_error(pt1(4, 1s))",
        reference: "lecture 5, Vergleich von Reglern",
        func: sse_fn,
    },
    Builtin {
        name: "step",
        family: "control theory",
        forms: &[&[G, optd("for", PTy::Num, Dim::Time, "how long it is sampled and drawn (default 8 time constants of the slowest pole)")]],
        returns: ret(Type::Trajectory),
        summary: "The step response: r(t) is y(t), exact at any t (from the matrix exponential), r.velocity(t) its slope; sample(r, dt: …) and plot(r, \"file.svg\") as for moves (the column q is y).",
        example: "let r = step(pt2(1, 0.5s, 0.3), for: 5s); r(1s)",
        reference: "lecture 5, Sprungantwort",
        func: step_fn,
    },
    Builtin {
        name: "impulse",
        family: "control theory",
        forms: &[&[G, optd("for", PTy::Num, Dim::Time, "how long it is sampled and drawn")]],
        returns: ret(Type::Trajectory),
        summary: "The impulse response g(t), exact at any t (for a strictly proper G).",
        example: "impulse(pt1(1, 0.5s), for: 3s)(0.5s)",
        reference: "lecture 5, Übertragungsglieder",
        func: impulse_fn,
    },
    Builtin {
        name: "bode",
        family: "control theory",
        forms: &[&[
            G,
            p("file", PTy::Str, "the SVG file to write"),
            opt("from", PTy::Num, "the lowest frequency (rad/s; default two decades below the corners)"),
            opt("to", PTy::Num, "the highest frequency (rad/s)"),
        ]],
        returns: ret(Type::Str),
        summary: "Writes the Bode plot: magnitude in dB and phase in degrees over log ω, the corner frequencies marked.",
        example: "bode(pt2(1, 0.5s, 0.3), \"bode.svg\")",
        reference: "lecture 5, Frequenzgang",
        func: bode_fn,
    },
    Builtin {
        name: "laplace",
        family: "control theory",
        forms: &[&[p("f", PTy::Any, "an expression in t: constants, tⁿ, exp(a*t), sin(w*t), cos(w*t), their products and sums"), opt("var", PTy::Str, "the time variable's name (default \"t\")")]],
        returns: RET_ANY,
        summary: "The Laplace transform F(s) of the lecture's table (L{1} = 1/s, L{tⁿ} = n!/sⁿ⁺¹, L{e^(−at)} = 1/(s + a), sin, cos, linearity, products by product-to-sum), as a transfer function. The rules for derivatives and integrals: L{f'} = sF − f(0), L{∫f} = F/s.",
        example: "let t = sym(\"t\"); laplace(t * exp(-2 * t) + sin(3 * t))",
        reference: "lecture 5, Laplace-Transformation",
        func: laplace_fn,
    },
    Builtin {
        name: "ilaplace",
        family: "control theory",
        forms: &[&[G, opt("var", PTy::Str, "the time variable's name (default \"t\")")]],
        returns: RET_ANY,
        summary: "The inverse transform of a strictly proper G(s) by partial fractions: an expression in t (repeated poles give tᵏ e^(pt), complex pairs e^(at)(A cos ωt + B sin ωt)); equal to impulse(G) at every t.",
        example: "let s = tf(\"s\"); ilaplace(1 / ((s + 1) * (s + 2)))",
        reference: "lecture 5, Laplace-Transformation",
        func: ilaplace_fn,
    },
];
