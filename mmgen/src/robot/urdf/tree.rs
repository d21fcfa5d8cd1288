//! The links and joints as a tree: the rules that relate them, and the chain root → tip.

use std::collections::BTreeMap;

use super::xml::Edge;
use super::{Located, Urdf};
use crate::robot::diagnostic::Diagnostic;
use crate::robot::reader::suggest;

/// The tree of a URDF whose every joint names two existing links, whose every link has at
/// most one parent joint, without loops and with exactly one root.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Tree {
    /// For each link, the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// For each joint, its parent link.
    pub parent_link: Vec<usize>,
    /// The root link.
    pub root: usize,
}

/// The path of a URDF from a root link down to a tip link, as indices into [`Urdf::links`] and
/// [`Urdf::joints`].
///
/// The movable joints on the path are the arm's joints (a continuous joint is revolute, see
/// [`super::UrdfJointKind::movable`]). Everything off the path is frozen: a fixed link, and a
/// link behind a movable joint off the path (a finger or a wheel) at joint position zero. Each
/// such link hangs from the last path link above it, given by [`Chain::attached`]; the
/// description's next layer merges its mass into that link.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chain {
    /// The root link.
    pub root: usize,
    /// The tip link.
    pub tip: usize,
    /// The links on the path, root first, tip last; joined by fixed or movable joints.
    pub links: Vec<usize>,
    /// The movable joints on the path, in order from the root.
    pub joints: Vec<usize>,
    /// For each link of the URDF, the path link it hangs from: itself for a path link, the
    /// last path link above it otherwise, and `None` for a link not below the root.
    pub attached: Vec<Option<usize>>,
}

/// Checks the tree formed by the links (`links`, every named `<link>` in file order) and the
/// joints (`edges`), pushing each problem found. Returns the tree if it is one.
pub(super) fn check(
    links: &[Located<String>],
    edges: &[Edge],
    errors: &mut Vec<Diagnostic>,
) -> Option<Tree> {
    let before = errors.len();
    let mut index: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, link) in links.iter().enumerate() {
        if index.insert(&link.value, i).is_some() {
            errors.push(
                Diagnostic::new(
                    link.span.clone(),
                    format!("duplicate link name `{}`", link.value),
                )
                .with_help("link names must be unique"),
            );
        }
    }
    if links.is_empty() {
        errors.push(Diagnostic::file_level("the robot has no <link>"));
        return None;
    }
    let mut joint_names: BTreeMap<&str, usize> = BTreeMap::new();
    for edge in edges {
        if let Some(name) = &edge.name
            && joint_names.insert(&name.value, 0).is_some()
        {
            errors.push(
                Diagnostic::new(
                    name.span.clone(),
                    format!("duplicate joint name `{}`", name.value),
                )
                .with_help("joint names must be unique"),
            );
        }
    }
    let names: Vec<&str> = links.iter().map(|l| l.value.as_str()).collect();
    let joint_name = |j: usize| {
        edges[j]
            .name
            .as_ref()
            .map_or("(unnamed)", |n| n.value.as_str())
    };
    let resolve = |errors: &mut Vec<Diagnostic>, link: &Option<Located<String>>, role: &str| {
        let link = link.as_ref()?;
        let found = index.get(link.value.as_str()).copied();
        if found.is_none() {
            let d = Diagnostic::new(
                link.span.clone(),
                format!("{role} link `{}` does not exist", link.value),
            );
            errors.push(match suggest(&link.value, &names) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None => d.with_help("every joint joins two of the robot's <link> elements"),
            });
        }
        found
    };
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut parent_link: Vec<Option<usize>> = vec![None; edges.len()];
    // A joint whose child is unknown, or a second parent, leaves a link looking like a root;
    // such extra roots are not reported, as they follow from the joint's error.
    let mut every_child_known = true;
    for (j, edge) in edges.iter().enumerate() {
        parent_link[j] = resolve(errors, &edge.parent, "parent");
        let (Some(child), Some(span)) = (
            resolve(errors, &edge.child, "child"),
            edge.child.as_ref().map(|c| c.span.clone()),
        ) else {
            every_child_known = false;
            continue;
        };
        match parent_joint[child] {
            Some(first) => {
                every_child_known = false;
                errors.push(
                    Diagnostic::new(
                        span,
                        format!(
                            "link `{}` has two parents: joints `{}` and `{}`",
                            names[child],
                            joint_name(first),
                            joint_name(j)
                        ),
                    )
                    .with_help("a URDF is a tree: each link is the child of at most one joint"),
                );
            }
            None => parent_joint[child] = Some(j),
        }
    }

    // Loops: walk up from every link; a walk that meets itself has found a cycle.
    let mut state = vec![0u8; links.len()]; // 0 unseen, 1 on the current walk, 2 done
    for start in 0..links.len() {
        let mut walk = Vec::new();
        let mut link = start;
        loop {
            match state[link] {
                2 => break,
                1 => {
                    let at = walk.iter().position(|&l| l == link).unwrap_or(0);
                    let cycle: Vec<usize> =
                        walk[at..].iter().filter_map(|&l| parent_joint[l]).collect();
                    let first = cycle.iter().copied().min().unwrap_or(0);
                    let mut order: Vec<&str> = cycle.iter().rev().map(|&j| joint_name(j)).collect();
                    order.push(order.first().copied().unwrap_or(""));
                    errors.push(
                        Diagnostic::new(
                            edges[first].span.clone(),
                            format!("the joints form a loop: {}", order.join(" → ")),
                        )
                        .with_help("a URDF is a tree; a closed chain cannot be described"),
                    );
                    break;
                }
                _ => {}
            }
            state[link] = 1;
            walk.push(link);
            match parent_joint[link].and_then(|j| parent_link[j]) {
                Some(up) => link = up,
                None => break,
            }
        }
        for l in walk {
            state[l] = 2;
        }
    }

    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    if let [first, rest @ ..] = &roots[..]
        && every_child_known
    {
        for &other in rest {
            errors.push(
                Diagnostic::new(
                    links[other].span.clone(),
                    format!(
                        "more than one root link: `{}` and `{}` are no joint's child",
                        names[*first], names[other]
                    ),
                )
                .with_help(format!(
                    "attach `{}` to the tree with a joint (of type \"fixed\" if it does not move)",
                    names[other]
                )),
            );
        }
    }
    if errors.len() != before || roots.len() != 1 {
        return None;
    }
    let parent_link: Option<Vec<usize>> = parent_link.into_iter().collect();
    Some(Tree {
        parent_joint,
        parent_link: parent_link?,
        root: roots[0],
    })
}

