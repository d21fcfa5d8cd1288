//! Cross-check of the angular Jacobians (built from joint axes, and times P in the robots'
//! coordinates) against an independent route: `S(ω) = Ṙ Rᵀ` from the rotation matrices.

mod common;

use mmgen::matrix::{Mat3, mat_mul, transpose};
use mmgen::{Coordinates, Expr, Kinematics, Span, Var};

fn vee_of_rdot_rt(r: &Mat3, j: usize) -> [Expr; 3] {
    let dr: Mat3 = core::array::from_fn(|a| core::array::from_fn(|b| r[a][b].diff(Var::Q(j))));
    let s = mat_mul(&dr, &transpose(r));
    // S = ∂R/∂q_j Rᵀ is skew-symmetric; its axial vector is column j of J_A.
    assert!((0..3).all(|a| s[a][a].is_zero()));
    [s[2][1].clone(), s[0][2].clone(), s[1][0].clone()]
}

#[test]
fn angular_jacobians_match_the_rotation_matrices() {
    for (name, robot) in common::robots() {
        for span in [Span::Whole, Span::ArmOnFixedPlatform] {
            for coordinates in [Coordinates::Relative, Coordinates::Robot] {
                let k = Kinematics::new(&robot, span, coordinates);
                for (l, link) in k.links().enumerate() {
                    for j in 0..robot.n() {
                        assert_eq!(
                            k.j_ang[l][j],
                            vee_of_rdot_rt(&k.rotation[l], j),
                            "{name} {span:?} {coordinates:?}: link {link} column {j}"
                        );
                    }
                }
            }
        }
    }
}
