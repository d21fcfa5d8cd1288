//! The plots render on any machine (the font is compiled in) and contain something.

use sim::run::simulate;
use sim::scenarios::Scenario;

fn is_png(bytes: &[u8]) -> bool {
    bytes.starts_with(b"\x89PNG\r\n\x1a\n")
}

/// `count` of the files are PNG figures (`which`), none of them blank.
fn assert_figures(files: &[std::path::PathBuf], count: usize, which: &str) {
    let pngs: Vec<_> = files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "png"))
        .collect();
    assert_eq!(pngs.len(), count, "{which}: {files:?}");
    for png in pngs {
        let bytes = std::fs::read(png).unwrap();
        assert!(is_png(&bytes), "{}", png.display());
        // A white 1000×560 canvas compresses to a few kB; curves, grid and text make it larger.
        assert!(
            bytes.len() > 30_000,
            "{} is only {} bytes",
            png.display(),
            bytes.len()
        );
    }
}

#[test]
fn every_figure_kind_is_written_and_not_blank() {
    let dir = std::env::temp_dir().join(format!("sim-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let logs: Vec<_> = Scenario::TipForce
        .setups()
        .iter()
        .map(|s| simulate(s, || {}))
        .collect();
    let files = sim::report::write(&dir, Scenario::TipForce, &logs).unwrap();
    assert_figures(&files, 3, "error, top view, force");
    let csv = std::fs::read_to_string(dir.join("tip-force-combined.csv")).unwrap();
    let mut lines = csv.lines();
    let columns = lines.next().unwrap().split(',').count();
    assert!(lines.all(|l| l.split(',').count() == columns));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_font_renders_text() {
    // The same chart with and without a caption differ: the glyphs were drawn.
    let dir = std::env::temp_dir().join(format!("sim-font-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let logs: Vec<_> = Scenario::TipForce
        .setups()
        .iter()
        .take(1)
        .map(|s| simulate(s, || {}))
        .collect();
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    sim::plot::error(&a, "", &logs).unwrap();
    sim::plot::error(&b, "AIAE and some text", &logs).unwrap();
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_generic_figures_of_a_pose_task_are_written_and_not_blank() {
    // The UR5's circle, shortened: error, top view, side view, orientation error, joints.
    use sim::generic::Generic;
    use ur5_ridgeback::{M, N, P, TASK};
    let dir = std::env::temp_dir().join(format!("sim-plots-ur5-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let logs: Vec<_> = Generic::Circle
        .setups::<ur5_ridgeback::State, N, P, M, TASK>()
        .into_iter()
        .map(|mut s| {
            s.duration = 1.0;
            simulate(&s, || {})
        })
        .collect();
    let files = sim::report::write_generic(&dir, Generic::Circle, &logs).unwrap();
    assert_figures(&files, 5, "error, top, side, orientation, joints");
    std::fs::remove_dir_all(&dir).unwrap();
}
