use sim::scenarios::Scenario;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let s = Scenario::ALL.into_iter().find(|s| s.name() == args[0]).unwrap();
    let idx: usize = args[1].parse().unwrap();
    let every: usize = args.get(2).map_or(100, |a| a.parse().unwrap());
    let setup = &s.setups()[idx];
    let log = sim::run::simulate(setup, || {}); if std::env::var("J").is_ok() { for t in [5.0,10.0,15.0,20.0,25.0,30.0,35.0,40.0,45.0,50.0] { joints_at(&log, t); } return; }
    for (i, s) in log.samples.iter().enumerate() {
        if i % every == 0 || i + 3 > log.samples.len() {
            let e = s.error();
            println!("t {:7.3} q [{}] qd [{}] e ({:8.4},{:8.4}) vref [{:.3},{:.3},{:.3}] tau [{}] k {:.2} s {}", s.t,
              s.q.iter().map(|x| format!("{x:7.3}")).collect::<Vec<_>>().join(","),
              s.qd.iter().map(|x| format!("{x:8.3}")).collect::<Vec<_>>().join(","), e[0], e[1],
              s.input.platform_velocity[0], s.input.platform_velocity[1], s.input.platform_velocity[2],
              s.input.torque.iter().map(|x| format!("{x:8.2}")).collect::<Vec<_>>().join(","), s.k, s.singular);
        }
    }
}
#[allow(dead_code)]
fn joints_at(log: &sim::run::Log, t: f64) { let s = log.samples.iter().find(|s| s.t >= t).unwrap(); println!("{t}: {:?}", sim::geometry::joints(&s.q)); }
