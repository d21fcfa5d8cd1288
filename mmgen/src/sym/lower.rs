//! Lowering expressions to one straight-line SSA program.
//!
//! - **Hash-consing:** every instruction is interned, so a subexpression used by several
//!   outputs (or twice in one) is computed once.
//! - **Trigonometry:** each joint angle's sine and cosine are [`Instr::Sin`]/[`Instr::Cos`] of
//!   that joint, which the emitter computes for all joints in one call of
//!   `mmgen_runtime::trig::sin_cos` (a vectorised kernel with AVX); every other basis function
//!   `cos(k·q)`, `sin(k·q)` is built from them by the addition formulas, peeling one unit of
//!   the last joint at a time so that the cumulative angles of a chain (`q3+q4`, `q3+q4+q5`)
//!   are shared prefixes. A basis function of constant angles only (see [`super::Angle::constant`])
//!   is one [`Instr::Constant`], an `f64` literal at emission; an angle mixing joints and
//!   constant angles is the joint part's pair combined with that constant pair.
//! - **Factoring:** sums are lowered by a greedy multivariate Horner scheme — the factor
//!   occurring in most terms is pulled out, `a·(…) + (…)`, recursively — and terms that share
//!   no factor are grouped by coefficient magnitude so that each distinct constant is
//!   multiplied once.
//!
//! Everything is deterministic: maps are only used for look-ups, and instruction order is the
//! order of a fixed traversal.

use std::collections::{BTreeMap, HashMap};

use super::Rational;
use super::eval::Point;
use super::expr::Expr;
use super::term::Trig;
use super::var::{ANGLE_SLOTS, MAX_JOINTS, Var};

/// A trigonometric basis function `cos(k·q)` or `sin(k·q)` (see [`Expr`]).
pub type Basis = Trig;

/// An SSA value: the index of the instruction that computes it.
pub type Id = u32;

/// One instruction of a [`Program`].
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Instr {
    /// An input variable.
    Input(Var),
    /// Base parameter β_k, an input of a model generated with runtime parameters (only a
    /// [`Tape`] records it: expressions hold no parameters).
    Parameter(usize),
    /// An exact constant (emitted as the nearest `f64`).
    Const(Rational),
    /// `cos q_i` of a joint angle.
    Cos(usize),
    /// `sin q_i` of a joint angle.
    Sin(usize),
    /// A basis function of constant angles only, `cos(l·φ)` / `sin(l·φ)`: a constant whose
    /// value the robot's table of constant angles gives (emitted as the nearest `f64`).
    Constant(Basis),
    /// A trigonometric basis function `cos(k·q)` / `sin(k·q)` loaded from precomputed
    /// state ([`TrigMode::Loaded`]).
    Basis(Basis),
    /// `a + b`.
    Add(Id, Id),
    /// `a − b`.
    Sub(Id, Id),
    /// `a · b`.
    Mul(Id, Id),
    /// `−a`.
    Neg(Id),
}

/// Operation counts of (part of) a program.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub struct OpCount {
    /// Multiplications.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// Negations.
    pub neg: usize,
    /// Divisions (only by a common denominator, the heading row of a planar-pose task's).
    pub div: usize,
    /// Square roots (likewise).
    pub sqrt: usize,
    /// `sin_cos` evaluations: joints whose sine or cosine is used.
    pub trig: usize,
    /// Of the multiplications and additions, the pairs emitted as one multiply-add
    /// (`mul_add`: a single instruction with the `fma` target feature and the runtime's `std`
    /// feature); counted by the emission, zero for a program not emitted.
    pub fused: usize,
}

impl core::fmt::Display for OpCount {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} mul, {} add, {} neg, {} div, {} sqrt, {} sin_cos",
            self.mul, self.add, self.neg, self.div, self.sqrt, self.trig
        )
    }
}

/// How trigonometric basis functions enter a program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrigMode {
    /// Computed in the program: the joint angles' sines and cosines in one batched call,
    /// combinations by the addition formulas.
    Inline,
    /// Loaded ready-made ([`Instr::Basis`]) from a state that computed them once.
    Loaded,
}

/// A straight-line program computing several outputs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Program {
    /// Instructions in evaluation order; operands always refer to earlier instructions.
    pub instrs: Vec<Instr>,
    /// One value per output; `None` where the output is identically zero.
    pub outputs: Vec<Option<Id>>,
}

/// A factor of a term, as the lowering sees it.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Atom {
    Var(Var),
    Trig(Trig),
}

/// A lowered value up to sign: `value` if `!negated`, else `−value`.
#[derive(Clone, Copy, Debug)]
struct Signed {
    id: Id,
    negated: bool,
}

