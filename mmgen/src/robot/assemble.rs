//! Entries → the chain: fixed joints folded away exactly.
//!
//! Both front ends (a description's `[[joint]]` tables and a URDF's joints) produce
//! [`Entry`]s: a movable joint, or a fixed one, each with the body it carries and its parent
//! entry. Assembly walks them in order and keeps, for each entry, the movable joint whose link
//! carries it (its *carrier*) and its frame in that link's frame:
//!
//! - a fixed entry's frame is its parent's frame times its origin; its body, moved into the
//!   carrier's frame, is merged into the carrier's link ([`frames::merged`]): exact, in rationals
//!   or in the constant angles;
//! - a movable entry must hang (through fixed entries) from the previous movable one: it starts
//!   a new link, and the fixed frames between are folded into its `before` frame (into the base
//!   frame for the first joint, whose fixed predecessors and their bodies are part of the world).
//!
//! **Invariant.** The output has one joint per movable entry, in entry order, and every body of
//! every entry is either in exactly one link or, hanging from the world, in none.

use super::frames;
use super::model::{DhConvention, Frame, Friction, Geometry, Joint, JointKind, Limits, Link};

/// A joint as a front end reads it, before fixed joints are folded.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    /// Unique name.
    pub name: String,
    /// `None` for a fixed joint.
    pub kind: Option<JointKind>,
    /// Its frame in its parent's frame (for a fixed entry, `Frames` with the origin as
    /// `before` and the identity `after`).
    pub geometry: Geometry,
    /// The entry it hangs from: an index of an earlier entry, or `None` for the world.
    pub parent: Option<usize>,
    /// The body it carries, in its own frame.
    pub body: Link,
    /// Limits (movable joints).
    pub limits: Limits,
    /// Friction (movable joints).
    pub friction: Option<Friction>,
}

/// What assembly produces.
#[derive(Clone, Debug)]
pub(crate) struct Chain {
    /// The movable joints, bodies merged.
    pub joints: Vec<Joint>,
    /// The base frame with any fixed entries before the first joint folded in.
    pub base: Frame,
    /// Per entry: the output joint carrying it (`None`: the world) and its frame there.
    pub placement: Vec<(Option<usize>, Frame)>,
    /// Per output joint: the entry it came from.
    pub entry_of: Vec<usize>,
}

/// Why entries do not form one chain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct NotAChain {
    /// The offending entry.
    pub entry: usize,
    /// The movable joint it should have continued from (`None`: the world).
    pub expected: Option<String>,
}

fn before_after(geometry: &Geometry, dh: DhConvention) -> (Frame, Frame) {
    match geometry {
        Geometry::Dh(row) => frames::dh_frames(row, dh),
        Geometry::Frames { before, after } => (before.clone(), after.clone()),
    }
}

/// Folds `entries` into the chain, starting from `base` (frame 0 in the world).
///
/// # Errors
/// The first movable entry that does not hang from the previous movable one.
pub(crate) fn assemble(
    entries: &[Entry],
    base: &Frame,
    dh: DhConvention,
) -> Result<Chain, NotAChain> {
    let mut chain = Chain {
        joints: Vec::new(),
        base: base.clone(),
        placement: Vec::with_capacity(entries.len()),
        entry_of: Vec::new(),
    };
    for (e, entry) in entries.iter().enumerate() {
        let (carrier, frame) = match entry.parent {
            Some(p) => chain.placement[p].clone(),
            None => (None, base.clone()),
        };
        match entry.kind {
            None => {
                let (origin, _) = before_after(&entry.geometry, dh);
                let frame = frame.then(&origin);
                if let Some(j) = carrier {
                    let link = &mut chain.joints[j].link;
                    *link = frames::merged(link, &frames::moved(&entry.body, &frame));
                }
                chain.placement.push((carrier, frame));
            }
            Some(kind) => {
                let previous = chain.joints.len().checked_sub(1);
                if carrier != previous {
                    return Err(NotAChain {
                        entry: e,
                        expected: previous.map(|j| chain.joints[j].name.clone()),
                    });
                }
                let geometry = if carrier.is_none() {
                    chain.base = frame;
                    entry.geometry.clone()
                } else if frame == Frame::identity() {
                    entry.geometry.clone()
                } else {
                    let (before, after) = before_after(&entry.geometry, dh);
                    Geometry::Frames {
                        before: frame.then(&before),
                        after,
                    }
                };
                chain.entry_of.push(e);
                chain.joints.push(Joint {
                    name: entry.name.clone(),
                    kind,
                    geometry,
                    link: entry.body.clone(),
                    limits: entry.limits.clone(),
                    friction: entry.friction.clone(),
                });
                chain
                    .placement
                    .push((Some(chain.joints.len() - 1), Frame::identity()));
            }
        }
    }
    Ok(chain)
}
