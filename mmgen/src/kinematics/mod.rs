//! Kinematics: DH parameters → symbolic frames, centres of mass, link Jacobians (2.12), and
//! the task point's forward kinematics, Jacobian and J̇ q̇.

mod chain;
mod dh;

pub use chain::{
    Coordinates, Heading, Kinematics, Span, Task, jacobian_of, time_derivative, velocity_product,
};
