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
            let Some(recursive) = mmgen::canonical_outputs(&robot, f.id) else {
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
