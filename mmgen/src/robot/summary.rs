//! The human-readable summary `mmgen check` prints.

use core::fmt;

use super::model::*;
use crate::sym::Rational;

/// A number as a user wrote it where that is exact (`0.9`), else as a fraction.
fn show(x: &Rational) -> String {
    x.to_decimal().unwrap_or_else(|| x.to_string())
}

/// `k · π/2` in the summary's notation: `0`, `π/2`, `-π`, `3π/2`.
fn quarter_turns(k: i64) -> String {
    match k {
        0 => "0".into(),
        1 => "π/2".into(),
        -1 => "-π/2".into(),
        2 => "π".into(),
        -2 => "-π".into(),
        k if k % 2 == 0 => format!("{}π", k / 2),
        k => format!("{k}π/2"),
    }
}

/// An angle as written: its decimal where it has one, else the nearest `f64`.
fn written(angle: &ConstantAngle) -> String {
    match angle {
        ConstantAngle::Value(v) if v.pi_power == 0 => show(&v.value),
        other => format!("{}", other.radians()),
    }
}

impl fmt::Display for Robot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, p, m) = (self.n(), self.p(), self.m());
        writeln!(
            f,
            "robot {}: n = {n} (p = {p} platform, m = {m} arm)",
            self.name
        )?;
        let dh = match self.dh {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        };
        let convention = match self.convention {
            AngleConvention::Relative => "relative",
            AngleConvention::Absolute => "absolute (thesis 2.5.1)",
        };
        writeln!(f, "DH convention: {dh}; arm angles: {convention}")?;
        writeln!(f, "joints:")?;
        for (i, j) in self.joints.iter().enumerate() {
            let kind = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            };
            let part = if i < p { "platform" } else { "arm" };
            writeln!(
                f,
                "  {:>2}  {:<8} {:<9} {:<8} mass {} kg",
                i + 1,
                j.name,
                kind,
                part,
                show(&j.link.mass)
            )?;
        }
        if !self.roundings.is_empty() {
            writeln!(
                f,
                "angles read as the nearest quarter turn (within {:e} rad):",
                super::frames::QUARTER_TURN_TOLERANCE
            )?;
            for r in &self.roundings {
                writeln!(
                    f,
                    "  {}  {}: {} as {} (off by {:.1e} rad)",
                    r.location,
                    r.what,
                    written(&r.angle),
                    quarter_turns(r.quarter_turns),
                    r.size()
                )?;
            }
        }
        let task = match self.task.kind {
            TaskKind::Planar => "planar (world x, y)",
            TaskKind::Position => "position (world x, y, z)",
        };
        writeln!(
            f,
            "task: {task}, tool on link `{}`",
            self.joints[self.task.link].name
        )?;
        writeln!(f, "P (q_r = P q_nr, eq. 2.25):")?;
        for row in self.p_matrix() {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:>2}")).collect();
            writeln!(f, "  [{} ]", cells.join(" "))?;
        }
        Ok(())
    }
}
