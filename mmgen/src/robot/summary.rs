//! The human-readable summary `mmgen check` prints.

use core::fmt;

use super::model::*;
use crate::sym::Rational;

/// A number as a user wrote it where that is exact (`0.9`), else as a fraction.
fn show(x: &Rational) -> String {
    x.to_decimal().unwrap_or_else(|| x.to_string())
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
