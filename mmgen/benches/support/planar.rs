//! Synthetic robots for scaling measurements: the XR4000 platform carrying an m-link
//! horizontal planar arm (relative angles), like the thesis arm with more links.

/// The description text of the platform plus an `m`-link planar arm.
pub fn planar_arm(m: usize) -> String {
    let mut s = format!(
        "name = \"planar{m}\"\n[base]\nrotation = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]\n\
         [platform]\ndof = 3\n[arm]\nconvention = \"relative\"\n[task]\nkind = \"planar\"\n\
         [[joint]]\ntype = \"prismatic\"\nalpha = \"-pi/2\"\na = 0\ntheta = \"pi/2\"\nd = 0\nmass = 0\n\
         [[joint]]\ntype = \"prismatic\"\nalpha = \"-pi/2\"\na = 0\ntheta = \"pi/2\"\nd = 0\nmass = 0\n\
         [[joint]]\ntype = \"revolute\"\nalpha = 0\na = 0.207\ntheta = \"pi\"\nd = 0.83\nmass = 180\n\
         com = [-0.207, 0, -0.405]\ninertia = {{ xx = 15.45, yy = 15.45, zz = 9.216 }}\n"
    );
    for i in 0..m {
        // Distinct lengths and masses so no terms merge by coincidence.
        let l = 0.15 + 0.01 * i as f64;
        let mass = 0.9 - 0.07 * i as f64;
        s.push_str(&format!(
            "[[joint]]\ntype = \"revolute\"\nalpha = 0\na = {l:.3}\ntheta = 0\nd = 0\nmass = {mass:.3}\n\
             com = [{:.4}, 0, 0]\ninertia = {{ xx = 0.0001, yy = {:.6}, zz = {:.6} }}\n",
            -l / 2.0,
            mass * l * l / 12.0,
            mass * l * l / 12.0
        ));
    }
    s
}
