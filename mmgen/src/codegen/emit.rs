//! SSA programs → Rust tokens: straight-line `let` bindings, one batched `sin_cos` of the joint angles,
//! constants folded to `f64` literals that round-trip.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{ToTokens, format_ident, quote};

use super::FunctionStats;
use super::format::doc_attrs;
use super::functions::{Args, Compose, Dim, Function};
use crate::sym::Expr;
use crate::sym::lower::{Basis, Instr, OpCount, Program, TrigMode, lower_with};
use crate::sym::{MAX_JOINTS, Var};

/// Where a function body reads its inputs from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Receiver {
    /// A free function: `q` is a parameter and trigonometry is computed inline.
    Free,
    /// A `State` method: `q` is `self.q`, basis functions are `self` fields.
    State,
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// `cos q_i` / `sin q_i` names for joint i (0-based in, 1-based out).
fn trig_name(sin: bool, i: usize) -> String {
    format!("{}{}", if sin { "s" } else { "c" }, i + 1)
}

fn var_name(v: Var) -> String {
    match v {
        Var::Q(i) => format!("q{}", i + 1),
        Var::Qd(i) => format!("qd{}", i + 1),
        Var::Qdd(i) => format!("qdd{}", i + 1),
    }
}

/// A constant of the exact model whose nearest `f64` is infinite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NonFinite;

