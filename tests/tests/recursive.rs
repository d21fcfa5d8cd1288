//! The recursive path (Newton–Euler and composite bodies, traced into the emitted programs)
//! equals the Lagrange model of record exactly, for every robot in `robots/`: the same
//! algorithm run on canonical expressions gives term-for-term the same functions.

mod common;

use mmgen::codegen::Derived;
use mmgen::codegen::functions::functions;

#[test]
fn recursive_path_equals_the_lagrange_model_exactly() {
    let mut compared = 0;
    for (name, robot) in common::robots() {
        let derived = Derived::new(&robot);
        for f in functions(&robot, &derived) {
            let Some(recursive) = mmgen::canonical_outputs(&robot, &f) else {
                continue;
            };
            assert_eq!(recursive.len(), f.outputs.len(), "{name} {}", f.name());
            for (k, (a, b)) in recursive.iter().zip(&f.outputs).enumerate() {
                assert_eq!(a, b, "{name} {} output {k}: recursive ≠ Lagrange", f.name());
            }
            compared += 1;
        }
    }
    // Ten functions on each of the robots.
    assert!(compared >= 10 * 7, "only {compared} functions compared");
}

/// The programs lowered for emission, proven: every function's two programs (the free
/// function's, computing its own trigonometry by the addition formulas, and the `State`
/// method's, on loaded basis functions), whichever lowering produced them, evaluated
/// instruction by instruction in exact arithmetic, equal the Lagrange model's canonical outputs
/// term for term (a model with runtime parameters at the description's exact base parameters,
/// which it must then equal; other values are checked in `runtime_parameters.rs`); and the program of `State::new` computes every basis function the methods
/// load. (What emission does after — constants rounded to `f64`, products fused into
/// multiply-adds — the numeric tests check, to 1e-12.)
///
/// One exception, for time: the Panda's two regressors, whose canonical expansions alone take
/// about three minutes here. Their programs are traced by the same Newton–Euler regressor as
/// the other eight robots' (proven here), that algorithm on the Panda is proven equal to the
/// Lagrange model by [`recursive_path_equals_the_lagrange_model_exactly`], and the emitted
/// functions are checked numerically (`identification.rs`: `Y_β β = arm_torque` at 1000 states).
#[test]
fn every_emitted_program_equals_the_lagrange_model_exactly() {
    use mmgen::lower::{Instr, TrigMode, lower_with};
    let mut compared = 0;
    for (name, robot) in common::robots() {
        let derived = Derived::new(&robot);
        // A model with runtime parameters at the description's exact base parameters.
        let beta = derived.base.values(&robot);
        let mut bases = std::collections::BTreeSet::new();
        for f in functions(&robot, &derived) {
            let programs = mmgen::codegen::programs(&f, &robot);
            for instr in &programs.state.instrs {
                if let Instr::Basis(t) = instr {
                    bases.insert(*t);
                }
            }
            if name == "panda_mobile" && !f.parameters.is_empty() {
                continue;
            }
            for (receiver, program) in [("free", &programs.free), ("State", &programs.state)] {
                let exprs = program.to_exprs_at(&beta);
                assert_eq!(exprs.len(), f.outputs.len(), "{name} {}", f.name());
                for (k, (a, b)) in exprs.iter().zip(&f.outputs).enumerate() {
                    assert_eq!(
                        a,
                        b,
                        "{name} {} ({receiver}) output {k}: program ≠ Lagrange",
                        f.name()
                    );
                }
                compared += 1;
            }
        }
        // State::new: the bases from the joints' sines and cosines (as the state module
        // lowers them).
        let exprs: Vec<mmgen::Expr> = bases.iter().map(|t| t.to_expr()).collect();
        let program = lower_with(&exprs.iter().collect::<Vec<_>>(), TrigMode::Inline);
        assert_eq!(program.to_exprs(), exprs, "{name}: State::new's bases");
    }
    // Twenty-three functions, two programs each, on each of the robots (the Panda's two
    // regressors aside).
    assert!(
        compared >= 2 * (23 * 9 - 2),
        "only {compared} programs compared"
    );
}
