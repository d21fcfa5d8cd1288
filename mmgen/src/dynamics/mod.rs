//! Dynamics: the full model by Lagrange, the thesis's reduced model, and the P transform.
//!
//! Everything is derived in relative coordinates first, exactly; [`PTransform`] maps to the
//! description's own convention. The full model is the reference the reduced one is proven
//! against (tests), and what simulation and full torque control use.

mod christoffel;
mod full;
mod gravity;
mod inertia;
mod ptransform;
mod reduced;

pub use christoffel::Symbol;
pub use full::FullModel;
pub use ptransform::{Left, PTransform};
pub use reduced::{Claims, ReducedModel};
