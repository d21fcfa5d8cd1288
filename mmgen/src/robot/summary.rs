//! The human-readable summary `mmgen check` prints.

use core::fmt;

use super::exact::Exact;
use super::model::*;
use crate::sym::Rational;

/// A number as a user wrote it where that is exact (`0.9`), else as a fraction.
fn show(x: &Rational) -> String {
    x.to_decimal().unwrap_or_else(|| x.to_string())
}

/// An exact constant: `-0.785398`, `3π/4`, `π/8`.
fn show_exact(x: &Exact) -> String {
    if x.pi_power == 0 {
        return show(&x.value);
    }
    let text = x.value.to_string();
    let (num, den) = text.split_once('/').unwrap_or((&text, "1"));
    let pi = match x.pi_power {
        1 => "π".to_owned(),
        k => format!("π^{k}"),
    };
    let num = match num {
        "1" => pi,
        "-1" => format!("-{pi}"),
        n => format!("{n}{pi}"),
    };
    if den == "1" {
        num
    } else {
        format!("{num}/{den}")
    }
}

/// What a constant angle was written as: the number, or the joint axis it is the angle of.
fn show_angle(angle: &ConstantAngle) -> String {
    match angle {
        ConstantAngle::Value(v) => show_exact(v),
        ConstantAngle::Direction { y, x } => format!("atan2({}, {})", show(y), show(x)),
        ConstantAngle::Inclination {
            horizontal_squared,
            z,
        } => format!("atan2(√{}, {})", show(horizontal_squared), show(z)),
    }
}

/// `k·π/2` as people write it: `0`, `π/2`, `−π`, `3π/2`.
fn quarter_turns(k: i64) -> String {
    let sign = if k < 0 { "−" } else { "" };
    let m = k.unsigned_abs();
    let magnitude = match (m, m % 2) {
        (0, _) => return "0".to_owned(),
        (1, _) => "π/2".to_owned(),
        (2, _) => "π".to_owned(),
        (m, 0) => format!("{}π", m / 2),
        (m, _) => format!("{m}π/2"),
    };
    format!("{sign}{magnitude}")
}

/// A small angle in radians, two significant digits, with a true minus sign: `−4.9e-12`.
fn small(x: f64) -> String {
    format!("{x:.1e}").replace('-', "−").replace("e−", "e-")
}

impl fmt::Display for Robot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, p, m) = (self.n(), self.p(), self.m());
        writeln!(
            f,
            "robot {}: n = {n} (p = {p} platform, m = {m} arm)",
            self.name
        )?;
        if let Some(d) = &self.platform.drive {
            let limit = |x: &Option<Rational>| x.as_ref().map_or("none".to_owned(), show);
            writeln!(
                f,
                "platform: differential drive (x, y, yaw; commanded by v, ω): axle at x_a = {} m, wheel radius {} m, track {} m; |v| ≤ {}, |ω| ≤ {}, |v̇| ≤ {}, |ω̇| ≤ {}",
                show(&d.axle),
                show(&d.wheel_radius),
                show(&d.track),
                limit(&d.velocity[0]),
                limit(&d.velocity[1]),
                limit(&d.acceleration[0]),
                limit(&d.acceleration[1]),
            )?;
        }
        let dh = match self.dh {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        };
        let convention = match self.convention {
            AngleConvention::Relative => "relative",
            AngleConvention::Absolute => "absolute (thesis 2.5.1)",
        };
        if self.joints.iter().any(|j| j.dh().is_some()) {
            writeln!(f, "DH convention: {dh}; arm angles: {convention}")?;
        } else {
            writeln!(f, "arm angles: {convention}")?;
        }
        if self.parameters == ParameterForm::Runtime {
            writeln!(
                f,
                "inertial parameters: at run time (the base parameters β are an argument of the dynamics)"
            )?;
        }
        let width = self
            .joints
            .iter()
            .map(|j| j.name.chars().count())
            .max()
            .unwrap_or(0)
            .max(8);
        writeln!(f, "joints:")?;
        for (i, j) in self.joints.iter().enumerate() {
            let kind = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            };
            let part = if i < p { "platform" } else { "arm" };
            writeln!(
                f,
                "  {:>2}  {:<width$} {:<9} {:<8} mass {} kg",
                i + 1,
                j.name,
                kind,
                part,
                show(&j.link.mass)
            )?;
        }
        let task = match self.task.kind {
            TaskKind::Planar => "planar (world x, y)",
            TaskKind::Position => "position (world x, y, z)",
            TaskKind::PlanarPose => "planar pose (world x, y, heading about z)",
            TaskKind::Pose => "pose (world x, y, z, orientation)",
        };
        writeln!(
            f,
            "task: {task}, tool on link `{}`",
            self.joints[self.task.link].name
        )?;
        if self.controller.posture_gain.to_f64() > 0.0 {
            let rest: Vec<String> = self.rest().iter().map(|x| format!("{x}")).collect();
            let source = if self.controller.rest.is_some() {
                "the description's"
            } else {
                "by default each joint's mid-range, 0 where it has no limits: set [controller] rest"
            };
            writeln!(
                f,
                "posture law: K_r = {} /s towards rest [{}] ({source})",
                show(&self.controller.posture_gain),
                rest.join(", ")
            )?;
        }
        if !self.roundings.is_empty() {
            writeln!(
                f,
                "angles read as the quarter turn within 1e-6 rad of them:"
            )?;
            for r in &self.roundings {
                writeln!(
                    f,
                    "  {}: {}: {} read as {} ({} rad)",
                    r.location,
                    r.what,
                    show_angle(&r.angle),
                    quarter_turns(r.quarter_turns),
                    small(r.size())
                )?;
            }
        }
        if !self.constant_angles.is_empty() {
            writeln!(f, "constant angles kept exact, as symbols φ:")?;
            for (i, a) in self.constant_angles.iter().enumerate() {
                let text = show_angle(a);
                match a {
                    ConstantAngle::Value(v) if v.pi_power == 0 => {
                        writeln!(f, "  φ{} = {text} rad", i + 1)?;
                    }
                    _ => writeln!(f, "  φ{} = {text} ≈ {:.9} rad", i + 1, a.radians())?,
                }
            }
        }
        writeln!(f, "P (q_r = P q_nr, eq. 2.25):")?;
        for row in self.p_matrix() {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:>2}")).collect();
            writeln!(f, "  [{} ]", cells.join(" "))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_read_as_written() {
        let q = |n: i128, d: i128| Rational::new(n, d).unwrap();
        let exact = |value, pi_power| Exact { value, pi_power };
        let cases: &[(String, &str)] = &[
            (quarter_turns(0), "0"),
            (quarter_turns(1), "π/2"),
            (quarter_turns(-1), "−π/2"),
            (quarter_turns(-2), "−π"),
            (quarter_turns(3), "3π/2"),
            (quarter_turns(4), "2π"),
            (small(-4.8966e-12), "−4.9e-12"),
            (small(2.07e-13), "2.1e-13"),
            (show_exact(&exact(q(-3, 4), 1)), "-3π/4"),
            (show_exact(&exact(q(1, 8), 1)), "π/8"),
            (show_exact(&exact(q(-1, 1), 1)), "-π"),
            (show_exact(&exact(q(1, 3), 0)), "1/3"),
            (show_exact(&exact(q(-1, 4), 0)), "-0.25"),
        ];
        for (got, expected) in cases {
            assert_eq!(got, expected);
        }
    }
}