/// A term prepared for factoring: coefficient and sorted factors (powers repeated).
type Product = (Rational, Vec<Atom>);

struct Builder {
    mode: TrigMode,
    strategy: Strategy,
    instrs: Vec<Instr>,
    interned: HashMap<Instr, Id>,
    angle_pairs: HashMap<[i8; ANGLE_SLOTS], (Id, Id)>,
}

impl Builder {
    fn push(&mut self, instr: Instr) -> Id {
        // Commutative operations get a canonical operand order so `a·b` and `b·a` share.
        let instr = match instr {
            Instr::Add(a, b) if b < a => Instr::Add(b, a),
            Instr::Mul(a, b) if b < a => Instr::Mul(b, a),
            other => other,
        };
        if let Some(&id) = self.interned.get(&instr) {
            return id;
        }
        #[allow(
            clippy::expect_used,
            reason = "2^32 instructions would take over 100 GB: lowering runs out of memory first"
        )]
        let id = Id::try_from(self.instrs.len()).expect("program too large");
        self.instrs.push(instr.clone());
        self.interned.insert(instr, id);
        id
    }

    /// `(cos(k·q), sin(k·q))` for any integer vector k (not necessarily normalised).
    fn angle_pair(&mut self, k: [i8; ANGLE_SLOTS]) -> (Id, Id) {
        if let Some(&pair) = self.angle_pairs.get(&k) {
            return pair;
        }
        if k[MAX_JOINTS..].iter().any(|&x| x != 0) {
            let pair = self.constant_angle_pair(k);
            self.angle_pairs.insert(k, pair);
            return pair;
        }
        let Some(last) = k.iter().rposition(|&x| x != 0) else {
            // The zero angle: cos 0 = 1, sin 0 = 0.
            return (
                self.push(Instr::Const(Rational::ONE)),
                self.push(Instr::Const(Rational::ZERO)),
            );
        };
        let sign = k[last].signum();
        let mut rest = k;
        rest[last] -= sign;
        let (cb, sb) = (self.push(Instr::Cos(last)), self.push(Instr::Sin(last)));
        let pair = if rest.iter().all(|&x| x == 0) {
            if sign > 0 {
                (cb, sb)
            } else {
                (cb, self.push(Instr::Neg(sb)))
            }
        } else {
            let (ca, sa) = self.angle_pair(rest);
            let (cacb, sasb) = (self.push(Instr::Mul(ca, cb)), self.push(Instr::Mul(sa, sb)));
            let (sacb, casb) = (self.push(Instr::Mul(sa, cb)), self.push(Instr::Mul(ca, sb)));
            if sign > 0 {
                // cos(A + q) = cA c − sA s, sin(A + q) = sA c + cA s.
                (
                    self.push(Instr::Sub(cacb, sasb)),
                    self.push(Instr::Add(sacb, casb)),
                )
            } else {
                // cos(A − q) = cA c + sA s, sin(A − q) = sA c − cA s.
                (
                    self.push(Instr::Add(cacb, sasb)),
                    self.push(Instr::Sub(sacb, casb)),
                )
            }
        };
        self.angle_pairs.insert(k, pair);
        pair
    }

    /// `(cos, sin)` of an angle with a constant-angle part F: of F alone two
    /// [`Instr::Constant`]s; with a joint part A, `cos(A + F) = cA cF − sA sF`,
    /// `sin(A + F) = sA cF + cA sF` from A's pair.
    fn constant_angle_pair(&mut self, k: [i8; ANGLE_SLOTS]) -> (Id, Id) {
        let mut joints = k;
        joints[MAX_JOINTS..].fill(0);
        let mut constants = k;
        constants[..MAX_JOINTS].fill(0);
        let constant = |builder: &mut Self, sin: bool| {
            let (sign, trig) = Trig::normalize(constants, sin);
            let id = builder.push(Instr::Constant(trig));
            if sign < 0 {
                builder.push(Instr::Neg(id))
            } else {
                id
            }
        };
        let (cf, sf) = (constant(self, false), constant(self, true));
        if joints.iter().all(|&x| x == 0) {
            return (cf, sf);
        }
        let (ca, sa) = self.angle_pair(joints);
        let (cacf, sasf) = (self.push(Instr::Mul(ca, cf)), self.push(Instr::Mul(sa, sf)));
        let (sacf, casf) = (self.push(Instr::Mul(sa, cf)), self.push(Instr::Mul(ca, sf)));
        (
            self.push(Instr::Sub(cacf, sasf)),
            self.push(Instr::Add(sacf, casf)),
        )
    }

    fn atom(&mut self, atom: Atom) -> Id {
        match atom {
            Atom::Var(v) => self.push(Instr::Input(v)),
            Atom::Trig(t) if t.is_constant() => {
                let (c, s) = self.angle_pair(t.k);
                if t.sin { s } else { c }
            }
            Atom::Trig(t) if self.mode == TrigMode::Loaded => self.push(Instr::Basis(t)),
            Atom::Trig(t) => {
                let (c, s) = self.angle_pair(t.k);
                if t.sin { s } else { c }
            }
        }
    }

    fn combine(&mut self, a: Signed, b: Option<Signed>) -> Signed {
        let Some(b) = b else { return a };
        match (a.negated, b.negated) {
            (false, false) => Signed {
                id: self.push(Instr::Add(a.id, b.id)),
                negated: false,
            },
            (false, true) => Signed {
                id: self.push(Instr::Sub(a.id, b.id)),
                negated: false,
            },
            (true, false) => Signed {
                id: self.push(Instr::Sub(b.id, a.id)),
                negated: false,
            },
            (true, true) => Signed {
                id: self.push(Instr::Add(a.id, b.id)),
                negated: true,
            },
        }
    }

    /// `±c · Π atoms`, multiplying left to right so equal prefixes are shared.
    fn product(&mut self, c: &Rational, atoms: &[Atom]) -> Signed {
        let negated = c.signum() < 0;
        let magnitude = c.abs();
        let mut acc: Option<Id> = None;
        for &atom in atoms {
            let x = self.atom(atom);
            acc = Some(match acc {
                None => x,
                Some(a) => self.push(Instr::Mul(a, x)),
            });
        }
        let id = match acc {
            None => self.push(Instr::Const(magnitude)),
            Some(a) if magnitude == Rational::ONE => a,
            Some(a) => {
                let k = self.push(Instr::Const(magnitude));
                self.push(Instr::Mul(k, a))
            }
        };
        Signed { id, negated }
    }

    /// Lowers a sum of products: content extraction, perfect squares, greedy Horner factoring;
    /// the resulting parts are added as a balanced tree.
    fn sum(&mut self, terms: Vec<Product>) -> Option<Signed> {
        let parts = self.parts(terms);
        self.tree(parts)
    }

    /// Adds parts as a balanced tree, so that the additions' dependency chains stay short
    /// (logarithmic depth) and the processor can overlap them.
    fn tree(&mut self, mut parts: Vec<Signed>) -> Option<Signed> {
        while parts.len() > 1 {
            let mut next = Vec::with_capacity(parts.len().div_ceil(2));
            let mut it = parts.into_iter();
            while let Some(a) = it.next() {
                next.push(match it.next() {
                    Some(b) => self.combine(a, Some(b)),
                    None => a,
                });
            }
            parts = next;
        }
        parts.pop()
    }

    /// `±c · x` for a lowered `x`, without multiplying by 1.
    fn scaled(&mut self, c: &Rational, x: Signed) -> Signed {
        let id = if c.abs() == Rational::ONE {
            x.id
        } else {
            let k = self.push(Instr::Const(c.abs()));
            self.push(Instr::Mul(k, x.id))
        };
        Signed {
            id,
            negated: x.negated != (c.signum() < 0),
        }
    }

    /// A sum of products as parts still to be added.
    fn parts(&mut self, terms: Vec<Product>) -> Vec<Signed> {
        match terms.len() {
            0 => return Vec::new(),
            1 => return vec![self.product(&terms[0].0, &terms[0].1)],
            _ => {}
        }
        // Content: `g · Σ (c/g) m`, with g the most frequent coefficient magnitude and the
        // sign of the first term, so that sums equal up to a constant factor share their code.
        // (A sum of no parts is zero, so the empty cases below are exact, not errors.)
        let g = content(&terms);
        if g != Rational::ONE
            && let Some(inverse) = g.recip()
        {
            let normalized: Vec<Product> = terms
                .into_iter()
                .map(|(c, atoms)| (c * &inverse, atoms))
                .collect();
            return self
                .sum(normalized)
                .map(|inner| self.scaled(&g, inner))
                .into_iter()
                .collect();
        }
        // A perfect square of a linear form, `(a + b)²` — the centrifugal terms of links whose
        // angular velocity is a sum of joint rates — costs one multiplication.
        if let Some(linear) = square_root(&terms) {
            return self
                .sum(linear)
                .map(|root| Signed {
                    id: self.push(Instr::Mul(root.id, root.id)),
                    negated: false,
                })
                .into_iter()
                .collect();
        }
        // The factor present in the most terms (ties: the smallest, for determinism).
        let mut counts: BTreeMap<Atom, usize> = BTreeMap::new();
        for (_, atoms) in &terms {
            let mut previous = None;
            for &a in atoms {
                if previous != Some(a) {
                    *counts.entry(a).or_default() += 1;
                }
                previous = Some(a);
            }
        }
        let best = counts
            .iter()
            .fold(None, |best: Option<(Atom, usize)>, (&a, &n)| match best {
                Some((_, m)) if m >= n => best,
                _ => Some((a, n)),
            });
        if let Some((atom, count)) = best.filter(|&(_, n)| n >= 2) {
            let (mut with, mut without) = (Vec::with_capacity(count), Vec::new());
            for (c, mut atoms) in terms {
                match atoms.iter().position(|&a| a == atom) {
                    Some(i) => {
                        atoms.remove(i);
                        with.push((c, atoms));
                    }
                    None => without.push((c, atoms)),
                }
            }
            let mut parts = Vec::new();
            if let Some(inner) = self.sum(with) {
                let factor = self.atom(atom);
                parts.push(Signed {
                    id: self.push(Instr::Mul(factor, inner.id)),
                    negated: inner.negated,
                });
            }
            parts.extend(self.parts(without));
            return parts;
        }
        // No shared factor: one multiplication per distinct coefficient magnitude.
        let mut groups: BTreeMap<Rational, Vec<Product>> = BTreeMap::new();
        for (c, atoms) in terms {
            let unit = if c.signum() < 0 {
                -Rational::ONE
            } else {
                Rational::ONE
            };
            groups.entry(c.abs()).or_default().push((unit, atoms));
        }
        let mut parts = Vec::with_capacity(groups.len());
        for (magnitude, members) in groups {
            if let [(unit, atoms)] = members.as_slice()
                && atoms.is_empty()
            {
                // A lone constant: its magnitude is the constant itself.
                let negated = unit.signum() < 0;
                let id = self.push(Instr::Const(magnitude));
                parts.push(Signed { id, negated });
                continue;
            }
            let products: Vec<Signed> = members
                .iter()
                .map(|(unit, atoms)| self.product(unit, atoms))
                .collect();
            if let Some(group) = self.tree(products) {
                parts.push(self.scaled(&magnitude, group));
            }
        }
        parts
    }

    /// `x · p` for a normalised polynomial `p` (just `x` when `p` is 1; `None` when it is 0).
    fn times_poly(&mut self, x: Signed, poly: Vec<Product>) -> Option<Signed> {
        if let [(c, atoms)] = poly.as_slice()
            && atoms.is_empty()
            && *c == Rational::ONE
        {
            return Some(x);
        }
        let p = self.sum(poly)?;
        Some(Signed {
            id: self.push(Instr::Mul(x.id, p.id)),
            negated: x.negated != p.negated,
        })
    }

    /// Trigonometry first: each basis function's group of terms is `(|c₀| · t) · p(vars)`,
    /// so the constant-times-basis products are shared between outputs.
    fn lower_by_basis(&mut self, e: &Expr) -> Option<Signed> {
        let mut groups: Vec<(Trig, Vec<Product>)> = Vec::new();
        for (key, c) in &e.terms {
            let mut atoms: Vec<Atom> = Vec::new();
            for (v, n) in key.mono.factors() {
                atoms.extend(core::iter::repeat_n(Atom::Var(v), usize::from(n)));
            }
            match groups.last_mut() {
                Some((t, members)) if *t == key.trig => members.push((c.clone(), atoms)),
                _ => groups.push((key.trig, vec![(c.clone(), atoms)])),
            }
        }
        let mut values = Vec::with_capacity(groups.len());
        for (trig, members) in groups {
            if trig.is_one() {
                values.extend(self.parts(members));
                continue;
            }
            // The content of a non-empty group is one of its (non-zero) coefficients.
            let g = content(&members);
            let Some(inverse) = g.recip() else { continue };
            let normalized: Vec<Product> = members
                .into_iter()
                .map(|(c, atoms)| (c * &inverse, atoms))
                .collect();
            let t = self.atom(Atom::Trig(trig));
            let scaled = self.scaled(
                &g,
                Signed {
                    id: t,
                    negated: false,
                },
            );
            values.extend(self.times_poly(scaled, normalized));
        }
        self.tree(values)
    }

    fn lower(&mut self, e: &Expr) -> Option<Id> {
        let s = match self.strategy {
            Strategy::ByBasis => self.lower_by_basis(e)?,
            Strategy::Greedy => self.lower_greedy(e)?,
        };
        Some(if s.negated {
            self.push(Instr::Neg(s.id))
        } else {
            s.id
        })
    }

    fn lower_greedy(&mut self, e: &Expr) -> Option<Signed> {
        let terms: Vec<Product> = e
            .terms
            .iter()
            .map(|(key, c)| {
                let mut atoms: Vec<Atom> = Vec::new();
                for (v, n) in key.mono.factors() {
                    atoms.extend(core::iter::repeat_n(Atom::Var(v), usize::from(n)));
                }
                if !key.trig.is_one() {
                    atoms.push(Atom::Trig(key.trig));
                }
                (c.clone(), atoms)
            })
            .collect();
        self.sum(terms)
    }
}

