//! What reading a description produces before the cross-field rules run: the model (with
//! defaults where a value failed to read), where each value was written, and which reads
//! succeeded. `schema` fills it in; `validate` checks it; neither needs the other's internals.

use core::ops::Range;

use super::model::Robot;

/// Where the values that cross-field rules talk about were written (only those that read).
#[derive(Default)]
pub(crate) struct Spans {
    pub dof: Option<Range<usize>>,
    pub convention: Option<Range<usize>>,
    pub task_link: Option<Range<usize>>,
    pub task_section: Option<Range<usize>>,
    pub joints: Vec<JointSpans>,
}

/// Spans of one joint's table and fields.
#[derive(Default, Clone)]
pub(crate) struct JointSpans {
    pub table: Range<usize>,
    pub name: Option<Range<usize>>,
    pub kind: Option<Range<usize>>,
    pub alpha: Option<Range<usize>>,
}

/// What reading produced: the model (with defaults where a value failed to read) and, per
/// cross-checked value, whether it read successfully.
pub(crate) struct Draft {
    pub robot: Robot,
    pub spans: Spans,
    /// Values needed by cross-field rules that failed to read; such rules are skipped.
    pub dof_ok: bool,
    pub task_ok: bool,
    pub joints_ok: Vec<bool>,
    /// Per joint: its name read (it may still be a stand-in's name if the joint did not).
    pub names_ok: Vec<bool>,
}
