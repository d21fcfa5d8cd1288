//! A URDF given where a TOML description is expected (`mmgen robot.urdf`, `mmgen check
//! robot.urdf`): one error that says so and shows the `[urdf]` table to write instead, filled in
//! from the URDF where it reads, and `mmgen import`, which prints the whole description.

use super::{Urdf, UrdfJointKind};
use crate::robot::diagnostic::{Diagnostic, Diagnostics};

/// Whether the file is XML rather than TOML: text that starts with `<` (`<?xml`, `<robot`, a
/// comment), which no TOML document does, or a name ending in `.urdf`.
pub(crate) fn is_xml(file: &str, source: &str) -> bool {
    let text = source.trim_start_matches('\u{feff}').trim_start();
    text.starts_with('<') || is_urdf_name(file)
}

fn is_urdf_name(file: &str) -> bool {
    std::path::Path::new(file)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

/// The tip to suggest: the leaf link below the root reached through the most revolute joints,
/// then the fewest prismatic ones (so a gripper's finger loses to the flange beside it), first
/// in file order on a tie; with every leaf, in file order.
fn leaves(urdf: &Urdf) -> (Option<usize>, Vec<usize>) {
    let tree = &urdf.tree;
    let leaves: Vec<usize> = (0..urdf.links.len())
        .filter(|&l| l != tree.root && !tree.parent_link.contains(&l))
        .collect();
    let rank = |mut link: usize| {
        let (mut revolute, mut prismatic) = (0usize, 0usize);
        while let Some(j) = tree.parent_joint[link] {
            match urdf.joints[j].kind.value {
                UrdfJointKind::Revolute | UrdfJointKind::Continuous => revolute += 1,
                UrdfJointKind::Prismatic => prismatic += 1,
                UrdfJointKind::Fixed => {}
            }
            link = tree.parent_link[j];
        }
        (revolute, core::cmp::Reverse(prismatic))
    };
    let best = leaves
        .iter()
        .copied()
        .rev()
        .max_by_key(|&l| rank(l))
        .filter(|&l| rank(l).0 > 0 || rank(l).1.0 > 0);
    (best, leaves)
}

/// The error for a URDF (or other XML) `source` given as the description `file`.
pub(crate) fn diagnostics(file: &str, source: &str) -> Diagnostics {
    let urdf = Urdf::parse(file, source).ok();
    let is_urdf = urdf.is_some() || is_urdf_name(file) || source.contains("<robot");
    let item = if is_urdf {
        Diagnostic::file_level("this is a URDF, not a TOML description")
            .with_help(urdf_form(file, urdf.as_ref()))
    } else {
        Diagnostic::file_level("this is XML, not a TOML description")
            .with_help("a description is a TOML file (see the README's format reference); a URDF is taken in through an [urdf] table")
    };
    Diagnostics {
        file: file.to_owned(),
        source: source.to_owned(),
        items: vec![item],
    }
}

/// The help: the `[urdf]` form, then `mmgen import`.
fn urdf_form(file: &str, urdf: Option<&Urdf>) -> String {
    let stem = std::path::Path::new(file)
        .file_stem()
        .map_or_else(|| "robot".to_owned(), |f| f.to_string_lossy().into_owned());
    // A URDF saved under another name is best renamed, so the description can take its name.
    let (base, place) = if is_urdf_name(file) {
        let base = std::path::Path::new(file)
            .file_name()
            .map_or_else(|| file.to_owned(), |f| f.to_string_lossy().into_owned());
        (base, "e.g. beside the URDF".to_owned())
    } else {
        (
            format!("{stem}.urdf"),
            format!("e.g. with this file renamed to {stem}.urdf, beside it"),
        )
    };
    let (name, root, tip, note) = match urdf {
        Some(urdf) => {
            let (best, all) = leaves(urdf);
            let named = |l: usize| urdf.links[l].name.value.clone();
            let mut list: Vec<String> = all.iter().take(6).map(|&l| named(l)).collect();
            if all.len() > 6 {
                list.push("…".to_owned());
            }
            (
                urdf.identifier_name(&stem),
                urdf.root().name.value.clone(),
                best.map_or_else(|| "TIP_LINK".to_owned(), named),
                format!("# carries the tool; the leaf links: {}", list.join(", ")),
            )
        }
        None => (
            super::robot_identifier(&stem),
            "ROOT_LINK".to_owned(),
            "TIP_LINK".to_owned(),
            "# the link that carries the tool".to_owned(),
        ),
    };
    let lines = [
        (format!("name = \"{name}\""), None),
        ("[urdf]".to_owned(), None),
        (
            format!("file = \"{base}\""),
            Some("# relative to the description"),
        ),
        (
            format!("root = \"{root}\""),
            Some("# the link the platform moves"),
        ),
        (format!("tip = \"{tip}\""), Some(note.as_str())),
        ("[platform]".to_owned(), None),
        (
            "dof = 3".to_owned(),
            Some("# x, y and yaw; or a subset, motions = [\"x\", \"yaw\"]"),
        ),
        ("[task]".to_owned(), None),
        ("kind = \"position\"".to_owned(), None),
    ];
    let width = lines
        .iter()
        .filter(|(_, c)| c.is_some())
        .map(|(l, _)| l.chars().count())
        .max()
        .unwrap_or(0);
    let snippet: Vec<String> = lines
        .iter()
        .map(|(l, c)| match c {
            Some(c) => format!("        {l:<width$}   {c}"),
            None => format!("        {l}"),
        })
        .collect();
    format!(
        "a description takes its chain from a URDF with an [urdf] table, {place}:\n\n{}\n\n    or print the whole description as [[joint]] tables, to review and edit: `mmgen import {file} --tip {tip}`",
        snippet.join("\n")
    )
}
