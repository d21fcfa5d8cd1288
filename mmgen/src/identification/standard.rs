//! A body's ten standard inertial parameters (Khalil & Dombre, *Modeling, Identification and
//! Control of Robots*, 2002, §9.3): the inertia about the link frame's origin, the first
//! moments and the mass, in the link frame's axes.
//!
//! The dynamics are linear in them (and not in the description's centre-of-mass form), because
//! twice a body's kinetic energy is `m |v_O|² + 2 (m c)·(v_O × ω) + ωᵀ I_O ω` and its potential
//! energy `−gᵀ (m p_O + R (m c))`, with `O` the frame's origin.

use crate::dynamics::Body;
use crate::robot::Link;
use crate::sym::Expr;

/// One standard parameter of a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Standard {
    /// `XX`, the inertia tensor's xx entry about the frame's origin, kg·m².
    Xx,
    /// `XY`, its xy entry (the tensor's entry, `−∫ x y dm`), kg·m².
    Xy,
    /// `XZ`, kg·m².
    Xz,
    /// `YY`, kg·m².
    Yy,
    /// `YZ`, kg·m².
    Yz,
    /// `ZZ`, kg·m².
    Zz,
    /// `MX`, the first moment m·c_x, kg·m.
    Mx,
    /// `MY`, kg·m.
    My,
    /// `MZ`, kg·m.
    Mz,
    /// `M`, the mass, kg.
    M,
}

impl Standard {
    /// The ten, in Khalil & Dombre's order: the order of every emitted parameter vector (the
    /// payload's `π`).
    pub const ALL: [Standard; 10] = [
        Standard::Xx,
        Standard::Xy,
        Standard::Xz,
        Standard::Yy,
        Standard::Yz,
        Standard::Zz,
        Standard::Mx,
        Standard::My,
        Standard::Mz,
        Standard::M,
    ];

    /// The order in which a link's parameters are offered to the base set (see
    /// [`super::BaseParameters`]): Khalil & Dombre's order with YY, MZ and M moved last, the
    /// three their grouping rules eliminate for a revolute joint, so that those are the ones
    /// regrouped into the others wherever the rules apply.
    pub const PREFERENCE: [Standard; 10] = [
        Standard::Xx,
        Standard::Xy,
        Standard::Xz,
        Standard::Yz,
        Standard::Zz,
        Standard::Mx,
        Standard::My,
        Standard::Yy,
        Standard::Mz,
        Standard::M,
    ];

    /// Its position in [`Standard::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its name, as Khalil & Dombre write it: `XX`, …, `MX`, …, `M`.
    pub fn name(self) -> &'static str {
        ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"][self.index()]
    }

    /// The inertia entry (row, column) of an inertia parameter.
    fn entry(self) -> Option<(usize, usize)> {
        match self {
            Standard::Xx => Some((0, 0)),
            Standard::Xy => Some((0, 1)),
            Standard::Xz => Some((0, 2)),
            Standard::Yy => Some((1, 1)),
            Standard::Yz => Some((1, 2)),
            Standard::Zz => Some((2, 2)),
            _ => None,
        }
    }

    /// The axis of a first moment.
    fn first_moment_axis(self) -> Option<usize> {
        match self {
            Standard::Mx => Some(0),
            Standard::My => Some(1),
            Standard::Mz => Some(2),
            _ => None,
        }
    }

    /// Its value for `link` (given by its mass, centre of mass and inertia about the centre):
    /// `m c` for a first moment, and `I_O = I_C + m (|c|² 1 − c cᵀ)` (the parallel-axis
    /// theorem) for an inertia entry. Exact; a constant expression like the link's own numbers.
    pub fn value(self, link: &Link) -> Expr {
        let m = Expr::constant(link.mass.clone());
        let c = &link.com;
        if let Some(axis) = self.first_moment_axis() {
            return &m * &c[axis];
        }
        let Some((i, j)) = self.entry() else {
            return m;
        };
        let square: Expr = c.iter().map(|x| x * x).sum();
        let shift = if i == j {
            &square - &(&c[i] * &c[j])
        } else {
            -(&c[i] * &c[j])
        };
        &link.inertia[i][j] + &(&m * &shift)
    }

    /// The body about its link frame's origin with this parameter 1 and the others 0: its arm
    /// torques are this parameter's regressor column.
    pub(super) fn unit_body(self) -> Body {
        let mut body = Body::default();
        if let Some((i, j)) = self.entry() {
            body.inertia[i][j] = Expr::one();
            body.inertia[j][i] = Expr::one();
        } else if let Some(axis) = self.first_moment_axis() {
            body.moment[axis] = Expr::one();
        } else {
            body.mass = Expr::one();
        }
        body
    }
}
