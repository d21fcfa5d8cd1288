//! The base parameters as people read them: `β3 = ZZ[q4] + 0.0338560 M[q5] + …`.

use super::base::BaseParameters;
use crate::robot::Robot;
use crate::sym::{Point, Rational};

/// A coefficient as a user wrote numbers where exact (`0.184`), else as a fraction.
fn show(x: &Rational) -> String {
    x.to_decimal().unwrap_or_else(|| x.to_string())
}

impl BaseParameters {
    /// Standard parameter `j`'s name: `ZZ[q4]`, the parameter and its joint's name.
    pub fn name(&self, robot: &Robot, j: usize) -> String {
        let (link, parameter) = self.standard[j];
        format!("{}[{}]", parameter.name(), robot.joints[link].name)
    }

    /// β_s's regrouping formula in the standard parameters, without its value.
    pub fn formula(&self, robot: &Robot, s: usize) -> String {
        let mut text = String::new();
        for (i, (j, c)) in self.formulas[s].iter().enumerate() {
            let name = self.name(robot, *j);
            let magnitude = show(&c.abs());
            let sign = c.signum() < 0;
            match (i, sign) {
                (0, false) => {}
                (0, true) => text.push('−'),
                (_, false) => text.push_str(" + "),
                (_, true) => text.push_str(" − "),
            }
            if magnitude != "1" {
                text.push_str(&magnitude);
                text.push(' ');
            }
            text.push_str(&name);
        }
        text
    }

    /// Every base parameter's formula and value (for `robot`'s numbers), one per line, then the
    /// parameters that have no effect.
    pub fn describe(&self, robot: &Robot) -> String {
        let angles = robot.constant_angle_values();
        let point = Point {
            angles: &angles,
            ..Point::default()
        };
        let values = self.values(robot);
        let mut text = format!(
            "{nb} base parameters of the arm rows (of {ns} standard ones: 10 per arm body, about its frame's origin, in its axes), on {base}:\n",
            nb = self.len(),
            ns = self.standard.len(),
            base = if robot.p() == 0 {
                "a fixed base"
            } else {
                "the moving platform (its accelerations identify more than a fixed base would)"
            },
        );
        for (s, value) in values.iter().enumerate() {
            text.push_str(&format!(
                "  β{} = {}   = {:.9e}\n",
                s + 1,
                self.formula(robot, s),
                // + 0.0: a zero value prints without a sign.
                value.eval(&point) + 0.0
            ));
        }
        if self.may_not_be_minimal {
            text.push_str("note: the columns involve the robot's constant angles φ; dependencies with coefficients in cos φ, sin φ are not found, so this set may not be minimal\n");
        }
        if !self.unidentifiable.is_empty() {
            let names: Vec<String> = self
                .unidentifiable
                .iter()
                .map(|&j| self.name(robot, j))
                .collect();
            text.push_str(&format!(
                "no effect on the arm torques: {}\n",
                names.join(", ")
            ));
        }
        text
    }
}