/// If `terms` (content-normalised) are exactly `(Σ l_v v)²` for variables v, the linear form's
/// terms `(l_v, [v])`.
fn square_root(terms: &[Product]) -> Option<Vec<Product>> {
    let mut vars: Vec<Atom> = Vec::new();
    for (_, atoms) in terms {
        if atoms.len() != 2 || !atoms.iter().all(|a| matches!(a, Atom::Var(_))) {
            return None;
        }
        for a in atoms {
            if !vars.contains(a) {
                vars.push(*a);
            }
        }
    }
    vars.sort_unstable();
    let k = vars.len();
    if k < 2 || terms.len() != k * (k + 1) / 2 {
        return None;
    }
    let coefficient = |a: Atom, b: Atom| {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        terms
            .iter()
            .find(|(_, atoms)| atoms[0] == a && atoms[1] == b)
            .map(|(c, _)| c.clone())
    };
    // l_v = ±√d_v (d_v the coefficient of v²), signed by the cross terms with the first
    // variable; then every coefficient must match (Σ l_v v)².
    let mut l = vec![Rational::ONE; k];
    for i in 0..k {
        let magnitude = coefficient(vars[i], vars[i])?.sqrt()?;
        let negative = i > 0 && coefficient(vars[0], vars[i])?.signum() < 0;
        l[i] = if negative { -magnitude } else { magnitude };
    }
    for i in 0..k {
        for j in i..k {
            let expected = if i == j {
                &l[i] * &l[i]
            } else {
                &(&Rational::integer(2) * &l[i]) * &l[j]
            };
            if coefficient(vars[i], vars[j])? != expected {
                return None;
            }
        }
    }
    Some(vars.iter().zip(l).map(|(v, c)| (c, vec![*v])).collect())
}

