//! Dynamics: the full model by Lagrange, the thesis's reduced model, and the P transform.
//!
//! Everything is derived in relative coordinates first, exactly; [`PTransform`] maps to the
//! description's own convention. The full model is the reference the reduced one is proven
//! against (tests), and what simulation and full torque control use.

mod body;
mod christoffel;
mod full;
mod gravity;
mod inertia;
mod ptransform;
mod reduced;

pub(crate) use body::Body;
pub use christoffel::Symbol;
pub use full::FullModel;
pub use ptransform::{Block, Left, PTransform};
pub use reduced::{Claims, ReducedModel};

#[cfg(test)]
mod tests {
    use crate::robot::Robot;
    use crate::sym::Expr;

    /// The capacity argument of `sym::term::capacity_overflow`: every model derived from the
    /// descriptions in `robots/` uses a small part of the keys (|k_i| ≤ 127, exponents ≤ 255).
    #[test]
    fn derived_models_stay_inside_the_key_capacity() {
        for (name, text) in [
            (
                "arm4_fixed",
                include_str!("../../../robots/arm4_fixed.toml"),
            ),
            (
                "planar2r_vertical",
                include_str!("../../../robots/planar2r_vertical.toml"),
            ),
            (
                "puma560_xr4000",
                include_str!("../../../robots/puma560_xr4000.toml"),
            ),
            (
                "scara_lift",
                include_str!("../../../robots/scara_lift.toml"),
            ),
            (
                "xr4000_arm4",
                include_str!("../../../robots/xr4000_arm4.toml"),
            ),
            (
                "xr4000_arm4_relative",
                include_str!("../../../robots/xr4000_arm4_relative.toml"),
            ),
        ] {
            let robot = Robot::from_toml(name, text).unwrap();
            let derived = crate::codegen::Derived::new(&robot);
            let exprs = derived
                .full
                .h
                .iter()
                .chain(&derived.full.c)
                .flatten()
                .chain(&derived.full.c_qd)
                .chain(&derived.full.g)
                .chain(derived.reduced.h_m.iter().flatten())
                .chain(derived.reduced.c_pmm_qd.iter())
                .chain(derived.task.jacobian.iter().flatten())
                .chain(&derived.task.jacobian_dot_qd);
            let (k, e) = exprs
                .map(Expr::key_extent)
                .fold((0, 0), |(k, e), (a, b)| (k.max(a), e.max(b)));
            // Measured: |k_i| ≤ 2 and exponents ≤ 2 for all six.
            assert!(
                k <= 4 && e <= 4,
                "{name}: |k_i| up to {k}, exponents up to {e}"
            );
        }
    }
}
