//! The chain as the recursive algorithms see it: per link its constant frames, its body, and the
//! joint inputs of one state, in relative coordinates; plus the small vector algebra they share.

use super::scalar::Scalar;
use crate::robot::frames::dh_frames;
use crate::robot::{Frame, Geometry, JointKind, Robot};
use crate::sym::{Expr, Mat3, Rational};

/// A 3-vector.
pub type V3<S> = [S; 3];
/// A 3×3 matrix, row-major.
pub type M3<S> = [[S; 3]; 3];

/// `a + b`.
pub fn add<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    core::array::from_fn(|i| a[i].add(&b[i]))
}

/// `k a`.
pub fn scale<S: Scalar>(k: &S, a: &V3<S>) -> V3<S> {
    core::array::from_fn(|i| k.mul(&a[i]))
}

/// `a · b`.
pub fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1])).add(&a[2].mul(&b[2]))
}

/// `a × b`.
pub fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// `R v`.
pub fn mv<S: Scalar>(r: &M3<S>, v: &V3<S>) -> V3<S> {
    core::array::from_fn(|i| dot(&r[i], v))
}

/// `Rᵀ v`.
pub fn mtv<S: Scalar>(r: &M3<S>, v: &V3<S>) -> V3<S> {
    core::array::from_fn(|i| {
        r[0][i]
            .mul(&v[0])
            .add(&r[1][i].mul(&v[1]))
            .add(&r[2][i].mul(&v[2]))
    })
}

/// `A B`.
pub fn mm<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            a[i][0]
                .mul(&b[0][j])
                .add(&a[i][1].mul(&b[1][j]))
                .add(&a[i][2].mul(&b[2][j]))
        })
    })
}

/// `Aᵀ`.
pub fn transpose<S: Scalar>(a: &M3<S>) -> M3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| a[j][i].clone()))
}

fn vec_of<S: Scalar>(v: &[Expr; 3]) -> V3<S> {
    core::array::from_fn(|i| S::constant(&v[i]))
}

fn mat_of<S: Scalar>(m: &Mat3) -> M3<S> {
    core::array::from_fn(|i| vec_of(&m[i]))
}

/// One link's constants: `T_i = before · Z(q_i) · after` (the base folded into the first
/// link's `before`), its joint's axis and a point of it, and its body.
pub struct Link<S> {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// `before`'s rotation.
    pub before_r: M3<S>,
    /// `before`'s translation: a point of the joint axis, in the parent frame.
    pub before_t: V3<S>,
    /// `after`'s rotation.
    pub after_r: M3<S>,
    /// `after`'s translation.
    pub after_t: V3<S>,
    /// The joint axis in the parent frame, `before_r e_z`.
    pub axis_parent: V3<S>,
    /// The joint axis in the link frame, `after_rᵀ e_z` (constant for both kinds).
    pub axis: V3<S>,
    /// For a revolute joint, the link origin relative to the axis point, in the link frame:
    /// `after_rᵀ after_t` (constant).
    pub offset: V3<S>,
    /// Its body.
    pub body: Body<S>,
}

/// A link's rigid body, in its frame's axes.
#[derive(Clone)]
pub enum Body<S> {
    /// About its centre of mass: the description's numbers.
    Centre {
        /// m.
        mass: S,
        /// The centre of mass c, link frame.
        com: V3<S>,
        /// The inertia about c.
        inertia: M3<S>,
    },
    /// About the link frame's origin: the ten standard parameters, in which the dynamics are
    /// linear (for parameters that are inputs).
    Origin {
        /// M.
        mass: S,
        /// The first moment h = m c: MX, MY, MZ.
        first: V3<S>,
        /// The inertia about the origin: XX … ZZ.
        inertia: M3<S>,
    },
}

impl<S: Scalar> Body<S> {
    /// The body of standard parameters `values`, in [`crate::Standard::ALL`]'s order.
    pub fn from_standard(values: [S; 10]) -> Self {
        let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = values;
        Body::Origin {
            mass: m,
            first: [mx, my, mz],
            inertia: [
                [xx.clone(), xy.clone(), xz.clone()],
                [xy, yy, yz.clone()],
                [xz, yz, zz],
            ],
        }
    }

    /// Every number of the body mapped by `f`.
    pub fn map<T>(&self, f: impl Fn(&S) -> T) -> Body<T> {
        let v = |x: &V3<S>| -> V3<T> { core::array::from_fn(|i| f(&x[i])) };
        let m = |x: &M3<S>| -> M3<T> {
            core::array::from_fn(|i| core::array::from_fn(|j| f(&x[i][j])))
        };
        match self {
            Body::Centre { mass, com, inertia } => Body::Centre {
                mass: f(mass),
                com: v(com),
                inertia: m(inertia),
            },
            Body::Origin {
                mass,
                first,
                inertia,
            } => Body::Origin {
                mass: f(mass),
                first: v(first),
                inertia: m(inertia),
            },
        }
    }

