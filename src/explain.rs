//! `robo explain CODE`: the long explanation of every diagnostic code, with an example that produces it.
//!
//! A test keeps this table complete (every code the source can emit has an entry, every entry's code is
//! emitted somewhere) and runs every example, checking that it produces its code.

/// The explanation of one code.
#[derive(Debug)]
pub struct Explanation {
    /// The code, `robo::name::unknown`.
    pub code: &'static str,
    /// What it means and how to fix it.
    pub text: &'static str,
    /// A script that produces it (run by the tests), when a script alone can.
    pub example: Option<&'static str>,
}

const fn e(code: &'static str, text: &'static str, example: &'static str) -> Explanation {
    Explanation { code, text, example: Some(example) }
}

const fn n(code: &'static str, text: &'static str) -> Explanation {
    Explanation { code, text, example: None }
}

/// Every code, by family.
pub static EXPLANATIONS: &[Explanation] = &[
    // ---- syntax
    e("robo::syntax", "The text is not a statement robo can read: a bracket not closed, an operator missing, a unit \
       written apart from its number (`30 deg`), single quotes for a string. The message says what was expected \
       at the caret; the help names the usual slip.", "let x = [1, 2"),
    n("robo::syntax::nesting", "Brackets nest deeper than 200 levels. Such input is rejected before parsing so \
       that no input can exhaust the stack; real scripts never come close. Example: 201 `(` before a number."),
    e("robo::syntax::overflow", "A number literal is too large for a 64-bit float (beyond about 1.8e308), so it \
       would be infinite. Write a smaller number; robo never lets an infinity in through a literal.", "let x = 1e309"),
    // ---- names, functions, calls
    e("robo::name::unknown", "A name is used that nothing binds: no `let`, function, robot, world, builtin or \
       constant of that name is in scope. Check the spelling (the help suggests the closest name) or bind it \
       first.", "let x = 1\ny + 1"),
    e("robo::name::unbound", "`NAME = value` rebinds an existing name; this one was never bound. Bind it first \
       with `let NAME = value`.", "x = 2"),
    e("robo::fn::nested", "A function is defined inside a block. Functions are defined at the top level of a \
       script, where every later statement can call them.", "for i in 1..2 { fn f(x) = x }"),
    e("robo::fn::duplicate_param", "A function names the same parameter twice; each parameter needs its own \
       name.", "fn f(x, x) = x"),
    e("robo::fn::no_value", "A function body `{ … }` ends with a statement, not with the expression whose value \
       the function returns. End the block with the value: `fn f(x) = { let y = x^2; y + 1 }`.",
       "fn f(x) = { let y = x }\nf(1)"),
    e("robo::call::arity", "A call passes more or fewer arguments than the function or builtin takes. The \
       message lists the forms it accepts (`robo help NAME` shows them with their parameters).", "rotz(1, 2, 3)"),
    e("robo::call::missing", "A required argument of a builtin is missing. Positional arguments fill the \
       parameters in order; keyword arguments (`vmax: 1`) name them.", "ptp(from: 0, vmax: 1, amax: 1)"),
    e("robo::call::keyword", "A keyword argument names no parameter of the builtin. The help lists its keywords \
       and suggests the closest.", "ptp(from: 0, to: 1, vmax: 1, amax: 1, vmx: 2)"),
    e("robo::call::duplicate", "The same parameter is given twice, by position and by keyword or by two \
       keywords.", "rotz(1, angle: 2)"),
    e("robo::call::depth", "Calls nest too deep: a recursive function without a case that returns without \
       calling itself, or a recursion deeper than the stack allows (100,000 calls). Give the recursion a base \
       case, or loop instead.", "fn f(n) = f(n + 1)\nf(1)"),
    e("robo::loop::outside", "`break` or `continue` stands outside a loop. They end or continue the innermost \
       `for` or `while` loop and mean nothing elsewhere.", "break"),
    // ---- types and values
    e("robo::type::argument", "An argument has a type the builtin does not take here: a vector where a pose is \
       expected, a number where a robot is. The message says what each parameter takes.", "fk(1, [0, 0])"),
    e("robo::type::operator", "An operator is applied to values it does not combine: a pose plus a vector, the \
       transpose of a pose, a string times a number. The help says what is meant to be written (`T * p` to \
       move a point, `inv(T)` to invert a pose).", "trans(1, 0, 0) + [1, 2, 3]"),
    e("robo::type::compare", "`≈` or `==` compares a vector with a matrix that is not a row or column of its \
       length: the shapes do not match. Compare values of one shape.", "check [1, 2] ≈ [[1, 2], [3, 4]]"),
    e("robo::type::condition", "An `if`, `while` or `check` needs true or false and got another value. Compare \
       explicitly: `x != 0`, `norm(v) > 1e-9`.", "if 1 { print 2 }"),
    e("robo::type::index", "A value is indexed that has no entries (a number, a robot), or with an index that \
       is not a number.", "let x = 5\nx[1]"),
    e("robo::type::loop", "`for` loops over a range `a..b`, a vector, a list or the rows of a matrix; this \
       value is none of those.", "for x in 5 { print x }"),
    e("robo::type::not_callable", "A value that is not a function is called. Multiplication is written with \
       `*`: `2 * (a + b)`, not `2(a + b)`; entries are indexed with square brackets.", "let x = 2\nx(3)"),
    e("robo::type::range", "A range `lo..hi` needs numbers at both ends.", "let r = [1, 2]..3"),
    e("robo::type::robot", "A robot block's `from OTHER` names something that is not a robot.",
       "let other = 5\nrobot r from other { }"),
    e("robo::type::pose", "A robot's `base` or `tool` is not a pose. Write them as poses: `base trans(0, 0, 0.5)`, \
       `tool trans(0, 0, 0.1) * rotx(180deg)`.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  tool [1, 2, 3]\n}"),
    e("robo::type::config", "A robot's named configuration `config NAME = …` is not a joint vector.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  config home = rotz(1)\n}"),
    e("robo::field::unknown", "`value.NAME` names a field the value does not have. The message lists its \
       fields (a pose has R, p and t; a robot n, limits, its configurations, …).", "trans(1, 2, 3).q"),
    e("robo::value::index", "An index is outside the value: robo counts from 1, and `v[0]` or `v[n + 1]` do \
       not exist.", "let v = [1, 2, 3]\nv[4]"),
    e("robo::value::integer", "A whole number was expected (a count, an index, a number of samples) and the \
       value has a fraction or is out of range.", "zeros(2.5)"),
    e("robo::value::size", "A vector or matrix has the wrong size for the operation: a joint vector with the \
       wrong number of joints, matrices whose shapes do not multiply.", "use \"robots/planar2\"\nfk(planar2, [1, 2, 3])"),
    e("robo::value::ragged", "A matrix literal has rows of different lengths. Every row of `[[…], […]]` needs \
       the same number of entries.", "[[1, 2], [3]]"),
    e("robo::value::empty", "An operation needs at least one entry and got an empty value.", "max([])"),
    e("robo::value::range", "A number is outside the range the parameter allows: an interpolation parameter \
       beyond 0..1, a non-positive step or time limit. The message says the allowed range.",
       "slerp(quat(1, 0, 0, 0), quat(0, 0, 0, 1), 2)"),
    e("robo::value::choice", "A string argument is not one of the words the builtin knows (a profile, a \
       method, a convention). The message lists them.", "ptp(from: 0, to: 1, vmax: 1, amax: 1, profile: \"square\")"),
    n("robo::value::nan", "A value that must be finite is NaN or infinite (a time, a sample time): every value \
       robo returns is finite, so such an input is an error naming where it came from. Arithmetic reports an \
       overflow first (`robo::math::not_finite`), so this is the guard behind it."),
    e("robo::value::tolerance", "A tolerance (`≈ … tol T`) must be a number ≥ 0.", "check 1 ≈ 1 tol -1"),
    e("robo::value::zero", "A zero vector or quaternion cannot be normalised: it has no direction.",
       "normalize([0, 0, 0])"),
    e("robo::value::zero_axis", "A rotation about a zero axis is undefined: give the axis a direction.",
       "rotation([0, 0, 0], 1)"),
    e("robo::value::not_rotation", "A 3×3 matrix given as a rotation is not one: RᵀR must be I and det R = 1 \
       (to 1e-6). Check the entries, or build it with rotx/roty/rotz.", "rotation([[1, 1, 0], [0, 1, 0], [0, 0, 1]])"),
    e("robo::value::not_pose", "A 4×4 matrix given as a pose is not a homogeneous transform: its last row must be \
       [0, 0, 0, 1] and its upper-left 3×3 a rotation.", "pose([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1, 1, 1, 1]])"),
    e("robo::value::not_unit", "A quaternion that stands for a rotation must have norm 1; normalise it first \
       with `normalize(q)`.", "slerp(quat(2, 0, 0, 0), quat(1, 0, 0, 0), 0.5)"),
    e("robo::value::not_symmetric", "`eig(m, true)` (the symmetric eigen decomposition) was given a matrix that \
       is not symmetric.", "eig([[1, 2], [0, 1]], true)"),
    e("robo::value::singular", "A matrix is singular (or numerically so) and cannot be inverted or solved with. \
       `pinv` gives the pseudoinverse.", "inv([[1, 2], [2, 4]])"),
    n("robo::value::svd", "The singular value decomposition (or the pseudoinverse built on it) did not \
       converge. It happens only for matrices whose entries span hundreds of orders of magnitude; scale the \
       matrix."),
    e("robo::value::complex", "The eigenvalues of this matrix are complex, and robo's `eig` returns real ones \
       only. Symmetric matrices always have real eigenvalues.", "eig([[0, -1], [1, 0]])"),
    e("robo::math::division_by_zero", "A division by zero (exactly zero), which would give an infinity or NaN.",
       "1 / 0"),
    e("robo::math::domain", "A function is called outside its domain: the square root or logarithm of a \
       negative number, acos of a number beyond ±1.", "sqrt(-1)"),
    e("robo::math::not_finite", "An operation on finite values gave an infinity or NaN (an overflow such as \
       1e308 * 10). robo reports it where it happens instead of printing `inf`.", "1e308 * 10"),
    // ---- units
    e("robo::unit::unknown", "A number has a suffix that is not a unit. Units are deg, rad, °, m, cm, mm, s, \
       ms, kg, g (`robo help units`).", "let x = 3km"),
    e("robo::unit::mismatch", "A quantity of one kind stands where another kind belongs: a length in an angle \
       column, an angle as a sphere's radius. Use the unit of the kind the place expects.",
       "world w { sphere radius: 30deg }"),
    e("robo::unit::bare_angle", "A warning: a plain number stands where an angle is expected and is large \
       enough to be degrees (`rotz(90)` turns 90 rad). Write `90deg`, or the value in rad.", "rotz(90)"),
    // ---- statements
    e("robo::set::unknown", "`set` names a setting that does not exist. The settings are listed in the help \
       (`set angles deg|rad`).", "set colour red"),
    e("robo::set::value", "The setting does not take this value.", "set angles grad"),
    e("robo::check::failed", "A `check` did not hold: the two sides differ by more than the tolerance, or the \
       condition is false. The run goes on; `robo run` exits with 1 at the end.", "check 1 + 1 == 3"),
    e("robo::use::not_found", "`use \"path\"` found no file: none next to the script (`.robo` is added), none in \
       the standard library. The message says what was looked for; the help lists the stdlib files.",
       "use \"robots/nosuch\""),
    n("robo::use::read", "The file of a `use` exists but could not be read (permissions, not text). Example: \
       `use \"locked\"` where locked.robo is not readable."),
    n("robo::use::cycle", "Files `use` each other in a circle (a uses b, b uses a). Move what both need into a \
       third file that both use. Example: a.robo holds `use \"b\"` and b.robo holds `use \"a\"`."),
    e("robo::use::nested", "`use` stands inside a block. It loads a file into the script's top-level scope and \
       stands at the top level.", "for i in 1..2 { use \"robots/planar2\" }"),
    // ---- robots
    e("robo::robot::nested", "A robot is defined inside a block; robots are defined at the top level (or at \
       the top of an exercise).", "for i in 1..2 { robot r { } }"),
    e("robo::robot::empty", "A robot block has neither a DH table nor a `from`: it has no chain.", "robot r { }"),
    e("robo::robot::from", "A robot block has two DH tables, or a DH table besides `from OTHER`: it takes its \
       chain from one of them only.",
       "use \"robots/planar2\"\nrobot r from planar2 {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n}"),
    e("robo::robot::config", "A named configuration has the wrong number of values for the robot's joints.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  config home = [0, 0]\n}"),
    e("robo::robot::gravity", "A robot's `gravity` is a vector of three numbers (m/s² in the base frame).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  gravity 9.81\n}"),
    e("robo::robot::collision", "A robot's `collision` item is `collision radius r` with r a length ≥ 0.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  collision radius -1\n}"),
    e("robo::dh::convention", "A DH table's convention is `standard` or `modified`.",
       "robot r {\n  dh sideways {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n}"),
    e("robo::dh::empty", "A DH table has a header but no rows.", "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n  }\n}"),
    e("robo::dh::column", "A DH table's header names a column robo does not know. The columns are theta, d, a, \
       alpha, and optionally limits, vmax, amax, offset.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha | colour |\n    | q1 | 0 | 1 | 0 | 1 |\n  }\n}"),
    e("robo::dh::missing_column", "A DH table lacks one of theta, d, a, alpha.",
       "robot r {\n  dh standard {\n    | theta | d | a |\n    | q1 | 0 | 1 |\n  }\n}"),
    e("robo::dh::row_length", "A DH row has a different number of cells than the header.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 |\n  }\n}"),
    e("robo::dh::cell", "A DH cell is not a number (or a joint variable in the θ or d column).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | [1, 2] | 0 |\n  }\n}"),
    e("robo::dh::variable_column", "A joint variable stands in the a or α column. Joint variables move θ \
       (revolute) or d (prismatic); a and α are constants of the link.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | 0 | 0 | q1 | 0 |\n  }\n}"),
    e("robo::dh::two_variables", "A row has joint variables in both θ and d. One row is one joint: revolute \
       (θ) or prismatic (d).", "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | q2 | 1 | 0 |\n  }\n}"),
    e("robo::dh::no_joints", "A DH table has no joint variable in any row: the chain cannot move.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | 0 | 0 | 1 | 0 |\n  }\n}"),
    n("robo::dh::invalid", "The DH table's values are accepted one by one but do not make a chain (the engine \
       refuses the table); the message quotes why."),
    e("robo::dh::limits", "A joint's limits are a range `lo..hi` with lo ≤ hi.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha | limits |\n    | q1 | 0 | 1 | 0 | 2..1 |\n  }\n}"),
    e("robo::dh::limits_unit", "A revolute joint's limits are angles, a prismatic joint's are lengths.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha | limits |\n    | q1 | 0 | 1 | 0 | 0m..1m |\n  }\n}"),
    e("robo::dh::rate", "A joint's vmax or amax is a number > 0.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha | vmax |\n    | q1 | 0 | 1 | 0 | -1 |\n  }\n}"),
    e("robo::dh::none", "The robot has no DH table (it came from a URDF), and this needs one: `dh_matrix`, \
       `.modified`.", "let r = urdf(\"robots/ur5.urdf\")\ndh_matrix(r, 1, [0, 0, 0, 0, 0, 0])"),
    e("robo::tf::invalid", "A transfer function cannot be built or used this way: a zero denominator, a time \
       constant that is not positive, the response of an improper system (more zeros than poles: a PID's pure D part \
       on its own), the DC gain of an integrator, or the steady state of an unstable loop. The message says which.",
       "let s = tf(\"s\")\nstep(s + 1)"),
    e("robo::sym::unsupported", "The symbolic layer keeps expressions as polynomials in symbols, sines and cosines \
       of constant multiples of symbols and their sums, and exponentials: what DH products, Jacobians and Lagrange's \
       equations need. Division by a symbol, roots, tan, and sin of a product of symbols leave that form. Divide by \
       numbers, or substitute numbers first with subs(…).", "let x = sym(\"x\")\nsin(x * x)"),
    e("robo::sym::robot", "The robot has DH or dynamics cells bound to symbols, so its numbers are not known and a \
       numeric algorithm (fk with q, rne, ik, plan) cannot run on it. Derive symbolically (fk(robot), \
       jacobian(robot), lagrange(robot)) and substitute values with subs(…), or build the robot with numbers.",
       "let l1 = sym(\"l1\")\nrobot r {\n  dh standard {\n    | theta | d | a  | alpha |\n    | q1    | 0 | l1 | 0     |\n  }\n}\nfk(r, [0])"),
    e("robo::sym::name", "A symbol is named like a variable: a letter, then letters, digits or _. Names that end in \
       digits print with subscripts (l1 → l₁), `qd1` and `qdd1` as q̇₁ and q̈₁, Greek names as letters.",
       "sym(\"2x\")"),
    e("robo::sym::unknown", "subs(…) was given a name the expression does not contain: usually a typo, or a symbol \
       that already cancelled. The help lists the symbols it has. Joint values (q1, qd1, qdd1, …) may be given whether \
       or not an entry depends on them, and `q: [..]`, `qd: [..]` and `qdd: [..]` set q1, q2, … at once.", "let l1 = sym(\"l1\")\nsubs(2 * l1, l: 1)"),
    e("robo::sym::variable", "diff(e, x) differentiates by one symbol: give its name as a string or the symbol value \
       itself, not an expression.", "let x = sym(\"x\")\ndiff(x^2, 2 * x)"),
    e("robo::sym::size", "Symbolic results grow quickly: equations of motion with the number of joints, a power \
       (a₁ + … + aₙ)ᵏ with n and k. robo refuses a product that would form more than 200 000 term products, a \
       power of more than 10 000 terms (or that much work), and Lagrange's equations beyond six joints. Substitute numbers for some \
       symbols first, or let rne, mass_matrix and fdyn give the numbers.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n    | q2 | 0 | 1 | 0 |\n    | q3 | 0 | 1 | 0 |\n    | q4 | 0 | 1 | 0 |\n    | q5 | 0 | 1 | 0 |\n    | q6 | 0 | 1 | 0 |\n    | q7 | 0 | 1 | 0 |\n  }\n}\nlagrange(r)"),
    e("robo::type::subs", "subs(…) replaces a symbol by a number or by an expression; a vector or matrix cannot stand \
       for one symbol. For the joint vector write q: [..] (q1, q2, … at once).", "let x = sym(\"x\")\nsubs(x, x: \"one\")"),
    e("robo::dynamics::none", "The robot has no dynamics table, and this needs masses and inertias: rne, \
       mass_matrix, fdyn, simulate. Add `dynamics { | link | mass | com | inertia | … }`.",
       "use \"robots/planar2\"\nmass_matrix(planar2, [0, 0])"),
    e("robo::dynamics::column", "A dynamics table's header names a column robo does not know (link, mass, com, \
       inertia, Jm, G, B, Tc).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass | colour |\n    | 1 | 1 | 2 |\n  }\n}"),
    e("robo::dynamics::missing_column", "A dynamics table lacks link or mass.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | com |\n    | 1 | [0, 0, 0] |\n  }\n}"),
    e("robo::dynamics::row_length", "A dynamics row has a different number of cells than the header.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass |\n    | 1 |\n  }\n}"),
    e("robo::dynamics::link", "A dynamics row names a link the chain does not have (links count from 1).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass |\n    | 5 | 1 |\n  }\n}"),
    e("robo::dynamics::mass", "A link's mass is a number ≥ 0 (kg).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass |\n    | 1 | -1 |\n  }\n}"),
    e("robo::dynamics::com", "A link's centre of mass is a vector of three lengths in the link frame.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass | com |\n    | 1 | 1 | [0, 0] |\n  }\n}"),
    e("robo::dynamics::inertia", "A link's inertia is [Ixx, Iyy, Izz], six values [Ixx, Iyy, Izz, Ixy, Iyz, \
       Ixz] or a symmetric 3×3 matrix about the centre of mass.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass | inertia |\n    | 1 | 1 | [1, 2] |\n  }\n}"),
    e("robo::dynamics::triangle", "A warning: the principal moments of an inertia violate the triangle \
       inequality (Ixx + Iyy ≥ Izz and its permutations), which no physical body does.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass | inertia |\n    | 1 | 1 | [1, 1, 5] |\n  }\n}"),
    e("robo::dynamics::singular", "The mass matrix is singular at this q (a link without mass or inertia that \
       a joint moves), so forward dynamics has no solution.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass |\n    | 1 | 0 |\n  }\n}\nfdyn(r, [0], [0], [1])"),
    e("robo::dynamics::cell", "A dynamics cell is not a number (a mass) or a vector (a centre of mass, an \
       inertia).",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass |\n    | 1 | \"heavy\" |\n  }\n}"),
    // ---- kinematics
    n("robo::kinematics", "The kinematics engine refused a request the builtin had already checked (an \
       internal inconsistency). Please report the script that produces it."),
    e("robo::kinematics::singular", "The force ellipsoid needs the inverse of J Jᵀ, and the Jacobian is singular \
       at this q (the arm stretched, a wrist aligned). Move away from the singular configuration.",
       "use \"robots/planar2\"\nellipsoid(planar2, [0, 0], \"force\")"),
    e("robo::kinematics::not_square", "The \"det\" manipulability measure needs a square Jacobian (as many task \
       rows as joints); use the default measure (Yoshikawa's √det(J Jᵀ)) otherwise.",
       "robot r {\n  dh standard {\n    | theta | d   | a | alpha |\n    | q1    | 0.3 | 0 | 90deg |\n    | q2    | 0   | 1 | 0     |\n  }\n}\nmanipulability(r, [0.3, 0.5], \"det\")"),
    e("robo::euler::convention", "An Euler convention is three axis letters with no two neighbours equal \
       (zyz, zxz, xyz, …).", "euler(\"zzx\", 1, 2, 3)"),
    e("robo::euler::gimbal_lock", "A warning: the rotation is at a gimbal lock of the convention (the middle \
       angle is 0 or ±90°), where the first and last angle are not unique; robo sets the last to 0.",
       "euler(rotx(90deg) * roty(90deg), \"xyz\")"),
    e("robo::ik::no_solution", "Numerical IK did not converge from any of its starts within its iterations. \
       The message says why (the joint limits, a singular end); try another start (`q0:`), more `max_iter:` or \
       another `method:`.", "use \"robots/puma560\"\nik(puma560, fk(puma560, puma560.qn), max_iter: 1)"),
    e("robo::ik::unreachable", "Closed-form IK: the target is out of the arm's reach. The message says by how \
       far.", "use \"robots/planar2\"\nik_all(planar2, [5, 0, 0])"),
    e("robo::ik::boundary", "Closed-form IK: the target lies on the boundary of the workspace (the arm fully \
       stretched or folded), where the two branches meet.", "use \"robots/planar2\"\nik_all(planar2, [1.8, 0, 0])"),
    e("robo::ik::limits", "IK found solutions, but none within the joint limits.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha | limits |\n    | q1 | 0 | 1 | 0 | -10deg..10deg |\n    | q2 | 0 | 1 | 0 | -10deg..10deg |\n  }\n}\nik_all(r, [0, 1.5, 0])"),
    e("robo::ik::infinite", "A warning of closed-form IK: the target has infinitely many solutions (a point on \
       the first joint's axis, a wrist point on the first axis), and robo returns some of them.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n    | q2 | 0 | 1 | 0 |\n  }\n}\nik_all(r, [0, 0, 0])"),
    // ---- control and simulation
    n("robo::control", "A controller or torque function could not call back into the script at this point \
       (an internal limitation); please report the script."),
    e("robo::control::gains", "A controller's gains are numbers or one per joint of the simulated robot.",
       "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qz, for: 0.01, dt: 1ms, control: pid(kp: [1, 2], ki: 0, kd: 0, target: puma560.qz))"),
    e("robo::control::target", "A controller's target is a joint vector of the robot's length or a function of \
       t giving one.", "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qz, for: 0.01, dt: 1ms, control: pid(kp: 1, ki: 0, kd: 0, target: [0, 0]))"),
    e("robo::control::limit", "A controller's torque limit is a number or one per joint.",
       "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qz, for: 0.01, dt: 1ms, control: pid(kp: 1, ki: 0, kd: 0, target: puma560.qz, limit: [1, 2]))"),
    e("robo::control::torque", "A simulation's torque is a vector of one torque per joint, a number, or a \
       function of (t, q, qd).", "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qz, for: 0.01, dt: 1ms, torque: \"none\")"),
    e("robo::simulate::failed", "The simulation stopped: a state became infinite (a time step too large for \
       stiff gains) or the dynamics could not be solved. The message says when and why; reduce `dt:`.",
       "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qn, for: 1, dt: 0.1, control: pid(kp: 1e12, ki: 0, kd: 0, target: puma560.qz))"),
    // ---- trajectories
    e("robo::trajectory::no_motion", "A Cartesian move goes nowhere: its start and end are the same pose.",
       "use \"robots/puma560\"\nlin(puma560, from: puma560.qn, to: fk(puma560, puma560.qn), v: 0.2, a: 1)"),
    e("robo::trajectory::limits", "A move's vmax or amax is missing or not > 0, and the robot gives none.",
       "ptp(from: 0, to: 1, vmax: 0, amax: 1)"),
    e("robo::trajectory::duration", "A requested duration is shorter than the limits allow or not > 0.",
       "ptp(from: 0, to: 10, vmax: 1, amax: 1, duration: 1)"),
    e("robo::trajectory::ends", "A spline with natural ends (zero acceleration) takes no end velocities.",
       "spline([0, 1, 2], ends: \"natural\", v0: 1)"),
    e("robo::trajectory::points", "A spline or Bézier curve needs at least two points, all of one size.",
       "spline([1])"),
    e("robo::trajectory::times", "A spline's times must rise strictly and match its points.",
       "spline([0, 1, 2], times: [0, 2, 1])"),
    e("robo::trajectory::samples", "A Cartesian move is solved by IK at each of its samples, at most 1,000,000.",
       "use \"robots/puma560\"\nlin(puma560, from: puma560.qn, to: trans(0, 0.1, 0) * fk(puma560, puma560.qn), v: 0.2, a: 1, samples: 2000000)"),
    e("robo::trajectory::dt", "A time step must be > 0 and smaller than the move.",
       "sample(ptp(from: 0, to: 1, vmax: 1, amax: 1), dt: 0)"),
    e("robo::trajectory::pose", "`m.pose(t)` needs a move of a robot (ptp of a robot, lin, circ); a joint move \
       without a robot has no tool pose.", "ptp(from: 0, to: 1, vmax: 1, amax: 1).pose(0.5)"),
    e("robo::trajectory::robot", "The Cartesian moves of a sequence belong to different robots, or mix moves to \
       poses with moves to points.",
       "use \"robots/planar2\"\nrobot twin from planar2 { }\nlet a = lin(planar2, from: [0.3, 0.3], to: trans(1.2, 0.5, 0), v: 0.2, a: 1)\nsequence([a, lin(twin, from: trans(1.2, 0.5, 0), to: trans(1.0, 0.8, 0), v: 0.2, a: 1)])"),
    e("robo::trajectory::circle", "A circular move needs three points that are not on a line.",
       "use \"robots/planar2\"\ncirc(planar2, from: trans(1, 0, 0), via: trans(1.2, 0, 0), to: trans(1.4, 0, 0), v: 0.1, a: 1)"),
    e("robo::trajectory::zone", "A blending zone is a radius ≥ 0.",
       "sequence([ptp(from: 0, to: 1, vmax: 1, amax: 1), ptp(from: 1, to: 2, vmax: 1, amax: 1)], zone: -1)"),
    e("robo::trajectory::gap", "The moves of a sequence do not join: one starts where the previous one does \
       not end.", "sequence([ptp(from: 0, to: 1, vmax: 1, amax: 1), ptp(from: 2, to: 3, vmax: 1, amax: 1)])"),
    n("robo::trajectory::follow", "A Cartesian move, or the blend of two in a sequence, cannot be followed by IK \
       at some time: the path passes a singularity, the joint limits, or a jump between IK branches. The \
       message says when and why. (A single LIN or CIRC that cannot be followed is refused when it is made, as \
       `robo::trajectory::unreachable`.)"),
    e("robo::trajectory::unreachable", "A point of a Cartesian move lies outside the robot's reach.",
       "use \"robots/planar2\"\nlin(planar2, from: trans(1, 0.5, 0), to: trans(5, 0, 0), v: 0.5, a: 1)"),
    e("robo::trajectory::boundary", "A PTP move's start or end velocity (`v0:`, `v1:`) is above vmax, points \
       against the move, or cannot be reached within the move's distance at amax.",
       "ptp(from: 0, to: 1, vmax: 1, amax: 1, v0: 2)"),
    e("robo::trajectory::joint_limits", "A warning: a robot's move starts or ends outside its joint limits. \
       `check_limits(robot, m)` lists every violation along the move.",
       "use \"robots/planar2\"\nptp(planar2, from: [0, 0], to: [3, 0])"),
    // ---- worlds, collision, planning
    e("robo::world::nested", "A world is defined inside a block; worlds stand at the top level.",
       "for i in 1..2 { world w { } }"),
    e("robo::world::solid", "A world item names no solid robo knows: box, sphere, cylinder, capsule (mesh is \
       refused until meshes are supported).", "world w { cone radius: 1 }"),
    e("robo::world::missing", "A solid lacks a setting it needs: a box its size, a sphere its radius, a \
       cylinder its radius and height.", "world w { sphere at: trans(1, 0, 0) }"),
    e("robo::world::setting", "A solid is given a setting it does not take, or a file name it does not use.",
       "world w { sphere radius: 1 size: [1, 1, 1] }"),
    e("robo::world::size", "A solid's size, radius or height is a length > 0 (a box's size three of them).",
       "world w { box size: [1, -1, 1] }"),
    e("robo::world::mesh", "A mesh obstacle is read from an STL file (binary or ASCII) next to the script, \
       `mesh \"part.stl\" at: POSE scale: 0.001` (a number or [x, y, z], for files in millimetres), and counts as \
       the convex hull of its vertices. The file must exist, be STL, and span a volume (a flat mesh has no \
       hull).", "world w { mesh \"part.obj\" }"),
    e("robo::collision::empty", "A world without obstacles has no clearance and nothing closest.",
       "use \"robots/planar2\"\nworld w { }\ndistance(planar2, w, [0, 0])"),
    n("robo::collision::mesh", "The robot's URDF names a collision mesh that `urdf` could not read (it warned \
       which: a missing file, or neither STL nor COLLADA). The robot serves kinematics and dynamics, but a \
       collision check would miss that link, so it is refused. Example: `collides(urdf(\"arm.urdf\"), w, q)` \
       with `arm.urdf` naming a mesh that is not there. Put the file where the URDF names it."),
    n("robo::urdf::mesh", "A warning of `urdf`: a collision mesh of the URDF could not be read (a missing file, \
       an unreadable one, neither STL nor COLLADA, or a flat one). Collision checks with the robot are then \
       refused (robo::collision::mesh); meshes that are read count as their convex hulls."),
    e("robo::plan::collision", "The start or the goal of a plan collides: the message says which link meets \
       which obstacle, where and how deep.",
       "use \"robots/planar2\"\nworld w { sphere radius: 0.3 at: trans(1.8, 0, 0) }\nplan(planar2, in: w, from: [0, 0], to: [90deg, 0])"),
    e("robo::plan::limits", "The start or the goal of a plan is outside the joint limits.",
       "use \"robots/planar2\"\nworld w { sphere radius: 0.1 at: trans(5, 0, 0) }\nplan(planar2, in: w, from: [0, 0], to: [3, 0])"),
    e("robo::plan::unbounded", "A prismatic joint has no limits, so the planner has no interval to sample.",
       "robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | 0 | q1 | 0 | 0 |\n  }\n}\nworld w { sphere radius: 0.1 at: trans(5, 0, 0) }\nplan(r, in: w, from: [0], to: [1])"),
    e("robo::plan::not_found", "The planner found no path within its iterations or time. Allow more \
       `max_iterations:` or `time:`, try another `seed:`, or check that start and goal are connected at all.",
       "use \"robots/planar2\"\nworld w { sphere radius: 0.1 at: trans(1.2, 0.9, 0) }\nplan(planar2, in: w, from: [0, 0], to: [90deg, 0], max_iterations: 1)"),
    e("robo::plan::roadmap", "A roadmap is queried by `planner: \"prm\"` for the robot and world it was built \
       for, and a dynamic one (`roadmap(…, voxel: 5cm)`) by `planner: \"drm\"` for its robot in any world; this \
       one was built for another robot or world, has no voxel map, or is given to another planner. Build one \
       with `roadmap(robot, in: world)`.",
       "use \"robots/planar2\"\nworld a { sphere radius: 0.1 at: trans(1.2, 0.9, 0) }\nworld b { sphere radius: 0.1 at: trans(1.2, 0.9, 0) }\nlet rm = roadmap(planar2, in: a, samples: 50)\nplan(planar2, in: b, from: [0, 0], to: [1, 0], planner: \"prm\", roadmap: rm)"),
    e("robo::plan::constraint", "`planner: \"constrained\"` keeps what the start holds (its tool height or another \
       coordinate with `hold: \"x\"`, or its orientation with `hold: \"orientation\"`) at every waypoint, within \
       `tol:`. A goal that does not hold it cannot be reached on the constraint: give one whose tool has the \
       start's height or orientation (inverse kinematics with that pose finds one).",
       "use \"robots/planar2\"\nworld w { sphere radius: 0.1 at: trans(-1.2, -0.9, 0) }\nplan(planar2, in: w, from: [0, 0], to: [20deg, 40deg], planner: \"constrained\", hold: \"orientation\")"),
    e("robo::plan::self_collision", "With `self_collision: true`, links that are not neighbours in the chain (and \
       do not already touch at q = 0) must keep apart, at the start and the goal as everywhere between. This \
       start or goal folds the arm onto itself: the two links named meet.",
       "use \"robots/planar3\"\nworld w { sphere radius: 0.1 at: trans(3, 3, 0) }\nplan(planar3, in: w, from: [0, 150deg, 150deg], to: [1, 0, 0], self_collision: true)"),
    e("robo::plan::option", "Some options of `plan` belong to one planner: `hold:`, `projection:` and `tol:` to \
       `\"constrained\"`, `margin:` to `\"drm\"`. Given to another planner they would do nothing, so they are \
       refused: name the planner, or leave the option out.",
       "use \"robots/planar2\"\nworld w { sphere radius: 0.1 at: trans(1.2, 0.9, 0) }\nplan(planar2, in: w, from: [0, 0], to: [1, 0], margin: 5cm)"),
    e("robo::plan::cspace", "`cspace` draws the configuration space of a two-joint arm (a plane of joint values); \
       for more joints it would be a grid of too many dimensions to draw. Plan with `plan`, and ask single \
       configurations with `collides`.",
       "use \"robots/puma560\"\nworld w { sphere radius: 0.1 at: trans(1, 0, 0) }\ncspace(puma560, w)"),
    // ---- 2-D maps
    e("robo::map::item", "A map holds `size [w, h]` (once: the map is the rectangle [0, w] × [0, h]), \
       `polygon [[x1, y1], [x2, y2], …]` (three corners or more, in order) and `circle center: [x, y] radius: r`. \
       This item is none of them, lacks its value or a setting, or has one it does not take.",
       "map m { size [10, 10]; square [[1, 1], [2, 2]] }"),
    e("robo::map::shape", "A map's shape is not a shape: a size or radius that is not > 0, a polygon of fewer \
       than three corners, with no area (its corners on one line) or whose sides cross each other (split it \
       into two polygons).", "map m { size [10, 10]; polygon [[1, 1], [3, 3], [3, 1], [1, 3]] }"),
    e("robo::map::outside", "The start or goal of a map method lies outside the map: a map is the rectangle \
       [0, w] × [0, h] of its `size [w, h]`.",
       "map m { size [10, 10] }\nastar(m, from: [1, 1], to: [12, 5])"),
    e("robo::map::blocked", "The start or goal of a map method is not free: it lies inside an obstacle, or (with \
       `inflate: r`, a disc robot) closer than r to an obstacle or the map's border. The message names which.",
       "map m { size [10, 10]; circle center: [5, 5] radius: 1 }\nvisibility_graph(m, from: [5, 5.5], to: [9, 9])"),
    e("robo::map::coarse", "The start or goal is free, but the grid cell (or smallest quadtree cell) it lies in \
       touches an obstacle, so the cells cannot reach it. Smaller cells (`resolution:`, `min_size:`) can.",
       "map m { size [10, 10]; polygon [[2, 2], [4, 2], [4, 4], [2, 4]] }\nastar(m, from: [1.95, 3], to: [9, 9], resolution: 0.3)"),
    e("robo::map::unreachable", "The map method found no way from the start to the goal: the obstacles (grown by \
       `inflate:`) wall the goal off, or the cells are too coarse to pass a narrow gap.",
       "map m { size [10, 10]; polygon [[6, 6], [10, 6], [10, 7], [6, 7]]; polygon [[6, 6], [7, 6], [7, 10], [6, 10]] }\nastar(m, from: [1, 1], to: [9, 9])"),
    e("robo::map::resolution", "The resolution asks for more cells than robo builds (a slip such as `resolution: \
       1e-6` would take the machine's memory). Use coarser cells.",
       "map m { size [10, 10] }\nastar(m, from: [1, 1], to: [9, 9], resolution: 0.0001)"),
    e("robo::map::inflate", "The exact cell decomposition (vertical trapezoids) is built for a point robot. For a \
       disc robot use the approximate one, which grows the obstacles: `resolution:` with `inflate:`.",
       "map m { size [10, 10] }\ncell_decomposition(m, from: [1, 1], to: [9, 9], inflate: 0.2)"),
    e("robo::map::local_minimum", "A warning: the potential field stopped before the goal, in a local minimum \
       of the potential (the obstacles push back as hard as the goal pulls, as in front of a U), or after \
       `max_steps:`. The path so far is returned with `.reached` false and the script goes on. Methods that \
       search (astar, visibility_graph, voronoi, cells) do not get stuck.",
       "map m { size [10, 10]; polygon [[4, 3], [7, 3], [7, 7], [4, 7], [4, 6], [6, 6], [6, 4], [4, 4]] }\npotential_field(m, from: [5, 5], to: [9, 5]).reached"),
    // ---- plots, files, I/O
    n("robo::plot", "A plot could not be drawn (the engine refused the arm's frames or an ellipse); the \
       message quotes why. Please report the script."),
    e("robo::plot::format", "Plots are written as SVG: the file name ends in `.svg`.",
       "use \"robots/planar2\"\nplot(planar2, [0, 0], \"arm.png\")"),
    n("robo::plot::write", "A plot could not be written (the folder does not exist, no permission). Example: \
       `plot(arm, q, \"no/such/folder/arm.svg\")`."),
    n("robo::io", "The command could not read a file it was given: it does not exist, is not a regular file, \
       or is larger than 64 MB. Example: `robo run nosuch.robo`."),
    n("robo::io::utf8", "The script on standard input is not UTF-8 text. Example: `head -c 100 /dev/urandom | \
       robo run -`."),
    n("robo::io::read", "A file a script names (a CSV, a URDF) could not be read. Example: \
       `urdf(\"missing.urdf\")`."),
    n("robo::io::write", "A file could not be written: the folder does not exist, or there is no permission. \
       Example: `write_csv(t, \"no/such/folder/t.csv\")`."),
    e("robo::io::refused", "A write would overwrite a `.robo` script or a file the run read, or land outside \
       the folder writes go to (the script's folder, or `--out`). Write elsewhere, or run with `--allow-write` \
       for writes outside.", "write_csv(sample(ptp(from: 0, to: 1, vmax: 1, amax: 1), n: 3), \"notes.robo\")"),
    n("robo::io::not_found", "`robo test` was given a file or folder that does not exist. Example: \
       `robo test nosuch/`."),
    n("robo::io::closed", "The output was closed while a value was being printed (`robo run x | head -1`). The \
       run stops quietly; this code never reaches the terminal."),
    n("robo::test::none", "`robo test` found no .robo files under the paths it was given. Example: `robo test \
       empty_folder/`."),
    n("robo::repl", "A REPL command (`:load`, `:type`, …) was used wrongly, or its file could not be read. \
       Example: `:load` without a file name."),
    // ---- URDF
    n("robo::urdf::read", "The URDF file could not be read. Example: `urdf(\"missing.urdf\")`."),
    n("robo::urdf::parse", "The URDF file is not valid URDF XML; the message quotes the parser. Example: a file \
       holding `<robot>` without a name."),
    n("robo::urdf::root", "The URDF has no root link (every link is some joint's child) or several. Example: \
       joints a→b and b→a."),
    n("robo::urdf::cycle", "The URDF's joints form a cycle, so there is no chain from the root to the tip. \
       Example: an isolated root plus joints b→c, c→b, with `tip: \"c\"`."),
    n("robo::urdf::leaves", "The URDF's tree has several leaves, and no `tip:` says which chain to take. \
       Example: a hand with five fingers; give `urdf(\"hand.urdf\", tip: \"index_tip\")`."),
    n("robo::urdf::tip", "The `tip:` link does not exist in the URDF, or no chain leads to it from the root. \
       Example: `urdf(\"ur5.urdf\", tip: \"nosuch\")`."),
    n("robo::urdf::link", "A URDF joint names a parent or child link the file does not define."),
    n("robo::urdf::joint_type", "A URDF joint has a type robo's chains do not move (floating, planar); fixed, \
       revolute, continuous and prismatic are supported."),
    n("robo::urdf::axis", "A URDF joint's axis is zero. Example: `<axis xyz=\"0 0 0\"/>`."),
    n("robo::urdf::not_finite", "A URDF number is not finite (`inf`, `nan`, 1e400). Example: `<axis xyz=\"0 0 \
       -inf\"/>`."),
    n("robo::urdf::no_joints", "The chain from the root to the tip has no moving joint."),
    // ---- limits and the sandbox
    n("robo::limit::time", "The run reached its wall-time limit (`--timeout`, 10 s in the sandbox and when \
       grading), at the loop or call that was running. A loop that does not end? Example: `robo run --timeout \
       1s` of `while true { }`."),
    n("robo::limit::steps", "The run reached its step limit (`--max-steps N`, 10⁹ in the sandbox): loop \
       iterations, calls, IK attempts, simulation steps and samples count. Example: `robo run --max-steps 10` \
       of `for i in 1..100 { }`."),
    e("robo::limit::size", "A value would hold more numbers than one value may (10⁸, 10⁷ in the sandbox), or a \
       sandboxed run has made more than 2·10⁸ numbers in all. Make it smaller.", "zeros(100000, 100000)"),
    n("robo::limit::interrupt", "Ctrl-C stopped the run. In the REPL the bindings made before stay; `robo run` \
       exits with 130."),
    n("robo::sandbox::read", "A sandboxed run (`robo run --sandbox`, every answers file of `robo grade`) reads \
       only files inside its own folder and the standard library. Example: `use \"../../etc/passwd\"`."),
    n("robo::sandbox::write", "A sandboxed run writes no files: `plot` and `write_csv` are refused. Example: \
       `plot(arm, q, \"arm.svg\")` in an answers file."),
    // ---- exercises and grading
    e("robo::exercise::outside", "`task` and `param` stand inside an `exercise \"title\" { … }` block of a \
       solution sheet.", "task a \"x\" = 1"),
    e("robo::exercise::nested", "An exercise stands at the top level of a solution file, not inside a block or \
       another exercise.", "exercise \"A\" {\n  exercise \"B\" { }\n}"),
    e("robo::exercise::choose", "`choose(…)` draws a personal parameter and stands alone as the value of \
       `param NAME = …` in an exercise; a range needs `step:` and must not be empty.", "let L = choose([1, 2])"),
    e("robo::task::duplicate", "Two tasks of an exercise have the same id; answers name tasks by id.",
       "exercise \"S\" {\n  task a \"x\" = 1\n  task a \"y\" = 2\n}"),
    e("robo::task::number", "A task's points and tol are positive numbers.", "exercise \"S\" {\n  task a \"x\" tol -1 = 1\n}"),
    e("robo::task::expected", "A task's expected value must be something an answer can be compared with: a \
       number, angle, vector, matrix, rotation, pose, quaternion, trajectory, path, symbolic expression \
       (compared at random points), transfer function (compared by its values), list, `reaches` or `any_of`, \
       not a robot or a function.", "use \"robots/planar2\"\nexercise \"S\" {\n  task a \"x\" = planar2\n}"),
    e("robo::task::target", "`reaches(robot, target)` takes a position [x, y, z] (or [x, y]) or a pose.",
       "use \"robots/planar2\"\nreaches(planar2, 5)"),
    e("robo::answer::place", "`answer` and `id` lines stand at the top level of a student's answers file, not in \
       an exercise or a block.", "exercise \"S\" {\n  answer a = 1\n}"),
    n("robo::answer::unknown", "When grading, an answer names a task the sheet does not have; the help lists \
       the task ids. Example: `answer d = 1` for a sheet with tasks a, b, c."),
    n("robo::answer::exercise", "An answers file defines an exercise. When grading, the exercise comes from the \
       solution sheet; the answers file only answers it."),
    n("robo::grade::solution", "`robo grade` could not run the solution sheet (its own diagnostic is printed \
       above), so nothing was graded: exit 2. When it fails only with one student's parameters, the message \
       names the student."),
    n("robo::fmt::meaning", "`robo fmt` would have changed what the file means (its syntax tree after \
       formatting differs from before), so it left the file as it is. This is a bug of the formatter: please \
       report the file."),
    n("robo::explain", "`robo explain CODE` was given a code that does not exist; the message suggests the \
       closest. Example: `robo explain robo::name::unknwn`."),
    n("robo::grade::no_tasks", "The solution file given to `robo grade` defines no tasks: a solution sheet holds \
       `exercise \"title\" { task a \"…\" = expected }`."),
];

/// The explanation of `code`, if it has one.
pub fn get(code: &str) -> Option<&'static Explanation> {
    EXPLANATIONS.iter().find(|e| e.code == code)
}

/// The text `robo explain CODE` prints.
pub fn render(e: &Explanation, width: usize) -> String {
    let mut out = format!("{}\n\n", e.code);
    let text: String = e.text.split_whitespace().collect::<Vec<_>>().join(" ");
    out.push_str(&crate::help::wrap(&text, width, 0));
    out.push('\n');
    if let Some(example) = e.example {
        out.push_str("\nFor example:\n\n");
        for line in example.lines() {
            out.push_str("    ");
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The message for a code without an explanation, with the closest known code.
pub fn unknown(code: &str) -> String {
    match crate::diag::did_you_mean(code, EXPLANATIONS.iter().map(|e| e.code)) {
        Some(s) => format!("error[robo::explain]: no diagnostic code `{code}`; did you mean `{s}`?"),
        None => format!("error[robo::explain]: no diagnostic code `{code}`; codes look like robo::name::unknown"),
    }
}