/// The factor `sum` pulls out of a sum: the most frequent coefficient magnitude (ties: the
/// earliest), signed like the first term; 1 when nothing is gained.
fn content(terms: &[Product]) -> Rational {
    // Counts in order of first occurrence (a map only finds the slot).
    let mut counts: Vec<(Rational, usize)> = Vec::new();
    let mut slot: HashMap<Rational, usize> = HashMap::new();
    for (c, _) in terms {
        let m = c.abs();
        match slot.get(&m) {
            Some(&i) => counts[i].1 += 1,
            None => {
                slot.insert(m.clone(), counts.len());
                counts.push((m, 1));
            }
        }
    }
    // Most frequent magnitude; on a tie 1 wins (pulling it out costs nothing), then the earliest.
    let mut best: Option<(Rational, usize)> = None;
    for (m, n) in counts {
        let keep = best.as_ref().is_some_and(|(b, k)| {
            *k > n || (*k == n && (*b == Rational::ONE || m != Rational::ONE))
        });
        if !keep {
            best = Some((m, n));
        }
    }
    let magnitude = best.map_or(Rational::ONE, |(m, _)| m);
    if terms.first().is_some_and(|(c, _)| c.signum() < 0) {
        -magnitude
    } else {
        magnitude
    }
}

/// How top-level sums are factored; [`lower_with`] tries each and keeps the cheapest program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Strategy {
    /// Group by trigonometric basis function first.
    ByBasis,
    /// Greedy Horner over all factors alike.
    Greedy,
}