/// The nearest `f64` of an exact constant as a literal that parses back to the same value;
/// [`NonFinite`] beyond f64's range (a literal cannot be infinite).
pub fn literal(x: f64) -> Result<TokenStream, NonFinite> {
    if !x.is_finite() {
        return Err(NonFinite);
    }
    let lit = Literal::f64_unsuffixed(x);
    Ok(quote!(#lit))
}

/// The import of a module whose statements hold multiply-adds: the short name keeps the
/// emitted files (and the parse that formats them) smaller than the full path at each use.
pub fn mul_add_import(fused: bool) -> TokenStream {
    if fused {
        quote!(
            use ::mmgen_runtime::__private::mul_add;
        )
    } else {
        TokenStream::new()
    }
}

/// `x` as a literal of its magnitude, negated when `x` is negative.
fn signed_literal(x: f64) -> Result<TokenStream, NonFinite> {
    let magnitude = literal(x.abs())?;
    Ok(if x.is_sign_negative() {
        quote!(-#magnitude)
    } else {
        magnitude
    })
}

/// Which products the emission fuses into the sum that is their only use: a live `Mul`
/// read once, by a live `Add` or `Sub`, and not an output.
fn fusable_products(program: &Program, live: &[bool]) -> Vec<bool> {
    let mut uses = vec![0u32; program.instrs.len()];
    let mut by_sum = vec![false; program.instrs.len()];
    for (instr, _) in program.instrs.iter().zip(live).filter(|(_, l)| **l) {
        let sum = matches!(instr, Instr::Add(..) | Instr::Sub(..));
        for o in instr.operands() {
            uses[o as usize] += 1;
            by_sum[o as usize] = sum;
        }
    }
    for o in program.outputs.iter().flatten() {
        uses[*o as usize] += 2;
    }
    program
        .instrs
        .iter()
        .enumerate()
        .map(|(id, instr)| matches!(instr, Instr::Mul(..)) && uses[id] == 1 && by_sum[id])
        .collect()
}

/// `let [q1, _, q3] = <source>;` binding only the entries `used` marks; `source` is an array
/// value (`*q`, `self.q`).
fn destructure(prefix: &str, source: TokenStream, used: &[bool]) -> TokenStream {
    let names = used.iter().enumerate().map(|(i, &u)| {
        if u {
            let id = format_ident!("{}{}", prefix, i + 1);
            quote!(#id)
        } else {
            quote!(_)
        }
    });
    quote!(let [#(#names),*] = #source;)
}

/// The statements computing `program`, a token per output (a name, a literal, or `0.0`), and
/// the number of multiply-adds among the statements (`mul_add!`, which the module imports
/// from the runtime where that number is not zero: [`mul_add_import`]).
/// Parameters the program does not read are discarded with `let _ = …;` so that no warning
/// fires; `args` names the parameters besides `q`, and `nb` the base parameters the function
/// takes (`parameters: &Parameters`, or the state's; 0 when it takes none).
pub fn lowered(
    program: &Program,
    n: usize,
    angles: &[f64],
    receiver: Receiver,
    args: Args,
    nb: usize,
) -> Result<(TokenStream, Vec<TokenStream>, usize), NonFinite> {
    let live = program.reachable(0..program.outputs.len());
    let mut used = [[false; MAX_JOINTS]; 3];
    let mut beta = vec![false; nb];
    let mut trig = [[false; 2]; MAX_JOINTS];
    for (instr, _) in program.instrs.iter().zip(&live).filter(|(_, l)| **l) {
        match *instr {
            Instr::Input(Var::Q(i)) => used[0][i] = true,
            Instr::Input(Var::Qd(i)) => used[1][i] = true,
            Instr::Input(Var::Qdd(i)) => used[2][i] = true,
            Instr::Parameter(k) => {
                if let Some(b) = beta.get_mut(k) {
                    *b = true;
                }
            }
            Instr::Cos(i) => {
                trig[i][1] = true;
                used[0][i] = true;
            }
            Instr::Sin(i) => {
                trig[i][0] = true;
                used[0][i] = true;
            }
            _ => {}
        }
    }
    let mut stmts = TokenStream::new();
    let q_source = match receiver {
        Receiver::Free => quote!(*q),
        Receiver::State => quote!(self.q),
    };
    let takes = [true, args != Args::Q, args == Args::QQdQdd];
    for (k, (prefix, source)) in [("q", q_source), ("qd", quote!(*qd)), ("qdd", quote!(*qdd))]
        .into_iter()
        .enumerate()
    {
        if used[k][..n].iter().any(|&u| u) {
            stmts.extend(destructure(prefix, source, &used[k][..n]));
        } else if takes[k] && (k > 0 || receiver == Receiver::Free) {
            let name = format_ident!("{}", prefix);
            stmts.extend(quote!(let _ = #name;));
        }
    }
    if beta.iter().any(|&b| b) {
        let source = match receiver {
            Receiver::Free => quote!(parameters.base),
            Receiver::State => quote!(self.parameters.base),
        };
        stmts.extend(destructure("beta", source, &beta));
    } else if nb > 0 && receiver == Receiver::Free {
        stmts.extend(quote!(let _ = parameters;));
    }
    // Every angle's sine and cosine in one call of the runtime's batch (its vectorised kernel
    // on a target with AVX).
    let angles_used: Vec<usize> = (0..n).filter(|&i| trig[i][0] || trig[i][1]).collect();
    if !angles_used.is_empty() {
        let name = |sin: bool, i: usize| {
            if trig[i][usize::from(!sin)] {
                ident(&trig_name(sin, i))
            } else {
                format_ident!("_{}", trig_name(sin, i))
            }
        };
        let qs = angles_used.iter().map(|&i| format_ident!("q{}", i + 1));
        let sins = angles_used.iter().map(|&i| name(true, i));
        let coss = angles_used.iter().map(|&i| name(false, i));
        stmts.extend(quote!(
            let ([#(#sins),*], [#(#coss),*]) = ::mmgen_runtime::__private::sin_cos_all([#(#qs),*]);
        ));
    }
    // Operands: inputs, trigonometry and constants by name or literal; the rest as temporaries.
    let mut operand: Vec<TokenStream> = Vec::with_capacity(program.instrs.len());
    let mut temps = 0usize;
    // A product whose only use is a sum is not bound: the sum is emitted as a multiply-add,
    // `a·b + c` (`mul_add`, fused where the target has the instruction), so `c ± a·b` and
    // `a·b − c` are one operation there. Elsewhere `mul_add` is the same multiplication and
    // addition as before, bit for bit.
    let fusable = fusable_products(program, &live);
    let mut fused = 0usize;
    let mut deferred: Vec<Option<(TokenStream, TokenStream, Option<f64>)>> =
        Vec::with_capacity(program.instrs.len());
    // Values known here: constants, with whether a constant angle's sine or cosine entered.
    // Arithmetic on constants where one did is folded to one literal (the same IEEE operation
    // the target would do), so no `-1.0 * 0.0007865` reaches the emitted code.
    let mut known: Vec<Option<(f64, bool)>> = Vec::with_capacity(program.instrs.len());
    for (id, instr) in program.instrs.iter().enumerate() {
        let folded = match *instr {
            Instr::Const(ref c) => Some((c.to_f64(), false)),
            Instr::Constant(t) => Some((
                t.eval(&crate::sym::Point {
                    angles,
                    ..Default::default()
                }),
                true,
            )),
            Instr::Add(a, b) | Instr::Sub(a, b) | Instr::Mul(a, b) => {
                match (known[a as usize], known[b as usize]) {
                    (Some((x, fx)), Some((y, fy))) if fx || fy => Some((
                        match instr {
                            Instr::Add(..) => x + y,
                            Instr::Sub(..) => x - y,
                            _ => x * y,
                        },
                        true,
                    )),
                    _ => None,
                }
            }
            Instr::Neg(a) => known[a as usize].filter(|&(_, f)| f).map(|(x, f)| (-x, f)),
            _ => None,
        };
        known.push(folded);
        deferred.push(None);
        if let Some((x, true)) = folded {
            operand.push(signed_literal(x)?);
            continue;
        }
        let tokens = match *instr {
            Instr::Input(v) => {
                let name = ident(&var_name(v));
                quote!(#name)
            }
            Instr::Parameter(k) => {
                let name = format_ident!("beta{}", k + 1);
                quote!(#name)
            }
            Instr::Const(ref c) => literal(c.to_f64())?,
            Instr::Cos(i) => {
                let name = ident(&trig_name(false, i));
                quote!(#name)
            }
            Instr::Sin(i) => {
                let name = ident(&trig_name(true, i));
                quote!(#name)
            }
            Instr::Basis(b) => {
                let name = ident(&b.ident());
                quote!(self.#name)
            }
            Instr::Mul(a, b) if live[id] && fusable[id] => {
                deferred[id] = Some((
                    operand[a as usize].clone(),
                    operand[b as usize].clone(),
                    known[a as usize].map(|(v, _)| v),
                ));
                TokenStream::new()
            }
            Instr::Add(a, b) | Instr::Sub(a, b) | Instr::Mul(a, b) if live[id] => {
                let (a, b) = (a as usize, b as usize);
                let (da, db) = (deferred[a].take(), deferred[b].take());
                // A deferred product as a plain operand: bound here, before its use.
                let plain = |d: Option<(TokenStream, TokenStream, Option<f64>)>,
                             k: usize,
                             stmts: &mut TokenStream,
                             temps: &mut usize| match d {
                    Some((x, y, _)) => bind(stmts, temps, quote!(#x * #y)),
                    None => operand[k].clone(),
                };
                let mut mul_add = |x: &TokenStream, y: &TokenStream, z: &TokenStream| {
                    fused += 1;
                    quote!(mul_add!(#x, #y, #z))
                };
                let value = match (instr, da, db) {
                    (Instr::Add(..), Some((x, y, _)), db) => {
                        let z = plain(db, b, &mut stmts, &mut temps);
                        mul_add(&x, &y, &z)
                    }
                    (Instr::Add(..), None, Some((x, y, _))) => mul_add(&x, &y, &operand[a]),
                    (Instr::Sub(..), da, Some((x, y, constant))) => {
                        // a − x·y = (−x)·y + a.
                        let z = plain(da, a, &mut stmts, &mut temps);
                        let minus_x = match constant {
                            Some(v) => signed_literal(-v)?,
                            None => quote!(-#x),
                        };
                        mul_add(&minus_x, &y, &z)
                    }
                    (Instr::Sub(..), Some((x, y, _)), None) => {
                        let minus_z = match known[b] {
                            Some((v, _)) => signed_literal(-v)?,
                            None => {
                                let z = &operand[b];
                                quote!(-#z)
                            }
                        };
                        mul_add(&x, &y, &minus_z)
                    }
                    (op, _, _) => {
                        let (x, y) = (&operand[a], &operand[b]);
                        match op {
                            Instr::Add(..) => quote!(#x + #y),
                            Instr::Sub(..) => quote!(#x - #y),
                            _ => quote!(#x * #y),
                        }
                    }
                };
                bind(&mut stmts, &mut temps, value)
            }
            Instr::Neg(a) if live[id] => {
                let x = &operand[a as usize];
                bind(&mut stmts, &mut temps, quote!(-#x))
            }
            _ => TokenStream::new(),
        };
        operand.push(tokens);
    }
    let outputs = program
        .outputs
        .iter()
        .map(|o| match o {
            Some(id) => operand[*id as usize].clone(),
            None => quote!(0.0),
        })
        .collect();
    Ok((stmts, outputs, fused))
}

/// The outputs as an array of the function's shape (row-major outputs).
pub fn array(f: &Function, outputs: &[TokenStream]) -> TokenStream {
    match f.cols {
        None => quote!([#(#outputs),*]),
        Some((_, cols)) => {
            let rows = outputs
                .chunks(cols.max(1))
                .take(f.rows.1)
                .map(|row| quote!([#(#row),*]));
            if cols == 0 {
                let empty = (0..f.rows.1).map(|_| quote!([]));
                quote!([#(#empty),*])
            } else {
                quote!([#(#rows),*])
            }
        }
    }
}

/// `let tK = value;` with the next temporary name; returns that name.
fn bind(stmts: &mut TokenStream, temps: &mut usize, value: TokenStream) -> TokenStream {
    let name = format_ident!("t{}", *temps);
    *temps += 1;
    stmts.extend(quote!(let #name = #value;));
    quote!(#name)
}

/// The return type `[f64; ROWS]` or `[[f64; COLS]; ROWS]`.
pub fn return_type(f: &Function) -> TokenStream {
    let size = |d: Dim| match (d.constant(), d.literal()) {
        (Some(name), _) => ident(name).into_token_stream(),
        // Space's 3 and a body's 10.
        (None, size) => Literal::usize_unsuffixed(size.unwrap_or(3)).into_token_stream(),
    };
    let rows = size(f.rows.0);
    match f.cols {
        None => quote!([f64; #rows]),
        Some((cols, _)) => {
            let cols = size(cols);
            quote!([[f64; #cols]; #rows])
        }
    }
}

/// The parameters after `q` (or `&self`).
pub fn extra_params(args: Args) -> TokenStream {
    match args {
        Args::Q => quote!(),
        Args::QQd => quote!(, qd: &[f64; N]),
        Args::QQdQdd => quote!(, qd: &[f64; N], qdd: &[f64; N]),
    }
}

/// The number of base parameters `f` takes: NB for a dynamics function with runtime
/// parameters, else 0.
fn base_count(f: &Function) -> usize {
    if f.takes_parameters() {
        f.parameters.len()
    } else {
        0
    }
}

/// The mode each receiver lowers with.
pub fn mode(receiver: Receiver) -> TrigMode {
    match receiver {
        Receiver::Free => TrigMode::Inline,
        Receiver::State => TrigMode::Loaded,
    }
}

/// The live basis functions a state-method program loads.
fn loaded_bases(program: &Program) -> Vec<Basis> {
    let live = program.reachable(0..program.outputs.len());
    program
        .instrs
        .iter()
        .zip(&live)
        .filter_map(|(instr, l)| match instr {
            Instr::Basis(b) if *l => Some(*b),
            _ => None,
        })
        .collect()
}

/// The result of `f` from its lowered `outputs`: the array of its shape, or, for a composed
/// result, the point's rows and the heading row the runtime combines from the pieces (the
/// layouts of [`Compose`]).
fn result(f: &Function, outputs: &[TokenStream]) -> TokenStream {
    let Some(compose) = f.compose else {
        return array(f, outputs);
    };
    let n = f.cols.map_or(1, |(_, cols)| cols);
    let rows3 = |o: &[TokenStream]| {
        let rows = o.chunks(n).map(|row| quote!([#(#row),*]));
        quote!([#(#rows),*])
    };
    let vec3 = |o: &[TokenStream]| quote!([#(#o),*]);
    let private = quote!(::mmgen_runtime::__private);
    match compose {
        Compose::HeadingJacobian => {
            let (x, y, ja, r0) = (
                &outputs[..n],
                &outputs[n..2 * n],
                &outputs[2 * n..5 * n],
                &outputs[5 * n..],
            );
            let (ja, r0) = (rows3(ja), vec3(r0));
            quote!([[#(#x),*], [#(#y),*], #private::heading_jacobian(&#ja, &#r0)])
        }
        Compose::HeadingJacobianDotQd => {
            let (x, y) = (&outputs[0], &outputs[1]);
            let (w, a, r0) = (
                vec3(&outputs[2..5]),
                vec3(&outputs[5..8]),
                vec3(&outputs[8..11]),
            );
            quote!([#x, #y, #private::heading_jacobian_dot_qd(&#w, &#a, &#r0)])
        }
        Compose::HeadingJacobianDot => {
            let (x, y) = (&outputs[..n], &outputs[n..2 * n]);
            let (ja, jad) = (rows3(&outputs[2 * n..5 * n]), rows3(&outputs[5 * n..8 * n]));
            let (w, r0) = (
                vec3(&outputs[8 * n..8 * n + 3]),
                vec3(&outputs[8 * n + 3..]),
            );
            quote!([[#(#x),*], [#(#y),*], #private::heading_jacobian_dot(&#ja, &#jad, &#w, &#r0)])
        }
    }
}

/// `count` plus what the runtime's heading routine adds to a composed result (counted from
/// `mmgen_runtime`'s `heading_*`; its divisions as divisions).
fn with_composition(f: &Function, mut count: OpCount) -> OpCount {
    let n = f.cols.map_or(1, |(_, cols)| cols);
    let (mul, add, div) = match f.compose {
        None => (0, 0, 0),
        Some(Compose::HeadingJacobian) => (2 + 3 * n, 1 + 2 * n, 1),
        Some(Compose::HeadingJacobianDotQd) => (22, 12, 2),
        Some(Compose::HeadingJacobianDot) => (11 + 11 * n, 5 + 7 * n, 2 * n),
    };
    count.mul += mul;
    count.add += add;
    count.div += div;
    count
}

/// One function, emitted twice: as a free function and as a `State` method.
pub struct Emitted {
    /// `pub fn name(q, …)`, computing its own trigonometry.
    pub free: TokenStream,
    /// `pub fn name(&self, …)`, on the precomputed state.
    pub method: TokenStream,
    /// Operation counts of both.
    pub stats: FunctionStats,
    /// The basis functions (sines and cosines of angle combinations) the method loads.
    pub bases: Vec<Basis>,
}

/// A function's two programs: computing its own trigonometry, and on a `State`.
pub struct Programs {
    /// For the free function.
    pub free: Program,
    /// For the `State` method.
    pub state: Program,
}

/// Lowers `f` for both receivers: the costly step, plain data, so callers may run it on
/// several threads.
///
/// Two lowerings compete: the canonical form's ([`lower_with`]) and, for the dynamics, the
/// recursive algorithms' (`recursive::program`); the one with fewer operations
/// (multiplications, additions and negations together) is kept, the canonical one on a tie.
/// A third, the recursion on the base parameters' bodies (`recursive::regrouped_program`),
/// replaces the winner when it needs more than 5 % fewer operations.
/// The canonical form is not even lowered when one of its outputs has more than four times as
/// many terms as the recursive program has operations: a heuristic (factoring and shared
/// subexpressions can save more than one addition per term, but not at that ratio in practice),
/// which spares the tens of seconds that lowering 10⁵ terms costs (the Panda's C q̇).
pub fn programs(f: &Function, robot: &crate::robot::Robot) -> Programs {
    let outputs: Vec<&Expr> = f.outputs.iter().collect();
    let widest = f.outputs.iter().map(Expr::term_count).max().unwrap_or(0);
    let total = |p: &Program| {
        let c = p.total_op_count();
        c.mul + c.add + c.neg
    };
    let pick = |mode: TrigMode| match crate::recursive::program(robot, f, mode) {
        // The base parameters are inputs of the recursive program only (which computes every
        // dynamics function: `recursive::covers`).
        Some(recursive) if f.takes_parameters() => recursive,
        Some(recursive) if widest > 4 * total(&recursive) => recursive,
        Some(recursive) => {
            let canonical = lower_with(&outputs, mode);
            if total(&recursive) < total(&canonical) {
                recursive
            } else {
                canonical
            }
        }
        None => lower_with(&outputs, mode),
    };
    // The arm rows on the base parameters' bodies, kept by a margin: that program trades
    // multiplications for negations and another order of operations, which at a near tie
    // measured slower (the thesis arm's arm_torque, 183 against 185 operations, +7 %).
    let pick = |mode: TrigMode| {
        let best = pick(mode);
        match crate::recursive::regrouped_program(robot, f, mode) {
            Some(regrouped) if 20 * total(&regrouped) < 19 * total(&best) => regrouped,
            _ => best,
        }
    };
    Programs {
        free: pick(mode(Receiver::Free)),
        state: pick(mode(Receiver::State)),
    }
}

/// Emits `f` (of a robot with `n` joints and the constant angles `angles`, radians) in both
/// forms from its `programs`.
pub fn emit_function(
    f: &Function,
    programs: Programs,
    n: usize,
    angles: &[f64],
) -> Result<Emitted, NonFinite> {
    let Programs {
        free: free_program,
        state: state_program,
    } = programs;
    let name = format_ident!("{}", f.name());
    let ret = return_type(f);
    let params = extra_params(f.args);
    let nb = base_count(f);
    let free_params = if nb > 0 {
        quote!(#params, parameters: &Parameters)
    } else {
        params.clone()
    };
    let doc = doc_attrs(&f.doc);
    let (free_stmts, free_out, free_fused) =
        lowered(&free_program, n, angles, Receiver::Free, f.args, nb)?;
    let free_result = result(f, &free_out);
    let (state_stmts, state_out, state_fused) =
        lowered(&state_program, n, angles, Receiver::State, f.args, nb)?;
    let state_result = result(f, &state_out);
    let see = if nb > 0 {
        format!(
            " Computes its own sines and cosines; to share them between calls, build a [`State`] once with the parameters ([`State::with_parameters`]) and call [`State::{}`].",
            f.name()
        )
    } else {
        format!(
            " Computes its own sines and cosines; to share them between calls, build a [`State`] once and call [`State::{}`].",
            f.name()
        )
    };
    let free = quote! {
        #doc
        #[doc = ""]
        #[doc = #see]
        #[must_use]
        #[inline]
        pub fn #name(q: &[f64; N] #free_params) -> #ret {
            #free_stmts
            #free_result
        }
    };
    let method = quote! {
        #doc
        #[must_use]
        #[inline]
        pub fn #name(&self #params) -> #ret {
            #state_stmts
            #state_result
        }
    };
    Ok(Emitted {
        free,
        method,
        stats: FunctionStats {
            id: f.id,
            standalone: OpCount {
                fused: free_fused,
                ..with_composition(f, free_program.total_op_count())
            },
            on_state: OpCount {
                fused: state_fused,
                ..with_composition(f, state_program.total_op_count())
            },
            // With runtime parameters, zero for every β: the program computes nothing.
            zero: if f.takes_parameters() {
                free_program.outputs.iter().all(Option::is_none)
            } else {
                f.is_zero()
            },
        },
        bases: loaded_bases(&state_program),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::Var;

    /// The statements emitted for `instrs` with outputs `outputs`, and the multiply-add count.
    fn emitted(instrs: Vec<Instr>, outputs: Vec<u32>) -> (String, usize) {
        let program = Program {
            instrs,
            outputs: outputs.into_iter().map(Some).collect(),
        };
        let (stmts, _, fused) = lowered(&program, 3, &[], Receiver::Free, Args::QQdQdd, 0).unwrap();
        (stmts.to_string(), fused)
    }

    fn inputs() -> Vec<Instr> {
        (0..3).map(|i| Instr::Input(Var::Qd(i))).collect()
    }

    #[test]
    fn a_product_read_once_by_a_sum_is_a_multiply_add() {
        let mut sum = inputs();
        sum.extend([Instr::Mul(0, 1), Instr::Add(3, 2)]);
        let (code, fused) = emitted(sum, vec![4]);
        assert!(code.contains("mul_add ! (qd1 , qd2 , qd3)"), "{code}");
        assert_eq!(fused, 1);
        // c − a·b = (−a)·b + c; a·b − c = a·b + (−c).
        let mut minus = inputs();
        minus.extend([Instr::Mul(0, 1), Instr::Sub(2, 3)]);
        let (code, _) = emitted(minus, vec![4]);
        assert!(code.contains("mul_add ! (- qd1 , qd2 , qd3)"), "{code}");
        let mut less = inputs();
        less.extend([Instr::Mul(0, 1), Instr::Sub(3, 2)]);
        let (code, _) = emitted(less, vec![4]);
        assert!(code.contains("mul_add ! (qd1 , qd2 , - qd3)"), "{code}");
    }

    #[test]
    fn a_product_read_twice_or_returned_stays_a_product() {
        let mut twice = inputs();
        twice.extend([Instr::Mul(0, 1), Instr::Add(3, 2), Instr::Sub(3, 2)]);
        let (code, fused) = emitted(twice, vec![4, 5]);
        assert!(!code.contains("mul_add"), "{code}");
        assert_eq!(fused, 0);
        let mut returned = inputs();
        returned.extend([Instr::Mul(0, 1), Instr::Add(3, 2)]);
        let (code, fused) = emitted(returned, vec![3, 4]);
        assert!(!code.contains("mul_add"), "{code}");
        assert_eq!(fused, 0);
        // Two products into one sum: one fused, the other bound before it.
        let mut both = inputs();
        both.extend([Instr::Mul(0, 1), Instr::Mul(1, 2), Instr::Add(3, 4)]);
        let (code, fused) = emitted(both, vec![5]);
        assert_eq!(fused, 1);
        assert!(code.contains("let t0 = qd2 * qd3 ;"), "{code}");
        assert!(code.contains("mul_add ! (qd1 , qd2 , t0)"), "{code}");
    }
}