/// The joints below link `root` with their child links, parents first: breadth-first from
/// `root`, each link's joints in file order. Both the `[urdf]` import and `mmgen import` walk
/// this order, so that the two forms of a robot read their entries (and constant angles) alike.
pub(crate) fn below(urdf: &Urdf, root: usize) -> Vec<(usize, usize)> {
    let tree = &urdf.tree;
    let mut child_of = vec![None; urdf.joints.len()];
    for (link, joint) in tree.parent_joint.iter().enumerate() {
        if let Some(j) = joint {
            child_of[*j] = Some(link);
        }
    }
    let mut out = Vec::new();
    let mut queue = std::collections::VecDeque::from([root]);
    while let Some(link) = queue.pop_front() {
        for (j, &parent) in tree.parent_link.iter().enumerate() {
            if parent != link {
                continue;
            }
            if let Some(child) = child_of[j] {
                out.push((j, child));
                queue.push_back(child);
            }
        }
    }
    out
}

/// The chain root → tip of a URDF; see [`Urdf::chain`].
pub(super) fn chain(urdf: &Urdf, root: Option<&str>, tip: &str) -> Result<Chain, Diagnostic> {
    let tree = &urdf.tree;
    let find = |name: &str, role: &str| {
        urdf.links
            .iter()
            .position(|l| l.name.value == name)
            .ok_or_else(|| {
                let names: Vec<&str> = urdf.links.iter().map(|l| l.name.value.as_str()).collect();
                let d = Diagnostic::new(
                    urdf.robot_span.clone(),
                    format!("the {role} link `{name}` is not a link of this robot"),
                );
                if let Some(joint) = urdf.joint(name) {
                    d.with_help(format!(
                        "`{name}` is a joint; its child link is `{}`",
                        joint.child.value
                    ))
                } else if let Some(s) = suggest(name, &names) {
                    d.with_help(format!("did you mean `{s}`?"))
                } else {
                    d
                }
            })
    };
    let root = match root {
        Some(name) => find(name, "root")?,
        None => tree.root,
    };
    let tip = find(tip, "tip")?;

    let mut links = vec![tip];
    let mut joints = Vec::new();
    let mut link = tip;
    while link != root {
        let Some(j) = tree.parent_joint[link] else {
            return Err(Diagnostic::new(
                urdf.links[tip].name.span.clone(),
                format!(
                    "the tip link `{}` is not below the root link `{}`",
                    urdf.links[tip].name.value, urdf.links[root].name.value
                ),
            )
            .with_help("the chain runs from the root down to the tip, through the joints' parent → child links"));
        };
        if urdf.joints[j].kind.value.movable().is_some() {
            joints.push(j);
        }
        link = tree.parent_link[j];
        links.push(link);
    }
    links.reverse();
    joints.reverse();

    let mut on_path = vec![false; urdf.links.len()];
    for &l in &links {
        on_path[l] = true;
    }
    let attached = (0..urdf.links.len())
        .map(|start| {
            let mut link = start;
            loop {
                if on_path[link] {
                    return Some(link);
                }
                link = tree.parent_link[tree.parent_joint[link]?];
            }
        })
        .collect();
    Ok(Chain {
        root,
        tip,
        links,
        joints,
        attached,
    })
}