/// Lowers `outputs` into one program sharing all common subexpressions, trigonometry inline.
pub fn lower(outputs: &[&Expr]) -> Program {
    lower_with(outputs, TrigMode::Inline)
}

/// Lowers `outputs` into one program, with trigonometric basis functions as `mode` says.
/// Every factoring strategy is tried; the program with the fewest multiplications (then
/// additions) is kept, the first on a tie.
pub fn lower_with(outputs: &[&Expr], mode: TrigMode) -> Program {
    let cost = |p: &Program| {
        let c = p.total_op_count();
        (c.mul, c.add + c.neg)
    };
    let by_basis = lower_strategy(outputs, mode, Strategy::ByBasis);
    let greedy = lower_strategy(outputs, mode, Strategy::Greedy);
    if cost(&greedy) < cost(&by_basis) {
        greedy
    } else {
        by_basis
    }
}

fn lower_strategy(outputs: &[&Expr], mode: TrigMode, strategy: Strategy) -> Program {
    let mut b = Builder {
        mode,
        strategy,
        instrs: Vec::new(),
        interned: HashMap::new(),
        angle_pairs: HashMap::new(),
    };
    let outputs = outputs.iter().map(|e| b.lower(e)).collect();
    Program {
        instrs: b.instrs,
        outputs,
    }
}

