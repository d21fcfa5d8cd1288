use sim::scenarios::Scenario;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let s = Scenario::ALL.into_iter().find(|s| s.name() == args[0]).unwrap();
    let idx: usize = args[1].parse().unwrap();
    let v: Vec<f64> = args[2..].iter().map(|a| a.parse().unwrap()).collect();
    let mut setup = s.setups()[idx].clone();
    setup.config.weight.a = v[0]; setup.config.weight.b = v[1]; setup.config.weight.c = v[2];
    for i in 0..7 { setup.config.kn[i] = if i < 3 { v[3] } else { v[4] }; }
    let log = sim::run::simulate(&setup, || {});
    let last = log.last();
    let maxk = log.samples.iter().map(|s| s.k).fold(0.0, f64::max);
    let mink = log.samples.iter().map(|s| s.k).fold(1e9, f64::min);
    let l = log.samples.iter().map(|s| { let b = xr4000_arm4::arm_base(&s.q); (s.x[0]-b[0]).hypot(s.x[1]-b[1]) }).fold(0.0, f64::max);
    println!("{:28} aiae {:8.3} mm max {:8.3} mm plat ({:6.3},{:6.3},{:6.3}) k [{:.2},{:.2}] lmax {:.3} {:?} sing {}", setup.name, log.aiae()*1e3, log.max_error()*1e3, last.q[0], last.q[1], last.q[2], mink, maxk, l, log.stop.map(|d| d.to_string()), log.samples.iter().filter(|s| s.singular).count());
}
