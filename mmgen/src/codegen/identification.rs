//! The `identification` module's constants: the base parameters' values, with their formulas.

use proc_macro2::TokenStream;
use quote::quote;

use super::Derived;
use super::emit::{NonFinite, literal};
use crate::robot::{ParameterForm, Robot};
use crate::sym::Point;

/// `BASE_PARAMETERS`, documented formula by formula.
pub(super) fn identification_items(
    robot: &Robot,
    derived: &Derived,
) -> Result<TokenStream, NonFinite> {
    let base = &derived.base;
    let angles = robot.constant_angle_values();
    let point = Point {
        angles: &angles,
        ..Point::default()
    };
    let values = base
        .values(robot)
        .iter()
        .map(|v| {
            let x = v
                .as_constant()
                .map_or_else(|| v.eval(&point), |c| c.to_f64());
            // A zero prints without a sign.
            let x = x + 0.0;
            let magnitude = literal(x.abs())?;
            Ok(if x < 0.0 {
                quote!(-#magnitude)
            } else {
                magnitude
            })
        })
        .collect::<Result<Vec<_>, NonFinite>>()?;
    let on = if robot.p() == 0 {
        "a fixed base"
    } else {
        "the moving platform, in q = [q_p; q_m]: the platform's accelerations act on the arm like gravity in the floor plane, so more combinations are identifiable than for the same arm on a fixed base"
    };
    let mut doc = vec![
        format!(
            " The base parameters β of the arm rows, NB = {nb}, for the description's numbers: the minimal linear combinations of the standard parameters (10 per arm body: XX, XY, XZ, YY, YZ, ZZ about the link frame's origin, MX, MY, MZ = m·c, M; in the link frame's axes) that determine the arm torques, on {on}.",
            nb = base.len()
        ),
        String::new(),
        " Found exactly (elimination over ℚ of the exact regressor columns, the arm's links from the base outward, in each XX, XY, XZ, YZ, ZZ, MX, MY, YY, MZ, M); `arm_torque = base_regressor · BASE_PARAMETERS`. The regrouping formulas:".to_owned(),
        String::new(),
        " ```text".to_owned(),
    ];
    for s in 0..base.len() {
        doc.push(format!(" β{} = {}", s + 1, base.formula(robot, s)));
    }
    doc.push(" ```".to_owned());
    if base.may_not_be_minimal {
        doc.push(String::new());
        doc.push(" The regressor involves the robot's constant angles φ: dependencies with coefficients in cos φ, sin φ are not found by the elimination over ℚ, so this set may not be minimal (`arm_torque = base_regressor · BASE_PARAMETERS` holds regardless).".to_owned());
    }
    if !base.unidentifiable.is_empty() {
        let names: Vec<String> = base
            .unidentifiable
            .iter()
            .map(|&j| format!("`{}`", base.name(robot, j)))
            .collect();
        doc.push(String::new());
        doc.push(format!(
            " No effect on the arm torques (not identifiable from them): {}.",
            names.join(", ")
        ));
    }
    let parameters = if robot.parameters == ParameterForm::Runtime {
        parameters_struct()
    } else {
        TokenStream::new()
    };
    Ok(quote! {
        #(#[doc = #doc])*
        pub const BASE_PARAMETERS: [f64; NB] = [#(#values),*];

        #parameters
    })
}

/// `Parameters`, the argument of every dynamics function of a model generated with runtime
/// parameters.
fn parameters_struct() -> TokenStream {
    quote! {
        /// The base parameters β the dynamics take at run time (the description's
        /// `[model] parameters = "runtime"`): every function of H, C and g takes them, as
        /// `parameters: &Parameters` or from the [`State`](super::State) (built by
        /// [`State::with_parameters`](super::State::with_parameters)), and stays
        /// straight-line code, so identified values apply without regenerating.
        ///
        /// The arm rows are exact for any β: `arm_torque(q, q̇, q̈, β) = base_regressor(q, q̇,
        /// q̈) · β`, and so are H's arm rows and (by symmetry) its arm columns, C q̇'s and g's.
        /// H's platform block `H_pp` (and Ḣ's) and the platform rows of C q̇ and g keep the
        /// description's values: the arm's drives do not measure them (the platform is
        /// velocity-controlled), so they are not identifiable from the arm torques; the
        /// platform rows of `inverse_dynamics` are `H_pp q̈_p + H_pm(β) q̈_m + c_p + g_p`. With
        /// [`Parameters::DESCRIPTION`] every function equals the specialised model's (to the
        /// rounding of [`BASE_PARAMETERS`]).
        ///
        /// β from an identification need not be physically consistent: far from the
        /// description's, H_m or H may stop being positive definite, where the controller's
        /// weight and `forward_dynamics` fall back as their documentation says. Check the
        /// identified H_m (e.g. its Cholesky factor) before applying β to hardware.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Parameters {
            /// β, in the order and units of [`BASE_PARAMETERS`].
            pub base: [f64; NB],
        }

        impl Parameters {
            /// The description's values, [`BASE_PARAMETERS`].
            pub const DESCRIPTION: Parameters = Parameters {
                base: BASE_PARAMETERS,
            };
        }

        impl Default for Parameters {
            /// [`Parameters::DESCRIPTION`].
            fn default() -> Self {
                Self::DESCRIPTION
            }
        }
    }
}