/// A value traced onto a [`Tape`]: an exact constant (a joint-independent expression: a
/// rational, or exact in the constant angles), or an instruction's result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Value {
    /// Known exactly while tracing; folded with other constants.
    Const(Expr),
    /// Computed by the program.
    Id(Id),
}

/// Straight-line code recorded from an algorithm run on traced values: the same instructions,
/// interning and trigonometry as the lowering of expressions, with exact constant folding
/// (`0·x = 0`, `1·x = x`, `x + 0 = x`, constants combined exactly), so that a recursive
/// algorithm run on a description drops every operation on the zeros and ones of its frames.
pub struct Tape {
    b: Builder,
}

impl Tape {
    /// An empty tape, trigonometry as `mode` says.
    pub fn new(mode: TrigMode) -> Self {
        Self {
            b: Builder {
                mode,
                strategy: Strategy::ByBasis,
                instrs: Vec::new(),
                interned: HashMap::new(),
                angle_pairs: HashMap::new(),
            },
        }
    }

    /// An input variable.
    pub fn input(&mut self, v: Var) -> Value {
        Value::Id(self.b.push(Instr::Input(v)))
    }

    /// Base parameter β_k, an input.
    pub fn parameter(&mut self, k: usize) -> Value {
        Value::Id(self.b.push(Instr::Parameter(k)))
    }

    /// `(cos a, sin a)` of a joint angle combination (no quarter-turn offset).
    pub fn angle(&mut self, a: super::Angle) -> (Value, Value) {
        let basis = |b: &mut Builder, sin: bool| {
            let (sign, trig) = Trig::normalize(a.k, sin);
            match sign {
                0 => Value::Const(Expr::zero()),
                _ if trig.is_one() => Value::Const(Expr::constant(Rational::from(i64::from(sign)))),
                _ => {
                    let id = b.atom(Atom::Trig(trig));
                    Value::Id(if sign < 0 { b.push(Instr::Neg(id)) } else { id })
                }
            }
        };
        (basis(&mut self.b, false), basis(&mut self.b, true))
    }

    /// The instruction computing a value (a constant is lowered once, like any expression).
    fn id(&mut self, v: &Value) -> Option<Id> {
        match v {
            Value::Id(id) => Some(*id),
            Value::Const(e) => self.b.lower(e),
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: &Value, b: &Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x + y),
            (Value::Const(x), other) | (other, Value::Const(x)) if x.is_zero() => other.clone(),
            _ => {
                let (x, y) = (self.id(a), self.id(b));
                match (x, y) {
                    (Some(x), Some(y)) => Value::Id(self.b.push(Instr::Add(x, y))),
                    _ => Value::Const(Expr::zero()),
                }
            }
        }
    }

    /// `a − b`.
    pub fn sub(&mut self, a: &Value, b: &Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x - y),
            (_, Value::Const(y)) if y.is_zero() => a.clone(),
            (Value::Const(x), _) if x.is_zero() => self.neg(b),
            (Value::Id(x), Value::Id(y)) if x == y => Value::Const(Expr::zero()),
            _ => match (self.id(a), self.id(b)) {
                (Some(x), Some(y)) => Value::Id(self.b.push(Instr::Sub(x, y))),
                _ => Value::Const(Expr::zero()),
            },
        }
    }

    /// `−a`.
    pub fn neg(&mut self, a: &Value) -> Value {
        match a {
            Value::Const(x) => Value::Const(-x),
            Value::Id(id) => match self.b.instrs[*id as usize] {
                Instr::Neg(inner) => Value::Id(inner),
                _ => Value::Id(self.b.push(Instr::Neg(*id))),
            },
        }
    }

    /// `a · b`.
    pub fn mul(&mut self, a: &Value, b: &Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x * y),
            (Value::Const(x), other) | (other, Value::Const(x)) => match x.as_constant() {
                Some(c) if c.is_zero() => Value::Const(Expr::zero()),
                Some(c) if c == Rational::ONE => other.clone(),
                Some(c) if c == -Rational::ONE => self.neg(other),
                _ => {
                    let (k, y) = (self.id(&Value::Const(x.clone())), self.id(other));
                    match (k, y) {
                        (Some(k), Some(y)) => Value::Id(self.b.push(Instr::Mul(k, y))),
                        _ => Value::Const(Expr::zero()),
                    }
                }
            },
            (Value::Id(x), Value::Id(y)) => Value::Id(self.b.push(Instr::Mul(*x, *y))),
        }
    }

    /// The program computing `outputs`.
    pub fn finish(mut self, outputs: &[Value]) -> Program {
        let outputs = outputs.iter().map(|v| self.id(v)).collect();
        Program {
            instrs: self.b.instrs,
            outputs,
        }
    }
}

