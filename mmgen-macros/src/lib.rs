//! `mobile_manipulator!`: mmgen's emitted model, expanded inside a user crate.
//!
//! This crate is the workspace's home for the proc-macro. It stays thin by design: it will
//! parse the macro input, call the `mmgen` library, and turn description errors into
//! `compile_error!` at the right span. The macro itself is delivered with the issue
//! "Proc-macro `mobile_manipulator!` for user crates"; until then this crate exports nothing.