    /// `(m, h, I_o)`: the body about the link origin, `h = m c`, `I_o = I_c − m [c]×[c]×`.
    pub fn at_origin(&self) -> (S, V3<S>, M3<S>) {
        match self {
            Body::Centre { mass, com, inertia } => (
                mass.clone(),
                scale(mass, com),
                mat_sub(inertia, &mat_scale(mass, &skew_product(com, com))),
            ),
            Body::Origin {
                mass,
                first,
                inertia,
            } => (mass.clone(), first.clone(), inertia.clone()),
        }
    }
}

/// `[a]× [b]×` as a matrix: `b aᵀ − (a·b) E`.
pub fn skew_product<S: Scalar>(a: &V3<S>, b: &V3<S>) -> M3<S> {
    let ab = dot(a, b);
    core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            let outer = b[i].mul(&a[j]);
            if i == j { outer.sub(&ab) } else { outer }
        })
    })
}

/// `A + B`.
pub fn mat_add<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j].add(&b[i][j])))
}

/// `A − B`.
pub fn mat_sub<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j].sub(&b[i][j])))
}

/// `k A`.
pub fn mat_scale<S: Scalar>(k: &S, a: &M3<S>) -> M3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| k.mul(&a[i][j])))
}

/// The links of `robot` from joint `first` on, the base (when `first` is 0) folded into the
/// first, with the description's bodies.
pub fn links<S: Scalar>(robot: &Robot, first: usize) -> Vec<Link<S>> {
    links_with(robot, first, |i| {
        let link = &robot.joints[i].link;
        Body::Centre {
            mass: S::constant(&Expr::constant(link.mass.clone())),
            com: vec_of(&link.com),
            inertia: mat_of(&link.inertia),
        }
    })
}

/// [`links`] with joint i's body `body(i)`.
pub fn links_with<S: Scalar>(
    robot: &Robot,
    first: usize,
    body: impl Fn(usize) -> Body<S>,
) -> Vec<Link<S>> {
    robot
        .joints
        .iter()
        .enumerate()
        .skip(first)
        .map(|(i, j)| {
            let (mut before, after) = match &j.geometry {
                Geometry::Dh(row) => dh_frames(row, robot.dh),
                Geometry::Frames { before, after } => (before.clone(), after.clone()),
            };
            if i == 0 {
                before = robot.base.then(&before);
            }
            let ez = || [Expr::zero(), Expr::zero(), Expr::constant(Rational::ONE)];
            let at = transpose_expr(&after);
            Link {
                kind: j.kind,
                before_r: mat_of(&before.rotation),
                before_t: vec_of(&before.translation),
                after_r: mat_of(&after.rotation),
                after_t: vec_of(&after.translation),
                axis_parent: vec_of(&crate::sym::matrix::mat_vec(&before.rotation, &ez())),
                axis: vec_of(&crate::sym::matrix::mat_vec(&at, &ez())),
                offset: vec_of(&crate::sym::matrix::mat_vec(&at, &after.translation)),
                body: body(i),
            }
        })
        .collect()
}

fn transpose_expr(f: &Frame) -> Mat3 {
    crate::sym::matrix::transpose(&f.rotation)
}

/// One joint's input at a state, relative coordinates.
#[derive(Clone)]
pub enum JointInput<S> {
    /// cos and sin of a revolute joint's relative angle.
    Revolute(S, S),
    /// A prismatic joint's coordinate.
    Prismatic(S),
}

/// `(R_i, p_i)`: link i's frame in its parent's at the input.
pub fn local<S: Scalar>(link: &Link<S>, input: &JointInput<S>) -> (M3<S>, V3<S>) {
    let zero = S::zero;
    let one = || S::constant(&Expr::constant(Rational::ONE));
    match input {
        JointInput::Revolute(c, s) => {
            let rz = [
                [c.clone(), s.neg(), zero()],
                [s.clone(), c.clone(), zero()],
                [zero(), zero(), one()],
            ];
            let inner = mm(&rz, &link.after_r);
            let r = mm(&link.before_r, &inner);
            let p = add(&link.before_t, &mv(&link.before_r, &mv(&rz, &link.after_t)));
            (r, p)
        }
        JointInput::Prismatic(q) => {
            let r = mm(&link.before_r, &link.after_r);
            let slide = [
                link.after_t[0].clone(),
                link.after_t[1].clone(),
                link.after_t[2].add(q),
            ];
            let p = add(&link.before_t, &mv(&link.before_r, &slide));
            (r, p)
        }
    }
}