impl Instr {
    /// The operands of this instruction.
    pub fn operands(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Instr::Add(a, b) | Instr::Sub(a, b) | Instr::Mul(a, b) => (Some(a), Some(b)),
            Instr::Neg(a) => (Some(a), None),
            _ => (None, None),
        };
        a.into_iter().chain(b)
    }
}

impl Program {
    /// Which instructions the given outputs need.
    pub fn reachable(&self, outputs: impl IntoIterator<Item = usize>) -> Vec<bool> {
        let mut live = vec![false; self.instrs.len()];
        let mut stack: Vec<Id> = outputs
            .into_iter()
            .filter_map(|o| self.outputs[o])
            .collect();
        while let Some(id) = stack.pop() {
            if !core::mem::replace(&mut live[id as usize], true) {
                stack.extend(self.instrs[id as usize].operands());
            }
        }
        live
    }

    fn count(&self, live: &[bool]) -> OpCount {
        let mut count = OpCount::default();
        let mut trig_joints = [false; MAX_JOINTS];
        for (instr, _) in self.instrs.iter().zip(live).filter(|(_, l)| **l) {
            match instr {
                Instr::Add(..) | Instr::Sub(..) => count.add += 1,
                Instr::Mul(..) => count.mul += 1,
                Instr::Neg(_) => count.neg += 1,
                Instr::Cos(i) | Instr::Sin(i) => trig_joints[*i] = true,
                Instr::Input(_)
                | Instr::Parameter(_)
                | Instr::Const(_)
                | Instr::Constant(_)
                | Instr::Basis(_) => {}
            }
        }
        count.trig = trig_joints.iter().filter(|&&t| t).count();
        count
    }

    /// Operations needed for output `index` alone (shared work counted in full).
    pub fn op_count(&self, index: usize) -> OpCount {
        self.count(&self.reachable([index]))
    }

    /// Operations needed for all outputs together (shared work counted once).
    pub fn total_op_count(&self) -> OpCount {
        self.count(&self.reachable(0..self.outputs.len()))
    }

    /// Every output in canonical form, computed instruction by instruction in exact
    /// arithmetic: what the program computes, as an expression, so that a test can prove it
    /// equal to the expressions it was lowered from (or to the model of record) symbolically.
    pub fn to_exprs(&self) -> Vec<Expr> {
        self.to_exprs_at(&[])
    }

    /// [`Program::to_exprs`] with base parameter β_k read as `parameters[k]` (zero past its
    /// end): a program of runtime parameters at exact values.
    pub fn to_exprs_at(&self, parameters: &[Expr]) -> Vec<Expr> {
        let mut values: Vec<Expr> = Vec::with_capacity(self.instrs.len());
        for instr in &self.instrs {
            let v = |id: &Id| &values[*id as usize];
            let x = match instr {
                Instr::Input(var) => Expr::one().mul_var(*var),
                Instr::Parameter(k) => parameters.get(*k).cloned().unwrap_or_else(Expr::zero),
                Instr::Const(c) => Expr::constant(c.clone()),
                Instr::Cos(i) => Expr::cos(super::Angle::robot_joint(*i)),
                Instr::Sin(i) => Expr::sin(super::Angle::robot_joint(*i)),
                Instr::Basis(t) | Instr::Constant(t) => t.to_expr(),
                Instr::Add(a, b) => v(a) + v(b),
                Instr::Sub(a, b) => v(a) - v(b),
                Instr::Mul(a, b) => v(a) * v(b),
                Instr::Neg(a) => -v(a),
            };
            values.push(x);
        }
        self.outputs
            .iter()
            .map(|o| o.map_or_else(Expr::zero, |id| values[id as usize].clone()))
            .collect()
    }

    /// Evaluates every output at `point` (for tests).
    pub fn eval(&self, point: &Point<'_>) -> Vec<f64> {
        self.eval_at(point, &[])
    }

