//! Top-view geometry of the XR4000 with its planar arm, for loads applied along the links
//! and for drawing: the platform outline, the joint positions and the Jacobian of any point on
//! a link. The generated crate gives only the task point and the arm base; these are the same
//! formulas (2.3) extended to intermediate points, and a test checks them against the crate.
//!
//! Coordinates are the generated crate's: `q = [x, y, φ, q4, q5, q6, q7]`, arm angles absolute
//! (measured from the platform), so link `i` points along `φ + q_i`.

use xr4000_arm4::{M, N};

/// The thesis robot's joint coordinates (or a vector indexed like them).
pub type Q = [f64; N];

/// L3, the arm base's offset from the platform centre, m (section 2.3).
pub const BASE_OFFSET: f64 = 0.207;
/// L4 … L7, the arm link lengths, m.
pub const LINKS: [f64; M] = [0.184, 0.184, 0.184, 0.203];
/// The platform's radius (Ø 0.64 m, section 2.1), m.
pub const PLATFORM_RADIUS: f64 = 0.32;

/// A point of the robot that a load can act on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    /// The platform centre (the slides' origin).
    PlatformCentre,
    /// On arm link `link` (0 = the first arm link, q4), `along` metres from its proximal joint.
    Link { link: usize, along: f64 },
}

impl Point {
    /// The far end of arm link `link` (0-based); link 1 is the thesis's "segment 2".
    #[must_use]
    pub fn link_end(link: usize) -> Self {
        Self::Link {
            link,
            along: LINKS[link],
        }
    }

    /// The tool point, the end of the last link.
    #[must_use]
    pub fn tip() -> Self {
        Self::link_end(M - 1)
    }
}

fn direction(q: &[f64; N], link: usize) -> [f64; 2] {
    let angle = q[2] + q[3 + link];
    [angle.cos(), angle.sin()]
}

/// The arm base and the end of every arm link, in order (m, world frame).
#[must_use]
pub fn joints(q: &[f64; N]) -> [[f64; 2]; M + 1] {
    let mut out = [[0.0; 2]; M + 1];
    out[0] = [
        q[0] + BASE_OFFSET * q[2].cos(),
        q[1] + BASE_OFFSET * q[2].sin(),
    ];
    for i in 0..M {
        let u = direction(q, i);
        out[i + 1] = [out[i][0] + LINKS[i] * u[0], out[i][1] + LINKS[i] * u[1]];
    }
    out
}

/// The world position of a point.
#[must_use]
pub fn position(q: &[f64; N], point: Point) -> [f64; 2] {
    match point {
        Point::PlatformCentre => [q[0], q[1]],
        Point::Link { link, along } => {
            let start = joints(q)[link];
            let u = direction(q, link);
            [start[0] + along * u[0], start[1] + along * u[1]]
        }
    }
}

/// The point's Jacobian ∂p/∂q (2 × N): the slides move it rigidly, φ turns it about the
/// platform centre, and an absolute arm angle moves only its own link and the links beyond.
#[must_use]
pub fn jacobian(q: &[f64; N], point: Point) -> [[f64; N]; 2] {
    let mut j = [[0.0; N]; 2];
    j[0][0] = 1.0;
    j[1][1] = 1.0;
    let Point::Link { link, along } = point else {
        return j;
    };
    let p = position(q, point);
    j[0][2] = -(p[1] - q[1]);
    j[1][2] = p[0] - q[0];
    for i in 0..=link {
        let length = if i == link { along } else { LINKS[i] };
        let u = direction(q, i);
        j[0][3 + i] = -length * u[1];
        j[1][3 + i] = length * u[0];
    }
    j
}

/// The generalised force `Jᵀ F` of a planar force `force` (N) at `point`.
#[must_use]
pub fn generalised_force(q: &[f64; N], point: Point, force: [f64; 2]) -> [f64; N] {
    let j = jacobian(q, point);
    core::array::from_fn(|c| j[0][c] * force[0] + j[1][c] * force[1])
}

/// The point of arm link `link` nearest to `target`, and its distance along the link.
#[must_use]
pub fn nearest_on_link(q: &[f64; N], link: usize, target: [f64; 2]) -> (Point, [f64; 2]) {
    let start = joints(q)[link];
    let u = direction(q, link);
    let along =
        ((target[0] - start[0]) * u[0] + (target[1] - start[1]) * u[1]).clamp(0.0, LINKS[link]);
    let point = Point::Link { link, along };
    (point, position(q, point))
}
