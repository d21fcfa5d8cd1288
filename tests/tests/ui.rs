//! `mobile_manipulator!` diagnostics (trybuild): one broken rule per file under `tests/ui/`,
//! with the compiler's message checked in beside it; and user crates that compile and run.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}