    /// [`Program::eval`] with base parameter β_k at `parameters[k]` (zero past its end).
    pub fn eval_at(&self, point: &Point<'_>, parameters: &[f64]) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.instrs.len());
        for instr in &self.instrs {
            let v = |id: &Id| -> f64 { values[*id as usize] };
            let x = match instr {
                Instr::Input(var) => point.value(*var),
                Instr::Parameter(k) => parameters.get(*k).copied().unwrap_or(0.0),
                Instr::Const(c) => c.to_f64(),
                Instr::Cos(i) => point.value(Var::Q(*i)).cos(),
                Instr::Sin(i) => point.value(Var::Q(*i)).sin(),
                Instr::Basis(t) | Instr::Constant(t) => t.eval(point),
                Instr::Add(a, b) => v(a) + v(b),
                Instr::Sub(a, b) => v(a) - v(b),
                Instr::Mul(a, b) => v(a) * v(b),
                Instr::Neg(a) => -v(a),
            };
            values.push(x);
        }
        self.outputs
            .iter()
            .map(|o| o.map_or(0.0, |id| values[id as usize]))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::Angle;
    use crate::sym::Point;

    fn ops(mul: usize, add: usize, neg: usize, trig: usize) -> OpCount {
        OpCount {
            mul,
            add,
            neg,
            div: 0,
            sqrt: 0,
            trig,
            fused: 0,
        }
    }

    fn count(e: &Expr) -> OpCount {
        lower(&[e]).op_count(0)
    }

    #[test]
    fn operation_counts_of_small_cases_are_as_hand_derived() {
        let (c, s) = (Expr::cos, Expr::sin);
        let q = |i| Angle::joint(i).unwrap();
        let (q1, q2, q3, q4) = (q(0), q(1), q(2), q(3));
        let half = Expr::constant(Rational::new(1, 2).unwrap());
        let v = |x| Expr::var(x).unwrap();
        // cos(q3 + q4) = c3 c4 − s3 s4.
        assert_eq!(count(&c(q3.plus(q4).unwrap())), ops(2, 1, 0, 2));
        // s3² + c3² is the constant 1.
        assert_eq!(count(&(s(q3).pow(2) + c(q3).pow(2))), ops(0, 0, 0, 0));
        // q̇1 s1 + q̇2 s1 = s1 (q̇1 + q̇2).
        assert_eq!(
            count(&(v(Var::Qd(0)) * s(q1) + v(Var::Qd(1)) * s(q1))),
            ops(1, 1, 0, 1)
        );
        // ½ q̇1 + ½ q̇2 = ½ (q̇1 + q̇2).
        assert_eq!(
            count(&(&half * &v(Var::Qd(0)) + &half * &v(Var::Qd(1)))),
            ops(1, 1, 0, 0)
        );
        // −q̇1 − q̇2 = −(q̇1 + q̇2).
        assert_eq!(count(&(-v(Var::Qd(0)) - v(Var::Qd(1)))), ops(0, 1, 1, 0));
        // cos(q2 − q1) = c1 c2 + s1 s2.
        assert_eq!(count(&c(q2.minus(q1).unwrap())), ops(2, 1, 0, 2));
    }

    #[test]
    fn perfect_squares_of_linear_forms_cost_one_multiplication() {
        let (a, b) = (
            Expr::var(Var::Qd(2)).unwrap(),
            Expr::var(Var::Qd(4)).unwrap(),
        );
        let two = Expr::constant(Rational::integer(2));
        // (a + b)² = a² + 2ab + b²: one add, one mul.
        let square = (&a + &b).pow(2);
        assert_eq!(count(&square), ops(1, 1, 0, 0));
        // (a − 2b)² = a² − 4ab + 4b²: content 4 (the most frequent magnitude) leaves
        // 0.25a² − ab + b² = (0.5a − b)²: 0.5·a, the difference, the square, the factor 4.
        let square = (&a - &(&two * &b)).pow(2);
        assert_eq!(count(&square), ops(3, 1, 0, 0));
        // a² + 3ab + b² is no square; it must still evaluate right.
        let three = Expr::constant(Rational::integer(3));
        let not_square = &(&a * &a + &three * &(&a * &b)) + &(&b * &b);
        let program = lower(&[&not_square]);
        let (qd, q) = ([0.0, 0.0, 1.5, 0.0, -0.25], [0.0; 5]);
        let value = program.eval(&Point {
            angles: &[],
            q: &q,
            qd: &qd,
            qdd: &[],
        })[0];
        assert!((value - (1.5 * 1.5 + 3.0 * 1.5 * -0.25 + 0.0625)).abs() < 1e-15);
        assert!(program.op_count(0).mul >= 3);
    }

    #[test]
    fn zero_outputs_are_none_and_shared_work_is_counted_once() {
        let c34 = Expr::cos(
            Angle::joint(2)
                .unwrap()
                .plus(Angle::joint(3).unwrap())
                .unwrap(),
        );
        let a = &c34 * &Expr::var(Var::Qd(0)).unwrap();
        let b = &c34 * &Expr::var(Var::Qd(1)).unwrap();
        let program = lower(&[&a, &Expr::zero(), &b]);
        assert_eq!(program.outputs[1], None);
        assert_eq!(program.op_count(0), ops(3, 1, 0, 2));
        assert_eq!(program.op_count(2), ops(3, 1, 0, 2));
        assert_eq!(program.total_op_count(), ops(4, 1, 0, 2));
    }
}
